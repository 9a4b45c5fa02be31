"""The Python module `buckle` (python/buckle_module.cc) against the `buckle` executable: the
dicts of model/design/stability/simulate equal the CLI's --json objects value for value,
evaluate() equals `buckle run` bit for bit on the same parameter rows, read_results() equals the
file read with h5py; study input errors, --set overrides, from_dict, thread-count independence,
the GIL released during evaluate() and Ctrl-C (SIGINT) stopping a batch.

Studies are 7-node models on a short ramp (a fraction of a second per sample)."""

import json
import math
import os
import signal
import subprocess
import threading
import time

import h5py
import numpy as np
import pytest

import buckle

SMALL = """[study]
name = "python_small"
seed = 5
[model]
nodes = 7
[load]
start_N = 2000.0
end_N = 5000.0
ramp_rate_N_per_s = 4000.0
"""

MC = SMALL + """[evaluate]
mode = "both"
[sweep]
method = "monte_carlo"
samples = 10
[[sweep.parameter]]
path = "model.support_A.k_r_y"
distribution = "normal"
relative_std = 0.8
[[sweep.parameter]]
path = "controller.q.q1_y"
distribution = "uniform"
low = 1e11
high = 1e13
"""


def cli_json(buckle_bin, tmp_path, command, text=None, sets=(), extra=()):
    args = [buckle_bin, command]
    if text is not None:
        study = tmp_path / f"{command}_study.toml"
        study.write_text(text)
        args.append(str(study))
    for s in sets:
        args += ["--set", s]
    out = subprocess.run(args + ["--json", *extra], check=True, capture_output=True, text=True).stdout
    j = json.loads(out)
    del j["buckle_version"], j["schema"]
    return j


def without(d, *keys):
    return {k: v for k, v in d.items() if k not in keys}


def test_model_equals_cli_default_and_with_overrides(buckle_bin, tmp_path):
    m = buckle.model()
    assert m == cli_json(buckle_bin, tmp_path, "model")
    assert abs(m["F_cr_N"] - 3206.2) < 0.05
    s = buckle.Study.from_toml(SMALL, name="small.toml").set("model.beam_radius_m", 0.0041)
    assert buckle.model(s) == cli_json(buckle_bin, tmp_path, "model", SMALL, ["model.beam_radius_m=0.0041"])
    assert buckle.model(s)["F_cr_N"] != buckle.model(buckle.Study.from_toml(SMALL))["F_cr_N"]


def test_design_equals_cli_and_arrays_match_schedule(buckle_bin, tmp_path):
    s = buckle.Study.from_toml(SMALL)
    d = buckle.design(s)
    assert without(d, "gains", "poles", "design_loads_N") == cli_json(buckle_bin, tmp_path, "design", SMALL)
    n = len(d["schedule"])
    assert d["gains"].shape == (n, 4, 12) and d["poles"].shape == (n, 12)
    for k, point in enumerate(d["schedule"]):
        assert d["design_loads_N"][k] == point["load_N"]
        assert np.array_equal(d["gains"][k], np.array(point["K"]))
        assert np.array_equal(d["poles"][k], np.array([p["re"] + 1j * p["im"] for p in point["closed_loop_poles"]]))


def test_stability_equals_cli_for_any_thread_count(buckle_bin, tmp_path):
    s = buckle.Study.from_toml(SMALL)
    one, two = buckle.stability(s, threads=1), buckle.stability(s, threads=2)
    cli = cli_json(buckle_bin, tmp_path, "stability", SMALL, extra=["--threads", "2", "--no-timing"])
    assert without(one, "wall_time_s") == cli
    assert without(two, "wall_time_s") == cli
    assert cli["F_max_eigen_N"] > 0


def test_simulate_equals_cli_and_traces(buckle_bin, tmp_path):
    s = buckle.Study.from_toml(SMALL)
    r = buckle.simulate(s)
    cli = cli_json(buckle_bin, tmp_path, "simulate", SMALL, extra=["--no-timing"])
    assert without(r, "wall_time_s", "traces") == cli
    assert without(buckle.simulate(s, traces=False), "wall_time_s") == cli
    assert set(r["traces"]) == {"controlled", "passive"}
    for kind, t in r["traces"].items():
        n = len(t["t_s"])
        assert n > 10 and np.all(np.diff(t["t_s"]) > 0)
        assert t["F_x_N"].shape == t["v_c_m"].shape == t["w_c_m"].shape == (n,)
        assert t["u_N"].shape == t["strain"].shape == (n, 4)
    # the controlled ramp ends where the midspan deflection reaches the admissible 0.5 mm
    c = r["traces"]["controlled"]
    assert np.hypot(c["v_c_m"][-1], c["w_c_m"][-1]) >= 0.9 * 5e-4
    assert np.all(np.abs(r["traces"]["passive"]["u_N"]) == 0)


def test_study_error_names_file_line_key_value():
    text = SMALL.replace("nodes = 7", "nodes = 7\nbeam_radius_m = -0.004")
    with pytest.raises(buckle.StudyError) as e:
        buckle.Study.from_toml(text, name="bad.toml")
    assert isinstance(e.value, ValueError)
    assert e.value.file == "bad.toml" and e.value.line == 6 and e.value.column > 0
    assert e.value.key == "model.beam_radius_m" and e.value.value == "-0.004"
    assert "bad.toml:6:" in str(e.value)
    with pytest.raises(buckle.StudyError) as e:
        buckle.Study.from_toml("[model]\nnodez = 7\n")
    assert e.value.line == 2 and "nodes" in str(e.value)  # did you mean


def test_set_validates_like_the_file_and_chains():
    s = buckle.Study()
    assert s.set("model.support_A.k_r_y", 1000).set("controller.kind", "lqr") is s
    assert s.overrides == ["model.support_A.k_r_y=1000", "controller.kind=lqr"]
    assert buckle.design(s)["kind"] == "lqr"
    for bad in (-5, float("nan"), float("inf")):
        with pytest.raises(buckle.StudyError) as e:
            s.set("model.support_B.k_r_y", bad)
        assert e.value.key == "model.support_B.k_r_y"
        assert e.value.file.startswith("--set model.support_B.k_r_y=")
    assert s.overrides == ["model.support_A.k_r_y=1000", "controller.kind=lqr"]  # refused ones are not kept
    with pytest.raises(buckle.StudyError) as e:
        s.set("model.no_such_key", 1)
    assert e.value.key == "model.no_such_key"


def test_from_dict_equals_from_toml():
    d = {"study": {"name": "python_small", "seed": 5}, "model": {"nodes": 7},
         "load": {"start_N": 2000.0, "end_N": 5000.0, "ramp_rate_N_per_s": 4000.0}}
    a, b = buckle.Study.from_dict(d), buckle.Study.from_toml(SMALL)
    assert buckle.model(a) == buckle.model(b)
    assert a.file == "<dict>" and "nodes = 7" in a.text
    m = dict(MC=1)  # noqa: F841
    mc = buckle.Study.from_dict({"model": {"nodes": 7}, "sweep": {"method": "grid", "parameter": [
        {"path": "imperfection.force_N", "values": [1.0, 2.0]}, {"path": "model.support_A.k_r_y", "values": [100, 200]}]}})
    assert mc.sweep_parameters == ["imperfection.force_N", "model.support_A.k_r_y"]
    with pytest.raises(buckle.StudyError) as e:
        buckle.Study.from_dict({"model": {"support_A": {"k_r_y": -1.0}}})
    assert e.value.key == "model.support_A.k_r_y"
    with pytest.raises(TypeError):
        buckle.Study.from_dict({"model": {"nodes": object()}})


@pytest.fixture(scope="module")
def mc_run(buckle_bin, tmp_path_factory):
    d = tmp_path_factory.mktemp("mc")
    (d / "mc.toml").write_text(MC)
    out = d / "mc.h5"
    subprocess.run([buckle_bin, "run", str(d / "mc.toml"), "-o", str(out), "--threads", "2"],
                   check=False, capture_output=True)
    assert out.is_file()
    return out


def test_evaluate_equals_buckle_run_bit_for_bit(mc_run):
    study = buckle.Study.from_toml(MC)
    with h5py.File(mc_run, "r") as f:
        s = f["samples"]
        params = s["parameters"][()]
        names = [n.decode() if isinstance(n, bytes) else n for n in s["parameter_names"][()]]
        assert names == study.sweep_parameters
        r = buckle.evaluate(study, params, threads=2)
        compared = 0
        for name in r:
            if name in ("wall_time_s", "message", "status"):
                continue
            stored = s[name][()]
            if stored.dtype.kind == "S":
                stored = np.array([v.decode() for v in stored])
                assert list(r[name]) == list(stored), name
            else:
                assert np.array_equal(r[name], stored, equal_nan=True) or np.array_equal(r[name], stored), name
                assert r[name].tobytes() == stored.astype(r[name].dtype).tobytes(), name
            compared += 1
        assert compared == 15  # every per-sample output (io/sample_outputs.h) but wall_time_s
        assert [x.decode() for x in s["status"][()]] == list(r["status"])
        assert [x.decode() for x in s["message"][()]] == list(r["message"])
    assert np.isfinite(r["F_max_N"]).sum() >= 5 and np.isfinite(r["F_max_eigen_N"]).sum() >= 5
    one = buckle.evaluate(study, params[3])  # one row as a 1-D array, all cores
    for name in one:
        if name != "wall_time_s":
            assert one[name][0] == r[name][3] or (isinstance(r[name][3], float) and math.isnan(r[name][3]) and math.isnan(one[name][0])), name


def test_evaluate_is_independent_of_threads():
    study = buckle.Study.from_toml(MC)
    rows = np.array([[150.0, 1e12], [250.0, 5e12], [80.0, 2e11]])
    a, b = buckle.evaluate(study, rows, threads=1), buckle.evaluate(study, rows, threads=2)
    for name in a:
        if name != "wall_time_s":
            assert np.array_equal(a[name], b[name]) or np.array_equal(a[name], b[name], equal_nan=True), name


def test_evaluate_refuses_wrong_shapes_and_non_finite_values():
    study = buckle.Study.from_toml(MC)
    with pytest.raises(ValueError, match="model.support_A.k_r_y, controller.q.q1_y"):
        buckle.evaluate(study, np.zeros((3, 3)))
    with pytest.raises(ValueError, match="needs"):
        buckle.evaluate(study, np.zeros(5))
    with pytest.raises(buckle.StudyError) as e:
        buckle.evaluate(study, np.array([[100.0, 1e12], [np.nan, 1e12]]))
    assert e.value.key == "model.support_A.k_r_y" and "row 1" in str(e.value)
    with pytest.raises(ValueError, match="no sweep parameters"):
        buckle.evaluate(buckle.Study(), np.zeros((1, 1)))
    # a value the model refuses is that row's error, as in buckle run
    r = buckle.evaluate(study, np.array([[-100.0, 1e12]]), threads=1)
    assert r["status"][0] == "error" and "model.support_A.k_r_y" in r["message"][0]


# The paper's 35-node model: every row its own truth plant (k_r_y varies), about 0.1 s a row.
SLOW = """[sweep]
method = "monte_carlo"
samples = 2
[[sweep.parameter]]
path = "model.support_A.k_r_y"
distribution = "normal"
relative_std = 0.1
"""


def _long_rows(n):
    return np.linspace(150.0, 250.0, n).reshape(n, 1)


def test_evaluate_releases_the_gil():
    study = buckle.Study.from_toml(SLOW)
    ticks = [0]
    running = threading.Event()

    def count():
        running.set()
        while running.is_set():
            ticks[0] += 1
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    start = time.monotonic()
    buckle.evaluate(study, _long_rows(8), threads=1)
    elapsed = time.monotonic() - start
    running.clear()
    t.join()
    # a thread that could not run during the batch would count only the ticks around it
    assert elapsed > 0.2
    assert ticks[0] > 0.3 * elapsed / 0.0011


def test_ctrl_c_interrupts_a_batch():
    study = buckle.Study.from_toml(SLOW)
    rows = _long_rows(400)  # about 20 s on 2 threads
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        buckle.evaluate(study, rows, threads=2)
    assert time.monotonic() - start < 10
    # the module works afterwards
    assert buckle.evaluate(study, rows[:1], threads=1)["status"][0] == "ok"


def test_read_results_equals_h5py(mc_run):
    r = buckle.read_results(str(mc_run))
    with h5py.File(mc_run, "r") as f:
        assert r["root"]["study_text"] == MC
        assert r["root"]["study_overrides"] == []
        assert r["root"]["study_kind"] == "monte_carlo" and r["root"]["n_samples"] == 10
        assert r["root"]["schema_version"] == f.attrs["schema_version"]
        s = f["samples"]
        assert np.array_equal(r["samples"]["parameters"], s["parameters"][()])
        assert r["samples"]["parameter_names"] == ["model.support_A.k_r_y", "controller.q.q1_y"]
        assert np.array_equal(r["samples"]["F_max_eigen_N"], s["F_max_eigen_N"][()], equal_nan=True)
        assert np.array_equal(r["samples"]["unstable_mode"], s["unstable_mode"][()])
        assert list(r["samples"]["status"]) == [x.decode() for x in s["status"][()]]
        assert r["summary"]["n_completed"] == 10
        for q in ("F_max_N", "F_max_eigen_N"):
            for k in ("count", "mean", "std", "min", "max"):
                assert r["summary"][q][k] == f["summary"][q][k][()], (q, k)
            assert np.array_equal(r["summary"][q]["quantiles"], f["summary"][q]["quantiles"][()])
    with pytest.raises(buckle.ResultsFileError):
        buckle.read_results(str(mc_run) + ".missing")


NESTED = """[model]
nodes = 7
[load]
end_N = 5000.0
[sweep]
method = "nested"
samples = 3
[[sweep.outer]]
path = "controller.highpass_cutoff_Hz"
values = [100.0, 500.0]
[[sweep.parameter]]
path = "model.support_A.k_r_y"
tolerance = "± 10 %"
[evaluate]
mode = "eigen"
passive = false
"""


def test_nested_columns_are_outer_then_inner_and_evaluate_equals_run(buckle_bin, tmp_path):
    """A nested study's columns (sweep_parameters, evaluate's) are the results file's: outer
    keys first; evaluate() of the file's rows gives the file's F_max_eigen bit for bit."""
    study = buckle.Study.from_toml(NESTED)
    assert study.sweep_parameters == ["controller.highpass_cutoff_Hz", "model.support_A.k_r_y"]
    (tmp_path / "nested.toml").write_text(NESTED)
    out = tmp_path / "nested.h5"
    subprocess.run([buckle_bin, "run", str(tmp_path / "nested.toml"), "-o", str(out), "--threads", "2"],
                   check=True, capture_output=True)
    with h5py.File(out, "r") as f:
        params = f["/samples/parameters"][()]
        stored = f["/samples/F_max_eigen_N"][()]
    assert params[:, 0].tolist() == [100.0, 500.0] * 3
    r = buckle.evaluate(study, params, threads=2)
    assert r["F_max_eigen_N"].tobytes() == stored.tobytes()
    assert r["F_max_eigen_N"][0] != r["F_max_eigen_N"][1]  # the cutoff reaches the controller design


DESIGN_HEAD = """[study]
name = "python_designs"
seed = 3
[model]
nodes = 7
[evaluate]
mode = "eigen"
passive = false
"""

DESIGN_PARAMETERS = """[[sweep.parameter]]
path = "model.support_A.k_r_y"
tolerance = "± 20 %"
[[sweep.parameter]]
path = "model.beam_radius_m"
tolerance = "± 2 %"
"""

DESIGNS = {
    "sobol": '[sweep]\nmethod = "sobol"\nsamples = 8\nbootstrap = 20\n' + DESIGN_PARAMETERS,
    "morris": '[sweep]\nmethod = "morris"\nsamples = 3\nbootstrap = 20\n' + DESIGN_PARAMETERS,
    "nested": '[sweep]\nmethod = "nested"\nsamples = 3\n[[sweep.outer]]\npath = "controller.highpass_cutoff_Hz"\n'
              'values = [100.0, 300.0]\n' + DESIGN_PARAMETERS,
    "copula": '[sweep]\nmethod = "monte_carlo"\nsamples = 8\n' + DESIGN_PARAMETERS +
              '[sweep.copula]\nparameters = ["model.support_A.k_r_y", "model.beam_radius_m"]\n'
              'rank_correlation = [[1.0, 0.6], [0.6, 1.0]]\n',
}


def _same_group(got, group, path):
    """Every dataset under `group` equals the dict's entry of the same name (recursively)."""
    for name, item in group.items():
        if isinstance(item, h5py.Dataset) and item.dtype.kind in "SO":
            continue  # names (copula's parameter_names): the samples' parameter_names say them
        assert name in got, f"{path}/{name} missing from read_results"
        if isinstance(item, h5py.Group):
            _same_group(got[name], item, f"{path}/{name}")
        else:
            assert np.array_equal(np.asarray(got[name]), item[()], equal_nan=True), f"{path}/{name}"


@pytest.mark.parametrize("design", sorted(DESIGNS))
def test_read_results_holds_the_designs_summary(design, tmp_path, buckle_bin):
    study = tmp_path / f"{design}.toml"
    study.write_text(DESIGN_HEAD + DESIGNS[design])
    out = tmp_path / f"{design}.h5"
    r = subprocess.run([buckle_bin, "run", str(study), "-o", str(out), "--quiet", "--threads", "2"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    got = buckle.read_results(str(out))["summary"]
    with h5py.File(out, "r") as f:
        assert design in f["summary"]
        _same_group(got[design], f["summary"][design], f"/summary/{design}")
        for q, spearman in (("F_max_N", "spearman_F_max"), ("F_max_eigen_N", "spearman_F_max_eigen")):
            assert np.array_equal(got[q]["spearman_n"], f["summary"][spearman + "_n"][()])
            assert np.array_equal(got[q]["spearman_ci"], f["summary"][spearman + "_ci"][()], equal_nan=True)
    for other in set(DESIGNS) - {design}:
        assert other not in got

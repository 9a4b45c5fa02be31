"""Tests of scripts/plot.py on small results files made by the engine (and one made here).

Run with Debian's interpreter: /usr/bin/python3 -m pytest tests/scripts (scripts/test.sh does,
after the C++ tests). The buckle binary is $BUCKLE_BIN, else build-ci/bin/buckle, else
build/bin/buckle. The result files are made once per pytest run (a few seconds): the paper's case
with a coarser mesh and a faster ramp, a 3 x 3 imperfection grid, a Monte Carlo whose piezo
stiffness distribution makes some samples fail, and an eigen-only grid of Q weights.

The /optimization file for `history` is built here with h5py from the /optimization entries of
results_schema/results.v1.json (added to a copy of an engine-made file; written when `buckle
optimize` did not exist yet) and checked with `buckle check-results`; a second test runs a tiny
`buckle optimize` where the binary has that command.
"""

import importlib.util
import json
import os
import re
import shutil
import struct
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
PLOT = ROOT / "scripts" / "plot.py"
SCHEMA = ROOT / "results_schema" / "results.v2.json"  # the layout buckle writes


def _load_plot_module():
    spec = importlib.util.spec_from_file_location("buckle_plot", PLOT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


plot = _load_plot_module()


def _buckle():
    for candidate in (os.environ.get("BUCKLE_BIN"), ROOT / "build-ci" / "bin" / "buckle",
                      ROOT / "build" / "bin" / "buckle"):
        if candidate and Path(candidate).is_file():
            return str(candidate)
    pytest.fail("no buckle binary: set BUCKLE_BIN or build (scripts/test.sh builds build-ci)")


def _engine(*args, ok_codes=(0,)):
    r = subprocess.run([_buckle(), *map(str, args)], capture_output=True, text=True, timeout=120)
    assert r.returncode in ok_codes, f"buckle {' '.join(map(str, args))}: rc {r.returncode}\n{r.stderr}"
    return r


def _fast_paper_study(directory):
    """studies/paper_baseline.toml with 15 nodes and a 4x faster ramp (same structure)."""
    text = (ROOT / "studies" / "paper_baseline.toml").read_text()
    text, n1 = re.subn(r"(?m)^nodes = \d+", "nodes = 15", text)
    text, n2 = re.subn(r"(?m)^ramp_rate_N_per_s = [0-9.eE+]+", "ramp_rate_N_per_s = 4000.0", text)
    assert n1 == 1 and n2 == 1, "paper_baseline.toml changed: update the test's substitutions"
    path = directory / "paper_fast.toml"
    path.write_text(text)
    return path


GRID_STUDY = """
[study]
name = "small_grid"
seed = 1
[model]
nodes = 15
[load]
end_N = 5000.0
ramp_rate_N_per_s = 4000.0
[sweep]
method = "grid"
[[sweep.parameter]]
path = "imperfection.force_N"
logspace = [0.5, 8.0, 3]
[[sweep.parameter]]
path = "imperfection.angle_deg"
linspace = [0.0, 180.0, 3]
[evaluate]
mode = "ramp"
passive = true
traces = 1
"""

MC_STUDY = """
[study]
name = "small_mc"
seed = 3
[model]
nodes = 15
[load]
end_N = 5000.0
ramp_rate_N_per_s = 4000.0
[sweep]
method = "monte_carlo"
samples = 12
[[sweep.parameter]]
path = "model.support_A.k_p_y"      # relative_std 1: some samples negative, i.e. failed
distribution = "normal"
relative_std = 1.0
[[sweep.parameter]]
path = "imperfection.force_N"
distribution = "uniform"
low = 0.5
high = 4.0
[evaluate]
mode = "ramp"
passive = false
traces = 1
trace_selection = "worst"
"""

OPT_STUDY = """
[study]
name = "small_opt"
seed = 1
[model]
nodes = 15
[optimize]
algorithm = "LN_BOBYQA"
objective = "eigen"
max_evaluations = 5
seed = 1
[[optimize.variable]]
path = "controller.q.q1_y"
tie = ["controller.q.q1_z"]
low = 1e10
high = 1e14
"""

EIGEN_STUDY = """
[study]
name = "small_eigen"
seed = 1
[model]
nodes = 15
[sweep]
method = "grid"
[[sweep.parameter]]
path = "controller.q.q1_y"
logspace = [1e10, 1e12, 3]
tie = ["controller.q.q1_z"]
[evaluate]
mode = "eigen"
traces = 0
"""


KR_GRID_STUDY = """
[study]
name = "small_kr_grid"
seed = 1
[model]
nodes = 15
[load]
end_N = 5000.0
ramp_rate_N_per_s = 4000.0
[sweep]
method = "grid"
[[sweep.parameter]]
path = "model.support_A.k_r_y"          # four springs, one value: F_cr moves with it
tie = ["model.support_A.k_r_z", "model.support_B.k_r_y", "model.support_B.k_r_z"]
logspace = [20.0, 200.0, 4]             # 20, 43.09, 92.83, 200
[[sweep.parameter]]
path = "imperfection.force_N"
values = [1.0, 4.0]
[evaluate]
mode = "ramp"
passive = true
traces = 1
"""

KR_MC_STUDY = """
[study]
name = "small_kr_mc"
seed = 2
[model]
nodes = 15
[load]
end_N = 5000.0
ramp_rate_N_per_s = 4000.0
[sweep]
method = "latin_hypercube"
samples = 8
[[sweep.parameter]]
path = "model.support_A.k_r_y"
tie = ["model.support_A.k_r_z", "model.support_B.k_r_y", "model.support_B.k_r_z"]
distribution = "uniform"
low = 20.0
high = 2000.0
[[sweep.parameter]]
path = "imperfection.force_N"
distribution = "uniform"
low = 0.5
high = 4.0
[evaluate]
mode = "ramp"
passive = false
traces = 0
"""

HELD_STUDY = """
[study]
name = "small_held"
seed = 1
[model]
nodes = 15
[load]
ramp_rate_N_per_s = 4000.0
[sweep]
method = "grid"
[[sweep.parameter]]
path = "load.end_N"                     # 3600 N: the ramp ends before the deflection limit
values = [3600.0, 5000.0]
[evaluate]
mode = "ramp"
passive = false
traces = 1
"""

APPLIES_STUDY = """
[study]
name = "small_applies"
seed = 1
[model]
nodes = 15
[sweep]
method = "grid"
[[sweep.parameter]]
path = "model.support_A.k_r_y"
tie = ["model.support_B.k_r_y"]
values = [20.0, 200.0]
applies_to = "{applies_to}"
[evaluate]
mode = "eigen"
traces = 0
"""


def _add_optimization(path, variable_names, objective, F_max, status, capacity):
    """Add /optimization to an existing results file exactly as results.v2.json lays it out
    (every group, dataset and attribute, with its dtype, shape, fill, units, description),
    then write len(objective) evaluations and the best design."""
    schema = json.loads(SCHEMA.read_text())
    dims = {"n_optimization_capacity": capacity, "n_optimization_variables": len(variable_names)}
    dtypes = {"float64": "<f8", "int64": "<i8", "int32": "<i4", "uint64": "<u8", "uint8": "u1"}

    def fill_of(obj):
        f = obj.get("fill")
        if obj["dtype"].startswith("string"):
            return (f or "").encode()
        if obj["dtype"] == "float64":
            return np.nan if f in (None, "NaN") else float(f)
        return 0 if f is None else f

    def np_dtype(name):
        return f"S{name[len('string'):]}" if name.startswith("string") else dtypes[name]

    with h5py.File(path, "r+") as f:
        f.attrs["study_kind"] = np.bytes_("optimization")
        for obj in schema["objects"]:
            p = obj["path"]
            if not p.startswith("/optimization"):
                continue
            if obj["kind"] == "group":
                node = f.create_group(p)
            else:
                shape = tuple(dims[d] if isinstance(d, str) else d for d in obj["shape"])
                node = f.create_dataset(p, shape=shape, dtype=np_dtype(obj["dtype"]),
                                        fillvalue=fill_of(obj))
                node[...] = fill_of(obj)
                if "units" in obj:
                    node.attrs["units"] = np.bytes_(obj["units"])
            node.attrs["description"] = np.bytes_(obj["description"])
            for a in obj.get("attributes", []):
                node.attrs.create(a["name"], a.get("fill", 0), dtype=np_dtype(a["dtype"]))
        h = f["/optimization/history"]
        n = len(objective)
        h["variable_names"][...] = [v.encode() for v in variable_names]
        rng = np.random.default_rng(5)
        h["variables"][:n] = 10.0 ** rng.uniform(10, 14, (n, len(variable_names)))
        h["objective"][:n] = objective
        h["F_max_N"][:n] = F_max
        h["status"][:n] = [s.encode() for s in status]
        h["time_s"][:n] = 0.5
        h.attrs["length"] = np.int64(n)
        okm = np.array([s == "ok" for s in status]) & np.isfinite(objective)
        i = int(np.flatnonzero(okm)[np.argmin(np.asarray(objective)[okm])])
        b = f["/optimization/best"]
        b["variables"][...] = h["variables"][i]
        b["objective"][()] = objective[i]
        b["F_max_N"][()] = F_max[i]
        b["F_max_confirmed_N"][()] = F_max[i] - 3.0
    return i


HISTORY_OBJECTIVE = np.array([-3500.0, -3710.0, np.nan, -3600.0, -4006.0, -3990.0, -4100.0, -2000.0])
HISTORY_STATUS = ["ok", "ok", "error", "ok", "ok", "ok", "ok", "ok"]


@pytest.fixture(scope="session")
def files(tmp_path_factory):
    d = tmp_path_factory.mktemp("results")
    paper_study = _fast_paper_study(d)
    (d / "grid.toml").write_text(GRID_STUDY)
    (d / "mc.toml").write_text(MC_STUDY)
    (d / "eigen.toml").write_text(EIGEN_STUDY)
    out = {k: d / f"{k}.h5" for k in ("paper", "sim", "grid", "mc", "eigen")}
    _engine("run", paper_study, "-o", out["paper"], "--quiet", "--threads", 1)
    _engine("simulate", paper_study, "-o", out["sim"])
    _engine("run", d / "grid.toml", "-o", out["grid"], "--quiet", "--threads", 2)
    _engine("run", d / "mc.toml", "-o", out["mc"], "--quiet", "--threads", 2, ok_codes=(1,))
    # the same sweep on the quasi-random Sobol points
    (d / "sobol.toml").write_text(MC_STUDY.replace('method = "monte_carlo"', 'method = "sobol_sequence"'))
    out["sobol"] = d / "sobol.h5"
    _engine("run", d / "sobol.toml", "-o", out["sobol"], "--quiet", "--threads", 2, ok_codes=(0, 1))
    _engine("run", d / "eigen.toml", "-o", out["eigen"], "--quiet", "--threads", 2)
    # Morris screening of the same two parameters: 6 trajectories of 3 rows, all three outputs
    (d / "morris.toml").write_text(MC_STUDY.replace('method = "monte_carlo"', 'method = "morris"')
                                   .replace("samples = 12", "samples = 6\nbootstrap = 200")
                                   .replace('mode = "ramp"\npassive = false', 'mode = "both"\npassive = true'))
    out["morris"] = d / "morris.h5"
    _engine("run", d / "morris.toml", "-o", out["morris"], "--quiet", "--threads", 2, ok_codes=(0, 1))
    for key, text in (("kr_grid", KR_GRID_STUDY), ("kr_mc", KR_MC_STUDY), ("held", HELD_STUDY),
                      *((f"applies_{a}", APPLIES_STUDY.replace("{applies_to}", a))
                        for a in ("truth", "design", "both"))):
        (d / f"{key}.toml").write_text(text)
        out[key] = d / f"{key}.h5"
        _engine("run", d / f"{key}.toml", "-o", out[key], "--quiet", "--threads", 2)

    # the same results as schema v2 writes them: the normal end of a ramp renamed
    out["held_v2"] = d / "held_v2.h5"
    shutil.copy(out["held"], out["held_v2"])
    with h5py.File(out["held_v2"], "r+") as f:
        f.attrs["schema_version"] = np.int64(2)
        o = f["samples/ramp_outcome"]
        o[...] = [b"deflection_limit_reached" if v == b"failed_deflection" else v for v in o[:]]

    out["opt"] = d / "opt.h5"
    shutil.copy(out["paper"], out["opt"])
    F_max = -HISTORY_OBJECTIVE
    out["opt_best"] = _add_optimization(out["opt"], ["controller.q.q1_y", "controller.q.integral_q1_y"],
                                        HISTORY_OBJECTIVE, F_max, HISTORY_STATUS, capacity=20)

    out["bad_version"] = d / "bad_version.h5"
    shutil.copy(out["sim"], out["bad_version"])
    with h5py.File(out["bad_version"], "r+") as f:
        f.attrs["schema_version"] = np.int64(3)
    out["missing"] = d / "missing.h5"
    shutil.copy(out["grid"], out["missing"])
    with h5py.File(out["missing"], "r+") as f:
        del f["/samples/F_max_N"]
    out["dir"] = d
    return out


# ----------------------------------------------------------------------------- helpers


def png_size(path):
    data = Path(path).read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", f"{path} is not a PNG"
    assert data[12:16] == b"IHDR"
    return struct.unpack(">II", data[16:24])


def expected_px(size):
    return (round(size[0] * plot.DPI), round(size[1] * plot.DPI))


def by_gid(ax, gid):
    artists = [*ax.lines, *ax.collections, *ax.patches, *ax.texts]
    return [a for a in artists if a.get_gid() == gid]


def legend_texts(ax):
    """The legend's entries and its note lines (the legend title)."""
    leg = ax.get_legend()
    if not leg:
        return []
    notes = leg.get_title().get_text()
    return [t.get_text() for t in leg.get_texts()] + (notes.split("\n") if notes else [])


class Run:
    def __init__(self, returncode, stdout, stderr):
        self.returncode, self.stdout, self.stderr = returncode, stdout, stderr


def run_cli(*args, env=None):
    """plot.py as a separate process (interpreter selection, startup, one-line errors)."""
    cmd = [sys.executable, str(PLOT), *map(str, args)]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=120,
                          env={**os.environ, **(env or {})})


@pytest.fixture
def cli(capsys):
    """plot.py's main() in this process (fast); returns exit code, stdout, stderr."""
    def call(*args):
        capsys.readouterr()
        rc = plot.main([str(a) for a in args])
        out, err = capsys.readouterr()
        return Run(rc, out, err)
    return call


def F_grid_column(path, j):
    with h5py.File(path, "r") as f:
        return f["samples/parameters"][:, j]


def results(path):
    return plot.Results(path)


def samples(path, name):
    with h5py.File(path, "r") as f:
        s = f["samples"]
        done = s["completed"][:] == 1
        return s[name][:], done & (s["status"][:] == b"ok"), done & (s["status"][:] == b"error")


# ----------------------------------------------------------------------------- trajectory


@pytest.mark.parametrize("key", ["paper", "sim"])
def test_trajectory_figure(files, key):
    with results(files[key]) as res:
        fig = plot.plot_trajectory(res)
        F_cr = float(res.read("/samples/F_cr_N")[0])
        F_adm = float(res.read("/samples/F_adm_passive_N")[0])
        F_max = float(res.read("/samples/F_max_N")[0])
        F_eig = float(res.read("/samples/F_max_eigen_N")[0])
        adm = res.admissible_deflection
    ax, bx = fig.axes[:2]
    assert ax.get_xlabel() == r"axial load $F_x$ [N]"
    assert "[mm]" in ax.get_ylabel() and "sqrt" in ax.get_ylabel()
    assert bx.get_xlabel().endswith("$v_c$ [mm]") and bx.get_ylabel().endswith("$w_c$ [mm]")
    assert "paper_baseline" in fig._suptitle.get_text()
    for a in (ax, bx):   # one passive and one controlled series in each panel
        assert len(by_gid(a, "passive")) == 1 and len(by_gid(a, "controlled")) == 1
    for gid, value in (("F_cr", F_cr), ("F_adm", F_adm), ("F_max", F_max)):
        (line,) = by_gid(ax, gid)
        assert np.allclose(line.get_xdata(), value), gid
        assert f"{value:.0f} N" in line.get_label()
    (adm_line,) = by_gid(ax, "admissible")
    assert np.allclose(adm_line.get_ydata(), adm * 1e3)
    # F_max_eigen only where the study evaluated it (run: both; simulate: ramp only)
    assert len(by_gid(ax, "F_max_eigen")) == (1 if np.isfinite(F_eig) else 0)
    assert np.isfinite(F_eig) == (key == "paper")
    # the passive trace ends at the admissible deflection near F_adm
    (passive,) = by_gid(ax, "passive")
    assert passive.get_xdata()[-1] == pytest.approx(F_adm, abs=2.0)


def test_trajectory_cli_png(files, tmp_path):
    r = run_cli("trajectory", files["paper"], "--out", tmp_path)
    assert r.returncode == 0, r.stderr
    out = tmp_path / "paper_trajectory.png"
    assert r.stdout.strip() == str(out)
    assert png_size(out) == expected_px(plot.SIZE_WIDE)


def test_trajectory_default_next_to_file(files, cli):
    r = cli("trajectory", files["sim"])
    assert r.returncode == 0, r.stderr
    assert png_size(files["dir"] / "sim_trajectory.png") == expected_px(plot.SIZE_WIDE)


def test_trajectory_unknown_sample(files, tmp_path, cli):
    r = cli("trajectory", files["grid"], "--sample", 7, "--out", tmp_path)
    assert r.returncode == 2
    assert "sample 7 has no trace" in r.stderr and "traced samples: 0" in r.stderr
    assert r.stderr.count("\n") == 1


# ----------------------------------------------------------------------------- fmax-vs


def test_fmax_vs_grid_log_axis(files, tmp_path, cli):
    with results(files["grid"]) as res:
        fig = plot.plot_fmax_vs(res, "imperfection.force_N")
    ax = fig.axes[0]
    assert ax.get_xscale() == "log"                      # 0.5, 2, 8: logspaced
    assert ax.get_xlabel() == "imperfection.force_N [N]"
    assert ax.get_ylabel() == r"$F_\mathrm{max}$, $F_\mathrm{adm}$ [N]"
    F, ok, _ = samples(files["grid"], "F_max_N")
    adm, _, _ = samples(files["grid"], "F_adm_passive_N")
    force, angle = F_grid_column(files["grid"], 0), F_grid_column(files["grid"], 1)
    # one line per angle (the other grid parameter), one point per force, no band
    lines = by_gid(ax, "line_ramp")
    passive = by_gid(ax, "F_adm_passive")   # the passive beam's load at the admissible deflection
    assert len(lines) == len(passive) == 3 and ok.sum() == 9
    for line, p_line, a in zip(lines, passive, np.unique(angle)):
        m = ok & (angle == a)
        order = np.argsort(force[m])
        assert line.get_label() == f"imperfection.angle_deg = {a:g} degree"
        assert list(line.get_xdata()) == pytest.approx(list(force[m][order]))
        assert list(line.get_ydata()) == pytest.approx(list(F[m][order]))
        assert list(p_line.get_ydata()) == pytest.approx(list(adm[m][order]))
    assert by_gid(ax, "band_ramp") == [] and by_gid(ax, "error") == []
    # second axis in units of F_cr: the imperfection does not change it
    sec = [c for c in ax.child_axes]
    assert len(sec) == 1 and "F_\\mathrm{cr}" in sec[0].get_ylabel() and "every sample" in sec[0].get_ylabel()
    r = cli("fmax-vs", files["grid"], "imperfection.force_N", "--out", tmp_path)
    assert r.returncode == 0, r.stderr
    assert png_size(tmp_path / "grid_fmax-vs_imperfection.force_N.png") == expected_px(plot.SIZE_SINGLE)


def test_fmax_vs_failed_samples_shown(files):
    F, ok, err = samples(files["mc"], "F_max_N")
    assert err.sum() >= 1, "the Monte Carlo study should have failed samples"
    with results(files["mc"]) as res:
        fig = plot.plot_fmax_vs(res, "model.support_A.k_p_y")
    ax = fig.axes[0]
    assert ax.get_xscale() == "linear"
    (pts,) = by_gid(ax, "samples_ramp")
    assert pts.get_offsets().shape[0] == ok.sum()
    (failed,) = by_gid(ax, "error")
    assert failed.get_offsets().shape[0] == err.sum()
    assert by_gid(ax, "F_adm_passive") == []              # passive = false in this study
    assert f"evaluation error (status error): {err.sum()}" in legend_texts(ax)
    # failed samples lie inside the visible x range
    lo, hi = ax.get_xlim()
    assert np.all((failed.get_offsets()[:, 0] >= lo) & (failed.get_offsets()[:, 0] <= hi))


def test_fmax_vs_ignores_rows_not_completed(files, tmp_path):
    partial = tmp_path / "partial.h5"
    shutil.copy(files["grid"], partial)
    with h5py.File(partial, "r+") as f:        # as if the run had been killed after 6 rows
        f["samples/completed"][:3] = 0
    with results(partial) as res:
        fig = plot.plot_fmax_vs(res, "imperfection.angle_deg")
    ax = fig.axes[0]
    assert sum(len(line.get_xdata()) for line in by_gid(ax, "line_ramp")) == 6
    assert "not completed (ignored): 3 rows" in legend_texts(ax)


def test_fmax_hist_both_quantities(files):
    with results(files["paper"]) as res:   # a single run: one point per quantity
        fig = plot.plot_fmax_hist(res, quantity="both")
    hx, cx = fig.axes[:2]
    assert len(by_gid(cx, "ecdf_ramp")) == 1 and len(by_gid(cx, "ecdf_eigen")) == 1


def test_fmax_vs_quantities(files):
    with results(files["paper"]) as res:   # evaluate = both
        assert plot.resolve_quantities(res, "auto") == ["ramp"]
        assert plot.resolve_quantities(res, "both") == ["ramp", "eigen"]
    with results(files["eigen"]) as res:   # evaluate = eigen: auto picks F_max_eigen_N
        fig = plot.plot_fmax_vs(res, "controller.q.q1_y")
        ax = fig.axes[0]
        assert len(by_gid(ax, "line_eigen")) == 1 and by_gid(ax, "line_ramp") == []
        assert ax.get_ylabel() == r"$F_\mathrm{max,eigen}$ [N]"
        assert ax.get_xscale() == "log"
        with pytest.raises(plot.PlotError, match="F_max_N was not evaluated"):
            plot.plot_fmax_vs(res, "controller.q.q1_y", quantity="ramp")


def test_fmax_vs_unknown_parameter(files, tmp_path):
    r = run_cli("fmax-vs", files["grid"], "model.nodes", "--out", tmp_path)
    assert r.returncode == 2
    assert r.stderr.count("\n") == 1 and "Traceback" not in r.stderr
    assert "'model.nodes' was not varied" in r.stderr
    assert "imperfection.force_N, imperfection.angle_deg" in r.stderr
    assert not list(tmp_path.iterdir())


# ----------------------------------------------------------------------------- fmax-map


def test_fmax_map_grid(files, tmp_path, cli):
    with results(files["grid"]) as res:
        fig = plot.plot_fmax_map(res, "imperfection.force_N", "imperfection.angle_deg")
    ax = fig.axes[0]
    assert ax.get_xscale() == "log" and ax.get_yscale() == "linear"
    assert ax.get_xlabel() == "imperfection.force_N [N]"
    assert ax.get_ylabel() == "imperfection.angle_deg [degree]"
    (mesh,) = by_gid(ax, "map")
    Z = mesh.get_array()
    assert Z.size == 9 and not np.ma.is_masked(Z)
    F, ok, _ = samples(files["grid"], "F_max_N")
    assert sorted(np.asarray(Z).ravel()) == pytest.approx(sorted(F[ok]))
    assert len(by_gid(ax, "cell_value")) == 9
    assert mesh.colorbar.ax.get_ylabel() == r"$F_\mathrm{max}$ [N]"
    r = cli("fmax-map", files["grid"], "imperfection.force_N", "imperfection.angle_deg",
                "--out", tmp_path)
    assert r.returncode == 0, r.stderr
    out = tmp_path / "grid_fmax-map_imperfection.force_N_imperfection.angle_deg.png"
    assert png_size(out) == expected_px(plot.SIZE_SINGLE)


def test_fmax_map_unknown_parameter(files, cli):
    r = cli("fmax-map", files["grid"], "imperfection.force_N", "load.end_N")
    assert r.returncode == 2 and "'load.end_N' was not varied" in r.stderr


# ----------------------------------------------------------------------------- fmax-hist


def test_fmax_hist(files, tmp_path, cli):
    F, ok, err = samples(files["mc"], "F_max_N")
    with h5py.File(files["mc"], "r") as f:
        levels = f["summary/F_max_N/quantile_levels"][:]
        quantiles = f["summary/F_max_N/quantiles"][:]
    with results(files["mc"]) as res:
        fig = plot.plot_fmax_hist(res)
    hx, cx = fig.axes[:2]
    assert hx.get_xlabel() == cx.get_xlabel() == r"$F_\mathrm{max}$ [N]"
    assert hx.get_ylabel() == "samples per bin [-]" and cx.get_ylabel() == "empirical CDF [-]"
    bars = by_gid(hx, "hist_ramp")
    assert sum(b.get_height() for b in bars) == ok.sum()
    (ecdf,) = by_gid(cx, "ecdf_ramp")
    assert ecdf.get_ydata()[-1] == pytest.approx(1.0)
    (marks,) = by_gid(cx, "summary_quantiles_ramp")
    assert np.allclose(marks.get_xdata(), quantiles) and np.allclose(marks.get_ydata(), levels)
    assert len(by_gid(hx, "quantile_ramp")) == len(levels)
    assert f"evaluation error (status error, not in histogram): {err.sum()}" in legend_texts(hx)
    r = cli("fmax-hist", files["mc"], "--out", tmp_path)
    assert r.returncode == 0, r.stderr
    assert png_size(tmp_path / "mc_fmax-hist.png") == expected_px(plot.SIZE_WIDE)


# ----------------------------------------------------------------------------- sensitivity


def fisher_interval(rho, n):
    """The 95 % Spearman interval written out here (Fisher z, se = sqrt(1.06 / (n - 3)); rho =
    +-1 gives [rho, rho], as tanh(+-inf) does)."""
    half = 1.959964 * np.sqrt(1.06 / (np.asarray(n, dtype=float) - 3))
    with np.errstate(divide="ignore"):
        z = np.arctanh(rho)
    return np.tanh(z - half), np.tanh(z + half)


def band_extent(patch):
    """(x0, x1) of an axvspan in data coordinates (a Polygon before matplotlib 3.9, then a
    Rectangle)."""
    if hasattr(patch, "get_width"):
        return patch.get_x(), patch.get_x() + patch.get_width()
    xs = np.asarray(patch.get_xy())[:, 0]
    return xs.min(), xs.max()


def check_sensitivity_intervals(ax, rho, low, high, n):
    """The figure's error bars are the intervals (low, high), in the bars' order, and the band
    is the noise level of n rows, with their legend entries."""
    order = np.argsort(-np.abs(rho), kind="stable")
    (segments,) = by_gid(ax, "interval_ramp")
    ends = np.array([[seg[0][0], seg[1][0]] for seg in segments.get_segments()])
    assert ends[:, 0] == pytest.approx(list(low[order]), abs=1e-12)
    assert ends[:, 1] == pytest.approx(list(high[order]), abs=1e-12)
    level = np.tanh(1.959964 * np.sqrt(1.06 / (n - 3)))
    (band,) = by_gid(ax, f"noise_band_{n}")
    assert band_extent(band) == pytest.approx((-level, level), abs=1e-12)
    texts = legend_texts(ax)
    assert f"95 % interval (Fisher z, n = {n})" in texts
    assert f"|rho| < {level:.2f}: not distinguishable from 0" in texts


def test_sensitivity(files, tmp_path, cli):
    with h5py.File(files["mc"], "r") as f:
        rho = f["summary/spearman_F_max"][:]
        ci = f["summary/spearman_F_max_ci"][:]
        n = f["summary/spearman_F_max_n"][:]
        count = int(f["summary/F_max_N/count"][()])
        names = [n.decode() for n in f["samples/parameter_names"][:]]
    with results(files["mc"]) as res:
        fig = plot.plot_sensitivity(res)
    ax = fig.axes[0]
    assert ax.get_xlabel() == "Spearman rank correlation with F_max [-]"
    bars = ax.containers[0]
    assert len(bars) == len(names) == 2
    widths = [b.get_width() for b in bars]
    order = np.argsort(-np.abs(rho), kind="stable")
    assert widths == pytest.approx(list(rho[order]))
    assert [t.get_text() for t in ax.get_yticklabels()] == [names[i] for i in order]
    # every parameter is finite in every row: each coefficient is over the ok rows with a value
    assert list(n) == [count, count] and count >= 4
    check_sensitivity_intervals(ax, rho, ci[:, 0], ci[:, 1], count)
    r = cli("sensitivity", files["mc"], "--out", tmp_path)
    assert r.returncode == 0, r.stderr
    assert png_size(tmp_path / "mc_sensitivity.png") == expected_px(plot.SIZE_SINGLE)


def test_morris(files, tmp_path, cli):
    """plot.py morris: per output with counted effects an axes of sigma against mu* of every
    parameter (the points, labels and mu* intervals of /summary/morris)."""
    with h5py.File(files["morris"], "r") as f:
        assert f.attrs["study_kind"] == b"morris"
        names = [n.decode() for n in f["samples/parameter_names"][:]]
        stored = {q: {k: f[f"summary/morris/{q}/{k}"][:] for k in ("mu_star", "sigma", "count", "mu_star_ci")}
                  for q in ("F_max_N", "F_max_eigen_N", "F_adm_passive_N")}
        trajectories = int(f["summary/morris/trajectories"][()])
    assert trajectories == 6
    evaluated = [q for q, v in stored.items() if (v["count"] > 0).any()]
    assert evaluated == ["F_max_N", "F_max_eigen_N", "F_adm_passive_N"]  # mode both + passive
    with results(files["morris"]) as res:
        fig = plot.plot_morris(res)
    assert len(fig.axes) == 3
    for ax, q in zip(fig.axes, evaluated):
        v = stored[q]
        have = np.isfinite(v["mu_star"])
        (points,) = by_gid(ax, f"points_{q}")
        assert list(points.get_xdata()) == pytest.approx(list(v["mu_star"][have]))
        assert list(points.get_ydata()) == pytest.approx(list(np.nan_to_num(v["sigma"][have])))
        by_mu_star = sorted(np.flatnonzero(have), key=lambda j: (v["mu_star"][j], j))
        assert [t.get_text() for t in by_gid(ax, "label")] == [names[j] for j in by_mu_star]
        assert [t.xy for t in by_gid(ax, "label")] == [(v["mu_star"][j], np.nan_to_num(v["sigma"][j])) for j in by_mu_star]
        ci = have & np.isfinite(v["mu_star_ci"][:, 0])
        (bars,) = by_gid(ax, f"interval_{q}")
        ends = sorted(x for seg in bars.get_segments() for x in (seg[0][0], seg[1][0]))
        assert ends == pytest.approx(sorted([*v["mu_star_ci"][ci, 0], *v["mu_star_ci"][ci, 1]]))
        assert ax.get_xlabel().startswith("mu* of ")
        assert "95 % interval of mu* (bootstrap, 200 resamples)" in legend_texts(ax)
    r = cli("morris", files["morris"], "--out", tmp_path)
    assert r.returncode == 0, r.stderr
    assert [Path(p).name for p in r.stdout.split()] == ["morris_morris.png"]
    with results(files["morris"]) as res:
        assert ("morris", {}) in plot.plan_all(res)
    # a study that is not morris has no /summary/morris: one line, exit 2
    r = cli("morris", files["mc"], "--out", tmp_path)
    assert r.returncode == 2
    assert "group /summary/morris is missing (only morris studies have it; study_kind monte_carlo)" in r.stderr


def test_stored_spearman_and_interval_agree_with_scipy(files):
    """buckle's /summary against scipy.stats.spearmanr of the file's own rows and the interval
    formula."""
    scipy_stats = pytest.importorskip("scipy.stats")
    F, ok, _ = samples(files["mc"], "F_max_N")
    with h5py.File(files["mc"], "r") as f:
        P = f["samples/parameters"][:]
        rho = f["summary/spearman_F_max"][:]
        ci = f["summary/spearman_F_max_ci"][:]
        n = f["summary/spearman_F_max_n"][:]
    use = ok & np.isfinite(F)
    for j in range(P.shape[1]):
        expected = scipy_stats.spearmanr(P[use, j], F[use]).correlation
        assert rho[j] == pytest.approx(expected, abs=1e-12)
        assert n[j] == use.sum()
        assert ci[j] == pytest.approx(list(fisher_interval(expected, use.sum())), abs=1e-12)
    # the script's own interval (for files without the datasets) is the same
    low, high = plot.spearman_interval(rho, n)
    assert low == pytest.approx(list(ci[:, 0]), abs=1e-15) and high == pytest.approx(list(ci[:, 1]), abs=1e-15)


def test_spearman_interval_edge_cases():
    low, high = plot.spearman_interval([0.5, np.nan, 1.0, -1.0, 0.5, 0.0], [3, 50, 10, 10, 4, 50])
    assert np.isnan(low[0]) and np.isnan(high[0])          # n < 4
    assert np.isnan(low[1]) and np.isnan(high[1])          # rho undefined
    assert (low[2], high[2]) == (1.0, 1.0) and (low[3], high[3]) == (-1.0, -1.0)
    assert (low[4], high[4]) == pytest.approx(fisher_interval(0.5, 4))
    assert (low[5], high[5]) == pytest.approx((-plot.spearman_noise_level(50), plot.spearman_noise_level(50)))
    assert plot.spearman_noise_level(50) == pytest.approx(0.28612618838388254, abs=1e-15)
    assert np.isnan(plot.spearman_noise_level(3))


def test_sensitivity_without_stored_intervals(files, tmp_path):
    """A file without /summary/spearman_*_ci and _n (version 1; also a version 2 file with them
    deleted, which check-results rejects but the plot still reads): the interval from rho and
    /summary/<quantity>/count."""
    early = tmp_path / "without_intervals.h5"
    shutil.copy(files["mc"], early)
    with h5py.File(early, "r+") as f:
        for q in ("F_max", "F_max_eigen"):
            del f[f"summary/spearman_{q}_ci"], f[f"summary/spearman_{q}_n"]
        rho = f["summary/spearman_F_max"][:]
        count = int(f["summary/F_max_N/count"][()])
    assert "spearman_F_max_ci: dataset is missing" in _engine("check-results", early, ok_codes=(2,)).stdout
    with results(early) as res:
        fig = plot.plot_sensitivity(res)
    low, high = fisher_interval(rho, count)
    check_sensitivity_intervals(fig.axes[0], rho, low, high, count)
    # a version 1 file (tests/data/results_v1, written by buckle 7749719)
    v1 = ROOT / "tests" / "data" / "results_v1" / "grid.h5"
    with h5py.File(v1, "r") as f:
        assert "spearman_F_max_ci" not in f["summary"]
        rho = f["summary/spearman_F_max"][:]
        count = int(f["summary/F_max_N/count"][()])
    with results(v1) as res:
        fig = plot.plot_sensitivity(res, "ramp")
    low, high = fisher_interval(rho, count)
    check_sensitivity_intervals(fig.axes[0], rho, low, high, count)


def test_sensitivity_needs_parameters(files, cli):
    r = cli("sensitivity", files["paper"])
    assert r.returncode == 2 and "no varied parameters" in r.stderr


# ----------------------------------------------------------------------------- history


def test_optimization_test_file_is_valid(files):
    """The hand-made /optimization file passes the engine's own schema check."""
    r = _engine("check-results", files["opt"])
    assert "optimization" in r.stdout


def test_history(files, tmp_path, cli):
    with results(files["opt"]) as res:
        fig = plot.plot_history(res)
    ax, fx = fig.axes[:2]
    assert fx.get_xlabel() == "evaluation [-]" and fx.get_ylabel() == r"$F_\mathrm{max}$ [N]"
    assert ax.get_ylabel().startswith("objective")
    ok = np.array([s == "ok" for s in HISTORY_STATUS])
    (obj,) = by_gid(ax, "objective")
    assert len(obj.get_xdata()) == ok.sum()
    (best,) = by_gid(ax, "best_so_far")
    expected = np.fmin.accumulate(np.where(ok, HISTORY_OBJECTIVE, np.inf))
    assert np.allclose(best.get_ydata(), expected)        # minimised (inferred from /best)
    assert "minimum" in best.get_label()
    (failed,) = by_gid(ax, "error")
    assert failed.get_offsets()[:, 0].tolist() == [3.0]   # evaluation 3 failed
    (confirmed,) = by_gid(fx, "F_max_confirmed")
    assert np.allclose(confirmed.get_ydata(), -HISTORY_OBJECTIVE[files["opt_best"]] - 3.0)
    r = cli("history", files["opt"], "--out", tmp_path)
    assert r.returncode == 0, r.stderr
    assert png_size(tmp_path / "opt_history.png") == expected_px(plot.SIZE_TALL)


def test_history_of_buckle_optimize(files, tmp_path, cli):
    help_ = subprocess.run([_buckle(), "--help"], capture_output=True, text=True).stdout
    if "optimize" not in help_:
        pytest.skip("this buckle has no optimize command")
    (tmp_path / "opt.toml").write_text(OPT_STUDY)
    _engine("optimize", tmp_path / "opt.toml", "-o", tmp_path / "real_opt.h5", "--quiet", "--threads", 1)
    with h5py.File(tmp_path / "real_opt.h5", "r") as f:
        n = int(f["optimization/history"].attrs["length"])
        objective = f["optimization/history/objective"][:n]
        best = f["optimization/best/objective"][()]
    with results(tmp_path / "real_opt.h5") as res:
        fig = plot.plot_history(res)
    (line,) = by_gid(fig.axes[0], "best_so_far")
    assert len(line.get_ydata()) == n
    assert line.get_ydata()[-1] == pytest.approx(best)
    if best == np.nanmax(objective) != np.nanmin(objective):
        assert "maximum" in line.get_label()
    # The y axis names the objective and its unit, from the study text in the file.
    assert fig.axes[0].get_ylabel() == r"objective: $F_\mathrm{max,eigen}$ [N]"
    assert fig._suptitle.get_text().endswith("varied: controller design (the design variables) only; "
                                             "the simulated beam is nominal")
    with results(tmp_path / "real_opt.h5") as res:   # ties of [[optimize.variable]]
        assert res.ties() == {"controller.q.q1_y": ["controller.q.q1_z"]}
    r = cli("all", tmp_path / "real_opt.h5", "--out", tmp_path / "figs")
    assert r.returncode == 0, r.stderr
    assert "real_opt_history.png" in [Path(p).name for p in r.stdout.split()]


def test_history_needs_optimization(files, cli):
    r = cli("history", files["grid"])
    assert r.returncode == 2 and "/optimization is missing" in r.stderr


# ----------------------------------------------------------------------------- all


@pytest.mark.parametrize("key, expected", [
    ("paper", ["paper_trajectory.png"]),
    ("grid", ["grid_fmax-vs_imperfection.force_N.png", "grid_fmax-vs_imperfection.angle_deg.png",
              "grid_fmax-map_imperfection.force_N_imperfection.angle_deg.png",
              "grid_trajectory_sample0.png"]),
    ("mc", ["mc_fmax-hist.png", "mc_sensitivity.png", "mc_fmax-vs_model.support_A.k_p_y.png",
            "mc_fmax-vs_imperfection.force_N.png", "mc_trajectory_sample{worst}.png"]),
    ("eigen", ["eigen_fmax-vs_controller.q.q1_y.png"]),
    ("opt", ["opt_history.png", "opt_trajectory.png"]),
])
def test_all(files, tmp_path, key, expected, cli):
    if key == "mc":
        F, ok, _ = samples(files["mc"], "F_max_N")
        with h5py.File(files["mc"], "r") as f:
            idx = f["samples/index"][:]
        worst = int(idx[ok][np.argmin(F[ok])])
        expected = [e.format(worst=worst) for e in expected]
    r = cli("all", files[key], "--out", tmp_path)
    assert r.returncode == 0, r.stderr
    assert [Path(p).name for p in r.stdout.split()] == expected
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(expected)
    for name in expected:
        w, h = png_size(tmp_path / name)
        assert w > 500 and h > 500


# ----------------------------------------------------------------------------- formats, determinism


@pytest.mark.parametrize("fmt, magic", [("png", b"\x89PNG"), ("pdf", b"%PDF"), ("svg", b"<?xml")])
def test_formats_deterministic_without_metadata(files, tmp_path, fmt, magic, cli):
    a, b = tmp_path / "a", tmp_path / "b"
    for d in (a, b):
        r = cli("fmax-hist", files["mc"], "--format", fmt, "--out", d)
        assert r.returncode == 0, r.stderr
    data = (a / f"mc_fmax-hist.{fmt}").read_bytes()
    assert data.startswith(magic)
    assert data == (b / f"mc_fmax-hist.{fmt}").read_bytes()
    assert b"Matplotlib" not in data and b"matplotlib.org" not in data
    assert b"CreationDate" not in data and b"<dc:date>" not in data


def test_png_same_in_a_fresh_process(files, tmp_path, cli):
    assert cli("fmax-vs", files["mc"], "imperfection.force_N", "--out", tmp_path / "a").returncode == 0
    r = run_cli("fmax-vs", files["mc"], "imperfection.force_N", "--out", tmp_path / "b")
    assert r.returncode == 0, r.stderr
    name = "mc_fmax-vs_imperfection.force_N.png"
    assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes()


def test_user_matplotlibrc_is_ignored(files, tmp_path):
    rc = tmp_path / "rc"
    rc.mkdir()
    (rc / "matplotlibrc").write_text("figure.figsize: 3, 2\nsavefig.dpi: 40\nfont.size: 30\n")
    r = run_cli("sensitivity", files["mc"], "--out", tmp_path, env={"MPLCONFIGDIR": str(rc)})
    assert r.returncode == 0, r.stderr
    assert png_size(tmp_path / "mc_sensitivity.png") == expected_px(plot.SIZE_SINGLE)


# ----------------------------------------------------------------------------- errors


def test_wrong_schema_version(files):
    r = run_cli("trajectory", files["bad_version"])
    assert r.returncode == 2
    assert r.stderr.count("\n") == 1 and "Traceback" not in r.stderr
    assert "schema_version 3 is not supported" in r.stderr


def test_missing_dataset(files, cli):
    r = cli("fmax-vs", files["missing"], "imperfection.force_N")
    assert r.returncode == 2
    assert r.stderr.count("\n") == 1 and "Traceback" not in r.stderr
    assert "dataset /samples/F_max_N is missing" in r.stderr


def test_not_a_results_file(tmp_path, cli):
    junk = tmp_path / "junk.h5"
    with h5py.File(junk, "w") as f:
        f["x"] = 1
    r = cli("all", junk)
    assert r.returncode == 2 and "missing root attribute schema_name" in r.stderr
    r = cli("all", tmp_path / "nope.h5")
    assert r.returncode == 2 and "no such file" in r.stderr


# ----------------------------------------------------------------------------- interpreter


def test_reexec_under_an_interpreter_with_h5py(files, tmp_path):
    """Started by an interpreter without h5py/matplotlib (here: site-packages disabled with -S),
    plot.py re-executes itself under /usr/bin/python3 (or $BUCKLE_PYTHON)."""
    if not os.access("/usr/bin/python3", os.X_OK):
        pytest.skip("no /usr/bin/python3")
    r = subprocess.run([sys.executable, "-S", str(PLOT), "sensitivity", str(files["mc"]),
                        "--out", str(tmp_path)], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert png_size(tmp_path / "mc_sensitivity.png") == expected_px(plot.SIZE_SINGLE)


def test_no_interpreter_with_h5py_is_one_line(files):
    r = subprocess.run([sys.executable, "-S", str(PLOT), "all", str(files["mc"])],
                       capture_output=True, text=True, timeout=60,
                       env={**os.environ, "BUCKLE_PLOT_REEXEC": "1"})
    assert r.returncode == 2
    assert r.stderr.count("\n") == 1 and "scripts/setup.sh" in r.stderr


def test_objective_label_names_the_robust_statistic():
    class Stored:
        def __init__(self, text):
            self.text = text

        def read(self, path):
            assert path == "/study_text"
            return self.text.encode()

    label = plot._objective_label
    assert label(Stored('[optimize]\nobjective = "ramp"\n')) == r"objective: ramp $F_\mathrm{max}$ [N]"
    assert label(Stored('[optimize]\nrobust = "quantile"\nquantile = 0.25\ninner_samples = 5\n')) == \
        r"objective: 25 % quantile of $F_\mathrm{max,eigen}$ (5 samples) [N]"
    assert label(Stored('[optimize]\nrobust = "mean"\n')) == r"objective: mean of $F_\mathrm{max,eigen}$ (32 samples) [N]"
    assert label(Stored("not toml [")) == "objective [N]"


# ----------------------------------------------------------------------------- honest figures
# Checks on the matplotlib artists of every plot kind: readable ticks, legends that do not cover
# the data and whose every entry is drawn, titles that say what the varied parameters change,
# no "failed" for the normal end of a ramp.


def _figure(files, kind, key, *args, **kw):
    """The figure of one plot kind, drawn (positions, tick labels). Not cached: use `shared`."""
    builders = {"trajectory": plot.plot_trajectory, "fmax-vs": plot.plot_fmax_vs,
                "fmax-map": plot.plot_fmax_map, "fmax-hist": plot.plot_fmax_hist,
                "sensitivity": plot.plot_sensitivity, "history": plot.plot_history, "morris": plot.plot_morris}
    with results(files[key]) as res:
        fig = builders[kind](res, *args, **kw)
    fig.draw_without_rendering()
    return fig


FIGURES = [   # (plot kind, results file, arguments): every kind, with and without varied parameters
    ("trajectory", "paper", ()), ("trajectory", "kr_grid", ()), ("trajectory", "mc", ()),
    ("trajectory", "held", ()),
    ("fmax-vs", "grid", ("imperfection.force_N",)), ("fmax-vs", "mc", ("model.support_A.k_p_y",)),
    ("fmax-vs", "kr_grid", ("model.support_A.k_r_y",)), ("fmax-vs", "kr_mc", ("model.support_A.k_r_y",)),
    ("fmax-vs", "eigen", ("controller.q.q1_y",)), ("fmax-vs", "held", ("load.end_N",)),
    ("fmax-map", "grid", ("imperfection.force_N", "imperfection.angle_deg")),
    ("fmax-map", "kr_grid", ("model.support_A.k_r_y", "imperfection.force_N")),
    ("fmax-map", "mc", ("model.support_A.k_p_y", "imperfection.force_N")),    # scatter, errors
    ("fmax-hist", "mc", ()), ("fmax-hist", "kr_mc", ()),
    ("sensitivity", "mc", ()), ("sensitivity", "kr_mc", ()),
    ("history", "opt", ()),
    ("morris", "morris", ()),
]
FIGURE_IDS = [f"{k}-{f}" for k, f, _ in FIGURES]
_SHARED = {}


def shared(files, kind, key, args):
    """_figure, made once per pytest run for the checks that only read it."""
    if (kind, key, args) not in _SHARED:
        _SHARED[(kind, key, args)] = _figure(files, kind, key, *args)
    return _SHARED[(kind, key, args)]


def all_axes(fig):
    out = []
    for ax in fig.axes:
        out.extend([ax, *ax.child_axes])
    return out


def _tick_value(text):
    """The number a tick label shows (mathtext 10^k, a x 10^k, unicode minus), None if none."""
    t = text.replace("\u2212", "-").replace("$", "").replace("\\mathdefault", "")
    t = t.replace("{", "").replace("}", "")
    m = re.fullmatch(r"(-?[0-9.]+)\\times10\^(-?\d+)", t)
    if m:
        return float(m.group(1)) * 10.0 ** int(m.group(2))
    m = re.fullmatch(r"(-?)10\^(-?\d+)", t)
    if m:
        return (-1.0 if m.group(1) else 1.0) * 10.0 ** int(m.group(2))
    try:
        return float(t)
    except ValueError:
        return None


def _mantissa_digits(v):
    """Significant digits of a tick value as shown (at most 12)."""
    return len(f"{abs(v):.12e}".split("e")[0].replace(".", "").rstrip("0")) if v else 1


def shown_ticks(axis):
    """(location, text) of the labelled major ticks in the view (after a draw)."""
    lo, hi = sorted(axis.get_view_interval())
    pad = 1e-9 * (hi - lo)
    out = []
    for t in axis.get_majorticklabels():
        loc = t.get_position()[0 if axis.axis_name == "x" else 1]
        if t.get_visible() and t.get_text() and lo - pad <= loc <= hi + pad:
            out.append((loc, t.get_text()))
    return out


def assert_readable_ticks(fig):
    """Every numeric tick label shows its tick's value, as a round number: at most 3
    significant digits, or a multiple of an even tick step that has at most 2 (4108 at steps of
    2). No offset text ('1e7' beside the axis)."""
    for ax in all_axes(fig):
        for axis in (ax.xaxis, ax.yaxis):
            ticks = [(loc, _tick_value(text), text) for loc, text in shown_ticks(axis)]
            numeric = [(loc, v, text) for loc, v, text in ticks if v is not None]
            assert axis.get_offset_text().get_text() == "", (ax.get_label(), axis.axis_name)
            if not numeric:
                continue
            locs = np.array([loc for loc, _, _ in numeric])
            span = max(np.ptp(locs), np.abs(locs).max(), 1e-300)
            steps = np.diff(np.sort(locs))
            even = steps.size >= 1 and np.allclose(steps, steps[0], rtol=1e-6)
            for loc, v, text in numeric:
                assert v == pytest.approx(loc, rel=1e-6, abs=1e-9 * span), f"tick at {loc} labelled {text!r}"
                round_number = _mantissa_digits(v) <= 3
                on_step = even and _mantissa_digits(steps[0]) <= 2 and \
                    abs(v / steps[0] - round(v / steps[0])) < 1e-6
                assert round_number or on_step, f"tick label {text!r} is not a round number"


def _overlap(a, b, tol=1.0):
    return a.x0 < b.x1 - tol and b.x0 < a.x1 - tol and a.y0 < b.y1 - tol and b.y0 < a.y1 - tol


def _area(vertices):
    x, y = vertices[:, 0], vertices[:, 1]
    return 0.5 * abs(np.dot(x, np.roll(y, 1)) - np.dot(y, np.roll(x, 1)))


def _alpha(artist, rgba):
    a = artist.get_alpha()
    return (1.0 if a is None else a) * rgba[3]


def has_visible_data(artist):
    """True if the artist is drawn and shows data: a line with points and a line or marker, a
    scatter with points, a band or bar of nonzero area, a patch with an edge or a face."""
    from matplotlib.collections import LineCollection, PathCollection, PolyCollection
    from matplotlib.colors import to_rgba
    from matplotlib.container import BarContainer, ErrorbarContainer
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch
    if isinstance(artist, BarContainer):
        return any(has_visible_data(p) and p.get_width() * p.get_height() != 0 for p in artist.patches)
    if isinstance(artist, ErrorbarContainer):             # (data line, caplines, bar collections)
        _, caps, lines = artist.lines
        return any(has_visible_data(a) for a in (*caps, *lines))
    if not artist.get_visible():
        return False
    if isinstance(artist, LineCollection):                # error bars: segments of nonzero length
        long = any(np.ptp(np.asarray(seg, float), axis=0).max() > 0 for seg in artist.get_segments())
        return long and any(_alpha(artist, c) > 0 for c in artist.get_color())
    if isinstance(artist, Line2D):
        x, y = np.asarray(artist.get_xdata(), float), np.asarray(artist.get_ydata(), float)
        finite = int((np.isfinite(x) & np.isfinite(y)).sum())
        line = artist.get_linestyle() not in ("None", "none", "", " ") and finite >= 2
        marker = artist.get_marker() not in (None, "None", "none", "", " ") and finite >= 1
        return (line or marker) and _alpha(artist, to_rgba(artist.get_color())) > 0
    if isinstance(artist, PolyCollection):
        return any(_area(p.vertices) > 0 for p in artist.get_paths()) and \
            any(_alpha(artist, c) > 0 for c in artist.get_facecolor())
    if isinstance(artist, PathCollection):
        colors = [*artist.get_facecolor(), *artist.get_edgecolor()]
        return len(artist.get_offsets()) > 0 and any(_alpha(artist, c) > 0 for c in colors)
    if isinstance(artist, Patch):
        face = artist.get_fill() and _alpha(artist, artist.get_facecolor()) > 0
        edge = artist.get_linewidth() > 0 and _alpha(artist, artist.get_edgecolor()) > 0
        return (face or edge) and _area(artist.get_verts()) > 0
    raise AssertionError(f"legend handle of unexpected type {type(artist).__name__}")


def all_texts(fig):
    texts = [fig._suptitle.get_text() if fig._suptitle else ""]
    for ax in all_axes(fig):
        texts += [getattr(ax, "get_title", str)(), ax.get_xlabel(), ax.get_ylabel(), *legend_texts(ax)]
        texts += [t.get_text() for t in ax.texts]
        texts += [t.get_text() for t in (*ax.get_xticklabels(), *ax.get_yticklabels())]
    return texts


@pytest.mark.parametrize("kind, key, args", FIGURES, ids=FIGURE_IDS)
def test_ticks_are_readable_round_numbers(files, kind, key, args):
    assert_readable_ticks(shared(files, kind, key, args))


def test_tick_labels_of_a_log_grid_with_long_values(files):
    """logspace(20, 200, 4) is 20, 43.0887, 92.8318, 200: the ticks are 20, 50, 100, 200."""
    fig = _figure(files, "fmax-vs", "kr_grid", "model.support_A.k_r_y")
    ax = fig.axes[0]
    assert ax.get_xscale() == "log"
    assert [text for _, text in shown_ticks(ax.xaxis)] == ["20", "50", "100", "200"]
    fig = _figure(files, "fmax-map", "kr_grid", "model.support_A.k_r_y", "imperfection.force_N")
    assert [text for _, text in shown_ticks(fig.axes[0].xaxis)] == ["20", "50", "100", "200"]
    assert [text for _, text in shown_ticks(fig.axes[0].yaxis)] == ["1", "4"]   # round grid values


@pytest.mark.parametrize("kind, key, args", FIGURES, ids=FIGURE_IDS)
def test_legends_are_outside_the_data_and_show_only_drawn_artists(files, kind, key, args):
    fig = shared(files, kind, key, args)
    legends = 0
    for ax in fig.axes:
        leg = ax.get_legend()
        if leg is None:
            continue
        legends += 1
        box = leg.get_window_extent()
        for other in fig.axes:                       # over no axes (data area), inside the figure
            assert not _overlap(box, other.get_window_extent()), f"legend of {ax.get_title()!r} over axes"
        assert fig.bbox.x0 - 1 <= box.x0 and box.x1 <= fig.bbox.x1 + 1
        assert fig.bbox.y0 - 1 <= box.y0 and box.y1 <= fig.bbox.y1 + 1
        handles, labels = ax.get_legend_handles_labels()
        assert [t.get_text() for t in leg.get_texts()] == labels
        for handle, label in zip(handles, labels):
            assert has_visible_data(handle), f"legend entry {label!r} has no visible artist"
    assert legends >= 1 or kind == "fmax-map"          # a map without errors needs none


@pytest.mark.parametrize("kind, key, args", FIGURES, ids=FIGURE_IDS)
def test_no_failed_for_the_end_of_a_ramp(files, kind, key, args):
    """A ramp that reaches the admissible deflection ends normally: 'deflection limit reached'.
    Rows whose evaluation failed are 'evaluation error (status error)'."""
    texts = all_texts(shared(files, kind, key, args))
    assert not [t for t in texts if "fail" in t.lower()]


# --- 1. tied parameters


KR_KEYS = ["model.support_A.k_r_y", "model.support_A.k_r_z", "model.support_B.k_r_y", "model.support_B.k_r_z"]


def test_ties_from_the_study_text(files):
    with results(files["kr_grid"]) as res:
        assert res.ties() == {KR_KEYS[0]: KR_KEYS[1:], "imperfection.force_N": []}
        for key in KR_KEYS:
            assert res.column(key) == 0
        with pytest.raises(plot.PlotError, match=r"'model.support_A.k_l_y' was not varied .*"
                           r"model.support_A.k_r_y \(tied: model.support_A.k_r_z, "):
            res.column("model.support_A.k_l_y")


@pytest.mark.parametrize("key", KR_KEYS)
def test_fmax_vs_any_tied_key(files, key):
    fig = _figure(files, "fmax-vs", "kr_grid", key)
    ax = fig.axes[0]
    assert ax.get_xlabel() == ("model.support_A.k_r_y = model.support_A.k_r_z\n"
                               "= model.support_B.k_r_y = model.support_B.k_r_z [N m/rad]")
    assert "F_max versus model.support_A.k_r_y (+3 tied)" in fig._suptitle.get_text()
    k_r = F_grid_column(files["kr_grid"], 0)
    lines = by_gid(ax, "line_ramp")
    assert len(lines) == 2 and all(list(line.get_xdata()) == pytest.approx(list(np.unique(k_r)))
                                   for line in lines)


def test_cli_tied_key(files, tmp_path, cli):
    r = cli("fmax-vs", files["kr_grid"], "model.support_B.k_r_z", "--out", tmp_path)
    assert r.returncode == 0, r.stderr
    assert Path(r.stdout.strip()).name == "kr_grid_fmax-vs_model.support_A.k_r_y.png"
    r = cli("fmax-map", files["kr_grid"], "imperfection.force_N", "model.support_A.k_r_z", "--out", tmp_path)
    assert r.returncode == 0, r.stderr
    assert Path(r.stdout.strip()).name == "kr_grid_fmax-map_imperfection.force_N_model.support_A.k_r_y.png"
    r = cli("fmax-map", files["kr_grid"], "model.support_A.k_r_y", "model.support_B.k_r_y")
    assert r.returncode == 2 and "are tied: one parameter" in r.stderr


def test_tied_keys_in_map_and_sensitivity_labels(files):
    fig = _figure(files, "fmax-map", "kr_grid", "imperfection.force_N", "model.support_B.k_r_y")
    assert fig.axes[0].get_ylabel() == ("model.support_A.k_r_y = model.support_A.k_r_z\n"
                                        "= model.support_B.k_r_y = model.support_B.k_r_z [N m/rad]")
    fig = _figure(files, "sensitivity", "kr_mc")
    labels = [t.get_text() for t in fig.axes[0].get_yticklabels()]
    assert sorted(labels) == ["imperfection.force_N", "model.support_A.k_r_y (+3 tied)"]


# --- 2. F / F_cr with each sample's F_cr


def test_fmax_vs_F_cr_of_each_sample(files):
    """k_r changes F_cr: no F_max / F_cr axis over a nominal F_cr; each sample's F_cr as a curve
    per line, named in the axis label."""
    F_cr, ok, _ = samples(files["kr_grid"], "F_cr_N")
    assert np.ptp(F_cr[ok]) > 50.0                   # the test needs an F_cr that moves
    k_r, force = F_grid_column(files["kr_grid"], 0), F_grid_column(files["kr_grid"], 1)
    fig = _figure(files, "fmax-vs", "kr_grid", "model.support_A.k_r_y")
    ax = fig.axes[0]
    assert ax.child_axes == []
    assert ax.get_ylabel() == r"$F_\mathrm{max}$, $F_\mathrm{adm}$, $F_\mathrm{cr}$ of each sample [N]"
    curves = by_gid(ax, "F_cr")
    assert len(curves) == 2
    for curve, f in zip(curves, np.unique(force)):
        m = ok & (force == f)
        order = np.argsort(k_r[m])
        assert list(curve.get_ydata()) == pytest.approx(list(F_cr[m][order]))
    assert "F_\\mathrm{cr}$ of each sample's truth model" in curves[0].get_label()
    labels = [ax.get_ylabel(), *legend_texts(ax)]
    assert not [t for t in labels if "nominal" in t]


def test_fmax_vs_F_cr_random_sweep(files):
    F_cr, ok, _ = samples(files["kr_mc"], "F_cr_N")
    fig = _figure(files, "fmax-vs", "kr_mc", "model.support_A.k_r_y")
    ax = fig.axes[0]
    assert ax.child_axes == [] and "of each sample" in ax.get_ylabel()
    (curve,) = by_gid(ax, "F_cr")
    assert min(curve.get_ydata()) >= F_cr[ok].min() and max(curve.get_ydata()) <= F_cr[ok].max()
    assert np.ptp(curve.get_ydata()) > 100.0


def test_fmax_map_ratio_of_each_cell(files):
    F, ok, _ = samples(files["kr_grid"], "F_max_N")
    ratio, _, _ = samples(files["kr_grid"], "F_max_over_F_cr")
    fig = _figure(files, "fmax-map", "kr_grid", "model.support_A.k_r_y", "imperfection.force_N")
    ax = fig.axes[0]
    (mesh,) = by_gid(ax, "map")
    assert mesh.colorbar.ax.child_axes == []         # no ratio axis over a nominal F_cr
    cells = sorted(t.get_text() for t in by_gid(ax, "cell_value"))
    assert cells == sorted(f"{f:.0f}\n{r:.3f}" for f, r in zip(F[ok], ratio[ok]))
    assert "each sample's own" in ax.get_title()


def test_fmax_map_ratio_axis_where_F_cr_is_common(files):
    F_cr, ok, _ = samples(files["grid"], "F_cr_N")
    fig = _figure(files, "fmax-map", "grid", "imperfection.force_N", "imperfection.angle_deg")
    (sec,) = fig.axes[1].child_axes                  # on the colorbar
    assert f"= {F_cr[ok][0]:.0f} N, every sample" in sec.get_ylabel()


def test_fmax_hist_F_cr_of_the_samples(files):
    F_cr, ok, _ = samples(files["kr_mc"], "F_cr_N")
    fig = _figure(files, "fmax-hist", "kr_mc")
    hx, cx = fig.axes[:2]
    assert hx.child_axes == [] and cx.child_axes == []
    assert f"F_cr of the samples' truth models: {F_cr[ok].min():.0f} .. {F_cr[ok].max():.0f} N " \
           "(outside the plotted range)" in legend_texts(hx)
    fig = _figure(files, "fmax-hist", "mc")      # k_p and F_imp: F_cr differs too
    assert fig.axes[0].child_axes == []
    with results(files["sim"]) as res:
        fig = plot.plot_fmax_hist(res)          # one sample: its F_cr
    assert "every sample" in fig.axes[0].child_axes[0].get_xlabel()


def test_history_ratio_axis_says_nominal(files):
    fig = _figure(files, "history", "opt")
    (sec,) = fig.axes[1].child_axes
    with results(files["opt"]) as res:
        assert sec.get_ylabel().endswith(rf"(nominal $F_\mathrm{{cr}}$ = {res.F_cr:.0f} N)")


# --- 5. bands: only where drawn, only for random sweeps


def test_band_only_for_random_sweeps(files):
    from matplotlib.collections import PolyCollection
    for key, param in (("grid", "imperfection.force_N"), ("kr_grid", "model.support_A.k_r_y"),
                       ("eigen", "controller.q.q1_y")):
        ax = _figure(files, "fmax-vs", key, param).axes[0]
        assert not [c for c in ax.collections if isinstance(c, PolyCollection)], key
        assert not [t for t in legend_texts(ax) if "band" in t or "%" in t], key
    for key in ("mc", "sobol"):
        with results(files[key]) as res:
            assert res.study_kind == {"mc": "monte_carlo", "sobol": "sobol_sequence"}[key]
        ax = _figure(files, "fmax-vs", key, "model.support_A.k_p_y").axes[0]
        (band,) = by_gid(ax, "band_ramp")
        assert has_visible_data(band) and band.get_alpha() > 0, key
        assert band.get_label().startswith("5-95 % of the samples per bin"), key


# --- 6. grid: one line per value of the other parameter


def test_fmax_vs_one_line_per_other_grid_value(files):
    F, ok, _ = samples(files["kr_grid"], "F_max_N")
    k_r, force = F_grid_column(files["kr_grid"], 0), F_grid_column(files["kr_grid"], 1)
    ax = _figure(files, "fmax-vs", "kr_grid", "model.support_A.k_r_y").axes[0]
    lines = by_gid(ax, "line_ramp")
    assert [line.get_label() for line in lines] == ["imperfection.force_N = 1 N", "imperfection.force_N = 4 N"]
    for line, f in zip(lines, (1.0, 4.0)):
        m = ok & (force == f)
        order = np.argsort(k_r[m])
        assert list(line.get_ydata()) == pytest.approx(list(F[m][order]))
    assert lines[0].get_color() != lines[1].get_color()
    # and the other way round: one line per k_r, labelled with the tied keys' value
    ax = _figure(files, "fmax-vs", "kr_grid", "imperfection.force_N").axes[0]
    labels = [line.get_label() for line in by_gid(ax, "line_ramp")]
    assert labels == [f"model.support_A.k_r_y (+3 tied) = {v:.4g} N m/rad" for v in np.unique(k_r)]


# --- 7. titles: truth, design or both


@pytest.mark.parametrize("key, words", [
    ("applies_truth", "varied: truth only"),
    ("applies_design", "varied: controller design only"),
    ("applies_both", "varied: truth and controller design (the controller is redesigned"),
    ("eigen", "varied: controller design only"),            # controller.q.* keys
    ("grid", "varied: truth only"),                         # imperfection.* keys
])
def test_title_says_what_the_parameters_change(files, key, words):
    with results(files[key]) as res:
        name = res.parameter_names()[0]
        for fig in (plot.plot_fmax_vs(res, name), plot.plot_fmax_hist(res), plot.plot_sensitivity(res)):
            assert fig._suptitle.get_text().split("\n")[1].startswith(words)


def test_applies_to_from_the_dataset_first(files, tmp_path):
    with results(files["applies_design"]) as res:
        assert plot.parameter_applies_to(res) == ["design"]     # from the dataset (v2)
    with results(files["grid"]) as res:
        assert plot.parameter_applies_to(res) == ["truth", "truth"]   # imperfection keys: ''
    # A file without the dataset (v1): from /study_text.
    text_only = tmp_path / "text_only.h5"
    shutil.copy(files["applies_design"], text_only)
    with h5py.File(text_only, "r+") as f:
        del f["samples/parameter_applies_to"]
    with results(text_only) as res:
        assert plot.parameter_applies_to(res) == ["design"]
    # The dataset decides where the file has it.
    copy = tmp_path / "with_dataset.h5"
    shutil.copy(files["applies_design"], copy)
    with h5py.File(copy, "r+") as f:
        f["samples/parameter_applies_to"][0] = b"both"
    with results(copy) as res:
        assert plot.parameter_applies_to(res) == ["both"]
        title = plot.plot_fmax_vs(res, "model.support_A.k_r_y")._suptitle.get_text()
    assert "varied: truth and controller design" in title
    with h5py.File(copy, "r+") as f:
        f["samples/parameter_applies_to"][0] = b"plant"
    with results(copy) as res, pytest.raises(plot.PlotError, match="'plant', not one of truth, design, both"):
        plot.parameter_applies_to(res)


def test_title_names_mixed_parameters(files, tmp_path):
    copy = tmp_path / "mixed.h5"
    shutil.copy(files["kr_grid"], copy)
    with h5py.File(copy, "r+") as f:
        f["samples/parameter_applies_to"][0] = b"design"
        f["samples/parameter_applies_to"][1] = b"truth"
    with results(copy) as res:
        title = " ".join(plot.plot_fmax_vs(res, "imperfection.force_N")._suptitle.get_text().split())
    assert ("varied: truth and controller design (truth: imperfection.force_N; "
            "design: model.support_A.k_r_y (+3 tied))") in title


# --- 8. ramp outcomes, both schema versions


@pytest.mark.parametrize("key", ["held", "held_v2"])
def test_ramp_outcomes(files, key):
    end, _, _ = samples(files[key], "F_max_N")
    with results(files[key]) as res:
        assert list(res.ramp_outcomes()) == ["held", "deflection_limit_reached"]
    ax = _figure(files, "fmax-vs", key, "load.end_N").axes[0]
    (held,) = by_gid(ax, "held")
    assert held.get_offsets().tolist() == [[3600.0, 3600.0]]
    texts = legend_texts(ax)
    assert "held to the ramp end: F_max = end load, a lower bound: 1" in texts
    assert "F_max (ramp): 2 samples (deflection limit reached: 1, held to the ramp end: 1)" in texts
    fig = _figure(files, "trajectory", key)
    (line,) = by_gid(fig.axes[0], "F_max")
    assert line.get_label().endswith("(controlled, held to the ramp end: a lower bound)")
    with results(files[key]) as res:
        hist_texts = legend_texts(plot.plot_fmax_hist(res).axes[0])
    assert "F_max (ramp): 2 ok samples (deflection limit reached: 1, held to the ramp end: 1)" in hist_texts


def test_schema_v2_same_figures(files, tmp_path, cli):
    for key in ("held", "held_v2"):
        r = cli("all", files[key], "--out", tmp_path / key)
        assert r.returncode == 0, r.stderr
    names = sorted(p.name for p in (tmp_path / "held").iterdir())
    assert names == sorted(p.name.replace("held_v2", "held") for p in (tmp_path / "held_v2").iterdir())
    fig = _figure(files, "trajectory", "kr_grid")
    (line,) = by_gid(fig.axes[0], "F_max")
    assert line.get_label().endswith("(controlled, deflection limit reached)")


def test_history_title_of_a_robust_objective():
    class Stored:
        def read(self, path):
            assert path == "/study_text"
            return (b'[optimize]\nrobust = "quantile"\ninner_samples = 8\n'
                    b'[[sweep.parameter]]\npath = "model.support_A.k_r_y"\n'
                    b'[[sweep.parameter]]\npath = "imperfection.force_N"\n')
    assert plot._optimization_varied_text(Stored()) == (
        "varied: controller design (the design variables); each objective over 8 samples of the "
        "[sweep] parameters (truth)")


# ----------------------------------------------------------------------------- sobol

SOBOL_STUDY = """
[study]
name = "small_sobol"
seed = 3
[model]
nodes = 9
[evaluate]
mode = "eigen"
passive = false
[sweep]
method = "sobol"
samples = 16
bootstrap = 50
[[sweep.parameter]]
path = "model.support_A.k_r_y"
tolerance = "± 30 %"
[[sweep.parameter]]
path = "model.beam_youngs_modulus_Pa"
tolerance = "± 5 %"
"""


@pytest.fixture(scope="module")
def sobol_file(tmp_path_factory):
    d = tmp_path_factory.mktemp("sobol")
    (d / "small_sobol.toml").write_text(SOBOL_STUDY)
    path = d / "small_sobol.h5"
    _engine("run", d / "small_sobol.toml", "-o", path, "--quiet", "--threads", 2)
    return path


def test_sobol_bars_and_intervals_are_the_files(sobol_file, tmp_path, cli):
    with h5py.File(sobol_file, "r") as f:
        g = f["summary/sobol/F_max_eigen_N"]
        first, total = g["first_order"][:], g["total"][:]
        first_ci, total_ci = g["first_order_ci"][:], g["total_ci"][:]
        names = [n.decode() for n in f["samples/parameter_names"][:]]
        assert "F_max_N" not in f["summary/sobol"]
    assert np.all(np.isfinite(total)) and np.all(np.isfinite(first_ci))
    with results(sobol_file) as res:
        assert plot.sobol_outputs(res) == ["F_max_eigen_N"]
        fig = plot.plot_sobol(res, "F_max_eigen_N")
    ax = fig.axes[0]
    order = np.argsort(-total, kind="stable")
    assert [t.get_text() for t in ax.get_yticklabels()] == [names[i] for i in order]
    containers = [c for c in ax.containers if hasattr(c, "patches")]
    first_bars, total_bars = containers[0], containers[1]
    assert [b.get_width() for b in first_bars] == pytest.approx(list(first[order]))
    assert [b.get_width() for b in total_bars] == pytest.approx(list(total[order]))
    for what, ci, v in (("first_order", first_ci, first), ("total", total_ci, total)):
        (segments,) = by_gid(ax, f"interval_{what}")
        ends = np.array([[s[0][0], s[1][0]] for s in segments.get_segments()])
        np.testing.assert_allclose(ends, ci[order], rtol=0, atol=1e-12)
    assert ax.get_xlabel() == "Sobol index of F_max,eigen (frozen-load boundary) [-]"
    r = cli("sobol", sobol_file, "--out", tmp_path)
    assert r.returncode == 0, r.stderr
    assert [Path(p).name for p in r.stdout.split()] == ["small_sobol_sobol_F_max_eigen_N.png"]
    assert png_size(tmp_path / "small_sobol_sobol_F_max_eigen_N.png") == expected_px(plot.SIZE_SINGLE)


def test_sobol_needs_a_sobol_study(files, cli):
    r = cli("sobol", files["mc"])
    assert r.returncode == 2
    assert "no /summary/sobol" in r.stderr


def test_all_of_a_sobol_study_ends_with_its_indices(sobol_file, tmp_path, cli):
    r = cli("all", sobol_file, "--out", tmp_path)
    assert r.returncode == 0, r.stderr
    names = [Path(p).name for p in r.stdout.split()]
    assert names[-1] == "small_sobol_sobol_F_max_eigen_N.png"
    assert names[:2] == ["small_sobol_fmax-hist.png", "small_sobol_sensitivity.png"]

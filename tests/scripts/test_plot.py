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
    _engine("run", d / "eigen.toml", "-o", out["eigen"], "--quiet", "--threads", 2)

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
    leg = ax.get_legend()
    return [t.get_text() for t in leg.get_texts()] if leg else []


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
    (pts,) = by_gid(ax, "samples_ramp")
    assert pts.get_offsets().shape[0] == ok.sum() == 9
    (median,) = by_gid(ax, "median_ramp")
    assert len(median.get_xdata()) == 3                  # one median per grid value
    assert len(by_gid(ax, "band_ramp")) == 1
    assert by_gid(ax, "failed") == []
    # the study simulated the passive beam: its load at the admissible deflection per value
    adm, _, _ = samples(files["grid"], "F_adm_passive_N")
    force = F_grid_column(files["grid"], 0)
    (passive,) = by_gid(ax, "F_adm_passive")
    assert list(passive.get_xdata()) == pytest.approx(list(np.unique(force)))
    assert list(passive.get_ydata()) == pytest.approx([np.median(adm[ok & (force == v)])
                                                       for v in np.unique(force)])
    # second axis in units of F_cr
    sec = [c for c in ax.child_axes]
    assert len(sec) == 1 and "F_\\mathrm{cr}" in sec[0].get_ylabel()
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
    (failed,) = by_gid(ax, "failed")
    assert failed.get_offsets().shape[0] == err.sum()
    assert by_gid(ax, "F_adm_passive") == []              # passive = false in this study
    assert f"failed (status error): {err.sum()}" in legend_texts(ax)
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
    (pts,) = by_gid(ax, "samples_ramp")
    assert pts.get_offsets().shape[0] == 6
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
        assert len(by_gid(ax, "samples_eigen")) == 1 and by_gid(ax, "samples_ramp") == []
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
    assert f"failed (status error, not in histogram): {err.sum()}" in legend_texts(hx)
    r = cli("fmax-hist", files["mc"], "--out", tmp_path)
    assert r.returncode == 0, r.stderr
    assert png_size(tmp_path / "mc_fmax-hist.png") == expected_px(plot.SIZE_WIDE)


# ----------------------------------------------------------------------------- sensitivity


def test_sensitivity(files, tmp_path, cli):
    with h5py.File(files["mc"], "r") as f:
        rho = f["summary/spearman_F_max"][:]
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
    r = cli("sensitivity", files["mc"], "--out", tmp_path)
    assert r.returncode == 0, r.stderr
    assert png_size(tmp_path / "mc_sensitivity.png") == expected_px(plot.SIZE_SINGLE)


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
    (failed,) = by_gid(ax, "failed")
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

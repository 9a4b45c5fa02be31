"""A nested study ([sweep] method = "nested") run by the engine on a small model: /summary/nested
against numpy on the file's own rows, common random numbers against a monte_carlo run of the
inner parameters, `buckle run --json`'s statistics.nested, and plot.py robust-vs's artists.

Run with Debian's interpreter: /usr/bin/python3 -m pytest tests/scripts.
"""

import importlib.util
import json
import os
import subprocess
from pathlib import Path

import h5py
import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
PLOT = ROOT / "scripts" / "plot.py"


def _load_plot_module():
    spec = importlib.util.spec_from_file_location("buckle_plot_nested", PLOT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


plot = _load_plot_module()


def _buckle():
    for candidate in (os.environ.get("BUCKLE_BIN"), ROOT / "build-ci" / "bin" / "buckle",
                      ROOT / "build" / "bin" / "buckle"):
        if candidate and Path(candidate).is_file():
            return str(candidate)
    pytest.fail("no buckle binary: set BUCKLE_BIN or build")


INNER = """[[sweep.parameter]]
path = "model.support_A.k_r_y"
tolerance = "± 10 %"
[[sweep.parameter]]
path = "model.support_B.k_p_y"
distribution = "normal"
relative_std = 0.03
"""

STUDY = """[study]
name = "nested_test"
seed = 5
[model]
nodes = 7
[load]
end_N = 5000.0
[sweep]
method = "nested"
samples = 8
[[sweep.outer]]
path = "controller.highpass_cutoff_Hz"
values = [100.0, 200.0, 500.0]
[[sweep.outer]]
path = "controller.command_lowpass_Hz"
values = [300.0, 600.0]
""" + INNER + """[evaluate]
mode = "eigen"
passive = false
"""


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    d = tmp_path_factory.mktemp("nested")
    (d / "nested.toml").write_text(STUDY)
    out = d / "nested.h5"
    r = subprocess.run([_buckle(), "run", d / "nested.toml", "-o", out, "--threads", "2", "--json",
                        "--no-timing", "--quiet"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    return {"dir": d, "file": out, "json": json.loads(r.stdout)}


def test_per_outer_statistics_equal_numpy(run):
    with h5py.File(run["file"], "r") as f:
        index = f["/samples/index"][()]
        status = f["/samples/status"][()].astype(str)
        params = f["/samples/parameters"][()]
        y = f["/samples/F_max_eigen_N"][()]
        levels = f["/summary/F_max_eigen_N/quantile_levels"][()]
        g = f["/summary/nested"]
        outer_values = g["outer_values"][()]
        assert outer_values.tolist() == [[100, 300], [100, 600], [200, 300], [200, 600], [500, 300], [500, 600]]
        for o in range(6):
            rows = (index % 6) == o
            assert np.all(params[rows, :2] == outer_values[o])
            ok = rows & (status == "ok") & np.isfinite(y)
            v = y[ok]
            assert g["F_max_eigen_N/count"][o] == v.size == 8
            assert g["n_error"][o] == np.sum(rows & (status == "error"))
            np.testing.assert_allclose(g["F_max_eigen_N/mean"][o], v.mean(), rtol=1e-14)
            np.testing.assert_allclose(g["F_max_eigen_N/std"][o], v.std(ddof=1), rtol=1e-12)
            assert g["F_max_eigen_N/min"][o] == v.min() and g["F_max_eigen_N/max"][o] == v.max()
            np.testing.assert_allclose(g["F_max_eigen_N/quantiles"][o], np.quantile(v, levels), rtol=1e-14)
            assert g["F_max_N/count"][o] == 0  # eigen study: no ramp F_max
        # The outer points differ (the cutoff matters), so a mix-up of the points would show.
        assert len(set(np.round(g["F_max_eigen_N/mean"][()], 6))) > 1
    stats = run["json"]["statistics"]["nested"]
    assert stats["outer_parameters"] == ["controller.highpass_cutoff_Hz", "controller.command_lowpass_Hz"]
    with h5py.File(run["file"], "r") as f:
        assert [p["mean"] for p in stats["F_max_eigen_N"]] == f["/summary/nested/F_max_eigen_N/mean"][()].tolist()


def test_inner_values_are_the_monte_carlo_rows_of_the_same_seed(run):
    """Common random numbers: every outer point has the same inner values, those of a
    monte_carlo study of the inner parameters with the same seed (and the same stream keys)."""
    d = run["dir"]
    mc = STUDY.replace('method = "nested"', 'method = "monte_carlo"')
    mc = mc[:mc.index("[[sweep.outer]]")] + INNER + "[evaluate]\nmode = \"eigen\"\npassive = false\n"
    (d / "mc.toml").write_text(mc)
    subprocess.run([_buckle(), "run", d / "mc.toml", "-o", d / "mc.h5", "--threads", "2", "--quiet"],
                   check=True, timeout=300)
    with h5py.File(run["file"], "r") as f, h5py.File(d / "mc.h5", "r") as m:
        index = f["/samples/index"][()]
        inner = f["/samples/parameters"][()][:, 2:]
        seeds = f["/samples/seed"][()]
        mc_values, mc_seeds = m["/samples/parameters"][()], m["/samples/seed"][()]
        for row, i in enumerate(index):
            k = i // 6
            assert inner[row].tobytes() == mc_values[k].tobytes()
            assert seeds[row] == mc_seeds[k]


def test_robust_vs_artists(run, tmp_path):
    with plot.Results(run["file"]) as res:
        fig = plot.plot_robust_vs(res, "controller.highpass_cutoff_Hz")
        ax = fig.axes[0]
        with h5py.File(run["file"], "r") as f:
            g = f["/summary/nested"]
            mean = g["F_max_eigen_N/mean"][()]
            q = g["F_max_eigen_N/quantiles"][()]
            levels = f["/summary/F_max_eigen_N/quantile_levels"][()]
        means = [l for l in ax.get_lines() if l.get_gid() == "mean"]
        q05 = [l for l in ax.get_lines() if l.get_gid() == "q05"]
        bands = [c for c in ax.collections if c.get_gid() == "band"]
        assert len(means) == len(q05) == len(bands) == 2  # one per value of the second outer key
        for k, lowpass in enumerate((300.0, 600.0)):
            sel = np.array([1 if (o % 2) == k else 0 for o in range(6)], dtype=bool)
            assert means[k].get_xdata().tolist() == [100.0, 200.0, 500.0]
            assert means[k].get_ydata().tolist() == mean[sel].tolist()
            assert q05[k].get_ydata().tolist() == q[sel, list(levels).index(0.05)].tolist()
            verts = bands[k].get_paths()[0].vertices
            lo, hi = q[sel, int(np.argmin(levels))], q[sel, int(np.argmax(levels))]
            assert np.isclose(verts[:, 1].min(), lo.min()) and np.isclose(verts[:, 1].max(), hi.max())
        leg = ax.get_legend()
        labels = [t.get_text() for t in leg.get_texts()]
        assert any("5-95 % quantiles" in t and "600" in t for t in labels), labels
        assert "inner samples per outer point: 8" in leg.get_title().get_text()
    assert plot.main(["robust-vs", str(run["file"]), "controller.highpass_cutoff_Hz", "--out", str(tmp_path)]) == 0
    assert (tmp_path / "nested_robust-vs_controller.highpass_cutoff_Hz.png").is_file()


def test_robust_vs_refuses_an_inner_key_and_other_studies(run, tmp_path, capsys):
    assert plot.main(["robust-vs", str(run["file"]), "model.support_A.k_r_y", "--out", str(tmp_path)]) == 2
    assert "is not an outer key of the nested design" in capsys.readouterr().err


def test_all_draws_robust_vs_for_each_outer_key(run, tmp_path):
    assert plot.main(["all", str(run["file"]), "--out", str(tmp_path)]) == 0
    made = sorted(p.name for p in tmp_path.iterdir())
    assert "nested_robust-vs_controller.highpass_cutoff_Hz.png" in made, made
    assert "nested_robust-vs_controller.command_lowpass_Hz.png" in made, made

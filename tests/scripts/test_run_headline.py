"""What `buckle run` prints when it ends (engine/cli/run_headline.h): the design's part of
/summary in words, leading parameters first, with the file's numbers.

Small real runs (9 nodes, eigen mode, no passive ramp) of a sobol, a morris, a nested and a
copula study; each printed line is compared with the results file it summarises.
"""

import os
import re
import subprocess
from pathlib import Path

import h5py
import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]

HEAD = """
[study]
name = "headline"
seed = 5
[model]
nodes = 9
[evaluate]
mode = "eigen"
passive = false
"""

TOLERANCES = """
[[sweep.parameter]]
path = "model.support_A.k_r_y"
tolerance = "± 20 %"
[[sweep.parameter]]
path = "model.beam_radius_m"
tolerance = "± 2 %"
[[sweep.parameter]]
path = "model.beam_youngs_modulus_Pa"
tolerance = "± 5 %"
"""


def _buckle():
    for candidate in (os.environ.get("BUCKLE_BIN"), ROOT / "build-ci" / "bin" / "buckle",
                      ROOT / "build" / "bin" / "buckle"):
        if candidate and Path(candidate).is_file():
            return str(candidate)
    pytest.fail("no buckle binary: set BUCKLE_BIN or build (scripts/test.sh builds build-ci)")


def _run(tmp_path, sweep):
    study = tmp_path / "study.toml"
    study.write_text(HEAD + sweep)
    out = tmp_path / "study.h5"
    r = subprocess.run([_buckle(), "run", str(study), "-o", str(out), "--threads", "2"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    return r.stderr, out


def _block(text, title):
    """The indented lines under the line that starts with `title`."""
    lines = text.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith(title))
    block = []
    for line in lines[start + 1:]:
        if not line.startswith("  "):
            break
        block.append(line.strip())
    return lines[start], block


def _names(f):
    return [n.decode() if isinstance(n, bytes) else n for n in f["/samples/parameter_names"][:]]


def test_sobol_headline_ranks_by_total_index(tmp_path):
    err, out = _run(tmp_path, '[sweep]\nmethod = "sobol"\nsamples = 16\nbootstrap = 50\n' + TOLERANCES)
    title, block = _block(err, "Sobol indices of F_max_eigen_N")
    with h5py.File(out, "r") as f:
        names = _names(f)
        g = f["/summary/sobol/F_max_eigen_N"]
        total, first, ci, first_ci = g["total"][:], g["first_order"][:], g["total_ci"][:], g["first_order_ci"][:]
        used, dropped = int(g["groups_used"][()]), int(g["groups_dropped"][()])
    assert title == f"Sobol indices of F_max_eigen_N ({used} of 16 groups used, {dropped} dropped), by total index:"
    order = np.argsort(-total, kind="stable")
    assert len(block) == 3
    for line, j in zip(block, order):
        assert line == (f"{names[j]}: ST {total[j]:.3f} [{ci[j][0]:.3f}, {ci[j][1]:.3f}], "
                        f"S {first[j]:.3f} [{first_ci[j][0]:.3f}, {first_ci[j][1]:.3f}]")


def test_morris_headline_ranks_by_mu_star(tmp_path):
    err, out = _run(tmp_path, '[sweep]\nmethod = "morris"\nsamples = 4\nbootstrap = 50\n' + TOLERANCES)
    title, block = _block(err, "Morris screening of F_max_eigen_N")
    with h5py.File(out, "r") as f:
        names = _names(f)
        g = f["/summary/morris/F_max_eigen_N"]
        mu_star, sigma, count, ci = g["mu_star"][:], g["sigma"][:], g["count"][:], g["mu_star_ci"][:]
    assert title == "Morris screening of F_max_eigen_N (4 trajectories, 4 levels), by mu* [per unit level]:"
    order = np.argsort(-mu_star, kind="stable")
    assert names[order[0]] == "model.beam_radius_m"  # F_cr ~ r^4: the radius leads
    for line, j in zip(block, order):
        assert line == (f"{names[j]}: mu* {mu_star[j]:.4g} [{ci[j][0]:.4g}, {ci[j][1]:.4g}], "
                        f"sigma {sigma[j]:.4g}, {count[j]} effects")


def test_nested_headline_has_one_line_per_outer_point(tmp_path):
    err, out = _run(tmp_path, '[sweep]\nmethod = "nested"\nsamples = 3\n[[sweep.outer]]\n'
                              'path = "controller.highpass_cutoff_Hz"\nvalues = [100.0, 300.0]\n' + TOLERANCES)
    _, block = _block(err, "F_max_eigen_N per outer point:")
    with h5py.File(out, "r") as f:
        g = f["/summary/nested"]
        outer = g["outer_values"][:]
        count, mean = g["F_max_eigen_N/count"][:], g["F_max_eigen_N/mean"][:]
        q = g["F_max_eigen_N/quantiles"][:]
        levels = f["/summary/F_max_eigen_N/quantile_levels"][:]
    assert len(block) == 2
    for o, line in enumerate(block):
        assert line == (f"controller.highpass_cutoff_Hz = {outer[o][0]:g}: {count[o]} values, "
                        f"mean {mean[o]:.1f} N, {100 * levels[0]:g} % {q[o][0]:.1f} N")


def test_copula_headline_states_the_realised_rank_correlation(tmp_path):
    err, out = _run(tmp_path, '[sweep]\nmethod = "monte_carlo"\nsamples = 12\n' + TOLERANCES +
                    '[sweep.copula]\nparameters = ["model.support_A.k_r_y", "model.beam_radius_m"]\n'
                    'rank_correlation = [[1.0, 0.7], [0.7, 1.0]]\n')
    title, block = _block(err, "copula over")
    with h5py.File(out, "r") as f:
        realised = f["/summary/copula/realised_rank_correlation"][:]
        n = int(f["/summary/copula/realised_n"][()])
    assert title == f"copula over {n} rows, rank correlation realised (requested):"
    assert block == [f"model.support_A.k_r_y with model.beam_radius_m: {realised[0][1]:.3f} (0.700)"]
    assert re.search(r"^F_max_eigen_N: 12 values, mean ", err, re.M)

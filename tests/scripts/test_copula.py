"""A study with [sweep.copula] through `buckle run`: /summary/copula of the results file against
scipy.stats.spearmanr of the /samples parameters (the completed rows, error rows included), the
requested and normal matrices against the study and against OpenTURNS's own Spearman-to-normal
conversion (where python3-openturns is installed), `buckle run --json` carrying the same, and
`buckle show` printing both matrices as TOML that parses.

The study is a 200-sample Monte Carlo of a 7-node model with the frozen-load analysis only
(about a second on two threads); three of its four parameters are coupled."""

import json
import math
import os
import subprocess
import tomllib
from pathlib import Path

import h5py
import numpy as np
import pytest
import scipy.stats

ROOT = Path(__file__).resolve().parents[2]

STUDY = """
[study]
name = "copula_test"
seed = 9
[model]
nodes = 7
[load]
start_N = 2000.0
end_N = 3000.0
ramp_rate_N_per_s = 4000.0
[evaluate]
mode = "eigen"
passive = false
[sweep]
method = "monte_carlo"
samples = 200
[[sweep.parameter]]
path = "model.support_A.k_r_y"
distribution = "normal"
relative_std = 0.1
[[sweep.parameter]]
path = "imperfection.force_N"
distribution = "lognormal"
relative_std = 0.5
[[sweep.parameter]]
path = "model.support_B.k_r_y"
distribution = "uniform"
tolerance = "± 10 %"
[[sweep.parameter]]
path = "model.beam_youngs_modulus_Pa"
distribution = "truncated_normal"
relative_std = 0.02
low = 74.0e9
high = 77.0e9
[sweep.copula]
parameters = ["model.support_B.k_r_y", "model.support_A.k_r_y", "model.beam_youngs_modulus_Pa"]
rank_correlation = [[1.0, 0.8, -0.3], [0.8, 1.0, -0.2], [-0.3, -0.2, 1.0]]
"""
REQUESTED = np.array([[1.0, 0.8, -0.3], [0.8, 1.0, -0.2], [-0.3, -0.2, 1.0]])
NAMES = ["model.support_B.k_r_y", "model.support_A.k_r_y", "model.beam_youngs_modulus_Pa"]


def _buckle():
    for candidate in (os.environ.get("BUCKLE_BIN"), ROOT / "build-ci" / "bin" / "buckle",
                      ROOT / "build" / "bin" / "buckle"):
        if candidate and Path(candidate).is_file():
            return str(candidate)
    pytest.fail("no buckle binary: set BUCKLE_BIN or build (scripts/test.sh builds build-ci)")


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    d = tmp_path_factory.mktemp("copula")
    study = d / "copula.toml"
    study.write_text(STUDY)
    out = d / "copula.h5"
    r = subprocess.run([_buckle(), "run", str(study), "-o", str(out), "--threads", "2", "--json", "--no-timing"],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode in (0, 1), r.stderr
    return study, out, json.loads(r.stdout)


def _strings(dataset):
    return [s.decode().rstrip("\0") for s in dataset[()]]


def test_realised_rank_correlation_is_scipys_over_the_rows(run):
    _, out, _ = run
    with h5py.File(out, "r") as f:
        g = f["/summary/copula"]
        columns = g["columns"][()]
        assert _strings(g["parameter_names"]) == NAMES
        assert [_strings(f["/samples/parameter_names"])[c] for c in columns] == NAMES
        completed = f["/samples/completed"][()] == 1
        values = f["/samples/parameters"][()][completed][:, columns]
        expected = scipy.stats.spearmanr(values).correlation
        np.testing.assert_allclose(g["realised_rank_correlation"][()], expected, rtol=0, atol=1e-12)
        assert g["realised_n"][()] == completed.sum() == 200
        np.testing.assert_array_equal(g["rank_correlation"][()], REQUESTED)
        # the copula's normal matrix, R = 2 sin(pi rho_S / 6)
        np.testing.assert_allclose(g["normal_correlation"][()], 2 * np.sin(np.pi * REQUESTED / 6), rtol=0,
                                   atol=1e-15)
        # 200 samples: the realised matrix lies within four standard errors (1 - rho^2) sqrt(1.06 / n)
        # of the requested one; the uncoupled imperfection force is not correlated with them.
        tolerance = 4 * (1 - REQUESTED**2) * math.sqrt(1.06 / 200) + 1e-12
        assert (np.abs(g["realised_rank_correlation"][()] - REQUESTED) <= tolerance).all()
        force = f["/samples/parameters"][()][completed][:, 1]
        assert abs(scipy.stats.spearmanr(force, values[:, 0]).correlation) < 4 * math.sqrt(1.06 / 200)
    check = subprocess.run([_buckle(), "check-results", str(out)], capture_output=True, text=True, timeout=60)
    assert check.returncode == 0, check.stdout + check.stderr


def test_run_json_carries_the_copula(run):
    _, out, report = run
    c = report["statistics"]["copula"]
    with h5py.File(out, "r") as f:
        g = f["/summary/copula"]
        assert c["parameters"] == NAMES
        assert c["rank_correlation"] == REQUESTED.tolist()
        assert c["normal_correlation"] == g["normal_correlation"][()].tolist()
        assert c["realised_rank_correlation"] == g["realised_rank_correlation"][()].tolist()
        assert c["realised_n"] == 200


def test_show_prints_both_matrices(run):
    study, _, _ = run
    r = subprocess.run([_buckle(), "show", str(study)], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    t = tomllib.loads(r.stdout)
    assert t["sweep"]["copula"]["parameters"] == NAMES
    assert t["sweep"]["copula"]["rank_correlation"] == REQUESTED.tolist()
    normal = next(line for line in r.stdout.splitlines() if line.startswith("# normal_correlation = "))
    shown = tomllib.loads(normal[2:].split("  #")[0])["normal_correlation"]
    np.testing.assert_allclose(shown, 2 * np.sin(np.pi * REQUESTED / 6), rtol=0, atol=1e-15)


def test_normal_matrix_is_openturns(run):
    ot = pytest.importorskip("openturns")
    _, out, _ = run
    spearman = ot.CorrelationMatrix(3)
    for a in range(3):
        for b in range(3):
            spearman[a, b] = REQUESTED[a, b]
    R = ot.NormalCopula.GetCorrelationFromSpearmanCorrelation(spearman)
    with h5py.File(out, "r") as f:
        np.testing.assert_allclose(f["/summary/copula/normal_correlation"][()], np.array(R), rtol=0, atol=1e-15)

"""A real `buckle run` of a small sobol study against OpenTURNS.

The study (three tolerances, eigen mode, N = 16) is run with the engine; its /samples rows are
put into OpenTURNS's design order (A, B, then A with column j from B for each j: the order
ot.SobolIndicesExperiment generates), and ot.SaltelliSensitivityAlgorithm (first order) and
ot.JansenSensitivityAlgorithm (total order) must give /summary/sobol's indices to 1e-10.
Skipped where openturns cannot be imported (scripts/setup.sh installs python3-openturns).
"""

import os
import subprocess
from pathlib import Path

import h5py
import numpy as np
import pytest

ot = pytest.importorskip("openturns")

ROOT = Path(__file__).resolve().parents[2]

STUDY = """
[study]
name = "sobol_openturns"
seed = 17
[model]
nodes = 9
[evaluate]
mode = "eigen"
passive = false
[sweep]
method = "sobol"
samples = 16
bootstrap = 20
[[sweep.parameter]]
path = "model.support_A.k_r_y"
tolerance = "± 20 %"
[[sweep.parameter]]
path = "model.support_B.k_r_z"
distribution = "normal"
relative_std = 0.1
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


def test_sobol_indices_equal_openturns(tmp_path):
    study = tmp_path / "sobol.toml"
    study.write_text(STUDY)
    out = tmp_path / "sobol.h5"
    r = subprocess.run([_buckle(), "run", str(study), "-o", str(out), "--quiet", "--threads", "2"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    with h5py.File(out, "r") as f:
        index = f["/samples/index"][:]
        x = f["/samples/parameters"][:]
        y = f["/samples/F_max_eigen_N"][:]
        g = f["/summary/sobol/F_max_eigen_N"]
        first, total = g["first_order"][:], g["total"][:]
        used = int(g["groups_used"][()])
        n = int(f["/summary/sobol/base_size"][()])
        assert "F_max_N" not in f["/summary/sobol"]  # eigen mode: no ramp, no ramp indices
    p = x.shape[1]
    assert p == 3 and n == 16 and used == n
    assert np.all(np.isfinite(y))
    order = np.argsort(index)
    x, y = x[order], y[order]
    group, role = np.arange(len(y)) // (p + 2), np.arange(len(y)) % (p + 2)
    # OpenTURNS's order: block r (A, B, E_1 .. E_P) of n rows each, group k at row r n + k.
    rows = [np.flatnonzero(role == r)[np.argsort(group[role == r])] for r in range(p + 2)]
    X = ot.Sample(np.vstack([x[i] for i in rows]))
    Y = ot.Sample(np.concatenate([y[i] for i in rows]).reshape(-1, 1))
    # The design is what OpenTURNS expects: E_j equals A but for column j, from B.
    A, B = np.array(X)[:n], np.array(X)[n:2 * n]
    for j in range(p):
        E = np.array(X)[(2 + j) * n:(3 + j) * n]
        expected = A.copy()
        expected[:, j] = B[:, j]
        assert np.array_equal(E, expected)
    saltelli = ot.SaltelliSensitivityAlgorithm(X, Y, n)
    jansen = ot.JansenSensitivityAlgorithm(X, Y, n)
    assert np.all(np.isfinite(first)) and np.all(np.isfinite(total))
    np.testing.assert_allclose(first, np.array(saltelli.getFirstOrderIndices()), rtol=0, atol=1e-10)
    np.testing.assert_allclose(total, np.array(jansen.getTotalOrderIndices()), rtol=0, atol=1e-10)

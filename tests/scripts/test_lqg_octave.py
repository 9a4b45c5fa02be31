"""The integral LQG kind's gains against GNU Octave's control package.

`buckle design --json --matrices` of a small integral_lqg study (one-sample delay, an
anti-aliasing filter, 3 modes) gives each design point's discrete design model and weights;
Octave's `dlqr` and `dare` must give the LQR gain K and its DARE solution, `dlqe` the Kalman
current-estimator gain L (its M) and the prior covariance (its P), to 1e-7 relative. The SciPy
DARE (`scipy.linalg.solve_discrete_are`) must agree as well. Skipped where octave or its
control package is absent (scripts/setup.sh installs them).
"""

import json
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]

STUDY = """
[study]
name = "lqg_octave"
[model]
nodes = 15
[controller]
kind = "integral_lqg"
computation_delay_samples = 1.0
[controller.sensor]
anti_aliasing_order = 2
anti_aliasing_cutoff_Hz = 3000.0
[controller.lqg]
modes = 3
[controller.schedule]
design_loads_N = [0.0, 4000.0]
[controller.modal_basis]
mode = "schedule"
"""


def buckle_bin():
    b = os.environ.get("BUCKLE_BIN")
    if b:
        return b
    for c in (ROOT / "build-ci/bin/buckle", ROOT / "build/bin/buckle"):
        if c.exists():
            return str(c)
    pytest.skip("no buckle binary (set BUCKLE_BIN)")


def octave_with_control():
    octave = shutil.which("octave")
    if not octave:
        pytest.skip("octave is not installed")
    r = subprocess.run([octave, "--no-gui", "-q", "--eval", "pkg load control; disp(1)"], capture_output=True, text=True)
    if r.returncode != 0:
        pytest.skip("octave's control package is not installed")
    return octave


def design(tmp):
    study = Path(tmp) / "lqg.toml"
    study.write_text(STUDY)
    r = subprocess.run([buckle_bin(), "design", str(study), "--json", "--matrices"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


def write(path, m):
    np.savetxt(path, np.atleast_2d(np.array(m, dtype=float)), delimiter=" ", fmt="%.17g")


def rel(a, b):
    return np.linalg.norm(np.array(a) - np.array(b)) / np.linalg.norm(np.array(b))


def test_lqg_gains_match_octave_and_scipy():
    octave = octave_with_control()
    with tempfile.TemporaryDirectory() as tmp:
        d = design(tmp)
        assert d["kind"] == "integral_lqg"
        checked = 0
        for point in d["schedule"]:
            for plane in point["lqg"]:
                names = ["Phi", "Gamma_w", "H", "W", "V", "Phi_aug", "Gamma_aug", "Q", "R"]
                for n in names:
                    write(Path(tmp) / f"{n}.txt", plane[n])
                script = f"""
pkg load control;
cd('{tmp}');
Phi = load('Phi.txt'); Gw = load('Gamma_w.txt'); H = load('H.txt'); W = load('W.txt'); V = load('V.txt');
Pa = load('Phi_aug.txt'); Ga = load('Gamma_aug.txt'); Q = load('Q.txt'); R = load('R.txt');
[K, S] = dlqr(Pa, Ga, Q, R);
X = dare(Pa, Ga, Q, R);
[M, P] = dlqe(Phi, Gw, H, W, V);
save('-ascii', '-double', 'K_oct.txt', 'K'); save('-ascii', '-double', 'S_oct.txt', 'S');
save('-ascii', '-double', 'X_oct.txt', 'X');
save('-ascii', '-double', 'M_oct.txt', 'M'); save('-ascii', '-double', 'P_oct.txt', 'P');
"""
                r = subprocess.run([octave, "--no-gui", "-q", "--eval", script], capture_output=True, text=True)
                assert r.returncode == 0, r.stderr
                load = lambda n: np.loadtxt(Path(tmp) / n, ndmin=2)
                assert rel(plane["K"], load("K_oct.txt")) < 1e-7
                assert rel(plane["X_lqr"], load("S_oct.txt")) < 1e-7
                assert rel(plane["X_lqr"], load("X_oct.txt")) < 1e-7
                assert rel(plane["L"], load("M_oct.txt")) < 1e-7
                assert rel(plane["X_kalman"], load("P_oct.txt")) < 1e-7
                try:
                    from scipy.linalg import solve_discrete_are
                except ImportError:
                    pass
                else:
                    Xs = solve_discrete_are(np.array(plane["Phi_aug"]), np.array(plane["Gamma_aug"]),
                                            np.array(plane["Q"]), np.array(plane["R"]))
                    assert rel(plane["X_lqr"], Xs) < 1e-7
                assert plane["lqr_dare_relative_residual"] < 1e-10
                assert plane["kalman_dare_relative_residual"] < 1e-10
                assert plane["design_loop_spectral_radius"] < 1.0
                checked += 1
        assert checked == 4

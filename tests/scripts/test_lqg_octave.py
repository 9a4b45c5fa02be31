"""The integral LQG kind's gains against GNU Octave's control package.

`buckle design --json --matrices` of a small integral_lqg study (one-sample delay, an
anti-aliasing filter, 3 modes) gives each design point's discrete design model and weights;
Octave's `dlqr` and `dare` must give the LQR gain K and its DARE solution, `dlqe` the Kalman
current-estimator gain L (its M) and the prior covariance (its P), to 1e-7 relative (the LQR's
to 1e-4: see the test). The SciPy
DARE (`scipy.linalg.solve_discrete_are`) must agree as well. Skipped where octave or its
control package is absent (scripts/setup.sh installs them). Every state of the modes is weighted:
with unweighted lightly damped modes the closed-loop eigenvalues lie within 1e-6 of the unit
circle and Octave's `dare` (ordered QZ) refuses the problem ("after reordering, roundoff
changed values"), where buckle's solver takes structured doubling.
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
[controller.lqg]
modes = 3
q_higher = 1e6
q1_dot = 1.0
q_higher_dot = 1.0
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
% The same problems in balanced state units x = D x' (D: Octave's balance, a diagonal of powers of
% two; exact): the modal states (1e-5) and the force buffers (1e2) defeat dare's QZ otherwise.
[Ta, Pab] = balance(Pa, 'noperm'); d = diag(Ta); iD = diag(1 ./ d);
[Kb, Sb] = dlqr(Pab, iD * Ga, diag(d) * Q * diag(d), R);
K = Kb * iD; S = iD * Sb * iD;
X = iD * dare(Pab, iD * Ga, diag(d) * Q * diag(d), R) * iD;
[Tk, Phib] = balance(Phi, 'noperm'); e = diag(Tk); iE = diag(1 ./ e);
[Mb, Pb] = dlqe(Phib, iE * Gw, H * diag(e), W, V);
M = diag(e) * Mb; P = diag(e) * Pb * diag(e);
save('-ascii', '-double', 'K_oct.txt', 'K'); save('-ascii', '-double', 'S_oct.txt', 'S');
save('-ascii', '-double', 'X_oct.txt', 'X');
save('-ascii', '-double', 'M_oct.txt', 'M'); save('-ascii', '-double', 'P_oct.txt', 'P');
"""
                r = subprocess.run([octave, "--no-gui", "-q", "--eval", script], capture_output=True, text=True)
                assert r.returncode == 0, r.stderr
                load = lambda n: np.loadtxt(Path(tmp) / n, ndmin=2)
                def dare_res(A, B, Q, R, X):
                    A, B, Q, R, X = map(np.array, (A, B, Q, R, X))
                    BXA = B.T @ X @ A
                    c = BXA.T @ np.linalg.solve(R + B.T @ X @ B, BXA)
                    return np.linalg.norm(A.T @ X @ A - X - c + Q) / (np.linalg.norm(Q) + np.linalg.norm(X) + np.linalg.norm(A.T @ X @ A) + np.linalg.norm(c))
                # The LQR's DARE is ill-conditioned (slow integral action against 10 kHz): Octave's X
                # has a residual of ~1e-10 against buckle's ~1e-14, which moves K by ~3e-5. So: the
                # gains agree to 1e-4 and buckle's solution is the more accurate of the two.
                args = (plane["Phi_aug"], plane["Gamma_aug"], plane["Q"], plane["R"])
                assert dare_res(*args, plane["X_lqr"]) < 1e-12
                assert dare_res(*args, plane["X_lqr"]) <= dare_res(*args, load("S_oct.txt"))
                assert rel(plane["K"], load("K_oct.txt")) < 1e-4
                assert rel(plane["X_lqr"], load("S_oct.txt")) < 1e-4
                assert rel(plane["X_lqr"], load("X_oct.txt")) < 1e-4
                assert rel(plane["L"], load("M_oct.txt")) < 1e-7
                assert rel(plane["X_kalman"], load("P_oct.txt")) < 1e-7
                try:
                    from scipy.linalg import solve_discrete_are
                except ImportError:
                    pass
                else:
                    Xs = solve_discrete_are(np.array(plane["Phi_aug"]), np.array(plane["Gamma_aug"]),
                                            np.array(plane["Q"]), np.array(plane["R"]))
                    assert rel(plane["X_lqr"], Xs) < 1e-4
                assert plane["lqr_dare_relative_residual"] < 1e-10
                assert plane["kalman_dare_relative_residual"] < 1e-10
                assert plane["design_loop_spectral_radius"] < 1.0
                checked += 1
        assert checked == 4

"""The example scripts of examples/python run end to end on small sizes (a few seconds each):
Fig. 4 written as a PNG with the paper's F_cr and passive load, the OpenTURNS Sobol indices
printed for the three stiffness groups, the SciPy search ending no worse than its start."""

import os
import re
import subprocess
import sys
from pathlib import Path

import buckle

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples" / "python"


def run(script, *args, cwd):
    env = dict(os.environ, PYTHONPATH=str(Path(buckle.__file__).parent))
    return subprocess.run([sys.executable, str(EXAMPLES / script), *args], cwd=cwd, env=env, check=True,
                          capture_output=True, text=True, timeout=120).stdout


def test_fig4(tmp_path):
    out = run("fig4_deflection.py", "-o", str(tmp_path / "fig4.png"), "--ramp-rate", "4000", cwd=tmp_path)
    assert (tmp_path / "fig4.png").stat().st_size > 10000
    assert "F_cr 3206.2 N" in out
    F_adm = float(re.search(r"passive F_adm ([0-9.]+) N", out).group(1))
    assert 2700 < F_adm < 2900  # the faster ramp runs a little further than the paper's 2858 N


def test_openturns_sobol(tmp_path):
    out = run("openturns_sobol.py", "--size", "8", cwd=tmp_path)
    assert "over 40 evaluations" in out
    rows = [line.split() for line in out.splitlines() if line.startswith("model.")]
    assert [r[0] for r in rows] == ["model.support_A.k_r_y", "model.support_B.k_r_y", "model.support_A.k_p_y"]


def test_scipy_tune_q(tmp_path):
    out = run("scipy_tune_q.py", "--evaluations", "6", cwd=tmp_path)
    start = float(re.search(r"start: .*F_max_eigen ([0-9.]+) N", out).group(1))
    best = float(re.search(r"best: .*F_max_eigen ([0-9.]+) N", out).group(1))
    assert abs(start - 3709.8) < 0.5 and best >= start

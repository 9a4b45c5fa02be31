#!/usr/bin/python3
"""buckle.evaluate() (the Python module) against `buckle run` on the same rows: the first N
samples of studies/stiffness_tolerance_mc.toml (--samples N; default 200) on T threads (default
2). The rows are taken from the file `buckle run` writes (/samples/parameters), so both evaluate
the same values; every output is also checked to be bit for bit the same. Wall time of each,
REPS interleaved rounds (default 5), medians and the ratio. Goal: evaluate() within 10 % of
`buckle run`. Not part of the test run.

    /usr/bin/python3 bench/python_evaluate.py [--build build-ci] [--samples 200] [--threads 2] [--reps 5]
"""

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import h5py
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
STUDY = ROOT / "studies" / "stiffness_tolerance_mc.toml"


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--build", default="build-ci", help="build folder (bin/buckle, python/)")
    p.add_argument("--samples", type=int, default=200)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--reps", type=int, default=5)
    a = p.parse_args()
    build = ROOT / a.build
    sys.path.insert(0, str(build / "python"))
    import buckle

    study = buckle.Study.from_file(str(STUDY))
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "run.h5"
        run = [str(build / "bin" / "buckle"), "run", str(STUDY), "--samples", str(a.samples),
               "--threads", str(a.threads), "-o", str(out), "--force"]
        subprocess.run(run, check=True, capture_output=True)
        with h5py.File(out, "r") as f:
            rows = f["samples/parameters"][()]
            stored = {k: f["samples"][k][()] for k in ("F_max_N", "F_adm_passive_N", "F_cr_N", "F_cr_reduced_N")}
        r = buckle.evaluate(study, rows, threads=a.threads)
        for k, v in stored.items():
            assert r[k].tobytes() == v.tobytes(), f"{k} differs from buckle run"
        t_run, t_eval = [], []
        for _ in range(a.reps):
            t0 = time.perf_counter()
            subprocess.run(run, check=True, capture_output=True)
            t_run.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            buckle.evaluate(study, rows, threads=a.threads)
            t_eval.append(time.perf_counter() - t0)
    m_run, m_eval = statistics.median(t_run), statistics.median(t_eval)
    print(f"{a.samples} rows of {STUDY.name}, {a.threads} threads, {a.reps} interleaved rounds")
    print(f"  buckle run       median {m_run:7.3f} s   ({', '.join(f'{t:.3f}' for t in t_run)})")
    print(f"  buckle.evaluate  median {m_eval:7.3f} s   ({', '.join(f'{t:.3f}' for t in t_eval)})")
    print(f"  evaluate / run   {m_eval / m_run:.3f}")


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""Fault injection on `buckle run`: kill a run again and again, resume it, and check that no
committed row is ever lost and that the final file equals an uninterrupted run.

Each kill is drawn at random (reproducibly from --seed):
  * at a row count: BUCKLE_TEST_STOP_AFTER_ROWS=N makes the writer stop its own process after
    the first flush with at least N rows committed (engine/runner/batch_runner.cc), and the
    stopped process is then killed with SIGKILL, SIGTERM or SIGINT (the last two after SIGCONT:
    the process must flush and exit 130);
  * at a moment: SIGKILL after a random delay (also in the first milliseconds, while the file
    is being created).
Every kill after the first hits a `--resume` of the file. After each kill, `check-results` must
accept the file (or it must not exist yet) and the rows committed before must still be there.

  tests/faults/fault_campaign.py [--kills 30] [--samples 200] [--seed 1] [--keep DIR]

The README's test command runs a short version through tests/faults/test_faults.py.
Needs Debian's python3 with h5py (/usr/bin/python3) and a built buckle ($BUCKLE_BIN, else
build-ci/bin/buckle).
"""

import argparse
import os
import random
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import h5py
import numpy as np

ROOT = Path(__file__).resolve().parents[2]

# Cheap samples (7 nodes, a short fast ramp, both evaluations, traces): about 4 ms each on one
# core, so a 200-sample run takes about a second and has several flushes of 64 rows.
CHEAP_STUDY = """[study]
name = "fault_campaign"
seed = 5
[model]
nodes = 7
[load]
start_N = 2000.0
end_N = 3000.0
ramp_rate_N_per_s = 4000.0
[sweep]
method = "monte_carlo"
samples = {samples}
[[sweep.parameter]]
path = "model.support_A.k_r_y"
distribution = "normal"
relative_std = 0.8
[[sweep.parameter]]
path = "imperfection.force_N"
distribution = "lognormal"
relative_std = 0.5
[evaluate]
mode = "both"
passive = true
traces = 4
"""

# What a finished run may exit with: 0 all samples ok, 1 some failed (the cheap study has
# samples whose k_r draws negative).
FINISHED = (0, 1)


def buckle_binary():
    for candidate in (os.environ.get("BUCKLE_BIN"), ROOT / "build-ci" / "bin" / "buckle",
                      ROOT / "build" / "bin" / "buckle"):
        if candidate and Path(candidate).is_file():
            return str(candidate)
    raise SystemExit("no buckle binary: set BUCKLE_BIN or build (scripts/test.sh builds build-ci)")


def run_command(study, output, resume, threads=2):
    cmd = [buckle_binary(), "run", str(study), "-o", str(output), "--threads", str(threads), "--quiet"]
    if resume:
        cmd.append("--resume")
    return cmd


def committed(path):
    """The set of committed row positions of a results file (empty if there is no file)."""
    if not Path(path).exists():
        return set()
    with h5py.File(path, "r", locking=False) as f:
        return set(np.flatnonzero(f["samples/completed"][()]).tolist())


def check_results(path):
    r = subprocess.run([buckle_binary(), "check-results", str(path)], capture_output=True, text=True,
                       timeout=120)
    return r.returncode, r.stdout + r.stderr


def same_results(a, b):
    """Differences between two results files' /samples and /traces (wall times excepted)."""
    problems = []
    with h5py.File(a, "r", locking=False) as fa, h5py.File(b, "r", locking=False) as fb:
        for group in ("samples", "traces"):
            if (group in fa) != (group in fb):
                problems.append(f"/{group}: in one file only")
                continue
            if group not in fa:
                continue
            names = []
            fa[group].visit(lambda n: names.append(n) if isinstance(fa[group][n], h5py.Dataset) else None)
            for name in names:
                if name.endswith("wall_time_s"):
                    continue
                x, y = fa[group][name][()], fb[group].get(name)
                if y is None:
                    problems.append(f"/{group}/{name}: missing")
                    continue
                y = y[()]
                same = np.array_equal(x, y, equal_nan=True) if x.dtype.kind == "f" else np.array_equal(x, y)
                if not same:
                    problems.append(f"/{group}/{name}: differs")
    return problems


def wait_stopped(proc, timeout_s=120):
    """Waits until `proc` is stopped (state T) or has ended; True if stopped."""
    deadline = time.monotonic() + timeout_s
    stat = Path(f"/proc/{proc.pid}/stat")
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            return False
        try:
            state = stat.read_text().rsplit(")", 1)[1].split()[0]
        except (OSError, IndexError):
            state = ""
        if state == "T":
            return True
        time.sleep(0.005)
    raise TimeoutError(f"buckle (pid {proc.pid}) neither stopped nor ended in {timeout_s} s")


def one_kill(rng, study, output, samples, done, log):
    """Starts a run (a resume if the file exists) on 1 or 2 threads, kills it as drawn; returns
    a description and the exit code. `done`: rows committed before."""
    resume = Path(output).exists()
    threads = rng.choice([1, 2])
    env = dict(os.environ)
    how = rng.choice(["rows-kill", "rows-kill", "rows-term", "rows-int", "moment"])
    if how.startswith("rows"):
        rows = rng.randrange(done + 1, samples)
        env["BUCKLE_TEST_STOP_AFTER_ROWS"] = str(rows)
        proc = subprocess.Popen(run_command(study, output, resume, threads), env=env, stdout=log, stderr=log)
        if not wait_stopped(proc):
            return f"{how} at {rows} rows: finished first (exit {proc.returncode})", proc.returncode
        if how == "rows-kill":
            proc.send_signal(signal.SIGKILL)
        else:
            proc.send_signal(signal.SIGTERM if how == "rows-term" else signal.SIGINT)
            proc.send_signal(signal.SIGCONT)
        code = proc.wait(timeout=120)
        return f"{how} at {rows} rows ({threads} threads)", code
    delay = rng.choice([rng.uniform(0.0, 0.05), rng.uniform(0.05, 1.0)])
    proc = subprocess.Popen(run_command(study, output, resume, threads), env=env, stdout=log, stderr=log)
    time.sleep(delay)
    proc.send_signal(signal.SIGKILL)
    code = proc.wait(timeout=120)
    return f"SIGKILL after {delay * 1000:.0f} ms ({threads} threads)", code


def campaign(workdir, kills=30, samples=200, seed=1, echo=print):
    """Runs the campaign in `workdir`; returns a list of problems (empty: all held)."""
    workdir = Path(workdir)
    rng = random.Random(seed)
    study = workdir / "study.toml"
    study.write_text(CHEAP_STUDY.format(samples=samples))
    reference = workdir / "reference.h5"
    ref = subprocess.run(run_command(study, reference, False), capture_output=True, text=True, timeout=600)
    if ref.returncode not in FINISHED:
        return [f"the uninterrupted run failed (exit {ref.returncode}): {ref.stderr}"]
    output = workdir / "killed.h5"
    problems = []
    kept = set()
    with open(workdir / "buckle.log", "w") as log:
        for k in range(kills):
            what, code = one_kill(rng, study, output, samples, len(kept), log)
            now = committed(output)
            ok_code = code in (-signal.SIGKILL, 130) + FINISHED
            echo(f"kill {k + 1:2d}: {what}: exit {code}, {len(now)} of {samples} rows committed")
            if not ok_code:
                problems.append(f"kill {k + 1} ({what}): exit code {code}")
            if not kept <= now:
                problems.append(f"kill {k + 1} ({what}): {len(kept - now)} committed rows lost")
            if output.exists():
                rc, text = check_results(output)
                if rc != 0:
                    problems.append(f"kill {k + 1} ({what}): check-results: {text.strip()}")
            partials = [p.name for p in workdir.iterdir() if ".partial-" in p.name]
            if len(partials) > 1:
                problems.append(f"kill {k + 1} ({what}): partial files pile up: {partials}")
            kept = now
            if len(kept) == samples:  # complete: start the next round afresh
                problems += [f"round ending at kill {k + 1}: {p}" for p in same_results(reference, output)]
                output.unlink()
                kept = set()
        final = subprocess.run(run_command(study, output, output.exists()), capture_output=True, text=True,
                               timeout=600)
    if final.returncode not in FINISHED:
        problems.append(f"the final resume failed (exit {final.returncode}): {final.stderr}")
    else:
        problems += [f"final file: {p}" for p in same_results(reference, output)]
        rc, text = check_results(output)
        if rc != 0:
            problems.append(f"final file: check-results: {text.strip()}")
    return problems


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--kills", type=int, default=30)
    parser.add_argument("--samples", type=int, default=200)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--keep", help="work in this directory and keep it")
    a = parser.parse_args()
    if a.keep:
        Path(a.keep).mkdir(parents=True, exist_ok=True)
        problems = campaign(a.keep, a.kills, a.samples, a.seed)
    else:
        with tempfile.TemporaryDirectory() as d:
            problems = campaign(d, a.kills, a.samples, a.seed)
    for p in problems:
        print("PROBLEM:", p)
    print("all rows kept, final file equal" if not problems else f"{len(problems)} problems")
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()

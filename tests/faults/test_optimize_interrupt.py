"""Ctrl-C (SIGINT) during `buckle optimize`, and `--resume`, end to end through the binary.

The process is stopped at a point the test chooses by the test hook
BUCKLE_TEST_STOP_BEFORE_EVALUATION=K (engine/optimize/optimizer.cc: SIGSTOP once, when the file
holds K - 1 evaluations and evaluation K, or the confirmation, is about to begin); the test then
queues SIGINT and continues it (SIGCONT). For a second interrupt it waits until the first has
been taken (/proc/PID/status: SIGINT no longer pending) and sends another while the evaluation
(or the confirmation) in progress still runs; those take 0.2-1 s here against the ~1 ms the
test needs between the two signals.

What must hold:
  - one interrupt: the evaluation in progress is finished and recorded, the search stops, the
    best design so far is written as <stem>_best.toml, the file is valid (check-results), the
    output says "interrupted after K evaluations", exit 130; the confirmation is left to
    --resume;
  - two interrupts: the process ends at once; every evaluation finished before is in the
    file's history (flushed one by one), the file is valid, the best study file holds the best
    of them;
  - --resume: the history is kept and continued up to max_evaluations in all, the local method
    restarting at the best design so far (its evaluations equal a fresh run started there; a
    global method's local_algorithm), or only the confirmation when the search had ended; a
    different study is refused (exit 2).

Before this behaviour, history rows were flushed every 5 evaluations and the best study was
written only at the very end: a second Ctrl-C during the confirmation left a history of length 0
and no best study, and there was no --resume.
"""

import json
import os
import re
import signal
import subprocess
import sys
import time
import tomllib
from pathlib import Path

import h5py
import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
import fault_campaign  # noqa: E402

BUCKLE = fault_campaign.buckle_binary()
MAX_EVALUATIONS = 6

# A robust study whose evaluations take long enough to be interrupted (24 inner samples of a
# 7-node model on one thread, ~0.3 s) and whose confirmation too (2 x 32 fresh samples).
STUDY = """# A robust optimisation for the interrupt tests
[study]
name = "optimize_interrupt"
seed = 3
[model]
nodes = 7
[load]
start_N = 2000.0
end_N = 6000.0
ramp_rate_N_per_s = 4000.0
[optimize]
algorithm = "LN_BOBYQA"
objective = "eigen"
robust = "quantile"
quantile = 0.25
inner_samples = 24
fresh_samples = 32
max_evaluations = {max_evaluations}
seed = 7

[[optimize.variable]]
path = "controller.q.q1_y"   # both planes tied
tie = ["controller.q.q1_z"]
low = 1e10
high = 1e14

[[optimize.variable]]
path = "controller.highpass_cutoff_Hz"
low = 50.0
high = 500.0

[sweep]
method = "monte_carlo"
samples = 24
[[sweep.parameter]]
path = "model.support_A.k_r_y"
distribution = "uniform"
tolerance = "± 20 %"
[[sweep.parameter]]
path = "model.support_B.k_l_z"
distribution = "uniform"
tolerance = "± 20 %"
"""

VARIABLES = ["controller.q.q1_y", "controller.highpass_cutoff_Hz"]


@pytest.fixture
def study(tmp_path):
    path = tmp_path / "study.toml"
    path.write_text(STUDY.format(max_evaluations=MAX_EVALUATIONS))
    return path


def optimize(study, out, *extra, env=None):
    return subprocess.run([BUCKLE, "optimize", str(study), "-o", str(out), "--threads", "1", "--quiet", *extra],
                          capture_output=True, text=True, timeout=300, env=env)


def stopped_before(study, out, evaluation, *extra):
    """`buckle optimize` stopped by the hook before evaluation `evaluation` (or the confirmation)."""
    env = dict(os.environ, BUCKLE_TEST_STOP_BEFORE_EVALUATION=str(evaluation))
    proc = subprocess.Popen([BUCKLE, "optimize", str(study), "-o", str(out), "--threads", "1", "--quiet", *extra],
                            env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert fault_campaign.wait_stopped(proc), "the run ended before the hook stopped it"
    return proc


def sigint_taken(proc, timeout_s=60):
    """Waits until the process runs again and no SIGINT is pending (its handler has taken it)."""
    deadline = time.monotonic() + timeout_s
    bit = 1 << (signal.SIGINT - 1)
    while time.monotonic() < deadline:
        try:
            status = Path(f"/proc/{proc.pid}/status").read_text()
        except OSError:
            return
        fields = dict(line.split(":", 1) for line in status.splitlines() if ":" in line)
        pending = int(fields["SigPnd"], 16) | int(fields["ShdPnd"], 16)
        if not fields["State"].strip().startswith("T") and not pending & bit:
            return
        time.sleep(0.0005)
    raise TimeoutError("SIGINT still pending")


def interrupt(proc, times):
    """SIGINT to a stopped process, continued; a second SIGINT once the first is taken."""
    proc.send_signal(signal.SIGINT)
    proc.send_signal(signal.SIGCONT)
    if times == 2:
        sigint_taken(proc)
        proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=300)
    return proc.returncode, out, err


def history(path):
    with h5py.File(path, "r", locking=False) as f:
        n = int(f["optimization/history"].attrs["length"])
        h = f["optimization/history"]
        return {
            "variables": h["variables"][:n],
            "objective": h["objective"][:n],
            "status": [s.decode() for s in h["status"][:n]],
            "result": f["optimization/result"][()].decode(),
            "completed": f["samples/completed"][()].copy(),
        }


def argmax(h):
    ok = [k for k, s in enumerate(h["status"]) if s == "ok"]
    return max(ok, key=lambda k: (h["objective"][k], -k))


def best_study_values(path):
    t = tomllib.loads(Path(path).read_text())
    return [t["controller"]["q"]["q1_y"], t["controller"]["highpass_cutoff_Hz"]], t


def check_results_ok(path):
    code, text = fault_campaign.check_results(path)
    assert code == 0, text


def assert_best_study_is_best_of(out, h):
    values, t = best_study_values(out.with_name(out.stem + "_best.toml"))
    k = argmax(h)
    assert values == list(h["variables"][k]), (values, h["variables"][k])
    assert t["controller"]["q"]["q1_z"] == values[0]  # the tie


def test_one_interrupt_finishes_the_evaluation_in_progress_then_resume_continues(tmp_path, study):
    out = tmp_path / "opt.h5"
    code, stdout, stderr = interrupt(stopped_before(study, out, 3), times=1)
    assert code == 130, stderr
    assert "interrupted after 3 evaluations" in stdout, stdout
    assert "not confirmed" in stdout and "--resume" in stdout, stdout
    h = history(out)
    assert len(h["objective"]) == 3 and h["status"] == ["ok"] * 3  # the one in progress is kept
    assert h["result"] == "interrupted"
    assert not h["completed"].any()  # the confirmation is left to --resume
    check_results_ok(out)
    assert_best_study_is_best_of(out, h)
    best_text = out.with_name("opt_best.toml").read_text()
    assert "# A robust optimisation for the interrupt tests\n" in best_text  # the study's own comments
    assert 'path = "controller.q.q1_y"   # both planes tied\n' in best_text

    r = optimize(study, out, "--resume")
    assert r.returncode == 0, r.stderr
    assert f"{MAX_EVALUATIONS} evaluations): stopped after max_evaluations = {MAX_EVALUATIONS}" in r.stdout, r.stdout
    assert "resumed        3 evaluations from the file; LN_BOBYQA restarted at the best of them" in r.stdout, r.stdout
    g = history(out)
    assert len(g["objective"]) == MAX_EVALUATIONS  # max_evaluations counts the old ones
    assert np.array_equal(g["variables"][:3], h["variables"]) and np.array_equal(g["objective"][:3], h["objective"])
    assert list(g["variables"][3]) == list(h["variables"][argmax(h)])  # restarted at the best so far
    assert g["result"] == "MAXEVAL_REACHED"
    assert g["completed"].all()
    check_results_ok(out)
    assert_best_study_is_best_of(out, g)

    # The restart is a fresh BOBYQA from that design: the same evaluations as a new run of the
    # interrupted run's best study (its start is that design) with the remaining budget.
    restart = tmp_path / "restart.toml"
    restart.write_text(best_text.replace(f"max_evaluations = {MAX_EVALUATIONS}", f"max_evaluations = {MAX_EVALUATIONS - 3}"))
    fresh = tmp_path / "restart.h5"
    assert optimize(restart, fresh).returncode == 0
    f = history(fresh)
    assert np.array_equal(f["variables"], g["variables"][3:]) and np.array_equal(f["objective"], g["objective"][3:])


def test_two_interrupts_during_an_evaluation_stop_at_once_with_the_history_kept(tmp_path, study):
    out = tmp_path / "opt.h5"
    code, stdout, stderr = interrupt(stopped_before(study, out, 4), times=2)
    assert code == -signal.SIGINT, (code, stdout, stderr)
    h = history(out)
    assert len(h["objective"]) == 3 and h["status"] == ["ok"] * 3  # every finished evaluation
    assert h["result"] == "not_ended"
    check_results_ok(out)
    assert_best_study_is_best_of(out, h)
    # --resume continues that history.
    r = optimize(study, out, "--resume")
    assert r.returncode == 0, r.stderr
    g = history(out)
    assert len(g["objective"]) == MAX_EVALUATIONS and np.array_equal(g["objective"][:3], h["objective"])


def test_two_interrupts_during_the_confirmation_keep_the_history_and_the_best_study(tmp_path, study):
    out = tmp_path / "opt.h5"
    code, stdout, stderr = interrupt(stopped_before(study, out, MAX_EVALUATIONS + 1), times=2)
    assert code == -signal.SIGINT, (code, stdout, stderr)
    h = history(out)
    assert len(h["objective"]) == MAX_EVALUATIONS and h["status"] == ["ok"] * MAX_EVALUATIONS
    assert h["result"] == "MAXEVAL_REACHED"  # the search had ended
    check_results_ok(out)
    assert_best_study_is_best_of(out, h)
    # --resume only confirms: no new evaluation.
    r = optimize(study, out, "--resume", "--json")
    assert r.returncode == 0, r.stderr
    j = json.loads(r.stdout)
    assert j["stop_reason"] == f"stopped after max_evaluations = {MAX_EVALUATIONS}" and j["result"] == "MAXEVAL_REACHED"
    assert j["evaluations"] == j["evaluations_from_file"] == MAX_EVALUATIONS and j["restarted_with"] is None
    assert j["confirmed"] and not j["interrupted"] and j["F_max_confirmed_N"] > 2000
    g = history(out)
    assert np.array_equal(g["objective"], h["objective"]) and g["completed"].all()


def test_one_interrupt_during_the_confirmation_then_resume_gives_the_uninterrupted_file(tmp_path, study):
    whole = tmp_path / "whole.h5"
    assert optimize(study, whole).returncode == 0
    out = tmp_path / "opt.h5"
    code, stdout, stderr = interrupt(stopped_before(study, out, MAX_EVALUATIONS + 1), times=1)
    assert code == 130, stderr
    assert f"stopped after max_evaluations = {MAX_EVALUATIONS}" in stdout and "not confirmed" in stdout, stdout
    check_results_ok(out)
    r = optimize(study, out, "--resume")
    assert r.returncode == 0, r.stderr
    assert fault_campaign.same_results(whole, out) == []
    a, b = history(whole), history(out)
    assert np.array_equal(a["variables"], b["variables"]) and np.array_equal(a["objective"], b["objective"])
    assert out.with_name("opt_best.toml").read_text().split("\n", 3)[3] == \
        whole.with_name("whole_best.toml").read_text().split("\n", 3)[3]  # the same study text


def test_resume_refuses_another_study_and_a_missing_file(tmp_path, study):
    out = tmp_path / "opt.h5"
    assert optimize(study, out).returncode == 0
    before = out.read_bytes()
    other = tmp_path / "other.toml"
    other.write_text(study.read_text().replace("end_N = 6000.0", "end_N = 5000.0"))
    r = optimize(other, out, "--resume")
    assert r.returncode == 2, r.stdout + r.stderr
    assert f"{out}: was written by a different study" in r.stderr and "--resume needs the same study text" in r.stderr
    assert r.stderr.count("\n") == 1, r.stderr
    assert out.read_bytes() == before
    r = optimize(study, tmp_path / "none.h5", "--resume")
    assert r.returncode == 2 and "none.h5: --resume needs the results file of an earlier" in r.stderr, r.stderr


def test_resume_of_a_global_search_runs_its_local_algorithm_from_the_best_design(tmp_path):
    study = tmp_path / "global.toml"
    study.write_text(STUDY.format(max_evaluations=MAX_EVALUATIONS).replace(
        'algorithm = "LN_BOBYQA"', 'algorithm = "GN_DIRECT_L"\nlocal_algorithm = "LN_COBYLA"'))
    out = tmp_path / "global.h5"
    code, stdout, stderr = interrupt(stopped_before(study, out, 4), times=1)
    assert code == 130 and "interrupted after 4 evaluations" in stdout, (code, stdout, stderr)
    h = history(out)
    r = optimize(study, out, "--resume", "--json")
    assert r.returncode == 0, r.stderr
    j = json.loads(r.stdout)
    assert j["restarted_with"] == "LN_COBYLA" and j["evaluations_from_file"] == 4
    assert j["evaluations"] == MAX_EVALUATIONS
    g = history(out)
    assert list(g["variables"][4]) == list(h["variables"][argmax(h)])  # COBYLA starts at the best


def test_resume_from_a_best_design_on_a_bound(tmp_path):
    """The start on the upper bounds: the first evaluation lies at 10^log10(200) = 200.00000000000003,
    an ulp above high = 200, and is the best of a run interrupted after it; the restart begins
    there, clamped to the bounds (and passes through log10 the same way again)."""
    study = tmp_path / "bound.toml"
    study.write_text(STUDY.format(max_evaluations=3).replace("high = 1e14", "high = 1e12").replace(
        "high = 500.0", "high = 200.0"))
    out = tmp_path / "bound.h5"
    code, stdout, stderr = interrupt(stopped_before(study, out, 1), times=1)
    assert code == 130 and "interrupted after 1 evaluation\n" in stdout, (code, stdout, stderr)
    first = history(out)["variables"][0]
    assert first[1] > 200.0  # outside the bound by rounding
    r = optimize(study, out, "--resume")
    assert r.returncode == 0, r.stdout + r.stderr
    g = history(out)
    assert len(g["objective"]) == 3 and list(g["variables"][1]) == list(first)  # that design again


def test_help_describes_resume_with_an_example():
    r = subprocess.run([BUCKLE, "optimize", "--help"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0
    text = " ".join(r.stdout.split())
    assert "--resume" in text and "count towards max_evaluations" in text and "restarts from the best design" in text
    assert "Example: buckle optimize studies/optimize_q.toml -o results/optimize_q.h5" in text
    assert "buckle optimize studies/optimize_q.toml -o results/optimize_q.h5 --resume" in text


def test_the_readme_optimize_example_is_a_valid_study(tmp_path):
    """The [optimize] block of the README's Optimisation section, as a study file."""
    readme = (fault_campaign.ROOT / "README.md").read_text()
    section = readme.split("## Optimisation", 1)[1]
    block = re.search(r"```toml\n(.*?)```", section, re.S).group(1)
    path = tmp_path / "readme.toml"
    path.write_text(block)
    r = subprocess.run([BUCKLE, "show", str(path)], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr

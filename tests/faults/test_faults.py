"""Fault injection on the buckle CLI (run by the README's test command with Debian's python3):
a full disk, a second run with --force over a live one, a file replaced under a writer, grids
beyond 64 bits, extreme values, stale partial files, an empty -o, a truncated file, and the
kill/resume campaign of fault_campaign.py (short version).

Each test fails on a buckle without the behaviour it names (exit 139 on a full disk, exit 0
with the first run's rows lost, '0 samples' for 65536^4 points, exit 3 on 1e300, ...).
"""

import os
import resource
import signal
import subprocess
import sys
import time
from pathlib import Path

import h5py
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
import fault_campaign  # noqa: E402

BUCKLE = fault_campaign.buckle_binary()
EXIT_OK = (0, 1, 2, 130)


def buckle(*args, env=None, preexec_fn=None, timeout=300):
    return subprocess.run([BUCKLE, *map(str, args)], capture_output=True, text=True, timeout=timeout, env=env,
                          preexec_fn=preexec_fn)


@pytest.fixture
def study(tmp_path):
    path = tmp_path / "study.toml"
    path.write_text(fault_campaign.CHEAP_STUDY.format(samples=200))
    return path


def partial_files(directory):
    return sorted(p.name for p in Path(directory).iterdir() if ".partial-" in p.name)


# ---- a full disk ---------------------------------------------------------------------------

def small_file_limit():
    """In the child: writes beyond 64 KiB fail with EFBIG ('File too large') instead of a
    signal, the way a full disk fails them with ENOSPC."""
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    resource.setrlimit(resource.RLIMIT_FSIZE, (64 * 1024, 64 * 1024))


def test_full_disk_at_creation_is_exit_2_and_leaves_nothing(tmp_path, study):
    out = tmp_path / "out.h5"
    r = buckle("run", study, "-o", out, "--threads", "1", preexec_fn=small_file_limit)
    assert r.returncode == 2, f"exit {r.returncode} (139 is the crash in HDF5's exit handler)\n{r.stderr}"
    assert "File too large" in r.stderr and "cannot create results file" in r.stderr, r.stderr
    assert r.stderr.count("\n") == 1, f"one line, not HDF5's stack or destructor messages:\n{r.stderr}"
    assert not out.exists() and partial_files(tmp_path) == []


def test_full_disk_with_force_leaves_the_existing_file_untouched(tmp_path, study):
    out = tmp_path / "out.h5"
    assert buckle("run", study, "-o", out, "--samples", "20", "--quiet").returncode in (0, 1)
    before = out.read_bytes()
    r = buckle("run", study, "-o", out, "--force", preexec_fn=small_file_limit)
    assert r.returncode == 2, r.stderr
    assert out.read_bytes() == before
    assert partial_files(tmp_path) == []


def test_full_tmpfs_at_creation(tmp_path, study):
    """The same on a real full file system (ENOSPC), where the machine allows a tmpfs mount."""
    mnt = tmp_path / "small"
    mnt.mkdir()
    if os.geteuid() != 0 or subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", str(mnt)],
                                           capture_output=True).returncode != 0:
        pytest.skip("cannot mount a tmpfs here")
    try:
        r = buckle("run", study, "-o", mnt / "c.h5", "--threads", "1")
        assert r.returncode == 2, f"exit {r.returncode}\n{r.stderr}"
        assert "No space left on device" in r.stderr, r.stderr
        assert list(mnt.iterdir()) == []
    finally:
        subprocess.run(["umount", str(mnt)])


# ---- --force over a live run, a file replaced under its writer -------------------------------

def stopped_writer(study, out, rows=64):
    """A `buckle run` stopped by its test hook after `rows` committed rows (holding its file)."""
    env = dict(os.environ, BUCKLE_TEST_STOP_AFTER_ROWS=str(rows))
    proc = subprocess.Popen([BUCKLE, "run", str(study), "-o", str(out), "--threads", "1", "--quiet"], env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert fault_campaign.wait_stopped(proc), "the run ended before its first flush"
    return proc


def test_force_refuses_a_file_another_run_writes(tmp_path, study):
    out = tmp_path / "same.h5"
    first = stopped_writer(study, out)
    try:
        r = buckle("run", study, "-o", out, "--samples", "30", "--force")
        assert r.returncode == 2, f"exit {r.returncode}: the live run's file was replaced\n{r.stderr}"
        assert "open in another process" in r.stderr, r.stderr
    finally:
        first.send_signal(signal.SIGCONT)
    _, err = first.communicate(timeout=300)
    assert first.returncode in (0, 1), err
    with h5py.File(out, "r") as f:
        assert f["samples/completed"][()].sum() == 200  # all of the first run's rows


def test_a_writer_whose_file_is_replaced_fails_loudly(tmp_path, study):
    out = tmp_path / "live.h5"
    other = tmp_path / "other.h5"
    assert buckle("run", study, "-o", other, "--samples", "5", "--quiet").returncode in (0, 1)
    writer = stopped_writer(study, out)
    os.replace(other, out)
    writer.send_signal(signal.SIGCONT)
    _, err = writer.communicate(timeout=300)
    assert writer.returncode == 2, f"exit {writer.returncode}: reported success into a replaced file\n{err}"
    assert "was replaced, moved or removed by another process" in err, err


# ---- bad input never reaches exit 3 ------------------------------------------------------------

def test_grid_beyond_64_bits_is_refused_naming_the_sweep(tmp_path):
    axes = ["imperfection.force_N", "imperfection.angle_deg", "load.end_N", "load.start_N"]
    text = '[study]\nname = "g"\n[sweep]\nmethod = "grid"\n' + "".join(
        f'[[sweep.parameter]]\npath = "{a}"\nlinspace = [1, 2, 65536]\n' for a in axes)
    path = tmp_path / "grid.toml"
    path.write_text(text)
    for cmd in (["run", path, "-o", tmp_path / "g.h5"], ["run", path, "--dry-run"]):
        r = buckle(*cmd)
        assert r.returncode == 2, f"exit {r.returncode} ('0 samples' was a valid empty file)\n{r.stdout}{r.stderr}"
        assert "sweep" in r.stderr and "65536 x 65536 x 65536 x 65536" in r.stderr, r.stderr
    assert not (tmp_path / "g.h5").exists()


EXTREME = [("beam_radius_m", "1e300"), ("beam_radius_m", "1e-300"), ("beam_length_m", "1e300"),
           ("beam_youngs_modulus_Pa", "1e300"), ("beam_density_kg_per_m3", "1e-300"),
           ("support_A.k_l_y", "1e300"), ("support_B.k_r_z", "1e300"), ("extension_radius_m", "1e-300")]


@pytest.mark.parametrize("key,value", EXTREME)
def test_extreme_values_are_refused_with_key_and_range(tmp_path, key, value):
    path = tmp_path / "x.toml"
    path.write_text(f"[model]\nnodes = 7\n{key} = {value}\n")
    r = buckle("model", path)
    assert r.returncode == 2, f"exit {r.returncode}\n{r.stderr}"
    assert f"x.toml:3:" in r.stderr and f"model.{key}" in r.stderr and "must be" in r.stderr, r.stderr
    assert "[" in r.stderr  # the valid range


# The ends of the valid ranges: every command computes or refuses with exit 2, never 3.
EDGES = [("beam_density_kg_per_m3", "1e-6"), ("extension_radius_m", "1e-5"), ("extension_radius_m", "1.0"),
         ("beam_youngs_modulus_Pa", "1e5"), ("support_A.k_l_y", "1e15"), ("support_A.k_r_y", "1e12"),
         ("support_A.k_p_y", "0.0"), ("admissible_deflection_m", "1e-9")]


@pytest.mark.parametrize("key,value", EDGES)
def test_values_at_the_range_ends_never_give_exit_3(tmp_path, key, value):
    path = tmp_path / "x.toml"
    path.write_text(f"[model]\nnodes = 7\n{key} = {value}\n[load]\nstart_N = 2000.0\nend_N = 3000.0\n"
                    f"ramp_rate_N_per_s = 4000.0\n")
    for cmd in ("model", "stability", "simulate", "design"):
        r = buckle(cmd, path)
        assert r.returncode in (0, 2), f"buckle {cmd} {key} = {value}: exit {r.returncode}\n{r.stderr}"
        if r.returncode == 2:
            assert r.stderr.startswith("buckle: error: ") and r.stderr.count("\n") == 1, r.stderr


# ---- small ones ------------------------------------------------------------------------------

def test_stale_partials_of_dead_processes_are_removed(tmp_path, study):
    dead = subprocess.Popen(["true"])
    dead.wait()
    stale = tmp_path / f".out.h5.partial-{dead.pid}-0"
    live = tmp_path / f".out.h5.partial-{os.getpid()}-0"  # this process is alive
    stale.write_bytes(b"left by a killed run")
    live.write_bytes(b"being written")
    r = buckle("run", study, "-o", tmp_path / "out.h5", "--samples", "3", "--quiet")
    assert r.returncode in (0, 1), r.stderr
    assert not stale.exists()
    assert live.exists()


def test_empty_output_name_is_refused(tmp_path, study):
    for cmd in (["run", study, "-o", ""], ["simulate", study, "-o", ""]):
        r = buckle(*cmd)
        assert r.returncode == 2, f"{cmd}: exit {r.returncode} (wrote results/<name>.h5)\n{r.stderr}"
        assert "empty" in r.stderr, r.stderr


def test_a_truncated_file_is_not_blamed_on_another_writer(tmp_path, study):
    out = tmp_path / "out.h5"
    assert buckle("run", study, "-o", out, "--quiet").returncode in (0, 1)
    with open(out, "r+b") as f:
        f.truncate(out.stat().st_size // 3)
    for cmd in (["run", study, "-o", out, "--resume"], ["check-results", out]):
        r = buckle(*cmd)
        text = r.stdout + r.stderr
        assert r.returncode == 2, f"{cmd}: exit {r.returncode}\n{text}"
        assert "writing it" not in text and "shorter than" in text, text


def test_empty_shard_is_documented():
    r = buckle("run", "--help")
    assert "a shard without samples" in r.stdout, r.stdout


# ---- the kill / resume campaign ----------------------------------------------------------------

def test_kill_campaign_keeps_every_committed_row(tmp_path):
    start = time.monotonic()
    problems = fault_campaign.campaign(tmp_path, kills=24, samples=300, seed=2025)
    assert problems == [], "\n".join(problems)
    assert time.monotonic() - start < 120

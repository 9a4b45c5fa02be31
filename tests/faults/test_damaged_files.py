"""Damaged results files against `buckle check-results` and `buckle run --resume`.

A small Monte Carlo run (40 samples, traces, about a second) is finished once per pytest run;
each test damages a copy with h5py or by flipping bytes of a dataset's stored chunk, the way a
bad disk, a stray write or a hand edit would, and runs the binary on it:

- check-results rejects every damage (exit 2), one line per problem naming the HDF5 path, and
  never shows HDF5's own error stack ("HDF5-DIAG") or its "infinite loop closing library";
- resume refuses a file that check-results rejects, with exit 2 and one line naming the file
  and the first problem, and leaves the file as it was (it never reaches exit 3, the internal
  error);
- every dataset with elements and axes carries a Fletcher32 checksum, and a flipped byte in
  any of them is reported as "checksum mismatch (the file is corrupt)";
- check-results also catches what a checksum cannot (values written as they are): a NaN F_max_N
  in a completed row with status ok, a root n_samples that does not fit the row count;
- a file written before datasets were chunked (contiguous, no checksums) is still valid.

Run with Debian's interpreter: /usr/bin/python3 -m pytest tests/faults (scripts/test.sh does).
The buckle binary is $BUCKLE_BIN, else build-ci/bin/buckle, else build/bin/buckle.
"""

import shutil
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
import fault_campaign  # noqa: E402  (the binary lookup shared with the campaign)


STUDY = """\
[study]
name = "fault_test"
seed = 5
[model]
nodes = 7
[load]
start_N = 2000.0
end_N = 3000.0
ramp_rate_N_per_s = 4000.0
[sweep]
method = "monte_carlo"
samples = 40
[[sweep.parameter]]
path = "model.support_A.k_r_y"
distribution = "normal"
relative_std = 0.8
[evaluate]
mode = "both"
traces = 4
"""

CHECKSUMMED_GROUPS = ("samples", "summary", "traces", "nominal", "optimization")


def _run(*args):
    return subprocess.run([fault_campaign.buckle_binary(), *map(str, args)], capture_output=True, text=True, timeout=120)


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    """(study file, results file) of the finished 40-sample run (some samples fail: exit 1)."""
    directory = tmp_path_factory.mktemp("finished")
    study = directory / "fault_test.toml"
    study.write_text(STUDY)
    results = directory / "fault_test.h5"
    r = _run("run", study, "-o", results, "--threads", "2", "--quiet")
    assert r.returncode in (0, 1), r.stderr
    check = _run("check-results", results)
    assert check.returncode == 0, check.stdout + check.stderr
    return study, results


@pytest.fixture
def copy(finished, tmp_path):
    """A fresh copy of the finished file, to damage."""
    path = tmp_path / "damaged.h5"
    shutil.copy(finished[1], path)
    return path


def _no_hdf5_noise(result):
    text = result.stdout + result.stderr
    assert "HDF5-DIAG" not in text, text
    assert "infinite loop" not in text, text


def _check(path):
    r = _run("check-results", path)
    _no_hdf5_noise(r)
    return r


def _problems(result, path):
    """The problem lines of a failed check-results (without its closing count line)."""
    lines = result.stdout.splitlines()
    assert lines and lines[-1].startswith(f"{path}: ") and "problem" in lines[-1], result.stdout
    return [line[len(f"{path}: "):] for line in lines[:-1]]


def _first_ok_row(f):
    done = f["samples/completed"][:] == 1
    ok = f["samples/status"][:] == b"ok"
    return int(np.flatnonzero(done & ok)[0])


def _checksummed_datasets(path):
    """Names of the datasets under CHECKSUMMED_GROUPS that have axes and elements."""
    names = []
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset) and obj.shape != () and obj.size > 0 and \
                    name.split("/")[0] in CHECKSUMMED_GROUPS:
                names.append(name)
        f.visititems(visit)
    return names


def _flip_byte_in_chunk(path, name, chunk=0, at=None):
    """Flips one bit of a byte inside stored chunk `chunk` of dataset `name` (its middle byte
    unless `at` is given); returns the chunk's (offset, size) in the file."""
    with h5py.File(path, "r") as f:
        info = f[name].id.get_chunk_info(chunk)
        offset, size = info.byte_offset, info.size
    position = offset + (size // 2 if at is None else at)
    with open(path, "r+b") as fh:
        fh.seek(position)
        byte = fh.read(1)[0]
        fh.seek(position)
        fh.write(bytes([byte ^ 0x04]))
    return offset, size


# ---- damage that h5py writes, and resume ----------------------------------------------------

def _completed_7(f):
    f["samples/completed"][3] = 7


def _status_xk(f):
    f["samples/status"][2] = b"xk"


def _index_253(f):
    f["samples/index"][5] = 253


def _root_attribute_missing(f):
    del f.attrs["study_name"]


def _dataset_deleted(f):
    del f["samples/F_max_N"]


def _status_deleted(f):
    del f["samples/status"]


def _group_deleted(f):
    del f["traces"]


def _F_max_nan(f):
    f["samples/F_max_N"][_first_ok_row(f)] = np.nan


def _n_samples_41(f):
    f.attrs["n_samples"] = np.int64(41)


DAMAGES = {
    "completed_7": (_completed_7, "/samples/completed[3]: is 7, not 0 or 1"),
    "status_xk": (_status_xk, "/samples/status[2]: 'xk' is not one of 'ok' | 'error' | 'pending'"),
    "index_253": (_index_253, "/samples/index[5]: completed row has sample index 253 outside 0 .. n_samples-1"),
    "root_attribute_missing": (_root_attribute_missing, "/: attribute 'study_name' is missing"),
    "dataset_deleted": (_dataset_deleted, "/samples/F_max_N: dataset is missing"),
    "status_deleted": (_status_deleted, "/samples/status: dataset is missing"),
    "group_deleted": (_group_deleted, "/traces: group is missing"),
    "F_max_nan": (_F_max_nan, "/samples/F_max_N["),
    "n_samples_41": (_n_samples_41, "/: n_samples = 41 with shard 1/1 means 41 rows, /samples holds 40"),
}


@pytest.mark.parametrize("damage", sorted(DAMAGES))
def test_check_results_rejects_the_damage(copy, damage):
    spoil, problem = DAMAGES[damage]
    with h5py.File(copy, "r+") as f:
        spoil(f)
    r = _check(copy)
    assert r.returncode == 2, r.stdout
    problems = _problems(r, copy)
    assert problems and problems[0].startswith(problem), problems


@pytest.mark.parametrize("damage", sorted(DAMAGES))
def test_resume_refuses_what_check_results_rejects(finished, copy, damage):
    spoil, problem = DAMAGES[damage]
    with h5py.File(copy, "r+") as f:
        spoil(f)
    before = copy.read_bytes()
    r = _run("run", finished[0], "--resume", "-o", copy, "--quiet")
    _no_hdf5_noise(r)
    assert r.returncode == 2, r.stderr
    lines = r.stderr.splitlines()
    assert len(lines) == 1, r.stderr
    assert lines[0].startswith(f"buckle: error: {copy}: cannot resume, not a valid results file: {problem}"), lines[0]
    assert copy.read_bytes() == before


def test_resume_of_a_valid_file_still_works(finished, copy):
    r = _run("run", finished[0], "--resume", "-o", copy, "--quiet")
    assert r.returncode == 1, r.stderr  # the finished run's failed samples
    assert r.stderr == ""
    assert _check(copy).returncode == 0


def test_a_damaged_value_beside_others_names_the_first_and_counts_the_rest(finished, copy):
    with h5py.File(copy, "r+") as f:
        _completed_7(f)
        _status_xk(f)
    r = _run("run", finished[0], "--resume", "-o", copy, "--quiet")
    assert r.returncode == 2, r.stderr
    assert r.stderr.strip().endswith(f"(and 1 more problem: buckle check-results {copy})"), r.stderr


# ---- checksums -----------------------------------------------------------------------------

def test_every_dataset_with_elements_has_a_checksum(finished):
    names = _checksummed_datasets(finished[1])
    assert "samples/F_max_N" in names and "traces/000/u_N" in names and "nominal/gain_schedule/K" in names
    with h5py.File(finished[1], "r") as f:
        unprotected = [n for n in names if not (f[n].chunks and f[n].fletcher32)]
    assert unprotected == []


def test_a_flipped_byte_in_the_samples_is_a_checksum_mismatch(finished, copy):
    offset, size = _flip_byte_in_chunk(copy, "samples/F_max_N")
    r = _check(copy)
    assert r.returncode == 2, r.stdout
    assert _problems(r, copy) == ["/samples/F_max_N: checksum mismatch (the file is corrupt) in rows 0 .. 39"]
    resumed = _run("run", finished[0], "--resume", "-o", copy, "--quiet")
    _no_hdf5_noise(resumed)
    assert resumed.returncode == 2, resumed.stderr
    assert "/samples/F_max_N: checksum mismatch" in resumed.stderr


def test_a_flipped_byte_in_any_checksummed_dataset_is_found(finished, tmp_path):
    names = _checksummed_datasets(finished[1])
    missed = []
    for name in names:
        path = tmp_path / "flipped.h5"
        shutil.copy(finished[1], path)
        _flip_byte_in_chunk(path, name, at=0)
        r = _check(path)
        if r.returncode != 2 or f"/{name}: checksum mismatch (the file is corrupt)" not in r.stdout:
            missed.append((name, r.returncode, r.stdout))
    assert missed == []


def test_a_flipped_byte_in_a_later_chunk_names_its_rows(finished, copy):
    with h5py.File(copy, "r") as f:  # 256-byte messages: 14 rows a chunk (engine/io/chunked_storage.h)
        assert f["samples/message"].chunks == (14,) and f["samples/message"].id.get_num_chunks() == 3
    _flip_byte_in_chunk(copy, "samples/message", chunk=1)
    r = _check(copy)
    assert _problems(r, copy) == ["/samples/message: checksum mismatch (the file is corrupt) in rows 14 .. 27"]


def test_no_chunk_crosses_a_page(finished):
    """A chunk within one 4 KiB page is written by one page copy, which a kill -9 cannot cut."""
    crossing = []
    with h5py.File(finished[1], "r") as f:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset) and obj.chunks:
                for k in range(obj.id.get_num_chunks()):
                    info = obj.id.get_chunk_info(k)
                    if info.byte_offset // 4096 != (info.byte_offset + info.size - 1) // 4096:
                        crossing.append((name, k, info.byte_offset, info.size))
        f.visititems(visit)
    assert crossing == []


def test_a_damaged_chunk_index_is_found(finished, copy):
    """The chunk index is metadata, without checksum: a chunk marked as stored unfiltered would
    be read unchecked."""
    with h5py.File(copy, "r+") as f:
        d = f["samples/F_cr_N"]
        mask, raw = d.id.read_direct_chunk((0,))
        d.id.write_direct_chunk((0,), raw[:-4], filter_mask=1)  # the same data, no checksum
    r = _check(copy)
    assert r.returncode == 2, r.stdout
    assert _problems(r, copy)[0].startswith("/samples/F_cr_N: the chunk of rows 0 .. 39 is "), r.stdout


# ---- files written before checksums -----------------------------------------------------------

def _as_contiguous(path):
    """Rewrites every chunked dataset contiguous and without filters, as files were before."""
    with h5py.File(path, "r+") as f:
        names = []
        f.visititems(lambda name, obj: names.append(name) if isinstance(obj, h5py.Dataset) and obj.chunks else None)
        for name in names:
            old = f[name]
            data, dtype, attrs = old[()], old.dtype, dict(old.attrs)
            del f[name]
            new = f.create_dataset(name, data=data, dtype=dtype)
            for key, value in attrs.items():
                new.attrs[key] = value
        assert names


def test_a_file_without_checksums_is_still_valid_and_resumable(finished, copy):
    _as_contiguous(copy)
    with h5py.File(copy, "r") as f:
        assert f["samples/F_max_N"].chunks is None and not f["samples/F_max_N"].fletcher32
    r = _check(copy)
    assert r.returncode == 0, r.stdout
    resumed = _run("run", finished[0], "--resume", "-o", copy, "--quiet")
    assert resumed.returncode == 1, resumed.stderr
    assert _check(copy).returncode == 0

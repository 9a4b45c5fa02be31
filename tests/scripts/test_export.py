"""`buckle export FILE.h5 --csv` (engine/io/csv_export.h) read back with Python's csv module and
compared value by value with h5py reading the same file: every /samples column with its units in
the header, numbers bit-exact, NaN as an empty field, messages with commas, quotes and newlines,
only completed rows unless --all, --columns, -o, and the errors (exit code 2).

The results file is made once by `buckle run` on a 12-sample Monte Carlo of a 7-node model (one
sample draws a negative stiffness and is an error row; a fraction of a second)."""

import csv
import io
import math
import os
import shutil
import subprocess
from pathlib import Path

import h5py
import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]

STUDY = """
[study]
name = "export_test"
seed = 3
[model]
nodes = 7
[load]
start_N = 2000.0
end_N = 5000.0
ramp_rate_N_per_s = 4000.0
[sweep]
method = "monte_carlo"
samples = 12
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
"""

# /samples datasets that are not a column of their own (the parameters are one column each).
NOT_COLUMNS = {"parameters", "parameter_names", "parameter_units", "parameter_applies_to"}


def _buckle():
    for candidate in (os.environ.get("BUCKLE_BIN"), ROOT / "build-ci" / "bin" / "buckle",
                      ROOT / "build" / "bin" / "buckle"):
        if candidate and Path(candidate).is_file():
            return str(candidate)
    pytest.fail("no buckle binary: set BUCKLE_BIN or build (scripts/test.sh builds build-ci)")


def export(*args):
    return subprocess.run([_buckle(), "export", *map(str, args)], capture_output=True, timeout=60)


def records(data):
    """The CSV text (bytes) as a header and rows, by Python's csv module."""
    text = data.decode("utf-8")
    assert text.endswith("\r\n"), "records end in CRLF"
    rows = list(csv.reader(io.StringIO(text, newline="")))
    return rows[0], rows[1:]


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    d = tmp_path_factory.mktemp("export")
    study = d / "s.toml"
    study.write_text(STUDY)
    path = d / "r.h5"
    r = subprocess.run([_buckle(), "run", str(study), "-o", str(path)], capture_output=True, text=True, timeout=120)
    assert r.returncode == 1, r.stderr  # one error row
    return path


def text_of(value):
    return value.decode("utf-8").rstrip("\0") if isinstance(value, bytes) else str(value)


def h5_columns(path, rows):
    """{header: [value per exported row]} from h5py for the file rows `rows`, and the headers in
    file order: index, seed, (completed), status, message, the parameters, every other
    one-dimensional /samples dataset in the file's own order of creation."""
    with h5py.File(path, "r") as f:
        s = f["samples"]
        names = [text_of(n) for n in s["parameter_names"][:]]
        units = [text_of(u) for u in s["parameter_units"][:]]
        cols = {}
        for name in ("index", "seed", "completed", "status", "message"):
            cols[name] = [s[name][i] for i in rows]
        params = s["parameters"][:]
        for j, (name, unit) in enumerate(zip(names, units)):
            cols[f"{name} [{unit}]"] = [params[i, j] for i in rows]
        for name, ds in s.items():
            if name in NOT_COLUMNS or name in cols or ds.ndim != 1:
                continue
            header = f"{name} [{text_of(ds.attrs['units'])}]" if "units" in ds.attrs else name
            cols[header] = [ds[i] for i in rows]
        completed = s["completed"][:]
    return cols, completed


def same(field, value):
    """A CSV field equals the HDF5 value: numbers bit for bit (empty = NaN), strings as text."""
    if isinstance(value, (bytes, np.bytes_)):
        return field == text_of(bytes(value))
    if isinstance(value, (float, np.floating)):
        if math.isnan(value):
            return field == ""
        return np.float64(float(field)).tobytes() == np.float64(value).tobytes()
    return int(field) == int(value)


def test_every_column_equals_what_h5py_reads(results):
    r = export(results, "--csv")
    assert r.returncode == 0, r.stderr
    header, rows = records(r.stdout)
    cols, completed = h5_columns(results, range(12))
    assert completed.tolist() == [1] * 12
    expected = [h for h in cols if h != "completed"]
    # The order of the file's datasets (h5py lists them alphabetically) is not the CSV's: compare sets.
    assert sorted(header) == sorted(expected)
    assert header[:4] == ["index", "seed", "status", "message"]
    assert header[4:6] == ["model.support_A.k_r_y [N m/rad]", "imperfection.force_N [N]"]
    assert "F_max_N [N]" in header and "F_max_over_F_cr [1]" in header and "ramp_outcome" in header
    assert len(rows) == 12
    for k, row in enumerate(rows):
        assert len(row) == len(header)
        for h, field in zip(header, row):
            assert same(field, cols[h][k]), f"row {k}, column {h!r}: csv {field!r}, h5py {cols[h][k]!r}"
    statuses = [row[2] for row in rows]
    assert statuses.count("error") == 1 and statuses.count("ok") == 11
    error = rows[statuses.index("error")]
    assert "," in error[3] and error[3].startswith("invalid parameters")  # quoted: one field
    assert error[header.index("F_max_N [N]")] == ""  # NaN


def test_quoting_and_completed_rows(results, tmp_path):
    edited = tmp_path / "edited.h5"
    shutil.copy(results, edited)
    message = 'bad, "quoted"\nsecond line'
    with h5py.File(edited, "r+") as f:
        s = f["samples"]
        s["message"][4] = message.encode()
        s["completed"][6] = 0
    check = subprocess.run([_buckle(), "check-results", str(edited)], capture_output=True, text=True)
    assert check.returncode == 0, check.stdout

    header, rows = records(export(edited, "--csv").stdout)
    kept = [i for i in range(12) if i != 6]
    assert [int(row[0]) for row in rows] == kept  # index order; row 6 left out
    assert rows[kept.index(4)][3] == message

    r = export(edited, "--csv", "--all")
    assert r.returncode == 0, r.stderr
    header, rows = records(r.stdout)
    assert header[:5] == ["index", "seed", "completed", "status", "message"]
    cols, _ = h5_columns(edited, range(12))
    assert len(rows) == 12
    for k, row in enumerate(rows):
        for h, field in zip(header, row):
            assert same(field, cols[h][k]), f"row {k}, column {h!r}: csv {field!r}, h5py {cols[h][k]!r}"
    assert [row[2] for row in rows] == ["0" if i == 6 else "1" for i in range(12)]


def test_columns_select_and_order(results, tmp_path):
    r = export(results, "--csv", "--columns", "F_max_N,index,model.support_A.k_r_y,eigen_outcome")
    assert r.returncode == 0, r.stderr
    header, rows = records(r.stdout)
    assert header == ["F_max_N [N]", "index", "model.support_A.k_r_y [N m/rad]", "eigen_outcome"]
    cols, _ = h5_columns(results, range(12))
    for k, row in enumerate(rows):
        for h, field in zip(header, row):
            assert same(field, cols[h][k])

    out = tmp_path / "out.csv"
    r = export(results, "--csv", "-o", out, "--columns", "index,F_max_N")
    assert r.returncode == 0 and r.stdout == b"", r.stderr
    assert out.read_bytes() == export(results, "--csv", "--columns", "index,F_max_N").stdout
    r = export(results, "--csv", "-o", out)
    assert r.returncode == 2 and b"already exists; use --force" in r.stderr
    assert export(results, "--csv", "-o", out, "--force").returncode == 0
    assert records(out.read_bytes())[0][0] == "index"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.csv"]  # no partial file left


def test_errors_exit_2_with_a_message(results, tmp_path):
    r = export(results, "--csv", "--columns", "index,F_max")
    assert r.returncode == 2 and r.stdout == b""
    err = r.stderr.decode()
    assert "unknown column 'F_max'" in err
    for name in ("index", "seed", "completed", "status", "message", "model.support_A.k_r_y", "F_max_N",
                 "ramp_outcome", "unstable_mode"):
        assert name in err, err

    text = tmp_path / "notes.h5"
    text.write_text("not hdf5\n")
    plain = tmp_path / "plain.h5"
    with h5py.File(plain, "w") as f:
        f["x"] = 1
    for path, words in ((text, "is not an HDF5 file"), (plain, "not a buckle results file"),
                        (tmp_path / "missing.h5", "does not exist")):
        r = export(path, "--csv")
        assert r.returncode == 2 and r.stdout == b"", r.stderr
        assert str(path.name) in r.stderr.decode() and words in r.stderr.decode(), r.stderr

    r = export(results, "--csv", "-o", results, "--force")
    assert r.returncode == 2 and b"is the results file being exported" in r.stderr
    assert subprocess.run([_buckle(), "check-results", str(results)], capture_output=True).returncode == 0

    r = export(results)  # the format is named
    assert r.returncode == 2 and b"--csv" in r.stderr


def test_help_shows_an_example():
    r = subprocess.run([_buckle(), "export", "--help"], capture_output=True, text=True)
    assert r.returncode == 0
    assert "buckle export results/mc.h5 --csv -o results/mc.csv" in r.stdout
    assert "--columns" in r.stdout and "--all" in r.stdout

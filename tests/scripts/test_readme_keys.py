"""The README's study-key table (between its "BEGIN study keys" / "END study keys" markers) is
what `buckle show --keys-markdown` prints (engine/study/study_show.h), as scripts/readme_keys.py
--check says; the check and the rewrite of scripts/readme_keys.py on a copy of the README; and
the table against the reader: a study that sets every key of the table to the table's default
is read without error, sets every key there is, and resolves to the study of an empty file."""

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "scripts" / "readme_keys.py"


def _buckle():
    for candidate in (os.environ.get("BUCKLE_BIN"), ROOT / "build-ci" / "bin" / "buckle",
                      ROOT / "build" / "bin" / "buckle"):
        if candidate and Path(candidate).is_file():
            return str(candidate)
    pytest.fail("no buckle binary: set BUCKLE_BIN or build (scripts/test.sh builds build-ci)")


def script(*args):
    return subprocess.run([sys.executable, str(SCRIPT), "--buckle", _buckle(), *map(str, args)],
                          capture_output=True, text=True, timeout=60)


def table_rows():
    r = subprocess.run([_buckle(), "show", "--keys-markdown"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert lines[:2] == ["| key | default | unit | description |", "|---|---|---|---|"]
    rows = []
    for line in lines[2:]:
        cells = [c.strip().replace("\\|", "|") for c in re.split(r"(?<!\\)\|", line)[1:-1]]
        assert len(cells) == 4, line
        key, default, unit, description = cells
        assert key.startswith("`") and key.endswith("`") and default.startswith("`") and default.endswith("`"), line
        rows.append((key[1:-1], default[1:-1], unit, description))
    return rows


def test_readme_table_is_the_generated_one():
    r = script("--check")
    assert r.returncode == 0, r.stdout + r.stderr


def test_check_finds_a_difference_and_the_rewrite_removes_it(tmp_path):
    readme = tmp_path / "README.md"
    shutil.copy(ROOT / "README.md", readme)
    text = readme.read_text()
    changed = text.replace("| `model.nodes` | `35` |", "| `model.nodes` | `36` |")
    assert changed != text
    readme.write_text(changed)
    r = script("--check", "--readme", readme)
    assert r.returncode == 1
    assert "-| `model.nodes` | `36` |" in r.stdout and "+| `model.nodes` | `35` |" in r.stdout
    assert readme.read_text() == changed  # --check writes nothing
    assert script("--readme", readme).returncode == 0
    assert readme.read_text() == text
    readme.write_text(text.replace("<!-- END study keys -->", ""))
    r = script("--check", "--readme", readme)
    assert r.returncode != 0 and "END study keys" in r.stderr


def test_every_key_of_the_table_is_read_at_its_default(tmp_path):
    rows = table_rows()
    assert rows
    tables = {}
    for key, default, unit, description in rows:
        table, name = key.rsplit(".", 1)
        tables.setdefault(table, []).append(f"{name} = {default}")
        assert description, key
    every = tmp_path / "every_key.toml"
    every.write_text("".join(f"[{t}]\n" + "\n".join(keys) + "\n" for t, keys in tables.items()))
    empty = tmp_path / "every_key_empty.toml"
    empty.write_text("")

    def show(path):
        r = subprocess.run([_buckle(), "show", str(path)], capture_output=True, text=True, timeout=60)
        assert r.returncode == 0, r.stderr  # an unknown key or a wrong type would be an error
        return r.stdout.splitlines()[2:]  # after the header naming the file

    set_all, set_none = show(every), show(empty)
    assert not [line for line in set_all if "(default)" in line]  # the table has every key
    assert set_all == [line.replace(" (default)", "") for line in set_none]  # at the reader's defaults
    # The units and descriptions are those `buckle show` prints.
    shown = {}
    section = ""
    for line in set_none:
        if line.startswith("["):
            section = line.strip("[]")
        elif " = " in line and section != "sweep":
            name, rest = line.split(" = ", 1)
            shown[f"{section}.{name}"] = rest.split("  # ", 1)[1].replace(" (default)", "")
    assert sorted(shown) == sorted(key for key, *_ in rows)
    for key, default, unit, description in rows:
        expected = (f"[{unit}] " if unit and unit != "1" else "") + description
        assert shown[key] == expected, key


def test_show_needs_a_study_or_the_table():
    r = subprocess.run([_buckle(), "show"], capture_output=True, text=True)
    assert r.returncode == 2 and "STUDY" in r.stderr
    r = subprocess.run([_buckle(), "show", str(ROOT / "studies" / "paper_baseline.toml"), "--keys-markdown"],
                       capture_output=True, text=True)
    assert r.returncode == 2

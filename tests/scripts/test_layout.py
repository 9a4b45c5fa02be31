"""Tests of scripts/check_layout.sh, the folder layout check (docs/ARCHITECTURE.md, "Folders
and what each may include"): the repository passes it, and a copy with an include against the
pipeline, an include cycle inside a folder, or an include of a missing file fails it, naming
the file."""

import shutil
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
CHECK = ROOT / "scripts" / "check_layout.sh"


def check(root):
    return subprocess.run(["bash", str(CHECK), str(root)], capture_output=True, text=True)


def test_the_repository_follows_its_layout():
    r = check(ROOT)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "OK" in r.stdout


def copy_tree(tmp_path):
    dst = tmp_path / "repo"
    for folder in ("engine", "tests", "bench"):
        shutil.copytree(ROOT / folder, dst / folder, ignore=shutil.ignore_patterns("*.py", "corpus"))
    return dst


def prepend(path, line):
    path.write_text(line + "\n" + path.read_text())


def test_an_include_against_the_pipeline_fails(tmp_path):
    repo = copy_tree(tmp_path)
    prepend(repo / "engine/control/gain_schedule.cc", '#include "engine/simulate/stability.h"')
    r = check(repo)
    assert r.returncode == 1
    assert "engine/control/gain_schedule.cc" in r.stdout


def test_a_cycle_inside_a_folder_fails(tmp_path):
    repo = copy_tree(tmp_path)
    # linear_controller is below lqr_controller (lqr_controller.h includes it): the reverse
    # include closes a cycle of two concepts of engine/control.
    prepend(repo / "engine/control/linear_controller.cc", '#include "engine/control/lqr_controller.h"')
    r = check(repo)
    assert r.returncode == 1
    assert "linear_controller" in r.stdout and "lqr_controller" in r.stdout


def test_an_include_of_a_missing_file_fails(tmp_path):
    repo = copy_tree(tmp_path)
    prepend(repo / "engine/model/fe_model.cc", '#include "engine/model/no_such_file.h"')
    r = check(repo)
    assert r.returncode == 1
    assert "no_such_file.h" in r.stdout

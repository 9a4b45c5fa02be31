"""Finds the Python module `buckle` (BUCKLE_PYTHONPATH, else build-ci/python, else build/python)
and the `buckle` executable it is compared with (BUCKLE_BIN, else build-ci/bin/buckle)."""

import os
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _module_dir():
    if os.environ.get("BUCKLE_PYTHONPATH"):
        return Path(os.environ["BUCKLE_PYTHONPATH"])
    for build in ("build-ci", "build"):
        d = ROOT / build / "python"
        if d.is_dir():
            return d
    raise RuntimeError("the buckle Python module is not built: set BUCKLE_PYTHONPATH or build build-ci/")


sys.path.insert(0, str(_module_dir()))


@pytest.fixture(scope="session")
def buckle_bin():
    path = os.environ.get("BUCKLE_BIN") or str(ROOT / "build-ci" / "bin" / "buckle")
    assert Path(path).is_file(), f"no buckle executable at {path} (set BUCKLE_BIN)"
    return path

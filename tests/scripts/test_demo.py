"""The README's main job (scripts/demo.sh): it builds the engine alone, and says what it is
doing, so that a first run on a fresh machine does not build every test and benchmark first."""

import subprocess
from pathlib import Path

DEMO = Path(__file__).resolve().parents[2] / "scripts" / "demo.sh"


def test_demo_builds_only_buckle_and_says_so():
    text = DEMO.read_text()
    builds = [line for line in text.splitlines() if line.startswith("cmake --build")]
    assert builds == ["cmake --build --preset default --target buckle"], builds
    assert 'echo "demo: building bin/buckle' in text
    assert subprocess.run(["bash", "-n", str(DEMO)]).returncode == 0  # the script parses

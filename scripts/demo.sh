#!/usr/bin/env bash
# The main job of the README: installs what is missing, builds, and runs the paper's case.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cmake --preset default >/dev/null
cmake --build --preset default
build/bin/buckle model

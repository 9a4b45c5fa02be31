#!/usr/bin/env bash
# The test command of the README: installs what is missing, configures, builds (warnings are
# errors), and runs every test with CTest.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cmake --preset ci >/dev/null
cmake --build --preset ci
ctest --preset ci "$@"

#!/usr/bin/env bash
# The test command of the README: installs what is missing, configures, builds (warnings are
# errors), and runs every test: the C++ tests with CTest, then the plot script's with pytest.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cmake --preset ci >/dev/null
cmake --build --preset ci
ctest --preset ci "$@"
# plot script tests (Debian's python3 with h5py/matplotlib/pytest; the binary just built)
BUCKLE_BIN="$PWD/build-ci/bin/buckle" /usr/bin/python3 -m pytest -q -p no:cacheprovider tests/scripts

#!/usr/bin/env bash
# The test command of the README: installs what is missing, configures, builds (warnings are
# errors), and runs every test: the C++ tests with CTest, then the plot script's with pytest,
# then the MPI tests (tests/parallel/mpi_run_test.cc) in a second build with
# -DBUCKLE_WITH_MPI=ON (build-mpi/: only the buckle binary and tests/parallel are built;
# BUCKLE_TEST_MPI=0 skips this part and the OpenMPI packages).
set -euo pipefail
cd "$(dirname "$0")/.."
test_mpi=${BUCKLE_TEST_MPI:-1}
BUCKLE_WITH_MPI=$test_mpi scripts/setup.sh
cmake --preset ci >/dev/null
cmake --build --preset ci
ctest --preset ci "$@"
# plot script tests (Debian's python3 with h5py/matplotlib/pytest; the binary just built)
BUCKLE_BIN="$PWD/build-ci/bin/buckle" /usr/bin/python3 -m pytest -q -p no:cacheprovider tests/scripts
# MPI: mpirun -n 2 runs equal the single-process file, a killed rank resumes, robust optimize.
if [[ "$test_mpi" == "1" ]]; then
  cmake -S . -B build-mpi -DCMAKE_BUILD_TYPE=Release -DBUCKLE_WARNINGS_AS_ERRORS=ON -DBUCKLE_WITH_MPI=ON \
    -DBUCKLE_BUILD_BENCH=OFF >/dev/null
  cmake --build build-mpi -j 2 --target buckle parallel_tests
  ctest --test-dir build-mpi -R '^Mpi(Run|Optimize)\.' --output-on-failure -j 2
fi

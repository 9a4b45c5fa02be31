#!/usr/bin/env bash
# The test command of the README: installs what is missing, configures, builds (warnings are
# errors), and runs every test: the C++ tests with CTest, then the plot script's and the
# fault-injection tests (tests/faults) and the Python module's (tests/python) with pytest, then
# the study-file parser under libFuzzer
# with ASan + UBSan (tests/fuzz, a clang build in build-fuzz/) for BUCKLE_FUZZ_SECONDS (default
# 30; 0 skips) on the example studies and tests/fuzz/corpus.
#
# MPI: the CI build (build-ci/) has -DBUCKLE_WITH_MPI=ON, so CTest also runs the mpirun tests
# of tests/parallel (2 ranks equal the single-process file, a killed rank resumes, robust
# optimize); without mpirun the same binary behaves exactly as a build without MPI (every
# other test runs through that path). The #ifdef'd translation units are then also compiled
# without MPI (build-nompi/, objects only) so that the default build stays warning-free.
# BUCKLE_TEST_MPI=0 builds and tests without MPI and skips the OpenMPI packages.
set -euo pipefail
cd "$(dirname "$0")/.."
test_mpi=${BUCKLE_TEST_MPI:-1}
BUCKLE_WITH_MPI=$test_mpi scripts/setup.sh
if [[ "$test_mpi" == "1" ]]; then mpi=ON; else mpi=OFF; fi
cmake --preset ci -DBUCKLE_WITH_MPI=$mpi >/dev/null
cmake --build --preset ci
ctest --preset ci "$@"
# plot script and fault-injection tests (Debian's python3 with h5py/matplotlib/pytest; the binary just built)
BUCKLE_BIN="$PWD/build-ci/bin/buckle" /usr/bin/python3 -m pytest -q -p no:cacheprovider tests/scripts tests/faults
# the Python module (python/, built into build-ci/python) against the same binary
BUCKLE_BIN="$PWD/build-ci/bin/buckle" BUCKLE_PYTHONPATH="$PWD/build-ci/python" \
  /usr/bin/python3 -m pytest -q -p no:cacheprovider tests/python
if [[ "$mpi" == "ON" ]]; then
  cmake -S . -B build-nompi -DCMAKE_BUILD_TYPE=Release -DBUCKLE_WARNINGS_AS_ERRORS=ON -DBUCKLE_WITH_MPI=OFF \
    -DBUCKLE_BUILD_TESTS=OFF -DBUCKLE_BUILD_BENCH=OFF -DBUCKLE_BUILD_PYTHON=OFF >/dev/null
  for src in $(grep -l BUCKLE_WITH_MPI engine/*/*.cc); do
    echo "compiling $src without MPI"
    make -s -C "build-nompi/$(dirname "$src")" "$(basename "$src").o"
  done
fi
# Fuzzing: new inputs go to a scratch corpus (the repository is not touched); a crash, sanitizer
# report or hang fails the run and leaves the input in build-fuzz/ (add it to tests/fuzz/corpus
# once fixed).
fuzz_seconds=${BUCKLE_FUZZ_SECONDS:-30}
if [[ "$fuzz_seconds" != "0" ]]; then
  CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBUCKLE_BUILD_FUZZ=ON \
    -DBUCKLE_BUILD_TESTS=OFF -DBUCKLE_BUILD_BENCH=OFF -DBUCKLE_BUILD_PYTHON=OFF >/dev/null
  cmake --build build-fuzz -j 2 --target study_parser_fuzz
  scratch=$(mktemp -d)
  trap 'rm -rf "$scratch"' EXIT
  echo "fuzzing the study parser for ${fuzz_seconds} s"
  status=0
  build-fuzz/bin/study_parser_fuzz -dict=tests/fuzz/study.dict -max_total_time="$fuzz_seconds" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix=build-fuzz/ "$scratch" studies tests/fuzz/corpus 2>&1 | tail -n 12 ||
    status=$?
  if [[ $status -ne 0 ]]; then
    echo "study_parser_fuzz found a failing input (build-fuzz/crash-* etc.)" >&2
    exit 1
  fi
fi

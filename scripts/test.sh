#!/usr/bin/env bash
# The test command of the README: installs what is missing, configures, builds (warnings are
# errors), and runs every test: the C++ tests with CTest, then the plot script's with pytest,
# then the MPI tests (tests/parallel/mpi_run_test.cc) in a second build with
# -DBUCKLE_WITH_MPI=ON (build-mpi/: only the buckle binary and tests/parallel are built;
# BUCKLE_TEST_MPI=0 skips this part and the OpenMPI packages), and last the study-file parser
# under libFuzzer with ASan + UBSan (tests/fuzz, a clang build in build-fuzz/) for
# BUCKLE_FUZZ_SECONDS (default 30; 0 skips) on the example studies and tests/fuzz/corpus.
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
# Fuzzing: new inputs go to a scratch corpus (the repository is not touched); a crash, sanitizer
# report or hang fails the run and leaves the input in build-fuzz/ (add it to tests/fuzz/corpus
# once fixed).
fuzz_seconds=${BUCKLE_FUZZ_SECONDS:-30}
if [[ "$fuzz_seconds" != "0" ]]; then
  CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBUCKLE_BUILD_FUZZ=ON \
    -DBUCKLE_BUILD_TESTS=OFF -DBUCKLE_BUILD_BENCH=OFF >/dev/null
  cmake --build build-fuzz -j 2 --target study_parser_fuzz
  scratch=$(mktemp -d)
  trap 'rm -rf "$scratch"' EXIT
  echo "fuzzing the study parser for ${fuzz_seconds} s"
  status=0
  build-fuzz/bin/study_parser_fuzz -max_total_time="$fuzz_seconds" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix=build-fuzz/ "$scratch" studies tests/fuzz/corpus 2>&1 | tail -n 12 ||
    status=$?
  if [[ $status -ne 0 ]]; then
    echo "study_parser_fuzz found a failing input (build-fuzz/crash-* etc.)" >&2
    exit 1
  fi
fi

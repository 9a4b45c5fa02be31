#!/usr/bin/env bash
# Runs every Google Benchmark program of buckle (bench/*_bench.cc) and prints the medians.
#
#   bench/run_benchmarks.sh              configure + build the default preset (build/), then run
#   bench/run_benchmarks.sh BUILD_DIR    use an existing build directory (binaries in BUILD_DIR/bin)
#
# Each benchmark runs 5 repetitions; only the aggregates are reported and the medians are
# printed in a summary table. Timings are single-threaded (OMP/BLAS threads pinned to 1, and the
# process pinned to one core when taskset is available). Not part of the test run: tests never
# assert wall times.
set -euo pipefail
cd "$(dirname "$0")/.."

if [[ $# -ge 1 ]]; then
  build_dir=$(cd "$1" && pwd)
else
  cmake --preset default >/dev/null
  cmake --build --preset default
  build_dir=$(pwd)/build
fi

shopt -s nullglob
benches=("$build_dir"/bin/*_bench)
if [[ ${#benches[@]} -eq 0 ]]; then
  echo "no *_bench programs in $build_dir/bin (configure with -DBUCKLE_BUILD_BENCH=ON)" >&2
  exit 1
fi

cpu=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//' || true)
echo "machine: $(uname -n), ${cpu:-unknown CPU}, nproc = $(nproc), $(uname -sr)"
echo "build:   $build_dir ($(grep -m1 '^CMAKE_BUILD_TYPE:' "$build_dir/CMakeCache.txt" 2>/dev/null | cut -d= -f2 || echo '?'))"
echo "commit:  $(git rev-parse --short=12 HEAD 2>/dev/null || echo unknown)$(git diff --quiet 2>/dev/null || echo ' (+ local changes)')"
echo

export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1
pin=()
if command -v taskset >/dev/null 2>&1; then pin=(taskset -c 0); fi

summary=$(mktemp)
trap 'rm -f "$summary"' EXIT
for bench in "${benches[@]}"; do
  name=$(basename "$bench")
  echo "== $name"
  out=$("${pin[@]}" "$bench" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true 2>&1)
  echo "$out"
  echo
  # Lines "BM_x/arg_median  <time> <unit>  <cpu> <unit> ..." -> name, wall, cpu.
  echo "$out" | awk -v prog="$name" '$1 ~ /_median$/ { sub(/_median$/, "", $1); printf "%-16s %-36s %12s %-3s %12s %-3s\n", prog, $1, $2, $3, $4, $5 }' >>"$summary"
done

echo "== medians of 5 repetitions"
printf "%-16s %-36s %16s %16s\n" "program" "benchmark" "wall" "cpu"
cat "$summary"

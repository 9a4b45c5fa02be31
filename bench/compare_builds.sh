#!/usr/bin/env bash
# Two builds side by side: the README's performance goals measured for both in one run, their
# runs interleaved (A, B, A, B, ...) so that the machine's drift (up to 1.6x over a day) falls on
# both alike. Prints medians per build and the ratio B / A. Not part of the test run.
#
#   bench/compare_builds.sh BUILD_A BUILD_B [REPS] [MC_SAMPLES]      (defaults: 3, 1000)
#
# Measured: BM_ControlledRampWhole and BM_StabilityBoundary/1 (simulate_bench, one core, BLAS and
# OpenMP on one thread, pinned to core 0 where taskset exists; the benchmark's own median of 3
# repetitions per round), BM_StabilityBoundary/2 (the scan on two threads, unpinned), and the
# wall time of `buckle run studies/stiffness_tolerance_mc.toml --samples MC_SAMPLES --threads 2`.
set -euo pipefail
cd "$(dirname "$0")/.."
[[ $# -ge 2 ]] || { echo "usage: bench/compare_builds.sh BUILD_A BUILD_B [REPS] [MC_SAMPLES]" >&2; exit 2; }
builds=("$1" "$2")
reps=${3:-3}
mc_samples=${4:-1000}
for b in "${builds[@]}"; do
  for exe in bin/buckle bin/simulate_bench; do
    [[ -x "$b/$exe" ]] || { echo "compare_builds.sh: no $b/$exe" >&2; exit 2; }
  done
done
py=/usr/bin/python3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
pin=()
if command -v taskset >/dev/null 2>&1; then pin=(taskset -c 0); fi

cpu=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//' || true)
echo "machine: $(uname -n), ${cpu:-unknown CPU}, nproc = $(nproc)"
echo "A: ${builds[0]} ($("${builds[0]}/bin/buckle" --version | head -1))"
echo "B: ${builds[1]} ($("${builds[1]}/bin/buckle" --version | head -1))"
echo

# One round of benchmarks of one build: median real time in ms per benchmark, as "name value".
bench_round() {
  local b=$1 out=$2
  OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 "${pin[@]}" "$b/bin/simulate_bench" \
    --benchmark_filter='BM_ControlledRampWhole|BM_StabilityBoundary/1' --benchmark_repetitions=3 \
    --benchmark_report_aggregates_only=true --benchmark_format=json >"$out.1" 2>/dev/null
  OPENBLAS_NUM_THREADS=1 "$b/bin/simulate_bench" --benchmark_filter='BM_StabilityBoundary/2' \
    --benchmark_repetitions=3 --benchmark_report_aggregates_only=true --benchmark_format=json >"$out.2" 2>/dev/null
  "$py" - "$out.1" "$out.2" <<'EOF'
import json, sys
for path in sys.argv[1:]:
    for b in json.load(open(path))["benchmarks"]:
        if b.get("aggregate_name") == "median":
            scale = {"ms": 1.0, "us": 1e-3, "ns": 1e-6, "s": 1e3}[b["time_unit"]]
            print(b["run_name"], b["real_time"] * scale)
EOF
}

for ((r = 1; r <= reps; ++r)); do
  for i in 0 1; do
    bench_round "${builds[$i]}" "$work/bench" | sed "s/^/$i /" >>"$work/results"
    start=$(date +%s.%N)
    "${builds[$i]}/bin/buckle" run studies/stiffness_tolerance_mc.toml --samples "$mc_samples" --threads 2 \
      -o "$work/mc.h5" --force --quiet >/dev/null 2>&1 || true
    end=$(date +%s.%N)
    echo "$i mc_${mc_samples}_samples_2_threads_s $("$py" -c "print($end - $start)")" >>"$work/results"
    echo "round $r of $reps: $([[ $i == 0 ]] && echo A || echo B) done" >&2
  done
done

"$py" - "$work/results" <<'EOF'
import statistics, sys
rows = {}
for line in open(sys.argv[1]):
    i, name, value = line.split()
    rows.setdefault(name, ([], []))[int(i)].append(float(value))
print(f"{'measure (ms; the Monte Carlo in s)':44s} {'A median':>10s} {'B median':>10s} {'B / A':>7s}   all A | all B")
for name, (a, b) in rows.items():
    ma, mb = statistics.median(a), statistics.median(b)
    print(f"{name:44s} {ma:10.2f} {mb:10.2f} {mb / ma:7.3f}   " + " ".join(f"{x:.1f}" for x in a) + " | " +
          " ".join(f"{x:.1f}" for x in b))
EOF

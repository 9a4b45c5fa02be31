#!/usr/bin/env bash
# Whole-run benchmarks of `buckle optimize` (the optimizer's performance goals, 2 cores):
#   nominal  studies/optimize_q.toml with x_tolerance = 1e-12, so that BOBYQA runs towards its
#            max_evaluations = 200 (4 variables, eigen objective; the study itself converges
#            after 75; this run stops after 192 at bab1f15, README Performance); goal 200
#            evaluations under 30 s
#   robust   studies/optimize_q_robust.toml as it is (5 % quantile over 32 inner samples, then
#            the confirming ramp and 2 x 64 fresh samples); goal under 5 min
# Wall time and peak RSS by /usr/bin/time, REPS runs of each (alternating), all cores, outputs
# in a temporary folder. Not part of the test run.
#
#   bench/optimize_runs.sh [BUILD_DIR] [REPS]      (defaults: build, 1)
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${1:-build}
reps=${2:-1}
buckle="$build_dir/bin/buckle"
[[ -x "$buckle" ]] || { echo "no $buckle (build first: cmake --preset default && cmake --build --preset default)" >&2; exit 1; }
command -v /usr/bin/time >/dev/null || { echo "needs /usr/bin/time (Debian package time)" >&2; exit 1; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
sed 's/^x_tolerance = .*/x_tolerance = 1e-12/' studies/optimize_q.toml >"$work/optimize_q_200.toml"
grep -q '^x_tolerance = 1e-12' "$work/optimize_q_200.toml" || { echo "optimize_q.toml has no x_tolerance line" >&2; exit 1; }

cpu=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//' || true)
echo "machine: $(uname -n), ${cpu:-unknown CPU}, nproc = $(nproc); commit $(git rev-parse --short=12 HEAD 2>/dev/null || echo unknown)"
printf "%-10s %4s %12s %10s %12s %14s\n" run rep "wall [s]" "RSS [MB]" evaluations "best obj [N]"
for rep in $(seq "$reps"); do
  for run in nominal robust; do
    study="$work/optimize_q_200.toml"
    [[ $run == robust ]] && study=studies/optimize_q_robust.toml
    /usr/bin/time -f "%e %M" -o "$work/time.txt" "$buckle" optimize "$study" -o "$work/$run.h5" --force --quiet --json \
      >"$work/out.json"
    read -r wall rss <"$work/time.txt"
    evaluations=$(grep -o '"evaluations": *[0-9]*' "$work/out.json" | grep -o '[0-9]*$')
    best=$(grep -o '"best_objective_N": *[0-9.e+-]*' "$work/out.json" | grep -o '[0-9.e+-]*$')
    printf "%-10s %4d %12s %10d %12s %14.1f\n" "$run" "$rep" "$wall" $((rss / 1024)) "$evaluations" "$best"
  done
done

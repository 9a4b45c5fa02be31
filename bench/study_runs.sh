#!/usr/bin/env bash
# Whole-run benchmarks of `buckle run` (the study engine's performance goals, 2 cores):
#   mc       studies/stiffness_tolerance_mc.toml as it is: 1000 samples, ramp, on 2 threads and
#            on 1 (goal: under 60 s on 2 threads, speed-up 1 -> 2 threads >= 1.85)
#   memory   the same study with `mode = "eigen"`, no traces and the 7-node model (so that
#            10,000 samples take ~20 s), at 1,000, 10,000, 20,000 and 100,000 samples: peak
#            RSS (goal: does not grow with the number of samples)
# Wall time and peak RSS by /usr/bin/time, REPS rounds (in each, the runs one after the other),
# outputs in a temporary folder. Not part of the test run.
#
#   bench/study_runs.sh [BUILD_DIR] [REPS] [mc|memory|all]     (defaults: build, 1, all)
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${1:-build}
reps=${2:-1}
what=${3:-all}
buckle="$build_dir/bin/buckle"
[[ -x "$buckle" ]] || { echo "no $buckle (build first: cmake --preset default && cmake --build --preset default)" >&2; exit 1; }
command -v /usr/bin/time >/dev/null || { echo "needs /usr/bin/time (Debian package time)" >&2; exit 1; }
case $what in mc | memory | all) ;; *) echo "unknown run '$what' (mc, memory or all)" >&2; exit 2 ;; esac

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
study=studies/stiffness_tolerance_mc.toml
# The memory study: everything up to [evaluate] of the Monte Carlo study, then a small model and
# an eigen-only evaluation.
sed '/^\[evaluate\]/,$d' "$study" >"$work/eigen7.toml"
printf '[model]\nnodes = 7\n\n[evaluate]\nmode = "eigen"\ntraces = 0\n' >>"$work/eigen7.toml"
grep -q '^\[sweep\]' "$work/eigen7.toml" || { echo "$study has no [sweep] before [evaluate]" >&2; exit 1; }

cpu=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//' || true)
echo "machine: $(uname -n), ${cpu:-unknown CPU}, nproc = $(nproc); commit $(git rev-parse --short=12 HEAD 2>/dev/null || echo unknown)"
printf "%-8s %4s %8s %8s %10s %10s\n" run rep samples threads "wall [s]" "RSS [MB]"
one() {  # run rep study samples threads
  /usr/bin/time -f "%e %M" -o "$work/time.txt" "$buckle" run "$3" -o "$work/out.h5" --force --quiet \
    --samples "$4" --threads "$5" || true  # exit 1 = some samples failed: still a timing
  read -r wall rss <"$work/time.txt"
  printf "%-8s %4d %8d %8d %10s %10.1f\n" "$1" "$2" "$4" "$5" "$wall" "$(awk -v k="$rss" 'BEGIN { print k / 1024 }')"
}
for rep in $(seq "$reps"); do
  if [[ $what != memory ]]; then
    one mc "$rep" "$study" 1000 2
    one mc "$rep" "$study" 1000 1
  fi
  if [[ $what != mc ]]; then
    for n in 1000 10000 20000 100000; do one memory "$rep" "$work/eigen7.toml" "$n" 2; done
  fi
done

#!/bin/bash
# A buckle study as a Slurm job array: one array task per shard (buckle run --shard K/N), then
# one merge job that starts only when every shard succeeded (dependency afterok). Submit both
# from the repository (or anywhere the paths below make sense on the compute nodes):
#
#   STUDY=studies/stiffness_tolerance_mc.toml  N=16  OUT=results/stiffness_tolerance_mc
#   jid=$(sbatch --parsable --array=1-$N scripts/slurm/array.sbatch "$STUDY" "$N" "$OUT")
#   sbatch --dependency=afterok:$jid --job-name=buckle-merge --cpus-per-task=1 \
#          scripts/slurm/array.sbatch --merge "$STUDY" "$N" "$OUT"
#
# Task K writes $OUT/part-K.h5 with --threads $SLURM_CPUS_PER_TASK. A task that is requeued
# (preemption, node failure; --requeue below) or submitted again finds its part and continues
# it with --resume: completed rows are kept, only the rest is computed. Slurm's SIGTERM at a
# time limit or preemption makes buckle flush and stop cleanly (exit 130); resubmitting the
# same array (or `scontrol requeue`) then finishes it. The merge job writes $OUT/merged.h5, equal
# to a single run of the whole study; it refuses missing, repeated or unfinished parts and
# names the command that finishes an unfinished one.
#
# Exit codes: buckle's 1 ("finished, some samples failed"; the file says which) is a
# successful task here, so that afterok still fires; 2 (bad input) and 130 (interrupted) fail
# the task. Set BUCKLE to the binary if it is not build/bin/buckle.
#
#SBATCH --job-name=buckle-shard
#SBATCH --cpus-per-task=8
#SBATCH --mem-per-cpu=1G
#SBATCH --time=04:00:00
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=slurm-%x-%A_%a.out

set -euo pipefail
BUCKLE=${BUCKLE:-build/bin/buckle}

run_buckle() {
  local rc=0
  "$BUCKLE" "$@" || rc=$?
  if [[ $rc -eq 1 ]]; then
    echo "buckle: some samples failed (status \"error\" rows in the file); the task counts as done" >&2
    rc=0
  fi
  return $rc
}

if [[ "${1:-}" == "--merge" ]]; then
  STUDY=$2 N=$3 OUT=$4
  parts=()
  for ((k = 1; k <= N; ++k)); do parts+=("$OUT/part-$k.h5"); done
  echo "merging ${#parts[@]} shards of $STUDY into $OUT/merged.h5"
  run_buckle merge --force "$OUT/merged.h5" "${parts[@]}"
  exit 0
fi

STUDY=$1 N=$2 OUT=$3
K=${SLURM_ARRAY_TASK_ID:?submit with sbatch --array=1-N}
part="$OUT/part-$K.h5"
mkdir -p "$OUT"
resume=()
if [[ -e "$part" ]]; then
  # Requeued or resubmitted (SLURM_RESTART_COUNT=${SLURM_RESTART_COUNT:-0}): continue the part.
  resume=(--resume)
fi
echo "shard $K/$N of $STUDY -> $part (${SLURM_CPUS_PER_TASK:-1} threads${resume:+, resume}) on $(hostname)"
run_buckle run "$STUDY" --shard "$K/$N" -o "$part" --threads "${SLURM_CPUS_PER_TASK:-1}" "${resume[@]}"

#!/bin/sh
# paper_gains_reference.sh - regenerates tests/data/paper_gains_reference.txt: the integral-LQR
# gains of the paper model (Table 1 defaults, N = 35) with buckle's default weights at every
# design load of the default schedule, computed independently by GNU Octave (control package).
#
# REGENERATE the reference whenever the model defaults (engine/model/beam_column_parameters.h),
# the modal reduction (engine/control/modal_model.*), the default weights or schedule
# (engine/control/controller_parameters.h) or the augmentation (engine/control/integral_lqr.*)
# change; PaperGains.AgreeWithTheOctaveReference (tests/control/integral_lqr_test.cc) then
# fails with "Regenerate" in its message:
#
#   cmake --build build --target buckle                       # a current binary
#   tests/control/octave/paper_gains_reference.sh [path/to/buckle]   # from the repository root
#   git diff tests/data/paper_gains_reference.txt             # review: only the intended change
#
# Needs octave-cli with the control package (apt-get install -y octave octave-control). The
# buckle binary defaults to $BUCKLE_BINARY, else build/bin/buckle. Octave's results depend on
# the BLAS/LAPACK it runs on only in the last digits (~1e-14 relative); the C++ test compares
# at 1e-8.
#
# What it does: `buckle design --json --matrices` exports A(F), B, Q, R of every design point
# (the matrices buckle's CARE solved), paper_gains_reference.m solves each CARE with Octave's
# care() + Newton/lyap refinement and writes the data file; it prints per point Octave's
# residual and the difference to buckle's gain.
set -eu

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../../.." && pwd)
buckle=${1:-${BUCKLE_BINARY:-$root/build/bin/buckle}}
out=$root/tests/data/paper_gains_reference.txt

if [ ! -x "$buckle" ]; then
  echo "paper_gains_reference.sh: no buckle binary at $buckle (build it, or pass its path)" >&2
  exit 2
fi
command -v octave-cli >/dev/null 2>&1 || {
  echo "paper_gains_reference.sh: octave-cli not found (apt-get install -y octave octave-control)" >&2
  exit 2
}

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT INT TERM
"$buckle" --version
"$buckle" design --json --matrices > "$tmp/design.json"
octave-cli --no-gui --norc "$here/paper_gains_reference.m" "$tmp/design.json" "$tmp/reference.txt"
mv "$tmp/reference.txt" "$out"
echo "paper_gains_reference.sh: wrote $out"

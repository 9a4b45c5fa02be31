#!/usr/bin/env bash
# The main job of the README: installs what is missing, builds, and runs the paper's case
# (studies/paper_baseline.toml): F_cr, the passive load at 0.5 mm and the controlled F_max
# beside the paper's 3206 N, 2858 N and 3360 N, and the frozen-load stability boundary.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cmake --preset default >/dev/null
cmake --build --preset default
mkdir -p results
build/bin/buckle model studies/paper_baseline.toml
build/bin/buckle simulate studies/paper_baseline.toml -o results/paper_baseline_simulate.h5 --force
build/bin/buckle stability studies/paper_baseline.toml

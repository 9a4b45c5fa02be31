#!/usr/bin/env bash
# The main job of the README: installs what is missing, builds, and runs the paper's case
# (studies/paper_baseline.toml): F_cr, the passive load at 0.5 mm and the controlled F_max
# beside the paper's 3206 N, 2858 N and 3360 N, and the frozen-load stability boundary; then the
# figures of the README (results/*.png, scripts/plot.py).
set -euo pipefail
cd "$(dirname "$0")/.."
echo "demo: installing the Debian packages buckle needs (if missing)"
scripts/setup.sh
echo "demo: configuring (build/)"
cmake --preset default >/dev/null
# The engine only: the test command (scripts/test.sh) builds the tests and benchmarks.
echo "demo: building bin/buckle (the tests and benchmarks are built by scripts/test.sh)"
cmake --build --preset default --target buckle
mkdir -p results
echo "demo: the paper's case"
build/bin/buckle model studies/paper_baseline.toml
build/bin/buckle simulate studies/paper_baseline.toml -o results/paper_baseline_simulate.h5 --force
build/bin/buckle stability studies/paper_baseline.toml
# Figures (README "Figures"): the paper's Fig. 4 and F_max over the imperfection grid, into results/
echo "demo: the figures (results/*.png)"
build/bin/buckle run studies/paper_baseline.toml -o results/paper_baseline.h5 --force --quiet
build/bin/buckle run studies/imperfection_grid.toml -o results/imperfection_grid.h5 --force --quiet
scripts/plot.py all results/paper_baseline.h5 --out results
scripts/plot.py all results/imperfection_grid.h5 --out results

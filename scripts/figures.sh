#!/usr/bin/env bash
# The paper's figures, one command (issue 19):
#   scripts/figures.sh --preset tiny|small|medium|full|ci [--only 2,6] [--cycles N] [--root DIR]
# builds what it needs, runs the cases the chosen figures need (resumable: each
# case is a tellin-swimmer run directory; a case shared by several figures
# runs once), evaluates them and writes figures/<preset>/figNN.{png,pdf,csv}
# and figures/<preset>/values.csv. See scripts/figures.py.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ ! -f build/CMakeCache.txt ]; then
  scripts/install-deps.sh
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > /dev/null
fi
cmake --build build -j"$(nproc)" --target tellin-swimmer fig06_reversal fig03_coarse_grain > /dev/null
exec /usr/bin/python3 scripts/figures.py "$@"

#!/usr/bin/env bash
# The main job: the base swimmer scene at the `tiny` preset (embedded
# defaults, no config file), then its y/L against t/T plot.
# Extra arguments go to tellin-swimmer (e.g. --preset small).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DTELLIN_BUILD_TESTS=OFF
cmake --build build -j"$(nproc)" --target tellin-swimmer
./build/scenarios/tellin-swimmer --preset tiny --out runs/base_tiny "$@"
/usr/bin/python3 examples/fig02_trajectories/plot_fig2a.py runs/base_tiny --out runs/base_tiny/fig2a.png

#!/usr/bin/env bash
# The test command: install dependencies, build, run the doctest suite via ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DTELLIN_BUILD_TESTS=ON -DTELLIN_BUILD_SCENARIOS=ON
cmake --build build -j"$(nproc)"
ctest --test-dir build --output-on-failure -j1

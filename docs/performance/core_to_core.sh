#!/usr/bin/env bash
# Builds and runs core_to_core.cpp (cache-line transfer between the two
# cores; pause other jobs first). usage: docs/performance/core_to_core.sh
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
exe=$(mktemp)
g++ -std=c++20 -O2 -pthread "$here/core_to_core.cpp" -o "$exe"
lscpu | grep -E 'Model name|^CPU\(s\)'
"$exe"
rm -f "$exe"

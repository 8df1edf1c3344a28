#!/bin/bash
# Build response_simd.cpp for x86-64-v2 (SSE4.2), x86-64-v3 (AVX2), x86-64-v4
# (AVX-512) and native, and run those the CPU supports, alternating builds.
# usage: docs/performance/simd_choice/run.sh [contacts] [rounds]
set -eu
here=$(cd "$(dirname "$0")" && pwd)
n=${1:-2048}
rounds=${2:-3}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
flags="-std=c++20 -O3 -fopenmp-simd -fno-math-errno -ffp-contract=off -DNDEBUG"
for a in x86-64-v2 x86-64-v3 x86-64-v4 native; do
    g++ $flags -march=$a "$here/response_simd.cpp" -o "$out/$a"
done
lscpu | grep -E 'Model name'
for r in $(seq "$rounds"); do
    for a in x86-64-v2 x86-64-v3 x86-64-v4 native; do
        if [ $a = x86-64-v4 ] && ! grep -q avx512f /proc/cpuinfo; then echo "== $a: built, not run (no AVX-512 here)"; continue; fi
        echo "== $a (round $r)"
        "$out/$a" "$n" 15
    done
done

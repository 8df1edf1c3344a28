#!/usr/bin/env bash
# Paired two-thread speed-up: one binary, alternately on 1 and 2 threads on
# the same bed; prints both medians and their ratio.
# usage: docs/performance/speedup.sh N REPS STEPS [BINARY]   (default build/scenarios/tellin-bench)
set -euo pipefail
N=${1:?N}; REPS=${2:?REPS}; STEPS=${3:?STEPS}
B=${4:-$(cd "$(dirname "$0")/../.." && pwd)/build/scenarios/tellin-bench}
W=${WORKDIR:-/tmp/lmp_bench}
bed=$W/N${N}_mu0.4.data; [ "$N" = 512000 ] && bed=$W/N512000_tellin.data
[ -f "$bed" ] || { echo "speedup.sh: no bed $bed" >&2; exit 2; }
raw=$(mktemp)
for _ in $(seq "$REPS"); do
  for t in 1 2; do
    v=$(OMP_NUM_THREADS=$t OMP_PROC_BIND=true "$B" --lammps-data "$bed" --threads "$t" --steps "$STEPS" --warmup 100 |
        sed -n 's/^particle_steps_per_s=//p')
    echo "$t $v" >> "$raw"
  done
done
med() { grep "^$1 " "$raw" | awk '{print $2}' | sort -g | awk '{a[NR] = $1} END { print a[int((NR + 1) / 2)] }'; }
m1=$(med 1); m2=$(med 2)
# each pair's own ratio too: the VM's speed drifts between pairs more than within one
pairs=$(paste -d' ' <(grep '^1 ' "$raw" | awk '{print $2}') <(grep '^2 ' "$raw" | awk '{print $2}') |
        awk '{print $2 / $1}' | sort -g | awk '{r[NR] = $1} END { printf "median of %d pairs %.3f (min %.3f, max %.3f)", NR, r[int((NR + 1) / 2)], r[1], r[NR] }')
awk -v n="$N" -v a="$m1" -v b="$m2" -v p="$pairs" 'BEGIN { printf "N=%s 1 thread %.4g  2 threads %.4g  speed-up %.3f; %s\n", n, a, b, b / a, p }'
rm -f "$raw"

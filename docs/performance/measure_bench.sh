#!/usr/bin/env bash
# Regenerates docs/performance/{vs_lammps.csv, bench.csv}: tellin against
# LAMMPS on the same settled beds (8k, 32k, 128k; 1 and 2 threads/ranks,
# medians of 3 alternating runs each; REPS=5 for 5), then tellin alone at 512k on a bed it
# settles itself (the same lattice protocol; LAMMPS would need ~1 h to settle it).
# usage: docs/performance/measure_bench.sh   (about 35 min on the 2-core machine)
set -euo pipefail
cd "$(dirname "$0")/../.."
OUT=docs/performance
BENCH=build/scenarios/tellin-bench
export TELLIN_TABLE=$OUT/bench.csv
rm -f "$TELLIN_TABLE"  # this run's rows only (tellin-bench writes the header)
: > "$OUT/vs_lammps.log"
echo "N,threads,lammps_median,tellin_median,ratio" > "$OUT/vs_lammps.csv"
for n in 8000 32000 128000; do
  for t in 1 2; do
    scenarios/bench/vs_lammps "$n" "$t" | tee -a "$OUT/vs_lammps.log" > /tmp/vs_last.log
    med=$(sed -n 's/^median: LAMMPS \([^ ]*\)  tellin \([^ ]*\) .*/\1,\2/p' /tmp/vs_last.log)
    r=$(sed -n 's/^ratio=//p' /tmp/vs_last.log)
    echo "$n,$t,$med,$r" >> "$OUT/vs_lammps.csv"
  done
done
bed=${WORKDIR:-/tmp/lmp_bench}/N512000_tellin.data
[ -f "$bed" ] || OMP_NUM_THREADS=2 "$BENCH" --n 512000 --threads 2 --settle 20000 --steps 10 --warmup 0 --write-data "$bed"
for rep in 1 2 3; do
  for t in 1 2; do
    OMP_NUM_THREADS=$t OMP_PROC_BIND=true "$BENCH" --lammps-data "$bed" --threads "$t" --steps 2000 --warmup 500 --table "$TELLIN_TABLE"
  done
done | tee "$OUT/bench_512k.log"

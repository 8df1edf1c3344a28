#!/usr/bin/env bash
# The small swimmer (29,427 particles) for 2 cycles of T = 0.05 s (5000 steps,
# with start.h5 and final.h5) on one process in the tiled and id orders (1 and
# 2 threads) and split across 2 MPI processes (1 thread each), REPS times side
# by side; prints per run the stroke wall time, state_digest_by_id and dy/L.
# usage: docs/performance/mpi_swimmer.sh BEDS [REPS] [TELLIN_SWIMMER]
#   BEDS: a --beds folder (the small base bed is prepared there if missing)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
beds=${1:?BEDS}; reps=${2:-3}; S=${3:-$ROOT/build/scenarios/tellin-swimmer}
root=(); [ "$(id -u)" -eq 0 ] && root=(--allow-run-as-root)
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
A=(--preset small --beds "$beds" --stroke.period 0.05 --stroke.cycles 2 --stroke.tail 0)
for rep in $(seq "$reps"); do
  rm -rf "$work"/r_*
  OMP_NUM_THREADS=2 "$S" "${A[@]}" --out "$work/r_tiles_t2" > /dev/null
  OMP_NUM_THREADS=1 "$S" "${A[@]}" --out "$work/r_tiles_t1" > /dev/null
  OMP_NUM_THREADS=2 "$S" "${A[@]}" --run.sum_order ids --out "$work/r_ids_t2" > /dev/null
  OMP_NUM_THREADS=1 "$S" "${A[@]}" --run.sum_order ids --out "$work/r_ids_t1" > /dev/null
  OMP_NUM_THREADS=1 mpirun "${root[@]}" -np 2 --bind-to core -x OMP_NUM_THREADS "$S" "${A[@]}" --out "$work/r_mpi_2x1" > "$work/mpi.log"
  for c in tiles_t2 tiles_t1 ids_t2 ids_t1 mpi_2x1; do
    f=$work/r_$c/summary.toml
    echo "$rep $c $(sed -n 's/^stroke_wall_time_s = //p' "$f") $(sed -n "s/^state_digest_by_id = '\(.*\)'/\1/p" "$f") $(sed -n 's/^dy_over_L_per_cycle = //p' "$f")"
  done
  grep "^mpi traffic" "$work/mpi.log"
done

#!/usr/bin/env bash
# One settled bed on one machine: tellin on 1 process (tiled order and id
# order, 1 and 2 threads) and split across 2 MPI ranks (id order, 1 thread
# each), against LAMMPS on 1 and 2 ranks, side by side per repetition (this
# VM drifts, so only ratios within a repetition mean anything).
# usage: docs/performance/mpi_scaling.sh N REPS [BENCH]     (BENCH: an MPI build's tellin-bench)
# Env: WORKDIR (LAMMPS-settled beds N<N>_mu0.4.data, default /tmp/lmp_bench), NBENCH (steps, default 1000),
#      LAMMPS_BENCH_DIR (default ../shared/bench/lammps).
# Prints per configuration the median particle-steps/s and its median ratio to LAMMPS on 2 ranks, and for the
# split run rank 0's traffic line.
set -euo pipefail
N=${1:?N}; REPS=${2:?REPS}
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
BENCH=${3:-$ROOT/build/scenarios/tellin-bench}
LMPDIR=${LAMMPS_BENCH_DIR:-$ROOT/../shared/bench/lammps}
export WORKDIR=${WORKDIR:-/tmp/lmp_bench} NBENCH=${NBENCH:-1000}
root=(); [ "$(id -u)" -eq 0 ] && root=(--allow-run-as-root)
bed=$WORKDIR/N${N}_mu0.4.data
[ -f "$bed" ] || { echo "mpi_scaling: no bed $bed (../shared/bench/lammps/run.sh makes it)" >&2; exit 2; }
args=(--lammps-data "$bed" --contact.mu 0.4 --steps "$NBENCH" --warmup 200)
raw=$(mktemp)
rate() { sed -n 's/^particle_steps_per_s=//p'; }
for rep in $(seq "$REPS"); do
  for t in 1 2; do echo "lammps_${t}rank $rep $("$LMPDIR/run.sh" "$N" "$t" 0.4 | rate)" >> "$raw"; done
  for t in 1 2; do
    for o in tiles ids; do
      echo "${o}_1x${t} $rep $(OMP_NUM_THREADS=$t OMP_PROC_BIND=true "$BENCH" "${args[@]}" --threads "$t" --sum-order "$o" | rate)" >> "$raw"
    done
  done
  out=$(OMP_NUM_THREADS=1 mpirun "${root[@]}" -np 2 --bind-to core -x OMP_NUM_THREADS "$BENCH" "${args[@]}" --threads 1)
  echo "mpi_2x1 $rep $(echo "$out" | rate)" >> "$raw"
  echo "$out" | grep -E "^  split: [0-9]+ ranks" > "$raw.split"
  tail -7 "$raw" >&2
done
median() { sort -g | awk '{a[NR] = $1} END { print a[int((NR + 1) / 2)] }'; }
echo "N=$N steps=$NBENCH reps=$REPS"
for c in lammps_1rank lammps_2rank tiles_1x1 tiles_1x2 ids_1x1 ids_1x2 mpi_2x1; do
  r=$(awk -v c="$c" '$1 == c {print $3}' "$raw" | median)
  q=$(awk -v c="$c" '$1 == c {r[$2] = $3} $1 == "lammps_2rank" {l[$2] = $3} END {for (k in r) print r[k] / l[k]}' "$raw" | median)
  printf '%s rate=%.4g ratio_to_lammps_2rank=%.2f\n' "$c" "$r" "$q"
done
echo "last split run, rank 0:$(cat "$raw.split")"
rm -f "$raw" "$raw.split"

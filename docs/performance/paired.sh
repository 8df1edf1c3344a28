#!/usr/bin/env bash
# Paired comparison of tellin-bench binaries: runs them alternately on the
# same settled bed and prints each one's median particle-steps/s. This VM's
# speed drifts by up to 20 % over minutes, so only such side-by-side ratios
# measure a change of the engine.
# usage: docs/performance/paired.sh N REPS THREADS BINARY...   (STEPS=600 by default)
# Beds: $WORKDIR/N<N>_mu0.4.data (LAMMPS-settled, scenarios/bench/vs_lammps makes them),
#       $WORKDIR/N512000_tellin.data for 512k (measure_bench.sh makes it).
set -euo pipefail
N=${1:?N}; REPS=${2:?REPS}; T=${3:?THREADS}; shift 3
W=${WORKDIR:-/tmp/lmp_bench}
bed=$W/N${N}_mu0.4.data; [ "$N" = 512000 ] && bed=$W/N512000_tellin.data
[ -f "$bed" ] || { echo "paired.sh: no bed $bed" >&2; exit 2; }
raw=$(mktemp)
for _ in $(seq "$REPS"); do
  for b in "$@"; do
    v=$(OMP_NUM_THREADS=$T OMP_PROC_BIND=true "$b" --lammps-data "$bed" --threads "$T" --steps "${STEPS:-600}" --warmup 100 |
        sed -n 's/^particle_steps_per_s=//p')
    echo "$b $v" >> "$raw"
  done
done
for b in "$@"; do
  grep -F "$b " "$raw" | awk '{print $2}' | sort -g |
    awk -v b="$b" -v T="$T" '{a[NR] = $1} END { printf "%s threads=%s median %.4g (n=%d, min %.4g, max %.4g)\n", b, T, a[int((NR + 1) / 2)], NR, a[1], a[NR] }'
done
rm -f "$raw"

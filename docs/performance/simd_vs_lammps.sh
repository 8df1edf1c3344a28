#!/usr/bin/env bash
# tellin builds for several targets against LAMMPS on the same settled bed,
# side by side: per repetition one LAMMPS run, then each tellin-bench binary,
# alternately (this VM's speed drifts by up to 20 % over minutes, so only
# ratios taken within one repetition mean anything).
# usage: docs/performance/simd_vs_lammps.sh N THREADS REPS LABEL=BINARY...
#   e.g. ... 32000 1 3 v2=/var/tmp/build-x86-64-v2/scenarios/tellin-bench native=build/scenarios/tellin-bench
# Prints per label: the median particle-steps/s, the median of the per-repetition
# ratios to LAMMPS, and the pair pass's ns per neighbour-list entry (median).
# Env: WORKDIR (beds, default /tmp/lmp_bench), NBENCH (steps, default 2000), MU (default 0.4),
#      LAMMPS_BENCH_DIR (default ../shared/bench/lammps).
set -euo pipefail
N=${1:?N}; T=${2:?THREADS}; REPS=${3:?REPS}; shift 3
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
LMPDIR=${LAMMPS_BENCH_DIR:-$ROOT/../shared/bench/lammps}
export WORKDIR=${WORKDIR:-/tmp/lmp_bench} NBENCH=${NBENCH:-2000}
MU=${MU:-0.4}
command -v lmp >/dev/null || { echo "simd_vs_lammps: LAMMPS not found (apt-get install -y lammps openmpi-bin)" >&2; exit 2; }
raw=$(mktemp)
for rep in $(seq "$REPS"); do
  l=$("$LMPDIR/run.sh" "$N" "$T" "$MU" | sed -n 's/^particle_steps_per_s=//p')
  echo "lammps $rep $l" >> "$raw"
  for lb in "$@"; do
    label=${lb%%=*}; bin=${lb#*=}
    out=$(OMP_NUM_THREADS=$T OMP_PROC_BIND=true "$bin" --lammps-data "$WORKDIR/N${N}_mu$MU.data" --contact.mu "$MU" \
            --threads "$T" --steps "$NBENCH" --warmup 500)
    rate=$(sed -n 's/^particle_steps_per_s=//p' <<< "$out")
    # ns per list entry of the pair pass: pair share of the time / (steps x entries)
    ns=$(awk -v steps="$NBENCH" '
      /steps in/ { for (i = 1; i <= NF; ++i) if ($i == "in") t = $(i + 1) }
      /pair forces/ { for (i = 1; i <= NF; ++i) if ($i == "forces") p = $(i + 1) }
      /list entries/ { for (i = 1; i <= NF; ++i) if ($i == "entries") e = $(i + 1) }
      END { printf "%.2f", t * p / 100 / (steps * e) * 1e9 }' <<< "$out")
    echo "$label $rep $rate $l $ns" >> "$raw"
    echo "rep $rep: LAMMPS $l, $label $rate particle-steps/s, pair $ns ns/entry" >&2
  done
done
median() { sort -g | awk '{a[NR] = $1} END { print a[int((NR + 1) / 2)] }'; }
lmp_med=$(awk '$1 == "lammps" {print $3}' "$raw" | median)
echo "N=$N threads=$T mu=$MU steps=$NBENCH reps=$REPS lammps_median=$lmp_med"
for lb in "$@"; do
  label=${lb%%=*}
  r=$(awk -v b="$label" '$1 == b {print $3}' "$raw" | median)
  q=$(awk -v b="$label" '$1 == b {print $3 / $4}' "$raw" | median)
  ns=$(awk -v b="$label" '$1 == b {print $5}' "$raw" | median)
  printf '%s rate=%.4g ratio=%.2f pair_ns_per_entry=%s\n' "$label" "$r" "$q" "$ns"
done
rm -f "$raw"

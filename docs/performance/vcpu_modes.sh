#!/usr/bin/env bash
# Whether the two vCPUs sit close together decides tellin's two-thread rate:
# per repetition the vCPUs' ping-pong latency (before LAMMPS, between, after
# tellin), LAMMPS on 2 ranks and tellin-bench on 2 threads, on the bed of N particles.
# usage: B=<tellin-bench> [N=32000] [REPS=6] [WORKDIR=/tmp/lmp_bench] docs/performance/vcpu_modes.sh
#   (NBENCH steps: 2000 by default, 1000 at N = 128000)
# (pause other jobs first; the beds come from scenarios/bench/vs_lammps)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
LMPDIR=${LAMMPS_BENCH_DIR:-$here/../../../shared/bench/lammps}
N=${N:-32000}
steps=2000; [ "$N" -ge 128000 ] && steps=1000
export WORKDIR=${WORKDIR:-/tmp/lmp_bench} NBENCH=${NBENCH:-$steps}
B=${B:?B=path of tellin-bench}
pp=$(mktemp); trap 'rm -f "$pp"' EXIT
g++ -std=c++20 -O2 -pthread -DPING_PONG_ONLY "$here/core_to_core.cpp" -o "$pp"
for _ in $(seq "${REPS:-6}"); do
  p0=$("$pp")
  l=$("$LMPDIR/run.sh" "$N" 2 0.4 | sed -n 's/^particle_steps_per_s=//p')
  p1=$("$pp")
  t=$(OMP_NUM_THREADS=2 OMP_PROC_BIND=true "$B" --lammps-data "$WORKDIR/N${N}_mu0.4.data" --threads 2 --steps "$NBENCH" --warmup 500 | sed -n 's/^particle_steps_per_s=//p')
  p2=$("$pp")
  echo "pp $p0/$p1/$p2 ns  LAMMPS $l  tellin $t  ratio $(python3 -c "print(round($t/$l,2))")"
done

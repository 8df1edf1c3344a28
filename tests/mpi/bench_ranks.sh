#!/usr/bin/env bash
# The bed split across 2, 3 and 4 MPI ranks gives the state of one process
# (id order): the particle digest after settling and timed steps is the same.
# Each split must have rebuilt its lists, migrated particles and exchanged
# ghosts, or the test proves nothing. Then a split into slabs thinner than
# the ghost layer must be refused with a message naming both widths.
# usage: bench_ranks.sh TELLIN_BENCH MPIEXEC
set -euo pipefail
bench=$1; mpiexec=$2
root=(); [ "$(id -u)" -eq 0 ] && root=(--allow-run-as-root)
args=(--n 4000 --settle 1500 --warmup 50 --steps 200 --contact.mu 0.4 --state-digest true --threads 1)
digest() { sed -n 's/^particle_digest=//p'; }
one=$(OMP_NUM_THREADS=1 "$bench" "${args[@]}" --sum-order ids | digest)
[ -n "$one" ] || { echo "FAIL: no particle_digest from one process"; exit 1; }
echo "1 process: $one"
for k in 2 3 4; do
  out=$(OMP_NUM_THREADS=1 "$mpiexec" "${root[@]}" --oversubscribe -np "$k" -x OMP_NUM_THREADS "$bench" "${args[@]}")
  d=$(echo "$out" | digest)
  line=$(echo "$out" | grep -E "^  split: [0-9]+ ranks")
  echo "$k ranks: $d; $line"
  [ "$d" = "$one" ] || { echo "FAIL: $k ranks give $d, one process $one"; exit 1; }
  builds=$(echo "$line" | sed -n 's/.*traffic: \([0-9]*\) ghost builds.*/\1/p')
  refreshes=$(echo "$line" | sed -n 's/.* \([0-9]*\) refreshes.*/\1/p')
  migrated=$(echo "$line" | sed -n 's/.* \([0-9]*\) migrated particles.*/\1/p')
  [ "${builds:-0}" -gt 1 ] && [ "${refreshes:-0}" -gt 0 ] && [ "${migrated:-0}" -gt 0 ] ||
    { echo "FAIL: $k ranks: expected rebuilds, ghost refreshes and migrations (got $builds, $refreshes, $migrated)"; exit 1; }
done
# the cuts moved at every rebuild where the slabs' counts differ at all: the same bits
out=$(OMP_NUM_THREADS=1 "$mpiexec" "${root[@]}" --oversubscribe -np 3 -x OMP_NUM_THREADS "$bench" "${args[@]}" --rebalance 1)
d=$(echo "$out" | digest)
rebalances=$(echo "$out" | sed -n 's/.* \([0-9]*\) rebalances.*/\1/p')
[ "$d" = "$one" ] && [ "${rebalances:-0}" -gt 0 ] ||
  { echo "FAIL: 3 ranks rebalancing: $d ($rebalances rebalances), one process $one"; exit 1; }
echo "3 ranks, cuts moved at $rebalances rebuilds: $d"
# x is 13.8 mm wide here, 12 lattice columns of 1.15 mm: 12 slabs are thinner than 2 r_max + skin = 1.22 mm
set +e
err=$(OMP_NUM_THREADS=1 "$mpiexec" "${root[@]}" --oversubscribe -np 12 -x OMP_NUM_THREADS "$bench" "${args[@]}" --split-axis 0 2>&1)
rc=$?
set -e
echo "$err" | grep -q "less than the ghost layer" && [ $rc -ne 0 ] ||
  { echo "FAIL: 12 thin slabs were not refused (rc $rc): $err"; exit 1; }
echo "12 slabs along x: refused: $(echo "$err" | grep -m1 'ghost layer')"
echo PASS

#!/usr/bin/env bash
# The bed split across 2, 3 and 4 MPI ranks gives the state of one process
# (id order): the particle digest after settling and timed steps is the same,
# and so are the bits of the energy budget's terms and energies.
# Each split must have rebuilt its lists, migrated particles and exchanged
# ghosts, or the test proves nothing. 4 ranks split the tall bed in slabs
# along z (the least cut area); a 2x2x1 grid on 4 and a 2x2x2 grid on 8
# (ghosts passed on along y and z to the edge and corner neighbours) and a
# 3x2x1 grid whose cuts move at every rebuild give the same bits. Then a
# split into slabs thinner than the ghost layer, and a rank count that does
# not divide as asked, must be refused with a message.
# usage: bench_ranks.sh TELLIN_BENCH MPIEXEC
set -euo pipefail
bench=$1; mpiexec=$2
root=(); [ "$(id -u)" -eq 0 ] && root=(--allow-run-as-root)
args=(--n 4000 --settle 1500 --warmup 50 --steps 200 --contact.mu 0.4 --state-digest true --threads 1 --track-energy true)
# the state, and the energy budget's terms (exact sums over the ranks)
digest() { tr '\n' ' ' | sed -n 's/.*energy_bits=\([^ ]*\) .*particle_digest=\([^ ]*\).*/\2 energy \1/p'; }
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
# grids: ghosts of ghosts to the edge and corner neighbours
for g in 4:2x2x1 8:2x2x2; do
  out=$(OMP_NUM_THREADS=1 "$mpiexec" "${root[@]}" --oversubscribe -np "${g%%:*}" -x OMP_NUM_THREADS "$bench" "${args[@]}" --split-grid "${g#*:}")
  d=$(echo "$out" | digest)
  echo "$out" | grep -q "in a ${g#*:} grid of domains" || { echo "FAIL: ${g%%:*} ranks: not the ${g#*:} grid"; exit 1; }
  [ "$d" = "$one" ] || { echo "FAIL: ${g#*:} grid: $d, one process $one"; exit 1; }
  echo "${g#*:} grid on ${g%%:*} ranks: $d"
done
# the cuts moved at every rebuild where the domains' counts differ at all: the same bits
out=$(OMP_NUM_THREADS=1 "$mpiexec" "${root[@]}" --oversubscribe -np 6 -x OMP_NUM_THREADS "$bench" "${args[@]}" --split-grid 3x2x1 --rebalance 1)
d=$(echo "$out" | digest)
rebalances=$(echo "$out" | sed -n 's/.* \([0-9]*\) rebalances.*/\1/p')
[ "$d" = "$one" ] && [ "${rebalances:-0}" -gt 0 ] ||
  { echo "FAIL: 3x2x1 grid rebalancing: $d ($rebalances rebalances), one process $one"; exit 1; }
echo "3x2x1 grid, cuts moved at $rebalances rebuilds: $d"
# refused(NAME, RANKS, MESSAGE, ARGS...): the split fails with MESSAGE
refused() {
  local name=$1 k=$2 want=$3 err rc; shift 3
  set +e
  err=$(OMP_NUM_THREADS=1 "$mpiexec" "${root[@]}" --oversubscribe -np "$k" -x OMP_NUM_THREADS "$bench" "${args[@]}" "$@" 2>&1)
  rc=$?
  set -e
  echo "$err" | grep -qF "$want" && [ $rc -ne 0 ] || { echo "FAIL: $name was not refused (rc $rc): $err"; exit 1; }
  echo "$name: refused: $(echo "$err" | grep -m1 -F "$want")"
}
# the settled bed is 12.65 mm wide in x: 10 domains of 2 r_max + skin = 1.22 mm fit, 12 slabs do not
refused "12 slabs along x" 12 "as wide as the ghost layer of 0.00122 m" --split-axis 0
refused "3 ranks as 2x?x1" 3 "3 processes do not divide as asked (2x?x1)" --split-grid 2x0x1
echo PASS

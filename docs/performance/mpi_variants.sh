#!/usr/bin/env bash
# Every swimmer variant at `ci` (1 cycle, a probe at 50 deg): one process in id
# order against 2 and 3 MPI processes; prints the three state_digest_by_id.
# usage: docs/performance/mpi_variants.sh [TELLIN_SWIMMER]
set -uo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
S=${1:-$ROOT/build/scenarios/tellin-swimmer}
root=(); [ "$(id -u)" -eq 0 ] && root=(--allow-run-as-root)
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
export OMP_NUM_THREADS=1
key() { sed -n "s/^state_digest_by_id = '\(.*\)'/\1/p" "$1/summary.toml"; }
for v in base rods frictionless one_wing mid_body; do
  A=(--preset ci --variant "$v" --beds "$work/beds" --stroke.cycles 1 --analysis.probe_angles 50)
  "$S" "${A[@]}" --run.sum_order ids --out "$work/${v}_1" > "$work/${v}_1.log" 2>&1 || echo "FAIL $v, one process"
  for k in 2 3; do
    mpirun "${root[@]}" --oversubscribe -np "$k" -x OMP_NUM_THREADS "$S" "${A[@]}" --out "$work/${v}_$k" > "$work/${v}_$k.log" 2>&1 ||
        echo "FAIL $v, $k processes"
  done
  d1=$(key "$work/${v}_1"); d2=$(key "$work/${v}_2"); d3=$(key "$work/${v}_3")
  echo "$v: 1 process $d1, 2 processes $d2, 3 processes $d3 $([ "$d1" = "$d2" ] && [ "$d1" = "$d3" ] && echo same || echo DIFFER)"
done

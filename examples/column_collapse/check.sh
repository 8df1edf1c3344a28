#!/usr/bin/env bash
# The guide's example at a small size (CI): a column of aspect ratio 1
# collapses to rest, with a runout within a factor of two of the laboratory
# scaling (L_f - L0)/L0 = 1.2 a, and writes snapshots ParaView and h5py read.
set -euo pipefail
exe=$1
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
log=$("$exe" --aspect 1 --out "$out")
echo "$log"
grep -q "at rest: yes" <<<"$log" || { echo "FAIL: the deposit did not come to rest"; exit 1; }
ratio=$(sed -n 's/.*(ratio \([0-9.]*\)).*/\1/p' <<<"$log")
awk -v r="$ratio" 'BEGIN { exit !(r >= 0.5 && r <= 2.0) }' || { echo "FAIL: runout ratio $ratio outside [0.5, 2]"; exit 1; }
for f in column.h5 column.xdmf deposit.h5 deposit.xdmf deposit.csv; do
  [ -s "$out/$f" ] || { echo "FAIL: $f missing"; exit 1; }
done
# a bad value is refused, naming the key and the limit
if msg=$("$exe" --aspect 50 2>&1); then echo "FAIL: --aspect 50 accepted"; exit 1; fi
grep -q "aspect" <<<"$msg" || { echo "FAIL: the refusal does not name the key: $msg"; exit 1; }
echo "column_collapse: ok (ratio $ratio)"

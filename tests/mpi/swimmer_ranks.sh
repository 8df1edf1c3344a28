#!/usr/bin/env bash
# The `ci` swimmer split across 2, 3 and 4 MPI processes gives the state,
# series and contact probes of one process in id order (--run.sum_order ids),
# bit for bit, and so do its frictionless and mid-body variants on 3; each split must have rebuilt its lists, migrated particles and
# exchanged ghosts. A run stopped after one cycle on 4 processes continues on
# 3, then on 1, to the same state as an uninterrupted run, as does a run whose
# one process got SIGTERM. 4 processes lay the container out as a 2x2x1 grid
# of domains (the least cut area). A split into more slabs than the
# container holds is refused with a message, and the other processes stop
# with it; so is a process count that does not divide as asked, before the bed.
# usage: swimmer_ranks.sh TELLIN_SWIMMER MPIEXEC
set -euo pipefail
exe=$1; mpiexec=$2
root=(); [ "$(id -u)" -eq 0 ] && root=(--allow-run-as-root)
work=$(mktemp -d /var/tmp/tellin_swimmer_ranks.XXXXXX)
trap 'rm -rf "$work"' EXIT
export OMP_NUM_THREADS=1
args=(--preset ci --beds "$work/beds" --analysis.probe_angles 20,50,80)
split() { local k=$1; shift; "$mpiexec" "${root[@]}" --oversubscribe -np "$k" -x OMP_NUM_THREADS "$exe" "${args[@]}" "$@"; }
key() { sed -n "s/^$1 = '\?\([^']*\)'\?$/\1/p" "$2/summary.toml"; }
fail() { echo "FAIL: $*"; exit 1; }
# the first split prepares the bed (its first process alone; the others wait for it)
split 2 --stroke.cycles 2 --out "$work/r2" > "$work/r2.log" 2>&1 || fail "2 processes: $(tail -3 "$work/r2.log")"
grep -q "prepared bed written" "$work/r2.log" || fail "the split run did not prepare the bed"
"$exe" "${args[@]}" --run.sum_order ids --stroke.cycles 2 --out "$work/one" > "$work/one.log" 2>&1 ||
    fail "one process: $(tail -3 "$work/one.log")"
ref=$(key state_digest_by_id "$work/one"); series=$(key series_digest "$work/one")
echo "1 process: state $ref, series $series, dy/L $(key dy_over_L_per_cycle "$work/one")"
for k in 2 3 4; do
  [ "$k" = 2 ] || split "$k" --stroke.cycles 2 --out "$work/r$k" > "$work/r$k.log" 2>&1 || fail "$k processes: $(tail -3 "$work/r$k.log")"
  d=$(key state_digest_by_id "$work/r$k"); sd=$(key series_digest "$work/r$k")
  line=$(grep "^mpi traffic" "$work/r$k.log")
  [ "$k" != 4 ] || grep -q "in a 2x2x1 grid of domains" "$work/r4.log" || fail "4 processes: not a 2x2x1 grid: $(grep 'split across' "$work/r4.log")"
  echo "$k processes: state $d, series $sd; $line"
  [ "$d" = "$ref" ] || fail "$k processes: state $d, one process $ref"
  [ "$sd" = "$series" ] || fail "$k processes: series $sd, one process $series"
  [ "$(key identity_digest "$work/r$k")" = "$(key identity_digest "$work/one")" ] || fail "$k processes: another run identity"
  builds=$(echo "$line" | sed -n 's/.*: \([0-9]*\) ghost builds.*/\1/p')
  refreshes=$(echo "$line" | sed -n 's/.* \([0-9]*\) refreshes.*/\1/p')
  migrated=$(echo "$line" | sed -n 's/.* \([0-9]*\) particles migrated.*/\1/p')
  [ "${builds:-0}" -gt "$k" ] && [ "${refreshes:-0}" -gt 0 ] && [ "${migrated:-0}" -gt 0 ] ||
      fail "$k processes: expected rebuilds, ghost refreshes and migrations (got $builds, $refreshes, $migrated)"
done
# the frictionless variant (no pair history kept) and the one with an inert mid-body
for v in frictionless mid_body; do
  "$exe" "${args[@]}" --variant "$v" --run.sum_order ids --stroke.cycles 1 --out "$work/${v}_1" > "$work/${v}_1.log" 2>&1 ||
      fail "$v, one process: $(tail -3 "$work/${v}_1.log")"
  split 3 --variant "$v" --stroke.cycles 1 --out "$work/${v}_3" > "$work/${v}_3.log" 2>&1 || fail "$v, 3 processes: $(tail -3 "$work/${v}_3.log")"
  [ "$(key state_digest_by_id "$work/${v}_3")" = "$(key state_digest_by_id "$work/${v}_1")" ] ||
      fail "$v: 3 processes $(key state_digest_by_id "$work/${v}_3"), one process $(key state_digest_by_id "$work/${v}_1")"
  echo "$v: 3 processes give one process's state $(key state_digest_by_id "$work/${v}_1")"
done
# the probes and snapshots of the whole system: the same contacts and forces
/usr/bin/python3 - "$work/one" "$work/r4" <<'PY' || fail "probes or snapshots of 4 processes differ from one process's"
import glob, os, sys
import h5py, numpy as np
one, four = sys.argv[1:]
names = sorted(os.path.basename(p) for p in glob.glob(one + "/probes/*.h5"))
assert len(names) > 5 and names == sorted(os.path.basename(p) for p in glob.glob(four + "/probes/*.h5")), "probe files"
for n in names:
    a, b = h5py.File(f"{one}/probes/{n}"), h5py.File(f"{four}/probes/{n}")
    assert np.array_equal(np.sort(a["contacts/force"][:]), np.sort(b["contacts/force"][:])), n
    for k in ("zones/n_tip", "zones/n_hub", "mobilised/count", "particles"):
        assert a[k][()] == b[k][()], (n, k)
    # sums over particles in the store's order (Morton on one process, ids
    # in the gathered whole): the same to rounding
    for k in ("zones/z_tip", "zones/z_hub", "mobilised/mass", "mobilised/momentum"):
        x, y = float(a[k][()]), float(b[k][()])
        assert (np.isnan(x) and np.isnan(y)) or abs(x - y) <= 1e-12 * abs(x), (n, k, x, y)
for n in ("start.h5", "final.h5"):
    a, b = h5py.File(f"{one}/{n}"), h5py.File(f"{four}/{n}")
    ia, ib = np.argsort(a["particles/id"][:]), np.argsort(b["particles/id"][:])
    assert np.array_equal(a["particles/position"][:][ia], b["particles/position"][:][ib]), n
    assert len(a["contacts/pair/id1"]) == len(b["contacts/pair/id1"]), n
    fa = np.sort(np.linalg.norm(a["contacts/pair/normal_force"][:], axis=1))
    assert np.array_equal(fa, np.sort(np.linalg.norm(b["contacts/pair/normal_force"][:], axis=1))), n
print(f"probes ({len(names)}) and snapshots: the same contacts and forces on 4 processes as on one")
PY
# stopped after one cycle on 4 processes, continued on 3, then on 1
split 4 --stroke.cycles 1 --out "$work/restart" > "$work/s4.log" 2>&1 || fail "restart, 4 processes: $(tail -3 "$work/s4.log")"
split 3 --stroke.cycles 2 --out "$work/restart" > "$work/s3.log" 2>&1 || fail "restart, 3 processes: $(tail -3 "$work/s3.log")"
grep -q "resuming from" "$work/s3.log" || fail "3 processes did not resume the 4 processes' checkpoint"
[ "$(key state_digest_by_id "$work/restart")" = "$ref" ] || fail "4 then 3 processes: state $(key state_digest_by_id "$work/restart"), uninterrupted $ref"
"$exe" "${args[@]}" --run.sum_order ids --stroke.cycles 3 --out "$work/restart" > "$work/s1.log" 2>&1 || fail "restart, 1 process: $(tail -3 "$work/s1.log")"
"$exe" "${args[@]}" --run.sum_order ids --stroke.cycles 3 --out "$work/three" > "$work/three.log" 2>&1 || fail "3 cycles: $(tail -3 "$work/three.log")"
[ "$(key state_digest_by_id "$work/restart")" = "$(key state_digest_by_id "$work/three")" ] && \
    [ "$(key series_digest "$work/restart")" = "$(key series_digest "$work/three")" ] ||
    fail "4, then 3, then 1 process: state $(key state_digest_by_id "$work/restart"), uninterrupted $(key state_digest_by_id "$work/three")"
echo "restart: 1 cycle on 4 processes, the 2nd on 3, the 3rd on 1: the uninterrupted run's state and series"
# SIGTERM to one of 2 processes: both checkpoint at the same step and stop (143);
# 3 processes continue to the uninterrupted run's state
split 2 --stroke.cycles 16 --out "$work/signal" > "$work/sig.log" 2>&1 &
launcher=$!
for _ in $(seq 100); do grep -q "^bed:" "$work/sig.log" 2>/dev/null && break; sleep 0.1; done
sleep 1
pkill -TERM -n -f -- "--stroke.cycles 16 --out $work/signal" || true
set +e; wait $launcher; rc=$?; set -e
grep -q '^status = "interrupted"' "$work/signal/run.toml" || fail "SIGTERM to one process: no interrupted checkpoint (rc $rc)"
split 3 --stroke.cycles 16 --out "$work/signal" > "$work/sig3.log" 2>&1 || fail "after SIGTERM, 3 processes: $(tail -3 "$work/sig3.log")"
"$exe" "${args[@]}" --run.sum_order ids --stroke.cycles 16 --out "$work/sixteen" > "$work/sixteen.log" 2>&1 || fail "16 cycles"
[ "$(key state_digest_by_id "$work/signal")" = "$(key state_digest_by_id "$work/sixteen")" ] ||
    fail "SIGTERM at cycle $(sed -n 's/^cycles_done = //p' "$work/signal/run.toml"), continued on 3 processes: another state"
echo "SIGTERM to one of 2 processes (mpirun exit $rc), continued on 3: $(grep -m1 -o 'resuming from .*' "$work/sig3.log"); the uninterrupted state"
# more slabs than the container holds: refused, and every process stops
set +e
err=$(timeout 120 "$mpiexec" "${root[@]}" --oversubscribe -np 16 -x OMP_NUM_THREADS "$exe" "${args[@]}" --run.domains 16x1x1 --out "$work/r16" 2>&1)
rc=$?
set -e
[ $rc -ne 0 ] && [ $rc -ne 124 ] && echo "$err" | grep -q "as wide as the ghost layer" ||
    fail "16 thin slabs were not refused with a message (rc $rc): $(echo "$err" | tail -3)"
echo "16 slabs: refused: $(echo "$err" | grep -m1 -o 'no grid of 16 domains.*')"
set +e
err=$(timeout 60 "$mpiexec" "${root[@]}" --oversubscribe -np 3 -x OMP_NUM_THREADS "$exe" "${args[@]}" --run.domains 2x2x1 --out "$work/r3bad" 2>&1)
rc=$?
set -e
[ $rc -ne 0 ] && [ $rc -ne 124 ] && echo "$err" | grep -q "holds 4 domains, but 3 processes run" && [ ! -e "$work/r3bad/run.toml" ] ||
    fail "3 processes as 2x2x1 were not refused before the run (rc $rc): $(echo "$err" | tail -3)"
echo "3 processes as 2x2x1: refused: $(echo "$err" | grep -m1 -o 'the domain grid.*')"
echo PASS

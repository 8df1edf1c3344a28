#!/usr/bin/env bash
# The bits a refactor of the engine must keep, as one list of digests: run it
# with the binaries before and after a change and compare the two lists
# (`diff`). It checks the `ci` swimmer of every variant (identity, bed, state
# and series digests, 1 and 2 threads, both sum orders), the bench bed (state
# digest, tiled and id order, frictional and frictionless, 1 and 2 threads,
# the energy budget's bits) and that a checkpoint written by REF_BIN_DIR's
# swimmer resumes under BIN_DIR's with the uninterrupted run's digests.
# usage: scripts/refactor_guard.sh BIN_DIR [REF_BIN_DIR] > digests.txt
#   BIN_DIR holds tellin-swimmer and tellin-bench (e.g. build/scenarios).
set -euo pipefail
bin=$(cd "${1:?BIN_DIR}" && pwd)
ref=$(cd "${2:-$1}" && pwd)
work=$(mktemp -d /var/tmp/refactor_guard.XXXXXX)
trap 'rm -rf "$work"' EXIT
key() { sed -n "s/^$1 = '\\(.*\\)'$/\\1/p" "$2"; }
swimmer() {  # swimmer NAME THREADS ARGS...
    local name=$1 threads=$2
    shift 2
    OMP_NUM_THREADS=$threads "$bin/tellin-swimmer" --preset ci --beds "$work/beds" --out "$work/$name" "$@" \
        > "$work/$name.log" 2>&1 || { echo "$name: exit $?"; tail -3 "$work/$name.log"; return; }
    local s=$work/$name/summary.toml
    echo "$name identity $(key identity_digest "$s") bed $(key bed_digest "$s")" \
        "state $(key state_digest "$s") by_id $(key state_digest_by_id "$s") series $(key series_digest "$s")"
}
for v in base frictionless rods one_wing mid_body; do
    swimmer "swimmer_${v}_t1" 1 --variant "$v"
done
swimmer swimmer_base_t2 2
swimmer swimmer_base_ids_t2 2 --run.sum_order ids
bench() {  # bench NAME THREADS ARGS...
    local name=$1 threads=$2
    shift 2
    OMP_NUM_THREADS=$threads "$bin/tellin-bench" --n 3000 --settle 2000 --steps 200 --warmup 0 --threads "$threads" \
        "$@" > "$work/$name.log" 2>&1 || { echo "$name: exit $?"; return; }
    echo "$name $(grep -E '^(state_digest|energy_bits)=' "$work/$name.log" | tr '\n' ' ')"
}
for t in 1 2; do
    for order in tiles ids; do
        bench "bench_mu0.4_${order}_t$t" "$t" --state-digest true --sum-order "$order"
        bench "bench_mu0_${order}_t$t" "$t" --state-digest true --sum-order "$order" --contact.mu 0
    done
    bench "bench_energy_t$t" "$t" --track-energy true
    bench "bench_energy_ids_t$t" "$t" --track-energy true --sum-order ids
done
# A checkpoint of REF's swimmer, interrupted mid-run, resumed by BIN's.
OMP_NUM_THREADS=1 timeout -s INT 0.8 "$ref/tellin-swimmer" --preset ci --beds "$work/beds" --out "$work/resume" \
    --run.checkpoint_interval 0 > "$work/resume.log" 2>&1 || true
OMP_NUM_THREADS=1 "$bin/tellin-swimmer" --preset ci --beds "$work/beds" --out "$work/resume" >> "$work/resume.log" 2>&1 ||
    echo "resume: exit $?"
s=$work/resume/summary.toml
grep -m1 -o 'resuming from .* at cycle [0-9.]*' "$work/resume.log" | sed 's|.*at|resumed at|' || echo "resume: not interrupted"
echo "resumed state $(key state_digest "$s") series $(key series_digest "$s") (the uninterrupted base run's, above)"

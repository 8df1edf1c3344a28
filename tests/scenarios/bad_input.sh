#!/usr/bin/env bash
# Bad input to tellin-swimmer: each case must exit non-zero with a message
# naming the value, and leave existing output files untouched. Then a run
# killed with SIGKILL at a random moment must leave a readable checkpoint
# from which the rerun resumes and ends exactly like an uninterrupted run.
# usage: bad_input.sh /path/to/tellin-swimmer
set -u
exe=$1
source "$(cd "$(dirname "$0")" && pwd)/expect.sh"
work=$(mktemp -d /tmp/tellin_bad_input.XXXXXX)
trap 'rm -rf "$work"' EXIT
cd "$work"
mkdir -p runs/existing && echo "precious" > runs/existing/series.h5 && cp runs/existing/series.h5 guard
after_each() {  # bad input must leave existing outputs byte-identical
    cmp -s guard runs/existing/series.h5 || { echo "FAIL: $* modified an existing output"; failures=$((failures + 1)); }
}
printf 'bogus_key = 1\n' > unknown.toml
printf '[swimmer]\nmass = "heavy"\n' > wrongtype.toml
expect 2 "unknown key(s) bogus_key" --config unknown.toml --out runs/existing
expect 2 "wrong type" --config wrongtype.toml --out runs/existing
expect 2 "cannot be read\|config file" --config missing.toml --out runs/existing
expect 2 "swimmer.mass = -0.001 is out of range" --swimmer.mass -0.001 --out runs/existing
expect 2 "contact.mu = -0.1 is out of range" --contact.mu -0.1 --out runs/existing
expect 2 "run.dt = -1e-05 is out of range" --run.dt -1e-5 --out runs/existing
expect 2 "theta_o = 10 deg must exceed" --stroke.theta_o 10 --out runs/existing
expect 2 "container width 0.05 m is too small" --swimmer.gap 0.03 --out runs/existing
expect 2 "unknown preset 'huge'" --preset huge --out runs/existing
expect 2 "unknown variant 'squid'" --variant squid --out runs/existing
expect 2 "not expected\|command line" --no-such-flag 3 --out runs/existing
expect 2 "parent '/nonexistent' does not exist" --out /nonexistent/run
expect 2 "exceeds" --preset ci --run.dt 2e-3 --out runs/existing --beds runs/beds_dt
# a time step so small that a phase would never end (the step count wrapped at 2^64)
expect 2 "run.dt = 1e-300 s makes a settling phase of 0.3 s take 3e+299 steps; at most 1e+12" --preset ci --run.dt 1e-300 --out runs/existing --beds runs/beds_dt
expect 2 "take 2e+14 steps; at most 1e+12" --preset ci --run.stroke_dt 1e-15 --out runs/existing --beds runs/beds_dt
# a folder given as the configuration file (toml++ read it as an empty file)
expect 2 "config file '/tmp' is not a regular file" --config /tmp --out runs/existing
# an unreadable checkpoint: refused, and left as it was
mkdir -p runs/broken && head -c 3000 /dev/urandom > runs/broken/run.h5 && echo 't_start = 0.0' > runs/broken/run_meta.toml
cp runs/broken/run.h5 broken.copy
expect 3 "cannot be read" --preset ci --out runs/broken
cmp -s broken.copy runs/broken/run.h5 || { echo "FAIL: the broken checkpoint was modified"; failures=$((failures + 1)); }

# SIGKILL at a random moment after the first checkpoint, then resume.
"$exe" --preset ci --stroke.cycles 6 --out runs/whole > whole.log 2>&1 || { echo "FAIL: reference run"; failures=$((failures + 1)); }
"$exe" --preset ci --stroke.cycles 6 --out runs/killed --run.checkpoint_interval 1 > killed.log 2>&1 &
pid=$!
for _ in $(seq 200); do [ -f runs/killed/run.h5 ] && break; sleep 0.05; done
sleep "0.$((RANDOM % 9 + 1))"
kill -9 "$pid" 2>/dev/null; wait "$pid" 2>/dev/null
ls runs/killed/*.tmp >/dev/null 2>&1 && echo "(a temporary file was left mid-write; the checkpoint itself must be intact)"
"$exe" --preset ci --stroke.cycles 6 --out runs/killed > resumed.log 2>&1 || { echo "FAIL: resume after SIGKILL: $(tail -3 resumed.log)"; failures=$((failures + 1)); }
grep -q "resuming" resumed.log || echo "(the kill came after the run had finished writing; nothing to resume)"
a=$(grep dy_over_L_per_cycle runs/whole/summary.toml); b=$(grep dy_over_L_per_cycle runs/killed/summary.toml)
if [ "$a" = "$b" ] && [ -n "$a" ]; then echo "ok:   killed + resumed run matches: $b"; else echo "FAIL: '$a' vs '$b'"; failures=$((failures + 1)); fi
echo "$failures failure(s)"
[ "$failures" -eq 0 ]

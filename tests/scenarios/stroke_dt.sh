#!/usr/bin/env bash
# run.stroke_dt, the stroke's time step on a bed prepared at run.dt (a time-step
# study on one bed): at the bed's own dt it is the same run bit for bit (its
# identity aside); at dt/2 the same prepared bed takes twice the steps; above
# the stability limit it is refused naming the value; a run without it keeps
# the identity it had before the key existed.
# usage: stroke_dt.sh /path/to/tellin-swimmer
set -u
exe=$1
source "$(cd "$(dirname "$0")" && pwd)/expect.sh"
work=$(mktemp -d /tmp/tellin_stroke_dt.XXXXXX)
trap 'rm -rf "$work"' EXIT
cd "$work"
value() { sed -n "s/^$1 = '\{0,1\}\([^']*\)'\{0,1\}$/\1/p" "$2/summary.toml" | head -1; }  # the summary's own key, before its [config]
run() { local out=$1; shift; "$exe" --preset ci --beds beds --out "$out" "$@" > "$out.log" 2>&1 \
            || { echo "FAIL: $out: $(tail -2 "$out.log")"; failures=$((failures + 1)); }; }
run same
run same_dt --run.stroke_dt 4e-5        # the ci preset's dt
run half --run.stroke_dt 2e-5
for key in state_digest series_digest; do
    [ "$(value $key same)" = "$(value $key same_dt)" ] && echo "ok:   stroke_dt = run.dt: the same $key" \
        || { echo "FAIL: stroke_dt = run.dt changes $key"; failures=$((failures + 1)); }
done
[ "$(value identity_digest same)" != "$(value identity_digest same_dt)" ] \
    || { echo "FAIL: a given stroke_dt is not in the identity"; failures=$((failures + 1)); }
# a run that does not give the key keeps the identity it had before the key existed (its committed record's)
id=$("$exe" --preset medium --beds beds --print-identity --variant base --swimmer.gap 0.011 | sed -n "s/^identity_digest = '\(.*\)'$/\1/p")
[ "$id" = "xxh3-64:eedcd448ca3f3e28" ] && echo "ok:   medium geom_S11 keeps its identity $id (figures/medium/records/geom_S11.json)" \
    || { echo "FAIL: medium geom_S11's identity is $id, its record's xxh3-64:eedcd448ca3f3e28"; failures=$((failures + 1)); }
[ "$(value bed_digest same)" = "$(value bed_digest half)" ] && [ "$(value dt half)" = "2e-05" ] \
    && [ "$(value steps half)" -eq $((2 * $(value steps same))) ] \
    && echo "ok:   stroke_dt = dt/2: the same bed ($(value bed_digest half)), $(value steps half) steps against $(value steps same)" \
    || { echo "FAIL: stroke_dt = dt/2: bed $(value bed_digest half) vs $(value bed_digest same), dt $(value dt half), steps $(value steps half) vs $(value steps same)"; failures=$((failures + 1)); }
# the half steps integrate the same stroke time (a step of dt/2, not dt taken twice as often)
ends=$(/usr/bin/python3 -c "import h5py, sys; print(*(float(h5py.File(d + '/series.h5')['t'][-1]) for d in sys.argv[1:]))" same half)
/usr/bin/python3 -c "import sys; a, b = map(float, sys.argv[1:]); sys.exit(abs(a - b) > 1e-9 * a)" $ends \
    && [ "$(value state_digest same)" != "$(value state_digest half)" ] \
    && echo "ok:   stroke_dt = dt/2 ends at the same time ($ends s) in another state" \
    || { echo "FAIL: stroke_dt = dt/2 ends at $ends s (or in the same state)"; failures=$((failures + 1)); }
expect 2 "exceeds" --preset ci --beds beds --run.stroke_dt 2e-3 --out refused
echo "$failures failure(s)"
[ "$failures" -eq 0 ]

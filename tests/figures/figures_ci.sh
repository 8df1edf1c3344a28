#!/usr/bin/env bash
# The figure pipeline end to end at the `ci` preset (all twelve figures), its
# independent checks (check_figures.py), and a deliberately wrong input (a
# series with opening and closing swapped) that the checks must catch.
# usage: figures_ci.sh SOURCE_DIR BUILD_DIR TELLIN_SWIMMER
set -u
src=$1 build=$2 exe=$3
work=$(mktemp -d /var/tmp/tellin_figures.XXXXXX)
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
figs() { /usr/bin/python3 "$src/scripts/figures.py" --preset ci --only 1,2,3,4,5,6,7,8,9,10,11,12 --root "$work/runs" --out "$work/figures" \
             --exe "$exe" --build "$build" "$@"; }
figs > "$work/first.log" 2>&1 || fail "figures.py: $(tail -5 "$work/first.log")"
tail -4 "$work/first.log"
for f in fig01.png fig01.csv fig02.png fig02.pdf fig02.csv fig02_be.png fig02_be.csv fig03.png fig03.csv fig04_a.png fig04.png fig04.csv fig05.png fig05.csv fig06.png fig06.pdf fig06.csv fig06_retardation.csv fig07.png fig07.csv fig08.png fig08.csv fig08_a.png fig09.png fig09.csv fig10.png fig10.csv fig11.png fig11.pdf fig11.csv fig12.png fig12.csv values.csv; do
    [ -s "$work/figures/$f" ] || fail "figures/ci/$f missing or empty"
done
grep -q "^# run geom_S11: identity xxh3-64:" "$work/figures/fig02.csv" || fail "fig02.csv does not name its runs"
# The set's ETA counts the beds still to prepare (a third of a case's time at medium), and
# a study's ETA of more than a day prints its hours whole.
grep -q "ETA [0-9:]* for the set (.* bed(s) to prepare at [0-9]* s each" "$work/first.log" \
    && echo "ok:   the ETA counts the beds to prepare: $(grep -m1 -o 'ETA [0-9:]* for the set (.* bed(s) to prepare at [0-9]* s each' "$work/first.log")" \
    || fail "no ETA counted the beds to prepare: $(grep -m2 'ETA' "$work/first.log")"
/usr/bin/python3 - "$src/scripts" "$work/runs/geom_S11" <<'PY' || fail "set_eta / hms / stroke_done"
import os, sys
sys.path.insert(0, sys.argv[1])
import figures
# a case's checkpoint says how much of its stroke is done: all of it, once finished
s = figures.complete_summary(os.path.join(sys.argv[2], "summary.toml"))
done, whole = figures.stroke_done(sys.argv[2]), float(s["steps"]) * float(s["dt"])
assert abs(done - whole) < 1e-6 * whole, (done, whole)
assert figures.stroke_done(os.path.join(sys.argv[2], "no such case")) == 0.0
per_s, per_bed = figures.set_costs([{"steps": 1000, "dt": 1e-3, "stroke_wall_time_s": 50.0, "preparation_wall_time_s": 30.0},
                                    {"steps": 3000, "dt": 1e-3, "stroke_wall_time_s": 150.0, "preparation_wall_time_s": 0.0}])
assert (per_s, per_bed) == (50.0, 30.0), (per_s, per_bed)
seconds, words = figures.set_eta(100.0, 2, per_s, per_bed, 2)  # (100 x 50 + 2 x 30) / 2 jobs
assert seconds == 2530.0 and "2 bed(s) to prepare at 30 s each" in words, (seconds, words)
assert "not counted" in figures.set_eta(1.0, 1, per_s, None, 1)[1]
assert figures.set_eta(1.0, 0, None, None, 1) is None
# a job runs the base cases first, then the longest stroke left first (ties in the given order)
left = {"short": 0.26, "base_mu0": 5.25, "long": 10.5, "half_done": 1.0, "base": 5.25, "tie": 1.0, "done": 0.0}
order = figures.run_order(list(left), {"base", "base_mu0"}, left)
assert order == ["base_mu0", "base", "long", "half_done", "tie", "short", "done"], order
assert figures.hms(2 * 86400 + 3661) == "49:01:01", figures.hms(2 * 86400 + 3661)
print(f"ok:   stroke_done ({done:.4g} s of {whole:.4g}), set_costs, set_eta, hms (a two-day ETA reads 49:01:01) and run_order (base cases, then the longest first)")
PY
/usr/bin/python3 "$src/tests/figures/check_figures.py" "$work/runs" "$work/figures" || fail "independent checks"
# A second invocation computes nothing: every case reports itself finished.
figs > "$work/second.log" 2>&1 || fail "second figures.py: $(tail -3 "$work/second.log")"
# (30: the 33 cases less the gap the ci container cannot hold and the two inertia cases that are the
# base cases of their medium at the ci period, which run once under the base case's name)
n=$(grep -l "is finished" "$work"/runs/*/log.txt | wc -l); m=$(ls "$work"/runs/*/summary.toml | wc -l)
[ "$n" -eq "$m" ] && [ "$m" -ge 30 ] && echo "ok:   rerun: all $m finished cases reported finished" || fail "rerun: $n of $m cases reported finished"
# --status runs nothing and says so: every run finished, the gaps the container cannot hold refused
logged=$(cat "$work"/runs/*/log.txt | wc -l)
figs --status > "$work/status.log" 2>&1 || fail "figures.py --status: $(tail -3 "$work/status.log")"
f=$(grep -c " finished: dy/L" "$work/status.log")
if [ "$f" -eq "$m" ] && grep -q "^geom_S22 *refused" "$work/status.log" && ! grep -q " to run\| running" "$work/status.log" \
        && [ "$(cat "$work"/runs/*/log.txt | wc -l)" -eq "$logged" ]; then  # no case ran (its log would grow)
    echo "ok:   --status: $(tail -1 "$work/status.log")"
else fail "--status: $f of $m finished; $(grep -v finished "$work/status.log" | head -4)"; fi
grep -q "geom_S22,skipped" "$work/figures/fig05.csv" && echo "ok:   S = 22 mm, which the ci container cannot hold, is listed as skipped" \
    || fail "fig05.csv does not list the skipped gap"
# A fresh machine: without the run directories, figures 5, 7 and 9 are drawn from
# the case records alone (scripts/case_records.py) and come out the same;
# figure 2, which reads series, refuses records.
mkdir -p "$work/fresh" && cp "$work/figures/fig05.csv" "$work/figures/fig07.csv" "$work/figures/fig09.csv" "$work/fresh/"
recs=$(ls "$work/figures/records" 2>/dev/null | wc -l)
/usr/bin/python3 "$src/scripts/figures.py" --preset ci --only 2,5,7,9 --root "$work/no_runs" --beds "$work/runs/beds" \
    --out "$work/figures" --exe "$exe" --build "$build" --draw-only > "$work/fresh.log" 2>&1
if [ "$recs" -ge 25 ] && cmp -s "$work/fresh/fig05.csv" "$work/figures/fig05.csv" && cmp -s "$work/fresh/fig07.csv" "$work/figures/fig07.csv" \
        && cmp -s "$work/fresh/fig09.csv" "$work/figures/fig09.csv"; then
    echo "ok:   figures 5, 7 and 9 drawn again from $recs case records alone, the same CSV"
else
    fail "figures 5, 7 and 9 from $recs records: $(diff "$work/fresh/fig05.csv" "$work/figures/fig05.csv" | head -3) $(diff "$work/fresh/fig07.csv" "$work/figures/fig07.csv" | head -3) $(tail -2 "$work/fresh.log")"
fi
grep -q "figure 2: skipped, cases .* are only records" "$work/fresh.log" && echo "ok:   figure 2 refuses records (it reads series)" \
    || fail "figure 2 drawn from records: $(grep 'figure 2' "$work/fresh.log")"
# Records of version 1 (no retardations) stand in for figure 9's runs, not figure 7's; a record
# kept under the name of a case that is the same run (inertia_mu0.4_m0.60_T0.2 is geom_S11 at the
# ci period) is found; the base case runs such a pair (the other cases' records wait for its F_c).
mkdir -p "$work/v1" "$work/alias"
/usr/bin/python3 - "$work/figures/records" "$work/v1" "$work/alias" <<'PY'
import json, os, shutil, sys
src, v1, alias = sys.argv[1:]
for f in os.listdir(src):
    d = json.load(open(os.path.join(src, f)))
    assert d["version"] == 3 and "retardations" in d and "reversal_peaks" in d and "medium_thresholds" in d, f
    d["version"], d["probe_columns"] = 1, d["probe_columns"][:7]  # version 1: the first seven columns, no retardations
    d["probes"] = [r[:7] for r in d["probes"]]
    for k in ("retardations", "retardation_columns", "reversal_peaks", "reversal_peak_columns", "medium_thresholds"):
        del d[k]
    json.dump(d, open(os.path.join(v1, f), "w"))
    shutil.copy(os.path.join(src, f), os.path.join(alias, "inertia_mu0.4_m0.60_T0.2.json" if f == "geom_S11.json" else f))
PY
status() { /usr/bin/python3 "$src/scripts/figures.py" --preset ci --root "$work/no_runs" --beds "$work/runs/beds" --exe "$exe" \
               --build "$build" --status "$@" 2>&1; }
s7=$(status --only 7 --records "$work/v1") s9=$(status --only 9 --records "$work/v1") sa=$(status --only 7 --records "$work/alias")
if echo "$s7" | grep -q "^inertia_mu0_m2.38_T0.05 *to run" && echo "$s9" | grep -q "^inertia_mu0_m2.38_T0.05 *finished: (from its record)" \
        && echo "$sa" | grep -q "^geom_S11 *finished: (from its record)" && echo "$sa" | grep -q "it runs once, as geom_S11"; then
    echo "ok:   version-1 records serve figure 9, not figure 7; a record under the other name of the same run is found"
else
    fail "records' needs or aliases: $(echo "$s7" | grep m2.38_T0.05) / $(echo "$s9" | grep m2.38_T0.05) / $(echo "$sa" | grep geom_S11)"
fi
# A job that did not run a base case (another job on the set did) takes its F_c from the
# base case's directory under the same --root, or else from its record.
/usr/bin/python3 - "$src/scripts" "$work/runs" "$work/figures/records" <<'PY' || fail "with_base_cases"
import sys, types
sys.path.insert(0, sys.argv[1])
import figures
ctx = types.SimpleNamespace(root=sys.argv[2], records=None)
dirs = figures.with_base_cases(ctx, {})
assert sorted(dirs) == ["geom_S11", "geom_mu0"] and all(r.dir for r in dirs.values()), dirs
ctx = types.SimpleNamespace(root=sys.argv[2] + "/no such root", records=sys.argv[3])
recs = figures.with_base_cases(ctx, {})
assert sorted(recs) == ["geom_S11", "geom_mu0"] and not any(r.dir for r in recs.values()), recs
assert figures.medium_thresholds(dirs) == figures.medium_thresholds(recs)
print(f"ok:   F_c of a base case run by another job: {figures.medium_thresholds(dirs)} from its directory or its record")
PY
# Rewriting a record keeps the old one's probes at other angles when they agree where both have one.
/usr/bin/python3 - "$src/scripts" "$work/figures/records" <<'PY' || fail "write_record's merge of probes"
import copy, sys, tempfile
sys.path.insert(0, sys.argv[1])
import case_records as CR
run = CR.read_record(sys.argv[2], "geom_S11")


def with_probes(rec, rows):  # the record with its probes replaced by these rows (COLUMNS)
    other = copy.copy(rec)
    other._probes = {}
    for row in rows:
        p = CR.RecordProbe(rec.name, dict(zip(CR.COLUMNS, row)), rec.f_c)
        other._probes[CR.key_of(p)] = p
    return other


rows = [CR.probe_row(p, run.f_c) for p in run.probes().values()]
moved = next(r for r in rows if not r[0])
old = with_probes(run, rows + [moved[:3] + [33.0] + moved[4:]])
out = tempfile.mkdtemp()
CR.write_record(out, run, run.f_c, run.retardations(), old)
merged = CR.read_record(out, "geom_S11")
assert 33.0 in merged.probe_angles() and len(merged.probes()) == len(run.probes()) + 1, merged.probe_angles()
assert merged.retardations() == run.retardations()
bad = [list(r) for r in rows + [moved[:3] + [33.0] + moved[4:]]]
next(r for r in bad if not r[0])[5] += 1  # the same run cannot count another N_c
CR.write_record(out, run, run.f_c, run.retardations(), with_probes(run, bad))
assert 33.0 not in CR.read_record(out, "geom_S11").probe_angles()
# and a rerun is compared with its record (case_records.py OLD NEW): the same run, or what differs
assert CR.differences(run, merged) == [] and CR.differences(run, with_probes(run, bad))[0].startswith("probe ")
print(f"ok:   a rewritten record keeps the old probes at other angles ({len(merged.probes())} probes) and drops them "
      "when one disagrees; differences() finds the changed N_c")
PY
# The checks must bite: swap opening and closing in the dynamic case's series.
cp -r "$work/runs" "$work/bad"
/usr/bin/python3 - "$work/bad/inertia_mu0.4_m2.38_T0.05/series.h5" <<'PY'
import h5py, sys
with h5py.File(sys.argv[1], "r+") as h:
    h["opening"][...] = 1.0 - h["opening"][...]
PY
if /usr/bin/python3 "$src/tests/figures/check_figures.py" "$work/bad" "$work/figures" > "$work/bad.log" 2>&1; then
    fail "the checks passed a series with opening and closing swapped"
else
    echo "ok:   swapped opening/closing caught: $(grep -c FAIL "$work/bad.log") failed checks, e.g. $(grep -m1 FAIL "$work/bad.log")"
fi
# and the readings: a wrong after-reversal ratio (figure 8) and a wrong scaled force
cp -r "$work/figures" "$work/badfig"
sed -i 's/^\(8,after_reversal_mass_opening_over_closing_inertia_mu0_m2.38_T0.05,ci,\)[0-9.e+-]*/\12.5/; s/^\(5,F_c_mu0.4_static_start_scaled_to_paper,ci,\)[0-9.e+-]*/\10.5/' \
    "$work/badfig/values.csv"
out=$(/usr/bin/python3 "$src/tests/figures/check_figures.py" "$work/runs" "$work/badfig" 2>&1)
if echo "$out" | grep -q "FAIL: fig08 inertia_mu0_m2.38_T0.05 mass after reversal: 2.5 vs" \
        && echo "$out" | grep -q "FAIL: values.csv F_c_mu0.4_static_start: scaled 0.5 vs"; then
    echo "ok:   a wrong after-reversal ratio and a wrong scaled force are caught"
else fail "the readings' checks passed wrong values: $(echo "$out" | tail -3)"; fi
# and a summary whose T_c/T disagrees with eq. (3.2)
sed -i 's/^Tc_over_T = .*/Tc_over_T = 0.5/' "$work/bad/geom_S11/summary.toml"
/usr/bin/python3 "$src/tests/figures/check_figures.py" "$work/bad" "$work/figures" 2>&1 | grep -q "geom_S11: T_c/T 0.5 vs eq. 3.2" \
    && echo "ok:   a wrong T_c/T is caught" || fail "a wrong T_c/T passed"
echo "$failures failure(s)"
[ "$failures" -eq 0 ]

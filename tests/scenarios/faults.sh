#!/usr/bin/env bash
# Fault injection for tellin-swimmer run directories (issue 18), at the `ci`
# preset. Every fault must end in an error with a non-zero exit or in the
# bit-identical result: "the same" is the state digest (positions,
# velocities, spins, histories, lists, walls, bodies) and the series digest
# (every column) that each summary carries, never the 6-digit dy/L.
# Random moments are drawn from a seed that is printed (FAULT_SEED=... to
# replay). The matrix is docs/verification/faults.md.
# usage: faults.sh /path/to/tellin-swimmer /path/to/sweep.py
set -u
exe=$1
sweep=${2:-}
source "$(cd "$(dirname "$0")" && pwd)/fault_helpers.sh"
enter_workdir tellin_faults
# A background run; waits until $2 exists, sleeps 0.0x-0.9 s (seeded), sends
# signal $3, waits; the exit code is in $rc.
signal_run() {  # signal_run DIR WAIT_FOR SIG [args...]
    local dir=$1 wait_for=$2 sig=$3; shift 3
    "$exe" --preset ci --beds beds --out "$dir" "$@" > "$dir.log" 2>&1 &  # not run(): $! must be the process
    local pid=$!
    for _ in $(seq 400); do [ -e "$wait_for" ] && break; sleep 0.025; done
    local d="0.$((RANDOM % 90 + 5))"
    sleep "$d"
    kill -"$sig" "$pid" 2>/dev/null
    wait "$pid"; rc=$?
    echo "      ($sig after $wait_for + ${d}s: exit $rc)"
}

# --- references -----------------------------------------------------------
run --out ref1 > ref1.log 2>&1 || bad "reference run (1 cycle): $(tail -3 ref1.log)"
run --out ref2 --stroke.cycles 2 > ref2.log 2>&1 || bad "reference run (2 cycles): $(tail -3 ref2.log)"
run --out ref4 --stroke.cycles 4 > ref4.log 2>&1 || bad "reference run (4 cycles): $(tail -3 ref4.log)"
complete ref1 && complete ref2 && ok "references: 1 and 2 cycles complete"
grep -q "reusing prepared bed" ref2.log && ok "bed reused by a case that differs in the number of cycles" \
    || bad "ref2 did not reuse the bed: $(grep bed ref2.log)"

# --- a bed preparation killed at any moment goes on to the same bed ---------
# (ref1 ran on the bed of beds/; a case on a bed prepared in pieces must give its digests;
# SIGTERM during a preparation: below, with the other signals)
mkdir -p pbkill
"$exe" --preset ci --beds pbkill --prepare-only --run.checkpoint_interval 0 > pbkill.log 2>&1 &
pid=$!
for _ in $(seq 400); do grep -q "inserted" pbkill.log 2>/dev/null && break; sleep 0.025; done
d="0.$((RANDOM % 60 + 5))"; sleep "$d"; kill -KILL $pid 2>/dev/null; wait $pid; rc=$?
echo "      (KILL ${d}s into the preparation: exit $rc)"
if [ $rc -eq 137 ]; then
    "$exe" --preset ci --beds pbkill --prepare-only > pbkill.resume.log 2>&1 || bad "  resume after SIGKILL: $(tail -2 pbkill.resume.log)"
    grep -q "goes on from its checkpoint" pbkill.resume.log && ok "SIGKILL during the bed preparation: the rerun went on from its checkpoint" \
        || bad "SIGKILL during the bed preparation: the rerun started again: $(head -2 pbkill.resume.log)"
    "$exe" --preset ci --beds pbkill --out pbkill_run > pbkill_run.log 2>&1 || bad "  run on the bed: $(tail -2 pbkill_run.log)"
    same_as "  a case on the bed prepared in two pieces" pbkill_run ref1
    ls pbkill/*.preparing.h5* > /dev/null 2>&1 && bad "  the preparation's checkpoint (or its .tmp) was left beside the bed"
else echo "(the preparation finished before SIGKILL: exit $rc)"; fi

# --- run identity ---------------------------------------------------------
cp -r ref1 changed
cp changed/summary.toml changed.before
run --out changed --swimmer.mass 1.2e-3 --stroke.period 0.25 > changed.log 2>&1; rc=$?
expect_rc "changed mass and period into a finished run's directory" 2 "swimmer.mass = 0.0006 there, 0.0012 now" changed.log $rc
grep -q "stroke.period = 0.2 there, 0.25 now" changed.log && cmp -s changed.before changed/summary.toml \
    && ok "  both keys named, summary.toml untouched" || bad "  keys or summary: $(cat changed.log)"
printf '[swimmer]\nmass = 1.2e-3\n' > case.toml
run --out changed --config case.toml > changed2.log 2>&1; rc=$?
expect_rc "the README's --config workflow into the same directory" 2 "holds another run" changed2.log $rc
run --out changed --swimmer.mass 1.2e-3 --run.fresh true > fresh.log 2>&1; rc=$?
run --out clean_mass --swimmer.mass 1.2e-3 > clean_mass.log 2>&1
if [ $rc -eq 0 ] && [ -f changed/replaced/1/summary.toml ] && cmp -s changed.before changed/replaced/1/summary.toml; then
    ok "--run.fresh: old outputs in replaced/1, unchanged"; else bad "--run.fresh: rc $rc, $(ls changed changed/replaced/1 2>&1)"; fi
same_as "--run.fresh result equals a clean directory's" changed clean_mass
grep -q "^mass = 0.0012" changed/summary.toml && ok "  the summary reports the new mass" || bad "  summary mass: $(key mass changed/summary.toml)"
grep -q "reusing prepared bed" clean_mass.log && ok "  a new mass (role run_result in run_config::info) reuses the prepared bed" \
    || bad "  clean_mass did not reuse the bed: $(grep bed clean_mass.log)"
/usr/bin/python3 - changed > params.log 2>&1 <<'EOF2'
import sys, h5py
for name in ("series.h5", "final.h5", "start.h5", "run.h5"):
    with h5py.File(f"{sys.argv[1]}/{name}", "r") as f:
        g = f["parameters"]
        assert g["swimmer.mass"][()] == 1.2e-3 and g["swimmer.mass"].attrs["units"] == b"kg", name
        assert g["stroke.period"][()] == 0.2 and g.attrs["preset"] == b"ci", name
        if name != "run.h5":  # the checkpoint's run record holds the variant and the identity
            assert g.attrs["variant"] == b"base" and f.attrs["run_identity"].startswith(b"xxh3-64:"), name
print("ok")
EOF2
[ "$(tail -1 params.log)" = ok ] && ok "  series.h5, start.h5, final.h5 and run.h5 record every parameter (/parameters/swimmer.mass = 0.0012 kg)" \
    || bad "  /parameters: $(tail -3 params.log)"
run --out ref1 --run.resume false > resume_false.log 2>&1; rc=$?
expect_rc "--run.resume false (removed: it appended a second run)" 2 "run.resume" resume_false.log $rc
start=$(date +%s.%N)
run --out ref1 > finished.log 2>&1; rc=$?
if [ $rc -eq 0 ] && grep -q "is finished" finished.log; then ok "a finished run is reported finished ($(awk "BEGIN{printf \"%.2f\", $(date +%s.%N) - $start}") s)"
else bad "finished run: rc $rc $(tail -2 finished.log)"; fi
same_as "  and its summary still describes it" ref1 ref1
cp -r ref1 extended
run --out extended --stroke.cycles 2 > extended.log 2>&1; rc=$?
[ $rc -eq 0 ] && grep -q "resuming" extended.log && ok "extending a finished run by a cycle resumes it" || bad "extend: rc $rc $(tail -2 extended.log)"
same_as "  extended run equals a 2-cycle run" extended ref2
cp -r ref1 tailed
run --out tailed --stroke.tail 0.25 > tailed.log 2>&1 && grep -q resuming tailed.log || bad "a tail after a finished run: $(tail -2 tailed.log)"
run --out tail_direct --stroke.tail 0.25 > tail_direct.log 2>&1
same_as "a finished run given a tail of 0.25 T equals a run with that tail from the start" tailed tail_direct
run --out extended --stroke.cycles 1 > fewer.log 2>&1; rc=$?
expect_rc "asking a 2-cycle run for 1 cycle" 2 "asks for fewer" fewer.log $rc
cp -r ref1 snaps
run --out snaps --output.snapshot_angles 50 > snaps.log 2>&1; rc=$?
if [ $rc -eq 0 ] && grep -q "rerunning from the prepared bed" snaps.log && ls snaps/snap_c0_*50deg.h5 >/dev/null 2>&1; then
    ok "a finished run lacking requested snapshots is rerun, saying so"; else bad "snapshot manifest: rc $rc $(tail -3 snaps.log)"; fi
same_as "  and the rerun is the same run" snaps ref1
# contact probes (scallop/probes.hpp): output only, byte-identical files however the run was interrupted
run --out probe_ref --stroke.cycles 2 --analysis.probe_angles 20,50,80 > probe_ref.log 2>&1 || bad "probe reference: $(tail -2 probe_ref.log)"
n_probes=$(ls probe_ref/probes/*.h5 2>/dev/null | wc -l)
# static + per cycle: closing 20, 50 in both strokes, opening 80 = 4 per cycle
[ "$n_probes" -eq 9 ] && grep -q "^probes = 9$" probe_ref/summary.toml && ok "probes at 20,50,80 deg over 2 cycles: 9 files (static + 4 per cycle)" \
    || bad "probe count: $n_probes files, summary $(key probes probe_ref/summary.toml)"
same_as "  probes do not change the run" probe_ref ref2
cp -r ref2 probed
run --out probed --stroke.cycles 2 --analysis.probe_angles 20,50,80 > probed.log 2>&1; rc=$?
[ $rc -eq 0 ] && grep -q "contact probes at \[20,50,80\] deg are requested" probed.log && ok "a finished run lacking requested probes is rerun, saying so" \
    || bad "probe manifest: rc $rc $(tail -3 probed.log)"
same_probes() {  # same_probes NAME DIR
    local diffs=0 f
    for f in probe_ref/probes/*.h5; do cmp -s "$f" "$2/probes/$(basename "$f")" || diffs=$((diffs + 1)); done
    [ "$(ls "$2"/probes/*.h5 | wc -l)" -eq "$n_probes" ] && [ $diffs -eq 0 ] && ok "$1: all $n_probes probe files byte-identical" \
        || bad "$1: $diffs probe files differ, $(ls "$2"/probes | wc -l) files"
}
same_probes "  the rerun's probes" probed
rm -rf pterm; signal_run pterm pterm/run.h5 TERM --run.checkpoint_interval 1000 --stroke.cycles 2 --analysis.probe_angles 20,50,80
run --out pterm --stroke.cycles 2 --analysis.probe_angles 20,50,80 > pterm.resume.log 2>&1 || bad "resume with probes: $(tail -2 pterm.resume.log)"
same_as "  SIGTERM with probes, resumed" pterm probe_ref
same_probes "  SIGTERM with probes, resumed" pterm
run --out bad_probe --analysis.probe_angles 85 > bad_probe.log 2>&1; rc=$?
expect_rc "a probe angle outside the stroke" 2 "analysis.probe_angles: 85 deg is outside the stroke \[theta_c, theta_o\] = \[20, 80\] deg" bad_probe.log $rc

# --- prepared beds: the key covers every parameter that shapes them ----------
base_bed=$(run --print-identity | grep '^bed = ')
for kv in "contact.poisson_ratio 0.3" "run.dt 3e-5" "run.ke_threshold 2e-5" "contact.youngs_modulus 2e6" \
          "contact.dissipation 1e-5" "particles.density 1100" "particles.seed 2" "contact.mu 0.3" \
          "contact.wall_mu 0.2" "swimmer.gap 0.01" "stroke.theta_c 25" "variant rods"; do
    b=$(run --print-identity --${kv% *} "${kv#* }" | grep '^bed = ')
    [ -n "$b" ] && [ "$b" != "$base_bed" ] && ok "bed key: --$kv gives another bed" || bad "bed key: --$kv reuses $b"
done
for kv in "swimmer.mass 1e-3" "stroke.period 0.3" "stroke.theta_o 70" "stroke.cycles 4" "output.snapshot_angles 30"; do
    b=$(run --print-identity --${kv% *} "${kv#* }" | grep '^bed = ')
    [ -n "$b" ] && [ "$b" = "$base_bed" ] && ok "bed key: --$kv shares the bed" || bad "bed key: --$kv: '$b' vs '$base_bed'"
done
# a corrupted bed is refused, never used
cp -r beds beds_flip
bedfile=$(ls beds_flip/*.h5 | head -1)
/usr/bin/python3 - "$bedfile" <<'EOF'
import h5py, sys
with h5py.File(sys.argv[1], "r+") as f:
    v = f["particles/position"][...]
    v[7, 2] += 1e-9
    f["particles/position"][...] = v
EOF
"$exe" --preset ci --beds beds_flip --out flipbed > flipbed.log 2>&1; rc=$?
expect_rc "a prepared bed with one changed coordinate" 3 "corrupt" flipbed.log $rc
# parallel cases on one new bed: one prepares, the other waits, both agree
("$exe" --preset ci --out par_a --beds beds_par > par_a.log 2>&1 &) ; ("$exe" --preset ci --out par_b --beds beds_par > par_b.log 2>&1 &)
sleep 0.5; while pgrep -f "beds beds_par" >/dev/null; do sleep 0.2; done
n_prep=$(grep -l "prepared bed written" par_a.log par_b.log | wc -l)
[ "$n_prep" -eq 1 ] && grep -q "waiting for bed" par_a.log par_b.log && ok "two cases on one new bed: prepared once, the other waited" \
    || bad "parallel beds: prepared $n_prep times; $(grep -h "bed" par_a.log par_b.log)"
same_as "  first of the two" par_a ref1
same_as "  second of the two" par_b ref1

# --- signals --------------------------------------------------------------
for trial in 1 2 3; do
    rm -rf term$trial
    signal_run term$trial term$trial/run.h5 TERM --run.checkpoint_interval 1000 --stroke.cycles 4
    if [ $rc -eq 143 ]; then
        grep -q "checkpoint written" term$trial.log && ok "SIGTERM trial $trial: checkpoint written, exit 143" || bad "SIGTERM trial $trial: $(tail -2 term$trial.log)"
    else bad "SIGTERM trial $trial: exit $rc (the run should still have been going) $(tail -2 term$trial.log)"; fi
    run --out term$trial --stroke.cycles 4 > term$trial.resume.log 2>&1 || bad "resume after SIGTERM $trial: $(tail -2 term$trial.resume.log)"
    same_as "  SIGTERM trial $trial resumed" term$trial ref4
    [ "$(key coordination term$trial/summary.toml) $(key phi0 term$trial/summary.toml)" = \
      "$(key coordination ref4/summary.toml) $(key phi0 ref4/summary.toml)" ] \
        && ok "  phi0 and Z of the resumed run are the prepared bed's: $(key coordination ref4/summary.toml)" \
        || bad "  resumed run reports $(key coordination term$trial/summary.toml), the bed $(key coordination ref4/summary.toml)"
done
rm -rf int1; signal_run int1 int1/run.h5 INT --run.checkpoint_interval 1000 --stroke.cycles 4
[ $rc -eq 130 ] && ok "SIGINT (Ctrl-C): checkpoint, exit 130" || bad "SIGINT: exit $rc"
run --out int1 --stroke.cycles 4 > int1.resume.log 2>&1; same_as "  SIGINT resumed" int1 ref4
for trial in 1 2; do  # during the bed preparation: its checkpoint kept, no bed; the rerun goes on from it
    rm -rf prep$trial beds_prep$trial; mkdir -p beds_prep$trial
    "$exe" --preset ci --beds beds_prep$trial --out prep$trial > prep$trial.log 2>&1 &
    pid=$!
    for _ in $(seq 200); do grep -q "inserted" prep$trial.log 2>/dev/null && break; sleep 0.02; done
    sleep "0.$((RANDOM % 50 + 5))"; kill -TERM $pid; wait $pid; rc=$?
    beds=$(ls beds_prep$trial/*.h5 2>/dev/null | grep -vc '\.preparing\.h5$')
    if [ $rc -eq 143 ] && [ "$beds" -eq 0 ] && grep -q "its checkpoint .*\.preparing\.h5 was written" prep$trial.log; then
        ok "SIGTERM during bed preparation $trial: exit 143, no bed kept, the preparation checkpointed: $(grep -o '([a-z ]*, t = [0-9.]* s)' prep$trial.log)"
    else bad "SIGTERM during preparation $trial: exit $rc $(tail -2 prep$trial.log)"; fi
    "$exe" --preset ci --beds beds_prep$trial --out prep$trial > prep$trial.resume.log 2>&1
    grep -q "goes on from its checkpoint" prep$trial.resume.log && ok "  the rerun went on from the preparation's checkpoint" \
        || bad "  the rerun did not go on from the checkpoint: $(grep -m2 'bed' prep$trial.resume.log)"
    same_as "  rerun after the interrupted preparation $trial" prep$trial ref1
    ls beds_prep$trial/*.preparing.h5* > /dev/null 2>&1 && bad "  the preparation's checkpoint was left beside the bed"
done
for trial in 1 2 3; do  # SIGKILL at a random moment
    rm -rf kill$trial
    signal_run kill$trial kill$trial/run.h5 KILL --run.checkpoint_interval 0 --stroke.cycles 4
    [ $rc -eq 137 ] || bad "SIGKILL trial $trial: exit $rc (the run should still have been going)"
    run --out kill$trial --stroke.cycles 4 > kill$trial.resume.log 2>&1 || bad "resume after SIGKILL $trial: $(tail -2 kill$trial.resume.log)"
    same_as "  SIGKILL trial $trial resumed" kill$trial ref4
done
# SIGKILL while a checkpoint or series file is being written: a watcher polls
# for the temporary file and kills the moment it appears (the n-th time).
for target in run.h5.tmp series.h5.tmp run.h5.tmp; do
    n=$((RANDOM % 20 + 2)); rm -rf midw
    /usr/bin/python3 - "$exe" midw "$target" "$n" > midw.log 2>&1 <<'EOF'
import os, signal, subprocess, sys, time
exe, out, target, n = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
p = subprocess.Popen([exe, "--preset", "ci", "--beds", "beds", "--out", out, "--stroke.cycles", "4",
                      "--run.checkpoint_interval", "0"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
seen, was = 0, False
while p.poll() is None:
    now = os.path.exists(os.path.join(out, target))
    if now and not was:
        seen += 1
        if seen == n:
            p.send_signal(signal.SIGKILL)
            print(f"killed while {target} existed, its appearance {n}")
            break
    was = now
    time.sleep(0.0002)
p.wait()
print("left:", sorted(f for f in os.listdir(out) if f.endswith(".tmp")))
EOF
    if grep -q "killed while" midw.log; then
        ok "SIGKILL during a write: $(head -1 midw.log); $(tail -1 midw.log)"
        run --out midw --stroke.cycles 4 > midw.resume.log 2>&1 || bad "resume after a kill during a write: $(tail -2 midw.resume.log)"
        same_as "  resumed after the kill during the write" midw ref4
    else echo "      (the watcher never saw $target a ${n}th time: $(cat midw.log))"; fi
done
# two processes on one directory
"$exe" --preset ci --beds beds --out busy --stroke.cycles 2 > busy.log 2>&1 &
pid=$!
for _ in $(seq 400); do [ -e busy/run.h5 ] && break; sleep 0.025; done
run --out busy --stroke.cycles 2 > busy2.log 2>&1; rc=$?
expect_rc "a second process on a busy run directory" 3 "in use by another process" busy2.log $rc
wait $pid; same_as "  the first process was not disturbed" busy ref2

# --- damaged files --------------------------------------------------------
rm -rf tcut; signal_run tcut tcut/run.h5 TERM --run.checkpoint_interval 1000 --stroke.cycles 4
if [ -f tcut/run.h5 ] && ! complete tcut; then
    cp tcut/run.h5 tcut.keep
    truncate -s $(( $(stat -c %s tcut/run.h5) / 2 )) tcut/run.h5; cp tcut/run.h5 tcut.half
    run --out tcut --stroke.cycles 4 > tcut.log 2>&1; rc=$?
    expect_rc "a checkpoint cut in half" 3 "cannot be read\|truncated" tcut.log $rc
    cmp -s tcut.half tcut/run.h5 && ok "  the damaged checkpoint is left as it was" || bad "  the damaged checkpoint was modified"
    cp tcut.keep tcut/run.h5
    /usr/bin/python3 - tcut/run.h5 <<'EOF'
import h5py, sys
with h5py.File(sys.argv[1], "r+") as f:
    v = f["particles/velocity"][...]; v[3, 0] = v[3, 0] * (1 + 1e-12); f["particles/velocity"][...] = v
    t = f["time"][()]; f["time"][()] = t + 1e-9
EOF
    run --out tcut --stroke.cycles 4 > tflip.log 2>&1; rc=$?
    expect_rc "two changed numbers in a checkpoint" 3 "corrupt" tflip.log $rc
    cp tcut.keep tcut/run.h5
    rm tcut/series.h5
    run --out tcut --stroke.cycles 4 > tseries.log 2>&1; rc=$?
    [ $rc -eq 0 ] && grep -q "series.h5 did not match the checkpoint (it is missing)" tseries.log \
        && ok "series.h5 deleted before a resume: said so, rewritten from the checkpoint" || bad "missing series: rc $rc $(tail -2 tseries.log)"
    same_as "  and the result is the uninterrupted one" tcut ref4
else bad "could not interrupt tcut (rc $rc)"; fi
mkdir -p foreign; echo "my notes" > foreign/notes.txt; cp foreign/notes.txt notes.keep
run --out foreign > foreign.log 2>&1; rc=$?
expect_rc "an --out folder holding files that are not a run" 3 "holds files that are not a run.*notes.txt" foreign.log $rc
cmp -s notes.keep foreign/notes.txt && ok "  and they are left as they were" || bad "  foreign files were touched"
mkdir -p mal; echo 'status = "running' > mal/run.toml
run --out mal > mal.log 2>&1; rc=$?
expect_rc "a malformed run.toml" 3 "mal/run.toml' is malformed.*line 1" mal.log $rc

# --- full disk and read-only folders (tmpfs mounts need root) ---------------
if mkdir -p small && mount -t tmpfs -o size=320k tmpfs small 2>/dev/null; then
    mounts+=("$work/small")
    for size in 320k 700k 1200k $((RANDOM % 450 + 1400))k; do
        rm -rf small/*; mount -o remount,size=$size small
        run --out small/run > full_$size.log 2>&1; rc=$?
        if [ $rc -eq 3 ] && grep -q "I/O error" full_$size.log && ! complete small/run; then
            ok "full disk ($size): I/O error, exit 3, no complete summary: $(grep -m1 'I/O error' full_$size.log | cut -c1-120)"
        elif [ $rc -eq 0 ] && complete small/run; then ok "full disk ($size): it fitted"
        else bad "full disk ($size): exit $rc $(tail -2 full_$size.log)"; fi
        [ -f small/run/summary.toml ] && ! complete small/run && bad "  a partial summary.toml was left"
        mount -o remount,size=8m small
        run --out small/run > full_$size.resume.log 2>&1 || bad "  rerun with space: $(tail -2 full_$size.resume.log)"
        same_as "  rerun with space ($size)" small/run ref1
    done
else echo "(skipped the full-disk cases: cannot mount a tmpfs here)"; fi
if mkdir -p robeds && mount -t tmpfs -o ro,size=1m tmpfs robeds 2>/dev/null; then
    mounts+=("$work/robeds")
    start=$(date +%s.%N)
    "$exe" --preset ci --beds robeds --out ro > ro.log 2>&1; rc=$?
    expect_rc "a read-only --beds folder" 3 "not writable" ro.log $rc
    grep -q "inserted" ro.log && bad "  the bed was prepared before the check" || ok "  refused before any preparation ($(awk "BEGIN{printf \"%.2f\", $(date +%s.%N) - $start}") s)"
else echo "(skipped the read-only folder case: cannot mount a tmpfs here)"; fi

# --- the sweep decides "done" from the run, not from a file -----------------
if [ -n "$sweep" ]; then
    /usr/bin/python3 "$sweep" --preset ci --exe "$exe" --root sw --beds beds --only '^geom_S11$' > sw1.log 2>&1 || bad "sweep: $(tail -3 sw1.log)"
    /usr/bin/python3 "$sweep" --preset ci --exe "$exe" --root sw --beds beds --only '^geom_S11$' -- --contact.mu 0.1 > sw2.log 2>&1; rc=$?
    if [ $rc -ne 0 ] && grep -q "exit 2" sw2.log && grep -q "contact.mu = 0.4 there, 0.1 now" sw/geom_S11/log.txt; then
        ok "sweep with another --contact.mu over finished cases: refused, not reported done"
    else bad "sweep with another mu: rc $rc $(tail -3 sw2.log)"; fi
    /usr/bin/python3 "$sweep" --preset ci --exe "$exe" --root sw --beds beds --only '^geom_S11$' > sw3.log 2>&1 \
        && grep -q "done, dy/L" sw3.log && ok "sweep rerun: the finished case reported done by the run" || bad "sweep rerun: $(tail -3 sw3.log)"
    # two jobs on one root share its cases: one that another process holds is not started twice
    lines=$(wc -l < sw/geom_S11/log.txt)
    flock -n sw/.geom_S11.lock sleep 30 & holder=$!
    sleep 0.5
    /usr/bin/python3 "$sweep" --preset ci --exe "$exe" --root sw --beds beds --only '^geom_S11$' > sw4.log 2>&1; rc=$?
    pkill -P $holder 2>/dev/null; kill $holder 2>/dev/null; wait $holder 2>/dev/null  # flock and its sleep, which holds the lock too
    held() { /usr/bin/python3 -c "import sys; sys.path.insert(0, '$(dirname "$sweep")'); import sweep; print(sweep.held_elsewhere('sw/geom_S11'))"; }
    flock -n sw/.geom_S11.lock sleep 2 & holder=$!
    sleep 0.5
    during=$(held)
    wait $holder
    [ "$during" = True ] && [ "$(held)" = False ] && ok "held_elsewhere (the figure jobs' ETA): True while another process holds the case, False after" \
        || bad "held_elsewhere: $during while held, $(held) after"
    if [ $rc -ne 0 ] && grep -q "run by another process: \['geom_S11'\]" sw4.log && [ "$(wc -l < sw/geom_S11/log.txt)" -eq "$lines" ]; then
        ok "a second sweep on the same root: the case another process holds skipped, not started"
    else bad "a second sweep on a held case: rc $rc $(tail -2 sw4.log)"; fi
fi

echo "$tried faults tried, $failures failure(s) (FAULT_SEED=$seed)"
[ "$failures" -eq 0 ]

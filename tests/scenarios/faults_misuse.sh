#!/usr/bin/env bash
# Faults a hostile user finds beyond faults.sh, at the `ci` preset: outputs a
# finished run claims, damaged beds, output paths that are not files, broken
# states, integers that wrap, closed and broken standard streams, SIGHUP, a
# kill at every rename, a move aside stopped part-way, read-only beds, the
# recorded configuration, the sweep's lock and table, empty values, long
# paths and the file-size limit. Each check fails on a build without the
# handling it tests; docs/verification/faults.md lists what each does now.
# Random moments are drawn from a seed that is printed (FAULT_SEED=... to replay).
# usage: faults_misuse.sh /path/to/tellin-swimmer /path/to/tellin-bench /path/to/sweep.py
set -u
exe=$(realpath "$1")
bench=$(realpath "$2")
sweep=$(realpath "$3")
source "$(cd "$(dirname "$0")" && pwd)/fault_helpers.sh"
enter_workdir tellin_misuse
rows() { /usr/bin/python3 -c "import h5py, sys; print(len(h5py.File(sys.argv[1], 'r')['t']))" "$1" 2>/dev/null || echo none; }
no_tmp() { ! find "$1" -name '*.tmp' | grep -q .; }

run --out ref > ref.log 2>&1 || bad "reference run: $(tail -3 ref.log)"
ref_rows=$(rows ref/series.h5)

# --- outputs a finished run claims -------------------------------------------
cp -r ref lost_series && rm lost_series/series.h5
run --out lost_series > lost_series.log 2>&1; rc=$?
[ $rc -eq 0 ] && [ "$(rows lost_series/series.h5)" = "$ref_rows" ] && grep -q "rewritten from the checkpoint" lost_series.log \
    && ok "series.h5 removed from a finished run: really rewritten ($ref_rows rows)" \
    || bad "series.h5 removed: rc $rc, $(rows lost_series/series.h5) rows after the rerun"
same_as "  and the run is the same" lost_series ref
run --out lost_series > lost_series2.log 2>&1
grep -q "match the checkpoint" lost_series2.log && bad "  the next rerun rewrites it again" || ok "  the next rerun finds it whole"
for f in start.h5 final.h5; do
    cp -r ref lost_$f && rm lost_$f/$f
    run --out lost_$f > lost_$f.log 2>&1; rc=$?
    expect_rc "$f removed from a finished run" 3 "lost_$f/$f' is not the output this run wrote (it is missing)" lost_$f.log $rc
done
cp -r ref flipped_start
size=$(stat -c %s flipped_start/start.h5)
printf '\x5a' | dd of=flipped_start/start.h5 bs=1 seek=$((RANDOM % (size - 100))) conv=notrunc 2>/dev/null
run --out flipped_start > flipped_start.log 2>&1; rc=$?
expect_rc "one byte of start.h5 changed" 3 "flipped_start/start.h5' is not the output this run wrote" flipped_start.log $rc

# --- a kill at every rename: the rerun rebuilds what the checkpoint holds ----
renames=$(strace -f -qq -e trace=rename -o /dev/stdout "$exe" --preset ci --beds beds --out count_renames 2>/dev/null | grep -c 'rename(')
[ "$renames" -ge 10 ] && ok "a run renames $renames files into place" || bad "renames counted: $renames"
# every rename of the stroke's end (the last checkpoint, final.h5, series, run.toml,
# summary: the last 6) and two of the others, seeded
picked="$((RANDOM % (renames - 6) + 1)) $((RANDOM % (renames - 6) + 1)) $(seq $((renames - 5)) "$renames" | tr '\n' ' ')"
picked=$(tr ' ' '\n' <<< "$picked" | sort -nu | tr '\n' ' ')
kill_ok=0
kill_tried=0
for n in $picked; do
    kill_tried=$((kill_tried + 1))
    rm -rf kill$n
    { strace -f -qq -o /dev/null -e trace=rename -e inject=rename:signal=SIGKILL:when=$n \
        "$exe" --preset ci --beds beds --out kill$n > kill$n.log 2>&1; } 2> /dev/null
    run --out kill$n > kill$n.resume.log 2>&1; rc=$?
    if [ $rc -eq 0 ] && [ "$(digests kill$n)" = "$(digests ref)" ] && [ "$(rows kill$n/series.h5)" = "$ref_rows" ] \
        && [ -f kill$n/final.h5 ] && [ -f kill$n/start.h5 ] && no_tmp kill$n; then kill_ok=$((kill_ok + 1))
    else bad "SIGKILL at rename $n: rc $rc, $(digests kill$n), $(rows kill$n/series.h5) rows, $(ls kill$n | tr '\n' ' ')"; fi
done
[ $kill_ok -eq $kill_tried ] && ok "SIGKILL at renames $picked(of $renames): every rerun bit-identical, series, start and final whole, no temporary file left"
# a move aside (--run.fresh) killed part-way: the next run finishes it
cp -r ref fresh_kill
{ strace -f -qq -o /dev/null -e trace=rename -e inject=rename:signal=SIGKILL:when=3 \
    "$exe" --preset ci --beds beds --out fresh_kill --run.fresh true > fresh_kill.log 2>&1; } 2> /dev/null
run --out fresh_kill > fresh_kill.resume.log 2>&1; rc=$?
if [ $rc -eq 0 ] && grep -q "stopped part-way; it is finished" fresh_kill.resume.log \
    && [ "$(ls fresh_kill/replaced/1 | grep -c -E '^(run.h5|series.h5|start.h5|summary.toml|final.h5)$')" -eq 5 ]; then
    ok "--run.fresh killed after 3 renames: the next run finished the move (replaced/1 whole) and ran the case"
else bad "--run.fresh killed part-way: rc $rc, replaced/1: $(ls fresh_kill/replaced/1 2>&1 | tr '\n' ' ')"; fi
same_as "  the case after the finished move" fresh_kill ref

# --- damaged prepared beds ------------------------------------------------------
for trial in 1 2 3; do
    rm -rf beds_flip$trial && cp -r beds beds_flip$trial
    bed=$(ls beds_flip$trial/*.h5)
    size=$(stat -c %s "$bed")
    off=$((size - 1 - RANDOM % 500))
    printf '\xa5' | dd of="$bed" bs=1 seek=$off conv=notrunc 2>/dev/null
    "$exe" --preset ci --beds beds_flip$trial --out flip$trial > flip$trial.log 2>&1; rc=$?
    expect_rc "a byte of the prepared bed changed, $((size - off)) bytes from its end" 3 "corrupt\|damaged" flip$trial.log $rc
done
# a bed written before byte trailers (the same file without its last 60 bytes)
rm -rf beds_old && cp -r beds beds_old
bed=$(ls beds_old/*.h5)
truncate -s -60 "$bed"
"$exe" --preset ci --beds beds_old --out old_bed > old_bed.log 2>&1
grep -q "verified by its checksum and rewritten" old_bed.log && [ "$(tail -c 60 "$bed" | head -c 13)" = "$(printf "\ntellin-bytes")" ] \
    && ok "a bed without a byte trailer: verified by its checksum, rewritten with one" || bad "old bed: $(grep -i bed old_bed.log)"
same_as "  the case on it" old_bed ref

# --- output paths that are not files ---------------------------------------------
mkfifo a_fifo && mkdir a_dir
"$bench" --n 27 --steps 5 --settle 0 --checkpoint a_fifo > bench_fifo.log 2>&1; rc=$?
[ -p a_fifo ] && expect_rc "tellin-bench --checkpoint a fifo" 3 "exists and is not a regular file (a fifo)" bench_fifo.log $rc \
    || bad "the fifo was replaced"
"$bench" --n 27 --steps 5 --settle 0 --write-data a_dir > bench_dir.log 2>&1; rc=$?
[ -d a_dir ] && expect_rc "tellin-bench --write-data a directory" 3 "exists and is not a regular file (a directory)" bench_dir.log $rc \
    || bad "the directory was replaced"

# --- a broken state is not a result -------------------------------------------------
"$exe" --preset ci --beds beds_soft --out soft --contact.youngs_modulus 100 > soft.log 2>&1; rc=$?
expect_rc "E = 100 Pa: the bed falls through the floor" 4 "left the domain, more than run.max_lost_fraction = 0.01" soft.log $rc
ls beds_soft/*.h5 2>/dev/null | grep -v preparing | grep -q . && bad "  a bed was written"
run --out overlap --run.max_overlap 0.05 > overlap.log 2>&1; rc=$?
expect_rc "overlaps past run.max_overlap = 0.05 during the stroke" 4 "overlap is .* of the smaller radius, more than run.max_overlap = 0.05" overlap.log $rc
grep -q '^complete = false$' overlap/summary.toml && grep -q '^stopped = ' overlap/summary.toml \
    && ok "  its summary says complete = false and why" || bad "  summary: $(cat overlap/summary.toml 2>&1 | head -3)"
grep -q '^largest_overlap = ' ref/summary.toml && ok "a finished run reports its $(key largest_overlap ref/summary.toml)" \
    || bad "no largest_overlap in the summary"

# --- integers are range-checked before they are narrowed ----------------------------------
for v in 4294967298 -4294967295 2147483648; do
    run --out wrap --stroke.cycles $v > wrap.log 2>&1; rc=$?
    expect_rc "--stroke.cycles $v" 2 "stroke.cycles = $v is out of range" wrap.log $rc
done
printf '[stroke]\ncycles = 4294967298\n' > wrap.toml
run --out wrap --config wrap.toml > wrap.log 2>&1; rc=$?
expect_rc "stroke.cycles = 4294967298 in TOML" 2 "stroke.cycles = 4294967298 is out of range" wrap.log $rc
run --out wrap --output.snapshot_cycles 4294967297 > wrap.log 2>&1; rc=$?
expect_rc "--output.snapshot_cycles 4294967297" 2 "output.snapshot_cycles = 4294967297 is out of range" wrap.log $rc
run --out wrap --run.domains 4294967298x1x1 > wrap.log 2>&1; rc=$?
expect_rc "--run.domains 4294967298x1x1" 2 "domain grid '4294967298x1x1'" wrap.log $rc
"$bench" --n 27 --steps 1 --settle 0 --threads 4294967298 > wrap.log 2>&1; rc=$?
expect_rc "tellin-bench --threads 4294967298" 2 "threads = 4294967298 is out of range" wrap.log $rc

# --- empty values are not the default ------------------------------------------------------
run --out empty --variant '' > empty.log 2>&1; rc=$?
expect_rc "--variant ''" 2 "an empty value for variant" empty.log $rc
"$exe" --preset ci --beds '' --out empty > empty.log 2>&1; rc=$?
expect_rc "--beds ''" 2 "an empty value for beds" empty.log $rc

# --- standard streams and hang-ups ---------------------------------------------------------
# long enough for a progress line on stderr (one every 5 s): a closed descriptor 2
# must neither stop the run nor become the next file opened (the run's lock took it)
OMP_NUM_THREADS=1 run --out closed_err --stroke.cycles 14 2>&- > closed_err.log; rc=$?
[ $rc -eq 0 ] && complete closed_err && ! grep -rlq "steps/s" closed_err \
    && ok "stderr closed (2>&-) during a run that prints progress: it completes, no file holds the progress lines" \
    || bad "stderr closed: exit $rc, progress lines in: $(grep -rl "steps/s" closed_err | tr '\n' ' ')"
run --out closed_both --config missing.toml >&- 2>&-; rc=$?
[ $rc -eq 2 ] && ok "stdout and stderr closed, an error to report: exit 2 (the message dropped, not a crash)" \
    || bad "both closed, an error: exit $rc"
run --out piped 2>&1 | head -1 > /dev/null; rc=${PIPESTATUS[0]}
[ $rc -eq 0 ] && complete piped && grep -q "^output_lost = 'stdout: Broken pipe" piped/run.toml \
    && ok "piped into head -1: the run completes, the lost stream noted in run.toml" || bad "| head -1: exit $rc, $(grep output_lost piped/run.toml)"
same_as "  the piped run" piped ref
# single-threaded and 5 cycles: still running when the signal comes, on a loaded machine too
OMP_NUM_THREADS=1 "$exe" --preset ci --beds beds --out hup --stroke.cycles 5 --run.checkpoint_interval 1000 > hup.log 2>&1 &
pid=$!
for _ in $(seq 400); do [ -e hup/run.h5 ] && break; sleep 0.025; done
sleep "0.$((RANDOM % 50 + 5))"; kill -HUP $pid; wait $pid; rc=$?
if [ $rc -eq 129 ] && grep -q "SIGHUP: checkpoint written" hup.log; then
    ok "SIGHUP: checkpoint written, exit 129"
    run --out ref5 --stroke.cycles 5 > ref5.log 2>&1
    run --out hup --stroke.cycles 5 > hup.resume.log 2>&1
    same_as "  resumed after SIGHUP" hup ref5
else bad "SIGHUP: exit $rc $(tail -2 hup.log)"; fi

# --- what a rerun reads: the recorded configuration, read-only beds ------------------------
run --out fresh_cfg --run.fresh true > fresh_cfg.log 2>&1
[ -f fresh_cfg/config.toml ] && ! grep -q "^fresh = " fresh_cfg/config.toml && ok "config.toml records no run.fresh" \
    || bad "config.toml records run.fresh (or is missing)"
for i in 1 2; do "$exe" --config fresh_cfg/config.toml > fresh_cfg.rerun$i.log 2>&1; done
grep -q "is finished" fresh_cfg.rerun2.log && [ ! -e fresh_cfg/replaced ] \
    && ok "rerunning config.toml twice: the run is reported finished, nothing moved aside" \
    || bad "rerun of config.toml: $(tail -1 fresh_cfg.rerun2.log), $(ls fresh_cfg)"
if mkdir -p robeds && mount -t tmpfs -o size=4m tmpfs robeds 2>/dev/null; then
    mounts+=("$work/robeds")
    cp beds/*.h5 beds/*.toml robeds/ && mount -o remount,ro robeds
    "$exe" --preset ci --beds robeds --out ro_run > ro_run.log 2>&1; rc=$?
    [ $rc -eq 0 ] && grep -q "read-only folder" ro_run.log && ok "a read-only --beds holding the bed: used" || bad "read-only beds: rc $rc $(tail -2 ro_run.log)"
    same_as "  the case on it" ro_run ref
else echo "(skipped the read-only beds case: cannot mount a tmpfs here)"; fi

# --- the sweep: its case holds the lock, its table keeps every case ---------------------------
/usr/bin/python3 "$sweep" --preset ci --exe "$exe" --root sw --beds beds --only '^geom_S11$' -- --stroke.cycles 3 > sw1.log 2>&1 &
spid=$!
for _ in $(seq 400); do [ -e sw/geom_S11/run.h5 ] && break; sleep 0.025; done
kill -KILL $spid; wait $spid 2>/dev/null
/usr/bin/python3 "$sweep" --preset ci --exe "$exe" --root sw --beds beds --only '^geom_S11$' -- --stroke.cycles 3 > sw2.log 2>&1; rc=$?
grep -q "being run by another process; skipped here" sw2.log && ! grep -q "failed: \['geom_S11'\]" sw2.log \
    && ok "a sweep killed while its case runs: the case keeps the lock, the next sweep reports it busy" \
    || bad "sweep after a killed sweep: rc $rc $(tail -2 sw2.log)"
while pgrep -f "out sw/geom_S11" > /dev/null; do sleep 0.1; done
/usr/bin/python3 "$sweep" --preset ci --exe "$exe" --root sw --beds beds --only '^geom_S11$' -- --stroke.cycles 3 > sw3.log 2>&1
/usr/bin/python3 "$sweep" --preset ci --exe "$exe" --root sw --beds beds --only '^geom_S0$' -- --stroke.cycles 3 > sw4.log 2>&1
grep -q '^geom_S11,' sw/summary.csv && grep -q '^geom_S0,' sw/summary.csv \
    && ok "a sweep of one case keeps the other's row in summary.csv" || bad "summary.csv: $(cat sw/summary.csv)"

# --- paths and file sizes --------------------------------------------------------------------
run --out "$work/$(printf 'a%.0s' $(seq 300))/run" > long.log 2>&1; rc=$?
expect_rc "an output path past the file system's name limit" 3 "File name too long" long.log $rc
(ulimit -f 64; run --out fsize > fsize.log 2>&1); rc=$?
expect_rc "a file-size limit of 64 KiB (ulimit -f)" 3 "File too large" fsize.log $rc

echo "$((tried - failures)) of $tried misuse checks passed"
[ "$failures" -eq 0 ]

# Shared by the fault suites (faults.sh, faults_misuse.sh), sourced once
# `exe` is set: the seeded working folder (enter_workdir), checks that count,
# and the comparisons of runs by their digests. "The same" is the state digest
# (positions, velocities, spins, histories, lists, walls, bodies) and the
# series digest (every column) that each summary carries, never the 6-digit dy/L.
# enter_workdir PREFIX: the random moments' seed (printed; FAULT_SEED=... replays
# it), a fresh folder under /var/tmp entered, removed at exit with every tmpfs
# a test mounted there (listed in `mounts`).
enter_workdir() {
    seed=${FAULT_SEED:-$(($(date +%s) % 100000))}
    RANDOM=$seed
    echo "FAULT_SEED=$seed"
    work=$(mktemp -d "/var/tmp/$1.XXXXXX")
    mounts=()
    trap cleanup EXIT
    cd "$work" || exit 1
}
cleanup() {
    for m in "${mounts[@]}"; do umount "$m" 2>/dev/null; done
    rm -rf "$work"
}
failures=0
tried=0
ok() { tried=$((tried + 1)); echo "ok:   $*"; }
bad() { tried=$((tried + 1)); failures=$((failures + 1)); echo "FAIL: $*"; }
run() { "$exe" --preset ci --beds beds "$@"; }
key() { grep -E "^$1 = " "$2" 2>/dev/null; }
digests() { echo "$(key state_digest "$1/summary.toml") $(key series_digest "$1/summary.toml")"; }
complete() { grep -q '^complete = true$' "$1/summary.toml" 2>/dev/null; }
same_as() {  # same_as NAME DIR REFDIR
    local a b
    a=$(digests "$2"); b=$(digests "$3")
    if complete "$2" && [ "$a" = "$b" ] && [ -n "$(key state_digest "$3/summary.toml")" ]; then ok "$1: bit-identical ($a)"
    else bad "$1: '$a' vs reference '$b'"; fi
}
expect_rc() {  # expect_rc NAME WANT PATTERN LOG RC
    if [ "$5" -eq "$2" ] && grep -q -- "$3" "$4"; then ok "$1: exit $5: $(grep -m1 -- "$3" "$4" | cut -c1-150)"
    else bad "$1: exit $5 (want $2, '$3'): $(tail -3 "$4")"; fi
}

#!/usr/bin/env bash
# Bad input to tellin-bench: non-zero exit and a message naming the value.
# usage: bench_bad_input.sh /path/to/tellin-bench
set -u
exe=$1
source "$(cd "$(dirname "$0")" && pwd)/expect.sh"
work=$(mktemp -d /tmp/tellin_bench_bad.XXXXXX)
trap 'rm -rf "$work"' EXIT
printf 'LAMMPS data file\n\n10 atoms\n\nAtoms # sphere\n\n1 1 0.001 1050 0 0 0\n' > "$work/short.data"
expect 2 "n = -5 is out of range" --n -5
expect 2 "n = 8 is out of range \[27" --n 8      # was SIGFPE (a box of 0 lattice cells)
expect 2 "n = 26 is out of range \[27" --n 26
expect 3 "cannot open --table '/nonexistent/t.csv'" --n 27 --settle 0 --warmup 0 --steps 1 --table /nonexistent/t.csv  # was exit 0, nothing written
expect 2 "contact.mu = -1 is out of range" --contact.mu -1
expect 2 "contact.mu = -1 is out of range" --mu -1  # the old spelling, accepted with a warning
expect 2 "steps = 0 is out of range" --steps 0
expect 2 "not expected\|command line" --bogus 1
expect 3 "cannot open LAMMPS data file '$work/missing.data'" --lammps-data "$work/missing.data"
expect 3 "found 1 of 10 atoms" --lammps-data "$work/short.data"
echo "$failures failure(s)"
[ "$failures" -eq 0 ]

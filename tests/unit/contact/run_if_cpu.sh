#!/bin/sh
# usage: run_if_cpu.sh LEVEL EXE [ARGS...]
# Runs EXE (built for -march=x86-64-LEVEL) when this CPU has that level's
# instructions, and otherwise exits 77, which ctest reports as skipped
# (a binary for a level the CPU lacks would stop on an illegal instruction).
level=$1; shift
flags=$(grep -m1 '^flags' /proc/cpuinfo 2>/dev/null)
need() {
  for f in "$@"; do
    case " $flags " in *" $f "*) ;; *) echo "this CPU lacks $f, which x86-64-$level needs: not run"; exit 77 ;; esac
  done
}
case $level in
  v2) need cx16 popcnt sse4_1 sse4_2 ssse3 ;;
  v3) need cx16 popcnt sse4_2 avx avx2 bmi1 bmi2 f16c fma movbe ;;  # (LZCNT too, which some VMs do not list as abm)
  v4) need avx2 fma avx512f avx512bw avx512cd avx512dq avx512vl ;;
  *) echo "run_if_cpu.sh: unknown level $level"; exit 2 ;;
esac
exec "$@"

#!/usr/bin/env bash
# A long figure study as a background job that survives sessions and new machines:
#   scripts/figures-background.sh RUNDIR PRESET [figures.py arguments, e.g. --only 5,9 --seeds 3]
#   scripts/figures-background.sh RUNDIR PRESET --groups "2,3,4,6,8,10,11 5,12 7,9" [arguments]
# (--groups: the figure groups one after the other, each as --only, the next one started when
# this job finds nothing left to run in the one before; a SIGTERM ends the whole job)
# builds its own Release tellin-swimmer in RUNDIR/bin (once; a later edit of the tree does not
# change the binary of a running study), then runs scripts/figures.py --runs-only in the
# background (setsid, lowest CPU priority), with the run directories and beds under RUNDIR and
# the case records in the work tree's figures/PRESET/records: commit those as they come. On a
# new machine the cases already recorded are not run again. Its log: RUNDIR/figures_PRESET.log.
# Rerun the same command to resume; stop it with SIGTERM (the case being run checkpoints).
# Run the same command again while a job runs (after its build) to add a worker: the jobs share
# the cases, each case locked by the one that runs it (.<case>.lock), and append to the same log.
set -euo pipefail
cd "$(dirname "$0")/.."
run=${1:?RUNDIR}; preset=${2:?PRESET}; shift 2
mkdir -p "$run"
run=$(cd "$run" && pwd)
if [ ! -x "$run/bin/scenarios/tellin-swimmer" ]; then
  scripts/install-deps.sh
  cmake -S . -B "$run/bin" -DCMAKE_BUILD_TYPE=Release -DTELLIN_BUILD_TESTS=OFF > "$run/build.log"
  cmake --build "$run/bin" -j"$(nproc)" --target tellin-swimmer fig06_reversal fig03_coarse_grain >> "$run/build.log"
fi
groups=  # the figure groups, space-separated; empty: one run with the arguments as they are
args=()
while [ $# -gt 0 ]; do
  case $1 in
    --groups) groups=${2:?--groups needs a list such as \"2,6 5,12\"}; shift 2 ;;
    *) args+=("$1"); shift ;;
  esac
done
figures=(/usr/bin/python3 scripts/figures.py --preset "$preset" --root "$run/sweep_$preset" --beds "$run/beds"
  --out "$run/figures_$preset" --records "$PWD/figures/$preset/records" --exe "$run/bin/scenarios/tellin-swimmer"
  --build "$run/bin" --runs-only)
# Each group's figures.py exits 1 when a case failed or another job holds one: the next group
# still starts; 130 or 143 (a signal, the case being run checkpointed) ends the job.
# shellcheck disable=SC2016
setsid nohup bash -c '
  groups=$1 n=$2; shift 2
  cmd=("${@:1:$n}"); shift "$n"
  for g in ${groups:--}; do
    if [ "$g" = - ]; then "${cmd[@]}" "$@"
    else echo "[figures-background] group --only $g"; "${cmd[@]}" --only "$g" "$@"; fi
    rc=$?
    if [ $rc -eq 130 ] || [ $rc -eq 143 ]; then exit $rc; fi
  done' figures-background "$groups" "${#figures[@]}" "${figures[@]}" "${args[@]}" \
  >> "$run/figures_$preset.log" 2>&1 < /dev/null &
pid=$!
sleep 1
echo 19 2> /dev/null > "/proc/$pid/autogroup" || renice -n 19 -p "$pid" > /dev/null 2>&1 || true
echo "figures job $pid: $run/figures_$preset.log (records in figures/$preset/records)"

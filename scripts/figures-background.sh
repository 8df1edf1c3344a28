#!/usr/bin/env bash
# A long figure study as a background job that survives sessions and new machines:
#   scripts/figures-background.sh RUNDIR PRESET [figures.py arguments, e.g. --only 5,9 --seeds 3]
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
setsid nohup /usr/bin/python3 scripts/figures.py --preset "$preset" --root "$run/sweep_$preset" --beds "$run/beds" \
  --out "$run/figures_$preset" --records "$PWD/figures/$preset/records" --exe "$run/bin/scenarios/tellin-swimmer" \
  --build "$run/bin" --runs-only "$@" >> "$run/figures_$preset.log" 2>&1 < /dev/null &
pid=$!
sleep 1
echo 19 > "/proc/$pid/autogroup" 2>/dev/null || renice -n 19 -p "$pid" > /dev/null || true
echo "figures job $pid: $run/figures_$preset.log (records in figures/$preset/records)"

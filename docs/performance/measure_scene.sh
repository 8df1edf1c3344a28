#!/usr/bin/env bash
# Scene-level error against run time (base swimmer): dy/L and phi0 for time
# steps of 0.5, 1, 2, 4 x the preset's own step at `tiny` and `small` (each dt
# prepares its own bed, so phi0 depends on it too), and the medium preset for
# one cycle; the time-step check may refuse the larger steps (recorded).
# Results: runs/perf/<preset>_dt<factor>/summary.toml, collected into
# docs/performance/scene_error.csv by scene_tables.py.
# usage: docs/performance/measure_scene.sh [presets...]   (default: tiny small medium)
set -uo pipefail
cd "$(dirname "$0")/../.."
SW=build/scenarios/tellin-swimmer
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-2}
presets=("$@"); [ ${#presets[@]} -gt 0 ] || presets=(tiny small medium)
dt_of() { case $1 in tiny) echo 3.0e-5;; small) echo 2.0e-5;; medium) echo 1.5e-5;; esac; }
mkdir -p runs/perf
for p in "${presets[@]}"; do
  base=$(dt_of "$p")
  factors="1 2 4 0.5"; extra=()
  [ "$p" = medium ] && { factors="1"; extra=(--stroke.cycles 1); }
  for f in $factors; do
    dt=$(awk -v a="$base" -v f="$f" 'BEGIN { printf "%.6g", a * f }')
    out=runs/perf/${p}_dt$f
    [ -f "$out/summary.toml" ] && continue
    mkdir -p "$out"
    echo "== $p dt = $dt ($f x)"
    "$SW" --preset "$p" --run.dt "$dt" --out "$out" --beds "runs/perf/beds_dt$f" "${extra[@]}" > "$out/log.txt" 2>&1
    rc=$?
    echo "rc = $rc" >> "$out/log.txt"
    [ $rc -eq 0 ] || { echo "   exit $rc: $(grep -m1 -i error "$out/log.txt")"; echo "refused = true" > "$out/refused.toml"; }
  done
done

#!/usr/bin/env bash
# Paired scaling from 8k to 512k particles: one binary on one thread, the 8k
# bed (2000 steps) and the 512k bed (600 steps) alternated REPS times. Prints
# the medians in ns per particle-step, the median and range of each round's
# own 512k/8k ratio (the VM's speed drifts between rounds more than within
# one), the neighbour-search share and rebuild count of each bed, and the
# same ratio without the neighbour-search time.
# usage: docs/performance/scaling_pairs.sh REPS [BINARY] [THREADS]   (default build/scenarios/tellin-bench, 1)
# Raw rows (rate, neighbour %, rebuilds for 8k then 512k) go to $RAW if set.
set -euo pipefail
REPS=${1:?REPS}
B=${2:-$(cd "$(dirname "$0")/../.." && pwd)/build/scenarios/tellin-bench}
T=${3:-1}
W=${WORKDIR:-/tmp/lmp_bench}
small=$W/N8000_mu0.4.data; large=$W/N512000_tellin.data
for f in "$small" "$large"; do [ -f "$f" ] || { echo "scaling_pairs.sh: no bed $f" >&2; exit 2; }; done
raw=${RAW:-$(mktemp)}; : > "$raw"
run() {
  OMP_NUM_THREADS=$T OMP_PROC_BIND=true "$B" --lammps-data "$1" --threads "$T" --steps "$2" --warmup 100 |
    sed -nE 's/.*neighbour search ([0-9.]+) % \(([0-9]+) rebuilds\).*/\1 \2/p; s/^particle_steps_per_s=//p' | tr '\n' ' '
}
for _ in $(seq "$REPS"); do
  a=$(run "$small" 2000); b=$(run "$large" 600)
  echo "$a $b" >> "$raw"   # per bed: neighbour %, rebuilds, particle-steps/s
done
python3 - "$raw" "$T" <<'PY'
import statistics as st, sys
rows = [list(map(float, l.split())) for l in open(sys.argv[1]) if l.strip()]
ns = lambda r, k: 1e9 / r[k]
a = [ns(r, 2) for r in rows]; b = [ns(r, 5) for r in rows]
ratios = sorted(y / x for x, y in zip(a, b))
bare = [ns(r, 5) * (1 - r[3] / 100) / (ns(r, 2) * (1 - r[0] / 100)) for r in rows]
print(f"threads={sys.argv[2]} rounds={len(rows)}")
print(f"8k   {st.median(a):.1f} ns per particle-step (neighbour search {st.median(r[0] for r in rows):.1f} %, {st.median(r[1] for r in rows):.0f} rebuilds in 2000 steps)")
print(f"512k {st.median(b):.1f} ns per particle-step (neighbour search {st.median(r[3] for r in rows):.1f} %, {st.median(r[4] for r in rows):.0f} rebuilds in 600 steps)")
print(f"512k/8k: ratio of medians {st.median(b) / st.median(a):.3f}, median of the rounds' ratios {st.median(ratios):.3f} "
      f"(min {ratios[0]:.3f}, max {ratios[-1]:.3f}); without the neighbour-search time {st.median(bare):.3f}")
PY
[ -n "${RAW:-}" ] || rm -f "$raw"

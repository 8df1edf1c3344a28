#!/usr/bin/env python3
"""Medians per (N, threads) of docs/performance/bench.csv (rows appended by
tellin-bench --table): rate, ns per particle-step, time split, scaling against
8k. Writes docs/performance/scaling.csv and scaling.png.

usage: python3 docs/performance/bench_tables.py
"""
import csv, os, statistics
from collections import defaultdict

here = os.path.dirname(os.path.abspath(__file__))
rows = list(csv.DictReader(open(os.path.join(here, "bench.csv"))))
groups = defaultdict(list)
for r in rows:
    groups[(int(r["N"]), int(r["threads"]))].append(r)
out = []
for (n, t), rs in sorted(groups.items()):
    med = lambda k: statistics.median(float(r[k]) for r in rs)
    rate = med("particle_steps_per_s")
    out.append(dict(N=n, threads=t, runs=len(rs), particle_steps_per_s=rate, ns_per_particle_step=1e9 * t / rate,
                    wall_ns_per_particle_step=1e9 / rate, integrate=med("integrate"), neighbor=med("neighbor"),
                    pairs=med("pairs"), boundaries=med("boundaries"), bytes_per_particle=med("bytes_per_particle")))
base = {o["threads"]: o["wall_ns_per_particle_step"] for o in out if o["N"] == min(x["N"] for x in out)}
one = {o["N"]: o["particle_steps_per_s"] for o in out if o["threads"] == 1}
for o in out:
    o["cost_vs_smallest_N"] = o["wall_ns_per_particle_step"] / base[o["threads"]]
    o["speedup_vs_1_thread"] = o["particle_steps_per_s"] / one[o["N"]] if o["N"] in one else float("nan")
keys = list(out[0].keys())
with open(os.path.join(here, "scaling.csv"), "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=keys)
    w.writeheader()
    for o in out:
        w.writerow({k: (f"{v:.4g}" if isinstance(v, float) else v) for k, v in o.items()})
print(f"{'N':>7} {'thr':>3} {'runs':>4} {'p-steps/s':>10} {'wall ns/p-step':>14} {'vs 8k':>6} {'speed-up':>8} "
      f"{'pairs':>6} {'integ':>6} {'neigh':>6} {'walls':>6} {'B/p':>5}")
for o in out:
    print(f"{o['N']:>7} {o['threads']:>3} {o['runs']:>4} {o['particle_steps_per_s']:>10.3g} "
          f"{o['wall_ns_per_particle_step']:>14.1f} {o['cost_vs_smallest_N']:>6.2f} {o['speedup_vs_1_thread']:>8.2f} "
          f"{o['pairs']:>6.1%} {o['integrate']:>6.1%} {o['neighbor']:>6.1%} {o['boundaries']:>6.1%} "
          f"{o['bytes_per_particle']:>5.0f}")
try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    raise SystemExit(0)
fig, ax = plt.subplots(figsize=(5, 3.5))
for t in sorted({o["threads"] for o in out}):
    pts = [o for o in out if o["threads"] == t]
    ax.plot([o["N"] for o in pts], [o["wall_ns_per_particle_step"] for o in pts], "o-", label=f"{t} thread(s)")
ax.set_xscale("log")
ax.set_xlabel("particles N")
ax.set_ylabel("wall time per particle-step (ns)")
ax.set_ylim(bottom=0)
ax.legend()
fig.tight_layout()
fig.savefig(os.path.join(here, "scaling.png"), dpi=120)

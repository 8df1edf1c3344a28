#!/usr/bin/env python3
"""Collect runs/perf/<preset>_dt<factor>/summary.toml (docs/performance/measure_scene.sh)
into docs/performance/scene_error.csv and scene_error.png, and project the
paper's full base case from the measured cost per particle-step.

usage: python3 docs/performance/scene_tables.py [runs/perf]
"""
import csv, glob, os, re, sys, tomllib

root = sys.argv[1] if len(sys.argv) > 1 else "runs/perf"
here = os.path.dirname(os.path.abspath(__file__))
rows = []
for d in sorted(glob.glob(os.path.join(root, "*_dt*"))):
    m = re.match(r"(tiny|small|medium)_dt([0-9.]+)$", os.path.basename(d))
    if not m:
        continue
    preset, factor = m.group(1), float(m.group(2))
    s = os.path.join(d, "summary.toml")
    if not os.path.exists(s):
        refused = os.path.exists(os.path.join(d, "refused.toml"))
        log = open(os.path.join(d, "log.txt")).read() if os.path.exists(os.path.join(d, "log.txt")) else ""
        reason = next((l.strip() for l in log.splitlines() if "error" in l.lower()), "not run / unfinished")
        rows.append(dict(preset=preset, dt_factor=factor, status="refused" if refused else "missing", note=reason))
        continue
    t = tomllib.load(open(s, "rb"))
    rows.append(dict(preset=preset, dt_factor=factor, status="ok", dt=t["dt"], particles=t["particles"],
                     cycles=t["cycles"], phi0=t["phi0"], dy_over_L_mean=t["dy_over_L_mean"],
                     dy_over_L_spread=t["dy_over_L_spread"],
                     dy_over_L_per_cycle=" ".join(f"{v:.4f}" for v in t["dy_over_L_per_cycle"]),
                     stroke_wall_s=t["stroke_wall_time_s"], preparation_wall_s=t["preparation_wall_time_s"],
                     wall_s_per_simulated_s=t["wall_s_per_simulated_s"], ns_per_particle_step=t["ns_per_particle_step"],
                     split_pairs=t["split_pairs"], split_walls=t["split_walls"], split_bodies=t["split_bodies"],
                     split_integrate=t["split_integrate"], split_neighbor=t["split_neighbor"], threads=t["threads"],
                     note=""))
order = {"tiny": 0, "small": 1, "medium": 2}
rows.sort(key=lambda r: (order.get(r["preset"], 9), r["dt_factor"]))
keys = ["preset", "dt_factor", "status", "dt", "particles", "cycles", "phi0", "dy_over_L_mean", "dy_over_L_spread",
        "dy_over_L_per_cycle", "stroke_wall_s", "preparation_wall_s", "wall_s_per_simulated_s", "ns_per_particle_step",
        "split_pairs", "split_walls", "split_bodies", "split_integrate", "split_neighbor", "threads", "note"]
with open(os.path.join(here, "scene_error.csv"), "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=keys)
    w.writeheader()
    for r in rows:
        w.writerow({k: r.get(k, "") for k in keys})

# projection of the paper's full base case: 5 cycles at T = 2 s, dt = 1e-5 s, ~510,000 spheres
ok = [r for r in rows if r["status"] == "ok" and r["dt_factor"] == 1.0]
proj = []
full_n, full_steps = 510_000, int(5 * 2.0 / 1e-5)
for r in ok:
    hours = r["ns_per_particle_step"] * 1e-9 * full_n * full_steps / 3600
    proj.append((r["preset"], r["particles"], r["ns_per_particle_step"], hours))
with open(os.path.join(here, "full_projection.csv"), "w") as f:
    f.write("from_preset,particles,ns_per_particle_step,projected_full_base_case_hours\n")
    for p in proj:
        f.write(f"{p[0]},{p[1]},{p[2]:.2f},{p[3]:.1f}\n")
for p in proj:
    print(f"full base case projected from {p[0]} ({p[1]} particles, {p[2]:.1f} ns/particle-step): {p[3]:.1f} h")

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.exit(0)
fig, ax = plt.subplots(1, 2, figsize=(10, 4))
for preset, mk in (("tiny", "o"), ("small", "s"), ("medium", "^")):
    pts = [r for r in rows if r["preset"] == preset and r["status"] == "ok"]
    if not pts:
        continue
    ax[0].errorbar([r["stroke_wall_s"] for r in pts], [r["dy_over_L_mean"] for r in pts],
                   yerr=[r["dy_over_L_spread"] for r in pts], fmt=mk, capsize=3, label=preset)
    for r in pts:
        ax[0].annotate(f"{r['dt_factor']:g} dt", (r["stroke_wall_s"], r["dy_over_L_mean"]), fontsize=7,
                       xytext=(4, 4), textcoords="offset points")
    ax[1].plot([r["dt_factor"] for r in pts], [r["phi0"] for r in pts], mk + "-", label=preset)
ax[0].set_xscale("log")
ax[0].set_xlabel("wall time of the stroke phase (s, 2 threads)")
ax[0].set_ylabel("dy/L per cycle (mean, spread over cycles)")
ax[0].legend()
ax[1].set_xscale("log", base=2)
ax[1].set_xlabel("dt / preset dt")
ax[1].set_ylabel("packing fraction phi0 of the prepared bed")
ax[1].legend()
fig.tight_layout()
fig.savefig(os.path.join(here, "scene_error.png"), dpi=120)

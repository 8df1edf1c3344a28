#!/usr/bin/python3
"""Plots and report of the contact-level work-precision study.

Reads the CSV files written by examples/verification/work_precision.cpp
(<csv>, <stem>_reference.csv, <stem>_mechanism.csv) and writes, next to the
CSV (or into --out-dir):
  work_precision_cost.png   |relative error| vs wall time per collision
  work_precision_steps.png  |relative error| vs steps per collision N = t_c / dt
  work_precision.md         the report: tables, observed orders, cheapest 1e-3 setting

    /usr/bin/python3 examples/verification/plot_work_precision.py docs/verification/work_precision.csv
"""
import argparse
import csv
import math
import os
import platform

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

QUANTITIES = [("err_restitution", "restitution e"), ("err_duration", "contact duration"),
              ("err_overlap", "max overlap")]
INTEGRATORS = ["velocity_verlet", "symplectic_euler", "velocity_verlet_predictor"]
TARGET = 1e-3  # relative error asked for in every quantity

REGENERATE = ("cmake -S . -B build -DCMAKE_BUILD_TYPE=Release && "
              "cmake --build build -j2 --target verification_work_precision && "
              "build/examples/verification/work_precision --out docs/verification/work_precision.csv && "
              "/usr/bin/python3 examples/verification/plot_work_precision.py docs/verification/work_precision.csv")


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        for k, v in r.items():
            try:
                r[k] = float(v)
            except ValueError:
                pass
    return rows


def order(ns, errs):
    """Observed order p of |err| ~ C N^-p: least-squares slope in log-log, all points with err != 0."""
    pts = [(math.log(n), math.log(abs(e))) for n, e in zip(ns, errs) if e != 0]
    if len(pts) < 3:
        return float("nan")
    x, y = np.array(pts).T
    return -np.polyfit(x, y, 1)[0]


def cheapest(rows):
    """Smallest N of the sweep from which on (all finer N too) every quantity is within TARGET."""
    rows = sorted(rows, key=lambda r: r["steps_per_collision"])
    ok_from = None
    for r in reversed(rows):
        if max(abs(r[q]) for q, _ in QUANTITIES) <= TARGET:
            ok_from = r
        else:
            break
    return ok_from


def cpu_name():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def fmt_e(x):
    return f"{x:+.2e}"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv")
    ap.add_argument("--out-dir", default=None, help="where the PNGs and the .md go (default: the CSV's folder)")
    args = ap.parse_args()
    stem = args.csv[:-4] if args.csv.endswith(".csv") else args.csv
    out_dir = args.out_dir or os.path.dirname(os.path.abspath(args.csv))
    rows = read_csv(args.csv)
    refs = read_csv(stem + "_reference.csv")
    mech = read_csv(stem + "_mechanism.csv")

    visco = [r for r in rows if r["series"] == "viscoelastic"]
    elastic = [r for r in rows if r["series"] == "elastic"]
    speeds = sorted({r["speed"] for r in visco})

    def series(data, integ, v):
        return sorted([r for r in data if r["integrator"] == integ and r["speed"] == v],
                      key=lambda r: r["steps_per_collision"])

    # ---- plots --------------------------------------------------------
    colors = plt.cm.viridis(np.linspace(0, 0.85, len(speeds)))
    style = {"velocity_verlet": dict(ls="-", marker="o", ms=4, mfc="none"),
             "symplectic_euler": dict(ls="--", marker="x", ms=5),
             "velocity_verlet_predictor": dict(ls=":", marker="s", ms=4)}
    for xkey, fname, xlabel in [("wall_time_s", "work_precision_cost.png", "wall time per collision (s)"),
                                ("steps_per_collision", "work_precision_steps.png", "steps per collision N = t_c / dt")]:
        fig, axes = plt.subplots(1, 3, figsize=(15, 4.6), sharey=True)
        for ax, (q, qname) in zip(axes, QUANTITIES):
            for integ in INTEGRATORS:
                for v, col in zip(speeds, colors):
                    s = series(visco, integ, v)
                    ax.loglog([r[xkey] for r in s], [max(abs(r[q]), 1e-12) for r in s], color=col,
                              label=f"{integ}, {v * 1e3:g} mm/s", **style[integ])
                s = series(elastic, integ, 4e-3)
                ax.loglog([r[xkey] for r in s], [max(abs(r[q]), 1e-12) for r in s], color="0.55",
                          label=f"{integ}, elastic control (A = 0), 4 mm/s", **style[integ])
            ax.axhline(TARGET, color="r", lw=0.8, ls=":")
            if xkey == "steps_per_collision":
                n = np.array([10, 400.0])
                ax.loglog(n, 2e-1 / n, "k:", lw=0.8)
                ax.loglog(n, 3e-1 / n ** 2, "k-.", lw=0.8)
                ax.text(12, 2e-1 / 12 * 1.3, "N^-1", fontsize=8)
                ax.text(12, 3e-1 / 144 * 0.4, "N^-2", fontsize=8)
            ax.set_title(f"relative error in {qname}")
            ax.set_xlabel(xlabel)
            ax.grid(True, which="both", alpha=0.3)
        axes[0].set_ylabel("|relative error|")
        axes[2].legend(fontsize=7, loc="lower left")
        fig.suptitle("viscoelastic Hertz sphere-sphere impact (d = 1 mm, paper table 1) in a tellin scene "
                     "vs RK4 reference at t_c/100000")
        fig.tight_layout()
        fig.savefig(os.path.join(out_dir, fname), dpi=110)
        plt.close(fig)

    # ---- numbers for the report ----------------------------------------
    orders = {}  # (series, integ, v, q) -> p
    for integ in INTEGRATORS:
        for v in speeds:
            s = series(visco, integ, v)
            for q, _ in QUANTITIES:
                orders[("visco", integ, v, q)] = order([r["steps_per_collision"] for r in s], [r[q] for r in s])
                s40 = [r for r in s if r["steps_per_collision"] >= 39]
                orders[("visco40", integ, v, q)] = order([r["steps_per_collision"] for r in s40], [r[q] for r in s40])
        s = series(elastic, integ, 4e-3)
        for q, _ in QUANTITIES:
            orders[("elastic", integ, 4e-3, q)] = order([r["steps_per_collision"] for r in s], [r[q] for r in s])

    max_diff = 0.0  # largest difference between the two integrators' measured quantities
    for v in speeds:
        for a, b in zip(series(visco, INTEGRATORS[0], v), series(visco, INTEGRATORS[1], v)):
            for q in ("restitution", "duration", "max_overlap"):
                max_diff = max(max_diff, abs(a[q] / b[q] - 1))

    best = {}
    for integ in INTEGRATORS:
        for v in speeds:
            best[(integ, v)] = cheapest(series(visco, integ, v))

    L = []
    w = L.append
    w("# Work-precision study at contact level")
    w("")
    w("Regenerate (about 10 s of run time after the build, then the plots and this file):")
    w("")
    w("```sh")
    w(REGENERATE)
    w("```")
    w("")
    w("Sources: `examples/verification/work_precision.cpp` (the runs), "
      "`examples/verification/plot_work_precision.py` (plots, fits, this report), "
      "`scenarios/probe/collision.hpp` (the collision set-up and measurement shared with `tellin-probe`). "
      f"Data: `work_precision.csv`, `work_precision_reference.csv`, `work_precision_mechanism.csv`. "
      f"Timings measured on: {cpu_name()}, {os.cpu_count()} logical cores, shared with other work.")
    w("")
    w("## What is measured")
    w("")
    w("A head-on sphere-sphere impact with the paper's contact law (eqs. 2.1-2.2 with the attractive-force clamp) "
      "and table 1's parameters: d = 1 mm, rho = 1050 kg/m^3, E = 1 MPa, nu = 0.34, A_gamma = 1.63e-5 s, "
      "at 0.4, 4, 40 and 400 mm/s, run in a real frictionless `tellin::scene` (neighbour list, pair pass, "
      "gather pass, integrator hooks), for both integrator policies and 17 time steps dt = t_c / N, "
      "N = 10 ... 400 log-spaced, where t_c is the law's collision time "
      "(`hertz_viscoelastic::collision_time`, the elastic Hertz duration at the impact speed). "
      "Sphere 1 first touches sphere 2 at 0.3 dt into the first step (the same phase for every dt).")
    w("")
    w("* **restitution** e = -v_n'/v_n, read one step after the contact ended;")
    w("* **contact duration** between the linearly interpolated zero crossings of the overlap;")
    w("* **max overlap**: the largest sample refined by the parabola through it and its neighbours (removes the "
      "O(dt^2) sampling error of the raw maximum, so that what remains is the integrator's error);")
    w("* **wall time per collision**: the scene steps one collision takes (contact plus one step), on batches of "
      "copies of the prepared scene; median of 9 batches of at least 5 ms each.")
    w("")
    fast = refs[-1]
    n400 = series(visco, INTEGRATORS[0], fast["speed"])[-1]
    w("**Reference**: `tellin::simulate_head_on` (classical RK4 on the contact ODE, "
      "`include/tellin/contact/restitution.hpp`) at t_c / 100000. Cross-check: both scene integrators at "
      "t_c / 20000 deviate from it by the amounts below, which continue the sweep's first-order trend "
      f"(e.g. duration at {fast['speed'] * 1e3:g} mm/s: {fmt_e(n400['err_duration'])} at N = 400, "
      f"x 400/20000 = {fmt_e(n400['err_duration'] * 400 / 20000)}, measured "
      f"{fmt_e(fast['vv20000_err_duration'])}), so the reference is converged far below the errors studied here.")
    w("")
    w("| speed (mm/s) | t_c (s) | e | duration (s) | max overlap (m) | VV at t_c/20000: dev. e / duration / overlap "
      "| SE at t_c/20000 |")
    w("|---|---|---|---|---|---|---|")
    for r in refs:
        w(f"| {r['speed'] * 1e3:g} | {r['t_c']:.4e} | {r['restitution']:.6f} | {r['duration']:.5e} | "
          f"{r['max_overlap']:.5e} | {fmt_e(r['vv20000_err_e'])} / {fmt_e(r['vv20000_err_duration'])} / "
          f"{fmt_e(r['vv20000_err_overlap'])} | {fmt_e(r['se20000_err_e'])} / {fmt_e(r['se20000_err_duration'])} / "
          f"{fmt_e(r['se20000_err_overlap'])} |")
    w("")
    w("## Plots")
    w("")
    w("![error vs wall time per collision](work_precision_cost.png)")
    w("")
    w("![error vs steps per collision](work_precision_steps.png)")
    w("")
    w("Circles/solid: velocity Verlet; crosses/dashed: symplectic Euler (they lie on top of each other, see below); "
      "squares/dotted: velocity Verlet with the predicted force velocity (`velocity_verlet_predictor`). "
      "Grey: elastic control (A_gamma = 0) at 4 mm/s against the analytic Hertz solution. Red dotted: 1e-3.")
    w("")
    w("## Observed order of convergence")
    w("")
    w("Least-squares slope p of log|error| against log N (|error| ~ N^-p), over all 17 steps "
      "(in brackets: over N >= 40 only, where the restitution error has left its irregular small-N range).")
    w("")
    w("| integrator | speed (mm/s) | restitution | duration | max overlap |")
    w("|---|---|---|---|---|")
    for integ in INTEGRATORS:
        for v in speeds:
            cells = [f"{orders[('visco', integ, v, q)]:.2f} ({orders[('visco40', integ, v, q)]:.2f})"
                     for q, _ in QUANTITIES]
            w(f"| {integ} | {v * 1e3:g} | " + " | ".join(cells) + " |")
        cells = [f"{orders[('elastic', integ, 4e-3, q)]:.2f}" for q, _ in QUANTITIES]
        w(f"| {integ} | 4, elastic control (A = 0) | " + " | ".join(cells) + " |")
    w("")
    w("The restitution error is small and irregular at low speed (below 1e-4 for N >= 30 at 0.4 mm/s; it depends "
      "on where the contact starts and ends within a step), so its slope there means little; the duration and "
      "overlap errors are smooth.")
    w("")
    mean_p = {integ: np.mean([orders[("visco", integ, v, q)] for v in speeds for q in ("err_duration", "err_overlap")])
              for integ in INTEGRATORS}
    w(f"Mean order of duration and overlap over the four speeds: velocity Verlet {mean_p['velocity_verlet']:.2f}, "
      f"symplectic Euler {mean_p['symplectic_euler']:.2f}, velocity Verlet with predicted force velocity "
      f"{mean_p['velocity_verlet_predictor']:.2f}. **Plain velocity Verlet and symplectic Euler converge at first "
      "order on the viscoelastic law and at second order on the elastic one; the predictor restores second "
      "order on the viscoelastic law** (it was added after this study found the cause below).")
    w("")
    w("### Why: the two policies are one scheme, and the dissipative force lags by dt/2")
    w("")
    same = "0: bit-identical" if max_diff == 0 else f"{max_diff:.1e}, round-off"
    w(f"* The two integrators give the same trajectory: the largest relative difference between their measured "
      f"restitution, duration and overlap over the whole sweep is {same}. "
      "`symplectic_euler` (v += a dt, x += v dt) is the kick-drift form of leapfrog; `velocity_verlet` "
      "(v += a dt/2, x += v dt, forces, v += a dt/2) produces the same positions, and the scene evaluates the "
      "forces of both with the same velocity, the half-step one. They differ only in which velocity is stored "
      "between steps (full-step for Verlet, half-step for Euler), which none of the three quantities sees: the "
      "rebound velocity is read in free flight, where both agree. Their costs are the same as well.")
    w("* The viscous term of eq. (2.2), F_dis = E* sqrt(R) A_gamma sqrt(xi) xi', is evaluated with the "
      "half-step velocity (`velocity_verlet.hpp`: \"as in LAMMPS and MercuryDPM\"). That velocity lags the "
      "full-step one by a dt/2, a consistent O(dt) error in the force, hence first order globally. The "
      "1-D check in `work_precision_mechanism.csv` (the same kick-drift-kick scheme outside the engine, at "
      "40 mm/s) reproduces the scene's errors exactly with the half-step velocity, and becomes second order "
      "when the dissipative force uses the predicted velocity u_{n+1/2} + a_n dt/2:")
    w("")
    w("| N | half-step: e / duration / overlap | predicted: e / duration / overlap |")
    w("|---|---|---|")
    half = {r["steps_per_collision"]: r for r in mech if r["variant"] == "half"}
    pred = {r["steps_per_collision"]: r for r in mech if r["variant"] == "predicted"}
    for n in sorted(half):
        h, p = half[n], pred[n]
        w(f"| {n:g} | {fmt_e(h['err_restitution'])} / {fmt_e(h['err_duration'])} / {fmt_e(h['err_overlap'])} | "
          f"{fmt_e(p['err_restitution'])} / {fmt_e(p['err_duration'])} / {fmt_e(p['err_overlap'])} |")
    w("")
    w("## Cheapest setting for 1e-3 relative error in all three quantities")
    w("")
    w("N* is the smallest N of the sweep from which on (for it and every finer N of the sweep) the restitution, "
      "duration and max-overlap errors are all within 1e-3.")
    w("")
    w("| speed (mm/s) | integrator | N* | dt (s) | errors at N*: e / duration / overlap | wall time per collision |")
    w("|---|---|---|---|---|---|")
    for v in speeds:
        for integ in INTEGRATORS:
            b = best[(integ, v)]
            if b is None:
                w(f"| {v * 1e3:g} | {integ} | not reached (N <= 400) | | | |")
                continue
            w(f"| {v * 1e3:g} | {integ} | {b['steps_per_collision']:.1f} | {b['dt']:.3e} | "
              f"{fmt_e(b['err_restitution'])} / {fmt_e(b['err_duration'])} / {fmt_e(b['err_overlap'])} | "
              f"{b['wall_time_s'] * 1e6:.0f} us |")
    w("")
    summary = []
    for integ in INTEGRATORS:
        bs = [best[(integ, v)] for v in speeds]
        if any(b is None for b in bs):
            summary.append((integ, None, None, None))
            continue
        n_all = max(b["steps_per_collision"] for b in bs)
        dt_all = min(r["t_c"] / n_all for r in refs)
        cost = np.mean([r["wall_time_s"] for v in speeds for r in series(visco, integ, v)
                        if r["steps_per_collision"] == n_all])
        summary.append((integ, n_all, dt_all, cost))
    for integ, n_all, dt_all, cost in summary:
        if n_all is None:
            w(f"* {integ}: 1e-3 is not reached at every speed within N <= 400.")
        else:
            w(f"* **{integ}**: N = {n_all:.1f} steps per collision covers all four speeds (the 400 mm/s impact "
              f"binds), i.e. dt = t_c(400 mm/s) / {n_all:.0f} = {dt_all:.3e} s for d = 1 mm pairs; "
              f"{cost * 1e6:.0f} us per collision in this two-sphere scene.")
    ok = [s for s in summary if s[1] is not None]
    if ok:
        fastest = min(ok, key=lambda s: s[3])
        w("")
        el = cheapest(series(elastic, INTEGRATORS[0], 4e-3))
        e_lo, e_hi = refs[0]["restitution"], refs[-1]["restitution"]
        w(f"The least cost is {fastest[0]} at N = {fastest[1]:.0f}. velocity_verlet and symplectic_euler "
          "take the same steps with the same trajectory, so they need the same N and cost the same; the predictor "
          "costs one more pass over the particles per step and needs fewer steps for the same error. "
          "Per speed, N* grows with the speed because the dissipation grows with it "
          f"(e = {e_lo:.3f} at {refs[0]['speed'] * 1e3:g} mm/s, {e_hi:.3f} at {refs[-1]['speed'] * 1e3:g} mm/s) "
          "and the first-order error comes from the dissipative force. "
          + (f"For comparison, the elastic control reaches 1e-3 in every quantity from N = "
             f"{el['steps_per_collision']:.1f} on (second order)." if el else ""))
    # The paper's own step, dt = 1e-5 s (section 2), on the same collisions: N = t_c / dt per speed and
    # the errors interpolated (log-log in N) from the sweep.
    dt_paper = 1e-5
    w("")
    w(f"**The paper's dt = {dt_paper:g} s** on these d = 1 mm collisions (velocity Verlet; errors interpolated "
      "log-log in N from the sweep; the paper's smallest spheres, d = 0.88 mm, have slightly shorter t_c):")
    w("")
    w("| speed (mm/s) | N = t_c / dt | e | duration | max overlap |")
    w("|---|---|---|---|---|")
    for r in refs:
        n = r["t_c"] / dt_paper
        s_ = series(visco, INTEGRATORS[0], r["speed"])
        ns = np.log([x["steps_per_collision"] for x in s_])
        cells = []
        for q, _ in QUANTITIES:
            errs = [x[q] for x in s_]
            if ns[0] <= math.log(n) <= ns[-1] and all(e < 0 for e in errs):
                cells.append(fmt_e(-math.exp(np.interp(math.log(n), ns, np.log([-e for e in errs])))))
            elif ns[0] <= math.log(n) <= ns[-1]:
                cells.append(f"{fmt_e(np.interp(math.log(n), ns, errs))} (linear)")
            else:
                cells.append("outside the sweep")
        w(f"| {r['speed'] * 1e3:g} | {n:.1f} | " + " | ".join(cells) + " |")
    w("")
    w("## Cost per step")
    w("")
    per_step = np.median([r["wall_time_s"] / r["total_steps"] for r in visco])
    w(f"The wall time per collision is proportional to the number of steps (median {per_step * 1e6:.2f} us per "
      "step for both policies). In a two-sphere scene nearly all of it is OpenMP: each of the step's "
      "`#pragma omp parallel for ... if (config.parallel.worth(n))` loops (integrate begin/end, `needs_rebuild`, pair "
      "pass, gather pass) still enters the OpenMP runtime when the `if` is false, about 1 us each on this "
      "machine (perf: libgomp and the kernel calls it makes take about 85 % of the samples). In a bed of "
      "10^4-10^5 particles this is negligible, and the ranking of the schemes does not depend on it.")
    w("")
    w("## Data")
    w("")
    w("Relative errors (signed) and wall time per collision, velocity Verlet; symplectic Euler's errors are the "
      "same to round-off (see `work_precision.csv` for both).")
    w("")
    for v in speeds:
        w(f"**{v * 1e3:g} mm/s** (t_c = {series(visco, INTEGRATORS[0], v)[0]['t_c']:.4e} s)")
        w("")
        w("| N | dt (s) | e | duration | max overlap | VV time | SE time |")
        w("|---|---|---|---|---|---|---|")
        for a, b in zip(series(visco, INTEGRATORS[0], v), series(visco, INTEGRATORS[1], v)):
            w(f"| {a['steps_per_collision']:.1f} | {a['dt']:.3e} | {fmt_e(a['err_restitution'])} | "
              f"{fmt_e(a['err_duration'])} | {fmt_e(a['err_overlap'])} | {a['wall_time_s'] * 1e6:.0f} us | "
              f"{b['wall_time_s'] * 1e6:.0f} us |")
        w("")
    w("**Elastic control, 4 mm/s**, against the analytic Hertz solution (e = 1, exact t_c and xi_max):")
    w("")
    w("| N | e | duration | max overlap |")
    w("|---|---|---|---|")
    for a in series(elastic, INTEGRATORS[0], 4e-3):
        w(f"| {a['steps_per_collision']:.1f} | {fmt_e(a['err_restitution'])} | {fmt_e(a['err_duration'])} | "
          f"{fmt_e(a['err_overlap'])} |")
    w("")
    with open(os.path.join(out_dir, "work_precision.md"), "w") as f:
        f.write("\n".join(L))
    print(f"wrote {out_dir}/work_precision.md, work_precision_cost.png, work_precision_steps.png")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""The swimmer's extreme cases against the stroke's time step.

Two cases of the inertia sweep sit at the ends of figure 9's collapse: the
light swimmer (0.012 g, T = 0.05 s, whose contact oscillation against the
medium has the fewest steps per period of any case) and the heavy one
(1370 g, T = 2 s). Each is run here on both media (mu = 0.4 and mu = 0), on
several beds (particles.seed 1..K) and at the stroke time steps dt/f for f in
--factors, where dt is the preset's: every run of one seed and medium starts
from the same prepared bed (run.stroke_dt; the bed is prepared at dt), so the
difference dt/f - dt of a seed is the time step's effect alone, and the spread
of the seeds is the yardstick it is judged by.

  python3 scripts/timestep_study.py --case light --preset medium --factors 1,2,4 --seeds 3 --root DIR
  python3 scripts/timestep_study.py --case heavy --preset small --factors 1,2 --seeds 3 --root DIR
  python3 scripts/timestep_study.py --table          # the tables and the plot from the committed rows

Every finished run adds its row to docs/verification/timestep_runs.csv
(committed: a run whose row is there with the same identity is not run again,
so the study spans sessions and machines); --table writes timestep.csv (per
case, medium and time step: the seeds' mean, the standard error of that mean,
the mean paired difference from dt and its standard error) and timestep.png.
"""
import argparse
import csv
import io
import math
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import figures  # noqa: E402  (the sweep's case list, its runner and the run's digest rules)

CASES = {"light": ("0.012", "0.05"), "heavy": ("1370", "2")}  # (m_s in g, T in s)
MEDIA = ("mu0.4", "mu0")
CYCLES = 5  # four measured after the first
# per run: dy/L and the retardations (figure 6), means over the cycles after the first
QUANTITIES = ("dy_over_L", "dt_R_c_over_T", "dt_R_o_over_T", "dy_R_c_over_L", "dy_R_o_over_L")
RUN_COLUMNS = ("case", "medium", "preset", "seed", "factor", "dt", "steps", "cycles", "dy_over_L_per_cycle",
               *QUANTITIES, "retardations_found", "particles", "wall_time_s", "bed_digest", "identity_digest",
               "state_digest", "build")
DOCS = os.path.join(ROOT, "docs", "verification")


def sweep_args(case, medium):
    m, T = CASES[case]
    name = f"inertia_{medium}_m{m}_T{T}"
    for n, args in figures.SWEEP.default_cases():
        if n == name:
            return name, list(args)
    raise KeyError(name)


def preset_dt(exe, preset, beds):
    """The preset's time step, as the run's identity states it (run.dt)."""
    out = subprocess.run([exe, "--preset", preset, "--beds", beds, "--print-identity"], check=True,
                         capture_output=True, text=True).stdout
    found = re.findall(r"^run\.dt = (\S+)$", out, re.M)
    if not found:
        raise RuntimeError(f"{exe} --preset {preset} --print-identity states no run.dt")
    return float(found[0])


def run_arguments(case, medium, seed, factor, dt):
    """The tellin-swimmer arguments of one run: the sweep's case, five cycles and
    the figures' tail, the seed, and the stroke's time step dt / factor (given
    even at factor 1, so that every factor of a seed is a run of this study on
    the bed its first run prepared)."""
    _, args = sweep_args(case, medium)
    return args + ["--stroke.cycles", str(CYCLES), "--stroke.tail", str(figures.TAIL),
                   "--particles.seed", str(seed), "--run.stroke_dt", f"{dt / factor:.6g}"]


def retardation_means(driver, series, period):
    """Means over the cycles after the first of dt_R/T and dy_R/L after each
    stroke (c: the closing stroke ended, o: the opening one), and how many of
    the reversals had one (examples/fig06_dynamics/fig06_reversal)."""
    out = subprocess.run([driver, series, "--period", str(period)], check=True, capture_output=True, text=True).stdout
    rows = list(csv.DictReader(io.StringIO(out)))
    means, found = {}, 0
    for stroke, tag in (("closing", "c"), ("opening", "o")):
        picked = [r for r in rows if r["stroke"] == stroke and int(r["cycle"]) >= 2 and r["found"] == "1"]
        found += len(picked)
        for col, key in (("dt_R_over_T", f"dt_R_{tag}_over_T"), ("dy_R_over_L", f"dy_R_{tag}_over_L")):
            v = [float(r[col]) for r in picked]
            means[key] = sum(v) / len(v) if v else float("nan")
    return means, found


def read_rows(path):
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return list(csv.DictReader(f))


def write_rows(path, rows):
    tmp = path + ".tmp"
    with open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=RUN_COLUMNS, lineterminator="\n")
        w.writeheader()
        for r in sorted(rows, key=lambda r: (r["case"], r["medium"], int(r["seed"]), int(r["factor"]))):
            w.writerow(r)
    os.replace(tmp, path)


def run_study(a):
    dt = preset_dt(a.exe, a.preset, a.beds)
    driver = os.path.join(a.build, "examples", "fig06_dynamics", "fig06_reversal")
    rows_path = os.path.join(a.out, "timestep_runs.csv")
    failed = 0
    for seed in range(1, a.seeds + 1):  # a seed's factors together: its bed is prepared once
        for medium in MEDIA:
            for factor in a.factors:
                args = run_arguments(a.case, medium, seed, factor, dt)
                identity = figures.identity_of(a, args)
                rows = read_rows(rows_path)
                if any(r["identity_digest"] == identity for r in rows):
                    continue
                out = os.path.join(a.root, f"{a.case}_{medium}_seed{seed}_dt{factor}")
                print(f"[timestep] {a.case} {medium} seed {seed} dt/{factor} -> {out}", flush=True)
                rc, summary, last = figures.SWEEP.run_case(
                    [a.exe, "--preset", a.preset, "--out", out, "--beds", a.beds] + args, out)
                if rc in (130, 143):
                    print("[timestep] stopped by a signal; rerun the same command to continue", flush=True)
                    sys.exit(rc)
                if summary is None:
                    failed += 1
                    print(f"[timestep] exit {rc}: {last} (log: {out}/log.txt)", file=sys.stderr, flush=True)
                    continue
                per_cycle = summary["dy_over_L_per_cycle"]
                means, found = retardation_means(driver, os.path.join(out, "series.h5"), summary["period"])
                row = {"case": a.case, "medium": medium, "preset": a.preset, "seed": seed, "factor": factor,
                       "dt": f"{summary['dt']:.6g}", "steps": summary["steps"], "cycles": summary["cycles"],
                       "dy_over_L_per_cycle": " ".join(f"{v:.6g}" for v in per_cycle),
                       "dy_over_L": f"{figures.mean_stderr(per_cycle)[0]:.6g}",
                       **{k: f"{v:.6g}" for k, v in means.items()}, "retardations_found": found,
                       "particles": summary["particles"], "wall_time_s": f"{summary['wall_time_s']:.1f}",
                       **{k: summary[k] for k in ("bed_digest", "identity_digest", "state_digest", "build")}}
                rows = [r for r in read_rows(rows_path) if r["identity_digest"] != identity] + [row]
                write_rows(rows_path, rows)
    return 1 if failed else 0


def mean_se(v):
    v = [x for x in v if not math.isnan(x)]
    if not v:
        return float("nan"), float("nan"), 0
    m = sum(v) / len(v)
    if len(v) < 2:
        return m, float("nan"), len(v)
    return m, math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1) / len(v)), len(v)


def summarise(rows):
    """[(case, medium, preset, factor, dt, quantity, mean over seeds, its standard
    error, seeds, mean paired difference from factor 1, its standard error,
    verdict)]: a quantity is converged at dt where every finer dt/f differs from
    it by less than two standard errors of the seeds' mean at dt."""
    out = []
    groups = {}
    for r in rows:
        groups.setdefault((r["case"], r["medium"], r["preset"]), []).append(r)
    for (case, medium, preset), rs in sorted(groups.items()):
        by = {(int(r["seed"]), int(r["factor"])): r for r in rs}
        factors = sorted({f for _, f in by})
        for q in QUANTITIES:
            base = {s: float(r[q]) for (s, f), r in by.items() if f == 1}
            m1, se1, _ = mean_se(list(base.values()))
            for f in factors:
                vals = {s: float(r[q]) for (s, g), r in by.items() if g == f}
                m, se, n = mean_se(list(vals.values()))
                diff, dse, _ = mean_se([vals[s] - base[s] for s in vals if s in base]) if f != 1 else (0.0, 0.0, n)
                verdict = "" if f == 1 else ("within 2 se" if abs(diff) <= 2 * se1 else "differs (> 2 se)") \
                    if not math.isnan(se1) and not math.isnan(diff) else ("" if f == 1 else "too few seeds")
                dt = next(r["dt"] for (s, g), r in by.items() if g == f)
                out.append((case, medium, preset, f, dt, q, m, se, n, diff, dse, verdict))
    return out


def write_table(a):
    rows = read_rows(os.path.join(a.out, "timestep_runs.csv"))
    table = summarise(rows)
    path = os.path.join(a.out, "timestep.csv")
    with open(path, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(("case", "medium", "preset", "factor", "stroke_dt", "quantity", "mean_over_seeds", "stderr",
                    "seeds", "paired_difference_from_dt", "paired_stderr", "verdict"))
        for t in table:
            w.writerow([*t[:6], *(f"{v:.4g}" for v in t[6:8]), t[8], *(f"{v:.4g}" for v in t[9:11]), t[11]])
    print(f"[timestep] {path}: {len(table)} rows from {len(rows)} runs")
    plot(table, os.path.join(a.out, "timestep.png"))
    for t in table:  # the page's table, in markdown
        print(f"| {t[0]} | {t[1]} | {t[2]} | dt/{t[3]} ({t[4]} s) | {t[5]} | {t[6]:.4g} +/- {t[7]:.2g} ({t[8]}) "
              f"| {t[9]:+.3g} +/- {t[10]:.2g} | {t[11]} |")


def plot(table, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    groups = sorted({(t[0], t[1], t[2]) for t in table})
    if not groups:
        return
    fig, ax = plt.subplots(1, len(QUANTITIES), figsize=(4 * len(QUANTITIES), 3.6))
    for g, (case, medium, preset) in enumerate(groups):
        for k, q in enumerate(QUANTITIES):
            pts = [t for t in table if (t[0], t[1], t[2]) == (case, medium, preset) and t[5] == q]
            bars = [0.0 if math.isnan(t[7]) else 2 * t[7] for t in pts]  # one seed: no bar
            ax[k].errorbar([float(t[4]) for t in pts], [t[6] for t in pts], bars, marker="os^v"[g % 4], capsize=3,
                           label=f"{case}, {medium} ({preset}, {min(t[8] for t in pts)} seed(s))")
            ax[k].set_xscale("log")
            ax[k].set_xlabel("stroke dt (s)")
            ax[k].set_title(q)
    ax[0].legend(fontsize=7)
    fig.suptitle("swimmer's extreme cases against the stroke's time step (mean over seeds, bars 2 se)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--case", choices=sorted(CASES))
    ap.add_argument("--preset", default="medium")
    ap.add_argument("--factors", default="1,2,4", help="dt/f for each f (1 = the preset's dt)")
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--root", default=None, help="run directories (keep them outside the work tree)")
    ap.add_argument("--beds", default=None, help="prepared beds (default <root>/beds)")
    ap.add_argument("--exe", default=os.path.join(ROOT, "build", "scenarios", "tellin-swimmer"))
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--out", default=DOCS, help="where timestep_runs.csv, timestep.csv and timestep.png go")
    ap.add_argument("--table", action="store_true", help="write the tables and the plot from the rows, run nothing")
    a = ap.parse_args()
    a.factors = [int(f) for f in a.factors.split(",")]
    if a.table:
        write_table(a)
        return 0
    if not a.case or not a.root:
        ap.error("--case and --root are needed to run (or --table)")
    a.beds = a.beds or os.path.join(a.root, "beds")
    return run_study(a)


if __name__ == "__main__":
    sys.exit(main())

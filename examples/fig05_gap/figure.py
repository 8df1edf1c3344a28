"""Figure 5a: net displacement per cycle dy/L against the gap S/d, with the
one-wing swimmer (S = infinity, a horizontal line), the inert mid-body and the
frictionless medium (paper section 3.2). Gaps are the paper's in mm
{0, 2.75, 5.5, 11, 22}; at a coarse preset S/d shrinks with them, and a gap the
container cannot hold is skipped and listed. Error bars: the cycle-to-cycle
spread (sample standard deviation, as the paper's) of cycles 2..n; the
standard error is in the CSV. Panel b: dy/L against dN_c (eq. 3.1: N_c at the
end of closing minus N_c at the end of opening of the same cycle, contacts
with |F| > F_c whose contact point lies in the 55 x 40 x 25 mm region of
interest centred on the hubs; F_c fixed per medium as the top 0.1 % of the
base case's prepared bed, the static start), with dy/L = alpha dN_c fitted
through the origin over the paper's cases (the gaps in mm, one wing, mid-body,
mu = 0: the headline alpha, which figure 9 subtracts) and, apart, over those
and the fixed-S/d gaps that are runs of their own; with each fit, the line
with an intercept (is it through the origin?) and Pearson's r. The region of
interest is 55 x 40 x 25 mm at every preset: a case whose wing tips reach
outside it at theta_o (x_tip = S/2 + L sin(theta_o) + C/2 > 27.5 mm) is
flagged in the CSV and values.csv, since its N_c misses the wings' ends.
Inset: the base case's N_c against theta in both strokes (probes every 5 deg,
cycles 2..n)."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

NUMBER = 5
TITLE = "dy/L against the gap S/d (a) and against dN_c (b)"
TOLERATES_MISSING = True  # a gap the preset's container cannot hold is skipped
SEEDED = True  # --seeds K: every case on K beds, pooled
FROM_RECORDS = True  # summaries and N_c at F_c only: drawn from case records too (scripts/case_records.py)
GAPS = ("geom_S0", "geom_S2.75", "geom_S5.5", "geom_S11", "geom_S22")
OTHERS = ("geom_one_wing", "geom_mid_body", "geom_mu0")
ROI_HALF_WIDTH = 27.5e-3  # the region of interest's half-size in x (analysis/strong_contacts.hpp roi_around)
WING_LENGTH, WING_THICKNESS, THETA_O_DEG = 15e-3, 1e-3, 80.0  # paper table 1


def cases(ctx):
    from figures import PROBES_DENSE
    # the base case probes every 5 deg for the inset (as figure 4 asks)
    out = [ctx.sweep_case(name, 5, PROBES_DENSE) if name == "geom_S11" else ctx.sweep_case(name, 5)
           for name in GAPS + OTHERS]
    return out + ctx.own_fixed_gap_runs(5)


def medium_of(name):
    return "mu0" if name == "geom_mu0" else "mu0.4"


def panel_a_cases(ctx):
    """Every case of panel a, each run once: the gaps in mm, the others, and
    the fixed-S/d gaps that are runs of their own (at a preset whose d makes
    S = k d one of the mm gaps, that case is the same run)."""
    return GAPS + OTHERS + tuple(name for name, _ in ctx.own_fixed_gap_cases())


def tip_reach(summary):
    """The wing tips' largest |x| from the hubs' midpoint, at theta_o (m): S/2 + L sin(theta_o) + C/2."""
    import math
    d = WING_LENGTH / float(summary["L_over_d"])
    return float(summary["S_over_d"]) * d / 2 + WING_LENGTH * math.sin(math.radians(THETA_O_DEG)) + WING_THICKNESS / 2


def roi_contains(summary):
    """Whether the region of interest holds the whole swimmer (the one-wing swimmer's reach is not computed: True)."""
    return summary.get("variant") == "one_wing" or tip_reach(summary) <= ROI_HALF_WIDTH


def alpha_fit(ctx, runs, paper_cases=True):
    """alpha of dy/L = alpha dN_c through the origin (means over cycles 2..n),
    its standard error, and the points [(case, dN_c, its stderr, dy/L, its
    stderr)]: over the paper's cases (GAPS + OTHERS: "all cases with varied
    swimmer geometry and friction", the headline) or, paper_cases=False, over
    every case of panel a (the fixed-S/d gaps too)."""
    from figures import fit_through_origin, medium_thresholds, pooled_stats, seed_runs
    f_c = medium_thresholds(runs)
    pts = []
    for name in (GAPS + OTHERS if paper_cases else panel_a_cases(ctx)):
        if name in runs and medium_of(name) in f_c:
            seeds = seed_runs(runs, name)
            dn, dn_se, _, _ = pooled_stats([r.delta_strong(f_c[medium_of(name)])[0] for r in seeds])
            dy, dy_se, _, _ = pooled_stats([r.summary["dy_over_L_per_cycle"] for r in seeds])
            pts.append((name, dn, dn_se, dy, dy_se))
    if len(pts) < 2:
        return float("nan"), float("nan"), pts
    a, se = fit_through_origin([p[1] for p in pts], [p[3] for p in pts])
    return a, se, pts


def case_stats(runs, name):
    """dy/L of a case over the cycles after the first of every seed: mean,
    standard error, cycle-to-cycle spread, number of cycles."""
    from figures import pooled_stats, seed_runs  # scripts/figures.py
    return pooled_stats([r.summary["dy_over_L_per_cycle"] for r in seed_runs(runs, name)])


def make(ctx, runs):
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4))
    rows, values, skipped = [], [], [n for n in GAPS + OTHERS if n not in runs]
    xs, ys, es = [], [], []
    for name in GAPS:
        if name in runs:
            m = runs[name].summary
            mean, se, spread, n = case_stats(runs, name)
            xs.append(m["S_over_d"]), ys.append(mean), es.append(spread)
            rows.append((name, m["variant"], m["S_over_d"], mean, se, spread, n))
    ax.errorbar(xs, ys, yerr=es, fmt="o-", capsize=3, label="two wings, mu = 0.4, the paper's S in mm")
    fx, fy, fe, fixed_skipped = [], [], [], []
    for k, name, _ in ctx.fixed_gap_cases():
        if name not in runs:
            fixed_skipped.append(f"S/d = {k:g} ({name})")
            continue
        m = runs[name].summary
        mean, se, spread, n = case_stats(runs, name)
        fx.append(m["S_over_d"]), fy.append(mean), fe.append(spread)
        rows.append((name + " (fixed S/d)", m["variant"], m["S_over_d"], mean, se, spread, n))
    if fx:
        ax.errorbar(fx, fy, yerr=fe, fmt="x--", color="C4", capsize=3, label="the paper's S/d (S = k d)")
        peak = max(range(len(fy)), key=lambda i: fy[i])
        values.append((5, "S_over_d_of_peak_fixed_S_over_d", ctx.preset, fx[peak], float("nan"), 6, "",
                       f"largest mean dy/L among the paper's S/d = {', '.join(f'{x:.3g}' for x in fx)} (S = k d)"))
    skipped += [s for s in fixed_skipped if s not in skipped]
    styles = {"geom_one_wing": ("one wing (S = inf)", "C1"), "geom_mid_body": ("inert mid-body", "C2"),
              "geom_mu0": ("mu = 0", "C3")}
    for name in OTHERS:
        if name not in runs:
            continue
        m = runs[name].summary
        mean, se, spread, n = case_stats(runs, name)
        label, color = styles[name]
        if name == "geom_one_wing":
            ax.axhline(mean, color=color, ls="--", label=label)
            ax.axhspan(mean - spread, mean + spread, color=color, alpha=0.15)
        else:
            ax.errorbar([m["S_over_d"]], [mean], yerr=[spread], fmt="s", color=color, capsize=3, label=label)
        rows.append((name, m["variant"], m["S_over_d"] if name != "geom_one_wing" else float("inf"), mean, se, spread, n))
    if ys:
        peak = max(range(len(ys)), key=lambda i: ys[i])
        values.append((5, "S_over_d_of_peak", ctx.preset, xs[peak], float("nan"), 6, "",
                       f"largest mean dy/L among S/d = {', '.join(f'{x:.3g}' for x in xs)} (paper: near S/d ~ 6)"))
    for name, q in (("geom_mid_body", "dy_over_L_mid_body"), ("geom_one_wing", "dy_over_L_one_wing"),
                    ("geom_mu0", "dy_over_L_frictionless_gap")):
        if name in runs:
            mean, se, _, _ = case_stats(runs, name)
            values.append((5, q, ctx.preset, mean, se, "", "", "paper: the mid-body raises dy/L, mu = 0 gives about 0"))
    ax.axhline(0, color="0.7", lw=0.5)
    # room above the points for the legend (it hid the mid-body's point)
    lo, hi = ax.get_ylim()
    ax.set_ylim(lo, hi + 0.35 * (hi - lo))
    ax.set_xlabel("S / d")
    ax.set_ylabel("dy / L per cycle")
    note = f"; skipped (container too small or failed): {', '.join(skipped)}" if skipped else ""
    ax.set_title(f"preset {ctx.preset}{note}", fontsize=7)
    ax.legend(fontsize=7, loc="upper left", ncol=2)
    panel_b(ctx, runs, bx, values)
    fig.tight_layout()
    ctx.save(fig, NUMBER)
    plt.close(fig)
    inside = {n: roi_contains(runs[n].summary) for n in runs}
    rows = [r + (int(inside.get(r[0].replace(" (fixed S/d)", ""), True)),) for r in rows]
    ctx.write_csv(NUMBER, ["case", "variant", "S_over_d", "dy_over_L_mean", "stderr", "spread", "cycles", "roi_holds_swimmer"],
                  rows + [(n, "skipped", float("nan"), float("nan"), float("nan"), float("nan"), 0, "") for n in skipped],
                  list(runs.values()))
    return values


def line_with_intercept(pts):
    """dy/L = a dN_c + b by least squares over the points: a, b, b's standard error, Pearson's r."""
    import math
    x, y = np.array([p[1] for p in pts], float), np.array([p[3] for p in pts], float)
    if len(x) < 3 or np.ptp(x) == 0:
        return (float("nan"),) * 4
    A = np.vstack([x, np.ones_like(x)]).T
    (a, b), *_ = np.linalg.lstsq(A, y, rcond=None)
    s2 = float(((y - a * x - b) ** 2).sum()) / (len(x) - 2)
    cov = s2 * np.linalg.inv(A.T @ A)
    return float(a), float(b), math.sqrt(float(cov[1, 1])), float(np.corrcoef(x, y)[0, 1])


def panel_b(ctx, runs, bx, values):
    from figures import medium_thresholds, threshold_rows
    alpha, se, pts = alpha_fit(ctx, runs)
    alpha_all, se_all, pts_all = alpha_fit(ctx, runs, paper_cases=False)
    for name, dn, dn_se, dy, dy_se in pts_all:
        fixed = name not in GAPS + OTHERS
        bx.errorbar([dn], [dy], xerr=[dn_se], yerr=[dy_se], fmt="s" if name == "geom_mu0" else "x" if fixed else "o",
                    capsize=2, color="C3" if name == "geom_mu0" else "C4" if fixed else "C0")
        bx.annotate(name.replace("geom_", ""), (dn, dy), fontsize=6, xytext=(3, 3), textcoords="offset points")
    if pts and alpha == alpha:
        xx = np.linspace(min(0, min(p[1] for p in pts)), max(p[1] for p in pts), 20)
        bx.plot(xx, alpha * xx, "--", color="0.4", label=f"paper's cases: alpha = {alpha:.3g} +/- {se:.2g}")
    if len(pts_all) > len(pts) and alpha_all == alpha_all:
        xx = np.linspace(min(0, min(p[1] for p in pts_all)), max(p[1] for p in pts_all), 20)
        bx.plot(xx, alpha_all * xx, ":", color="C4", label=f"with the fixed S/d: alpha = {alpha_all:.3g} +/- {se_all:.2g}")
    l_over_d = float(runs["geom_S11"].summary["L_over_d"]) if "geom_S11" in runs else float("nan")
    for tag, a, a_se, p, words in (("", alpha, se, pts, "the paper's cases (gaps in mm, one wing, mid-body, mu = 0)"),
                                   ("_with_fixed_S_over_d", alpha_all, se_all, pts_all,
                                    "the paper's cases and the fixed-S/d gaps")):
        slope, icept, icept_se, r = line_with_intercept(p)
        through = abs(icept) <= 2 * icept_se if icept_se == icept_se else False
        values.append((5, f"alpha{tag}", ctx.preset, a, a_se, 8.63e-6, "",
                       f"fit through the origin over {len(p)} cases: {words}" + (" (headline)" if not tag else "")))
        values.append((5, f"alpha_times_L_over_d_cubed{tag}", ctx.preset, a * l_over_d ** 3, a_se * l_over_d ** 3, 0.029,
                       "", f"alpha (L/d)^3 with L/d = {l_over_d:.3g} over {words} (paper: 8.63e-6 x 15^3 = 0.029 at L/d = 15)"))
        values.append((5, f"intercept{tag}", ctx.preset, icept, icept_se, 0, "",
                       f"dy/L = a dN_c + b over {words}: a = {slope:.3g}; "
                       + ("b within 2 se of 0 (through the origin)" if through else "b more than 2 se from 0 (not through the origin)")))
        values.append((5, f"pearson_r{tag}", ctx.preset, r, float("nan"), "", "", f"dy/L against dN_c over {words}"))
    for name, dn, dn_se, dy, dy_se in pts_all:
        values.append((5, f"dN_c_{name}", ctx.preset, dn, dn_se, "", "", "eq. (3.1), mean over cycles 2..n"
                       + ("" if roi_contains(runs[name].summary) else
                          f"; the wing tips reach {tip_reach(runs[name].summary) * 1e3:.1f} mm, outside the region of "
                          f"interest's {ROI_HALF_WIDTH * 1e3:g} mm: N_c misses the wings' ends")))
    bx.axhline(0, color="0.7", lw=0.5)
    bx.axvline(0, color="0.7", lw=0.5)
    bx.set_xlabel("dN_c")
    bx.set_ylabel("dy / L per cycle")
    bx.legend(fontsize=7, loc="lower right")
    f_c = medium_thresholds(runs)
    if "geom_S11" in runs and "mu0.4" in f_c:  # inset: N_c(theta), base case
        run = runs["geom_S11"]
        probes = run.probes()
        cycles = int(run.summary["cycles"])
        ins = bx.inset_axes([0.07, 0.62, 0.26, 0.34])  # clear of the points (S/d = 5.5 sat under a wider one)
        angles = sorted({k[2] for k in probes if k != "static"})
        for stroke, style in (("opening", "o-"), ("closing", "s--")):
            th, nc = [], []
            for a in angles:
                v = [probes[(k, stroke, a)].strong(f_c["mu0.4"]) for k in range(1, cycles) if (k, stroke, a) in probes]
                if v:
                    th.append(a), nc.append(sum(v) / len(v))
            ins.plot(th, nc, style, ms=2, lw=0.8, label=stroke)
        ins.set_xlabel("theta (deg)", fontsize=6)
        ins.set_ylabel("N_c", fontsize=6)
        ins.tick_params(labelsize=5)
        ins.legend(fontsize=5)
    values.extend(threshold_rows(5, ctx.preset, runs))

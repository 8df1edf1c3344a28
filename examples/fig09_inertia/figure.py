"""Figure 9: net displacement against the coasting ratio T_c/T for the inertia
sweep (fig07_retardation's cases) in both media (paper section 3.5). (a) dy/L
vs T_c/T; (b) dy/L - alpha dN_c vs T_c/T with alpha the fit of this preset's
figure 5b (dy/L = alpha dN_c over every case of its panel a) and dN_c
counted with each medium's fixed F_c, and eq. (3.3),
dy/L - alpha dN_c = -beta (T_c/T)^n, fitted over several ranges and readings
(fig09_fits.csv, FIT_RANGES x mixed cases x jamming readings): every point;
those past the plateau (T_c/T >= 4e-3); both cut at T_c/T <= 0.33, since the
paper says eq. (3.3) "should not be extrapolated to T_c/T = infinity" and
|dy/L| turns back down past 0.33 (the 9.53 and 29.78 g swimmers); each with
and without the two cases whose mass and period are both off the others'
(0.012 g at T = 0.05 s, 1370 g at T = 2 s); and with alpha dN_c subtracted
from both media (the paper: "after subtracting alpha dN_c from dy/L, the
frictional and frictionless results collapse") or from the frictional one
only. The headline (HEADLINE) is the paper's reading of the subtraction over
T_c/T <= 0.33 with every case: the range where the paper's relation is said
to hold, and no case left out for not fitting. T_c/T uses the paper's
P_s L = 2.91 N/m; the CSV also gives it with P_s = rho phi0 g H0 from the
bed's own phi0 and depth. Means over cycles 2..n, error bars the
cycle-to-cycle spread."""
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

NUMBER = 9
TITLE = "dy/L against T_c/T, and eq. (3.3) fitted after the jamming term"
TOLERATES_MISSING = True
SEEDED = True  # --seeds K: every case on K beds, pooled
FROM_RECORDS = True  # summaries and N_c at F_c only: drawn from case records too (scripts/case_records.py)
MEDIA = (("mu0.4", "mu = 0.4", "o", "C0"), ("mu0", "mu = 0", "^", "C3"))
PLATEAU_END = 4e-3  # the paper's transition (section 3.5)
TC_MAX = 0.33  # the dynamic case's T_c/T (0.327 with P_s L = 2.91 N/m); past it |dy/L| falls (the gaseous regime)
FIT_RANGES = (("all", 0.0, math.inf), ("past_plateau", PLATEAU_END, math.inf), ("to_0.33", 0.0, TC_MAX),
              ("past_plateau_to_0.33", PLATEAU_END, TC_MAX))
MIXED = ("m0.012_T0.05", "m1370_T2")  # mass and period both apart from the rest of the sweep
JAMMING = (("both", "alpha dN_c subtracted in both media (paper)"), ("frictional", "subtracted at mu = 0.4 only"))
HEADLINE = ("to_0.33", True, "both")  # (range, with the mixed cases, jamming reading)
PAPER_BETA, PAPER_N = 0.24, 0.44
RHO, G, L = 1050.0, 9.81, 15e-3


def cases(ctx):
    # the inertia sweep and every case of figure 5b's fit, so that alpha is the same whichever
    # figures are drawn with this one (the fixed-S/d gaps that are runs of their own too)
    fig5 = ctx.modules[5]
    names = ctx.modules[7].case_names() + list(fig5.GAPS + fig5.OTHERS)
    return [ctx.sweep_case(n, 5) for n in names] + ctx.own_fixed_gap_runs(5)


def eq33(x, beta, n):
    return -beta * np.power(x, n)


def fit_eq33(x, y):
    from scipy.optimize import curve_fit
    x, y = np.asarray(x, float), np.asarray(y, float)
    if len(x) < 3:
        return (float("nan"),) * 4
    try:
        p, cov = curve_fit(eq33, x, y, p0=(0.2, 0.5), maxfev=20000)
    except RuntimeError:
        return (float("nan"),) * 4
    e = np.sqrt(np.diag(cov))
    return float(p[0]), float(e[0]), float(p[1]), float(e[1])


def is_mixed(name):
    return any(name.endswith("_" + m) for m in MIXED)


def fit_table(points):
    """Eq. (3.3) over every FIT_RANGES x (with, without the MIXED cases) x
    JAMMING reading, both media together, and for the headline's range and
    cases each medium alone (does one curve hold both?). points: dicts with
    name, medium, x (T_c/T) and z_both, z_frictional (dy/L less the jamming
    term in that reading). Rows: (range, with_mixed, jamming, media, points,
    beta, beta_se, n, n_se, verdict words)."""
    rows = []

    def fit(rname, lo, hi, with_mixed, jam, media):
        pts = [(p["x"], p["z_" + jam]) for p in points if lo <= p["x"] <= hi and np.isfinite(p["z_" + jam])
               and (with_mixed or not is_mixed(p["name"])) and media in ("both", p["medium"])]
        beta, beta_se, n_exp, n_se = fit_eq33([q[0] for q in pts], [q[1] for q in pts])
        rows.append((rname, with_mixed, jam, media, len(pts), beta, beta_se, n_exp, n_se,
                     fit_verdict(beta, beta_se, n_exp, n_se)))

    for rname, lo, hi in FIT_RANGES:
        for with_mixed in (True, False):
            for jam, _ in JAMMING:
                fit(rname, lo, hi, with_mixed, jam, "both")
                if (rname, with_mixed, jam) == HEADLINE:
                    for tag, *_ in MEDIA:
                        fit(rname, lo, hi, with_mixed, jam, tag)
    return rows


def fit_verdict(beta, beta_se, n_exp, n_se):
    """Whether a fit agrees with the paper's beta = 0.24, n = 0.44: each within two standard errors."""
    if not all(np.isfinite([beta, beta_se, n_exp, n_se])):
        return "no fit"
    ok_n, ok_b = abs(n_exp - PAPER_N) <= 2 * n_se, abs(beta - PAPER_BETA) <= 2 * beta_se
    if ok_n and ok_b:
        return "reproduced (beta and n within 2 se)"
    if ok_n or ok_b:
        return f"partly ({'n' if ok_n else 'beta'} within 2 se; {'beta' if ok_n else 'n'} not)"
    return "not reproduced (beta and n more than 2 se off)"


def make(ctx, runs):
    from figures import DEPTH_MM, medium_thresholds, pooled_stats, seed_runs
    alpha, alpha_se, _ = ctx.modules[5].alpha_fit(ctx, runs)
    f_c = medium_thresholds(runs)
    depth = DEPTH_MM.get(ctx.preset, float("nan")) * 1e-3
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    rows, values, xs_all, ys_all, points = [], [], [], [], []
    for tag, label, marker, color in MEDIA:
        xs, ys, es, zs = [], [], [], []
        for n in ctx.modules[7].case_names():
            if not n.startswith(f"inertia_{tag}_") or n not in runs:
                continue
            m = runs[n].summary
            seeds = seed_runs(runs, n)
            dy, se, spread, _ = pooled_stats([r.summary["dy_over_L_per_cycle"] for r in seeds])
            dn = pooled_stats([r.delta_strong(f_c[tag])[0] for r in seeds])[0] if tag in f_c else float("nan")
            x = float(m["Tc_over_T"])
            x_bed = x * 2.91 / (RHO * float(m["phi0"]) * G * depth * L)
            z = dy - alpha * dn if not math.isnan(alpha) else float("nan")
            points.append({"name": n, "medium": tag, "x": x, "z_both": z, "z_frictional": z if tag == "mu0.4" else dy})
            xs.append(x), ys.append(dy), es.append(spread), zs.append(z)
            rows.append((n, tag, x, x_bed, dy, se, spread, dn, z))
        ax[0].errorbar(xs, ys, yerr=[0.0 if math.isnan(e) else e for e in es], fmt=marker, color=color, capsize=2,
                       label=label)
        shown = [(x, abs(z)) for x, z in zip(xs, zs) if np.isfinite(z) and z != 0]
        if shown:
            ax[1].plot([p[0] for p in shown], [p[1] for p in shown], marker, color=color, label=label + " (|value|)")
        xs_all += xs
        ys_all += zs
    table = fit_table(points)
    bounds = {name: (lo, hi) for name, lo, hi in FIT_RANGES}
    for rname, with_mixed, jam, media, count, beta, beta_se, n_exp, n_se, verdict in table:
        tag = f"{rname}_{'with' if with_mixed else 'without'}_mixed_{jam}" + ("" if media == "both" else f"_{media}_only")
        lo, hi = bounds[rname]
        note = (f"eq. (3.3) over {count} points with {lo:g} <= T_c/T <= {hi:g}, "
                f"{'with' if with_mixed else 'without'} the mixed cases, jamming term {jam}"
                + ("" if media == "both" else f", {media} alone") + f": {verdict}"
                + (" (headline)" if (rname, with_mixed, jam) == HEADLINE and media == "both" else ""))
        values.append((9, f"beta_{tag}", ctx.preset, beta, beta_se, PAPER_BETA, "", note))
        values.append((9, f"n_{tag}", ctx.preset, n_exp, n_se, PAPER_N, "", note))
        if jam == "both" and with_mixed and media == "both" and rname in ("all", "to_0.33") and np.isfinite(beta):
            xx = np.geomspace(max(lo, min(p["x"] for p in points)), min(hi, max(p["x"] for p in points)), 50)
            ax[1].plot(xx, beta * xx ** n_exp, "--" if rname == "all" else ":", color="0.3",
                       label=f"eq. 3.3 ({rname}): beta = {beta:.2g}, n = {n_exp:.2g}")
    ctx.write_csv(NUMBER, ["range", "with_mixed_cases", "jamming_subtracted", "media", "points", "beta", "beta_se", "n",
                           "n_se", "verdict"], table, list(runs.values()), "_fits")
    for a in ax:
        a.set_xscale("log")
        a.set_xlabel("T_c / T  (P_s L = 2.91 N/m)")
        a.legend(fontsize=7)
    ax[0].axhline(0, color="0.7", lw=0.5)
    ax[0].axvline(PLATEAU_END, color="0.8", lw=0.5, ls=":")
    ax[0].set_ylabel("dy / L per cycle")
    if ax[1].lines:
        ax[1].set_yscale("log")
    ax[1].set_ylabel(f"|dy/L - alpha dN_c|, alpha = {alpha:.3g}")
    fig.suptitle(f"figure 9, preset {ctx.preset}", fontsize=9)
    fig.tight_layout()
    ctx.save(fig, NUMBER)
    plt.close(fig)
    ctx.write_csv(NUMBER, ["case", "medium", "Tc_over_T", "Tc_over_T_bed_Ps", "dy_over_L", "stderr", "spread", "dN_c",
                           "dy_over_L_minus_alpha_dN_c"], rows, list(runs.values()))
    return values

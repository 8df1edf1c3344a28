"""Figure 9: net displacement against the coasting ratio T_c/T for the inertia
sweep (fig07_retardation's cases) in both media (paper section 3.5). (a) dy/L
vs T_c/T; (b) dy/L - alpha dN_c vs T_c/T with alpha the fit of this preset's
figure 5b (dy/L = alpha dN_c over every case of its panel a) and dN_c
counted with each medium's fixed F_c, and eq. (3.3),
dy/L - alpha dN_c = -beta (T_c/T)^n, fitted to every point and to those past
the plateau (T_c/T >= 4e-3). T_c/T uses the paper's P_s L = 2.91 N/m; the CSV
also gives it with P_s = rho phi0 g H0 from the bed's own phi0 and depth.
Means over cycles 2..n, error bars the cycle-to-cycle spread."""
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


def make(ctx, runs):
    from figures import medium_thresholds, pooled_stats, seed_runs
    alpha, alpha_se, _ = ctx.modules[5].alpha_fit(ctx, runs)
    f_c = medium_thresholds(runs)
    depth = {"small": 26e-3, "tiny": 22.5e-3, "medium": 32.5e-3, "full": 32.5e-3, "ci": 18e-3}.get(ctx.preset, float("nan"))
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    rows, values, xs_all, ys_all = [], [], [], []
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
            xs.append(x), ys.append(dy), es.append(spread), zs.append(z)
            rows.append((n, tag, x, x_bed, dy, se, spread, dn, z))
        ax[0].errorbar(xs, ys, yerr=[0.0 if math.isnan(e) else e for e in es], fmt=marker, color=color, capsize=2,
                       label=label)
        shown = [(x, abs(z)) for x, z in zip(xs, zs) if np.isfinite(z) and z != 0]
        if shown:
            ax[1].plot([p[0] for p in shown], [p[1] for p in shown], marker, color=color, label=label + " (|value|)")
        xs_all += xs
        ys_all += zs
    ok = [(x, y) for x, y in zip(xs_all, ys_all) if not math.isnan(y)]
    for which, pts in (("all", ok), ("past_plateau", [(x, y) for x, y in ok if x >= PLATEAU_END])):
        beta, beta_se, n_exp, n_se = fit_eq33([p[0] for p in pts], [p[1] for p in pts])
        values.append((9, f"beta_{which}", ctx.preset, beta, beta_se, 0.24, "", f"eq. (3.3) fitted to {len(pts)} points ({which})"))
        values.append((9, f"n_{which}", ctx.preset, n_exp, n_se, 0.44, "", f"eq. (3.3) fitted to {len(pts)} points ({which})"))
        if not math.isnan(beta):
            xx = np.geomspace(min(p[0] for p in pts), max(p[0] for p in pts), 50)
            ax[1].plot(xx, beta * xx ** n_exp, "--" if which == "all" else ":", color="0.3",
                       label=f"eq. 3.3 ({which}): beta = {beta:.2g}, n = {n_exp:.2g}")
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

"""Figure 12: is dy/L linear in the strong-contact asymmetry whatever the
threshold? (paper appendix). For the frictional geometry cases (the gap
sweep in mm and, where they are runs of their own, at the paper's S/d; one
wing; mid-body), dN_c (eq. 3.1) and d(N_c/N_ROI) with per-probe
thresholds F_c = k <F> (k = 1, 2, 5) and F_c = S^-1(q) (q = 5e-4, 1e-3,
2e-3) of that instant's system-wide distribution, against dy/L; each with a
straight-line fit dy/L = a x + b. A relation is called linear here when
Pearson's r >= 0.8 and the slope exceeds twice its standard error; the paper
finds it for k = 5 and every q, not for k = 1, 2. Means over cycles 2..n."""
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

NUMBER = 12
TITLE = "robustness of the dN_c - dy/L relation to the threshold"
TOLERATES_MISSING = True
NAMES = ("geom_S0", "geom_S2.75", "geom_S5.5", "geom_S11", "geom_S22", "geom_one_wing", "geom_mid_body")
RULES = (("k=1", "mean", 1.0), ("k=2", "mean", 2.0), ("k=5", "mean", 5.0),
         ("q=5e-4", "quantile", 5e-4), ("q=1e-3", "quantile", 1e-3), ("q=2e-3", "quantile", 2e-3))


def cases(ctx):
    return [ctx.sweep_case(name, 5) for name in NAMES] + ctx.own_fixed_gap_runs(5)


def rule_threshold(kind, value):
    from figures import top_fraction_threshold
    if kind == "mean":
        return lambda p: value * float(p.force.mean())
    return lambda p: top_fraction_threshold(p.force, value)


def line_fit(x, y):
    x, y = np.asarray(x, float), np.asarray(y, float)
    if len(x) < 3 or np.ptp(x) == 0:
        return float("nan"), float("nan"), float("nan"), float("nan")
    A = np.vstack([x, np.ones_like(x)]).T
    (a, b), res, *_ = np.linalg.lstsq(A, y, rcond=None)
    resid = y - (a * x + b)
    se = math.sqrt(float((resid ** 2).sum()) / (len(x) - 2) / float(((x - x.mean()) ** 2).sum()))
    r = float(np.corrcoef(x, y)[0, 1])
    return float(a), float(b), se, r


def make(ctx, runs):
    from figures import mean_stderr
    names = [n for n in list(NAMES) + [n for n, _ in ctx.own_fixed_gap_cases()] if n in runs]
    fig, ax = plt.subplots(2, 6, figsize=(18, 6))
    rows, values = [], []
    dy = {n: mean_stderr(runs[n].summary["dy_over_L_per_cycle"]) for n in names}
    for col, (label, kind, v) in enumerate(RULES):
        th = rule_threshold(kind, v)
        for r, (what, idx) in enumerate((("dN_c", 0), ("d(N_c/N_ROI)", 1))):
            xs, ys = [], []
            for n in names:
                d = runs[n].delta_strong(None, th)[idx]
                m, se = mean_stderr(d)
                xs.append(m), ys.append(dy[n][0])
                rows.append((label, what, n, m, se, dy[n][0], dy[n][1]))
            a, b, se_a, pr = line_fit(xs, ys)
            holds = (not math.isnan(pr)) and pr >= 0.8 and abs(a) > 2 * se_a
            ax[r, col].plot(xs, ys, "o")
            if not math.isnan(a):
                xx = np.linspace(min(xs), max(xs), 10)
                ax[r, col].plot(xx, a * xx + b, "--", color="0.4")
            ax[r, col].set_title(f"{label}: r = {pr:.2f}, {'linear' if holds else 'no linear relation'}", fontsize=7)
            ax[r, col].set_xlabel(what)
            ax[r, col].set_ylabel("dy/L")
            values.append((12, f"pearson_r_{what}_{label}", ctx.preset, pr, float("nan"), "", "",
                           f"dy/L = a x + b over {len(xs)} geometry cases: a = {a:.3g} +/- {se_a:.2g}; "
                           f"{'holds' if holds else 'does not hold'} (r >= 0.8 and |a| > 2 se); paper: holds for k = 5 and all q, not k = 1, 2"))
    fig.suptitle(f"figure 12, preset {ctx.preset}: per-probe thresholds, means over cycles 2..n", fontsize=9)
    fig.tight_layout()
    ctx.save(fig, NUMBER)
    plt.close(fig)
    ctx.write_csv(NUMBER, ["threshold", "quantity", "case", "mean", "stderr", "dy_over_L", "dy_stderr"], rows,
                  [runs[n] for n in names])
    return values

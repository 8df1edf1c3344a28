"""Figure 12: is dy/L linear in the strong-contact asymmetry whatever the
threshold? (paper appendix). For the geometry cases of figure 5b's fit (the
gap sweep in mm and, where they are runs of their own, at the paper's S/d;
one wing; mid-body; mu = 0), dN_c (eq. 3.1) and d(N_c/N_ROI) against dy/L,
each with a straight-line fit dy/L = a x + b, for two readings of the
thresholds, since the paper does not say at which instant S^-1(q) is taken:
  per probe (fig12.png): F_c = k <F> (k = 1, 2, 5) and F_c = S^-1(q)
    (q = 5e-4, 1e-3, 2e-3) of that instant's system-wide distribution, which
    caps N_c at q times all contacts;
  per medium (fig12_medium.png): S^-1(q) taken once per medium from its base
    case's static bed, as F_c is (q = 1e-3 is then figure 5's F_c, and its
    dN_c figure 5's).
A relation is called linear here when Pearson's r >= 0.8 and the slope
exceeds twice its standard error; the paper finds it for k = 5 and every q,
not for k = 1, 2. Means over cycles 2..n. Version-3 case records hold every
count (scripts/case_records.py), so the figure is drawn from them too."""
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

NUMBER = 12
TITLE = "robustness of the dN_c - dy/L relation to the threshold"
TOLERATES_MISSING = True
FROM_RECORDS = True  # from version-3 records (RECORD_NEEDS) or run directories
RECORD_NEEDS = ("probes_v3",)
NAMES = ("geom_S0", "geom_S2.75", "geom_S5.5", "geom_S11", "geom_S22", "geom_one_wing", "geom_mid_body", "geom_mu0")
RULES = (("k=1", "mean", 1.0), ("k=2", "mean", 2.0), ("k=5", "mean", 5.0),
         ("q=5e-4", "quantile", 5e-4), ("q=1e-3", "quantile", 1e-3), ("q=2e-3", "quantile", 2e-3))
MEDIUM_RULES = (("q=5e-4", 5e-4), ("q=1e-3", 1e-3), ("q=2e-3", 2e-3))


def cases(ctx):
    return [ctx.sweep_case(name, 5) for name in NAMES] + ctx.own_fixed_gap_runs(5)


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


def medium_of(name):
    return "mu0" if name == "geom_mu0" else "mu0.4"


def holds(pr, a, se_a):
    return (not math.isnan(pr)) and pr >= 0.8 and abs(a) > 2 * se_a


def panels(ctx, runs, names, readings, reading_name, suffix):
    """One figure of 2 x len(readings) panels: dN_c and d(N_c/N_ROI) against dy/L
    for each reading (label, {medium: rule}). Returns (CSV rows, values rows)."""
    from figures import mean_stderr
    fig, ax = plt.subplots(2, len(readings), figsize=(3 * len(readings), 6), squeeze=False)
    rows, values = [], []
    dy = {n: mean_stderr(runs[n].summary["dy_over_L_per_cycle"]) for n in names}
    for col, (label, rule_of) in enumerate(readings):
        for r, (what, idx) in enumerate((("dN_c", 0), ("d(N_c/N_ROI)", 1))):
            xs, ys, used = [], [], []
            for n in names:
                rule = rule_of.get(medium_of(n))
                if rule is None:
                    continue
                d = runs[n].delta_strong(None, rule=rule)[idx]
                m, se = mean_stderr(d)
                xs.append(m), ys.append(dy[n][0]), used.append(n)
                rows.append((label, what, n, m, se, dy[n][0], dy[n][1]))
            a, b, se_a, pr = line_fit(xs, ys)
            ok = holds(pr, a, se_a)
            ax[r, col].plot(xs, ys, "o")
            if not math.isnan(a):
                xx = np.linspace(min(xs), max(xs), 10)
                ax[r, col].plot(xx, a * xx + b, "--", color="0.4")
            ax[r, col].set_title(f"{label}: r = {pr:.2f}, {'linear' if ok else 'no linear relation'}", fontsize=7)
            ax[r, col].set_xlabel(what)
            ax[r, col].set_ylabel("dy/L")
            values.append((12, f"pearson_r_{what}_{label}{suffix}", ctx.preset, pr, float("nan"), "", "",
                           f"{reading_name}: dy/L = a x + b over {len(xs)} geometry cases: a = {a:.3g} +/- {se_a:.2g}; "
                           f"{'holds' if ok else 'does not hold'} (r >= 0.8 and |a| > 2 se); paper: holds for k = 5 "
                           "and all q, not k = 1, 2"))
    fig.suptitle(f"figure 12, preset {ctx.preset}: {reading_name}, means over cycles 2..n", fontsize=9)
    fig.tight_layout()
    ctx.save(fig, NUMBER, suffix)
    plt.close(fig)
    return rows, values


def make(ctx, runs):
    from figures import medium_q_thresholds
    names = [n for n in list(NAMES) + [n for n, _ in ctx.own_fixed_gap_cases()] if n in runs]
    per_probe = [(label, {"mu0.4": (kind, v), "mu0": (kind, v)}) for label, kind, v in RULES]
    rows, values = panels(ctx, runs, names, per_probe, "thresholds of each probe", "")
    ctx.write_csv(NUMBER, ["threshold", "quantity", "case", "mean", "stderr", "dy_over_L", "dy_stderr"], rows,
                  [runs[n] for n in names])
    medium = medium_q_thresholds(runs)
    per_medium = [(label, {m: ("fixed", qs[q]) for m, qs in medium.items() if qs.get(q) is not None})
                  for label, q in MEDIUM_RULES]
    rows, more = panels(ctx, runs, names, per_medium, "S^-1(q) once per medium (its base case's static bed)", "_medium")
    ctx.write_csv(NUMBER, ["threshold", "quantity", "case", "mean", "stderr", "dy_over_L", "dy_stderr"], rows,
                  [runs[n] for n in names], "_medium")
    for m, qs in medium.items():
        for q, f in qs.items():
            values.append((12, f"S_inverse_{q:g}_{m}_of_medium", ctx.preset, float("nan") if f is None else f * 1e3,
                           float("nan"), "", "mN", "S^-1(q) of the base case's static bed (the per-medium thresholds)"))
    return values + more

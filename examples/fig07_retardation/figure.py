"""Figure 7: the asymmetry of the retardation between the strokes against the
coasting ratio T_c/T, for the inertia sweep (m_s = 0.60 g at T = 2 ... 0.05 s,
T = 0.05 s at m_s = 0.012 ... 29.78 g, and m_s = 1370 g at T = 2 s) in the
frictional (mu = 0.4) and frictionless media (paper section 3.4): (a)
|dy_R^c| - |dy_R^o|, (b) dt_R^c - dt_R^o. Each point is the mean over the
cycles after the first (each case runs a 0.25 T tail, so every closing stroke
has its retardation), error bars the cycle-to-cycle spread. T_c/T uses the
paper's P_s L = 2.91 N/m. (c) dN_c (eq. 3.1) against T_c/T, counted with each
medium's fixed F_c (the top 0.1 % of its base case's prepared bed, so the base
cases geom_S11 and geom_mu0 run too)."""
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

NUMBER = 7
TITLE = "retardation asymmetry and dN_c against T_c/T (a-c)"
TOLERATES_MISSING = True
FROM_RECORDS = True  # summaries, N_c at F_c and the retardations: drawn from case records too (scripts/case_records.py)
RECORD_NEEDS = ("retardations",)  # a record without them (version 1) does not stand in for the run
MEDIA = (("mu0.4", "mu = 0.4", "o", "C0"), ("mu0", "mu = 0", "^", "C3"))


def case_names():
    names = []
    for tag, _, _, _ in MEDIA:
        names += [f"inertia_{tag}_m0.60_T{T:g}" for T in (2, 1, 0.5, 0.2, 0.1, 0.05)]
        names += [f"inertia_{tag}_m{m:g}_T0.05" for m in (0.012, 1.19, 2.38, 9.53, 29.78)]
        names.append(f"inertia_{tag}_m1370_T2")
    return names


def cases(ctx):
    from figures import BASE_OF_MEDIUM
    # at least 5 cycles at small (issue 19); the base cases fix F_c
    return [ctx.sweep_case(name, 5) for name in case_names() + list(BASE_OF_MEDIUM.values())]


def mean_spread(v):
    v = v[1:] if len(v) > 1 else v
    if not v:
        return float("nan"), float("nan")
    m = sum(v) / len(v)
    return m, (math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1)) if len(v) > 1 else float("nan"))


def asymmetry(ret):
    """Per cycle k: |dy_R^c| - |dy_R^o| and dt_R^c - dt_R^o (both found)."""
    by = {}
    for q in ret:
        if q["found"] == "1":
            by.setdefault(int(q["cycle"]), {})[q["stroke"]] = (float(q["dt_R_over_T"]), float(q["dy_R_over_L"]))
    dy, dt = [], []
    for k in sorted(by):
        if "opening" in by[k] and "closing" in by[k]:
            (to, yo), (tc, yc) = by[k]["opening"], by[k]["closing"]
            dy.append(abs(yc) - abs(yo))
            dt.append(tc - to)
    return dy, dt


def make(ctx, runs):
    from figures import medium_thresholds
    f_c = medium_thresholds(runs)
    fig, ax = plt.subplots(1, 3, figsize=(15, 3.8))
    rows, values = [], []
    for tag, label, marker, color in MEDIA:
        pts = []
        for name in case_names():
            if tag not in name.split("_")[1:2] or name not in runs:
                continue
            r = runs[name]
            dy, dt = asymmetry(ctx.retardations(r))
            (mdy, sdy), (mdt, sdt) = mean_spread(dy), mean_spread(dt)
            dn = r.delta_strong(f_c[tag])[0] if tag in f_c else []
            mdn, sdn = mean_spread(dn)
            pts.append((r.summary["Tc_over_T"], mdy, sdy, mdt, sdt, mdn, sdn))
            se = lambda spread, n: spread / math.sqrt(n) if n > 1 else float("nan")  # noqa: E731
            n_dy, n_dn = max(0, len(dy) - 1), max(0, len(dn) - 1)
            rows.append((name, tag, r.summary["Tc_over_T"], mdy, se(sdy, n_dy), sdy, mdt, se(sdt, n_dy), sdt, mdn,
                         se(sdn, n_dn), sdn, len(dy)))
        pts.sort()
        if pts:
            x = [p[0] for p in pts]
            bar = lambda k: [0.0 if math.isnan(p[k]) else p[k] for p in pts]  # noqa: E731  (no spread from one cycle)
            ax[0].errorbar(x, [p[1] for p in pts], yerr=bar(2), fmt=marker, color=color, capsize=2, label=label)
            ax[1].errorbar(x, [p[3] for p in pts], yerr=bar(4), fmt=marker, color=color, capsize=2, label=label)
            ax[2].errorbar(x, [p[5] for p in pts], yerr=bar(6), fmt=marker, color=color, capsize=2, label=label)
            hi = max(pts)
            values.append((7, f"dy_R_asymmetry_at_max_Tc_over_T_{tag}", ctx.preset, hi[1], float("nan"), "", "L",
                           f"|dy_R^c| - |dy_R^o| at T_c/T = {hi[0]:.3g}; paper: grows with T_c/T (linear for mu = 0, "
                           "saturating for mu = 0.4)"))
            values.append((7, f"dt_R_asymmetry_at_max_Tc_over_T_{tag}", ctx.preset, hi[3], float("nan"), "", "T",
                           f"dt_R^c - dt_R^o at T_c/T = {hi[0]:.3g}; paper: > 0 and growing with T_c/T"))
    for a, yl in zip(ax, ("|dy_R^c| - |dy_R^o|  (L)", "dt_R^c - dt_R^o  (T)", "dN_c (fixed F_c per medium)")):
        a.set_xscale("log")
        a.set_xlabel("T_c / T")
        a.set_ylabel(yl)
        a.axhline(0, color="0.7", lw=0.5)
        a.legend(fontsize=7)
    missing = [n for n in case_names() if n not in runs]
    if missing:
        ax[0].set_title(f"preset {ctx.preset}; not run: {len(missing)} cases (see CSV)", fontsize=7)
    fig.tight_layout()
    ctx.save(fig, NUMBER)
    plt.close(fig)
    ctx.write_csv(NUMBER, ["case", "medium", "Tc_over_T", "dyR_asym_over_L", "dyR_stderr", "dyR_spread", "dtR_asym_over_T",
                           "dtR_stderr", "dtR_spread", "dN_c", "dN_c_stderr", "dN_c_spread", "cycles"],
                  rows + [(n, "not run") + (float("nan"),) * 10 + (0,) for n in missing],
                  [runs[n] for n in case_names() if n in runs])
    return values

"""Figure 8 (panels b-e): the frictionless medium at T_c/T = 5.16e-5 (m_s =
0.60 g, T = 2 s) and 0.33 (2.38 g, 0.05 s), paper section 3.4. (b) y/L vs t/T;
(c) the mobilised mass (particles faster than 0.33 omega L) and (d) their
momentum sum m |v| against theta in both strokes, from contact probes every
5 deg, averaged over the cycles after the first; (e) the swimmer's F_y
against theta from the time series, binned every 2.5 deg. The paper's
asymmetry, "peaks following the opening stroke being larger in magnitude
compared to those following the closing stroke", is measured as it reads
(reversal_asymmetry): per cycle after the first, the largest mobilised mass,
sum m |v| (probes) and |F_y| (series) within T/4 after the wing reversal at
theta_o (the opening stroke's end) over the same after the one at theta_c;
one is called larger only where the mean ratio differs from 1 by more than
two standard errors over the cycles. Panel a
(fig08_a.png): the top 0.1 % contact forces and the particles faster than
0.33 omega L at t/T = k, k + 0.02, k + 0.5, k + 0.52 for k = cycles - 1."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

NUMBER = 8
TITLE = "frictionless medium, quasi-static vs dynamic: renderings, mobilised mass, momentum, F_y (a-e)"
CASES = (("inertia_mu0_m0.60_T2", "T_c/T = 5.2e-5 (0.60 g, T = 2 s)", "C0"),
         ("inertia_mu0_m2.38_T0.05", "T_c/T = 0.33 (2.38 g, T = 0.05 s)", "C3"))
L = 15e-3
# theta at t/T = k + 0.02 and k + 0.52: theta_c + 0.04 (theta_o - theta_c), theta_o - 0.04 (theta_o - theta_c)
PANEL_A_ANGLES = (20, 22.4, 77.6, 80)


def cases(ctx):
    from figures import PROBES_DENSE
    # panel a: t/T = k (theta_c), k + 0.02, k + 0.5 (theta_o), k + 0.52 for k = cycles - 1
    return [ctx.sweep_case(name, 5, PROBES_DENSE, snapshots=PANEL_A_ANGLES, snapshot_cycles=2) for name, _, _ in CASES]


WINDOW = 0.25  # of T after a reversal


def after_reversal_peaks(run):
    """{quantity: {stroke that ended: [largest value within WINDOW T after that reversal, per cycle k >= 1]}}
    for the mobilised mass and momentum (the probes whose time falls in the window) and |F_y| (the series,
    figures.reversal_force_peaks); a cycle is kept where both reversals have a value."""
    from figures import reversal_force_peaks
    T = float(run.summary["period"])
    cycles = int(run.summary["cycles"])
    probes = [p for k, p in run.probes().items() if k != "static"]
    fy = {(int(q["cycle"]), q["stroke"]): float(q["max_abs_Fy"]) for q in reversal_force_peaks(run)}
    out = {"mass": {"opening": [], "closing": []}, "momentum": {"opening": [], "closing": []},
           "Fy": {"opening": [], "closing": []}}
    for k in range(1, cycles):
        got = {}
        for stroke, t_rev in (("opening", (k + 0.5) * T), ("closing", (k + 1.0) * T)):
            inside = [p for p in probes if t_rev - 1e-6 * T <= p.time <= t_rev + (WINDOW + 1e-6) * T]
            for key in ("mass", "momentum"):
                got[(key, stroke)] = max((p.mobilised[key] for p in inside), default=None)
            got[("Fy", stroke)] = fy.get((k, stroke))
        for key in out:
            if got[(key, "opening")] is not None and got[(key, "closing")] is not None:
                for stroke in ("opening", "closing"):
                    out[key][stroke].append(got[(key, stroke)])
    return out


def reversal_asymmetry(after_opening, after_closing):
    """Mean and standard error over cycles of after_opening / after_closing, and
    the verdict: larger after opening (ratio - 1 > 2 se), after closing (1 - ratio > 2 se) or neither."""
    import math
    r = [o / c for o, c in zip(after_opening, after_closing) if c > 0]
    if len(r) < 2:
        return float("nan"), float("nan"), "too few cycles"
    m = sum(r) / len(r)
    se = math.sqrt(sum((x - m) ** 2 for x in r) / (len(r) - 1) / len(r))
    if m - 1 > 2 * se:
        return m, se, "larger after the opening stroke"
    if 1 - m > 2 * se:
        return m, se, "larger after the closing stroke"
    return m, se, "no difference beyond 2 se"


def make(ctx, runs):
    from figures import mean_stderr
    fig, ax = plt.subplots(1, 4, figsize=(16, 3.8))
    rows, values = [], []
    for name, label, color in CASES:
        run = runs[name]
        s = run.series()
        T = float(run.summary["period"])
        ax[0].plot(s["t"] / T, (s["y"] - s["y"][0]) / L, color=color, label=label)
        probes = run.probes()
        cycles = int(run.summary["cycles"])
        angles = sorted({k[2] for k in probes if k != "static"})
        for stroke, ls in (("opening", "-o"), ("closing", "--s")):
            for col, key in ((1, "mass"), (2, "momentum")):
                th, mean = [], []
                for a in angles:
                    v = [probes[(k, stroke, a)].mobilised[key] for k in range(1, cycles) if (k, stroke, a) in probes]
                    if v:
                        m, se = mean_stderr(v, skip_first=False)
                        th.append(a), mean.append(m)
                        rows.append((name, key, stroke, a, m, se, len(v)))
                ax[col].plot(th, mean, ls, color=color, ms=3, label=f"{label}, {stroke}")
            sel = (s["t"] >= T) & ((s["opening"] > 0.5) == (stroke == "opening"))
            edges = np.arange(20, 80.0 + 1e-9, 2.5)
            idx = np.digitize(s["theta_deg"][sel], edges) - 1
            c, m = [], []
            for b in range(len(edges) - 1):
                v = s["Fy_total"][sel][idx == b]
                if len(v):
                    c.append(0.5 * (edges[b] + edges[b + 1])), m.append(v.mean())
                    rows.append((name, "Fy_total", stroke, c[-1], m[-1], float("nan"), len(v)))
            ax[3].plot(c, np.array(m) * 1e3, ls[:-1] if len(ls) > 2 else ls, color=color, label=f"{label}, {stroke}")
        after = after_reversal_peaks(run)
        for key, words in (("mass", "mobilised mass"), ("momentum", "mobilised sum m |v|"), ("Fy", "|F_y|")):
            m, se, verdict = reversal_asymmetry(after[key]["opening"], after[key]["closing"])
            for stroke in ("opening", "closing"):
                mean, mse = mean_stderr(after[key][stroke], skip_first=False)
                rows.append((name, f"after_reversal_{key}", stroke, float("nan"), mean, mse, len(after[key][stroke])))
            values.append((8, f"after_reversal_{key}_opening_over_closing_{name}", ctx.preset, m, se, "", "",
                           f"largest {words} within T/4 after the reversal at theta_o / after the one at theta_c, "
                           f"mean over {len(after[key]['opening'])} cycles after the first: {verdict} (paper, dynamic "
                           "case: peaks following the opening stroke larger)"))
    ax[0].set_xlabel("t / T"), ax[0].set_ylabel("y / L")
    for col, yl in ((1, "mobilised mass (kg)"), (2, "sum m |v| (kg m/s)"), (3, "swimmer F_y (mN)")):
        ax[col].set_xlabel("theta (deg)"), ax[col].set_ylabel(yl)
    for a in ax:
        a.legend(fontsize=6)
    fig.suptitle(f"figure 8 b-e, mu = 0, preset {ctx.preset}", fontsize=9)
    fig.tight_layout()
    ctx.save(fig, NUMBER)
    plt.close(fig)
    ctx.write_csv(NUMBER, ["case", "quantity", "stroke", "theta_deg", "mean", "stderr", "samples"], rows,
                  [runs[n] for n, _, _ in CASES])
    return values + panel_a(ctx, runs)


def panel_a(ctx, runs):
    import math
    import os
    from figures import draw_network, read_snapshot
    fig = plt.figure(figsize=(15, 7))
    rows = []
    for r, (name, label, _) in enumerate(CASES):
        run = runs[name]
        k = int(run.summary["cycles"]) - 1
        T = float(run.summary["period"])
        omega_l = 2 * math.radians(60) / T * L
        # t/T = k: theta_c, the end of closing of cycle k - 1; k + 0.02: 22.4 deg opening; k + 0.5: theta_o; k + 0.52: 77.6 closing
        for c, (fname, when) in enumerate(((f"snap_c{k - 1}_closing_20deg.h5", "k"), (f"snap_c{k}_opening_22.4deg.h5", "k + 0.02"),
                                           (f"snap_c{k}_opening_80deg.h5", "k + 0.5"), (f"snap_c{k}_closing_77.6deg.h5", "k + 0.52"))):
            ax = fig.add_subplot(2, 4, 4 * r + c + 1, projection="3d")
            path = os.path.join(run.dir, fname)
            if not os.path.exists(path):
                ax.set_title(f"{fname}: missing", fontsize=7)
                continue
            f_top, n_strong, n_fast = draw_network(ax, read_snapshot(path), omega_l)
            ax.set_title(f"{label}\nt/T = {when}: {n_fast} fast, {n_strong} > {f_top * 1e3:.2f} mN", fontsize=7)
            rows.append((name, when, f_top, n_strong, n_fast))
    fig.suptitle(f"figure 8a, mu = 0, preset {ctx.preset}: top 0.1 % forces (red), particles faster than 0.33 omega L (blue)",
                 fontsize=9)
    fig.tight_layout()
    ctx.save(fig, NUMBER, "_a")
    plt.close(fig)
    ctx.write_csv(NUMBER, ["case", "t_over_T", "top_0.1pct_force_N", "strong_contacts", "fast_particles"], rows,
                  [runs[n] for n, _, _ in CASES], "_a")
    return []

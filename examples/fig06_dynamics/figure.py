"""Figure 6: a quasi-static case (m_s = 0.60 g, T = 2 s) against a dynamic one
(m_s = 2.38 g, T = 0.05 s), paper section 3.4: (a) y/L vs t/T, (b) the
displacement within one cycle vs t/T with the wing reversals and the swimmer's
own reversals (retardation dt_R, dy_R after each stroke), (c) the
displacement within that cycle vs theta. The retardations come from the C++
driver fig06_reversal (analysis/kinematics.hpp); every case runs a tail of
0.25 T after its last cycle (the stroke goes on), so the last closing
stroke's retardation is measured too."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

NUMBER = 6
TITLE = "quasi-static vs dynamic swimmer: trajectories and retardation"
L = 15e-3
# the sweep runner's cases (scenarios/scallop/sweep.py), so that runs are shared
CASES = (("inertia_mu0.4_m0.60_T2", "quasi-static: 0.60 g, T = 2 s", None),
         ("inertia_mu0.4_m2.38_T0.05", "dynamic: 2.38 g, T = 0.05 s", None))


def cases(ctx):
    return [ctx.sweep_case(name, 3) for name, _, _ in CASES]


def make(ctx, runs):
    from figures import mean_stderr  # scripts/figures.py
    fig, ax = plt.subplots(1, 3, figsize=(12, 3.6))
    rows, ret_rows, values = [], [], []
    for name, label, _ in CASES:
        r = runs[name]
        s, T = r.series(), r.summary["period"]
        t, y, theta = s["t"] / T, s["y"] / L, s["theta_deg"]
        ax[0].plot(t, y, label=label)
        k = 1 if t[-1] >= 2 - 1e-9 else 0  # a cycle after the first (from the static start)
        sel = (t >= k - 1e-9) & (t <= k + 1 + 1e-9)
        y0 = np.interp(k, t, y)
        line, = ax[1].plot(t[sel] - k, y[sel] - y0, label=label)
        ax[2].plot(theta[sel], y[sel] - y0, color=line.get_color(), label=label)
        ret = ctx.retardations(r)
        for q in ret:
            if int(q["cycle"]) == k and q["found"] == "1":
                tr = float(q["t_reversal_over_T"]) - k
                ax[1].axvline(tr, color="0.6", lw=0.6, ls=":")
                ax[1].plot([tr + float(q["dt_R_over_T"])], [np.interp(tr + k + float(q["dt_R_over_T"]), t, y) - y0],
                           "o", color=line.get_color(), ms=4)
        rows += [(name, a, b, c) for a, b, c in zip(t, y, theta)]
        ret_rows += [(name, q["cycle"], q["stroke"], q["t_reversal_over_T"], q["dt_R_over_T"], q["dy_R_over_L"], q["found"])
                     for q in ret]
        for stroke, tag in (("closing", "c"), ("opening", "o")):
            found = [q for q in ret if q["stroke"] == stroke and q["found"] == "1"]
            dt = [float(q["dt_R_over_T"]) for q in found]
            dyr = [float(q["dy_R_over_L"]) for q in found]
            for what, v, unit in ((f"dt_R^{tag}/T", dt, "1"), (f"dy_R^{tag}/L", dyr, "1")):
                mean, se = mean_stderr(v)
                values.append((6, f"{what}_{name}", ctx.preset, mean, se, "", unit,
                               f"after the {stroke} stroke; {len(v)} found, first cycle left out; "
                               "paper: dt_R(closing) > dt_R(opening) in the dynamic case"))
        dy = r.summary["dy_over_L_per_cycle"]
        mean, se = mean_stderr(dy)
        dynamic = float(r.summary["Tc_over_T"]) > 4e-3  # past the paper's transition (section 3.5)
        values.append((6, f"dy_over_L_{name}", ctx.preset, mean, se, "", "",
                       f"T_c/T = {r.summary['Tc_over_T']:.3g}; paper: "
                       + ("the dynamic case swims -y" if dynamic else "the quasi-static case swims +y")))
    ax[0].set_xlabel("t / T"), ax[0].set_ylabel("y / L"), ax[0].legend(fontsize=7)
    ax[1].set_xlabel("t / T within one cycle"), ax[1].set_ylabel("dy / L")
    ax[1].set_title("dotted: wing reversals; dots: swimmer reversals", fontsize=8)
    ax[2].set_xlabel("theta (deg)"), ax[2].set_ylabel("dy / L")
    fig.tight_layout()
    ctx.save(fig, NUMBER)
    plt.close(fig)
    used = [runs[n] for n, _, _ in CASES]
    ctx.write_csv(NUMBER, ["case", "t_over_T", "y_over_L", "theta_deg"], rows, used)
    ctx.write_csv(NUMBER, ["case", "cycle", "stroke", "t_reversal_over_T", "dt_R_over_T", "dy_R_over_L", "found"],
                  ret_rows, used, suffix="_retardation")
    return values

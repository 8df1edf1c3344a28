"""Figure 2a: the swimmer's position y/L against t/T for the base case, the
case with mounting rods and the frictionless medium (paper section 3.1).
Panels b-e (particles displaced over an increment of wing rotation, and the
mid-plane displacement field) are not built yet."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

NUMBER = 2
TITLE = "swimmer trajectories: base, rods, frictionless (panel a)"
L = 15e-3
# the sweep runner's cases (scenarios/scallop/sweep.py), so that runs are shared
CASES = (("geom_S11", "base (mu = 0.4)"), ("geom_rods", "with mounting rods"), ("geom_mu0", "mu = 0"))


# panels b-e: the increment of wing rotation ending at 75 deg opening and at
# 25 deg closing, in the last cycle (snapshots before and after it)
INCREMENT = 5
OPENING_END, CLOSING_END = 75, 25


def cases(ctx):
    snaps = (OPENING_END - INCREMENT, OPENING_END, CLOSING_END, CLOSING_END + INCREMENT)
    return [ctx.sweep_case(name, 5, snapshots=snaps) for name, _ in CASES]  # 5 cycles, as figure 5 uses for the same cases


def make(ctx, runs):
    from figures import mean_stderr  # scripts/figures.py
    fig, ax = plt.subplots(figsize=(6, 3.5))
    rows, values = [], []
    for name, label in CASES:
        r = runs[name]
        s, m = r.series(), r.summary
        T = m["period"]
        ax.plot(s["t"] / T, s["y"] / L, label=label)
        rows += [(m["variant"], t / T, y / L) for t, y in zip(s["t"], s["y"])]
        dy = m["dy_over_L_per_cycle"]
        mean, se = mean_stderr(dy)
        values.append((2, f"dy_over_L_{m['variant']}", ctx.preset, mean, se, "", "",
                       f"cycles 2-{len(dy)} (first: {dy[0]:.4g}); paper: base and rods move +y, rods more; mu = 0 about 0"))
    ax.set_xlabel("t / T")
    ax.set_ylabel("y / L")
    ax.axhline(0, color="0.7", lw=0.5)
    ax.legend(fontsize=8)
    ax.set_title(f"preset {ctx.preset}, T = {runs['geom_S11'].summary['period']:g} s", fontsize=9)
    fig.tight_layout()
    ctx.save(fig, NUMBER)
    plt.close(fig)
    ctx.write_csv(NUMBER, ["case", "t_over_T", "y_over_L"], rows, [runs[n] for n, _ in CASES])
    b, f = runs["geom_S11"].summary, runs["geom_mu0"].summary
    values += [(2, "phi0_mu0.4", ctx.preset, b["phi0"], float("nan"), 0.60, "", "bulk of the prepared bed"),
               (2, "Z_mu0.4", ctx.preset, b["coordination"], float("nan"), "", "", "paper gives no value"),
               (2, "phi0_mu0", ctx.preset, f["phi0"], float("nan"), 0.64, "", "bulk of the prepared bed"),
               (2, "Z_mu0", ctx.preset, f["coordination"], float("nan"), 6.8, "", "")]
    return values

"""Figure 2a: the swimmer's position y/L against t/T for the base case, the
case with mounting rods and the frictionless medium (paper section 3.1).
Panels b-e (fig02_be.png), base case, last cycle: over one increment of wing
rotation of 5 deg ending at theta = 75 deg opening (70 -> 75) and at 25 deg
closing (30 -> 25), the paper's experiment scanning after each incremental
rotation: (b, c) the particles that moved more than 5 times the mean
displacement of all particles, in 3D; (d, e) the in-plane displacement of the
particles within one radius of the swimmer's mid-plane (the hubs' depth).
Displacements are lab-frame, particles matched by id."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

NUMBER = 2
TITLE = "swimmer trajectories (a) and the displacement over one wing increment (b-e)"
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
    return values + panels_be(ctx, runs["geom_S11"])


def displacement(run, cycle, stroke, start, end):
    import os
    import numpy as np
    from figures import read_snapshot
    a = read_snapshot(os.path.join(run.dir, f"snap_c{cycle}_{stroke}_{start}deg.h5"))
    b = read_snapshot(os.path.join(run.dir, f"snap_c{cycle}_{stroke}_{end}deg.h5"))
    common, ia, ib = np.intersect1d(a["id"], b["id"], return_indices=True)
    return a["x"][ia], b["x"][ib] - a["x"][ia], a["r"][ia], b["origin"]


def panels_be(ctx, run):
    import numpy as np
    cycle = int(run.summary["cycles"]) - 1
    fig = plt.figure(figsize=(12, 9))
    values, rows = [], []
    for c, (stroke, start, end) in enumerate((("opening", OPENING_END - INCREMENT, OPENING_END),
                                              ("closing", CLOSING_END + INCREMENT, CLOSING_END))):
        x, d, r, o = displacement(run, cycle, stroke, start, end)
        mag = np.linalg.norm(d, axis=1)
        big = mag > 5 * mag.mean()
        ax = fig.add_subplot(2, 2, c + 1, projection="3d")
        ax.scatter(*((x[big] - o).T * 1e3), s=3, c=mag[big] * 1e3, cmap="plasma")
        ax.set_xlabel("x (mm)"), ax.set_ylabel("y (mm)"), ax.set_zlabel("z (mm)")
        ax.set_title(f"({'bc'[c]}) {stroke} {start} -> {end} deg: {big.sum()} particles moved > 5 x mean "
                     f"({mag.mean() * 1e3:.3g} mm)", fontsize=8)
        mid = np.abs(x[:, 2] - o[2]) < r
        bx = fig.add_subplot(2, 2, c + 3)
        q = bx.quiver((x[mid, 0] - o[0]) * 1e3, (x[mid, 1] - o[1]) * 1e3, d[mid, 0] * 1e3, d[mid, 1] * 1e3,
                      np.hypot(d[mid, 0], d[mid, 1]) * 1e3, cmap="viridis", angles="xy", scale_units="xy", scale=0.2)
        fig.colorbar(q, ax=bx, label="in-plane displacement (mm)", shrink=0.8)
        bx.set_aspect("equal")
        bx.set_xlabel("x (mm)"), bx.set_ylabel("y - y_s (mm)")
        bx.set_title(f"({'de'[c]}) mid-plane, {stroke} {start} -> {end} deg ({mid.sum()} particles; arrows x 5)", fontsize=8)
        values.append((2, f"fraction_moved_over_5x_mean_{stroke}", ctx.preset, float(big.mean()), float("nan"), "", "",
                       f"base case, last cycle, increment {start} -> {end} deg"))
        values.append((2, f"mean_displacement_over_d_{stroke}", ctx.preset, float(mag.mean() / (2 * r.mean())), float("nan"),
                       "", "d", f"mean displacement of all particles over the increment {start} -> {end} deg"))
        rows += [(stroke, *(xx * 1e3), *(dd * 1e3)) for xx, dd in zip(x[big] - o, d[big])]
    fig.suptitle(f"figure 2 b-e, base case, preset {ctx.preset}, cycle {cycle + 1}", fontsize=9)
    fig.tight_layout()
    ctx.save(fig, NUMBER, "_be")
    plt.close(fig)
    ctx.write_csv(NUMBER, ["stroke", "x_mm", "y_mm", "z_mm", "dx_mm", "dy_mm", "dz_mm"], rows, [run], "_be")
    return values

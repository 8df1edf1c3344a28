"""Figure 10: the 3D coarse-grained velocity around the swimmer and its strong
contacts (paper appendix) at theta = 29, 50, 71 deg in both strokes. The
velocity is figure 3's phase average over cycles 2..n in the swimmer's
frame, on bins of 4 d over the whole container height (fig03_coarse_grain
--layers 0); the strong contacts (|F| > F_c, F_c of the medium's prepared
bed, inside the 55 x 40 x 25 mm region of interest) are those of the last
cycle's snapshot. values.csv: the mean vertical velocity within one wing
length of the hubs (paper: strong upward flow at 29 deg closing, downward at
29 deg opening)."""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

NUMBER = 10
TITLE = "3D coarse-grained velocity and strong contacts"
L = 15e-3
ROI = np.array([55e-3, 40e-3, 25e-3])


def cases(ctx):
    return ctx.modules[3].cases(ctx)  # figure 3's case, angles and snapshots


def read_fields(path):
    import h5py
    with h5py.File(path, "r") as h:
        o, b, n = (np.asarray(h["grid/" + k]) for k in ("origin", "bin", "counts"))
        u = np.asarray(h["fields/velocity"])
        valid = np.asarray(h["fields/valid"]) > 0
    k, j, i = np.meshgrid(np.arange(n[2]), np.arange(n[1]), np.arange(n[0]), indexing="ij")
    centre = np.stack([o[0] + (i + 0.5) * b[0], o[1] + (j + 0.5) * b[1], o[2] + (k + 0.5) * b[2]], axis=-1)
    return centre[valid], u[valid]


def strong_contacts(path, f_c):
    import h5py
    with h5py.File(path, "r") as h:
        p = np.asarray(h["contacts/pair/point"])
        f = np.linalg.norm(np.asarray(h["contacts/pair/normal_force"]) + np.asarray(h["contacts/pair/tangential_force"]), axis=1)
        origin = np.asarray(h["bodies/frame_origin"])[0]
    inside = np.all(np.abs(p - origin) <= ROI / 2, axis=1) & (f > f_c)
    return p[inside] - origin, f[inside]


def make(ctx, runs):
    from figures import medium_thresholds
    fig3 = ctx.modules[3]
    run = runs[fig3.CASE]
    f_c = medium_thresholds(runs).get("mu0.4")
    out, _ = fig3.fields(ctx, run, name="fig10", layers=0, bin_diameters=4)  # the whole height, bins of 4 d
    cycles = int(run.summary["cycles"])
    fig = plt.figure(figsize=(15, 9))
    rows, values = [], []
    hub0 = None
    for r, stroke in enumerate(("opening", "closing")):
        for c, a in enumerate(fig3.ANGLES):
            ax = fig.add_subplot(2, 3, 3 * r + c + 1, projection="3d")
            x, u = read_fields(os.path.join(out, f"fields_{stroke}_{a}deg.h5"))
            snap = os.path.join(run.dir, f"snap_c{cycles - 1}_{stroke}_{a}deg.h5")
            import h5py
            with h5py.File(snap, "r") as h:
                origin = np.asarray(h["bodies/frame_origin"])[0]
                s = float(np.asarray(h["bodies/s"])[0])
            hub0 = origin - np.array([0, s, 0])
            rel = x - hub0
            speed = np.linalg.norm(u, axis=1)
            show = speed > np.quantile(speed, 0.7)  # the fastest 30 % of the bins, so the flow reads
            ax.quiver(*(rel[show].T * 1e3), *(u[show].T / max(speed.max(), 1e-12) * 6), color="C0", lw=0.6)
            if f_c is not None and os.path.exists(snap):
                p, f = strong_contacts(snap, f_c)
                ax.scatter(*(p.T * 1e3), s=3, c=f * 1e3, cmap="Reds", label=f"{len(f)} contacts > F_c")
                rows += [(stroke, a, "strong_contact", *(q * 1e3), ff * 1e3) for q, ff in zip(p, f)]
            near = np.linalg.norm(rel, axis=1) < L
            uz = float(u[near, 2].mean()) if near.any() else float("nan")
            values.append((10, f"mean_uz_near_swimmer_{stroke}_{a}deg", ctx.preset, uz, float("nan"), "", "m/s",
                           "mean vertical velocity of the bins within L of the hubs (paper: up at 29 deg closing, "
                           "down at 29 deg opening)"))
            rows += [(stroke, a, "velocity_bin", *(q * 1e3), *v) for q, v in zip(rel[near], u[near])]
            ax.set_title(f"theta = {a} deg, {stroke}", fontsize=8)
            ax.set_xlabel("x (mm)"), ax.set_ylabel("y - y_s (mm)"), ax.set_zlabel("z (mm)")
            ax.legend(fontsize=6)
    fig.suptitle(f"figure 10, base case, preset {ctx.preset}: velocity (cycles 2..n, fastest 30 % of bins) and strong "
                 f"contacts of the last cycle (F_c = {f_c * 1e3 if f_c else float('nan'):.3g} mN)", fontsize=9)
    fig.tight_layout()
    ctx.save(fig, NUMBER)
    plt.close(fig)
    ctx.write_csv(NUMBER, ["stroke", "theta_deg", "kind", "x_mm", "y_mm", "z_mm", "a", "b", "c"],
                  [r + ("",) * (9 - len(r)) for r in rows], [run])
    return values

"""Figure 1: the setup, rendered from a real prepared bed and the swimmer's
parts: the base case's static bed at the stroke start (start.h5: particles,
and the walls and wings as the triangle mesh every snapshot carries), in 3D
and from the top. Particles in front of the swimmer's mid-plane are left out
of the 3D view so that the wings show, as in the paper's figure 1; the top
view shows the wings and hubs with the particles of a slab at the hub depth."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

NUMBER = 1
TITLE = "the setup: prepared bed, container and swimmer in 3D and from the top"
CASE = "geom_S11"


def cases(ctx):
    return [ctx.sweep_case(CASE, 5)]


def read_snapshot(path):
    import h5py
    with h5py.File(path, "r") as h:
        out = {"x": np.asarray(h["particles/position"]), "r": np.asarray(h["particles/radius"]),
               "v": np.asarray(h["boundaries/vertex"]), "t": np.asarray(h["boundaries/triangle"]).reshape(-1, 3),
               "b": np.asarray(h["boundaries/boundary"]),
               "names": h["boundaries"].attrs["names"].decode().split(",") if isinstance(h["boundaries"].attrs["names"], bytes)
               else str(h["boundaries"].attrs["names"]).split(",")}
        out["origin"] = np.asarray(h["bodies/frame_origin"])[0] if "bodies" in h else np.zeros(3)
    return out


def make(ctx, runs):
    import os
    run = runs[CASE]
    path = os.path.join(run.dir, "start.h5")
    which = "the prepared bed at the stroke start"
    if not os.path.exists(path):  # a run made before start.h5 existed
        path, which = os.path.join(run.dir, "final.h5"), "the final state (this run has no start.h5)"
    s = read_snapshot(path)
    x, r, o = s["x"], s["r"], s["origin"]
    walls = [i for i, n in enumerate(s["names"]) if "wing" not in n and n not in ("mid_body",) and "rod" not in n]
    parts = [i for i in range(len(s["names"])) if i not in walls]
    fig = plt.figure(figsize=(12, 5.5))
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    keep = x[:, 1] > o[1]  # behind the swimmer's mid-plane (y > y_hub): the wings stay visible
    sub = np.nonzero(keep)[0][:: max(1, keep.sum() // 15000)]
    ax.scatter(x[sub, 0] * 1e3, x[sub, 1] * 1e3, x[sub, 2] * 1e3, s=max(1.0, 2e5 / len(x)), c=x[sub, 2], cmap="copper",
               alpha=0.35, lw=0)
    # the container: where its walls stand (x_lo, x_hi, y_lo, y_hi, bottom), up to the free surface
    def wall_at(name, axis):
        b = s["names"].index(name)
        return float(s["v"][np.unique(s["t"][s["b"] == b])][:, axis].mean()) * 1e3
    lo = np.array([wall_at("x_lo", 0), wall_at("y_lo", 1), wall_at("bottom", 2)])
    hi = np.array([wall_at("x_hi", 0), wall_at("y_hi", 1), (x[:, 2] + r).max() * 1e3])
    for ids, face, alpha in ((walls, "0.85", 0.12), (parts, "C0", 0.95)):
        tri = [np.clip(s["v"][t] * 1e3, lo, hi) for t, b in zip(s["t"], s["b"]) if b in ids]
        if tri:
            ax.add_collection3d(Poly3DCollection(tri, facecolor=face, edgecolor="none", alpha=alpha))
    ax.set_xlim(lo[0], hi[0]), ax.set_ylim(lo[1], hi[1]), ax.set_zlim(lo[2], hi[2])
    ax.set_box_aspect(hi - lo)
    ax.set_xlabel("x (mm)"), ax.set_ylabel("y (mm)"), ax.set_zlabel("z (mm)")
    ax.view_init(elev=22, azim=-60)
    ax.set_title(f"{len(x)} particles ({which}); particles at y < y_hub hidden", fontsize=7)
    bx = fig.add_subplot(1, 2, 2)
    slab = np.abs(x[:, 2] - o[2]) < r
    for xi, yi, ri in zip(x[slab, 0], x[slab, 1], r[slab]):
        bx.add_patch(plt.Circle((xi * 1e3, yi * 1e3), ri * 1e3, color="0.75", lw=0))
    for b in parts:
        pts = s["v"][np.unique(s["t"][s["b"] == b])] * 1e3
        if len(pts) >= 3:
            from scipy.spatial import ConvexHull
            hull = ConvexHull(pts[:, :2])
            bx.fill(pts[hull.vertices, 0], pts[hull.vertices, 1], color="C0", alpha=0.9, label=s["names"][b])
    bx.plot([o[0] * 1e3], [o[1] * 1e3], "k+")
    bx.set_xlim(lo[0], hi[0]), bx.set_ylim(lo[1], hi[1])
    bx.set_aspect("equal")
    bx.set_xlabel("x (mm)"), bx.set_ylabel("y (mm)")
    m = run.summary
    bx.set_title(f"top view: slab at the hub depth z = {o[2] * 1e3:.1f} mm; S = {m['S_over_d'] * float(m['L_over_d']) ** -1 * 15:.3g} mm, "
                 f"L/d = {m['L_over_d']:.3g}, theta = {m.get('theta_c', 20)} deg", fontsize=7)
    fig.suptitle(f"figure 1, preset {ctx.preset}: container {(hi[0] - lo[0]):.0f} x {(hi[1] - lo[1]):.0f} mm, "
                 f"bed phi0 = {m['phi0']:.3f}", fontsize=9)
    fig.tight_layout()
    ctx.save(fig, NUMBER)
    plt.close(fig)
    rows = [(s["names"][b], int((s["b"] == b).sum())) for b in range(len(s["names"]))]
    ctx.write_csv(NUMBER, ["boundary", "triangles"], rows, [run])
    return [(1, "particles_in_bed", ctx.preset, float(len(x)), float("nan"), 510000, "", f"from {os.path.basename(path)}")]

"""Figure 3: coarse-grained velocity and strain rate in the swimmer's mid-plane
(paper section 3.3) at theta = 29, 50, 71 deg in both strokes, averaged over
the cycles after the first in the swimmer's frame (the C++ driver
fig03_coarse_grain: exact sphere-bin overlap weighting, bins of 2 d, 3 layers
in z centred on the hubs' depth, gamma_dot = sqrt(2 D':D') of the deviatoric
3D strain rate; velocities are lab-frame; the bins a wing intersects are
masked exactly). Two numbers per state go to values.csv: the mean
out-of-plane vorticity on each side of the swimmer (a vortex per wing shows as
opposite signs) and the mean in-plane velocity towards the mid-line x = 0
within one wing length of the hubs (> 0: converging flow between the wings)."""
import csv
import os
import subprocess

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

NUMBER = 3
TITLE = "coarse-grained velocity and strain rate in the mid-plane"
CASE = "geom_S11"
ANGLES = (29, 50, 71)
L = 15e-3


def cases(ctx):
    return [ctx.sweep_case(CASE, 5, snapshots=ANGLES, snapshot_cycles=5)]


def fields(ctx, run, name="fig03", layers=3, bin_diameters=2):
    """Run fig03_coarse_grain on the run's snapshots at ANGLES (figure 10 calls
    it for its 3D grid). The fields files (HDF5 + XDMF for ParaView) stay beside
    the runs, under <root>/fields/<name>, not in the figures folder."""
    out = os.path.join(ctx.root, "fields", name)
    cmd = [ctx.driver("fig03_flow/fig03_coarse_grain"), run.dir, "--angles", ",".join(map(str, ANGLES)), "--out", out,
           "--layers", str(layers), "--bin-diameters", str(bin_diameters)]
    log = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return out, log


def read_slice(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    cols = {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}
    xs, ys = np.unique(cols["x_rel"]), np.unique(cols["y_rel"])
    grid = {k: v.reshape(len(ys), len(xs)) for k, v in cols.items()}
    return xs, ys, grid, rows


def indicators(xs, ys, g):
    """Mean vorticity dUy/dx - dUx/dy on x < 0 and x > 0, and the mean velocity
    towards x = 0 within L of the hub, over valid unmasked bins."""
    ok = (g["valid"] > 0) & (g["masked"] == 0)
    ux, uy = np.where(ok, g["ux"], np.nan), np.where(ok, g["uy"], np.nan)
    dx, dy = xs[1] - xs[0], ys[1] - ys[0]
    w = np.gradient(uy, dx, axis=1) - np.gradient(ux, dy, axis=0)
    X, Y = np.meshgrid(xs, ys)
    near = ok & (np.hypot(X, Y) < L)
    towards = np.nanmean(np.where(near, -np.sign(X) * ux, np.nan))
    return np.nanmean(np.where(X < 0, w, np.nan)), np.nanmean(np.where(X > 0, w, np.nan)), towards


def make(ctx, runs):
    run = runs[CASE]
    out, log = fields(ctx, run)
    fig, ax = plt.subplots(2, 3, figsize=(13, 8))
    rows, values = [], []
    for r, stroke in enumerate(("opening", "closing")):
        for c, a in enumerate(ANGLES):
            xs, ys, g, raw = read_slice(os.path.join(out, f"midplane_{stroke}_{a}deg.csv"))
            for row in raw:
                rows.append((stroke, a) + tuple(row.values()))
            ok = (g["valid"] > 0) & (g["masked"] == 0)
            gd = np.ma.masked_where(~ok, g["gamma_dot"])
            im = ax[r, c].pcolormesh(xs * 1e3, ys * 1e3, gd, shading="nearest", cmap="viridis")
            ax[r, c].pcolormesh(xs * 1e3, ys * 1e3, np.ma.masked_where(g["masked"] == 0, g["masked"]), shading="nearest",
                                cmap="Greys", vmin=0, vmax=1.5)
            ax[r, c].quiver(xs[None, :].repeat(len(ys), 0)[ok] * 1e3, ys[:, None].repeat(len(xs), 1)[ok] * 1e3,
                            g["ux"][ok], g["uy"][ok], color="w", scale_units="xy", angles="xy")
            ax[r, c].set_aspect("equal")
            ax[r, c].set_title(f"theta = {a} deg, {stroke} ({int(g['frames'].flat[0])} frames)", fontsize=8)
            ax[r, c].set_xlabel("x (mm)"), ax[r, c].set_ylabel("y - y_s (mm)")
            fig.colorbar(im, ax=ax[r, c], label="gamma_dot (1/s)", shrink=0.7)
            wl, wr, towards = indicators(xs, ys, g)
            values.append((3, f"vorticity_left_right_{stroke}_{a}deg", ctx.preset, wl - wr, float("nan"), "", "1/s",
                           f"mean vorticity x<0 minus x>0 (left {wl:.3g}, right {wr:.3g}); a vortex per wing gives "
                           "opposite signs (paper: at 50 and 71 deg)"))
            values.append((3, f"flow_towards_midline_{stroke}_{a}deg", ctx.preset, towards, float("nan"), "", "m/s",
                           "mean in-plane velocity towards x = 0 within L of the hubs (paper: converging between the "
                           "wings at 29 deg closing)"))
    fig.suptitle(f"figure 3, base case, preset {ctx.preset}: mid-plane, swimmer frame, cycles 2..n; grey: wing bins", fontsize=9)
    fig.tight_layout()
    ctx.save(fig, NUMBER)
    plt.close(fig)
    ctx.write_csv(NUMBER, ["stroke", "theta_deg", "x_rel", "y_rel", "phi", "ux", "uy", "uz", "gamma_dot", "valid", "masked",
                           "frames"], rows, [run])
    return values

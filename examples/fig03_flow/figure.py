"""Figure 3: coarse-grained velocity and strain rate in the swimmer's mid-plane
(paper section 3.3) at theta = 29, 50, 71 deg in both strokes, averaged over
the cycles after the first in the swimmer's frame (the C++ driver
fig03_coarse_grain: exact sphere-bin overlap weighting, bins of 2 d, 3 layers
in z centred on the hubs' depth, gamma_dot = sqrt(2 D':D') of the deviatoric
3D strain rate; velocities are lab-frame; the bins a wing intersects are
masked exactly). Per state values.csv gets the mean in-plane velocity towards
the mid-line x = 0 within one wing length of the hubs (> 0: converging flow
between the wings), the mean out-of-plane vorticity on each side (context
only: it has opposite signs for any mirror-symmetric flow, vortex or not), and
the vortex found beside each wing, if any (find_vortex: a core of swirling
strength lambda_ci above SWIRL_MIN omega, omega = 2 (theta_o - theta_c) / T,
whose surrounding loop of LOOP_BINS bins carries a circulation of one sign
on at least COHERENCE_MIN of its bins; shear without rotation has lambda_ci =
0). fig03_vortex.png draws lambda_ci with the streamlines and marks each
vortex found. `python3 examples/fig03_flow/figure.py --from-csv fig03.csv ...`
draws both figures and the values again from a committed fig03.csv."""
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
SWIRL_MIN = 0.1  # lambda_ci / omega: a vortex core swirls at a tenth of the wings' angular speed or more
COHERENCE_MIN = 0.75  # of the loop's bins, the fraction whose tangential velocity has the circulation's sign
LOOP_BINS = 1  # the loop around a core: the 8 bins about it (a larger loop about a core beside a wing crosses the wing)
WINDOW = (2 * L, 1.5 * L)  # a vortex beside a wing: its core within |x| < 2 L, |y| < 1.5 L of the hubs' midpoint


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


def velocity_gradient(xs, ys, g):
    """Central differences of (ux, uy) at the bins whose four neighbours are
    valid and unmasked (no gradient across a wing or the bed's edge); NaN
    elsewhere. Returns dux/dx, dux/dy, duy/dx, duy/dy (rows are y, columns x)."""
    ok = (g["valid"] > 0) & (g["masked"] == 0)
    ux, uy = np.where(ok, g["ux"], np.nan), np.where(ok, g["uy"], np.nan)
    dx, dy = xs[1] - xs[0], ys[1] - ys[0]
    out = [np.full(ux.shape, np.nan) for _ in range(4)]
    out[0][:, 1:-1] = (ux[:, 2:] - ux[:, :-2]) / (2 * dx)
    out[1][1:-1, :] = (ux[2:, :] - ux[:-2, :]) / (2 * dy)
    out[2][:, 1:-1] = (uy[:, 2:] - uy[:, :-2]) / (2 * dx)
    out[3][1:-1, :] = (uy[2:, :] - uy[:-2, :]) / (2 * dy)
    return out


def swirling_strength(xs, ys, g):
    """lambda_ci, the imaginary part of the in-plane velocity gradient's complex
    eigenvalues (Zhou et al. 1999): sqrt(det - (tr/2)^2) where positive, 0 where
    the flow strains or shears without rotating; NaN where no gradient."""
    a, b, c, d = velocity_gradient(xs, ys, g)
    disc = (a * d - b * c) - 0.25 * (a + d) ** 2
    return np.where(np.isnan(disc), np.nan, np.sqrt(np.clip(disc, 0, None)))


def loop_circulation(xs, ys, g, i, j, half=LOOP_BINS):
    """Circulation of (ux, uy) on the square loop of half-size `half` bins about
    bin (row i, column j), counter-clockwise, by the trapezoid rule over the
    loop's bins, and the fraction of those bins whose tangential velocity has
    its sign; None where the loop leaves the grid or crosses an invalid or
    masked bin."""
    ok = (g["valid"] > 0) & (g["masked"] == 0)
    if i - half < 0 or j - half < 0 or i + half >= len(ys) or j + half >= len(xs):
        return None
    dx, dy = xs[1] - xs[0], ys[1] - ys[0]
    path = ([(i - half, j + k) for k in range(-half, half)] + [(i + k, j + half) for k in range(-half, half)]
            + [(i + half, j - k) for k in range(-half, half)] + [(i - k, j - half) for k in range(-half, half)])
    if not all(ok[p] for p in path):
        return None
    tangential = []
    for n, p in enumerate(path):
        q = path[(n + 1) % len(path)]
        step = np.array([(q[1] - p[1]) * dx, (q[0] - p[0]) * dy])
        u = 0.5 * (np.array([g["ux"][p], g["uy"][p]]) + np.array([g["ux"][q], g["uy"][q]]))
        tangential.append(float(u @ step))
    gamma = sum(tangential)
    coherent = sum(1 for t in tangential if t * gamma > 0) / len(tangential)
    return gamma, coherent


def find_vortex(xs, ys, g, omega, side):
    """The vortex beside the wing on side -1 (x < 0) or +1 (x > 0): the bin of
    largest lambda_ci above SWIRL_MIN omega within WINDOW whose loop
    (loop_circulation) is coherent (COHERENCE_MIN); a dict with its place,
    lambda_ci / omega, circulation (m^2/s, > 0 counter-clockwise) and coherence,
    or None."""
    lam = swirling_strength(xs, ys, g)
    X, Y = np.meshgrid(xs, ys)
    near = (np.sign(X) == side) & (np.abs(X) < WINDOW[0]) & (np.abs(Y) < WINDOW[1]) & (lam > SWIRL_MIN * omega)
    for flat in np.argsort(np.where(near, lam, -1.0), axis=None)[::-1]:
        i, j = np.unravel_index(flat, lam.shape)
        if not near[i, j]:
            break
        loop = loop_circulation(xs, ys, g, i, j)
        if loop is not None and loop[1] >= COHERENCE_MIN:
            return {"x": float(xs[j]), "y": float(ys[i]), "swirl": float(lam[i, j] / omega), "circulation": loop[0],
                    "coherence": loop[1]}
    return None


def states_from_fields(out):
    """{(stroke, angle): (xs, ys, grid, csv rows)} from fig03_coarse_grain's output folder."""
    return {(stroke, a): read_slice(os.path.join(out, f"midplane_{stroke}_{a}deg.csv"))
            for stroke in ("opening", "closing") for a in ANGLES}


def states_from_csv(path):
    """The same from a fig03.csv (the figure's own CSV: the states one after the other), and its run lines."""
    with open(path) as f:
        lines = f.read().splitlines()
    header = [ln for ln in lines if ln.startswith("#")]
    rows = list(csv.DictReader(ln for ln in lines if not ln.startswith("#")))
    states = {}
    for stroke in ("opening", "closing"):
        for a in ANGLES:
            part = [r for r in rows if r["stroke"] == stroke and int(float(r["theta_deg"])) == a]
            cols = {k: np.array([float(r[k]) for r in part]) for k in part[0] if k not in ("stroke", "theta_deg")}
            xs, ys = np.unique(cols["x_rel"]), np.unique(cols["y_rel"])
            raw = [{k: r[k] for k in r if k not in ("stroke", "theta_deg")} for r in part]
            states[(stroke, a)] = (xs, ys, {k: v.reshape(len(ys), len(xs)) for k, v in cols.items()}, raw)
    return states, header


def make(ctx, runs):
    run = runs[CASE]
    out, log = fields(ctx, run)
    return draw(ctx, states_from_fields(out), float(run.summary["period"]), [run])


def draw(ctx, states, period, runs):
    """fig03.png (strain rate and velocity), fig03_vortex.png (lambda_ci,
    streamlines, the vortices found) and their CSVs from the states; values.csv
    rows. runs: the runs whose identities head the CSVs."""
    omega = 2 * np.radians(60.0) / period  # the wings' angular speed, 2 (theta_o - theta_c) / T
    fig, ax = plt.subplots(2, 3, figsize=(13, 8))
    vfig, vax = plt.subplots(2, 3, figsize=(13, 8))
    rows, vortex_rows, values = [], [], []
    for r, stroke in enumerate(("opening", "closing")):
        for c, a in enumerate(ANGLES):
            xs, ys, g, raw = states[(stroke, a)]
            for row in raw:
                rows.append((stroke, a) + tuple(row.values()))
            ok = (g["valid"] > 0) & (g["masked"] == 0)
            wing = np.ma.masked_where(g["masked"] == 0, g["masked"])
            gd = np.ma.masked_where(~ok, g["gamma_dot"])
            im = ax[r, c].pcolormesh(xs * 1e3, ys * 1e3, gd, shading="nearest", cmap="viridis")
            ax[r, c].pcolormesh(xs * 1e3, ys * 1e3, wing, shading="nearest", cmap="Greys", vmin=0, vmax=1.5)
            ax[r, c].quiver(xs[None, :].repeat(len(ys), 0)[ok] * 1e3, ys[:, None].repeat(len(xs), 1)[ok] * 1e3,
                            g["ux"][ok], g["uy"][ok], color="w", scale_units="xy", angles="xy")
            title = f"theta = {a} deg, {stroke} ({int(g['frames'].flat[0])} frames)"
            fig.colorbar(im, ax=ax[r, c], label="gamma_dot (1/s)", shrink=0.7)
            lam = swirling_strength(xs, ys, g) / omega
            vm = vax[r, c].pcolormesh(xs * 1e3, ys * 1e3, np.ma.masked_invalid(lam), shading="nearest", cmap="magma",
                                      vmin=0, vmax=max(2 * SWIRL_MIN, float(np.nanmax(lam)) if np.isfinite(lam).any() else 1))
            vax[r, c].pcolormesh(xs * 1e3, ys * 1e3, wing, shading="nearest", cmap="Greys", vmin=0, vmax=1.5)
            even_x, even_y = np.linspace(xs[0], xs[-1], len(xs)), np.linspace(ys[0], ys[-1], len(ys))  # CSV round-off
            vax[r, c].streamplot(even_x * 1e3, even_y * 1e3, np.where(ok, g["ux"], np.nan), np.where(ok, g["uy"], np.nan),
                                 color="c", density=1.2, linewidth=0.6, arrowsize=0.6)
            vfig.colorbar(vm, ax=vax[r, c], label="lambda_ci / omega", shrink=0.7)
            found = []
            for side, name in ((-1, "left"), (1, "right")):
                v = find_vortex(xs, ys, g, omega, side)
                found.append(v)
                if v is not None:
                    vax[r, c].plot(v["x"] * 1e3, v["y"] * 1e3, "o", mfc="none", mec="lime", ms=12, mew=1.5)
                vortex_rows.append((stroke, a, name, omega) + ((v["x"], v["y"], v["swirl"], v["circulation"], v["coherence"])
                                                               if v else (float("nan"),) * 5))
                values.append((3, f"vortex_{name}_{stroke}_{a}deg", ctx.preset, v["circulation"] if v else float("nan"),
                               float("nan"), "", "m^2/s",
                               (f"vortex beside the {name} wing at ({v['x'] * 1e3:.1f}, {v['y'] * 1e3:.1f}) mm: "
                                f"lambda_ci = {v['swirl']:.2f} omega; its loop's circulation, {v['coherence']:.0%} coherent"
                                if v else f"no vortex beside the {name} wing (no core with lambda_ci > {SWIRL_MIN:g} omega "
                                          f"and a loop {COHERENCE_MIN:.0%} coherent)") + " (paper: a vortex beside each wing at 50 and 71 deg)"))
            pair = all(found) and found[0]["circulation"] * found[1]["circulation"] < 0
            values.append((3, f"vortex_pair_{stroke}_{a}deg", ctx.preset, 1.0 if pair else 0.0, float("nan"), "", "",
                           "1: a vortex beside each wing, of opposite senses (paper: at 50 and 71 deg)"))
            for axes in (ax[r, c], vax[r, c]):
                axes.set_aspect("equal")
                axes.set_title(title, fontsize=8)
                axes.set_xlabel("x (mm)"), axes.set_ylabel("y - y_s (mm)")
            vax[r, c].set_title(title + (": a vortex pair" if pair else f": {sum(v is not None for v in found)} vortex(es)"),
                                fontsize=8)
            wl, wr, towards = indicators(xs, ys, g)
            values.append((3, f"vorticity_left_right_{stroke}_{a}deg", ctx.preset, wl - wr, float("nan"), "", "1/s",
                           f"mean vorticity x<0 minus x>0 (left {wl:.3g}, right {wr:.3g}); opposite signs for any "
                           "mirror-symmetric flow, vortex or not (context for vortex_*)"))
            values.append((3, f"flow_towards_midline_{stroke}_{a}deg", ctx.preset, towards, float("nan"), "", "m/s",
                           "mean in-plane velocity towards x = 0 within L of the hubs (paper: converging between the "
                           "wings at 29 deg closing)"))
    fig.suptitle(f"figure 3, base case, preset {ctx.preset}: mid-plane, swimmer frame, cycles 2..n; grey: wing bins", fontsize=9)
    vfig.suptitle(f"figure 3, preset {ctx.preset}: swirling strength lambda_ci / omega with streamlines; circles: the "
                  f"vortices found (lambda_ci > {SWIRL_MIN:g} omega, loop {COHERENCE_MIN:.0%} coherent)", fontsize=9)
    for f_, suffix in ((fig, ""), (vfig, "_vortex")):
        f_.tight_layout()
        ctx.save(f_, NUMBER, suffix)
        plt.close(f_)
    ctx.write_csv(NUMBER, ["stroke", "theta_deg", "x_rel", "y_rel", "phi", "ux", "uy", "uz", "gamma_dot", "valid", "masked",
                           "frames"], rows, runs)
    ctx.write_csv(NUMBER, ["stroke", "theta_deg", "side", "omega", "x", "y", "lambda_ci_over_omega", "circulation_m2_per_s",
                           "loop_coherence"], vortex_rows, runs, "_vortex")
    return values


def redraw_from_csv():
    """python3 examples/fig03_flow/figure.py --from-csv figures/medium/fig03.csv --preset medium --period 1
    [--out figures/medium]: figure 3 and its values.csv rows again from a committed fig03.csv, without the run."""
    import argparse
    import re
    import sys
    import types
    here = os.path.dirname(os.path.abspath(__file__))
    sys.path.insert(0, os.path.join(here, "..", "..", "scripts"))
    import figures
    ap = argparse.ArgumentParser(description=redraw_from_csv.__doc__)
    ap.add_argument("--from-csv", required=True)
    ap.add_argument("--preset", required=True)
    ap.add_argument("--period", type=float, required=True, help="T of the base case (s)")
    ap.add_argument("--out", default=None, help="figures folder (default: the CSV's)")
    a = ap.parse_args()
    out = a.out or os.path.dirname(os.path.abspath(a.from_csv))
    states, header = states_from_csv(a.from_csv)
    runs = []
    for line in header:  # "# run NAME: identity ID, build BUILD"
        m = re.match(r"# run (\S+): identity (\S+), build (.*)$", line)
        if m:
            runs.append(types.SimpleNamespace(name=m.group(1), identity=m.group(2), summary={"build": m.group(3)}))
    ctx = figures.Context(argparse.Namespace(preset=a.preset, cycles=None, root=None, out=out, exe=None, build=None,
                                             beds=None, records="none", order="longest"))
    values = draw(ctx, states, a.period, runs)
    figures.write_values(os.path.join(out, "values.csv"), values, {NUMBER})
    print(f"figure 3 from {a.from_csv}: {len(values)} values rows -> {out}")


if __name__ == "__main__":
    redraw_from_csv()

"""Figure 4 (panels c, d, e): the base case's contact structure over a cycle
(paper section 3.2). (c, d) the coordination number Z in zones I and II
(within 5 d of a wing over its full height, split at the gyration distance
r_g = |ydot| sin(theta) / omega from the hub; Z counts particle-particle and
particle-boundary contacts; r_g uses the instantaneous ydot), from contact
probes every 5 deg in both strokes, averaged over the cycles after the
first; (e) the y-force on each kind of wing face (inner, outer, hub end, tip
end; both wings summed) from the time series, binned every 2.5 deg.
Panel a (fig04_a.png): the top 0.1 % of the contact forces (segments between
particle centres) and the particles faster than 0.33 omega L, in 3D around
the swimmer, at five theta per stroke of the last cycle (snapshots); its CSV
counts where the strong contacts sit (strong_placement): how many lie in the
swimmer's box (|x| < S/2 + L + 2d, |y| < L + 2d, |z| < L/2 + 2d from the hub
centre), how many of those between the hubs (|x| < S/2) and how many outside
them behind a wing (on the outer side of its plane), so that "at the wings'
back during opening, between the hubs at the end of closing" can be checked
by number rather than by eye."""
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

NUMBER = 4
TITLE = "force chains and fast particles (a), Z in zones I and II and face forces against theta (c-e)"
CASE = "geom_S11"
PANEL_A_ANGLES = (20, 35, 50, 65, 80)  # five theta per stroke, the last cycle


def cases(ctx):
    from figures import PROBES_DENSE
    return [ctx.sweep_case(CASE, 5, PROBES_DENSE, snapshots=PANEL_A_ANGLES)]


def make(ctx, runs):
    from figures import mean_stderr
    run = runs[CASE]
    probes = run.probes()
    cycles = int(run.summary["cycles"])
    fig, ax = plt.subplots(1, 3, figsize=(13, 3.8))
    rows, values = [], []
    angles = sorted({k[2] for k in probes if k != "static"})
    for stroke, style in (("opening", "o-"), ("closing", "s--")):
        for zone, key, panel in (("I", "z_tip", 0), ("II", "z_hub", 1)):
            th, mean, err = [], [], []
            for a in angles:
                vals = [probes[(k, stroke, a)].zones[key] for k in range(cycles) if (k, stroke, a) in probes]
                vals = [v for v in vals if not math.isnan(v)]
                if not vals:
                    continue
                m, se = mean_stderr(vals)
                th.append(a), mean.append(m), err.append(0 if math.isnan(se) else se)
                rows.append(("Z", zone, stroke, a, m, se, len(vals)))
            ax[panel].errorbar(th, mean, yerr=err, fmt=style, ms=3, capsize=2, label=stroke)
            if zone == "I" and stroke == "opening" and mean:
                values.append((4, "Z_I_plateau_opening", ctx.preset, max(mean), float("nan"), 6.0, "",
                               "largest cycle-averaged Z in zone I during opening (paper: plateau ~6, relaxing to ~5.7)"))
            if zone == "II" and stroke == "closing" and mean:
                k = int(np.argmax(mean))
                values.append((4, "Z_II_peak_closing", ctx.preset, mean[k], err[k], 6.5, "",
                               f"largest cycle-averaged Z in zone II during closing, at theta = {th[k]:g} deg (paper: ~6.5 near the end of closing)"))
    for panel, zone in ((0, "I"), (1, "II")):
        ax[panel].set_xlabel("theta (deg)")
        ax[panel].set_ylabel(f"Z, zone {zone}")
        ax[panel].legend(fontsize=7)
    # (e) face forces from the series, phase-binned
    s = run.series()
    T = float(run.summary["period"])
    keep = s["t"] >= T  # cycles after the first
    edges = np.arange(20, 80.0 + 1e-9, 2.5)
    for face, color in (("inner", "C0"), ("outer", "C1"), ("hub", "C2"), ("tip", "C3")):
        fy = sum(s[c] for c in s if c.startswith("Fy_") and c.endswith("_wing_" + face))
        for stroke, ls in (("opening", "-"), ("closing", "--")):
            sel = keep & ((s["opening"] > 0.5) == (stroke == "opening"))
            idx = np.digitize(s["theta_deg"][sel], edges) - 1
            centre, mean = [], []
            for b in range(len(edges) - 1):
                v = fy[sel][idx == b]
                if len(v):
                    centre.append(0.5 * (edges[b] + edges[b + 1])), mean.append(v.mean())
                    rows.append(("Fy", face, stroke, centre[-1], mean[-1], float("nan"), len(v)))
            ax[2].plot(centre, np.array(mean) * 1e3, ls, color=color, label=f"{face}, {stroke}")
    ax[2].axhline(0, color="0.7", lw=0.5)
    ax[2].set_xlabel("theta (deg)")
    ax[2].set_ylabel("F_y on the face (mN), both wings")
    ax[2].legend(fontsize=6, ncol=2)
    fig.suptitle(f"figure 4 c-e, base case, preset {ctx.preset}, cycles 2..{cycles}", fontsize=9)
    fig.tight_layout()
    ctx.save(fig, NUMBER)
    plt.close(fig)
    ctx.write_csv(NUMBER, ["quantity", "zone_or_face", "stroke", "theta_deg", "mean", "stderr", "samples"], rows, [run])
    return values + panel_a(ctx, run)


def strong_placement(snap, gap, wing_length, d, theta, top=1e-3):
    """The strong contacts (top fraction `top` of |F|, contact point at the
    middle of the two centres) in the swimmer's box; those of them between
    the hubs (hubs at x = +/- S/2 of the frame origin); and those outside the
    hubs on the outer (back) side of their wing's plane. A wing runs from its
    hub at angle theta to +y, towards (+/- sin theta, cos theta) (scenes.hpp)."""
    from figures import top_fraction_threshold
    strong = snap["f"] > top_fraction_threshold(snap["f"], top)
    c = 0.5 * (snap["x"][snap["i"][strong]] + snap["x"][snap["j"][strong]]) - snap["origin"]
    half = np.array([gap / 2 + wing_length + 2 * d, wing_length + 2 * d, wing_length / 2 + 2 * d])
    near = np.all(np.abs(c) < half, axis=1)
    between = near & (np.abs(c[:, 0]) < gap / 2)
    # outer normal of the right wing (cos theta, -sin theta); the left wing is its mirror in x
    t = math.radians(theta)
    outer = near & ~between & ((np.abs(c[:, 0]) - gap / 2) * math.cos(t) - c[:, 1] * math.sin(t) > 0)
    return int(near.sum()), int(between.sum()), int(outer.sum())


def panel_a(ctx, run):
    import os
    from figures import draw_network, read_snapshot
    cycles = int(run.summary["cycles"])
    T = float(run.summary["period"])
    omega_l = 2 * math.radians(float(run.summary.get("theta_o", 80)) - float(run.summary.get("theta_c", 20))) / T * 15e-3
    sw = run.summary["config"]["swimmer"]
    gap, wing = float(sw["gap"]), float(sw["wing_length"])
    d = wing / float(run.summary["L_over_d"])
    fig = plt.figure(figsize=(17, 7))
    values, rows = [], []
    for r, stroke in enumerate(("opening", "closing")):
        for c, a in enumerate(PANEL_A_ANGLES):
            path = os.path.join(run.dir, f"snap_c{cycles - 1}_{stroke}_{a}deg.h5")
            if stroke == "opening" and a == 20:  # theta_c opens cycle k: the same instant as the end of closing of k - 1
                path = os.path.join(run.dir, f"snap_c{cycles - 2}_closing_{a}deg.h5")
            if stroke == "closing" and a == 80:  # theta_o is reached once, at the end of opening
                path = os.path.join(run.dir, f"snap_c{cycles - 1}_opening_{a}deg.h5")
            ax = fig.add_subplot(2, 5, 5 * r + c + 1, projection="3d")
            if not os.path.exists(path):
                ax.set_title(f"{stroke} {a} deg: no snapshot", fontsize=7)
                continue
            snap = read_snapshot(path)
            f_top, n_strong, n_fast = draw_network(ax, snap, omega_l)
            near, between, outer = strong_placement(snap, gap, wing, d, a)
            ax.set_title(f"{stroke} {a} deg: {n_strong} > {f_top * 1e3:.2f} mN ({near} at the swimmer: {between} "
                         f"between the hubs, {outer} behind the wings), {n_fast} fast", fontsize=7)
            ax.view_init(elev=25, azim=-70)
            rows.append((stroke, a, f_top, n_strong, near, between, outer, n_fast))
            values.append((NUMBER, f"strong_between_hubs_fraction_{stroke}_{a}deg", ctx.preset,
                           between / near if near else float("nan"), float("nan"), "", "1",
                           "top 0.1 % contacts in the swimmer's box that lie between the hubs (paper: at the wings' "
                           "back in opening, between the hubs at the end of closing)"))
            values.append((NUMBER, f"strong_behind_wings_fraction_{stroke}_{a}deg", ctx.preset,
                           outer / near if near else float("nan"), float("nan"), "", "1",
                           "top 0.1 % contacts in the swimmer's box outside the hubs on the outer (back) side of "
                           "their wing's plane"))
    fig.suptitle(f"figure 4a, base case, preset {ctx.preset}, last cycle: top 0.1 % contact forces (red) and particles "
                 f"faster than 0.33 omega L (blue), mm from the hub centre", fontsize=9)
    fig.tight_layout()
    ctx.save(fig, NUMBER, "_a")
    plt.close(fig)
    ctx.write_csv(NUMBER, ["stroke", "theta_deg", "top_0.1pct_force_N", "strong_contacts", "strong_at_swimmer",
                                "strong_between_hubs", "strong_behind_wings", "fast_particles"], rows, [run], "_a")
    return values

#!/usr/bin/python3
"""Plot and report of the oblique-impact study (examples/verification/oblique.cpp).

Writes oblique.png and oblique.md next to the CSV (or into --out-dir):

    /usr/bin/python3 examples/verification/plot_oblique.py docs/verification/oblique.csv
"""
import argparse
import csv
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

REGENERATE = ("cmake -S . -B build -DCMAKE_BUILD_TYPE=Release && "
              "cmake --build build -j2 --target verification_oblique && "
              "build/examples/verification/oblique --out docs/verification/oblique.csv && "
              "/usr/bin/python3 examples/verification/plot_oblique.py docs/verification/oblique.csv")
KAPPA = 4.0 / 3.0       # engine: k_t / (dF_n/dxi), eqs. (2.4) and (2.1)
NU = 0.34
KAPPA_MINDLIN = 2 * (1 - NU) / (2 - NU)


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        for k in r:
            r[k] = float(r[k])
    return rows


def slides(theta, mu, en=1.0):
    """Rigid-body criterion for sliding throughout: tan(theta) >= (7/2) mu (1 + e_n)."""
    return math.tan(math.radians(theta)) >= 3.5 * mu * (1 + en)


def rel(a, b):
    return a / b - 1


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv")
    ap.add_argument("--out-dir", default=None)
    args = ap.parse_args()
    out_dir = args.out_dir or os.path.dirname(os.path.abspath(args.csv))
    rows = [r for r in read(args.csv) if r["angle"] > 0]
    cases = []
    for r in rows:
        c = (r["mu"], r["speed"])
        if c not in cases:
            cases.append(c)

    def case(mu, v):
        return sorted([r for r in rows if r["mu"] == mu and r["speed"] == v], key=lambda r: r["angle"])

    # ---- plot -----------------------------------------------------------
    fig, axes = plt.subplots(1, 3, figsize=(16, 4.8))
    colors = {c: col for c, col in zip(cases, ["C0", "C1", "C2", "C3"])}
    for (mu, v) in cases:
        d = case(mu, v)
        th = [r["angle"] for r in d]
        col = colors[(mu, v)]
        lab = f"scene, mu = {mu:g}, {v:g} m/s"
        axes[0].plot(th, [r["vt_ratio"] for r in d], "o", ms=3, color=col, label=lab)
        axes[1].plot(th, [r["spin_norm"] for r in d], "o", ms=3, color=col, label=lab)
        axes[2].plot([r["psi1"] for r in d], [r["psi2"] for r in d], "o", ms=3, color=col, label=lab)
        axes[0].plot(th, [r["ode_vt_ratio"] for r in d], "-", lw=0.9, color=col, alpha=0.7)
        axes[1].plot(th, [r["ode_spin_norm"] for r in d], "-", lw=0.9, color=col, alpha=0.7)
        axes[2].plot([r["psi1"] for r in d], [r["ode_psi2"] for r in d], "-", lw=0.9, color=col, alpha=0.7)
        if (mu, v) == next(c for c in cases if c[0] == mu):  # theory once per mu
            gs = [r for r in d if r["gross_vt_ratio"] > -0.5]
            axes[0].plot([r["angle"] for r in gs], [r["gross_vt_ratio"] for r in gs], "k--", lw=0.9)
            axes[1].plot([r["angle"] for r in gs], [r["gross_spin_norm"] for r in gs], "k--", lw=0.9)
            axes[0].plot(th, [r["rigid_vt_ratio"] for r in d], ":", color="0.4", lw=1.2)
            axes[1].plot(th, [r["rigid_spin_norm"] for r in d], ":", color="0.4", lw=1.2)
    psi = np.linspace(0, 12, 100)
    axes[2].plot(psi, psi - 3.5 * KAPPA, "k--", lw=0.9, label="gross sliding: psi2 = psi1 - (7/2) kappa")
    axes[2].plot(psi, np.zeros_like(psi), ":", color="0.4", lw=1.2, label="rigid body: rolling (psi2 = 0)")
    axes[2].set_xlim(0, 12)
    axes[2].set_ylim(-2, 6)
    axes[0].plot([], [], "-", color="0.5", label="ODE of the engine's law (oblique_theory.hpp)")
    axes[0].plot([], [], "k--", label="gross sliding, 1 - (1 + e_n) mu / tan(theta)")
    axes[0].plot([], [], ":", color="0.4", label="rigid body (5/7 when rolling)")
    axes[0].set_ylim(0, 1.05)
    axes[1].set_ylim(0, 1.2)
    axes[0].set_xlabel("incidence angle theta (deg)")
    axes[1].set_xlabel("incidence angle theta (deg)")
    axes[0].set_ylabel("v_t' / v_t (centre)")
    axes[1].set_ylabel("omega' R / v_t")
    axes[2].set_xlabel("psi1 = kappa tan(theta) / (mu (1 + e_n)),  kappa = 4/3")
    axes[2].set_ylabel("psi2 = kappa V_s' / (mu (1 + e_n) v_n)")
    axes[0].legend(fontsize=7, loc="lower left")
    axes[2].legend(fontsize=7, loc="upper left")
    for ax in axes:
        ax.grid(True, alpha=0.3)
    fig.suptitle("elastic sphere (d = 1 mm, E = 1 MPa, nu = 0.34) on a wall, Mindlin-Coulomb friction: "
                 "tellin scene (dots, t_c/400) vs theory")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "oblique.png"), dpi=110)
    plt.close(fig)

    # ---- report -----------------------------------------------------------
    L = []
    w = L.append
    w("# Oblique impacts with friction")
    w("")
    w("Regenerate (about 1 s of run time, then the plot and this file):")
    w("")
    w("```sh")
    w(REGENERATE)
    w("```")
    w("")
    w("Sources: `examples/verification/oblique.cpp` (the runs, in a real `tellin::scene` through "
      "`scenarios/probe/collision.hpp`), `examples/verification/oblique_theory.hpp` (the theory), "
      "`examples/verification/plot_oblique.py` (plot, tables). Test: `tests/verification/test_oblique.cpp`. "
      "Data: `oblique.csv`.")
    w("")
    w("## Set-up")
    w("")
    w("A sphere of d = 1 mm (rho = 1050 kg/m^3, E = 1 MPa, nu = 0.34, paper table 1) hits a wall at a constant "
      "speed, incidence angle theta = 0..89 deg from the normal, without initial spin. Normal law eqs. (2.1)-(2.2) "
      "with A_gamma = 0 (elastic; gamma_t = gamma_n = 0 by eq. 2.5); friction `mindlin_coulomb`, eqs. (2.3)-(2.4), "
      "unchanged: k_t = (4/3) E* sqrt(R xi). Velocity Verlet, dt = t_c / 400 with t_c the Hertz collision time at "
      "the normal speed. Cases: mu = 0.4 at 0.01 m/s (main) and at 0.1 m/s, mu = 0.1 at 0.01 m/s.")
    w("")
    w("Sign convention: n points from the wall to the sphere, t along the incident tangential velocity, spins "
      "about n x t, so omega' > 0 is forward rolling and the contact point moves with V_s = v_t - R omega. "
      "From the tangential impulse J_t on a solid sphere (I = 2/5 m R^2): v_t' = v_t - J_t/m, "
      "omega' = (5/2) J_t / (m R) = (5/2)(v_t - v_t')/R, V_s' = V_s - (7/2) J_t/m.")
    w("")
    w("## Theory")
    w("")
    w("* **Gross sliding** (Maw, Barber & Fawcett 1976; Thornton, Cummins & Cleary 2011): J_t = mu (1 + e_n) m v_n, "
      "so v_t'/v_t = 1 - (1 + e_n) mu / tan(theta) and omega' R / v_t = (5/2)(1 + e_n) mu / tan(theta). It needs "
      "V_s' >= 0: tan(theta) >= (7/2) mu (1 + e_n), i.e. theta >= 70.35 deg for mu = 0.4 and 34.99 deg for "
      "mu = 0.1 (e_n = 1). **So at mu = 0.4 the gross-sliding regime starts near 70 deg, not at 60 deg**: at 60 deg "
      "the measured v_t'/v_t is 0.657 against 0.538 for sliding throughout.")
    w("* **Rigid-body Coulomb theory** below that angle: the contact point stops (rolling), v_t'/v_t = "
      "omega' R / v_t = 5/7.")
    w(f"* **Normalised angles** (Maw et al.; Thornton et al. 2011) psi1 = kappa tan(theta) / (mu (1 + e_n)), "
      f"psi2 = kappa V_s' / (mu (1 + e_n) v_n), with the **engine's own stiffness ratio kappa = k_t / k_n = 4/3** "
      f"(eq. 2.4 over the tangent stiffness dF_n/dxi = E* sqrt(R xi) of eq. 2.1) in place of Mindlin's "
      f"2 (1 - nu)/(2 - nu) = {KAPPA_MINDLIN:.3f} for nu = {NU}. Gross sliding is the line psi2 = psi1 - (7/2) kappa.")
    w("* **Stick-slip range.** Thornton's closed-form stick-slip theory is not derived here for this law: it "
      "rests on the incremental Mindlin-Deresiewicz tangential law (dF_t = k_t d delta), whereas eq. (2.4), as "
      "the paper writes it and the engine implements it, is the total-displacement form F_t = k_t(xi) delta; the "
      "two differ whenever xi changes while the contact sticks. Instead, `oblique::contact_ode` integrates the "
      "engine's law written out from the paper's equations (1-D along t, classical RK4 at t_c/20000, Coulomb cap "
      "as a projection of the spring, lever arm R - xi as in the engine). It is the same constitutive law, so it "
      "checks the scene's implementation (history, truncation, torque, rotation coupling), not the law.")
    w("")
    w("![oblique impacts](oblique.png)")
    w("")
    w("Dots: the scene; thin lines: the ODE of the engine's law; dashed: gross sliding; dotted: rigid body.")
    w("")
    w("## Agreement")
    w("")
    w("Largest |relative deviation| of the scene from gross-sliding theory, over the angles where the rigid-body "
      "criterion says the sphere slides throughout, and from the ODE over all angles 1..89 deg:")
    w("")
    w("| mu | speed (m/s) | gross-sliding angles | v_t'/v_t vs theory | omega' vs theory | max xi/R | "
      "v_t'/v_t vs ODE | omega' vs ODE | e_n |")
    w("|---|---|---|---|---|---|---|---|---|")
    summary = {}
    for (mu, v) in cases:
        d = case(mu, v)
        gs = [r for r in d if slides(r["angle"], mu)]
        dvt = max(abs(rel(r["vt_ratio"], r["gross_vt_ratio"])) for r in gs)
        dw = max(abs(rel(r["spin_norm"], r["gross_spin_norm"])) for r in gs)
        ovt = max(abs(rel(r["vt_ratio"], r["ode_vt_ratio"])) for r in d)
        ow = max(abs(rel(r["spin_norm"], r["ode_spin_norm"])) for r in d)
        worst_w = max(d, key=lambda r: abs(rel(r["spin_norm"], r["ode_spin_norm"])))
        summary[(mu, v)] = (gs, dvt, dw, ovt, ow, worst_w)
        en = min(r["en"] for r in d)
        w(f"| {mu:g} | {v:g} | {gs[0]['angle']:.0f}-{gs[-1]['angle']:.0f} deg | {dvt:.1e} | {dw:.1e} | "
          f"{max(r['max_overlap_over_R'] for r in d):.1e} | {ovt:.1e} | {ow:.1e} (at {worst_w['angle']:.0f} deg) | "
          f">= {en:.7f} |")
    w("")
    main_case = cases[0]
    gs, dvt, dw, ovt, ow, worst = summary[main_case]
    w(f"* **Gross sliding.** The centre's tangential rebound matches 1 - (1 + e_n) mu / tan(theta) to {dvt:.0e} "
      f"(mu = {main_case[0]:g}, {main_case[1]:g} m/s). The spin is low by up to {dw * 100:.2f} %: the engine puts "
      "the contact point on the wall, so the torque arm and the contact-point velocity use R - xi instead of R "
      "(`scene.hpp`, boundary_contact: a = dist), and the force-weighted mean of xi/R is of that order. At 0.1 m/s "
      f"the overlap is {summary[cases[1]][0][0]['max_overlap_over_R'] / gs[0]['max_overlap_over_R']:.1f} times "
      f"larger and so is the spin deficit ({summary[cases[1]][2] * 100:.2f} %); the ODE with the same arm "
      "reproduces it. `tests/verification/test_oblique.cpp` asserts 1e-3 on v_t'/v_t and 1 % on the spin for "
      "theta = 71-89 deg at mu = 0.4 and 40-89 deg at mu = 0.1 (0.01 m/s).")
    first_slide = next(r for r in case(*main_case) if abs(rel(r["vt_ratio"], r["gross_vt_ratio"])) < 1e-5)
    w(f"* **Onset.** With tangential compliance the sphere slides throughout from theta = "
      f"{first_slide['angle']:.0f} deg at mu = {main_case[0]:g} (v_t'/v_t equal to the gross-sliding value), a "
      "little below the rigid-body 70.35 deg; there psi2 < 0 (the contact point leaves slightly reversed while "
      "the capped spring still pushes one way).")
    conv = read(args.csv[:-4] + "_convergence.csv") if args.csv.endswith(".csv") else []
    c1 = sorted([r for r in conv if r["angle"] == 1], key=lambda r: r["steps_per_collision"])
    conv_text = ""
    if c1:
        conv_text = (" (at 1 deg, relative spin deviation from the ODE at t_c/N: " + ", ".join(
            f"N = {r['steps_per_collision']:.0f}: {rel(r['spin_norm'], r['ode_spin_norm']):+.1e}" for r in c1) +
            "; `oblique_convergence.csv`)")
    w(f"* **Stick-slip range.** The scene follows the ODE of its own law to {ovt:.0e} in v_t'/v_t and {ow * 100:.1f} % "
      f"in omega' (largest at {worst['angle']:.0f} deg, where the contact first sticks); the deviation is the "
      f"scene's time-step error, first order in dt because of the stick-slip switches{conv_text}.")
    d = case(*main_case)
    top = max((r for r in d if r["angle"] < 45), key=lambda r: r["vt_ratio"])
    low = min((r for r in d if r["angle"] > top["angle"] and not slides(r["angle"], main_case[0])),
              key=lambda r: r["vt_ratio"])
    r1 = d[0]
    neg = [r["psi1"] for r in d if r["psi2"] < 0]
    neg_from, neg_to = (min(neg), max(neg)) if neg else (float("nan"), float("nan"))
    energy1 = r1["vt_ratio"] ** 2 + 0.4 * r1["spin_norm"] ** 2  # (v_t'^2 + (2/5) R^2 omega'^2) / v_t^2
    w(f"* **Measured curve at small angles.** The rebound is far from the rigid-body 5/7: at mu = {main_case[0]:g}, "
      f"v_t'/v_t goes from {r1['vt_ratio']:.3f} at {r1['angle']:.0f} deg up to {top['vt_ratio']:.3f} at "
      f"{top['angle']:.0f} deg, then down to {low['vt_ratio']:.3f} at {low['angle']:.0f} deg before the "
      f"gross-sliding branch. In the normalised variables the three cases fall on one curve (right panel): "
      f"tan(theta) / (mu (1 + e_n)) is the similarity parameter, as in Maw et al. (kappa only scales the axes). "
      f"psi2 > 0 (the contact point leaves still "
      f"moving forward) up to psi1 = {neg_from:.2f}, psi2 < 0 (reversed) from there to psi1 = {neg_to:.2f}, then "
      "the gross-sliding line (for Mindlin's incremental law Maw et al. find psi2 < 0 already at low psi1). The cap mu F_n of eq. (2.3) vanishes with xi at the end of every "
      "contact, so a contact that still holds spring displacement ends by slipping, which dissipates: after the "
      f"{r1['angle']:.0f} deg impact the tangential plus rotational kinetic energy is {energy1 * 100:.0f} % of the "
      "incident tangential one, although the contact starts in stick (2 tan(theta) < mu below 11.3 deg: with "
      "F_t = k_t delta and F_n = (2/3) E* sqrt(R) xi^{3/2}, the ratio F_t / F_n = 2 delta / xi starts at 2 tan(theta)).")
    w("")
    w("## Table (mu = 0.4, 0.01 m/s; every 5 deg)")
    w("")
    w("| theta (deg) | psi1 | v_t'/v_t | theory | ODE | omega' R / v_t | theory | ODE | V_s'/V_s | psi2 | "
      "rebound angle (deg) |")
    w("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in case(*main_case):
        a = r["angle"]
        if a % 5 and a not in (1, 69, 71, 89):
            continue
        sl = slides(a, main_case[0])
        th_vt = f"{r['gross_vt_ratio']:.6f}" if sl else f"({r['rigid_vt_ratio']:.4f})"
        th_w = f"{r['gross_spin_norm']:.6f}" if sl else f"({r['rigid_spin_norm']:.4f})"
        w(f"| {a:.0f} | {r['psi1']:.3f} | {r['vt_ratio']:.6f} | {th_vt} | {r['ode_vt_ratio']:.6f} | "
          f"{r['spin_norm']:.6f} | {th_w} | {r['ode_spin_norm']:.6f} | {r['vs_ratio']:+.4f} | {r['psi2']:+.3f} | "
          f"{r['rebound_angle_deg']:.3f} |")
    w("")
    w("\"theory\" is gross sliding where the rigid-body criterion says the sphere slides throughout, otherwise (in "
      "brackets) the rigid-body rolling value 5/7. The other cases are in `oblique.csv`.")
    w("")
    with open(os.path.join(out_dir, "oblique.md"), "w") as f:
        f.write("\n".join(L))
    print(f"wrote {out_dir}/oblique.md and oblique.png")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Independent checks of a figures run (issue 19): each value recomputed by
another route than the pipeline's, so a wrong pipeline fails here.

  check_figures.py RUN_ROOT FIGURES_DIR

- T_c/T of every case from eq. (3.2), T_c/T = m_s / (P_s L T^2) with the
  paper's P_s L = 2.91 N/m, against the summary;
- phi0 of the frictional beds in [0.55, 0.66], of the frictionless ones in
  [0.60, 0.70] (denser without friction; the paper has 0.60 and 0.64);
- figure 6's retardations against a recomputation from the series alone: the
  wing reversals found from the `opening` column (not from the period), the
  swimmer's reversal as the first sample whose velocity has the new stroke's
  sign (opening pushes +y), dt_R to within 1 % of T and the same stroke and
  sign of dy_R;
- the values.csv rows of figure 2's dy/L against the summaries' per-cycle
  values (mean of cycles 2..n);
- every contact probe's wing angle and stroke against the series at the
  probe's time (the probe schedule checked by the stroke as recorded);
- figure 7's dN_c recounted from the probe files with F_c recomputed as the
  (floor(qN)+1)-th largest force of the medium's base-case static bed, the
  closed and open states picked by the probes' own attributes;
- figure 11's <F> of each static bed recomputed from its probe;
- figure 8's after-reversal ratios (mobilised mass, sum m|v|, |F_y|) from the
  probe files' own times and the series, the reversals at (k + 1/2) T and
  (k + 1) T, cycles after the first;
- figure 12's per-medium thresholds: S^-1(q) of each base case's static bed
  recomputed from its probe, and dN_c at q = 1e-3 equal to figure 5's dN_c
  (the per-medium q = 1e-3 threshold is F_c);
- every force row of values.csv has its twin scaled by (d_paper/d)^2
  (H0_paper/H0), d from the base case's L/d and H0 from its bed;
- figure 5's region-of-interest flag from the probe's own ROI size and the
  summary's gap;
- figure 3's vortices: at each core fig03_vortex.csv names, lambda_ci
  recomputed from the eigenvalues of the velocity gradient (numpy's eigvals
  of central differences of fig03.csv's field), the circulation's sign that
  of the vorticity there, and the reported core among the valid bins;
- figure 4a's strong contacts between the hubs recounted from each snapshot
  with the contact points the engine wrote (not the centres' midpoints) and
  the gap from the snapshot's own parameters: within 5 % of the swimmer-box
  count (or 2 contacts), and no part larger than its whole.
Exits 1 with the failed checks listed.
"""
import csv
import math
import os
import sys
import tomllib

import h5py
import numpy as np

PS_L, L = 2.91, 15e-3
fails, checks = [], 0


def check(ok, what):
    global checks
    checks += 1
    if not ok:
        fails.append(what)
    return ok


def summary(d):
    with open(os.path.join(d, "summary.toml"), "rb") as f:
        return tomllib.load(f)


def reversals_from_series(path):
    """[(t_rev, stroke that ended, dt_R, dy_R)] from the series' own columns."""
    with h5py.File(path, "r") as h:
        t, y, v, op = (np.asarray(h[k]) for k in ("t", "y", "ydot", "opening"))
    out = []
    for k in range(1, len(t)):
        if op[k] == op[k - 1]:
            continue
        t_rev = 0.5 * (t[k - 1] + t[k])
        ended = "opening" if op[k - 1] > 0.5 else "closing"
        sign = -1.0 if ended == "opening" else 1.0  # the new stroke's direction
        j = next((i for i in range(k - 1, len(t)) if sign * v[i] > 0), None)
        if j is None:
            continue
        out.append((t_rev, ended, t[j] - t_rev, np.interp(t[j], t, y) - np.interp(t_rev, t, y)))
    return out


_dirs = {}
unchecked = set()  # cases the figures name that have no run directory here, and snapshots a run did not write


def case_dir(root, figdir, name):
    """A case's run directory: its own, or, for a case that is the same run as
    another (figures.py runs such cases once), the directory whose summary has
    the identity the figures' CSV comment lines name for it; None (and the
    case listed as not checked) when neither is here: a figure drawn from the
    case's record (scripts/case_records.py) after its directory was removed."""
    if os.path.isdir(os.path.join(root, name)):
        return os.path.join(root, name)
    if not _dirs:
        import re
        named = {}
        for f in os.listdir(figdir):
            if f.endswith(".csv"):
                with open(os.path.join(figdir, f)) as fh:
                    for line in fh:
                        m = re.match(r"# run (\S+): identity (\S+),", line)
                        if m:
                            named[m.group(1)] = m.group(2)
        by_identity = {}
        for d in os.listdir(root):
            if os.path.exists(os.path.join(root, d, "summary.toml")):
                by_identity[summary(os.path.join(root, d)).get("identity_digest")] = os.path.join(root, d)
        _dirs.update({n: by_identity[i] for n, i in named.items() if i in by_identity})
    if name not in _dirs:
        unchecked.add(name)
    return _dirs.get(name)


def probe_attrs(path):
    with h5py.File(path, "r") as h:
        return {k: h[k][()] for k in ("time", "theta_deg", "opening", "static", "cycle")}


def check_probes(root):
    """Each probe's angle and stroke against the series at its time."""
    n = 0
    for name in sorted(os.listdir(root)):
        pdir = os.path.join(root, name, "probes")
        # a run still going has probes its series (written at checkpoints) does not reach yet
        if not os.path.isdir(pdir) or not os.path.exists(os.path.join(root, name, "summary.toml")):
            continue
        with h5py.File(os.path.join(root, name, "series.h5"), "r") as h:
            t, th, op = (np.asarray(h[k]) for k in ("t", "theta_deg", "opening"))
        dth = np.median(np.abs(np.diff(th)))  # the stroke's rotation per output interval
        for f in sorted(os.listdir(pdir)):
            a = probe_attrs(os.path.join(pdir, f))
            n += 1
            k = int(np.argmin(np.abs(t - a["time"])))
            what = f"{name}/probes/{f}"
            check(abs(th[k] - a["theta_deg"]) <= 1.01 * dth + 1e-9, f"{what}: theta {a['theta_deg']} vs {th[k]:.4g} in the series")
            # at a reversal the series row may be either stroke; elsewhere the strokes must agree
            interior = 20 + 1e-6 < a["theta_deg"] < 80 - 1e-6
            if interior and not a["static"]:
                check(bool(op[k] > 0.5) == bool(a["opening"]), f"{what}: the series says {'opening' if op[k] > 0.5 else 'closing'}")
    return n


def recount_delta(case_dir, f_c):
    """dN_c per cycle from the probe files: closed = closing at 20 deg, open = opening at 80 deg, same cycle."""
    counts = {}
    pdir = os.path.join(case_dir, "probes")
    for f in os.listdir(pdir):
        with h5py.File(os.path.join(pdir, f), "r") as h:
            th, op, st, cyc = h["theta_deg"][()], h["opening"][()], h["static"][()], int(h["cycle"][()])
            if st:
                continue
            state = "closed" if (not op and abs(th - 20) < 1e-6) else "open" if (op and abs(th - 80) < 1e-6) else None
            if state:
                force, roi = np.asarray(h["contacts/force"]), np.asarray(h["contacts/in_roi"]) > 0
                counts.setdefault(cyc, {})[state] = int(np.count_nonzero(roi & (force > f_c)))
    return [v["closed"] - v["open"] for k, v in sorted(counts.items()) if len(v) == 2]


def check_strong_placement(root, figdir):
    path = os.path.join(figdir, "fig04_a.csv")
    if not os.path.exists(path):
        return
    with open(path) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    d = case_dir(root, figdir, "geom_S11")
    if d is None:
        return
    run = summary(d)
    cycles = run["cycles"]
    snapshots = bool(run["config"]["output"]["snapshot_angles"])  # a rerun for figure 7's records asks for none
    if not snapshots:
        unchecked.add("geom_S11's snapshots (its run here wrote none)")
    for r in rows:
        n, near, between, behind = (int(r[k]) for k in ("strong_contacts", "strong_at_swimmer", "strong_between_hubs",
                                                          "strong_behind_wings"))
        what = f"fig04_a {r['stroke']} {r['theta_deg']} deg"
        check(between + behind <= near <= n, f"{what}: between {between} + behind {behind} > at swimmer {near} > {n}")
        if not snapshots:
            continue
        # the snapshot the figure drew (its panel-a pairing of reversal instants)
        stroke, a = r["stroke"], int(r["theta_deg"])
        k = cycles - 1
        if stroke == "opening" and a == 20:
            stroke, k = "closing", cycles - 2
        elif stroke == "closing" and a == 80:
            stroke = "opening"
        snap = os.path.join(d, f"snap_c{k}_{stroke}_{a}deg.h5")
        if not check(os.path.exists(snap), f"{what}: {snap} missing from a run that asked for snapshots"):
            continue
        with h5py.File(snap, "r") as h:
            gap = float(h["parameters/swimmer.gap"][()])
            wing = float(h["parameters/swimmer.wing_length"][()])
            f_ = np.linalg.norm(np.asarray(h["contacts/pair/normal_force"]) + np.asarray(h["contacts/pair/tangential_force"]), axis=1)
            point = np.asarray(h["contacts/pair/point"]) - np.asarray(h["bodies/frame_origin"])[0]
        strong = np.argsort(f_)[len(f_) - n:]  # the n largest
        x, y, z = point[strong].T
        box = (np.abs(y) < 1.2 * wing) & (np.abs(z) < 0.7 * wing) & (np.abs(x) < gap / 2 + 1.2 * wing)
        recount = int((box & (np.abs(x) < gap / 2)).sum())
        check(abs(recount - between) <= max(2, 0.05 * near), f"{what}: {between} between the hubs, {recount} recounted")


def read_rows(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def values_rows(figdir):
    path = os.path.join(figdir, "values.csv")
    if not os.path.exists(path):
        return {}
    with open(path) as f:
        return {(r["figure"], r["quantity"]): r for r in csv.DictReader(f)}


def check_after_reversal(root, figdir, values):
    """Figure 8: the ratio after opening / after closing of the largest value within T/4 of each reversal."""
    for case in ("inertia_mu0_m0.60_T2", "inertia_mu0_m2.38_T0.05"):
        d = case_dir(root, figdir, case)
        if d is None or ("8", f"after_reversal_mass_opening_over_closing_{case}") not in values:
            continue
        m = summary(d)
        T, cycles = m["period"], m["cycles"]
        times, mass, mom = [], [], []
        for f in os.listdir(os.path.join(d, "probes")):
            with h5py.File(os.path.join(d, "probes", f), "r") as h:
                if h["static"][()]:
                    continue
                times.append(float(h["time"][()])), mass.append(float(h["mobilised/mass"][()]))
                mom.append(float(h["mobilised/momentum"][()]))
        times, mass, mom = np.array(times), np.array(mass), np.array(mom)
        with h5py.File(os.path.join(d, "series.h5"), "r") as h:
            t, fy = np.asarray(h["t"]), np.abs(np.asarray(h["Fy_total"]))
        for key, probe_values in (("mass", mass), ("momentum", mom), ("Fy", None)):
            ratios = []
            for k in range(1, cycles):
                peak = []
                for t_rev in ((k + 0.5) * T, (k + 1.0) * T):
                    if probe_values is None:
                        w = (t >= t_rev - 1e-9 * T) & (t <= t_rev + 0.25 * T + 1e-9 * T)
                        peak.append(fy[w].max() if w.any() and t[-1] >= t_rev + 0.25 * T - 1e-6 * T else None)
                    else:
                        w = (times >= t_rev - 1e-6 * T) & (times <= t_rev + 0.25 * T + 1e-6 * T)
                        peak.append(probe_values[w].max() if w.any() else None)
                if None not in peak and peak[1] > 0:
                    ratios.append(peak[0] / peak[1])
            r = values[("8", f"after_reversal_{key}_opening_over_closing_{case}")]
            if len(ratios) >= 2:
                check(abs(float(r["ours"]) - np.mean(ratios)) <= 1e-9 * max(1.0, abs(np.mean(ratios))),
                      f"fig08 {case} {key} after reversal: {r['ours']} vs {np.mean(ratios):.9g} recomputed")


def check_medium_thresholds(root, figdir, values):
    """Figure 12's per-medium S^-1(q) from the base cases' static probes, and its q = 1e-3 dN_c = figure 5's."""
    for medium, base in (("mu0.4", "geom_S11"), ("mu0", "geom_mu0")):
        d = case_dir(root, figdir, base)
        if d is None or not os.path.exists(os.path.join(d, "probes", "static.h5")):
            continue
        with h5py.File(os.path.join(d, "probes", "static.h5"), "r") as h:
            forces = np.sort(np.asarray(h["contacts/force"]))[::-1]
        for q in (5e-4, 1e-3, 2e-3):
            r = values.get(("12", f"S_inverse_{q:g}_{medium}_of_medium"))
            if r is not None:
                want = 1e3 * forces[int(math.floor(q * len(forces)))]
                check(abs(float(r["ours"]) - want) <= 1e-8 * want, f"fig12 S^-1({q:g}) of {medium}: {r['ours']} vs {want:.9g} mN")
    path = os.path.join(figdir, "fig12_medium.csv")
    if os.path.exists(path):
        rows = [r for r in read_rows(path) if r["threshold"] == "q=1e-3" and r["quantity"] == "dN_c"]
        for r in rows:
            five = values.get(("5", f"dN_c_{r['case']}"))
            if five is not None:
                check(abs(float(r["mean"]) - float(five["ours"])) <= 1e-9 * max(1.0, abs(float(five["ours"]))),
                      f"fig12 per-medium q = 1e-3 dN_c of {r['case']} {r['mean']} vs figure 5's {five['ours']}")
        check(any(r["case"] == "geom_mu0" for r in rows), "fig12_medium.csv includes the mu = 0 case")


def check_scaled_forces(root, figdir, values):
    """Each force row's twin: ours (d_paper/d)^2 (H0_paper/H0), from the base case's own L/d and bed depth."""
    d = case_dir(root, figdir, "geom_S11")
    if d is None:
        return
    m = summary(d)
    diameter = 15e-3 / float(m["L_over_d"])
    depth = {"ci": 18e-3, "tiny": 22.5e-3, "small": 26e-3, "medium": 32.5e-3, "full": 32.5e-3}[m["preset"]]
    k = (1e-3 / diameter) ** 2 * (32.5e-3 / depth)
    forces = [r for key, r in values.items() if r["unit"] == "mN" and not key[1].endswith("_scaled_to_paper")]
    for r in forces:
        twin = values.get((r["figure"], r["quantity"] + "_scaled_to_paper"))
        if check(twin is not None, f"values.csv {r['quantity']} has a scaled twin") and r["ours"]:
            check(abs(float(twin["ours"]) - k * float(r["ours"])) <= 1e-8 * abs(k * float(r["ours"])),
                  f"values.csv {r['quantity']}: scaled {twin['ours']} vs {k * float(r['ours']):.9g}")


def check_roi_flags(root, figdir):
    """Figure 5's roi_holds_swimmer from the probe's ROI size and the summary's gap and L/d."""
    path = os.path.join(figdir, "fig05.csv")
    if not os.path.exists(path):
        return
    for r in read_rows(path):
        name = r["case"].replace(" (fixed S/d)", "")
        d = case_dir(root, figdir, name) if r["variant"] not in ("skipped", "one_wing") else None
        if d is None or not os.path.exists(os.path.join(d, "probes", "static.h5")):
            continue
        with h5py.File(os.path.join(d, "probes", "static.h5"), "r") as h:
            half = float(np.asarray(h["roi/size"])[0]) / 2
        m = summary(d)
        reach = float(m["S_over_d"]) * 15e-3 / float(m["L_over_d"]) / 2 + 15e-3 * math.sin(math.radians(m["theta_o"])) + 0.5e-3
        check(int(r["roi_holds_swimmer"]) == int(reach <= half), f"fig05 {r['case']}: ROI flag {r['roi_holds_swimmer']}, "
              f"tips at {reach * 1e3:.1f} mm against the ROI's {half * 1e3:.1f} mm")


def check_vortices(figdir):
    """Figure 3: each vortex found, against lambda_ci from eigvals and the vorticity's sign at its core."""
    path, field = os.path.join(figdir, "fig03_vortex.csv"), os.path.join(figdir, "fig03.csv")
    if not (os.path.exists(path) and os.path.exists(field)):
        return
    rows = read_rows(field)
    for v in read_rows(path):
        if not v["x"]:
            continue
        part = [r for r in rows if r["stroke"] == v["stroke"] and r["theta_deg"] == v["theta_deg"]]
        xs, ys = sorted({float(r["x_rel"]) for r in part}), sorted({float(r["y_rel"]) for r in part})
        at = {(float(r["x_rel"]), float(r["y_rel"])): r for r in part}
        j, i = xs.index(float(v["x"])), ys.index(float(v["y"]))

        def u(jj, ii):
            r = at[(xs[jj], ys[ii])]
            return np.array([float(r["ux"]), float(r["uy"])]), r["valid"] == "1" and r["masked"] == "0"

        (ue, ok1), (uw, ok2), (un, ok3), (us, ok4) = u(j + 1, i), u(j - 1, i), u(j, i + 1), u(j, i - 1)
        what = f"fig03 vortex {v['stroke']} {v['theta_deg']} deg {v['side']}"
        if not check(ok1 and ok2 and ok3 and ok4, f"{what}: a neighbour of the core is not a valid bin"):
            continue
        # [[dux/dx, dux/dy], [duy/dx, duy/dy]] by central differences (the CSV keeps 6 digits: agree to 1e-4)
        grad = np.column_stack([(ue - uw) / (xs[j + 1] - xs[j - 1]), (un - us) / (ys[i + 1] - ys[i - 1])])
        lam = float(np.max(np.abs(np.linalg.eigvals(grad).imag)))
        want = float(v["lambda_ci_over_omega"]) * float(v["omega"])
        check(abs(lam - want) <= 1e-4 * want, f"{what}: lambda_ci {want:.6g} 1/s, {lam:.6g} from eigvals")
        vort = grad[1, 0] - grad[0, 1]
        check(vort * float(v["circulation_m2_per_s"]) > 0, f"{what}: circulation {v['circulation_m2_per_s']} against vorticity {vort:.3g}")


def main(root, figdir):
    for name in sorted(os.listdir(root)):
        d = os.path.join(root, name)
        if not os.path.exists(os.path.join(d, "summary.toml")):
            continue
        m = summary(d)
        tc = m["mass"] / (PS_L * m["period"] ** 2)
        check(abs(tc - m["Tc_over_T"]) <= 1e-3 * tc, f"{name}: T_c/T {m['Tc_over_T']} vs eq. 3.2 {tc:.4g}")
        lo, hi = (0.60, 0.70) if m["mu"] == 0 else (0.55, 0.66)
        check(lo <= m["phi0"] <= hi, f"{name}: phi0 = {m['phi0']} outside [{lo}, {hi}]")
    ret_csv = os.path.join(figdir, "fig06_retardation.csv")
    if os.path.exists(ret_csv):
        with open(ret_csv) as f:
            rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
        for case in sorted({r["case"] for r in rows}):
            d = case_dir(root, figdir, case)
            if d is None:
                continue
            T = summary(d)["period"]
            indep = reversals_from_series(os.path.join(d, "series.h5"))
            for r in (r for r in rows if r["case"] == case and r["found"] == "1"):
                tr = float(r["t_reversal_over_T"]) * T
                near = min(indep, key=lambda q: abs(q[0] - tr), default=None)
                what = f"{case} reversal at t/T = {r['t_reversal_over_T']}"
                if near is None or abs(near[0] - tr) > 0.01 * T:
                    check(False, f"{what}: no wing reversal there in the series")
                    continue
                check(near[1] == r["stroke"], f"{what}: the series says the {near[1]} stroke ended, the figure says {r['stroke']}")
                check(abs(near[2] / T - float(r["dt_R_over_T"])) <= 0.01,
                      f"{what}: dt_R/T {r['dt_R_over_T']} vs {near[2] / T:.4g} from the series")
                dy = float(r["dy_R_over_L"])
                if abs(dy) > 1e-3:
                    check(math.copysign(1, dy) == math.copysign(1, near[3]), f"{what}: dy_R sign {dy} vs {near[3] / L:.3g}")
    asym_csv = os.path.join(figdir, "fig07.csv")
    if os.path.exists(asym_csv):
        with open(asym_csv) as f:
            rows = [r for r in csv.DictReader(line for line in f if not line.startswith("#")) if r["medium"] != "not run"]
        for r in rows:
            d = case_dir(root, figdir, r["case"])
            if d is None:
                continue
            m = summary(d)
            if m["Tc_over_T"] >= 1:  # a retardation longer than a stroke: the two estimates need not pair the same reversals
                continue
            T = m["period"]
            by = {}
            for t_rev, ended, dt, dy in reversals_from_series(os.path.join(d, "series.h5")):
                by.setdefault(int(round(t_rev / T - (0.5 if ended == "opening" else 1.0))), {})[ended] = (dt / T, dy / L)
            dys = [abs(v["closing"][1]) - abs(v["opening"][1]) for k, v in sorted(by.items()) if len(v) == 2]
            dts = [v["closing"][0] - v["opening"][0] for k, v in sorted(by.items()) if len(v) == 2]
            rest = lambda v: v[1:] if len(v) > 1 else v
            if rest(dts):
                check(abs(sum(rest(dts)) / len(rest(dts)) - float(r["dtR_asym_over_T"])) <= 0.01,
                      f"fig07 {r['case']}: dt_R asymmetry {r['dtR_asym_over_T']} vs {sum(rest(dts)) / len(rest(dts)):.4g}")
                check(abs(sum(rest(dys)) / len(rest(dys)) - float(r["dyR_asym_over_L"])) <= 0.01,
                      f"fig07 {r['case']}: dy_R asymmetry {r['dyR_asym_over_L']} vs {sum(rest(dys)) / len(rest(dys)):.4g}")
    probes_checked = check_probes(root)
    check(probes_checked > 0 or not os.path.exists(os.path.join(figdir, "fig11.csv")), "no probe files to check")
    fc = {}
    for medium, base in (("mu0.4", "geom_S11"), ("mu0", "geom_mu0")):
        d = case_dir(root, figdir, base)
        if d is None:  # the base case did not run, or its directory is gone
            continue
        f = os.path.join(d, "probes", "static.h5")
        if os.path.exists(f):
            with h5py.File(f, "r") as h:
                forces = np.sort(np.asarray(h["contacts/force"]))[::-1]
            fc[medium] = forces[int(math.floor(1e-3 * len(forces)))]
            fc[medium + "_mean"] = forces.mean()
    if os.path.exists(asym_csv):
        with open(asym_csv) as f:
            rows = [r for r in csv.DictReader(line for line in f if not line.startswith("#")) if r["medium"] != "not run"]
        for r in rows:
            if r["medium"] not in fc or r["dN_c"] == "":
                continue
            d = case_dir(root, figdir, r["case"])
            dn = recount_delta(d, fc[r["medium"]]) if d else None
            if dn:
                rest = dn[1:] if len(dn) > 1 else dn
                check(abs(sum(rest) / len(rest) - float(r["dN_c"])) <= 1e-6 * max(1, abs(float(r["dN_c"]))),
                      f"fig07 {r['case']}: dN_c {r['dN_c']} vs {sum(rest) / len(rest):.6g} recounted from the probes")
    values = os.path.join(figdir, "values.csv")
    if os.path.exists(values):
        with open(values) as f:
            for r in csv.DictReader(f):
                if r["figure"] == "2" and r["quantity"].startswith("dy_over_L_"):
                    variant = r["quantity"][len("dy_over_L_"):]
                    case = {"base": "geom_S11", "rods": "geom_rods", "frictionless": "geom_mu0"}[variant]
                    d = case_dir(root, figdir, case)
                    if d is None:
                        continue
                    dy = summary(d)["dy_over_L_per_cycle"]
                    rest = dy[1:] if len(dy) > 1 else dy
                    check(abs(float(r["ours"]) - sum(rest) / len(rest)) <= 1e-6, f"values.csv {r['quantity']}")
                for medium in ("mu0.4", "mu0"):
                    if r["figure"] == "11" and r["quantity"] == f"mean_force_{medium}_static_bed" and medium + "_mean" in fc:
                        check(abs(float(r["ours"]) - 1e3 * fc[medium + "_mean"]) <= 1e-6 * float(r["ours"]),
                              f"values.csv {r['quantity']} {r['ours']} vs {1e3 * fc[medium + '_mean']:.6g} mN from the probe")
    check_strong_placement(root, figdir)
    vals = values_rows(figdir)
    check_after_reversal(root, figdir, vals)
    check_medium_thresholds(root, figdir, vals)
    check_scaled_forces(root, figdir, vals)
    check_roi_flags(root, figdir)
    check_vortices(figdir)
    if unchecked:
        print(f"not checked: {len(unchecked)} case(s) or snapshot(s) not under {root} (cases drawn from their records): "
              + ", ".join(sorted(unchecked)))
    for f_ in fails:
        print("FAIL:", f_)
    print(f"{checks} checks, {len(fails)} failed")
    return 1 if fails or checks == 0 else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))

#!/usr/bin/env python3
"""The paper's readings in the figure code, each on a synthetic input whose
answer is known, and on one where it must fail (no simulation; seconds):

- figure 9: eq. (3.3) fitted over T_c/T <= 0.33 recovers beta and n of data
  made from it, while the fit over every point does not once |dy/L| turns
  down past 0.33; the verdict rule (within two standard errors) rejects a fit
  far from the paper's values;
- figure 8: the after-reversal ratio calls a side larger only beyond two
  standard errors over the cycles, and takes its window from the probes' own
  times;
- figure 5: the region of interest holds the swimmer at S = 22 mm, not at
  S = 33 mm (the wing tips at 31.3 mm);
- values.csv: a force row gets its twin scaled by (d_paper/d)^2 (H0_paper/H0),
  once, however often the file is rewritten;
- figure 3: a mirror-symmetric shear flow (opposite mean vorticity on the two
  sides, no rotation) has no vortex; a Lamb-Oseen pair of known circulation is
  found at its place with the circulation its loop encloses;
- case records, version 3: every count a figure reads is kept and read back
  equal to a recount of the raw forces; a version-2 record refuses them;
- F_c of a medium is its S^-1(q) at q = 0.1 %, and a base case without its
  static bed gives neither;
- the time-step study calls a paired difference from dt converged only within
  two standard errors of the seeds' mean at dt.
"""
import importlib.util
import json
import math
import os
import sys
import tempfile
import types

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import case_records as CR  # noqa: E402
import figures  # noqa: E402

fails, checks = [], 0


def check(ok, what):
    global checks
    checks += 1
    print(("ok:   " if ok else "FAIL: ") + what)
    if not ok:
        fails.append(what)
    return ok


def module(folder):
    path = os.path.join(ROOT, "examples", folder, "figure.py")
    spec = importlib.util.spec_from_file_location(folder, path)
    m = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(m)
    return m


# ---- figure 9: eq. (3.3) over the ranges -------------------------------------------------------
fig9 = module("fig09_inertia")
rng = np.random.default_rng(7)
xs = [5e-5, 1e-3, 4e-3, 1e-2, 3e-2, 0.1, 0.2, 0.327, 1.31, 4.09]
points = []
for i, x in enumerate(xs):
    z = -0.24 * x ** 0.44 * (1 + 0.01 * rng.standard_normal())
    if x > 0.33:  # past 0.33 |dy/L| turns back down (the gaseous regime the paper warns of)
        z = -0.24 * 0.33 ** 0.44 * 0.33 / x
    points.append({"name": f"inertia_mu0.4_case{i}", "medium": "mu0.4", "x": x, "z_both": z, "z_frictional": z})
points.append({"name": "inertia_mu0_m0.012_T0.05", "medium": "mu0", "x": 0.0017, "z_both": -0.24 * 0.0017 ** 0.44,
               "z_frictional": -0.24 * 0.0017 ** 0.44})
table = {(r[0], r[1], r[2]): r[:3] + r[4:] for r in fig9.fit_table(points) if r[3] == "both"}
capped, every = table[("to_0.33", True, "both")], table[("all", True, "both")]
check(abs(capped[4] - 0.24) < 0.01 and abs(capped[6] - 0.44) < 0.01,
      f"fig 9: the fit over T_c/T <= 0.33 recovers beta 0.24, n 0.44 ({capped[4]:.3f}, {capped[6]:.3f}: {capped[8]})")
check(every[6] < 0.40 and not every[8].startswith("reproduced"),
      f"fig 9: over every point the turn past 0.33 pulls n down ({every[6]:.3f}: {every[8]})")
check(table[("to_0.33", False, "both")][3] == capped[3] - 1,
      "fig 9: 'without the mixed cases' leaves out the 0.012 g swimmer at T = 0.05 s")
check(fig9.fit_verdict(0.12, 0.02, 0.14, 0.05).startswith("not reproduced")
      and fig9.fit_verdict(0.24, 0.05, 0.14, 0.05).startswith("partly"),
      "fig 9: the verdict rejects n = 0.14 +/- 0.05 against the paper's 0.44")

# ---- figure 8: after each reversal -------------------------------------------------------------
fig8 = module("fig08_frictionless_inertia")
m, se, verdict = fig8.reversal_asymmetry([1.30, 1.25, 1.35, 1.28], [1.0, 1.0, 1.0, 1.0])
check(verdict == "larger after the opening stroke" and abs(m - 1.295) < 1e-9, f"fig 8: 1.30 +/- 0.02 is larger after opening ({verdict})")
m, se, verdict = fig8.reversal_asymmetry([1.5, 0.6, 1.4, 0.7], [1.0, 1.0, 1.0, 1.0])
check(verdict == "no difference beyond 2 se", f"fig 8: a noisy ratio {m:.2f} +/- {se:.2f} calls neither ({verdict})")
m, se, verdict = fig8.reversal_asymmetry([0.78, 0.80, 0.79, 0.81], [1.0, 1.0, 1.0, 1.0])
check(verdict == "larger after the closing stroke", f"fig 8: 0.80 is larger after closing ({verdict})")


class FakeProbe:
    def __init__(self, cycle, opening, theta, time, mass):
        self.cycle, self.opening, self.theta, self.time, self.static = cycle, opening, theta, time, False
        self.mobilised = {"mass": mass, "momentum": 2 * mass}


T = 0.05
probes = {}
for k in range(4):  # three cycles and the tail's opening stroke
    for j, th in enumerate(range(20, 81, 5)):  # 60 deg in T/2: 5 deg every T/24
        t_open, t_close = k * T + j * T / 24, k * T + T / 2 + j * T / 24
        probes[(k, "opening", float(th))] = FakeProbe(k, True, th, t_open, 1.0 + (3.0 if 0 < j <= 6 and k > 0 else 0))
        if k < 3:
            probes[(k, "closing", float(80 - th + 20))] = FakeProbe(k, False, 80 - th + 20, t_close, 1.0 + (2.0 if 0 < j <= 6 else 0))
fake_run = types.SimpleNamespace(summary={"period": T, "cycles": 3}, dir=None, probes=lambda: probes,
                                 reversal_peaks=lambda: [{"cycle": k, "stroke": s, "max_abs_Fy": 1.0}
                                                         for k in range(3) for s in ("opening", "closing")])
after = fig8.after_reversal_peaks(fake_run)
# after the reversal at theta_o (opening's end) come the closing probes (peak 3), after theta_c the opening ones (peak 4)
check(after["mass"]["opening"] == [3.0, 3.0] and after["mass"]["closing"] == [4.0, 4.0],
      f"fig 8: the window after each reversal picks the next stroke's first T/4 ({after['mass']})")

# ---- figure 3: vortices -------------------------------------------------------------------------
fig3 = module("fig03_flow")
h = 3e-3  # medium's 2 d bins
xs = ys = (np.arange(29) - 14) * h
X, Y = np.meshgrid(xs, ys)
omega3 = 2 * math.radians(60)  # T = 1 s


def grid(ux, uy):
    return {"ux": ux, "uy": uy, "valid": np.ones_like(ux), "masked": np.zeros_like(ux)}


shear = grid(np.zeros_like(X), 0.01 * np.tanh(np.abs(X) / 6e-3))  # u_y(x) = u_y(-x): a shear layer each side
wl, wr, _ = fig3.indicators(xs, ys, shear)
none = [fig3.find_vortex(xs, ys, shear, omega3, s) for s in (-1, 1)]
check(wl * wr < 0 and none == [None, None],
      f"fig 3: mirror-symmetric shear has mean vorticities {wl:.3g}, {wr:.3g} of opposite sign and no vortex")
gamma0, rc, x0, y0 = 2e-4, 4e-3, 12e-3, 6e-3
ux, uy = np.zeros_like(X), np.zeros_like(X)
for sgn in (-1, 1):  # counter-rotating: +Gamma at x < 0, -Gamma at x > 0
    dx_, dy_ = X - sgn * x0, Y - y0
    r2 = dx_ ** 2 + dy_ ** 2 + 1e-30
    ut = -sgn * gamma0 / (2 * math.pi * r2) * (1 - np.exp(-r2 / rc ** 2))
    ux, uy = ux - ut * dy_, uy + ut * dx_
pair = grid(ux, uy)
found = [fig3.find_vortex(xs, ys, pair, omega3, s) for s in (-1, 1)]
enclosed = gamma0 * math.erf(h / rc) ** 2  # a Lamb-Oseen vortex's circulation inside the square of half-side h
check(all(found) and all(abs(v["x"] - s * x0) <= h / 2 and abs(v["y"] - y0) <= h / 2 for v, s in zip(found, (-1, 1)))
      and abs(found[0]["circulation"] - enclosed) < 0.1 * enclosed and abs(found[1]["circulation"] + enclosed) < 0.1 * enclosed,
      f"fig 3: a Lamb-Oseen pair found at (+/-{x0 * 1e3:g}, {y0 * 1e3:g}) mm with circulation "
      f"{[round(v['circulation'] / enclosed, 3) for v in found if v]} of the enclosed +/-{enclosed:.3g} m^2/s")
weak = grid(ux * 1e-3, uy * 1e-3)
check(fig3.find_vortex(xs, ys, weak, omega3, -1) is None, "fig 3: the same pair a thousand times weaker is under the threshold")

# ---- figure 5: the region of interest ---------------------------------------------------------
fig5 = module("fig05_gap")
s22 = {"S_over_d": 22 / 1.5 * 1.0, "L_over_d": 10, "variant": "base"}  # S = 22 mm at d = 1.5 mm
s33 = {"S_over_d": 22, "L_over_d": 10, "variant": "base"}  # S = 33 mm
check(fig5.roi_contains(s22) and not fig5.roi_contains(s33) and abs(fig5.tip_reach(s33) - 31.77e-3) < 0.05e-3,
      f"fig 5: the ROI holds S = 22 mm, not S = 33 mm (tips at {fig5.tip_reach(s33) * 1e3:.2f} mm)")

# ---- values.csv: forces scaled to the paper's bed ---------------------------------------------
check(abs(figures.force_scale("medium") - 1 / 2.25) < 1e-12 and abs(figures.force_scale("small") - 0.25 * 32.5 / 26) < 1e-12
      and figures.force_scale("full") == 1.0, "values: force scale (d_paper/d)^2 (H0_paper/H0) at medium, small, full")
with tempfile.TemporaryDirectory() as tmp:
    path = os.path.join(tmp, "values.csv")
    figures.write_values(path, [(11, "mean_force_x", "medium", 0.45, 0.09, 0.25, "mN", "<F>"),
                                (2, "phi0", "medium", 0.61, float("nan"), 0.6, "", "bulk")], {2, 11})
    figures.write_values(path, [(2, "phi0", "medium", 0.61, float("nan"), 0.6, "", "bulk")], {2})  # 11 kept
    rows = open(path).read().splitlines()
    scaled = [r for r in rows if r.startswith("11,mean_force_x_scaled_to_paper,medium,0.2,0.04,")]
    check(len(scaled) == 1 and len(rows) == 4, f"values: one scaled twin, kept through a rewrite ({len(rows) - 1} rows)")

# ---- case records, version 3 ------------------------------------------------------------------


class RawProbe(figures.Probe):  # a probe file's fields, without the file: N_c and S^-1(q) are figures.Probe's own
    def __init__(self, key, force, in_roi, time):
        self.static = key == "static"
        self.cycle, stroke, self.theta = (0, "opening", 20.0) if self.static else key
        self.opening = stroke == "opening"
        self.force, self.in_roi, self.time, self.y, self.ydot = force, in_roi, time, 1e-3 * time, 0.1
        self.zones = {"r_g": 0.01, "z_tip": 4.5, "n_tip": 100.0, "z_hub": 4.8, "n_hub": 90.0}
        self.mobilised = {"threshold_speed": 0.1, "count": 3.0, "mass": 1e-4, "momentum": 1e-6}


keys = ["static"] + [(k, s, th) for k in range(3) for s in ("opening", "closing") for th in (20.0, 80.0)]
raw = {}
for i, key in enumerate(keys):
    f = rng.exponential(1e-4, 20000)
    raw[key] = RawProbe(key, f, rng.random(20000) < 0.3, 0.01 * i)
raw_run = types.SimpleNamespace(name="geom_S11", probes=lambda: raw, identity="xxh3-64:0", dir="x",
                                summary={"identity_digest": "xxh3-64:0", "cycles": 3, "theta_c": 20, "theta_o": 80})
medium = {q: raw["static"].top_threshold(q) for q in CR.QUANTILES}
f_c = medium[1e-3]
with tempfile.TemporaryDirectory() as tmp:
    CR.write_record(tmp, raw_run, f_c, [], None, medium, [{"cycle": 0, "stroke": "opening", "t_reversal_over_T": 0.5,
                                                           "max_abs_Fy": 0.01}])
    rec = CR.read_record(tmp, "geom_S11")
    ok = rec is not None and rec.has("probes_v3") and rec.has("reversal_peaks")
    for key, p in raw.items():
        rp = rec.probes()[key]
        mean_f = float(p.force.mean())
        ok &= all(rp.strong_by("mean", k) == p.strong(k * mean_f) for k in CR.MEAN_FACTORS)
        ok &= all(rp.strong_by("quantile", q) == p.strong(p.top_threshold(q)) for q in CR.QUANTILES)
        ok &= all(rp.strong(medium[q]) == p.strong(medium[q]) for q in CR.QUANTILES)
        ok &= int(rp.force_histogram().sum()) == len(p.force) and rp.zones == p.zones and rp.mobilised == p.mobilised
    check(bool(ok), "records v3: N_c at k <F>, per-probe and per-medium S^-1(q), the histogram, zones and mobilised read back "
                    "as recounted from the raw forces")
    dn_rule = figures.delta_strong(rec, None, rule=("fixed", medium[1e-3]))[0]
    check(dn_rule == figures.delta_strong(types.SimpleNamespace(summary=raw_run.summary, probe=lambda c, s, t: raw.get((c, s, t))),
                                          f_c)[0], f"records v3: dN_c at the medium's S^-1(1e-3) is dN_c at F_c ({dn_rule})")
    # the same record as version 2: it keeps N_c at F_c only
    d = json.load(open(os.path.join(tmp, "geom_S11.json")))
    d["version"], d["probe_columns"] = 2, CR.COLUMNS
    d["probes"] = [r[:len(CR.COLUMNS)] for r in d["probes"]]
    json.dump(d, open(os.path.join(tmp, "geom_S11.json"), "w"))
    old = CR.read_record(tmp, "geom_S11")
    try:
        old.probes()[(1, "closing", 20.0)].strong_by("mean", 5.0)
        refused = False
    except AttributeError as e:
        refused = "rerun the case" in str(e)
    check(refused and not old.has("probes_v3"), "records v2: a count at 5 <F> is refused with 'rerun the case'")

# F_c is figure 12's S^-1(q) of the medium at q = 0.1 %: one rule, and a base case without its static bed gives neither
base_runs = {"geom_S11": raw_run, "geom_mu0": types.SimpleNamespace(name="geom_mu0", probes=lambda: {
    k: v for k, v in raw.items() if k != "static"})}
thresholds, q_thresholds = figures.medium_thresholds(base_runs), figures.medium_q_thresholds(base_runs)
check(thresholds == {"mu0.4": q_thresholds["mu0.4"][1e-3]} and thresholds["mu0.4"] == f_c and "mu0" not in q_thresholds,
      f"medium thresholds: F_c = S^-1(1e-3) of the static bed ({thresholds}); a base case without one has no F_c")

# ---- the time-step study: a difference is judged against the seeds' standard error ------------
spec = importlib.util.spec_from_file_location("timestep_study", os.path.join(ROOT, "scripts", "timestep_study.py"))
TS = importlib.util.module_from_spec(spec)
spec.loader.exec_module(TS)


def ts_rows(shift):
    """Three seeds at dt (dy/L 0.010, 0.014, 0.018: mean 0.014, se 0.0023) and at dt/2 moved by `shift`."""
    out = []
    for seed, v in ((1, 0.010), (2, 0.014), (3, 0.018)):
        for factor, dy in ((1, v), (2, v + shift)):
            out.append({"case": "light", "medium": "mu0.4", "preset": "medium", "seed": str(seed), "factor": str(factor),
                        "dt": f"{1.5e-5 / factor:g}", **{q: "0.001" for q in TS.QUANTITIES}, "dy_over_L": f"{dy:g}"})
    return out


def ts_verdict(shift):
    return {t[3]: (t[9], t[11]) for t in TS.summarise(ts_rows(shift)) if t[5] == "dy_over_L"}[2]


near, far = ts_verdict(0.003), ts_verdict(0.006)
se = math.sqrt(sum((v - 0.014) ** 2 for v in (0.010, 0.014, 0.018)) / 2 / 3)
check(abs(near[0] - 0.003) < 1e-12 and near[1] == "within 2 se" and far[1] == "differs (> 2 se)" and 0.003 < 2 * se < 0.006,
      f"time-step study: a paired shift of 0.003 is within 2 se ({2 * se:.4f}) of the seeds' mean, one of 0.006 is not")

print(f"{checks - len(fails)} of {checks} reading checks passed")
sys.exit(1 if fails else 0)

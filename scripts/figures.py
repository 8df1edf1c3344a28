#!/usr/bin/env python3
"""The paper's figures from tellin-swimmer runs (scripts/figures.sh calls this).

Each figure is a folder examples/figNN_<name>/ with a figure.py that declares
  NUMBER, TITLE
  cases(ctx)      -> [(case_name, [tellin-swimmer arguments])]
  make(ctx, runs) -> rows for values.csv; writes figNN.png/.pdf/.csv via ctx
Cases are run once each (a case several figures share runs once), as
tellin-swimmer run directories under --root: a finished case reports itself
finished, an interrupted one resumes, one with other parameters is refused
(issue 18). A case counts as done only with a complete summary whose identity
digest is the one its process printed.

values.csv columns: figure,quantity,preset,ours,stderr,paper,unit,note. Means
over cycles leave the first cycle out (it starts from the static bed) and
report the standard error over the remaining cycles; the first cycle's value
is in the figure's CSV.
"""
import argparse
import importlib.util
import math
import os
import re
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
L = 15e-3  # wing length (m), paper table 1


def _load(name, path):
    spec = importlib.util.spec_from_file_location(name, path)
    m = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(m)
    return m


TAIL = 0.25  # periods the stroke continues after the last cycle (the paper's swimmer never stops)
# Contact probes (scenarios/scallop/probes.hpp) every case takes, in both
# strokes of every cycle: theta_c and theta_o for dN_c (eq. 3.1), 25/50/75 deg
# for the force distributions of figure 11. A figure may ask a case for more
# (figure 4's dense grid); the case then takes the union.
PROBES = (20, 25, 50, 75, 80)
PROBES_DENSE = tuple(range(20, 81, 5))
SWEEP = _load("sweep", os.path.join(ROOT, "scenarios", "scallop", "sweep.py"))
CASE_RECORDS = _load("case_records", os.path.join(ROOT, "scripts", "case_records.py"))
complete_summary = SWEEP.complete_summary  # whole summary (complete = true) or None, as the sweep decides


def figure_modules():
    mods = {}
    ex = os.path.join(ROOT, "examples")
    for d in sorted(os.listdir(ex)):
        path = os.path.join(ex, d, "figure.py")
        if re.match(r"fig\d\d_", d) and os.path.exists(path):
            m = _load(d, path)
            mods[m.NUMBER] = m
    return mods


def mean_stderr(values, skip_first=True):
    """Mean and standard error of the cycles after the first (all if only one)."""
    v = list(values[1:]) if skip_first and len(values) > 1 else list(values)
    if not v:
        return float("nan"), float("nan")
    m = sum(v) / len(v)
    if len(v) < 2:
        return m, float("nan")
    s = math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1))
    return m, s / math.sqrt(len(v))


class Run:
    """One finished case: its summary and its series columns."""

    def __init__(self, name, out):
        self.name, self.dir = name, out
        self.summary = complete_summary(os.path.join(out, "summary.toml"))
        self._series = None
        self._probes = None

    @property
    def identity(self):
        return self.summary["identity_digest"]

    def probes(self):
        """Every probe of the run, by (cycle, stroke, theta); the static bed under key "static"."""
        if self._probes is None:
            import glob
            self._probes = {}
            for path in sorted(glob.glob(os.path.join(self.dir, "probes", "*.h5"))):
                p = Probe(path)
                self._probes["static" if p.static else (p.cycle, "opening" if p.opening else "closing", p.theta)] = p
        return self._probes

    def probe(self, cycle, stroke, theta):
        return self.probes().get((cycle, stroke, float(theta)))

    def delta_strong(self, f_c, threshold=None, rule=None):
        return delta_strong(self, f_c, threshold, rule)

    def series(self):
        if self._series is None:
            import h5py
            import numpy as np
            with h5py.File(os.path.join(self.dir, "series.h5"), "r") as h:
                self._series = {k: np.asarray(h[k]) for k in h.keys()}
        return self._series


def delta_strong(run, f_c, threshold=None, rule=None):
    """Per cycle k: N_c(theta_c, end of closing of k) - N_c(theta_o, end of opening
    of k) (eq. 3.1) and the same of N_c/N_ROI, for the fixed threshold f_c, for
    threshold(probe) evaluated on each raw probe, or for a rule (kind, value)
    of case_records.rule_key (figure 12's k <F> and S^-1(q) of each instant),
    which a version-3 record answers too. Lists over the cycles that have both
    probes; `run` a run directory or a case record (scripts/case_records.py)."""
    dn, dfrac = [], []
    th_c, th_o = float(run.summary.get("theta_c", 20)), float(run.summary.get("theta_o", 80))
    for k in range(int(run.summary["cycles"])):
        closed, opened = run.probe(k, "closing", th_c), run.probe(k, "opening", th_o)
        if closed is None or opened is None:
            continue
        if rule is not None:
            nc, no = closed.strong_by(*rule), opened.strong_by(*rule)
        else:
            fc_c = f_c if threshold is None else threshold(closed)
            fc_o = f_c if threshold is None else threshold(opened)
            nc, no = closed.strong(fc_c), opened.strong(fc_o)
        dn.append(nc - no)
        dfrac.append(nc / max(1, closed.n_roi) - no / max(1, opened.n_roi))
    return dn, dfrac


# The gaps of figures 5 and 12: the sweep's cases in mm, and the paper's S/d
# with the preset's grain diameter.
GAPS_MM = {"geom_S0": 0.0, "geom_S2.75": 2.75, "geom_S5.5": 5.5, "geom_S11": 11.0, "geom_S22": 22.0}
PAPER_S_OVER_D = (0.0, 2.75, 5.5, 11.0, 22.0)
DIAMETER_MM = {"ci": 4.0, "tiny": 3.0, "small": 2.0, "medium": 1.5, "full": 1.0}
DEPTH_MM = {"ci": 18.0, "tiny": 22.5, "small": 26.0, "medium": 32.5, "full": 32.5}  # H0 (scenarios/scallop/presets.hpp)
SCALED = "_scaled_to_paper"  # the suffix of a force row of values.csv scaled to the paper's d and H0


def force_scale(preset):
    """The factor that takes a contact force of a preset to the paper's bed
    (d = 1 mm, H0 = 32.5 mm): forces go as d^2 times the hydrostatic pressure,
    so (d_paper / d)^2 (H0_paper / H0)."""
    return (DIAMETER_MM["full"] / DIAMETER_MM[preset]) ** 2 * (DEPTH_MM["full"] / DEPTH_MM[preset])


def with_scaled_forces(rows):
    """values.csv rows (lists of strings) with a row beside each force (unit mN)
    giving it scaled to the paper's d and H0 (force_scale), stderr too; rows
    already scaled are dropped and made again, so the step is idempotent."""
    out = []
    for r in rows:
        if r[1].endswith(SCALED):
            continue
        out.append(r)
        if r[6] == "mN" and r[2] in DIAMETER_MM:
            k = force_scale(r[2])
            num = [fmt(float(v) * k) if v not in ("", "nan") else "" for v in (r[3], r[4])]
            out.append([r[0], r[1] + SCALED, r[2], num[0], num[1], r[5], r[6],
                        f"{r[1]} times (d_paper/d)^2 (H0_paper/H0) = {k:.4g}, to compare with the paper's d = 1 mm bed"])
    return out


class Context:
    def __init__(self, a):
        self.preset = a.preset
        self.cycles = a.cycles
        self.root = a.root or os.path.join(ROOT, "runs", f"figures_{a.preset}")
        self.out = a.out or os.path.join(ROOT, "figures", a.preset)
        self.exe = a.exe
        self.beds = a.beds or os.path.join(self.root, "beds")
        self.build = a.build
        self.records = None if a.records == "none" else a.records or os.path.join(self.out, "records")
        self.alias = {}  # {case: the case whose run it is} (share_identical)
        self.record_needs = {}  # {case: what its record must hold besides summary and probes} (RECORD_NEEDS)
        self.order = a.order

    def sweep_case(self, name, cycles, probes=PROBES, snapshots=(), snapshot_cycles=1):
        """A case of the sweep runner's list (scenarios/scallop/sweep.py), by its
        name, with at least `cycles` cycles, contact probes at `probes` (deg) and
        full snapshots at `snapshots` (deg, both strokes) in the last
        `snapshot_cycles` cycles: the figures and the sweep share run directories
        when pointed at the same --root."""
        for n, args in SWEEP.default_cases():
            if n == name:
                return self.case(n, args, cycles, probes, snapshots, snapshot_cycles)
        raise KeyError(f"no sweep case '{name}'")

    def case(self, name, args, cycles, probes=PROBES, snapshots=(), snapshot_cycles=1):
        """A case that is not in the sweep's list (e.g. a gap at fixed S/d): its
        tellin-swimmer arguments, with cycles, tail, probes and snapshots as
        sweep_case adds them."""
        extra = list(args) + self.cycles_at_least(cycles) + probe_args(probes)
        if snapshots:
            extra += ["--output.snapshot_angles", angle_list(snapshots), "--output.snapshot_cycles", str(snapshot_cycles)]
        return name, extra

    def fixed_gap_cases(self):
        """The gap sweep at the paper's S/d (S = k d, d = 1 mm there): at a coarse
        preset the same S in mm is a smaller S/d. [(S/d, case name, tellin-swimmer
        arguments, or None where the gap equals one of the sweep's mm gaps and that
        case is reused)]. A gap the container cannot hold fails in tellin-swimmer's
        geometry check (figures 5 and 12 list it as skipped)."""
        d = DIAMETER_MM.get(self.preset, 1.0)
        out = []
        for k in PAPER_S_OVER_D:
            s_mm = k * d
            same = [n for n, g in GAPS_MM.items() if abs(g - s_mm) < 1e-9]
            if same:
                out.append((k, same[0], None))
            else:
                out.append((k, f"geom_Sd{k:g}", ["--variant", "base", "--swimmer.gap", f"{s_mm * 1e-3:.6g}"]))
        return out

    def own_fixed_gap_cases(self):
        """[(case name, arguments)] of the fixed-S/d gaps that are runs of their own."""
        return [(name, args) for _, name, args in self.fixed_gap_cases() if args is not None]

    def own_fixed_gap_runs(self, cycles):
        """The same as cases of at least `cycles` cycles (figures 5, 9 and 12 ask for them)."""
        return [self.case(name, args, cycles) for name, args in self.own_fixed_gap_cases()]

    def cycles_at_least(self, n):
        """--stroke.cycles for a case that needs n cycles (or --cycles, if more), and
        a tail of 0.25 T after the last one, so that its retardation is measured."""
        return ["--stroke.cycles", str(max(n, self.cycles or 0)), "--stroke.tail", str(TAIL)]

    def driver(self, name):
        return os.path.join(self.build, "examples", name)

    def retardations(self, run):
        """dt_R, dy_R after every wing reversal of a run (examples/fig06_dynamics/fig06_reversal):
        dicts with cycle, stroke (the one that ended), t_reversal_over_T, dt_R_over_T, dy_R_over_L, found.
        A case record keeps them (scripts/case_records.py)."""
        import csv
        import io
        if run.dir is None:
            return run.retardations()
        out = subprocess.run([self.driver("fig06_dynamics/fig06_reversal"), f"{run.dir}/series.h5", "--period",
                              str(run.summary["period"])], check=True, capture_output=True, text=True).stdout
        return list(csv.DictReader(io.StringIO(out)))

    def save(self, fig, number, suffix=""):
        os.makedirs(self.out, exist_ok=True)
        base = os.path.join(self.out, f"fig{number:02d}{suffix}")
        fig.savefig(base + ".png", dpi=150)
        fig.savefig(base + ".pdf")
        return base

    def write_csv(self, number, header, rows, runs, suffix=""):
        """The plotted data, with the run identities it came from as comment lines."""
        os.makedirs(self.out, exist_ok=True)
        path = os.path.join(self.out, f"fig{number:02d}{suffix}.csv")
        with open(path + ".tmp", "w") as f:
            for r in runs:
                f.write(f"# run {r.name}: identity {r.identity}, build {r.summary.get('build', '?')}\n")
            f.write(",".join(header) + "\n")
            for row in rows:
                f.write(",".join(fmt(v) for v in row) + "\n")
        os.replace(path + ".tmp", path)
        return path


def angle_list(angles):
    return ",".join(f"{a:g}" for a in sorted(set(float(a) for a in angles)))


def probe_args(angles):
    return ["--analysis.probe_angles", angle_list(angles)]


class Probe:
    """One contact probe file (scenarios/scallop/probes.hpp): scalars as
    attributes, the contact forces and ROI flags as arrays."""

    def __init__(self, path):
        import h5py
        import numpy as np
        with h5py.File(path, "r") as h:
            if h.attrs.get("format", b"") not in (b"tellin-probe", "tellin-probe"):
                raise ValueError(f"{path} is not a tellin probe")
            self.path = path
            self.cycle = int(h["cycle"][()])
            self.opening = bool(h["opening"][()])
            self.static = bool(h["static"][()])
            self.theta = float(h["theta_deg"][()])
            self.time = float(h["time"][()])
            self.y, self.ydot = float(h["y"][()]), float(h["ydot"][()])
            self.force = np.asarray(h["contacts/force"])
            self.in_roi = np.asarray(h["contacts/in_roi"]).astype(bool)
            self.zones = {k: float(h["zones/" + k][()]) for k in ("r_g", "z_tip", "n_tip", "z_hub", "n_hub")}
            self.mobilised = {k: float(h["mobilised/" + k][()]) for k in ("threshold_speed", "count", "mass", "momentum")}

    def strong(self, f_c):
        """N_c: contacts in the ROI with |F| > f_c."""
        return int((self.force[self.in_roi] > f_c).sum())

    @property
    def n_roi(self):
        return int(self.in_roi.sum())

    def top_threshold(self, q=1e-3):
        """S^-1(q) of all the probe's contacts (F_c when q = 1e-3 at a base case's theta_c)."""
        return top_fraction_threshold(self.force, q)

    def strong_by(self, kind, value):
        """N_c above a rule's threshold (case_records.rule_key: fixed F, k <F>, S^-1(q) of this probe)."""
        return CASE_RECORDS.probe_count(self, kind, value)

    @property
    def mean_force(self):
        return float(self.force.mean()) if len(self.force) else 0.0

    def force_histogram(self):
        """Counts of all contact forces on case_records.histogram_edges() (as a version-3 record keeps them)."""
        return CASE_RECORDS.histogram_counts(CASE_RECORDS.force_histogram(self.force))


def top_fraction_threshold(forces, q=1e-3):
    """S^-1(q): the largest force outside the top fraction q, so that floor(q N)
    forces are strictly above it (as analysis/force_statistics.hpp)."""
    import numpy as np
    f = np.sort(np.asarray(forces))
    k = int(math.floor(q * len(f)))
    return float(f[len(f) - k - 1]) if k < len(f) else 0.0


# F_c is fixed once per medium from its base case (paper section 3.2): the
# top 0.1 % of all particle-particle contact forces at theta = theta_c.
BASE_OF_MEDIUM = {"mu0.4": "geom_S11", "mu0": "geom_mu0"}


def reference_thresholds(run, q=1e-3):
    """F_c of a base case at theta_c, at both instants the paper might mean:
    the static start (the prepared bed) and the end of each closing stroke
    after the first cycle (mean and standard error over cycles)."""
    p = run.probes()
    static = p["static"].top_threshold(q) if "static" in p else float("nan")
    th_c = float(run.summary.get("theta_c", 20))
    ends = [v.top_threshold(q) for k, v in p.items() if k != "static" and k[1] == "closing" and k[2] == th_c]
    m, se = mean_stderr(ends)
    return {"static": static, "closing": m, "closing_se": se}


def medium_thresholds(runs):
    """{medium: F_c}: medium_q_thresholds at q = 0.1 %, for the media whose base
    case is among runs with its static bed (a medium without one has no F_c, and
    its cases no N_c, rather than a NaN F_c)."""
    return {m: qs[CASE_RECORDS.TOP_FRACTION] for m, qs in medium_q_thresholds(runs).items()
            if qs.get(CASE_RECORDS.TOP_FRACTION) is not None}


def medium_q_thresholds(runs):
    """{medium: {q: S^-1(q) of its base case's static bed}} for q in
    case_records.QUANTILES (q = 1e-3 is F_c): figure 12's thresholds taken once
    per medium, as F_c is. None for a q the base case's record does not keep."""
    out = {}
    for m, name in BASE_OF_MEDIUM.items():
        if name in runs and "static" in runs[name].probes():
            static = runs[name].probes()["static"]
            qs = {}
            for q in CASE_RECORDS.QUANTILES:
                try:
                    qs[q] = static.top_threshold(q)
                except (ValueError, AttributeError):
                    qs[q] = None
            out[m] = qs
    return out


def threshold_rows(figure, preset, runs):
    """values.csv rows: F_c of each medium at both instants."""
    rows = []
    for medium, name in BASE_OF_MEDIUM.items():
        if name not in runs:
            continue
        r = reference_thresholds(runs[name])
        paper = 1.0 if medium == "mu0.4" else 0.8
        rows.append((figure, f"F_c_{medium}_static_start", preset, r["static"] * 1e3, float("nan"), paper, "mN",
                     f"top 0.1 % of all contacts of {name} at theta_c, the prepared bed (used for N_c)"))
        rows.append((figure, f"F_c_{medium}_end_of_closing", preset, r["closing"] * 1e3, r["closing_se"] * 1e3, paper, "mN",
                     f"the same at the end of each closing stroke, cycles 2..n of {name}"))
    return rows


def read_snapshot(path):
    """A snapshot file (io/snapshot.hpp) as numpy arrays: particle ids,
    positions, velocities, radii; contacts as particle rows and |F|; the
    swimmer's frame origin and s."""
    import h5py
    import numpy as np
    with h5py.File(path, "r") as h:
        ids = np.asarray(h["particles/id"]).astype(np.int64)
        out = {"id": ids, "x": np.asarray(h["particles/position"]), "v": np.asarray(h["particles/velocity"]),
               "r": np.asarray(h["particles/radius"]), "time": float(h["time"][()])}
        row = np.empty(ids.max() + 1, dtype=np.int64)
        row[ids] = np.arange(len(ids))
        out["i"], out["j"] = row[np.asarray(h["contacts/pair/id1"])], row[np.asarray(h["contacts/pair/id2"])]
        out["f"] = np.linalg.norm(np.asarray(h["contacts/pair/normal_force"]) + np.asarray(h["contacts/pair/tangential_force"]),
                                  axis=1)
        out["origin"] = np.asarray(h["bodies/frame_origin"])[0] if "bodies" in h else np.zeros(3)
        out["s"] = float(np.asarray(h["bodies/s"])[0]) if "bodies" in h else 0.0
    return out


def draw_network(ax, snap, omega_l, top=1e-3, fast=0.33):
    """Figure 4a / 8a in 3D: the top fraction `top` of the contact forces as
    segments between the particle centres (colour and width by |F|) and the
    particles faster than fast * omega L, around the swimmer (mm, relative to
    its frame origin). Returns (threshold force, strong count, fast count)."""
    import numpy as np
    from mpl_toolkits.mplot3d.art3d import Line3DCollection
    f_top = top_fraction_threshold(snap["f"], top)
    strong = snap["f"] > f_top
    o = snap["origin"]
    seg = np.stack([snap["x"][snap["i"][strong]], snap["x"][snap["j"][strong]]], axis=1) - o
    lw = 0.5 + 2.5 * (snap["f"][strong] - f_top) / max(1e-30, snap["f"][strong].max() - f_top) if strong.any() else []
    ax.add_collection3d(Line3DCollection(seg * 1e3, colors="C3", linewidths=lw))
    speed = np.linalg.norm(snap["v"], axis=1)
    quick = speed > fast * omega_l
    ax.scatter(*((snap["x"][quick] - o).T * 1e3), s=1, c="C0", alpha=0.5)
    lim = np.array([30, 30, 20])
    ax.set_xlim(-lim[0], lim[0]), ax.set_ylim(-lim[1], lim[1]), ax.set_zlim(-lim[2], lim[2])
    ax.set_box_aspect(lim)
    return f_top, int(strong.sum()), int(quick.sum())


SEED_SEP = "__seed"  # case "geom_S11__seed2": geom_S11 on the bed of particles.seed 2


def seed_runs(runs, name):
    """The runs of a case on every seed that finished (seed 1 first)."""
    return [runs[n] for n in [name] + sorted(r for r in runs if r.startswith(name + SEED_SEP)) if n in runs]


def pooled_stats(per_run):
    """Mean, standard error, cycle-to-cycle spread (sample standard deviation)
    and count of the cycles after the first of every seed's list."""
    v = [x for vals in per_run for x in (vals[1:] if len(vals) > 1 else vals)]
    mean, se = mean_stderr(v, skip_first=False)
    spread = math.sqrt(sum((x - mean) ** 2 for x in v) / (len(v) - 1)) if len(v) > 1 else float("nan")
    return mean, se, spread, len(v)


def fit_through_origin(x, y):
    """y = a x by least squares: a and its standard error."""
    import numpy as np
    x, y = np.asarray(x, float), np.asarray(y, float)
    sxx = float((x * x).sum())
    a = float((x * y).sum()) / sxx
    dof = len(x) - 1
    se = math.sqrt(float(((y - a * x) ** 2).sum()) / dof / sxx) if dof > 0 else float("nan")
    return a, se


def fmt(v):
    if isinstance(v, float):
        return "" if math.isnan(v) else f"{v:.9g}"
    return str(v)


# How two figures' values of an "at least" option of one case combine.
MERGED = {"--stroke.cycles": "max", "--output.snapshot_cycles": "max",
          "--analysis.probe_angles": "union", "--output.snapshot_angles": "union"}


_PRINTED_IDENTITY = {}


def printed_identity(ctx, args):
    """What `tellin-swimmer --print-identity` says of these arguments: its
    `key = 'value'` lines (identity_digest, bed), or None if it refuses them.
    Asked once per executable, preset, beds folder and arguments: share_identical,
    the records, the ETA's beds and --status all ask it of every case."""
    key = (ctx.exe, ctx.preset, ctx.beds, tuple(args))
    if key not in _PRINTED_IDENTITY:
        out = subprocess.run([ctx.exe, "--preset", ctx.preset, "--beds", ctx.beds, "--print-identity"] + list(args),
                             capture_output=True, text=True)
        _PRINTED_IDENTITY[key] = dict(re.findall(r"^(\w+) = '([^']*)'", out.stdout, re.M)) \
            if out.returncode == 0 else None
    return _PRINTED_IDENTITY[key]


def identity_of(ctx, args):
    """The run identity tellin-swimmer gives these arguments (None if it refuses them)."""
    return (printed_identity(ctx, args) or {}).get("identity_digest")


def bed_file(ctx, args):
    """The prepared bed's file that tellin-swimmer gives these arguments (None if it refuses them)."""
    return (printed_identity(ctx, args) or {}).get("bed")


def share_identical(ctx, cases):
    """Cases that are one run (the same identity: e.g. geom_S11 and
    inertia_mu0.4_m0.60_T0.5 at a preset whose T is 0.5 s) run once, in the
    first one's directory, which takes the others' outputs (cycles, probes,
    snapshots). Returns {alias: the case that runs}; the aliases leave `cases`."""
    first, alias = {}, {}
    base = set(BASE_OF_MEDIUM.values())

    def holds(n, digest):
        held = complete_summary(os.path.join(ctx.root, n, "summary.toml"))
        return bool(held) and held.get("identity_digest") == digest

    for name in list(cases):
        digest = identity_of(ctx, cases[name])
        if digest is None:  # refused arguments: its own directory says why
            continue
        if digest in first:
            runner, other = first[digest], name
            # the one whose directory already holds this run keeps running it; else a
            # base case (its name is the one the other cases' records wait for, F_c)
            held_other, held_runner = holds(other, digest), holds(runner, digest)
            if (held_other and not held_runner) or (
                    held_other == held_runner and other in base and runner not in base):
                runner, other = other, runner
                first[digest] = runner
                for k, v in alias.items():
                    if v == other:
                        alias[k] = runner
            alias[other] = runner
            cases[runner] = merge_outputs(cases[runner], cases.pop(other))
            print(f"[figures] {other} is the same run as {runner} ({digest}): it runs once, as {runner}", flush=True)
        else:
            first[digest] = name
    return alias


def split_merged(args):
    """The arguments without the MERGED options, and those options' values."""
    args, found = list(args), {}
    for key in MERGED:
        if key in args:
            k = args.index(key)
            found[key] = args[k + 1]
            args = args[:k] + args[k + 2:]
    return args, found


def combine_merged(fa, fb):
    out = []
    for key, rule in MERGED.items():
        va, vb = fa.get(key), fb.get(key)
        if va is None and vb is None:
            continue
        if rule == "max":
            out += [key, str(max(int(va or 0), int(vb or 0)))]
        else:
            out += [key, angle_list([x for x in (va or "").split(",") + (vb or "").split(",") if x])]
    return out


def merge_outputs(a, b):
    """The arguments of `a` with the MERGED options of `a` and `b` combined."""
    (ra, fa), (_, fb) = split_merged(a), split_merged(b)
    return ra + combine_merged(fa, fb)


def merge_cycles(name, a, b):
    """Two figures' arguments for one case: equal but for the options of MERGED
    (the larger number of cycles, the union of the angle lists)."""
    if split_merged(a)[0] != split_merged(b)[0]:
        sys.exit(f"case {name}: figures disagree on its arguments ({a} vs {b})")
    return merge_outputs(a, b)


PRESET_PERIOD = {"ci": 0.2, "tiny": 0.5, "small": 0.5, "medium": 1.0, "full": 2.0}  # scenarios/scallop/presets.hpp


def simulated_time(preset, args):
    """The stroke time a case simulates, (cycles + tail) T: what its cost is
    proportional to at one preset (same particles and time step)."""
    def value(key, default):
        return float(args[args.index(key) + 1]) if key in args else default
    T = value("--stroke.period", 0) or PRESET_PERIOD.get(preset, 1.0)
    return (value("--stroke.cycles", 1) + value("--stroke.tail", 0)) * T


def medium_of_summary(summary):
    return "mu0" if float(summary.get("mu", 0.4)) == 0 else "mu0.4"


def usable_record(ctx, name, args):
    """The committed record of a case whose run directory is not here (a fresh
    machine), if it carries the identity these arguments give, enough cycles,
    a probe at every angle they ask for and what the case's figures need of it
    (ctx.record_needs): its own record or that of a case that is the same run
    (ctx.alias), under this case's name."""
    if not ctx.records:
        return None
    wanted = int(args[args.index("--stroke.cycles") + 1]) if "--stroke.cycles" in args else 1
    angles = set(float(a) for a in split_merged(args)[1].get("--analysis.probe_angles", "").split(",") if a)
    for other in [name] + sorted(a for a, runner in ctx.alias.items() if runner == name):
        rec = CASE_RECORDS.read_record(ctx.records, other)
        if rec is None or int(rec.summary["cycles"]) < wanted or rec.identity != identity_of(ctx, args) \
                or not angles <= rec.probe_angles() or not all(rec.has(n, angles) for n in ctx.record_needs.get(name, ())):
            continue
        return rec if other == name else CASE_RECORDS.renamed(rec, name)
    return None


class StartedBase:
    """A base case whose run has begun but not finished: its static probe (the
    prepared bed at the stroke start, taken at step 0) is all that F_c and the
    medium's S^-1(q) need, so the other cases' records can be written while the
    base case still runs (at `full` a base case takes hours, a fast case minutes)."""

    def __init__(self, name, out):
        self.name, self.dir = name, out
        self._static = Probe(os.path.join(out, "probes", "static.h5"))

    def probes(self):
        return {"static": self._static}


def started_base(ctx, name):
    """A StartedBase for a base case whose static probe is there and carries the
    identity the case's arguments give now (ctx.case_args), else None."""
    path = os.path.join(ctx.root, name, "probes", "static.h5")
    args = getattr(ctx, "case_args", {}).get(name)
    if args is None or not os.path.exists(path):
        return None
    import h5py
    try:
        with h5py.File(path, "r") as h:
            identity = h.attrs.get("run_identity")
        identity = identity.decode() if isinstance(identity, bytes) else identity
        return StartedBase(name, os.path.join(ctx.root, name)) if identity == identity_of(ctx, args) else None
    except (OSError, ValueError):
        return None


def with_base_cases(ctx, runs):
    """runs, with each medium's base case added where another job ran it (its
    finished directory under the same --root), only its record is here, or it
    has begun (StartedBase: its static probe): two jobs share a set, and the one
    that did not run the base case still counts its own cases' N_c at the base
    case's F_c."""
    out = dict(runs)
    for base in BASE_OF_MEDIUM.values():
        if base in out:
            continue
        if complete_summary(os.path.join(ctx.root, base, "summary.toml")):
            out[base] = Run(base, os.path.join(ctx.root, base))
            continue
        rec = CASE_RECORDS.read_record(ctx.records, base) if ctx.records else None
        if rec is not None:
            out[base] = rec
            continue
        begun = started_base(ctx, base)
        if begun is not None:
            out[base] = begun
    return out


def keep_record(ctx, runs, name, thresholds=None):
    """Write (or refresh) the record of a finished run directory, counted at its
    medium's F_c and S^-1(q) (medium_q_thresholds), once that medium's base case
    has finished. `thresholds`: medium_q_thresholds(with_base_cases(ctx, runs)),
    if the caller has them (a base case another job ran is a new Run whose
    probes each call reads again)."""
    run = runs.get(name)
    if ctx.records is None or not isinstance(run, Run):
        return
    if thresholds is None:
        thresholds = medium_q_thresholds(with_base_cases(ctx, runs))
    medium = thresholds.get(medium_of_summary(run.summary), {})
    f_c = medium.get(CASE_RECORDS.TOP_FRACTION)
    if f_c is None or math.isnan(f_c):
        return
    old = CASE_RECORDS.read_record(ctx.records, name)
    if old and old.identity == run.identity and old.f_c == f_c and old.summary["cycles"] == run.summary["cycles"] \
            and old.has("retardations") and old.has("probes_v3") and old.has("reversal_peaks") \
            and old.medium_thresholds == medium and set(old.probes()) >= set(run.probes()):
        return
    # the retardations (figure 7) need the fig06_reversal driver of --build
    have_driver = os.path.exists(ctx.driver("fig06_dynamics/fig06_reversal"))
    if not have_driver:
        print(f"[figures] {name}: its record has no retardations ({ctx.driver('fig06_dynamics/fig06_reversal')} "
              "is not built)", file=sys.stderr, flush=True)
    CASE_RECORDS.write_record(ctx.records, run, f_c, ctx.retardations(run) if have_driver else None, old, medium,
                              reversal_force_peaks(run))


def reversal_force_peaks(run):
    """Per wing reversal of a run: the largest |F_y| of the swimmer within
    [t_rev, t_rev + T/4] (figure 8: "peaks following the opening stroke",
    paper section 3.3), from its series; the reversal at theta_o ends the
    opening stroke of cycle k at (k + 1/2) T, the one at theta_c its closing
    stroke at (k + 1) T. Dicts of case_records.REVERSAL_PEAK_COLUMNS, for the
    reversals whose window the run covers."""
    import numpy as np
    if run.dir is None:
        return run.reversal_peaks()
    s = run.series()
    T = float(run.summary["period"])
    t, fy = np.asarray(s["t"]), np.abs(np.asarray(s["Fy_total"]))
    out = []
    for k in range(int(run.summary["cycles"])):
        for stroke, t_rev in (("opening", (k + 0.5) * T), ("closing", (k + 1.0) * T)):
            sel = (t >= t_rev - 1e-9 * T) & (t <= t_rev + 0.25 * T + 1e-9 * T)
            if t[-1] < t_rev + 0.25 * T - 1e-6 * T or not sel.any():
                continue
            out.append({"cycle": k, "stroke": stroke, "t_reversal_over_T": t_rev / T, "max_abs_Fy": float(fy[sel].max())})
    return out


def hms(seconds):
    """hh:mm:ss, with hours past 24 (a full study's ETA is days)."""
    h, rest = divmod(int(round(seconds)), 3600)
    return f"{h:02d}:{rest // 60:02d}:{rest % 60:02d}"


def set_costs(summaries):
    """From finished cases' summaries: the stroke's wall time per simulated
    second, and the mean wall time of a bed preparation (over the cases that
    prepared theirs); None where no case says."""
    wall = sim = 0.0
    preparations = []
    for s in summaries:
        simulated = float(s.get("steps", 0)) * float(s.get("dt", 0))
        if "stroke_wall_time_s" in s and simulated > 0:
            wall += float(s["stroke_wall_time_s"])
            sim += simulated
        if float(s.get("preparation_wall_time_s", 0)) > 0:
            preparations.append(float(s["preparation_wall_time_s"]))
    return (wall / sim if sim > 0 else None), (sum(preparations) / len(preparations) if preparations else None)


def set_eta(stroke_left, beds_left, per_simulated_s, per_bed, jobs):
    """(seconds, words) for the rest of a set: `stroke_left` simulated seconds
    at `per_simulated_s` of wall time each, `beds_left` beds to prepare at
    `per_bed` each (None: no preparation measured yet, left out and said so),
    shared among `jobs` jobs. None when there is no stroke rate yet."""
    if per_simulated_s is None:
        return None
    seconds = stroke_left * per_simulated_s + beds_left * (per_bed or 0.0)
    words = f"{stroke_left:.3g} s of stroke left at {per_simulated_s:.0f} s of wall time per simulated s"
    if beds_left:
        words += (f", {beds_left} bed(s) to prepare at {per_bed:.0f} s each" if per_bed is not None
                  else f", {beds_left} bed(s) to prepare, not counted (none prepared in this set yet)")
    return seconds / jobs, words


def stroke_done(out):
    """The stroke time a case's checkpoint (run.h5) has simulated, 0 without one."""
    path = os.path.join(out, "run.h5")
    if not os.path.exists(path):
        return 0.0
    try:
        import h5py
        with h5py.File(path, "r") as f:
            return max(0.0, float(f["time"][()]) - float(f["run/t_start"][()]))
    except (OSError, KeyError, ImportError):  # a checkpoint of another kind: counted whole
        return 0.0


def bed_state(bed):
    """Where a case's prepared bed stands: ready, being prepared (its lock is
    held), part prepared (a preparation checkpoint, no process on it) or to
    prepare."""
    if os.path.exists(bed):
        return "bed ready"
    stem = bed[:-len(".h5")] if bed.endswith(".h5") else bed
    if SWEEP.lock_held(stem + ".lock"):
        return "bed being prepared"
    return "bed part prepared" if os.path.exists(stem + ".preparing.h5") else "bed to prepare"


def dy_summary(summary):
    """'dy/L = mean over cycles 2..n' of a finished case (its first cycle starts from the static bed)."""
    dy = [float(v) for v in summary.get("dy_over_L_per_cycle", [])][1:]
    return f"dy/L {sum(dy) / len(dy):+.4f} (cycles 2-{len(dy) + 1})" if dy else "no cycle after the first"


def case_status(ctx, name, args):
    """Where one case stands, without running it: (kind, words, stroke
    seconds left, the bed it still needs prepared or None, its summary if a
    run finished). kind: finished, running (another process holds it), to
    run (a finished run with fewer cycles than asked goes on from its
    checkpoint) or refused (tellin-swimmer refuses its arguments)."""
    out = os.path.join(ctx.root, name)
    wanted = int(args[args.index("--stroke.cycles") + 1]) if "--stroke.cycles" in args else 1
    done = complete_summary(os.path.join(out, "summary.toml")) or None
    record = None if done else usable_record(ctx, name, args)
    summary = done or (record.summary if record else None)
    if summary and int(summary["cycles"]) >= wanted:
        return "finished", ("" if done else "(from its record) ") + dy_summary(summary), 0.0, None, summary
    total, part = simulated_time(ctx.preset, args), stroke_done(out)
    progress = [f"{summary['cycles']} of {wanted} cycles done"] if summary else []
    if part > 0:
        progress.append(f"{100 * part / total:.0f} % of its {total:g} s of stroke at its last checkpoint")
        bed, bed_now = None, ""
    else:
        bed = bed_file(ctx, args)
        if bed is None:  # the geometry check or a value's range
            return "refused", f"tellin-swimmer refuses its arguments (see {out}/log.txt)", 0.0, None, None
        bed_now = bed_state(bed)
    left = max(0.0, total - part)
    if SWEEP.held_elsewhere(out):
        return "running", "preparing its bed" if bed_now == "bed being prepared" else ", ".join(progress), left, None, \
            summary
    needs = bed if bed_now in ("bed to prepare", "bed part prepared") else None
    return "to run", ", ".join(progress + ([bed_now] if bed_now else [])), left, needs, summary


def print_status(ctx, cases, alias):
    """--status: each case of the chosen figures and where it stands
    (case_status), then the set's ETA shared among the jobs running its
    cases; runs nothing. `alias`: the cases that are another's run
    (share_identical)."""
    counts, summaries, running, left, beds_left = {}, [], 0, 0.0, set()
    for name in sorted(cases):
        kind, words, stroke_left, bed, summary = case_status(ctx, name, cases[name])
        counts[kind] = counts.get(kind, 0) + 1
        running += kind == "running"
        left += stroke_left
        beds_left |= {bed} if bed else set()
        summaries += [summary] if summary else []
        print(f"{name:34s} {kind}{': ' + words if words else ''}")
    for name, runner in sorted(alias.items()):
        print(f"{name:34s} the same run as {runner}")
    print(f"[figures] {len(cases)} runs: " + ", ".join(f"{v} {k}" for k, v in sorted(counts.items()))
          + (f" (and {len(alias)} case(s) that are one of them)" if alias else ""))
    if left > 0:
        per_s, per_bed = set_costs(summaries)
        estimate = set_eta(left, len(beds_left), per_s, per_bed, max(1, running))
        print(f"[figures] ETA {hms(estimate[0])} ({estimate[1]}; {max(1, running)} job(s) at work on the set)"
              if estimate else "[figures] no ETA yet: no case of the set has finished")


def run_order(names, base, left, shortest_first=False):
    """The order a job takes its cases in: the base cases first (every other
    case's record counts N_c at their F_c), then the most stroke time `left`
    first, ties in the order given. Longest first, the jobs that share a set
    end together: in the figures' own order the medium inertia sweep's two
    1370 g cases at T = 2 s (10.5 s of stroke each, against 0.26-2.6 s for
    the others) came last, and one of them would have run alone for hours.
    shortest_first (--order shortest): the least stroke time left first, for a
    second job, so that the short cases' records are in before a session ends."""
    return sorted(names, key=lambda n: (n not in base, left[n] if shortest_first else -left[n]))


def run_cases(ctx, cases):
    os.makedirs(ctx.root, exist_ok=True)
    # The ETA weighs the cases still to run by the stroke time they simulate,
    # at the wall time per simulated second of the set's finished cases, and
    # adds the beds they still need at the mean time a bed took (the
    # preparation is a third of a medium case, and cases share beds).
    sim = {n: simulated_time(ctx.preset, cases[n]) for n in cases}
    names = run_order(list(cases), set(BASE_OF_MEDIUM.values()),
                      {n: max(0.0, sim[n] - stroke_done(os.path.join(ctx.root, n))) for n in cases},
                      ctx.order == "shortest")
    started, runs, failed, busy = time.time(), {}, [], []
    beds = {} if ctx.draw_only else {n: bed_file(ctx, cases[n]) for n in names}
    # the cases a record stands in for, found before the loop: the ETA counts
    # neither their stroke nor their beds (a fresh machine holds only records)
    recorded = {n: usable_record(ctx, n, cases[n]) for n in names
                if not complete_summary(os.path.join(ctx.root, n, "summary.toml"))}

    def finished_summary(n):
        if n in runs:
            return runs[n].summary
        done = complete_summary(os.path.join(ctx.root, n, "summary.toml"))
        return done or (recorded[n].summary if recorded.get(n) else None)

    for i, name in enumerate(names):
        out = os.path.join(ctx.root, name)
        args = list(cases[name])
        # "at least n cycles": a finished run with more is used as it is
        done = complete_summary(os.path.join(out, "summary.toml"))
        if done and "--stroke.cycles" in args:
            k = args.index("--stroke.cycles") + 1
            args[k] = str(max(int(args[k]), int(done["cycles"])))
        cmd = [ctx.exe, "--preset", ctx.preset, "--out", out, "--beds", ctx.beds] + args
        record = None if done else recorded.get(name)
        if record is not None:  # finished in an earlier session, on another machine
            runs[name] = record
            print(f"[figures] case {i + 1}/{len(names)} {name}: from its record {record.path}", flush=True)
            continue
        if ctx.draw_only:
            if done and done.get("identity_digest") == identity_of(ctx, args) and \
                    int(done["cycles"]) >= int(args[args.index("--stroke.cycles") + 1]):
                runs[name] = Run(name, out)
                keep_record(ctx, runs, name)
            else:
                failed.append(name)
            continue
        eta = ""
        if not done:
            # the cases another job runs now are not this job's to wait for (they
            # may lie before this one in the list: they were skipped here); the
            # rest are shared with those jobs, one case each
            held = {n for n in names if SWEEP.held_elsewhere(os.path.join(ctx.root, n))}
            todo = [n for n in names[i:] if n not in held and not finished_summary(n)]
            beds_left = {beds[n] for n in todo if beds[n] and not os.path.exists(beds[n])}
            per_s, per_bed = set_costs(s for s in map(finished_summary, names) if s)
            left = sum(max(0.0, sim[n] - stroke_done(os.path.join(ctx.root, n))) for n in todo)  # less what checkpoints hold
            estimate = set_eta(left, len(beds_left), per_s, per_bed, 1 + len(held))
            if estimate:
                eta = (f", ETA {hms(estimate[0])} for the set ({estimate[1]}"
                       + (f"; shared with {len(held)} other job(s) at work on it)" if held else ")"))
        print(f"[figures] case {i + 1}/{len(names)} {name}{eta}", flush=True)
        rc, summary, last = SWEEP.run_case(cmd, out)
        if rc == SWEEP.BUSY:  # a second job on the same --root has it: share the study's cases
            busy.append(name)
            print(f"[figures] {name}: {last}; skipped here", flush=True)
            continue
        if rc in (130, 143):
            print(f"[figures] stopped by a signal during {name}; rerun the same command to continue", flush=True)
            sys.exit(rc)
        if summary is None:
            failed.append(name)
            print(f"[figures] {name}: exit {rc}: {last} (log: {out}/log.txt)", file=sys.stderr, flush=True)
            continue
        run = Run(name, out)
        runs[name] = run
        # this case's record, and those of the cases that finished before their base
        # case did (here or in another job on the set): now they can be counted
        thresholds = medium_q_thresholds(with_base_cases(ctx, runs)) if ctx.records else {}
        for other in list(runs):
            keep_record(ctx, runs, other, thresholds)
    print(f"[figures] {len(runs)} of {len(names)} cases done in {time.time() - started:.0f} s"
          + (f"; run by another process: {busy}" if busy else ""), flush=True)
    return runs, failed + busy


def write_values(path, rows, figures_made):
    """values.csv: the rows of the figures made now replace their old rows; others
    are kept; every force row gets its scaled twin (with_scaled_forces)."""
    import csv
    header = "figure,quantity,preset,ours,stderr,paper,unit,note"
    kept = []
    if os.path.exists(path):
        with open(path) as f:
            kept = [r for r in list(csv.reader(f))[1:] if r and int(r[0]) not in figures_made]
    new = [[fmt(v) for v in r] for r in rows]
    lines = [",".join(f'"{v}"' if "," in v else v for v in r)
             for r in with_scaled_forces(sorted(kept + new, key=lambda r: int(r[0])))]
    with open(path + ".tmp", "w") as f:
        f.write(header + "\n" + "\n".join(lines) + "\n")
    os.replace(path + ".tmp", path)


def write_costs(path, mods, want, ctx, runs):
    """costs.csv: per figure, its cases and the wall time they took (bed
    preparation included, every session summed; a case shared by figures
    counts in each), from the summaries."""
    kept = {}
    if os.path.exists(path):  # the other figures' rows stay
        with open(path) as f:
            for line in f.read().splitlines()[1:]:
                if line and int(line.split(",", 1)[0]) not in want:
                    kept[int(line.split(",", 1)[0])] = line
    lines = ["figure,cases,finished,wall_time_s,particle_steps"]
    for n in want:
        names = [name for name, _ in mods[n].cases(ctx)]
        names += [r for name in names for r in runs if r.startswith(name + SEED_SEP)]
        done = [runs[x].summary for x in names if x in runs]
        wall = sum(float(m["wall_time_s"]) for m in done)
        steps = sum(float(m["steps"]) * float(m["particles"]) for m in done)
        kept[n] = f"{n},{len(names)},{len(done)},{wall:.0f},{steps:.4g}"
    lines += [kept[k] for k in sorted(kept)]
    with open(path + ".tmp", "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(path + ".tmp", path)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--preset", default="small")
    ap.add_argument("--only", default=None, help="comma list of figure numbers, e.g. 2,6")
    ap.add_argument("--cycles", type=int, default=None, help="at least this many cycles in every case")
    ap.add_argument("--seeds", type=int, default=1,
                    help="independent beds (particles.seed 1..K) for the cases of the figures that pool seeds (5, 9)")
    ap.add_argument("--root", default=None, help="run directories (default runs/figures_<preset>)")
    ap.add_argument("--beds", default=None, help="prepared beds (default <root>/beds)")
    ap.add_argument("--out", default=None, help="figures folder (default figures/<preset>)")
    ap.add_argument("--exe", default=os.path.join(ROOT, "build", "scenarios", "tellin-swimmer"))
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--records", default=None,
                    help="case records (default <out>/records): each finished case reduced to its summary and N_c "
                         "counts (scripts/case_records.py), committed so that a study spanning sessions survives a "
                         "fresh machine; a case whose run directory is gone is drawn from its record (figures 5, 7 and 9; "
                         "the others need the run: 'none' neither reads nor writes records)")
    ap.add_argument("--cases", default=None,
                    help="run (or draw) only the cases whose name matches this regular expression, each with the "
                         "arguments the chosen figures give it (e.g. one case of the study, with every figure's probes)")
    ap.add_argument("--list", action="store_true", help="list the figures and their cases, and exit")
    ap.add_argument("--order", choices=("longest", "shortest"), default="longest",
                    help="after the base cases, run the case with the most (longest) or least (shortest) stroke time "
                         "left first: a second job with 'shortest' finishes short cases early, whose records "
                         "survive a session that ends before the long ones")
    ap.add_argument("--status", action="store_true",
                    help="say which cases are finished, running (how far) or still to run (and their beds), with "
                         "the set's ETA, and exit without running anything")
    ap.add_argument("--runs-only", action="store_true", help="run (or resume) the cases and exit without drawing")
    ap.add_argument("--draw-only", action="store_true",
                    help="run nothing: draw from the cases that are finished with these parameters (e.g. while a "
                         "--runs-only job is still going), the others count as missing")
    a = ap.parse_args()
    if a.seeds < 1:
        ap.error("--seeds must be at least 1")
    mods = figure_modules()
    want = sorted(int(x) for x in a.only.split(",")) if a.only else sorted(mods)
    missing = [n for n in want if n not in mods]
    if missing:
        ap.error(f"figure(s) {missing} have no examples/figNN_*/figure.py yet; available: {sorted(mods)}")
    ctx = Context(a)
    ctx.modules = mods
    ctx.draw_only = a.draw_only
    cases = {}
    for n in want:
        for name, args in mods[n].cases(ctx):
            if name in cases:  # shared: the most cycles any figure needs
                args = merge_cycles(name, cases[name], args)
            cases[name] = args
            # what the case's record must hold for the figures drawn from it
            ctx.record_needs.setdefault(name, set()).update(getattr(mods[n], "RECORD_NEEDS", ()))
    for n in want:  # the other seeds of the figures that pool them: the same case on another bed
        if getattr(mods[n], "SEEDED", False):
            for name, _ in mods[n].cases(ctx):
                for k in range(2, a.seeds + 1):
                    cases[f"{name}{SEED_SEP}{k}"] = cases[name] + ["--particles.seed", str(k)]
                    ctx.record_needs[f"{name}{SEED_SEP}{k}"] = set(ctx.record_needs[name])  # drawn with its first seed
    ctx.case_args = dict(cases)  # every case's, --cases or not: a base case's identity (started_base)
    if a.cases:
        cases = {n: v for n, v in cases.items() if re.search(a.cases, n)}
        if not cases:
            ap.error(f"--cases {a.cases!r} matches none of the figures' cases")
    if a.list:
        for n in want:
            print(f"figure {n}: {mods[n].TITLE}")
        for name, args in cases.items():
            print(f"  {name}: {' '.join(args)}")
        return 0
    not_built = sorted(set(range(1, 13)) - set(mods))
    if not_built:
        print(f"[figures] not built yet: figures {not_built}", flush=True)
    alias = share_identical(ctx, cases)
    for name, runner in alias.items():
        ctx.record_needs.setdefault(runner, set()).update(ctx.record_needs.get(name, ()))
    ctx.alias = alias
    if a.status:
        print_status(ctx, cases, alias)
        return 0
    runs, failed = run_cases(ctx, cases)
    for name, runner in alias.items():  # the same run under the other case's name
        if runner in runs:
            runs[name] = CASE_RECORDS.renamed(runs[runner], name) if runs[runner].dir is None else Run(name, runs[runner].dir)
        elif runner in failed:
            failed.append(name)
    if a.runs_only:
        return 1 if failed else 0
    rows, made = [], []
    for n in want:
        need = [name for name, _ in mods[n].cases(ctx)]
        need += [r for name in need for r in runs if r.startswith(name + SEED_SEP)]
        lacking = [name for name in need if name not in runs]
        if lacking and not getattr(mods[n], "TOLERATES_MISSING", False):
            print(f"[figures] figure {n}: skipped, cases {lacking} did not finish", file=sys.stderr)
            continue
        recorded = [name for name in need if name in runs and runs[name].dir is None]
        if recorded and not getattr(mods[n], "FROM_RECORDS", False):  # it reads series, snapshots or raw forces
            print(f"[figures] figure {n}: skipped, cases {recorded} are only records here (scripts/case_records.py); "
                  "draw it with --records none, which reruns them", file=sys.stderr)
            continue
        rows += mods[n].make(ctx, {name: runs[name] for name in need if name in runs})
        made.append(n)
        print(f"[figures] figure {n} ({mods[n].TITLE}) -> {ctx.out}/fig{n:02d}.png", flush=True)
    os.makedirs(ctx.out, exist_ok=True)
    write_values(os.path.join(ctx.out, "values.csv"), rows, set(made))
    write_costs(os.path.join(ctx.out, "costs.csv"), mods, want, ctx, runs)
    print(f"[figures] {ctx.out}/values.csv: {len(rows)} rows from figures {made}; failed cases: {failed or 'none'}")
    tolerated = {name for n in made if getattr(mods[n], "TOLERATES_MISSING", False) for name, _ in mods[n].cases(ctx)}
    return 1 if set(failed) - tolerated or len(made) != len(want) else 0


if __name__ == "__main__":
    sys.exit(main())

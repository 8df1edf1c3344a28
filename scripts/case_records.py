"""Case records: a finished case reduced to what the pooled figures need, small
enough to commit, so that a study spanning sessions survives a fresh machine.

A tellin-swimmer run directory holds its series and every contact force of
every probe (tens of MB a case); figures 5, 7 and 9 use of it only the
summary, per probe the count N_c of strong contacts in the region of interest
at the medium's fixed F_c, the number of contacts in it and the top-0.1 % force
of all contacts (F_c itself at the base cases), and (figure 7) the retardation
dt_R, dy_R after each wing reversal, which examples/fig06_dynamics/fig06_reversal
finds in the series. A record keeps exactly that, as JSON (a few kB):

  {"format": "tellin-case-record", "version": 3, "case": ..., "f_c": F_c the
   counts were made at, "summary": {...summary.toml...},
   "medium_thresholds": {"0.0005": .., "0.001": F_c, "0.002": ..},
   "probe_columns": [...COLUMNS_V3...], "probes": [[...], ...],
   "force_histogram_log10_edges": [lo, hi, bins per decade],
   "retardation_columns": [...fig06_reversal's CSV header...],
   "retardations": [[...its rows, as printed...], ...],
   "reversal_peak_columns": [...], "reversal_peaks": [[...], ...]}

Version 3 holds every number of a probe that any figure reads of it, so that
a case at the paper's resolution (hours of a machine) never runs twice: per
probe its time, y, ydot, the contact count and <F> of the whole system, N_c
at F_c and at each medium-wide threshold S^-1(q) (q = 5e-4, 1e-3, 2e-3 of the
base case's static bed: medium_thresholds), at each per-probe threshold
k <F> (k = 1, 2, 5) and S^-1(q) of that probe, the zones' Z and counts, the
mobilised mass and momentum, and a histogram of all contact forces (20 bins
a decade, for figure 11); per wing reversal the largest |F_y| of the swimmer
within T/4 after it (figure 8, from the series). Versions 1 (no retardations)
and 2 (N_c at F_c and the top-0.1 % force only) are read too; a figure that
needs what an old record lacks (RECORD_NEEDS in its module) reruns the case.

A record stands in for its run only where it was counted at the same F_c and
carries the identity the case's arguments give now (scripts/figures.py checks
both); anything else a figure asks of it is an error naming the case, so a
figure that needs the raw run (its series, its snapshots, other thresholds)
says that the case must be rerun rather than drawing from less.
"""
import json
import os

FORMAT, VERSION = "tellin-case-record", 3
READ_VERSIONS = (1, 2, 3)  # version 1: no retardations; 2: N_c at F_c only
TOP_FRACTION = 1e-3  # the top 0.1 % (F_c, paper section 3.2)
COLUMNS = ["static", "cycle", "opening", "theta", "n_roi", "strong", "top_0.001"]
# figure 12's thresholds (paper appendix): k <F> and S^-1(q) of one instant,
# and the same q taken once per medium from its base case's static bed, as F_c
MEAN_FACTORS = (1.0, 2.0, 5.0)
QUANTILES = (5e-4, 1e-3, 2e-3)
ZONE_KEYS = ("r_g", "z_tip", "n_tip", "z_hub", "n_hub")
MOBILISED_KEYS = ("threshold_speed", "count", "mass", "momentum")
HISTOGRAM = (-10.0, 1.0, 20)  # log10 F (N) from 1e-10 to 10 N, 20 bins a decade (figure 11)
COLUMNS_V3 = COLUMNS + ["time", "y", "ydot", "n_all", "mean_force"] + [f"zone_{k}" for k in ZONE_KEYS] \
    + [f"mobilised_{k}" for k in MOBILISED_KEYS] + [f"strong_mean_{k:g}" for k in MEAN_FACTORS] \
    + [f"top_{q:g}" for q in QUANTILES] + [f"strong_top_{q:g}" for q in QUANTILES] \
    + [f"strong_medium_{q:g}" for q in QUANTILES] + ["force_histogram"]
REVERSAL_PEAK_COLUMNS = ["cycle", "stroke", "t_reversal_over_T", "max_abs_Fy"]


def rule_key(kind, value):
    """A threshold rule: ("fixed", F) a force (F_c, or a medium's S^-1(q) from
    its base case's static bed: medium_q_thresholds in scripts/figures.py),
    ("mean", k) k <F> of the probe, ("quantile", q) S^-1(q) of the probe."""
    if kind not in ("fixed", "mean", "quantile"):
        raise ValueError(f"unknown threshold rule '{kind}'")
    return kind, float(value)


def histogram_edges():
    import numpy as np
    lo, hi, per = HISTOGRAM
    return 10.0 ** np.linspace(lo, hi, int(round((hi - lo) * per)) + 1)


def force_histogram(force):
    """[first bin, counts...] of all contact forces on the log edges (trailing and leading zeros dropped)."""
    import numpy as np
    f = np.asarray(force, float)
    counts, _ = np.histogram(np.clip(f, histogram_edges()[0], histogram_edges()[-1] * (1 - 1e-12)), histogram_edges())
    nz = np.nonzero(counts)[0]
    if not len(nz):
        return [0]
    return [int(nz[0])] + [int(c) for c in counts[nz[0]:nz[-1] + 1]]


def histogram_counts(packed):
    """The full-length counts of a packed histogram (force_histogram)."""
    import numpy as np
    counts = np.zeros(len(histogram_edges()) - 1, dtype=np.int64)
    counts[packed[0]:packed[0] + len(packed) - 1] = packed[1:]
    return counts


class RecordProbe:
    """A probe as the record keeps it: N_c at one F_c, n_roi, the top-0.1 % force;
    in a version-3 record every number of the probe that a figure reads
    (COLUMNS_V3): a figure asking for one the record lacks gets an error naming
    the case."""

    def __init__(self, case, d, f_c, medium=None):
        self.case, self.f_c = case, f_c
        self.static, self.cycle, self.opening, self.theta = bool(d["static"]), int(d["cycle"]), bool(d["opening"]), \
            float(d["theta"])
        self._n_roi, self._strong, self._top = int(d["n_roi"]), int(d["strong"]), float(d["top_0.001"])
        self._d = d
        self._medium = {float(q): v for q, v in (medium or {}).items() if v is not None}
        if d.get("time") is not None:  # version 3
            self.time, self.y, self.ydot = float(d["time"]), float(d["y"]), float(d["ydot"])
            self.mean_force, self.n_all = float(d["mean_force"]), int(d["n_all"])
            self.zones = {k: float(d[f"zone_{k}"]) for k in ZONE_KEYS}
            self.mobilised = {k: float(d[f"mobilised_{k}"]) for k in MOBILISED_KEYS}

    def _column(self, name, what):
        v = self._d.get(name)
        if v is None:
            raise AttributeError(f"case {self.case}: {what} is not in the case's record (version {2 if 'time' not in self._d or self._d['time'] is None else 3}); rerun the case")
        return v

    def strong(self, f_c):
        if f_c == self.f_c:
            return self._strong
        for q, f in self._medium.items():
            if f == f_c and self._d.get(f"strong_medium_{q:g}") is not None:
                return int(self._d[f"strong_medium_{q:g}"])
        raise ValueError(f"case {self.case}: its record counted N_c at F_c = {self.f_c!r} N"
                         + (f" and at the medium's S^-1(q) {sorted(self._medium.values())}" if self._medium else "")
                         + f", asked for {f_c!r} N; rerun the case (its record cannot count at another threshold)")

    def strong_by(self, kind, value):
        """N_c in the ROI above the threshold of a rule (rule_key)."""
        kind, value = rule_key(kind, value)
        if kind == "fixed":
            return self.strong(value)
        name = {"mean": f"strong_mean_{value:g}", "quantile": f"strong_top_{value:g}"}[kind]
        if name not in COLUMNS_V3:
            raise ValueError(f"case {self.case}: records keep {kind} thresholds at "
                             f"{MEAN_FACTORS if kind == 'mean' else QUANTILES} only, asked for {value:g}")
        return int(self._column(name, f"N_c above the {kind} threshold {value:g}"))

    @property
    def n_roi(self):
        return self._n_roi

    def top_threshold(self, q=TOP_FRACTION):
        if q == TOP_FRACTION:
            return self._top
        if q not in QUANTILES:
            raise ValueError(f"case {self.case}: its record keeps the top-q force for q in {QUANTILES}, asked for q = {q:g}")
        return float(self._column(f"top_{q:g}", f"the top-{q:g} force"))

    def force_histogram(self):
        """Counts of all contact forces on histogram_edges()."""
        return histogram_counts(self._column("force_histogram", "the force histogram"))

    def __getattr__(self, name):  # force, in_roi (and, before version 3, zones, mobilised, y ...): only the raw probe has them
        if name.startswith("_"):
            raise AttributeError(name)
        raise AttributeError(f"case {self.case}: '{name}' of a probe is not in the case's record; rerun the case")


def probe_count(p, kind, value):
    """N_c of a raw probe (scripts/figures.py Probe) above a rule's threshold (rule_key)."""
    import numpy as np
    kind, value = rule_key(kind, value)
    if kind == "fixed":
        return p.strong(value)
    if kind == "mean":
        return p.strong(value * float(np.mean(p.force)) if len(p.force) else 0.0)
    return p.strong(p.top_threshold(value))


def key_of(p):
    return "static" if p.static else (p.cycle, "opening" if p.opening else "closing", p.theta)


class RecordRun:
    """A finished case read from its record: .summary, .identity, .probes(),
    .probe(), .delta_strong(f_c) as a run directory's (scripts/figures.py Run)."""

    def __init__(self, name, path):
        with open(path) as f:
            d = json.load(f)
        if d.get("format") != FORMAT or d.get("version") not in READ_VERSIONS:
            raise ValueError(f"{path} is not a {FORMAT} of version {' or '.join(map(str, READ_VERSIONS))}")
        self.name, self.dir, self.path = name, None, path
        self.summary, self.f_c = d["summary"], float(d["f_c"])
        self.version = int(d["version"])
        self._probes = {}
        columns = COLUMNS_V3 if self.version >= 3 else COLUMNS
        if d.get("probe_columns") != columns:
            raise ValueError(f"{path}: probe columns {d.get('probe_columns')}, expected {columns}")
        # {q: S^-1(q) of the medium's base case at its static start}, the thresholds counted at
        self.medium_thresholds = {float(q): (None if v is None else float(v))
                                  for q, v in d.get("medium_thresholds", {}).items()}
        for row in d["probes"]:
            rp = RecordProbe(name, dict(zip(columns, row)), self.f_c, self.medium_thresholds)
            self._probes[key_of(rp)] = rp
        pcols = d.get("reversal_peak_columns")
        self._reversal_peaks = None if pcols is None else [dict(zip(pcols, row)) for row in d["reversal_peaks"]]
        # fig06_reversal's rows as it printed them (strings, as csv.DictReader gives them), or None
        cols = d.get("retardation_columns")
        self._retardations = None if cols is None else [dict(zip(cols, row)) for row in d["retardations"]]

    def has(self, need, angles=None):
        """Whether the record holds what a figure's RECORD_NEEDS names: 'retardations',
        'reversal_peaks', or 'probes_v3' (every number of COLUMNS_V3 for the probes
        at `angles`, deg, and the static one; all probes if None)."""
        if need == "retardations":
            return self._retardations is not None
        if need == "probes_v3":
            wanted = [p for k, p in self._probes.items() if angles is None or k == "static" or p.theta in angles]
            return self.version >= 3 and all(p._d.get("time") is not None for p in wanted)
        if need == "reversal_peaks":
            return self._reversal_peaks is not None
        raise ValueError(f"unknown record need '{need}'")

    def reversal_peaks(self):
        """Per wing reversal: cycle, stroke (the one that ended), t_reversal_over_T, max_abs_Fy within T/4 after it."""
        if self._reversal_peaks is None:
            raise RuntimeError(f"case {self.name}: its record ({self.path}) has no reversal peaks (version {self.version}); "
                               "rerun the case")
        return self._reversal_peaks

    def retardations(self):
        if self._retardations is None:
            raise RuntimeError(f"case {self.name}: its record ({self.path}) has no retardations (a version-1 record); "
                               "rerun the case")
        return self._retardations

    def probe_angles(self):
        """The angles (deg) of the record's stroke probes."""
        return {p.theta for k, p in self._probes.items() if k != "static"}

    @property
    def identity(self):
        return self.summary["identity_digest"]

    def probes(self):
        return self._probes

    def probe(self, cycle, stroke, theta):
        return self._probes.get((cycle, stroke, float(theta)))

    def delta_strong(self, f_c, threshold=None, rule=None):
        if threshold is not None:
            raise ValueError(f"case {self.name}: a record counts N_c at the thresholds it keeps (a rule, COLUMNS_V3), "
                             "not at a threshold computed from a probe's forces; rerun the case")
        from figures import delta_strong  # scripts/figures.py: eq. (3.1), the one rule for both kinds of run
        return delta_strong(self, f_c, rule=rule)

    def series(self):
        raise RuntimeError(f"case {self.name} is only a record ({self.path}): its series is not kept; rerun the case")


def renamed(record, name):
    """The same record under another case's name (two cases that are one run)."""
    import copy
    other = copy.copy(record)
    other.name = name
    return other


def record_path(directory, name):
    return os.path.join(directory, name + ".json")


def probe_row(p, f_c):
    return [p.static, p.cycle, p.opening, p.theta, p.n_roi, p.strong(f_c), p.top_threshold(TOP_FRACTION)]


def probe_row_v3(p, f_c, medium):
    """A raw probe's row of COLUMNS_V3; `medium`: {q: the medium's S^-1(q)} (None where unknown)."""
    import numpy as np
    mean_f = float(np.mean(p.force)) if len(p.force) else 0.0
    tops = {q: p.top_threshold(q) for q in QUANTILES}
    return probe_row(p, f_c) + [p.time, p.y, p.ydot, int(len(p.force)), mean_f] \
        + [p.zones[k] for k in ZONE_KEYS] + [p.mobilised[k] for k in MOBILISED_KEYS] \
        + [p.strong(k * mean_f) for k in MEAN_FACTORS] + [tops[q] for q in QUANTILES] \
        + [p.strong(tops[q]) for q in QUANTILES] \
        + [None if medium.get(q) is None else p.strong(medium[q]) for q in QUANTILES] + [force_histogram(p.force)]


def record_row(p):
    """A record's probe (RecordProbe) as a row of COLUMNS_V3 (None where a version-2 record lacks a column)."""
    return [p._d.get(c) for c in COLUMNS_V3]


def agree(a, b):
    """Two probe rows are of the same probe: equal wherever both hold a value (NaN equal to NaN:
    a zone without particles has no Z)."""
    def same(x, y):
        return x == y or (isinstance(x, float) and isinstance(y, float) and x != x and y != y)
    return all(x is None or y is None or same(x, y) for x, y in zip(a, b))


def write_record(directory, run, f_c, retardations=None, old=None, medium=None, reversal_peaks=None):
    """The version-3 record of a finished run (scripts/figures.py Run) counted
    at f_c and at the medium's S^-1(q) (`medium`: {q: threshold or None}), with
    its retardations (fig06_reversal's rows as dicts, or None) and reversal
    peaks (dicts of REVERSAL_PEAK_COLUMNS, or None), written atomically
    (temporary file, then rename). `old`: the record it replaces; where that
    is the same run (identity, cycles, F_c), its probes at other angles are
    kept (a case run for other figures' probes, e.g. geom_S11 for figure 5's
    every 5 deg and for figure 7's five angles; an older record's probes with
    the columns it has), and a probe both have must agree where both have a
    value (the run is deterministic): where one does not, the old record's
    probes are dropped, and stderr says which."""
    medium = {float(q): v for q, v in (medium or {}).items()}
    rows = {key_of(p): record_row(p) if isinstance(p, RecordProbe) else probe_row_v3(p, f_c, medium)
            for p in run.probes().values()}
    if old is not None and old.identity == run.identity and old.f_c == f_c and \
            int(old.summary["cycles"]) == int(run.summary["cycles"]):
        kept = {k: record_row(p) for k, p in old.probes().items()}
        if old.medium_thresholds != {q: medium.get(q) for q in old.medium_thresholds}:  # counted at other q thresholds
            for r in kept.values():
                r[COLUMNS_V3.index(f"strong_medium_{QUANTILES[0]:g}"):COLUMNS_V3.index("force_histogram")] = \
                    [None] * len(QUANTILES)
        differ = [k for k in kept if k in rows and not agree(rows[k], kept[k])]
        if differ:
            import sys
            print(f"[figures] case {run.name}: probe {differ[0]} is {rows[differ[0]][:7]} in the run and "
                  f"{kept[differ[0]][:7]} in its record {old.path} for the same identity {run.identity} ({len(differ)} "
                  "differ): the record's other probes are not kept", file=sys.stderr, flush=True)
        else:
            rows = {**kept, **rows}
            if retardations is None and old.has("retardations"):
                retardations = old.retardations()
            if reversal_peaks is None and old.has("reversal_peaks"):
                reversal_peaks = old.reversal_peaks()
    rows = sorted(rows.values(), key=lambda r: (not r[0], r[1], r[2], r[3]))
    lo, hi, per = HISTOGRAM
    head = {"format": FORMAT, "version": VERSION, "case": run.name, "f_c": f_c, "summary": run.summary,
            "medium_thresholds": {f"{q:g}": medium.get(q) for q in QUANTILES},
            "force_histogram_log10_edges": [lo, hi, per], "probe_columns": COLUMNS_V3}
    lines = [",\n".join(json.dumps(r) for r in rows)]
    for key, table in (("retardation", retardations), ("reversal_peak", reversal_peaks)):
        if table is not None:
            cols = list(table[0]) if table else []
            lines.append(f'"{key}_columns": {json.dumps(cols)},\n"{key}s": [\n'
                         + ",\n".join(json.dumps([q[c] for c in cols]) for q in table))
    os.makedirs(directory, exist_ok=True)
    path = record_path(directory, run.name)
    with open(path + ".tmp", "w") as f:  # one probe (retardation) a line, so that a record's diff reads
        f.write(json.dumps(head, sort_keys=True, default=str)[:-1] + ',\n"probes": [\n')
        f.write("\n],\n".join(lines) + "\n]}\n")
    os.replace(path + ".tmp", path)
    return path


def read_record(directory, name):
    """The record of a case, or None where there is none (or it is unreadable: said on stderr)."""
    path = record_path(directory, name)
    if not os.path.exists(path):
        return None
    try:
        return RecordRun(name, path)
    except (OSError, ValueError, KeyError, json.JSONDecodeError) as e:
        import sys
        print(f"[figures] record {path} ignored: {e}", file=sys.stderr, flush=True)
        return None


def differences(a, b):
    """What differs between two records of one case (RecordRun): the identity,
    the final state's digests, dy/L per cycle, the probes both have, the
    retardations where both keep them; [] when they are the same run. Build,
    wall times and paths may differ (a rerun on another machine)."""
    out = []
    for key in ("identity_digest", "state_digest", "state_digest_by_id", "series_digest", "cycles"):
        if str(a.summary.get(key)) != str(b.summary.get(key)):
            out.append(f"{key}: {a.summary.get(key)} vs {b.summary.get(key)}")
    if [float(v) for v in a.summary.get("dy_over_L_per_cycle", [])] != \
            [float(v) for v in b.summary.get("dy_over_L_per_cycle", [])]:
        out.append("dy/L per cycle")
    if a.f_c == b.f_c:
        pa, pb = a.probes(), b.probes()
        same_q = a.medium_thresholds == b.medium_thresholds
        differ = [k for k in set(pa) & set(pb) if probe_row(pa[k], a.f_c) != probe_row(pb[k], b.f_c)
                  or (same_q and not agree(record_row(pa[k]), record_row(pb[k])))]
        out += [f"probe {k}: {probe_row(pa[k], a.f_c)} vs {probe_row(pb[k], b.f_c)}" for k in sorted(differ, key=str)]
    if a.has("retardations") and b.has("retardations") and a.retardations() != b.retardations():
        out.append("retardations")
    if a.has("reversal_peaks") and b.has("reversal_peaks") and a.reversal_peaks() != b.reversal_peaks():
        out.append("reversal peaks")
    return out


if __name__ == "__main__":
    # python3 scripts/case_records.py OLD.json NEW.json: is a rerun the run its record says (exit 0) or not (1)
    import sys
    if len(sys.argv) != 3:
        sys.exit("usage: case_records.py OLD.json NEW.json")
    recs = [RecordRun(os.path.basename(p)[:-5], p) for p in sys.argv[1:]]
    diff = differences(*recs)
    shared = len(set(recs[0].probes()) & set(recs[1].probes()))
    print(f"{recs[0].name}: " + ("the same run" if not diff else "differs: " + "; ".join(diff[:5]))
          + f" ({recs[0].summary.get('build')} vs {recs[1].summary.get('build')}; {shared} probes in both)")
    sys.exit(1 if diff else 0)

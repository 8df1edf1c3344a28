"""Case records: a finished case reduced to what the pooled figures need, small
enough to commit, so that a study spanning sessions survives a fresh machine.

A tellin-swimmer run directory holds its series and every contact force of
every probe (tens of MB a case); figures 5, 7 and 9 use of it only the
summary, per probe the count N_c of strong contacts in the region of interest
at the medium's fixed F_c, the number of contacts in it and the top-0.1 % force
of all contacts (F_c itself at the base cases), and (figure 7) the retardation
dt_R, dy_R after each wing reversal, which examples/fig06_dynamics/fig06_reversal
finds in the series. A record keeps exactly that, as JSON (a few kB):

  {"format": "tellin-case-record", "version": 2, "case": ..., "f_c": F_c the
   counts were made at, "summary": {...summary.toml...},
   "probe_columns": ["static", "cycle", "opening", "theta", "n_roi",
                     "strong", "top_0.001"], "probes": [[...], ...],
   "retardation_columns": [...fig06_reversal's CSV header...],
   "retardations": [[...its rows, as printed...], ...]}

Version 1 records (no retardations) are read too; a figure that needs the
retardations (RECORD_NEEDS in its module) reruns a case whose record lacks them.

A record stands in for its run only where it was counted at the same F_c and
carries the identity the case's arguments give now (scripts/figures.py checks
both); anything else a figure asks of it is an error naming the case, so a
figure that needs the raw run (its series, its snapshots, other thresholds)
says that the case must be rerun rather than drawing from less.
"""
import json
import os

FORMAT, VERSION = "tellin-case-record", 2
READ_VERSIONS = (1, 2)  # version 1: no retardations
TOP_FRACTION = 1e-3  # the top 0.1 % (F_c, paper section 3.2)
COLUMNS = ["static", "cycle", "opening", "theta", "n_roi", "strong", "top_0.001"]


class RecordProbe:
    """A probe as the record keeps it: N_c at one F_c, n_roi, the top-0.1 % force."""

    def __init__(self, case, d, f_c):
        self.case, self.f_c = case, f_c
        self.static, self.cycle, self.opening, self.theta = bool(d["static"]), int(d["cycle"]), bool(d["opening"]), \
            float(d["theta"])
        self._n_roi, self._strong, self._top = int(d["n_roi"]), int(d["strong"]), float(d["top_0.001"])

    def strong(self, f_c):
        if f_c != self.f_c:
            raise ValueError(f"case {self.case}: its record counted N_c at F_c = {self.f_c!r} N, asked for {f_c!r} N; "
                             "rerun the case (its record cannot count at another threshold)")
        return self._strong

    @property
    def n_roi(self):
        return self._n_roi

    def top_threshold(self, q=TOP_FRACTION):
        if q != TOP_FRACTION:
            raise ValueError(f"case {self.case}: its record keeps only the top-{TOP_FRACTION:g} force, asked for q = {q:g}")
        return self._top

    def __getattr__(self, name):  # force, in_roi, zones, mobilised, y, time ...: only the raw probe has them
        raise AttributeError(f"case {self.case}: '{name}' of a probe is not in the case's record; rerun the case")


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
        self._probes = {}
        if d.get("probe_columns") != COLUMNS:
            raise ValueError(f"{path}: probe columns {d.get('probe_columns')}, expected {COLUMNS}")
        for row in d["probes"]:
            rp = RecordProbe(name, dict(zip(COLUMNS, row)), self.f_c)
            self._probes[key_of(rp)] = rp
        # fig06_reversal's rows as it printed them (strings, as csv.DictReader gives them), or None
        cols = d.get("retardation_columns")
        self._retardations = None if cols is None else [dict(zip(cols, row)) for row in d["retardations"]]

    def has(self, need):
        """Whether the record holds what a figure's RECORD_NEEDS names ('retardations')."""
        if need == "retardations":
            return self._retardations is not None
        raise ValueError(f"unknown record need '{need}'")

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

    def delta_strong(self, f_c, threshold=None):
        if threshold is not None:
            raise ValueError(f"case {self.name}: its record counts N_c at F_c only; rerun the case for other thresholds")
        from figures import delta_strong  # scripts/figures.py: eq. (3.1), the one rule for both kinds of run
        return delta_strong(self, f_c)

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


def write_record(directory, run, f_c, retardations=None, old=None):
    """The record of a finished run (scripts/figures.py Run) counted at f_c,
    with its retardations (fig06_reversal's rows as dicts, or None), written
    atomically (temporary file, then rename). `old`: the record it replaces;
    where that is the same run (identity, cycles, F_c), its probes at other
    angles are kept (a case run for other figures' probes, e.g. geom_S11 for
    figure 5's every 5 deg and for figure 7's five angles), and a probe both
    have must agree (the run is deterministic): where one does not, the old
    record's probes are dropped, and stderr says which."""
    rows = {key_of(p): probe_row(p, f_c) for p in run.probes().values()}
    if old is not None and old.identity == run.identity and old.f_c == f_c and \
            int(old.summary["cycles"]) == int(run.summary["cycles"]):
        kept = {k: probe_row(p, f_c) for k, p in old.probes().items()}
        differ = [k for k in kept if k in rows and rows[k] != kept[k]]
        if differ:
            import sys
            print(f"[figures] case {run.name}: probe {differ[0]} is {rows[differ[0]]} in the run and {kept[differ[0]]} "
                  f"in its record {old.path} for the same identity {run.identity} ({len(differ)} differ): the record's "
                  "other probes are not kept", file=sys.stderr, flush=True)
        else:
            rows = {**kept, **rows}
            if retardations is None and old.has("retardations"):
                retardations = old.retardations()
    rows = sorted(rows.values(), key=lambda r: (not r[0], r[1], r[2], r[3]))
    head = {"format": FORMAT, "version": VERSION, "case": run.name, "f_c": f_c, "summary": run.summary,
            "probe_columns": COLUMNS}
    lines = [",\n".join(json.dumps(r) for r in rows)]
    if retardations is not None:
        cols = list(retardations[0]) if retardations else []
        lines.append(f'"retardation_columns": {json.dumps(cols)},\n"retardations": [\n'
                     + ",\n".join(json.dumps([q[c] for c in cols]) for q in retardations))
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
        differ = [k for k in set(pa) & set(pb) if probe_row(pa[k], a.f_c) != probe_row(pb[k], b.f_c)]
        out += [f"probe {k}: {probe_row(pa[k], a.f_c)} vs {probe_row(pb[k], b.f_c)}" for k in sorted(differ, key=str)]
    if a.has("retardations") and b.has("retardations") and a.retardations() != b.retardations():
        out.append("retardations")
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

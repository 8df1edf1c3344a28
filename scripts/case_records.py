"""Case records: a finished case reduced to what the pooled figures need, small
enough to commit, so that a study spanning sessions survives a fresh machine.

A tellin-swimmer run directory holds its series and every contact force of
every probe (tens of MB a case); figures 5 and 9 use of it only the summary
and, per probe, the count N_c of strong contacts in the region of interest at
the medium's fixed F_c, the number of contacts in it and the top-0.1 % force
of all contacts (F_c itself at the base cases). A record keeps exactly that,
as JSON (a few kB):

  {"format": "tellin-case-record", "version": 1, "case": ..., "f_c": F_c the
   counts were made at, "summary": {...summary.toml...},
   "probe_columns": ["static", "cycle", "opening", "theta", "n_roi",
                     "strong", "top_0.001"], "probes": [[...], ...]}

A record stands in for its run only where it was counted at the same F_c and
carries the identity the case's arguments give now (scripts/figures.py checks
both); anything else a figure asks of it is an error naming the case, so a
figure that needs the raw run (its series, its snapshots, other thresholds)
says that the case must be rerun rather than drawing from less.
"""
import json
import os

FORMAT, VERSION = "tellin-case-record", 1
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
        if d.get("format") != FORMAT or d.get("version") != VERSION:
            raise ValueError(f"{path} is not a version-{VERSION} {FORMAT}")
        self.name, self.dir, self.path = name, None, path
        self.summary, self.f_c = d["summary"], float(d["f_c"])
        self._probes = {}
        if d.get("probe_columns") != COLUMNS:
            raise ValueError(f"{path}: probe columns {d.get('probe_columns')}, expected {COLUMNS}")
        for row in d["probes"]:
            rp = RecordProbe(name, dict(zip(COLUMNS, row)), self.f_c)
            self._probes[key_of(rp)] = rp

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


def write_record(directory, run, f_c):
    """The record of a finished run (scripts/figures.py Run) counted at f_c,
    written atomically (temporary file, then rename)."""
    rows = sorted([[p.static, p.cycle, p.opening, p.theta, p.n_roi, p.strong(f_c), p.top_threshold(TOP_FRACTION)]
                   for p in run.probes().values()], key=lambda r: (not r[0], r[1], r[2], r[3]))
    head = {"format": FORMAT, "version": VERSION, "case": run.name, "f_c": f_c, "summary": run.summary,
            "probe_columns": COLUMNS}
    os.makedirs(directory, exist_ok=True)
    path = record_path(directory, run.name)
    with open(path + ".tmp", "w") as f:  # one probe a line, so that a record's diff reads
        f.write(json.dumps(head, sort_keys=True, default=str)[:-1] + ',\n"probes": [\n')
        f.write(",\n".join(json.dumps(r) for r in rows) + "\n]}\n")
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

#!/usr/bin/env python3
"""The resolution table small -> medium -> full of the swimmer study, from the
committed figures/<preset>/values.csv and case records, written between the
markers of docs/verification/resolution.md (or printed with --print).

Each row is one number of the paper at each preset (mean +/- standard error
over cycles 2..n, or over seeds and cycles where a figure pools seeds), and
the change from one preset to the next in combined standard errors: a change
under 2 is within the spread, so that number has converged as far as these
resolutions tell. Forces are scaled to the paper's bed (d = 1 mm, H0 = 32.5
mm; the `_scaled_to_paper` rows of values.csv). A preset with no such row
(a figure not drawn there, or `full` before its cases ran) shows "-".

usage: python3 scripts/convergence_table.py [--print]
"""
import csv
import json
import math
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
from figures import force_scale  # noqa: E402  (the scaling of values.csv's _scaled_to_paper rows)
PRESETS = ("small", "medium", "full")
PAGE = os.path.join(ROOT, "docs", "verification", "resolution.md")
BEGIN, END = "<!-- convergence table: scripts/convergence_table.py -->", "<!-- end of the convergence table -->"

# (label, figure, quantity of values.csv), (label, "record", case): a record's dy/L over cycles 2..n, or
# (label, "record_fc", case): the F_c a record was counted at, scaled to the paper's bed
ROWS = (
    ("dy/L, base case (the preset's T)", "2", "dy_over_L_base"),
    ("dy/L, base case at T = 2 s", "record", "inertia_mu0.4_m0.60_T2"),
    ("dy/L, rods", "2", "dy_over_L_rods"),
    ("dy/L, mu = 0 (the preset's T)", "2", "dy_over_L_frictionless"),
    ("dy/L, mu = 0 at T = 2 s", "record", "inertia_mu0_m0.60_T2"),
    ("dy/L, dynamic (2.38 g, T = 0.05 s)", "record", "inertia_mu0.4_m2.38_T0.05"),
    ("phi0, mu = 0.4", "2", "phi0_mu0.4"),
    ("phi0, mu = 0", "2", "phi0_mu0"),
    ("Z, mu = 0.4 (bulk)", "2", "Z_mu0.4"),
    ("Z, mu = 0 (bulk)", "2", "Z_mu0"),
    ("Z_I plateau, opening", "4", "Z_I_plateau_opening"),
    ("Z_II peak, closing", "4", "Z_II_peak_closing"),
    ("F_c mu = 0.4 (mN, scaled)", "5", "F_c_mu0.4_static_start_scaled_to_paper"),
    ("F_c mu = 0.4 (mN, scaled; the dynamic case's record)", "record_fc", "inertia_mu0.4_m2.38_T0.05"),
    ("F_c mu = 0 (mN, scaled)", "5", "F_c_mu0_static_start_scaled_to_paper"),
    ("<F> static bed, mu = 0.4 (mN, scaled)", "11", "mean_force_mu0.4_static_bed_scaled_to_paper"),
    ("alpha (L/d)^3, the paper's cases", "5", "alpha_times_L_over_d_cubed"),
    ("dN_c, base case", "5", "dN_c_geom_S11"),
    ("S/d of the peak (S in mm)", "5", "S_over_d_of_peak"),
    ("S/d of the peak (S = k d)", "5", "S_over_d_of_peak_fixed_S_over_d"),
    ("eq. (3.3) n, T_c/T <= 0.33", "9", "n_to_0.33_with_mixed_both"),
    ("eq. (3.3) beta, T_c/T <= 0.33", "9", "beta_to_0.33_with_mixed_both"),
)


def values(preset):
    path = os.path.join(ROOT, "figures", preset, "values.csv")
    if not os.path.exists(path):
        return {}
    with open(path) as f:
        return {(r["figure"], r["quantity"]): r for r in csv.DictReader(f)}


def record_dy(preset, case):
    path = os.path.join(ROOT, "figures", preset, "records", case + ".json")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        dy = [float(v) for v in json.load(f)["summary"]["dy_over_L_per_cycle"]][1:]
    if len(dy) < 2:
        return None
    m = sum(dy) / len(dy)
    return m, math.sqrt(sum((x - m) ** 2 for x in dy) / (len(dy) - 1) / len(dy))


def number(preset, table, figure, quantity):
    """(mean, standard error or nan) of a row at a preset, or None."""
    if figure == "record":
        return record_dy(preset, quantity)
    if figure == "record_fc":
        path = os.path.join(ROOT, "figures", preset, "records", quantity + ".json")
        if not os.path.exists(path):
            return None
        with open(path) as f:
            f_c = float(json.load(f)["f_c"])
        return f_c * 1e3 * force_scale(preset), float("nan")
    r = table.get((figure, quantity))
    if r is None or r["ours"] == "":
        return None
    return float(r["ours"]), float(r["stderr"]) if r["stderr"] not in ("", "nan") else float("nan")


def cell(v):
    if v is None:
        return "-"
    m, se = v
    return f"{m:.4g}" + ("" if math.isnan(se) else f" +/- {se:.2g}")


def change(a, b):
    """The change a -> b in combined standard errors (words)."""
    if a is None or b is None:
        return "-"
    d = b[0] - a[0]
    se = math.hypot(a[1], b[1]) if not (math.isnan(a[1]) or math.isnan(b[1])) else float("nan")
    if math.isnan(se) or se == 0:
        return f"{d:+.3g}"
    return f"{d:+.3g} ({abs(d) / se:.1f} se)"


def table():
    tables = {p: values(p) for p in PRESETS}
    lines = ["| quantity | small | medium | full | small -> medium | medium -> full |", "|---|---|---|---|---|---|"]
    for label, figure, quantity in ROWS:
        v = [number(p, tables[p], figure, quantity) for p in PRESETS]
        lines.append(f"| {label} | {cell(v[0])} | {cell(v[1])} | {cell(v[2])} | {change(v[0], v[1])} | {change(v[1], v[2])} |")
    return "\n".join(lines)


def main():
    text = table()
    if "--print" in sys.argv:
        print(text)
        return 0
    with open(PAGE) as f:
        page = f.read()
    if BEGIN not in page or END not in page:
        sys.exit(f"{PAGE} has no convergence-table markers")
    head, rest = page.split(BEGIN, 1)
    page = head + BEGIN + "\n" + text + "\n" + END + rest.split(END, 1)[1]
    with open(PAGE + ".tmp", "w") as f:
        f.write(page)
    os.replace(PAGE + ".tmp", PAGE)
    print(f"{PAGE}: {len(ROWS)} rows")
    return 0


if __name__ == "__main__":
    sys.exit(main())

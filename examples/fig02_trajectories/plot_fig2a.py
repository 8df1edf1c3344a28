#!/usr/bin/env python3
"""Figure 2a: swimmer position y/L against t/T for one or more runs.

usage: plot_fig2a.py RUN_DIR [RUN_DIR ...] [--out fig2a.png] [--table fig2a.csv]

Each RUN_DIR is a tellin-swimmer output directory (series.h5, summary.toml).
Writes the plot and a table of per-cycle net displacement dy/L per run.
"""
import argparse
import os
import tomllib

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

L = 15e-3  # wing length (m), paper table 1


def load(run):
    with open(os.path.join(run, "summary.toml"), "rb") as f:
        meta = tomllib.load(f)
    with h5py.File(os.path.join(run, "series.h5"), "r") as h:
        grp = h["columns"] if "columns" in h else h
        t = np.asarray(grp["t"])
        y = np.asarray(grp["y"])
    return meta, t, y


def per_cycle(t, y, period, cycles):
    ys = np.interp(np.arange(cycles + 1) * period, t, y)
    return np.diff(ys) / L


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--out", default="fig2a.png")
    ap.add_argument("--table", default=None)
    a = ap.parse_args()
    fig, ax = plt.subplots(figsize=(6, 3.5))
    rows = []
    for run in a.runs:
        meta, t, y = load(run)
        T = meta["period"]
        label = f"{meta['variant']} ({meta['preset']}, S/d = {meta['S_over_d']:.3g})"
        ax.plot(t / T, y / L, label=label)
        dy = per_cycle(t, y, T, int(round(t[-1] / T)))
        amp = (y.max() - y.min()) / L
        rows.append((meta["variant"], meta["preset"], meta["Tc_over_T"], dy.mean() if len(dy) else float("nan"),
                     dy.std() if len(dy) > 1 else 0.0, amp, meta["phi0"], meta["wall_time_s"]))
    ax.set_xlabel("t / T")
    ax.set_ylabel("y / L")
    ax.axhline(0, color="0.7", lw=0.5)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(a.out, dpi=150)
    table = a.table or os.path.splitext(a.out)[0] + ".csv"
    with open(table, "w") as f:
        f.write("variant,preset,Tc_over_T,dy_over_L_per_cycle,spread,amplitude_over_L,phi0,wall_time_s\n")
        for r in rows:
            f.write(",".join(str(v) for v in r) + "\n")
    for r in rows:
        print(f"{r[0]:>12} {r[1]:>6}: dy/L per cycle = {r[3]:+.4f} +/- {r[4]:.4f}, amplitude {r[5]:.3f} L, phi0 {r[6]:.3f}")
    print(f"wrote {a.out} and {table}")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""phi0 and mean coordination number Z of the bulk of a tellin snapshot
(same region as scallop::measure_bed: container less 2 d at walls, floor and
surface, less a box 2 d around the swimmer; spheres counted by centre).

usage: bed_stats.py SNAPSHOT.h5 --d 2e-3 --width 64e-3 --height 52e-3 --depth 26e-3 [--gap 11e-3]
"""
import argparse

import h5py
import numpy as np

ap = argparse.ArgumentParser()
ap.add_argument("snapshot")
ap.add_argument("--d", type=float, required=True)
ap.add_argument("--width", type=float, required=True)
ap.add_argument("--height", type=float, required=True)
ap.add_argument("--depth", type=float, required=True)
ap.add_argument("--gap", type=float, default=11e-3)
a = ap.parse_args()
L = 15e-3
with h5py.File(a.snapshot, "r") as h:
    x = np.asarray(h["particles/position"])
    r = np.asarray(h["particles/radius"])
    ids = np.asarray(h["particles/id"])
    id1 = np.asarray(h["contacts/pair/id1"])
    id2 = np.asarray(h["contacts/pair/id2"])
hw, d, hub = a.width / 2 - 2 * a.d, a.d, a.height - a.depth
lo, hi = np.array([-hw, -hw, 2 * d]), np.array([hw, hw, a.height - 2 * d])
reach = a.gap / 2 + L + 2 * d
slo = np.array([-reach, -2 * d, hub - L / 2 - 2 * d])
shi = np.array([reach, L + 2 * d, hub + L / 2 + 2 * d])
inside = np.all((x >= lo) & (x <= hi), axis=1) & ~np.all((x >= slo) & (x <= shi), axis=1)
vol = np.prod(hi - lo) - np.prod(np.clip(np.minimum(hi, shi) - np.maximum(lo, slo), 0, None))
index = {int(k): i for i, k in enumerate(ids)}
count = np.zeros(len(x))
for p, q in zip(id1, id2):
    count[index[int(p)]] += 1
    count[index[int(q)]] += 1
phi = (4 / 3 * np.pi * r[inside] ** 3).sum() / vol
print(f"{a.snapshot}: phi = {phi:.4f}, Z = {count[inside].mean():.3f} ({inside.sum()} bulk particles)")

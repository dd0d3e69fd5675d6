#!/usr/bin/env python3
"""Summarise an atom_style sphere data file: atoms per type, diameters, extent of grains (type 1) and walls (type 2).

usage: scripts/data_summary.py FILE.data ...
"""
import math
import sys


def read(path):
    atoms, box, sect = [], {}, None
    for line in open(path):
        w = line.split("#")[0].split()
        if not w:
            continue
        if w[0] in ("Atoms", "Velocities"):
            sect = w[0]
            continue
        if sect is None and len(w) == 4 and w[2].endswith("lo"):
            box[w[2][0]] = (float(w[0]), float(w[1]))
        elif sect == "Atoms":
            atoms.append((int(w[0]), int(w[1]), float(w[2]), float(w[4]), float(w[5]), float(w[6])))
    return atoms, box


for path in sys.argv[1:]:
    atoms, box = read(path)
    print(path, "box", box)
    for t in sorted({a[1] for a in atoms}):
        a = [x for x in atoms if x[1] == t]
        d = [x[2] for x in a]
        z = [x[5] for x in a]
        rho = [math.hypot(x[3], x[4]) for x in a]
        print(f"  type {t}: {len(a)} atoms, d {min(d):.4f}..{max(d):.4f}, z {min(z):.4f}..{max(z):.4f}, "
              f"rho(0,0) max {max(rho):.4f}, x {min(x[3] for x in a):.3f}..{max(x[3] for x in a):.3f}")
    ids = sorted(a[0] for a in atoms)
    print("  ids contiguous 1..N:", ids == list(range(1, len(ids) + 1)))

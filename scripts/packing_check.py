#!/usr/bin/env python3
"""Checks a settled packing (atom_style sphere data file) as inputs/README.md reports it, and writes a LAMMPS text
dump of its grains so that `sablier analyze` can measure Phi(z) and the bulk volume fraction.

usage: scripts/packing_check.py FILE.data [--cylinder R [--rough]] [--dump OUT.dmp]

Prints: grains (type 1) and other atoms, the largest overlap between two spheres as a fraction of the smaller
diameter (minimum image across periodic x, y when no --cylinder is given), the grain top (max z + r) and the
number of grains outside their container (outside the box; for a smooth cylinder rho + r > R + 1 % of d; for a
wall of spheres (--rough, R = radius of the wall sphere centres) a grain centre beyond R, i.e. through the wall:
grains resting in the hollows between wall spheres reach past the wall's inner surface by design).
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
            atoms.append((int(w[0]), int(w[1]), float(w[2]) / 2, float(w[4]), float(w[5]), float(w[6])))
    return atoms, box


def main():
    args = sys.argv[1:]
    path = args[0]
    cyl = float(args[args.index("--cylinder") + 1]) if "--cylinder" in args else None
    dump = args[args.index("--dump") + 1] if "--dump" in args else None
    rough = "--rough" in args
    atoms, box = read(path)
    periodic = cyl is None
    lx, ly = box["x"][1] - box["x"][0], box["y"][1] - box["y"][0]
    cell = 2 * max(a[2] for a in atoms)
    grid = {}
    for k, a in enumerate(atoms):
        grid.setdefault((math.floor(a[3] / cell), math.floor(a[4] / cell), math.floor(a[5] / cell)), []).append(k)
    nx, ny = max(1, math.floor(lx / cell)), max(1, math.floor(ly / cell))
    worst, pair = 0.0, None
    for (cx, cy, cz), members in grid.items():
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for dz in (-1, 0, 1):
                    kx, ky = cx + dx, cy + dy
                    keys = [(kx, ky, cz + dz)]
                    if periodic:
                        keys = [((kx % (nx + 1)), (ky % (ny + 1)), cz + dz)] + keys
                    seen = set()
                    for key in keys:
                        for j in grid.get(key, []):
                            seen.add(j)
                    for i in members:
                        for j in seen:
                            if j <= i:
                                continue
                            a, b = atoms[i], atoms[j]
                            ddx, ddy, ddz = b[3] - a[3], b[4] - a[4], b[5] - a[5]
                            if periodic:
                                ddx -= lx * round(ddx / lx)
                                ddy -= ly * round(ddy / ly)
                            ov = a[2] + b[2] - math.sqrt(ddx * ddx + ddy * ddy + ddz * ddz)
                            f = ov / (2 * min(a[2], b[2]))
                            if f > worst:
                                worst, pair = f, (a[0], b[0])
    grains = [a for a in atoms if a[1] == 1]
    if cyl is None:
        out = [a for a in grains if not (box["x"][0] <= a[3] < box["x"][1] and box["y"][0] <= a[4] < box["y"][1] and a[5] - a[2] > -0.01)]
    elif rough:
        out = [a for a in grains if math.hypot(a[3], a[4]) > cyl or a[5] - a[2] < -0.01]
    else:
        out = [a for a in grains if math.hypot(a[3], a[4]) + a[2] > cyl + 0.01 * 2 * a[2] or a[5] - a[2] < -0.01]
    top = max(a[5] + a[2] for a in grains)
    print(f"{path}: {len(grains)} grains, {len(atoms) - len(grains)} base/wall spheres, {len(atoms)} atoms; "
          f"largest overlap {100 * worst:.3f} % of d (atoms {pair}); grain top {top:.3f}; grains outside the container: {len(out)}")
    if dump:
        with open(dump, "w") as o:
            o.write(f"ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n{len(grains)}\nITEM: BOX BOUNDS pp pp mm\n")
            for d in "xyz":
                o.write(f"{box[d][0]} {box[d][1]}\n")
            o.write("ITEM: ATOMS id type x y z radius\n")
            for a in grains:
                o.write(f"{a[0]} 1 {a[3]!r} {a[4]!r} {a[5]!r} {a[2]!r}\n")


main()

#!/usr/bin/env python3
"""Compare two LAMMPS text dump snapshots of the same atoms (dump custom, `dump_modify sort id`, %.17g).

Columns are matched by name from the `ITEM: ATOMS` line (id type x y z vx vy vz omegax omegay omegaz, any
subset). Rows are matched by id. Position differences use the minimum image along periodic axes (`pp` in the
BOX BOUNDS line), because two runs wrap an atom that crossed the boundary at different re-neighbor steps.
Reports the largest per-atom |dx| (Euclidean), |dv| and |domega|, and which atom has it.

usage: scripts/compare_dumps.py A.txt B.txt
       scripts/compare_dumps.py --dirs DIR_A DIR_B STEP [STEP ...]     (files DIR/dump.STEP.txt)
"""
import math
import sys


def read(path):
    with open(path) as f:
        lines = f.read().split("\n")
    snap = {"step": None, "periodic": [False] * 3, "length": [0.0] * 3, "cols": None, "rows": {}}
    i = 0
    while i < len(lines):
        l = lines[i]
        if l.startswith("ITEM: TIMESTEP"):
            snap["step"] = int(lines[i + 1])
            i += 2
        elif l.startswith("ITEM: BOX BOUNDS"):
            flags = l.split()[3:6]
            for k in range(3):
                lo, hi = map(float, lines[i + 1 + k].split()[:2])
                snap["periodic"][k] = flags[k] == "pp"
                snap["length"][k] = hi - lo
            i += 4
        elif l.startswith("ITEM: ATOMS"):
            cols = l.split()[2:]
            snap["cols"] = cols
            for row in lines[i + 1:]:
                if not row.strip():
                    continue
                if row.startswith("ITEM:"):
                    raise SystemExit(f"{path}: more than one snapshot")
                w = row.split()
                rec = dict(zip(cols, w))
                snap["rows"][int(rec["id"])] = rec
            break
        else:
            i += 1
    return snap


def vec(rec, names):
    return [float(rec[n]) for n in names]


def compare(pa, pb):
    a, b = read(pa), read(pb)
    if a["step"] != b["step"]:
        raise SystemExit(f"different steps: {a['step']} vs {b['step']}")
    if set(a["rows"]) != set(b["rows"]):
        raise SystemExit(f"different atom ids: {len(a['rows'])} vs {len(b['rows'])} atoms")
    out = {"step": a["step"], "atoms": len(a["rows"])}
    groups = {"x": ["x", "y", "z"], "v": ["vx", "vy", "vz"], "omega": ["omegax", "omegay", "omegaz"]}
    for key, names in groups.items():
        if not all(n in a["cols"] and n in b["cols"] for n in names):
            continue
        worst, who = -1.0, None
        for i, ra in a["rows"].items():
            rb = b["rows"][i]
            if ra["type"] != rb["type"]:
                raise SystemExit(f"atom {i}: type {ra['type']} vs {rb['type']}")
            d = [p - q for p, q in zip(vec(ra, names), vec(rb, names))]
            if key == "x":
                for k in range(3):
                    if a["periodic"][k] and a["length"][k] > 0:
                        d[k] -= a["length"][k] * round(d[k] / a["length"][k])
            n = math.sqrt(sum(c * c for c in d))
            if n > worst:
                worst, who = n, i
        out[f"max_d{key}"] = worst
        out[f"atom_d{key}"] = who
    return out


def main():
    args = sys.argv[1:]
    if args and args[0] == "--dirs":
        da, db, steps = args[1], args[2], args[3:]
        print("| step | atoms | max abs dx | atom | max abs dv | max abs domega |")
        print("|---|---|---|---|---|---|")
        for s in steps:
            r = compare(f"{da}/dump.{s}.txt", f"{db}/dump.{s}.txt")
            print(f"| {r['step']} | {r['atoms']} | {r['max_dx']:.3e} | {r['atom_dx']} | {r.get('max_dv', float('nan')):.3e} | "
                  f"{r.get('max_domega', float('nan')):.3e} |")
    elif len(args) == 2:
        r = compare(*args)
        for k, v in r.items():
            print(f"{k} {v}")
    else:
        raise SystemExit(__doc__)


if __name__ == "__main__":
    main()

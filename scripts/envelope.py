#!/usr/bin/env python3
"""LAMMPS against itself: how far do two lmp runs of the same test deck drift apart when only the neighbor skin
differs (0.2, the thesis value, vs 0.3)? Same physics, other neighbor-list build steps and pair order, so other
floating-point summation order; granular packings are chaotic, so this is the comparison horizon sablier can hope for.

For each scene: run tests/decks/<deck> twice (one tap of Per = 0.81, i.e. 8100 steps, then -var relaxSteps 2000:
10,100 steps), dumps every 100 steps, then compare the snapshots at STEPS with scripts/compare_dumps.py
(max per-atom |dx| with minimum image on periodic axes, |dv|, |domega|) and the grains' barycentre height.
Writes reference/envelope.md and reference/envelope.json. One lmp at a time.

usage: scripts/envelope.py [WORKDIR]     (default /tmp/sablier-envelope; dumps stay there)
       scripts/envelope.py --md-only    (rewrite envelope.md from envelope.json)
"""
import json
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "scripts"))
import compare_dumps as cd  # noqa: E402

SCENES = [("box_mono", "box.in"), ("box_poly", "box.in"), ("smooth_cyl", "smooth_cyl.in"), ("rough_cyl", "rough_cyl.in")]
SKINS = ["0.2", "0.3"]
STEPS = [500, 1000, 2000, 5000, 8100, 10100]


def zcm(path):
    s = cd.read(path)
    z = [float(r["z"]) for r in s["rows"].values() if r["type"] == "1"]
    return sum(z) / len(z)


def main():
    work = Path(sys.argv[1] if len(sys.argv) > 1 else "/tmp/sablier-envelope")
    work.mkdir(parents=True, exist_ok=True)
    res = {"steps": STEPS, "scenes": {}}
    for scene, deck in SCENES:
        runs = {}
        for skin in SKINS:
            out = work / f"{scene}_skin{skin}"
            cmd = ["lmp", "-in", f"tests/decks/{deck}", "-log", "none", "-var", "data", f"reference/configs/{scene}.data",
                   "-var", "out", str(out), "-var", "skin", skin, "-var", "relaxSteps", "2000"]
            t0 = time.time()
            p = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
            dt = time.time() - t0
            if p.returncode != 0:
                raise SystemExit(f"{' '.join(cmd)} failed:\n{p.stdout[-2000:]}")
            builds = [l for l in p.stdout.splitlines() if l.startswith("Neighbor list builds")]
            runs[skin] = {"command": " ".join(cmd), "out": str(out), "seconds": round(dt, 1), "neighbor_builds": builds}
            print(scene, skin, f"{dt:.1f} s", builds, flush=True)
        rows = []
        for s in STEPS:
            a, b = (f"{runs[k]['out']}/dump.{s}.txt" for k in SKINS)
            r = cd.compare(a, b)
            r["zcm_a"], r["zcm_b"] = zcm(a), zcm(b)
            r["d_zcm"] = abs(r["zcm_a"] - r["zcm_b"])
            rows.append(r)
        res["scenes"][scene] = {"runs": runs, "rows": rows}
    (ROOT / "reference/envelope.json").write_text(json.dumps(res, indent=2) + "\n")
    write_md(res)


def write_md(res):
    o = ["# LAMMPS against itself: the comparison envelope", "",
         "Two `lmp` (29 Sep 2021 - Update 2) runs of the same differential-test deck that differ only in the neighbor",
         "skin, `neighbor 0.2 bin` (the thesis value) and `neighbor 0.3 bin`. The physics is identical; the neighbor",
         "lists are rebuilt at other steps and hold the pairs in another order, so forces are summed in another order.",
         "Since the packings are chaotic, the difference grows from rounding level: this is the best agreement",
         "sablier can be expected to reach with `lmp` on these scenes, step by step. Made by `python3 scripts/envelope.py`",
         "(dumps in `/tmp/sablier-envelope`); numbers also in `envelope.json`.", "",
         "Each run: one tap (Per = 0.81: `fix move` on the type-2 spheres for tWig = 8100 steps), `unfix`, then",
         "2000 relaxation steps (`-var relaxSteps 2000`), i.e. 10,100 steps; dumps every 100 steps with `%.17g`, sorted",
         "by id. Columns: largest per-atom Euclidean difference of position (minimum image on periodic axes), velocity",
         "and angular velocity over all atoms (the moved type-2 spheres agree exactly), and the difference of the grains'",
         "barycentre height z_cm.", ""]
    for scene, v in res["scenes"].items():
        o += [f"## {scene}", "", "Commands (from the repository root):", "", "```"]
        o += [r["command"] for r in v["runs"].values()]
        wall = ", ".join("skin %s: %s s" % (k, r["seconds"]) for k, r in v["runs"].items())
        nb = "; ".join("skin %s: %s list builds (tap, relaxation)" % (k, ", ".join(b.split("=")[1].strip() for b in r["neighbor_builds"]))
                       for k, r in v["runs"].items())
        o += ["```", "", f"lmp wall time: {wall}. {nb}.", "",
              "| step | atoms | max abs dx | (atom) | max abs dv | max abs domega | z_cm (skin 0.2) | abs d z_cm |", "|---|---|---|---|---|---|---|---|"]
        for r in v["rows"]:
            o.append(f"| {r['step']} | {r['atoms']} | {r['max_dx']:.2e} | {r['atom_dx']} | {r['max_dv']:.2e} | {r['max_domega']:.2e} | "
                     f"{r['zcm_a']:.6f} | {r['d_zcm']:.2e} |")
        o.append("")
    o += ["## Summary: max per-atom position difference", "", "| step | " + " | ".join(res["scenes"]) + " |",
          "|---|" + "---|" * len(res["scenes"])]
    for i, s in enumerate(STEPS):
        o.append(f"| {s} | " + " | ".join(f"{v['rows'][i]['max_dx']:.1e}" for v in res["scenes"].values()) + " |")
    o += ["", "## Reading it", "",
          "* Up to step 2000 every scene agrees to better than 1e-11 d per atom, velocities to better than 1e-9: a",
          "  step-by-step comparison of sablier with `lmp` over the first 2000 steps can use tolerances of that order",
          "  (times a safety factor), since that is what changing only the summation order does.",
          "* Beyond that the growth depends on the scene: the periodic monodisperse box stays below 1e-8 for the whole",
          "  10,100 steps, the polydisperse one reaches 5e-7, the smooth cylinder 3e-4 and the rough cylinder (with",
          "  the most contacts against moving spheres) 1e-2 d, with velocity differences up to 0.4. Compare such runs",
          "  by statistics: the barycentre height differs by at most 5e-5 d here.",
          "* For comparison, a 394-atom box run with the *unset* mixed 1-2",
          "  pair of the unchanged Annex deck (skin 0.3 against 0.2) differs by 4e-11 at 2000 steps and 1e-3 at 10,000; with the 1-2 pair written",
          "  out (these decks) the same kind of box drifts far more slowly.",
          "* Comparing two sorted %.17g dumps by hand: `python3 scripts/compare_dumps.py A.txt B.txt`, or",
          "  `python3 scripts/compare_dumps.py --dirs DIR_A DIR_B 500 1000 2000` for a table.", ""]
    (ROOT / "reference/envelope.md").write_text("\n".join(o))


if __name__ == "__main__":
    if sys.argv[1:] == ["--md-only"]:
        write_md(json.loads((ROOT / "reference/envelope.json").read_text()))
    else:
        main()

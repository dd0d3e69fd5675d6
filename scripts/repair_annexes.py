#!/usr/bin/env python3
"""Apply the fewest repairs that make the as-printed Annex decks run in lmp with their intended meaning.

The repairs are data (REPAIRS below): each names the line of inputs/as-printed/annexN.in it touches, what is
done, and why. Physics is never changed (pair_coeff 2 * stays, PI = 3.141526 stays, ...).

usage:
  scripts/repair_annexes.py                 write inputs/annex{1,2,3}.in
  scripts/repair_annexes.py --partial DIR   also write DIR/annexN.kK.in = as printed with only the first K repairs
                                            (K = 0 .. all), to see the error LAMMPS reports after each repair
  scripts/repair_annexes.py --table         print the Markdown repair tables for inputs/README.md
"""
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

# kind: "join"   = append line+1 to line with one space (leading blanks of line+1 dropped)
#       "join0"  = append line+1 to line with nothing in between (a "$" / "{name}" split, or "f" / "ix ...")
#       "set"    = replace the whole line by `text`
#       "swap"   = move line `line` (read_data) up to `to` (before the group commands)
#       "sub"    = replace substring old by new in the line
REPAIRS = {
    "annex1.in": [
        (13, "join", None, "comment wrapped by the page: `grain/grain` alone is run as a command (Unknown command)"),
        (15, "join", None, "comment wrapped: `grain/parois` alone is an Unknown command"),
        (57, "join", None, "comment wrapped: `parois/parois` alone is an Unknown command"),
        (70, "join", None, "pair_coeff 1 1 split over two lines: the first half lacks the tangential args, the second is an Unknown command"),
        (73, "join", None, "pair_coeff 2 * split over two lines (same damage); `2 *` itself is kept as printed"),
        (93, "join", None, "dump split: the column list `type x y z radius` wrapped onto its own line"),
        (100, "join", None, "fix print split: the file name after `append` wrapped onto its own line"),
        (118, "join", None, "fix move split: `box` (of `units box`) wrapped onto its own line"),
    ],
    "annex2.in": [
        (32, "set", "variable  delT  equal  1e-4  #Timestep",
         "`delT` is used (v_delT in nstep, ${delT} in runtime) but never defined; the line is restored as Annex 3 prints it, with the timestep the deck uses (delta_tmd = 1e-4)"),
        (51, "swap", 49, "`group` before `read_data`: Group command before simulation box is defined; read_data moved above the two group lines"),
        (71, "join0", None, "`${gammat_gg}` split as `$` / `{gammat_gg}` across lines"),
        (73, "join0", None, "`${gammat_gp}` split as `$` / `{gammat_gp}` across lines"),
        (89, "join0", None, "fix wall/gran/region split as `$` / `{gammat_gp} ...` across lines"),
        (100, "join", None, "comment wrapped: `vecteur de la gravité` alone is an Unknown command"),
        (140, "join", None, "dump split: `type x y z radius` wrapped onto its own line (file name `rpack*.` kept as printed: it is legal)"),
        (142, "join", None, "comment wrapped: `dans un fichier ...` alone is an Unknown command"),
        (145, "join", None, "fix print split: the file name after `append` wrapped onto its own line"),
        (164, "join", None, "fix move split: `box #...` wrapped onto its own line"),
    ],
    "annex3.in": [
        (78, "join", None, "pair_coeff 1 1 split over two lines (not enough parameters for the tangential model)"),
        (80, "join", None, "pair_coeff 2 * split over two lines; `2 *` kept as printed"),
        (84, "join0", None, "`fix` split as `f` / `ix 1 libre nve/sphere` (Unknown command: f)"),
        (102, "join", None, "dump split: file name and columns wrapped onto their own line"),
        (123, "sub", ("parrois", "parois"), "group typo: `parrois` does not exist (Could not find fix group ID)"),
        (124, "sub", ("box        ${xw}", "box        #${xw}"),
         "the `#` before the trailing `${xw} ...` was lost (Illegal fix move command); Annex 2 prints it"),
        (123, "join", None, "fix move split: `box #${xw} ...` wrapped onto its own line"),
    ],
}


def apply(lines, repairs):
    """lines: as printed (index = line-1). Repairs refer to as-printed line numbers."""
    L = list(lines)
    for line, kind, arg, _ in repairs:
        i = line - 1
        if kind in ("join", "join0"):
            assert L[i] is not None and L[i + 1] is not None, (line, kind)
            nxt = L[i + 1].strip() if kind == "join" else L[i + 1]
            L[i] = L[i].rstrip() + (" " if kind == "join" else "") + nxt
            L[i + 1] = None
        elif kind == "set":
            L[i] = arg
        elif kind == "sub":
            old, new = arg
            assert old in L[i], (line, old)
            L[i] = L[i].replace(old, new)
        elif kind == "swap":
            j = arg - 1
            moved = L[i]
            del L[i]
            L.insert(j, moved)
        else:
            raise ValueError(kind)
    return [l for l in L if l is not None]


def printed(name):
    return (ROOT / "inputs/as-printed" / name).read_text(encoding="utf-8").split("\n")


def repaired_text(name, k=None):
    reps = REPAIRS[name] if k is None else REPAIRS[name][:k]
    return "\n".join(apply(printed(name), reps))


def table():
    for name, reps in REPAIRS.items():
        src = printed(name)
        print(f"\n### {name}\n")
        print("| # | line (as printed) | printed text | repaired text | why |")
        print("|---|---|---|---|---|")
        for n, (line, kind, arg, why) in enumerate(reps, 1):
            if kind in ("join", "join0"):
                before = src[line - 1] + " ⏎ " + src[line]
                after = apply([src[line - 1], src[line]], [(1, kind, None, "")])[0]
                where = f"{line}-{line + 1}"
            elif kind == "set":
                before, after, where = src[line - 1], arg, str(line)
            elif kind == "sub":
                before, after, where = src[line - 1], src[line - 1].replace(*arg), str(line)
            else:
                before = f"{src[arg - 1]} ⏎ {src[arg]} ⏎ {src[line - 1]}"
                after = f"{src[line - 1]} ⏎ {src[arg - 1]} ⏎ {src[arg]}"
                where = f"{arg}-{line}"
            esc = lambda s: "`" + " ".join(s.split()).replace("|", "\\|") + "`" if s.strip() else "(empty)"
            print(f"| {n} | {where} | {esc(before).replace(' ⏎ ', '` ⏎ `')} | {esc(after).replace(' ⏎ ', '` ⏎ `')} | {why} |")


def main():
    args = sys.argv[1:]
    if args[:1] == ["--table"]:
        table()
        return
    for name in REPAIRS:
        (ROOT / "inputs" / name).write_text(repaired_text(name), encoding="utf-8")
    if args[:1] == ["--partial"]:
        out = Path(args[1])
        out.mkdir(parents=True, exist_ok=True)
        for name, reps in REPAIRS.items():
            for k in range(len(reps) + 1):
                (out / name.replace(".in", f".k{k}.in")).write_text(repaired_text(name, k), encoding="utf-8")


if __name__ == "__main__":
    main()

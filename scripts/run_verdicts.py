#!/usr/bin/env python3
"""Ask real LAMMPS (lmp) what it says about each Annex deck, as printed and repaired.

For each annex, in a fresh temporary directory holding a suitable data file under the name the deck reads:
  * as printed:   lmp -in annexN.in -log none            -> exit status, ERROR / Last command lines
  * peel:         the as-printed deck with only the first K repairs of scripts/repair_annexes.py (K = 0..n-1),
                  so each next error LAMMPS would report is known (lmp stops at the first one)
  * leave-one-out: all repairs but one (shortened as below), so the error each damage causes on its own is known
  * repaired:     inputs/annexN.in shortened (nCyc -> 1, nr -> 0.1: one tap of 8100 steps + 811 relaxation steps;
                  Annex 2 also radsim -> 3 to fit the 3 d test cylinder) -> must run; the first lines are kept
Writes reference/as-printed-verdicts.json. Runs one lmp at a time.

usage: scripts/run_verdicts.py
"""
import json
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "scripts"))
import repair_annexes as ra  # noqa: E402

DATA = {  # deck -> (file name the deck reads, test configuration given under that name)
    "annex1.in": ("configuration.box", "reference/configs/box_mono.data"),
    "annex2.in": ("configuration.smooth", "reference/configs/smooth_cyl.data"),
    "annex3.in": ("configuration.cylindre", "reference/configs/rough_cyl.data"),
}
SHORTEN = [  # (regex on a whole line, replacement, note)
    (r"^(\s*variable\s+nCyc\s+equal\s+)\S+", r"\g<1>1", "`variable nCyc equal 1` (one tap)"),
    (r"^(\s*variable\s+nr\s+equal\s+)\S+", r"\g<1>0.1", "`variable nr equal 0.1` (tRelax = 811 steps)"),
    (r"^(\s*variable\s+radsim\s+equal\s+)\S+", r"\g<1>3", "`variable radsim equal 3` (wall radius of the test cylinder)"),
]


def shorten(text):
    notes = []
    for pat, rep, note in SHORTEN:
        text, n = re.subn(pat, rep, text, flags=re.M)
        if n:
            notes.append(note)
    return text, notes


def run(deck_text, name, extra=(), timeout=300):
    dname, dsrc = DATA[name]
    with tempfile.TemporaryDirectory(prefix="verdict-") as tmp:
        tmp = Path(tmp)
        shutil.copy(ROOT / dsrc, tmp / dname)
        (tmp / name).write_text(deck_text, encoding="utf-8")
        cmd = ["lmp", "-in", name, "-log", "none", *extra]
        p = subprocess.run(cmd, cwd=tmp, capture_output=True, text=True, timeout=timeout)
        made = sorted(str(f.relative_to(tmp)) for f in tmp.rglob("*") if f.name not in (name, dname))
    out = p.stdout.splitlines()
    err = [l for l in out if l.startswith("ERROR")]
    last = [l for l in out if l.startswith("Last command:")]
    warn = sorted(set(l for l in out if l.startswith("WARNING")))
    return {
        "command": " ".join(cmd),
        "data_file": f"{dname} (copy of {dsrc})",
        "exit_status": p.returncode,
        "error": err[0] if err else None,
        "last_command": last[0][len("Last command: "):] if last else None,
        "stderr": p.stderr.strip() or None,
        "warnings": warn,
        "files_written": made,
        "stdout": out,
    }


def first_run_lines(out, n=12):
    """the thermo block of the first run: header + lines, up to n lines"""
    for i, l in enumerate(out):
        if l.startswith("Per MPI rank memory"):
            block = []
            for m in out[i + 1:]:
                if m.startswith("Loop time"):
                    break
                block.append(m)
            return block[:n]
    return []


def main():
    result = {"lmp_banner": None, "decks": {}}
    for name in ra.REPAIRS:
        printed = (ROOT / "inputs/as-printed" / name).read_text(encoding="utf-8")
        ap = run(printed, name)
        result["lmp_banner"] = next((l for l in ap["stdout"] if l.startswith("LAMMPS (")), None)
        peel = []
        for k in range(1, len(ra.REPAIRS[name])):
            r = run(ra.repaired_text(name, k), name)
            line, kind, arg, why = ra.REPAIRS[name][k - 1]
            peel.append({"after_repairs": k, "last_repair_line": line, "exit_status": r["exit_status"],
                         "error": r["error"], "last_command": r["last_command"]})
        loo = []
        reps = ra.REPAIRS[name]
        for k in range(len(reps)):
            text = "\n".join(ra.apply(ra.printed(name), reps[:k] + reps[k + 1:]))
            r = run(shorten(text)[0], name)
            line, kind, arg, why = reps[k]
            loo.append({"left_out_repair": k + 1, "line": line, "exit_status": r["exit_status"],
                        "error": r["error"], "last_command": r["last_command"]})
        repaired = (ROOT / "inputs" / name).read_text(encoding="utf-8")
        short, notes = shorten(repaired)
        rp = run(short, name)
        rp["shortening"] = f"copy of inputs/{name} with " + ", ".join(notes)
        rp["first_run_lines"] = first_run_lines(rp["stdout"])
        rp["loop_lines"] = [l for l in rp["stdout"] if l.startswith("Loop time")]
        for r in (ap, rp):
            r["stdout_tail"] = r["stdout"][-6:]
            del r["stdout"]
        result["decks"][name] = {"as_printed": ap, "peel": peel, "leave_one_out": loo, "repaired_short": rp}
        print(name, ap["exit_status"], ap["error"], "| repaired:", rp["exit_status"], rp["loop_lines"])
    (ROOT / "reference/as-printed-verdicts.json").write_text(json.dumps(result, indent=2, ensure_ascii=False) + "\n",
                                                             encoding="utf-8")
    write_md(result)


def write_md(result):
    """reference/as-printed-verdicts.md from the JSON result"""
    o = ["# What `lmp` says about the Annex decks", "",
         f"Oracle: `{result['lmp_banner']}` (`/usr/bin/lmp`). Generated by `python3 scripts/run_verdicts.py`, which runs",
         "each deck in a fresh temporary directory holding only the deck and the data file named below (a copy of a",
         "small test configuration of `reference/configs/`, so that the error shown is the first real one and not a",
         "missing file). Every command is `lmp -in <deck> -log none`. Machine-readable: `as-printed-verdicts.json`.",
         "All errors below are printed on stdout (none on stderr except the MPI_ABORT text of `ERROR on proc 0`).", ""]
    o += ["## As printed", "", "| deck | data file given | exit status | first error | Last command |", "|---|---|---|---|---|"]
    for name, v in result["decks"].items():
        a = v["as_printed"]
        o.append(f"| `inputs/as-printed/{name}` | `{a['data_file']}` | {a['exit_status']} | `{a['error']}` | `{a['last_command']}` |")
    o += ["", "## The error each damage causes on its own", "",
          "Each row is the deck with every repair of `inputs/README.md` applied except that one (shortened as in the",
          "last section so that it would finish if it ran). This is the message sablier must reproduce for each damage.", ""]
    for name, v in result["decks"].items():
        o += [f"### {name}", "", "| repair left out | as-printed line | exit | error | Last command |", "|---|---|---|---|---|"]
        for r in v["leave_one_out"]:
            lc = (r["last_command"] or "").replace("|", "\\|")
            o.append(f"| {r['left_out_repair']} | {r['line']} | {r['exit_status']} | `{r['error']}` | `{lc}` |")
        o.append("")
    o += ["## Successive errors (repairs applied in order)", "",
          "After the first K repairs (in the order of the tables in `inputs/README.md`), LAMMPS stops at:", ""]
    for name, v in result["decks"].items():
        o += [f"### {name}", "", "| K | error | Last command |", "|---|---|---|"]
        o.append(f"| 0 | `{v['as_printed']['error']}` | `{v['as_printed']['last_command']}` |")
        for r in v["peel"]:
            lc = (r["last_command"] or "").replace("|", "\\|")
            o.append(f"| {r['after_repairs']} | `{r['error']}` | `{lc}` |")
        o.append("")
    o += ["## Repaired decks", "",
          "Each repaired deck `inputs/annexN.in` runs. Shown: a shortened copy (only the loop length and, for Annex 2, the",
          "wall radius changed, so that the tiny test packing is enclosed), first lines of its first run, exit status.", ""]
    for name, v in result["decks"].items():
        r = v["repaired_short"]
        o += [f"### {name}", "", f"* data file: `{r['data_file']}`", f"* shortened: {r['shortening']}",
              f"* exit status: **{r['exit_status']}**, error: {r['error']}, warnings: {r['warnings'] or 'none'}",
              f"* files written: {', '.join('`%s`' % f for f in r['files_written'])}",
              f"* {'; '.join(r['loop_lines'])}", "", "```"] + r["first_run_lines"] + ["```", ""]
    o += ["## Notes for sablier (where `lmp` says something other than one might expect)", "",
          "* **Annex 3's first error is the split `pair_coeff 1 1` (as-printed line 78)**, not the `f` / `ix` split of",
          "  line 84: `Illegal pair_coeff command, not enough parameters provided for tangential model`. `Unknown command: f`",
          "  only appears once both pair_coeff lines are re-joined.",
          "* A `$` at the end of a line (Annex 2's `$` / `{gammat_gg}` split) gives `ERROR on proc 0: Substitution for",
          "  illegal variable  (src/input.cpp:617)` with an **empty** name (two spaces before the parenthesis); it is an",
          "  `error->one`, so the MPI_ABORT text goes to stderr.",
          "* Annex 3's lost `#` before `${xw} ${yw} ${zw} ...`: the trailing words are `$`-substituted at parse time, and",
          "  `${zw}` evaluates `cwiggle` between runs, so LAMMPS stops with `Variable zw: Cannot use cwiggle in variable",
          "  formula between runs (src/variable.cpp:3712)` before fix move could complain about extra arguments",
          "  (`Illegal fix move command (src/fix_move.cpp:171)` is only what literal extra words give).",
          "* `units` with its `box` wrapped away gives `Illegal fix move command (src/fix_move.cpp:166)` (missing value),",
          "  line 166, not 171.",
          "* Annex 2 without `delT`: `Invalid variable reference v_delT in variable formula (src/variable.cpp:1859)` at",
          "  `variable tWig equal ${nw}*${nstep}*${Per}` (the lazy `nstep` is first evaluated by that `${nstep}`); had",
          "  the deck got that far, `variable runtime equal step*${delT}` would fail with `Substitution for illegal",
          "  variable delT`.",
          "* A split `dump` whose first line ends after `${tCyc}` gives `Illegal dump command (src/output.cpp:532)`;",
          "  one ending after `id` is legal and the next line `type x y z radius` is the `Unknown command`.",
          "* `fix print ... append` with the file name wrapped away: `Illegal fix print command (src/fix_print.cpp:61)`.", ""]
    (ROOT / "reference/as-printed-verdicts.md").write_text("\n".join(o), encoding="utf-8")


if __name__ == "__main__":
    if sys.argv[1:] == ["--md-only"]:
        write_md(json.loads((ROOT / "reference/as-printed-verdicts.json").read_text(encoding="utf-8")))
    else:
        main()

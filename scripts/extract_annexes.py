#!/usr/bin/env python3
"""Transcribe the three Annex decks of the thesis verbatim, as printed.

Each annex is printed as several fenced code blocks (page breaks of the PDF); the deck is the
contents of its blocks joined in order, byte for byte, OCR damage included. Nothing is repaired here.

usage: scripts/extract_annexes.py THESIS.txt OUTDIR
"""
import sys
from pathlib import Path

HEADINGS = [("annex1.in", "### Annexe 1"), ("annex2.in", "## Annexe 2"), ("annex3.in", "### Annexe 3")]
END = "# Bibliographie"


def main() -> None:
    src, outdir = Path(sys.argv[1]), Path(sys.argv[2])
    lines = src.read_text(encoding="utf-8").split("\n")
    starts = [next(i for i, l in enumerate(lines) if l.strip() == h) for _, h in HEADINGS]
    end = next(i for i, l in enumerate(lines) if l.strip() == END)
    bounds = starts[1:] + [end]
    outdir.mkdir(parents=True, exist_ok=True)
    for (name, _), a, b in zip(HEADINGS, starts, bounds):
        body, inside = [], False
        for l in lines[a:b]:
            if l.startswith("```"):
                inside = not inside
                continue
            if inside:
                body.append(l)
        (outdir / name).write_text("\n".join(body) + "\n", encoding="utf-8")
        print(f"{name}: {len(body)} lines from thesis lines {a + 1}-{b}")


if __name__ == "__main__":
    main()

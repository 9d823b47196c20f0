"""``quasistatic mu-crit PART [--mu M]... [--json]``: the mu_crit table (Table 4.3 layout).

Python: ``quasistatic.mu_crit_table(quasistatic.load_part(PART), mus=[M, ...])``.
"""

from __future__ import annotations

import argparse

from ..mu_crit import MuCritTable, mu_crit_table
from ..part import load_part
from .framework import add_part_argument, csv_text

NAME = "mu-crit"
HELP = "critical friction coefficients (mu_crit) of every edge on the left and right palm"

_PALM_TITLE = {
    "left": "left palm (next tilt clockwise; critical vertex = the edge's second vertex)",
    "right": "right palm (next tilt counterclockwise; critical vertex = the edge's first vertex)",
}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_part_argument(parser)
    parser.add_argument("--mu", action="append", default=[], metavar="M",
                        help="a friction coefficient to classify (slide/roll); repeatable")


def run(args: argparse.Namespace) -> MuCritTable:
    return mu_crit_table(load_part(args.part), mus=tuple(args.mu))


def format_csv(result: MuCritTable) -> str:
    """One row per edge and palm: the edge, its vertices, stability, mu_crit, one column per mu."""
    header = ["edge", "first_vertex", "second_vertex", "stable", "palm", "mu_crit"]
    header += [f"mu={m}" for m in result.mus]
    rows = []
    for e in result.edges:
        for palm in ("left", "right"):
            mc = e.mu_crit_left if palm == "left" else e.mu_crit_right
            rows.append([e.edge, e.vertices[0], e.vertices[1], e.stable, palm, mc]
                        + [e.behavior[m][palm] if e.stable else None for m in result.mus])
    return csv_text(header, rows)


def _side(i: int) -> str:
    letters = "abcdefghijklmnopqrstuvwxyz"
    return letters[i] if i < len(letters) else f"e{i}"


def format_text(result: MuCritTable) -> str:
    lines = []
    for palm in ("right", "left"):
        lines.append(f"Sliding vs. rolling for {result.part!r} on the {_PALM_TITLE[palm]}")
        head = ["Side", "edge", "vertices", "mu_crit"] + [f"mu = {m}" for m in result.mus]
        rows = []
        for e in result.edges:
            mc = e.mu_crit_right if palm == "right" else e.mu_crit_left
            cells = [_side(e.edge), str(e.edge), f"[{e.vertices[0]}, {e.vertices[1]}]",
                     "unstable" if mc is None else f"{mc:.3g}"]
            cells += ["-" if not e.stable else e.behavior[m][palm] for m in result.mus]
            rows.append(cells)
        widths = [max(len(r[k]) for r in [head, *rows]) for k in range(len(head))]
        lines.append("  ".join(h.ljust(wd) for h, wd in zip(head, widths, strict=True)).rstrip())
        for r in rows:
            lines.append("  ".join(c.ljust(wd) for c, wd in zip(r, widths, strict=True)).rstrip())
        lines.append("")
    return "\n".join(lines).rstrip() + "\n"

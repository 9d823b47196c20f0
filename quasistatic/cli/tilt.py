"""``quasistatic tilt PART --edge I --palm left|right --opening PHI [--no-sliding-transfer]``.

The part rests stably on edge I on that palm, the palm horizontal; the cone tilts at fixed opening
PHI (clockwise from the left palm, counterclockwise from the right) until the other palm is
horizontal. Python: ``quasistatic.tilt_outcome(quasistatic.load_part(PART), I, PALM, PHI,
sliding_transfer=True)``.
"""

from __future__ import annotations

import argparse

from ..palms.tilt import TiltOutcome, tilt_outcome
from ..part import load_part
from .framework import add_part_argument, warn_angle

NAME = "tilt"
HELP = "outcome of a pure tilt of the two-palm cone from a stable edge (frictionless energy model)"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_part_argument(parser)
    parser.add_argument("--edge", type=int, required=True, metavar="I",
                        help="the stable edge the part rests on")
    parser.add_argument("--palm", choices=("left", "right"), required=True,
                        help="the palm it rests on (horizontal at the start)")
    parser.add_argument("--opening", type=float, required=True, metavar="PHI",
                        help="cone opening in (0, pi] radians, fixed during the tilt")
    parser.add_argument("--no-sliding-transfer", action="store_true",
                        help="the device cannot slide the part across the hinge")


def run(args: argparse.Namespace) -> TiltOutcome:
    warn_angle("--opening", args.opening)
    return tilt_outcome(load_part(args.part), args.edge, args.palm, args.opening,
                        sliding_transfer=not args.no_sliding_transfer)


def format_text(result: TiltOutcome) -> str:
    head = (f"edge {result.from_edge} on the {result.from_palm} palm, opening "
            f"{result.opening:.6g} rad, {result.tilt} tilt")
    if result.to_edge is None:
        return (f"{head} -> balanced on vertex {result.balanced_vertex} at a critical opening: "
                "the outcome is not determined\n")
    tail = {
        "transfer": "",
        "sliding-transfer": " (sliding transfer across the hinge)",
        "blocked": " (stays on the start palm: the hinge blocks the sliding transfer)",
    }[result.kind]
    return f"{head} -> edge {result.to_edge} on the {result.to_palm} palm{tail}\n"

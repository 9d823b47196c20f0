"""``quasistatic motions PART --edge I --tilt BETA --mu M [--json]``: feasible quasistatic motions.

Python: ``quasistatic.feasible_motions(quasistatic.load_part(PART), I, BETA, M)``.
"""

from __future__ import annotations

import argparse

from ..errors import InputError
from ..motions import MotionsResult, feasible_motions
from ..part import load_part
from .framework import add_part_argument, part_parameters, warn_angle

NAME = "motions"
HELP = "feasible motions (stick/slide/roll/other) of a part resting on one edge on a tilted palm"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_part_argument(parser)
    parser.add_argument("--edge", required=True, metavar="I", help="the resting edge's index")
    parser.add_argument("--tilt", required=True, metavar="BETA",
                        help="palm tilt in radians, counterclockwise positive")
    parser.add_argument("--mu", required=True, metavar="M", help="friction coefficient >= 0")


def _number(text: str, field: str, expected: str) -> float:
    try:
        return float(text)
    except ValueError as err:
        raise InputError(field, text, expected) from err


def run(args: argparse.Namespace) -> MotionsResult:
    part = load_part(args.part)
    try:
        edge = int(args.edge)
    except ValueError as err:
        expected = f"an integer edge index in [0, {len(part.edges) - 1}]"
        raise InputError("edge", args.edge, expected) from err
    tilt = _number(args.tilt, "tilt", "a finite angle in radians")
    warn_angle("--tilt", args.tilt)
    mu = _number(args.mu, "mu", "a friction coefficient >= 0")
    return feasible_motions(part, edge, tilt, mu)


def parameters(args: argparse.Namespace, result: MotionsResult) -> dict:
    """The resolved inputs: the part (CG, rho), the edge, the tilt and mu as numbers."""
    return {"part": part_parameters(load_part(args.part), args.part), "edge": result.edge,
            "tilt": result.tilt, "mu": result.mu}


def format_text(result: MotionsResult) -> str:
    lines = [f"{result.part!r} on edge {result.edge}, palm tilt {result.tilt:g} rad, "
             f"mu = {result.mu:g}: {len(result.feasible)} feasible of {result.classes_tested} "
             "classes tested (modes: first vertex, second vertex)"]
    if not result.feasible:
        lines.append("  (no feasible motion)")
    for m in result.feasible:
        center = "-" if m.center is None else f"({m.center[0]:.4g}, {m.center[1]:.4g})"
        lines.append(f"  {m.motion:<6} modes {m.modes}  center {center}  sense {m.sense or '-'}")
    return "\n".join(lines) + "\n"

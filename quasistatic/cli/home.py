"""``quasistatic home PART``: a validated sensorless homing sequence (thesis Ch. 5, Thm. 16).

Python equivalent: ``quasistatic.palms.home(load_part(PART), goal, mu=..., sliding_transfer=...,
min_opening=...)``; ``--plot FILE`` draws the state sets after each motion as a strip
(:func:`quasistatic.palms.plot.plot_homing`). A sequence that is not found is ``found: false``
with a reason (exit status 0).
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from typing import Any

from ..files import check_figure_path
from ..palms.homing import MAX_SETS, HomingSequence, home
from ..part import load_part
from .framework import resolved_parameters, warn_angle
from .plan import _min_opening

NAME = "home"
HELP = "sensorless homing sequence: palm motions that bring the part from any state to one"


MU_HELP = ("friction bound: outcomes include the rolls of frictionally unstable edges "
           "(Def. 4.1); the sequence holds for every mu' <= MU")


def add_arguments(parser: argparse.ArgumentParser, *, mu_required: bool = False,
                  mu_help: str = MU_HELP) -> None:
    parser.add_argument("part", metavar="PART", help="built-in part name or JSON file")
    parser.add_argument("--goal", default=None, metavar="J:left|J:right|J:any",
                        help="final state (default: any single state, or orbit of a symmetric "
                             "part)")
    parser.add_argument("--mu", type=float, default=None, metavar="MU", required=mu_required,
                        help=mu_help)
    parser.add_argument("--no-sliding-transfer", dest="sliding_transfer", action="store_false",
                        help="the device cannot slide the part over the hinge")
    parser.add_argument("--min-opening", type=float, default=None, metavar="PHI",
                        help="smallest cone opening the device reaches, in (0, pi] rad "
                             "(default: no limit)")
    parser.add_argument("--max-sets", type=int, default=MAX_SETS, metavar="N",
                        help="most state sets the search may create before it gives up "
                             f"(default {MAX_SETS}; the reachable sets can grow exponentially)")
    parser.add_argument("--plot", default=None, metavar="FILE",
                        help="draw the state sets after each motion into FILE (needs "
                             "matplotlib; nothing is written when no sequence is found)")


def run(args: argparse.Namespace) -> HomingSequence:
    return run_homing(args, home)


def run_homing(args: argparse.Namespace, search: Callable[..., Any],
               sequence: Callable[[Any], HomingSequence] = lambda h: h) -> Any:
    """The homing commands' run: check the extras, load the part, ``search(part, goal, mu=...,
    sliding_transfer=..., min_opening=...)``, draw ``sequence(result)`` with ``--plot``."""
    if args.plot is not None:  # checked before the work: '' or a bad format fails at once
        check_figure_path(args.plot)
    warn_angle("--min-opening", args.min_opening)
    part = load_part(args.part)
    h = search(part, args.goal, mu=args.mu, sliding_transfer=args.sliding_transfer,
               min_opening=_min_opening(args.min_opening), max_sets=args.max_sets)
    if args.plot and h.found:
        from ..palms.plot import plot_homing

        plot_homing(part, sequence(h), args.plot)
    return h


def parameters(args: argparse.Namespace, result: object) -> dict:
    """The command line's options, ``--min-opening`` resolved (no limit: 0)."""
    return {**resolved_parameters(args), "min_opening": _min_opening(args.min_opening)}


def format_text(h: HomingSequence) -> str:
    goal = "any state" if h.goal is None else f"{h.goal[0]}:{h.goal[1] or 'any'}"
    head = (f"homing to {goal} from {len(h.starts)} start states "
            f"(rotation group of order {h.symmetry}, {h.motion_set_size} motions, "
            f"{h.expanded} state sets expanded)")
    if not h.found:
        return f"{head}: not found\nreason: {h.reason}"
    lines = [f"{head}: found, {len(h.motions)} tilt(s)",
             "final: " + ", ".join(str(n) for n in h.final)]
    for k, (mo, ss) in enumerate(zip(h.motions, h.state_sets, strict=True), 1):
        lines.append(f"  {k:>2}. tilt {mo.tilt:<3} at opening {mo.opening:.4f} -> "
                     + "{" + ", ".join(str(n) for n in ss) + "}")
    lines.append("steps (opening phi, tilt beta in rad), from the flat pose:")
    for k, s in enumerate(h.steps, 1):
        lines.append(f"  {k:>2}. {s.motion:<8} ({s.start[0]:.4f}, {s.start[1]:+.4f}) -> "
                     f"({s.end[0]:.4f}, {s.end[1]:+.4f})")
    if h.reason:
        lines.append(f"note: {h.reason}")
    return "\n".join(lines)

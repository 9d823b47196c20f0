"""``quasistatic plan PART --start I:palm --goal J:palm|J:any``: a validated reorientation plan.

Python equivalent: ``quasistatic.palms.plan(load_part(PART), "I:left", "J:any",
sliding_transfer=..., min_opening=...)``; ``--plot FILE`` draws the plan as a strip of snapshots
(:func:`quasistatic.palms.plot.plot_plan`). A plan that is not found is ``found: false`` with a
reason (exit status 0).
"""

from __future__ import annotations

import argparse

from ..files import check_figure_path
from ..palms.graph import check_opening
from ..palms.plan import Plan, plan
from ..part import load_part
from .framework import add_part_argument, resolved_parameters, warn_angle

NAME = "plan"
HELP = "reorientation plan (palm tilts and squeezes) from one resting state to another"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_part_argument(parser)
    parser.add_argument("--start", required=True, metavar="I:left|I:right",
                        help="start state: stable edge I resting on that palm")
    parser.add_argument("--goal", required=True, metavar="J:left|J:right|J:any",
                        help="goal state (any: either palm)")
    parser.add_argument("--no-sliding-transfer", dest="sliding_transfer", action="store_false",
                        help="the device cannot slide the part across the hinge")
    parser.add_argument("--min-opening", type=float, default=None, metavar="PHI",
                        help="smallest cone opening the device reaches, in (0, pi] rad "
                             "(default: no limit)")
    parser.add_argument("--method", choices=("exact", "lemma9", "model"), default="exact",
                        help="tilt outcomes: the energy model's, ends at the critical openings "
                             "(exact, default); the thesis's Lemma 9 (lemma9); the model's by "
                             "probing (model, slow reference)")
    parser.add_argument("--plot", default=None, metavar="FILE",
                        help="draw the plan as a strip of snapshots into FILE (needs the "
                             "[plot] extra; "
                             "nothing is written when no plan is found)")


def _min_opening(value: float | None) -> float:
    """``--min-opening PHI`` must be an opening in (0, pi]; omitted means no limit (0)."""
    return 0.0 if value is None else check_opening(value, "--min-opening", allow_zero=False)


def run(args: argparse.Namespace) -> Plan:
    if args.plot is not None:  # checked before the work: '' or a directory fails at once
        check_figure_path(args.plot)
    warn_angle("--min-opening", args.min_opening)
    part = load_part(args.part)
    p = plan(part, args.start, args.goal, sliding_transfer=args.sliding_transfer,
             min_opening=_min_opening(args.min_opening), method=args.method)
    if args.plot is not None and p.found:
        from ..palms.plot import plot_plan

        plot_plan(part, p, args.plot)
    return p


def parameters(args: argparse.Namespace, result: object) -> dict:
    """The command line's options, ``--min-opening`` resolved (no limit: 0)."""
    return {**resolved_parameters(args), "min_opening": _min_opening(args.min_opening)}


def format_text(p: Plan) -> str:
    goal = "" if p.goal is None else f"{p.goal[0]}:{p.goal[1] or 'any'}"
    head = f"plan from {p.start} to {goal}"
    if not p.found:
        return f"{head}: not found\nreason: {p.reason}"
    lines = [f"{head}: found, {len(p.path) - 1} transition(s), {len(p.steps)} palm motion(s)",
             "path: " + " -> ".join(str(n) for n in p.path),
             "steps (opening phi, tilt beta in rad; margin: rad from the interval's ends):"]
    for k, s in enumerate(p.steps, 1):
        margin = "" if s.margin is None else f"  margin {s.margin:.4f}"
        lines.append(f"  {k:>2}. {s.motion:<8} ({s.start[0]:.4f}, {s.start[1]:+.4f}) -> "
                     f"({s.end[0]:.4f}, {s.end[1]:+.4f}){margin}")
    return "\n".join(lines)

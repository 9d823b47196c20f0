"""``fscells plan PART --start I:palm --goal J:palm|J:any --mu MU [--json]``: a jam-aware plan.

Python: ``fscells.jam_aware_plan(load_part(PART), "I:left", "J:any", MU)``
(:mod:`fscells.device.annotate`): :func:`quasistatic.palms.plan.plan` with a squeeze predicate
that rejects closing squeezes that may jam at MU; the JSON is that of ``quasistatic plan`` with a
``"jamming"`` object per step.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence

from quasistatic.cli import plan as qs_plan
from quasistatic.cli.framework import warn_angle
from quasistatic.files import check_figure_path
from quasistatic.palms.plan import PlanStep
from quasistatic.part import load_part

from ..device.annotate import JamAwarePlan, SqueezeWalk, jam_aware_plan

NAME = "plan"
HELP = "reorientation plan of the two-palm device whose closing squeezes cannot jam at MU"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    qs_plan.add_arguments(parser)  # PART, --start, --goal, device limits, --method, --plot
    parser.add_argument("--mu", type=float, required=True, metavar="MU",
                        help="friction coefficient of the palms (>= 0)")


def run(args: argparse.Namespace) -> JamAwarePlan:
    if args.plot is not None:  # checked before the work
        check_figure_path(args.plot)
    warn_angle("--min-opening", args.min_opening)
    part = load_part(args.part)
    p = jam_aware_plan(part, args.start, args.goal, args.mu,
                       sliding_transfer=args.sliding_transfer,
                       min_opening=qs_plan._min_opening(args.min_opening), method=args.method)
    if args.plot and p.found:
        from quasistatic.palms.plot import plot_plan

        plot_plan(part, p.plan, args.plot)
    return p


parameters = qs_plan.parameters


def jamming_table(steps: Sequence[PlanStep], jamming: Sequence[SqueezeWalk], mu: float) -> str:
    """The squeeze rows of a plan's or homing sequence's annotation (step number, closing or
    opening, first-order stable, jamming possible, mu_jam, configurations)."""
    lines = [f"squeezes at mu = {mu:g} (closing, first-order stable, jamming possible, mu_jam, "
             "configurations):"]
    yes = {True: "yes", False: "no", None: "-"}
    for k, (s, w) in enumerate(zip(steps, jamming, strict=True), 1):
        if s.motion != "squeeze":
            continue
        mj = "-" if w.mu_jam is None else f"{w.mu_jam:.4g}"
        lines.append(f"  {k:>2}. {'closing' if w.closing else 'opening'}  "
                     f"{yes[w.first_order_stable]:<3}  {yes[w.jamming_possible]:<3}  {mj}  "
                     f"{w.configurations}")
    return "\n".join(lines)


def format_text(p: JamAwarePlan) -> str:
    return qs_plan.format_text(p.plan) + "\n" + jamming_table(p.plan.steps, p.jamming, p.mu)

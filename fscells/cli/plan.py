"""``fscells plan PART --start I:palm --goal J:palm|J:any --mu MU [--json]``: a jam-aware plan.

Python: ``fscells.jam_aware_plan(load_part(PART), "I:left", "J:any", MU)``
(:mod:`fscells.device.annotate`): :func:`quasistatic.palms.plan.plan` with a squeeze predicate
that rejects closing squeezes that may jam at MU; the JSON is that of ``quasistatic plan`` with a
``"jamming"`` object per step.
"""

from __future__ import annotations

import argparse

from quasistatic.cli.framework import add_part_argument
from quasistatic.cli.plan import _min_opening
from quasistatic.cli.plan import format_text as plan_text
from quasistatic.part import load_part

from ..device.annotate import JamAwarePlan, jam_aware_plan

NAME = "plan"
HELP = "reorientation plan of the two-palm device whose closing squeezes cannot jam at MU"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_part_argument(parser)
    parser.add_argument("--start", required=True, metavar="I:left|I:right",
                        help="start state: stable edge I resting on that palm")
    parser.add_argument("--goal", required=True, metavar="J:left|J:right|J:any",
                        help="goal state (any: either palm)")
    parser.add_argument("--mu", type=float, required=True, metavar="MU",
                        help="friction coefficient of the palms (>= 0)")
    parser.add_argument("--no-sliding-transfer", dest="sliding_transfer", action="store_false",
                        help="the device cannot slide the part over the hinge")
    parser.add_argument("--min-opening", type=float, default=None, metavar="PHI",
                        help="smallest cone opening the device reaches, in (0, pi] rad")
    parser.add_argument("--method", choices=("lemma9", "model"), default="lemma9",
                        help="tilt outcomes of the graph searched (plans are validated in the "
                             "model either way)")


def run(args: argparse.Namespace) -> JamAwarePlan:
    return jam_aware_plan(load_part(args.part), args.start, args.goal, args.mu,
                          sliding_transfer=args.sliding_transfer,
                          min_opening=_min_opening(args.min_opening), method=args.method)


def format_text(p: JamAwarePlan) -> str:
    lines = [plan_text(p.plan), f"squeezes at mu = {p.mu:g} (closing, first-order stable, "
             "jamming possible, mu_jam, configurations):"]
    for k, (s, w) in enumerate(zip(p.plan.steps, p.jamming, strict=True), 1):
        if s.motion != "squeeze":
            continue
        mj = "-" if w.mu_jam is None else f"{w.mu_jam:.4g}"
        yes = {True: "yes", False: "no", None: "-"}
        lines.append(f"  {k:>2}. {'closing' if w.closing else 'opening'}  "
                     f"{yes[w.first_order_stable]:<3}  {yes[w.jamming_possible]:<3}  {mj}  "
                     f"{w.configurations}")
    return "\n".join(lines)

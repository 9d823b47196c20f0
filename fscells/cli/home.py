"""``fscells home PART [--goal J:palm|J:any] --mu MU [--json]``: a jam-aware homing sequence.

Python: ``fscells.jam_aware_home(load_part(PART), goal, mu=MU)`` (:mod:`fscells.device.homing`):
:func:`quasistatic.palms.homing.home` with friction MU and a squeeze predicate that rejects
closing squeezes that may jam at MU; the JSON is that of ``quasistatic home`` with a
``"jamming"`` object per step. No sequence is ``found: false`` with a reason (exit status 0).
"""

from __future__ import annotations

import argparse

from quasistatic.cli import home as qs_home
from quasistatic.cli.framework import warn_angle
from quasistatic.cli.plan import _min_opening
from quasistatic.extras import require
from quasistatic.part import load_part

from ..device.homing import JamAwareHoming, jam_aware_home
from .plan import jamming_table

NAME = "home"
HELP = "sensorless homing sequence of the two-palm device whose closing squeezes cannot jam at MU"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    qs_home.add_arguments(parser)  # PART, --goal, --mu, device limits, --plot
    for action in parser._actions:  # the friction coefficient is required here
        if action.dest == "mu":
            action.required = True
            action.help = ("friction coefficient of the palms (>= 0): the squeezes may not jam "
                           "at MU, and the outcomes include friction rolls up to MU")


def run(args: argparse.Namespace) -> JamAwareHoming:
    if args.plot:
        require("matplotlib", "plot", "--plot")
    warn_angle("--min-opening", args.min_opening)
    part = load_part(args.part)
    h = jam_aware_home(part, args.goal, mu=args.mu, sliding_transfer=args.sliding_transfer,
                       min_opening=_min_opening(args.min_opening))
    if args.plot and h.found:
        from quasistatic.palms.plot import plot_homing

        plot_homing(part, h.homing, args.plot)
    return h


parameters = qs_home.parameters


def format_text(h: JamAwareHoming) -> str:
    text = qs_home.format_text(h.homing)
    if not h.found:
        return text
    return text + "\n" + jamming_table(h.homing.steps, h.jamming, h.mu)

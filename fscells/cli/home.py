"""``fscells home PART [--goal J:palm|J:any] --mu MU [--json]``: a jam-aware homing sequence.

Python: ``fscells.jam_aware_home(load_part(PART), goal, mu=MU)`` (:mod:`fscells.device.homing`):
:func:`quasistatic.palms.homing.home` with friction MU and a squeeze predicate that rejects
closing squeezes that may jam at MU; the JSON is that of ``quasistatic home`` with a
``"jamming"`` object per step. No sequence is ``found: false`` with a reason (exit status 0).
"""

from __future__ import annotations

import argparse

from quasistatic.cli import home as qs_home

from ..device.homing import JamAwareHoming, jam_aware_home
from .plan import jamming_table

NAME = "home"
HELP = "sensorless homing sequence of the two-palm device whose closing squeezes cannot jam at MU"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    # PART, --goal, device limits, --plot; the friction coefficient is required here
    qs_home.add_arguments(parser, mu_required=True, mu_help=(
        "friction coefficient of the palms (>= 0): the squeezes may not jam at MU, and the "
        "outcomes include friction rolls up to MU"))


def run(args: argparse.Namespace) -> JamAwareHoming:
    return qs_home.run_homing(args, jam_aware_home, lambda h: h.homing)


parameters = qs_home.parameters


def format_text(h: JamAwareHoming) -> str:
    text = qs_home.format_text(h.homing)
    if not h.found:
        return text
    return text + "\n" + jamming_table(h.homing.steps, h.jamming, h.mu)

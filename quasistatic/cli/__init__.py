"""The ``quasistatic`` console script (also ``python -m quasistatic``).

Each sub-command lives in its own module of this package and is a thin layer over a public
function of :mod:`quasistatic`; see :mod:`quasistatic.cli.framework` for the protocol.
"""

from __future__ import annotations

from collections.abc import Sequence

from .framework import run_cli

__all__ = ["main", "COMMAND_MODULES"]

#: Sub-command modules in help order (a module not present yet is skipped).
COMMAND_MODULES = ("parts", "mu_crit", "motions", "tilt", "graph", "plan", "home", "simulate",
                   "robustness")


def main(argv: Sequence[str] | None = None) -> int:
    return run_cli(
        "quasistatic",
        "Quasistatic analysis of planar parts on palms (mu_crit, motions, tilts, plans).",
        __name__,
        COMMAND_MODULES,
        argv,
    )

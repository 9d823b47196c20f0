"""The ``fscells`` console script (also ``python -m fscells``).

Each sub-command lives in its own module of this package, following the protocol of
:mod:`quasistatic.cli.framework`.
"""

from __future__ import annotations

from collections.abc import Sequence

from quasistatic.cli.framework import run_cli

__all__ = ["main", "COMMAND_MODULES"]

#: Sub-command modules in help order (a module not present yet is skipped).
COMMAND_MODULES = ("example", "check", "forceflow", "parts", "squeeze", "plan", "home", "graph")


def main(argv: Sequence[str] | None = None) -> int:
    return run_cli(
        "fscells",
        "First-order stability cells, jamming and force-flow diagrams of whole-arm contact.",
        __name__,
        COMMAND_MODULES,
        argv,
    )

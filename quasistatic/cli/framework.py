"""Shared command-line machinery for the ``quasistatic`` and ``fscells`` console scripts.

A command is a module with

* ``NAME`` (the sub-command), ``HELP`` (one line);
* ``add_arguments(parser)`` -- its own options (``--json`` is added for every command);
* ``run(args)`` -- calls the public Python function and returns its result dataclass;
* ``format_text(result) -> str`` -- the human-readable report.

With ``--json`` the CLI prints ``json.dumps(result.to_dict())``. Any
:class:`~quasistatic.errors.QuasistaticError` or :class:`ValueError` becomes one line on stderr
and exit status 2; argparse's own usage errors are one line with status 2 too. Files are written
with :func:`quasistatic.files.atomic_write`, so nothing is ever written half-way.
"""

from __future__ import annotations

import argparse
import importlib
import json
import math
import sys
from collections.abc import Sequence
from typing import Any, NoReturn

from ..errors import QuasistaticError, SolverError

__all__ = ["OneLineParser", "run_cli", "to_jsonable", "CliUsageError"]


class CliUsageError(QuasistaticError, ValueError):
    """A malformed command line (raised by :class:`OneLineParser`)."""


class OneLineParser(argparse.ArgumentParser):
    """An ``ArgumentParser`` whose errors are a single line (no usage block) with status 2."""

    def error(self, message: str) -> NoReturn:
        raise CliUsageError(f"{self.prog}: {message}")


def to_jsonable(obj: Any) -> Any:
    """Convert numpy scalars/arrays and non-finite floats to JSON-safe values (inf -> null)."""
    import numpy as np

    if isinstance(obj, dict):
        return {str(k): to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [to_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return to_jsonable(obj.tolist())
    if isinstance(obj, np.bool_):
        return bool(obj)
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        f = float(obj)
        return f if math.isfinite(f) else None
    return obj


def _load_commands(package: str, modules: Sequence[str]) -> list[Any]:
    found = []
    for mod in modules:
        full = f"{package}.{mod}"
        try:
            found.append(importlib.import_module(full))
        except ModuleNotFoundError as err:  # a command not written yet is simply absent
            if err.name != full:
                raise
    return found


def run_cli(
    prog: str,
    description: str,
    package: str,
    modules: Sequence[str],
    argv: Sequence[str] | None = None,
) -> int:
    """Build the parser from the command modules and run one command; return the exit status."""
    parser = OneLineParser(prog=prog, description=description)
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=OneLineParser)
    commands = {}
    for module in _load_commands(package, modules):
        p = sub.add_parser(module.NAME, help=module.HELP, description=module.HELP)
        module.add_arguments(p)
        p.add_argument("--json", action="store_true", help="print the result as JSON")
        commands[module.NAME] = module
    try:
        args = parser.parse_args(argv)
        if args.command is None:
            raise CliUsageError(f"{prog}: a command is required (one of {', '.join(commands)})")
        module = commands[args.command]
        result = module.run(args)
        if args.json:
            doc = result.to_dict() if hasattr(result, "to_dict") else result
            text = json.dumps(to_jsonable(doc), indent=None)
        else:
            text = module.format_text(result)
    except SolverError as err:
        print(f"{prog}: solver failure: {err}", file=sys.stderr)
        return 1
    except (QuasistaticError, ValueError) as err:
        msg = " ".join(str(err).split())
        print(msg if msg.startswith(prog) else f"{prog}: error: {msg}", file=sys.stderr)
        return 2
    sys.stdout.write(text + ("" if text.endswith("\n") else "\n"))
    return 0

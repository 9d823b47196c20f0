"""Shared command-line machinery for the ``quasistatic`` and ``fscells`` console scripts.

A command is a module with

* ``NAME`` (the sub-command), ``HELP`` (one line);
* ``add_arguments(parser)`` -- its own options (``--json`` is added for every command);
* ``run(args)`` -- calls the public Python function and returns its result dataclass;
* ``format_text(result) -> str`` -- the human-readable report;
* optionally ``format_csv(result) -> str`` -- a table; the command then gets ``--csv``;
* optionally ``parameters(args, result) -> dict`` -- the resolved parameters of the run.

With ``--json`` the CLI prints ``json.dumps(result.to_dict())``; a JSON object always carries the
run's resolved parameters under ``"parameters"``: the result's own if ``to_dict()`` has them, else
the module's ``parameters(args, result)``, else every option of the command line with its default
filled in, a ``part`` argument replaced by the part's name, source, CG and radius of gyration
(:func:`part_parameters`). Both CLIs answer ``--version``. Any
:class:`~quasistatic.errors.QuasistaticError` or :class:`ValueError` becomes one line on stderr
and exit status 2; argparse's own usage errors are one line with status 2 too. Files are written
with :func:`quasistatic.files.atomic_write`, so nothing is ever written half-way.

A call that names its command (``quasistatic graph PART``) imports that command's module only;
``--help``, ``--version``, no command or an unknown one import every command module, so the help
and the usage errors list them all.
"""

from __future__ import annotations

import argparse
import contextvars
import importlib
import json
import math
import re
import sys
from collections.abc import Sequence
from typing import Any, NoReturn

from ..errors import QuasistaticError, SolverError

__all__ = [
    "OneLineParser",
    "run_cli",
    "to_jsonable",
    "CliUsageError",
    "part_parameters",
    "add_part_argument",
    "PART_HELP",
    "resolved_parameters",
    "warn_angle",
    "csv_text",
]


class CliUsageError(QuasistaticError, ValueError):
    """A malformed command line (raised by :class:`OneLineParser`)."""


#: Option values that are numbers although they start with "-": argparse's own pattern takes
#: only ``-1`` and ``-1.5``, so ``--mu -inf`` or ``--tilt -1e-3`` read as an unknown option.
_NEGATIVE_NUMBER = re.compile(
    r"^-(?:(?:\d[\d_]*(?:\.\d*)?|\.\d+)(?:[eE][-+]?\d+)?|inf|infinity|nan)$", re.IGNORECASE
)


class OneLineParser(argparse.ArgumentParser):
    """An ``ArgumentParser`` whose errors are a single line (no usage block) with status 2.

    A value such as ``-inf`` or ``-1e-3`` after an option is read as that option's number.
    """

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = _NEGATIVE_NUMBER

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


#: The one help text of a PART argument (every command that takes a part uses it).
PART_HELP = "a built-in part name ('quasistatic parts' lists them) or a part file (JSON)"


def add_part_argument(parser: argparse.ArgumentParser) -> None:
    """The positional PART argument, with :data:`PART_HELP` (read it with ``load_part``)."""
    parser.add_argument("part", metavar="PART", help=PART_HELP)


#: Options of the command line that are not parameters of the run (how it is printed or saved).
OUTPUT_OPTIONS = ("command", "json", "csv", "plot", "export")


def part_parameters(part: Any, source: str | None = None) -> dict[str, Any]:
    """The resolved part of a run: name, where it came from, its CG and radius of gyration."""
    return {"name": part.name, "source": source if source is not None else part.name,
            "cg": [float(c) for c in part.cg],
            "radius_of_gyration": float(part.radius_of_gyration)}


def resolved_parameters(args: argparse.Namespace) -> dict[str, Any]:
    """Every option of ``args`` (defaults filled in by argparse) except the output options.

    A ``part`` argument (a built-in name or a part file) becomes :func:`part_parameters`.
    """
    params = {k: v for k, v in vars(args).items()
              if k not in OUTPUT_OPTIONS and not k.startswith("_")}
    if isinstance(params.get("part"), str):
        from ..part import load_part

        params["part"] = part_parameters(load_part(params["part"]), params["part"])
    return params


#: Angles beyond this magnitude (rad) draw a warning: probably degrees given for radians.
ANGLE_WARN_RAD = 2 * math.pi


#: The warnings of the command being run (:func:`warn_angle`): written to stderr, one line each,
#: before its output; when the command refuses its input instead, they are folded into the one
#: error line (an opening of 90 was probably meant in degrees: the error says so too). One list
#: per :func:`main` call, in a context variable, so that commands run side by side (threads,
#: tasks) keep their own.
_WARNINGS: contextvars.ContextVar[list[str] | None] = contextvars.ContextVar("warnings",
                                                                           default=None)


def warn_angle(option: str, value: Any) -> None:
    """Warn (one stderr line) when an angle in radians lies outside [-2 pi, 2 pi] (degrees
    meant?)."""
    try:
        x = float(value)
    except (TypeError, ValueError):
        return
    pending = _WARNINGS.get()
    if pending is not None and math.isfinite(x) and abs(x) > ANGLE_WARN_RAD:
        pending.append(f"{option} {value} rad is outside [-2 pi, 2 pi]; angles are in "
                         f"radians ({x:g} deg would be {math.radians(x):.6g} rad)")


def _version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("quasistatic-manipulation")
    except PackageNotFoundError:  # running from a source tree that is not installed
        return "unknown"


class _VersionAction(argparse.Action):
    """``--version``: the installed distribution's version (looked up only when asked)."""

    def __init__(self, option_strings: Sequence[str], dest: str = argparse.SUPPRESS,
                 default: Any = argparse.SUPPRESS, help: str | None = None) -> None:
        super().__init__(option_strings, dest=dest, default=default, nargs=0, help=help)

    def __call__(self, parser: argparse.ArgumentParser, namespace: Any, values: Any,
                 option_string: str | None = None) -> None:
        print(f"{parser.prog} {_version()}")
        parser.exit()


def csv_text(header: Sequence[str], rows: Sequence[Sequence[Any]]) -> str:
    """A CSV table (header row first; None as an empty cell, floats with ``repr`` precision)."""
    import csv
    import io

    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(header)
    for row in rows:
        writer.writerow(["" if v is None else v for v in row])
    return buf.getvalue()


def _document(module: Any, args: argparse.Namespace, result: Any) -> Any:
    doc = result.to_dict() if hasattr(result, "to_dict") else result
    if isinstance(doc, dict) and "parameters" not in doc:
        if hasattr(module, "parameters"):
            params = module.parameters(args, result)
        else:
            params = resolved_parameters(args)
        doc = {**doc, "parameters": params}
    return doc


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


def _commands_for(package: str, modules: Sequence[str], argv: Sequence[str]) -> list[Any]:
    """The command modules the parser needs for ``argv``: only the named command's module when
    the first token names one (``graph PART ...``), else all of them (``--help``, ``--version``,
    no command or an unknown one: the help and the usage errors list every command).

    A command module imports the library modules it runs on, so loading one command instead of
    all keeps a call's start-up to what that command uses. The module of command ``NAME`` is
    ``NAME`` with "-" read as "_" (``mu-crit`` -> ``mu_crit``).
    """
    if argv and not argv[0].startswith("-"):
        mod = argv[0].replace("-", "_")
        if mod in modules:
            found = _load_commands(package, (mod,))
            if found and found[0].NAME == argv[0]:
                return found
    return _load_commands(package, modules)


def run_cli(
    prog: str,
    description: str,
    package: str,
    modules: Sequence[str],
    argv: Sequence[str] | None = None,
) -> int:
    """Build the parser from the command modules and run one command; return the exit status."""
    parser = OneLineParser(prog=prog, description=description)
    parser.add_argument("--version", action=_VersionAction,
                        help="print the version of the installed library and exit")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=OneLineParser)
    commands = {}
    tokens = list(sys.argv[1:] if argv is None else argv)
    for module in _commands_for(package, modules, tokens):
        p = sub.add_parser(module.NAME, help=module.HELP, description=module.HELP)
        module.add_arguments(p)
        out = p.add_mutually_exclusive_group()
        out.add_argument("--json", action="store_true", help="print the result as JSON")
        if hasattr(module, "format_csv"):
            out.add_argument("--csv", action="store_true",
                             help="print the result as a CSV table (header row first)")
        commands[module.NAME] = module
    warnings: list[str] = []
    token = _WARNINGS.set(warnings)
    try:
        return _run(parser, tokens, prog, commands, warnings)
    finally:
        _WARNINGS.reset(token)


def _run(parser: argparse.ArgumentParser, tokens: list[str], prog: str, commands: dict[str, Any],
         warnings: list[str]) -> int:
    """Parse ``tokens``, run the command and write its output or its one error line (the exit
    status of :func:`run_cli`)."""
    try:
        args = parser.parse_args(tokens)
        if args.command is None:
            raise CliUsageError(f"{prog}: a command is required (one of {', '.join(commands)})")
        module = commands[args.command]
        result = module.run(args)
        if args.json:
            text = json.dumps(to_jsonable(_document(module, args, result)), indent=None)
        elif getattr(args, "csv", False):
            text = module.format_csv(result)
        else:
            text = module.format_text(result)
    except SolverError as err:
        for w in warnings:
            _write(sys.stderr, f"warning: {w}\n")
        _write(sys.stderr, f"{prog}: solver failure: {err}\n")
        return 1
    except (QuasistaticError, ValueError) as err:
        msg = " ".join(str(err).split())
        line = msg if msg.startswith(prog) else f"{prog}: error: {msg}"
        _write(sys.stderr, "".join([line, *(f"; note: {w}" for w in warnings)]) + "\n")
        return 2
    except (RecursionError, MemoryError, OverflowError) as err:
        # a safety net: inputs are checked against named limits before they get here
        what = type(err).__name__
        _write(sys.stderr, f"{prog}: error: the input is too large to compute ({what})\n")
        return 2
    for w in warnings:
        _write(sys.stderr, f"warning: {w}\n")
    _write(sys.stdout, text + ("" if text.endswith("\n") else "\n"))
    return 0


def _write(stream: Any, text: str) -> None:
    """Write ``text``; characters the stream cannot encode (a lone surrogate in a file name typed
    on the command line, say) are written as backslash escapes instead of failing."""
    encoding = getattr(stream, "encoding", None) or "utf-8"
    try:
        stream.write(text)
    except UnicodeEncodeError:
        stream.write(text.encode(encoding, "backslashreplace").decode(encoding, "replace"))

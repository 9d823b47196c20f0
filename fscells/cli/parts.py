"""``fscells parts [--json]``: the built-in parts that part-taking commands accept.

The same list as ``quasistatic parts`` (:mod:`quasistatic.cli.parts`): both CLIs read parts
through :func:`quasistatic.load_part`.
"""

from __future__ import annotations

from quasistatic.cli.parts import HELP, NAME, PartList, add_arguments, format_text, run

__all__ = ["NAME", "HELP", "PartList", "add_arguments", "run", "format_text"]

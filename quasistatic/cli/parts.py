"""``quasistatic parts [--json]``: the built-in parts, with their CG and radius of gyration.

Python: ``quasistatic.BUILTIN_PARTS`` (the definitions) and ``quasistatic.builtin_part(NAME)``.
Any command that takes PART accepts one of these names or a part file (README, "Part files").
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass
from typing import Any

from ..part import BUILTIN_PARTS, GEOMETRY_TOL, Part, builtin_part

NAME = "parts"
HELP = "list the built-in parts (any PART argument takes one of these names or a part file)"


@dataclass(frozen=True)
class PartList:
    """The built-in parts, in the order of :data:`quasistatic.part.BUILTIN_PARTS`."""

    parts: tuple[Part, ...]

    def to_dict(self) -> dict[str, Any]:
        return {"parts": [{"name": p.name, "vertices": p.vertices.tolist(),
                           "cg": p.cg.tolist(), "radius_of_gyration": p.radius_of_gyration,
                           "stable_edges": list(p.stable_edges)} for p in self.parts],
                "parameters": {}}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """No options: the list is fixed."""


def run(args: argparse.Namespace) -> PartList:
    return PartList(tuple(builtin_part(name) for name in BUILTIN_PARTS))


def _coordinate(x: float, size: float) -> str:
    """A coordinate to 4 digits; round-off below GEOMETRY_TOL of the part's size reads 0."""
    return f"{0.0 if abs(x) <= GEOMETRY_TOL * size else x:.4g}"


def format_text(result: PartList) -> str:
    lines = [f"{'name':<14} {'vertices':>8}  {'cg':<16} {'rho':>7}  stable edges"]
    for p in result.parts:
        cg = f"({_coordinate(p.cg[0], p.size)}, {_coordinate(p.cg[1], p.size)})"
        lines.append(f"{p.name:<14} {len(p.vertices):>8}  {cg:<16} {p.radius_of_gyration:>7.4g}  "
                     + ", ".join(str(i) for i in p.stable_edges))
    return "\n".join(lines) + "\n"

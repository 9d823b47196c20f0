"""The rotation group of a part's outline and CG (Sec. 8.1.1 of the thesis).

A rotation about the CG that maps the outline onto itself maps every resting state
:math:`(e, P)` to the state :math:`(e + \\text{shift}, P)` that looks the same to the device, so
the two have the same tilt outcomes with every edge index moved by the shift. Homing uses it to
tell which states cannot be told apart; the exact partition uses it to compute one state per
orbit.
"""

from __future__ import annotations

import math

from ..part import GEOMETRY_TOL, Part

__all__ = ["SYMMETRY_TOL", "rotation_symmetry"]

#: Rotations of the outline about the CG are symmetries when every vertex lands within this
#: fraction of the part's size of a vertex (the geometry tolerance of :mod:`quasistatic.part`).
SYMMETRY_TOL = GEOMETRY_TOL


def rotation_symmetry(part: Part) -> tuple[int, int]:
    """``(order, shift)`` of the rotation group of the outline and CG (Sec. 8.1.1).

    The group is cyclic; its generator (the smallest rotation about the CG mapping every vertex of
    the outline onto a vertex) maps hull edge i to hull edge ``i + shift`` (mod m). ``(1, 0)``
    for an asymmetric part.

    >>> from quasistatic.part import builtin_part
    >>> rotation_symmetry(builtin_part("rectangle-3x2")), rotation_symmetry(builtin_part("hexagon"))
    ((2, 2), (6, 1))
    """
    v = part.vertices - part.cg
    hv = part.hull_vertices - part.cg
    m = len(hv)
    tol = SYMMETRY_TOL * part.size
    r0 = math.hypot(float(hv[0, 0]), float(hv[0, 1]))
    a0 = math.atan2(float(hv[0, 1]), float(hv[0, 0]))
    for j in range(1, m):
        rj = math.hypot(float(hv[j, 0]), float(hv[j, 1]))
        if abs(rj - r0) > tol:
            continue
        a = math.atan2(float(hv[j, 1]), float(hv[j, 0])) - a0
        c, s = math.cos(a), math.sin(a)
        rot = v @ [[c, s], [-s, c]]
        if all(min(math.hypot(float(p[0] - q[0]), float(p[1] - q[1])) for q in v) <= tol
               for p in rot):
            return m // j if m % j == 0 else 1, j
    return 1, 0

r"""Planar two-contact frictional form closure ("the cones see each other") and Omata's cone.

Used to check the FS-cell paper's remarks on the jamming example (Sec. 5, after eq. (44)):
two planar friction cones at :math:`p_1, p_2` *see each other* (Nguyen's two-contact frictional
form closure condition) when the segment :math:`p_1 p_2` lies inside both cones:

.. math::  p_2 - p_1 \in C_1 \quad\text{and}\quad p_1 - p_2 \in C_2, \qquad
           C_i = \text{cone}\{n_i + \mu_i t_i,\; n_i - \mu_i t_i\}.

The containment is decided by :class:`quasistatic.cone.Cone` (the project's cone module).

Omata's "equivalent" cone of two parallel palm contacts with the same normal :math:`n` and
:math:`\mu` at :math:`a` (left) and :math:`b` (right): its apex is where the outer edges of the two
cones, extended backwards, meet (below the palm for an upward normal), and its edges are parallel
to the outer edges, so it is the friction cone with the same axis and half-angle placed at the apex.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from quasistatic.cone import Cone
from quasistatic.errors import InputError
from quasistatic.wrench import as_vec2, friction_cone_edges, tangent_of

__all__ = ["friction_cone", "cones_see_each_other", "omata_apex", "COLLINEAR_TOL"]

#: Relative tolerance for "b lies on a's palm line" in :func:`omata_apex`:
#: |n . (b - a)| <= COLLINEAR_TOL * max(1, |b - a|). Points built from one palm line agree to
#: round-off (~1e-16 relative); 1e-12 accepts those and rejects points that are off the line.
COLLINEAR_TOL = 1e-12


_v2 = as_vec2  # the project's one 2-vector check (quasistatic.wrench)


def friction_cone(normal: Any, mu: float) -> np.ndarray:
    """``(2, 2)`` generators :math:`n \\pm \\mu t` (columns) of a planar friction cone (forces).

    The force rows of :func:`quasistatic.wrench.friction_cone_edges` (``t = (n_y, -n_x)`` for the
    unit inward normal ``n``), so the two packages share one tangent and cone convention.

    >>> friction_cone([0.0, 2.0], 0.5).tolist()
    [[0.5, -0.5], [1.0, 1.0]]
    """
    return friction_cone_edges([0.0, 0.0], normal, mu, [0.0, 0.0], 1.0)[:2]


def cones_see_each_other(p1: Any, n1: Any, mu1: float, p2: Any, n2: Any, mu2: float) -> bool:
    """True when the segment p1-p2 lies inside both friction cones (boundary counts as inside).

    >>> cones_see_each_other([0, 0], [0, 1], 0.5, [0, 1], [0, -1], 0.5)
    True
    >>> cones_see_each_other([0, 0], [0, 1], 0.5, [1, 1], [0, -1], 0.5)
    False
    """
    a, b = _v2(p1, "p1"), _v2(p2, "p2")
    d = b - a
    if np.linalg.norm(d) == 0:
        raise InputError("p2", b.tolist(), "a point other than p1")
    return bool(Cone(friction_cone(n1, mu1)).contains(d)) and bool(
        Cone(friction_cone(n2, mu2)).contains(-d))


def omata_apex(a: Any, b: Any, normal: Any, mu: float) -> np.ndarray:
    """Apex of Omata's equivalent cone of two contacts at ``a`` and ``b`` with one ``normal``.

    >>> omata_apex([0.0, 0.0], [2.0, 0.0], [0.0, 1.0], 0.5).tolist()
    [1.0, -2.0]
    """
    pa, pb = _v2(a, "a"), _v2(b, "b")
    t = tangent_of(normal)  # validates and normalizes the normal
    n = np.array([-t[1], t[0]])  # the unit normal back from t = (n_y, -n_x)
    if not np.isfinite(mu) or mu <= 0:
        raise InputError("mu", mu, "a friction coefficient > 0 (parallel edges otherwise)")
    if abs(float(n @ (pb - pa))) > COLLINEAR_TOL * max(1.0, float(np.linalg.norm(pb - pa))):
        raise InputError("b", pb.tolist(), "a point on the same palm line as a")
    # outer edges: at a the edge leaning away from b, at b the one leaning away from a
    s = 1.0 if float(t @ (pb - pa)) > 0 else -1.0
    ea = n - s * mu * t
    eb = n + s * mu * t
    # a + u ea = b + v eb  (u, v < 0: behind the palm)
    A = np.column_stack([ea, -eb])
    u, _ = np.linalg.solve(A, pb - pa)
    return pa + u * ea

r"""Configuration-space wrenches and planar friction cones (eq. (2.1)-(2.2) of the thesis).

The part's configuration space is (x, y, theta) with the CG as origin and the radius of gyration
rho as the unit of length, so that a force and a torque are commensurable. A force
:math:`f = (f_x, f_y)` applied at a point :math:`p` maps to the wrench

.. math::

    w(p, f) = \left(f_x,\; f_y,\; \frac{(p - c) \times f}{\rho}\right),
    \qquad a \times b = a_x b_y - a_y b_x,

with :math:`c` the CG (torque counterclockwise positive). A frictional point contact with inward
unit normal :math:`n` (the direction in which the environment pushes the part) and tangent

.. math::  t = R(-\pi/2)\, n = (n_y, -n_x)

(so that :math:`(t, n)` is right-handed: for a palm below the part, n = +y and t = +x) has the
Coulomb friction cone with the two edges :math:`n + \mu t` and :math:`n - \mu t`; their wrenches
span the contact's configuration-space friction cone (Def. 2.1's cone combination over several
contacts stacks the edges side by side)::

           n
     n-mu t \  |  / n+mu t
             \ | /
              \|/          t -->
        ------ p ------ surface
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from .errors import InputError

__all__ = [
    "contact_wrench",
    "normal_wrench",
    "tangent_wrench",
    "tangent_of",
    "friction_cone_edges",
    "cone_combination",
    "gravity_wrench",
    "as_vec2",
]


def as_vec2(value: Any, field: str) -> np.ndarray:
    """``value`` as a finite 2-vector, else an :class:`InputError` naming ``field``."""
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as err:
        raise InputError(field, value, "a finite 2-vector [x, y]") from err
    if a.shape != (2,) or not np.all(np.isfinite(a)):
        raise InputError(field, value, "a finite 2-vector [x, y]")
    return a


_vec2 = as_vec2


def _unit(value: Any, field: str) -> np.ndarray:
    a = _vec2(value, field)
    norm = float(np.hypot(a[0], a[1]))
    if norm == 0.0:
        raise InputError(field, value, "a non-zero direction")
    return a / norm


def _real(value: Any, field: str, expected: str) -> float:
    """A finite real number (not a bool or a string), else InputError (never a bare TypeError)."""
    if value is None or isinstance(value, (bool, np.bool_, str, bytes)):
        raise InputError(field, value, expected)
    try:
        x = float(value)
    except (TypeError, ValueError) as err:
        raise InputError(field, value, expected) from err
    if not np.isfinite(x):
        raise InputError(field, value, expected)
    return x


def _check_mu(mu: float) -> float:
    x = _real(mu, "mu", "a friction coefficient >= 0")
    if x < 0:
        raise InputError("mu", mu, "a friction coefficient >= 0")
    return x


def contact_wrench(point: Any, force: Any, cg: Any, rho: float) -> np.ndarray:
    r"""Configuration-space wrench :math:`(f_x, f_y, (p - c) \times f / \rho)` of a force.

    >>> contact_wrench([1.0, 0.0], [0.0, 1.0], [0.0, 0.0], 2.0).tolist()
    [0.0, 1.0, 0.5]
    """
    p = _vec2(point, "point") - _vec2(cg, "cg")
    f = _vec2(force, "force")
    r = _real(rho, "rho", "a radius of gyration > 0")
    if r <= 0:
        raise InputError("rho", rho, "a radius of gyration > 0")
    return np.array([f[0], f[1], (p[0] * f[1] - p[1] * f[0]) / r])


def tangent_of(normal: Any) -> np.ndarray:
    """The contact tangent :math:`t = (n_y, -n_x)` of a unit inward normal."""
    n = _unit(normal, "normal")
    return np.array([n[1], -n[0]])


def normal_wrench(point: Any, normal: Any, cg: Any, rho: float) -> np.ndarray:
    """Wrench of the unit inward normal force at ``point`` (eq. (2.1) of the thesis)."""
    return contact_wrench(point, _unit(normal, "normal"), cg, rho)


def tangent_wrench(point: Any, normal: Any, cg: Any, rho: float) -> np.ndarray:
    """Wrench of the unit tangent force :math:`t = (n_y, -n_x)` at ``point`` (eq. (2.2))."""
    return contact_wrench(point, tangent_of(normal), cg, rho)


def friction_cone_edges(point: Any, normal: Any, mu: float, cg: Any, rho: float) -> np.ndarray:
    r"""``(3, 2)`` wrenches of the friction-cone edges :math:`n + \mu t` and :math:`n - \mu t`.

    With :math:`\mu = 0` both columns equal the normal wrench (a degenerate, one-ray cone).

    >>> friction_cone_edges([0, -1], [0, 1], 0.5, [0, 0], 1.0).round(3).tolist()
    [[0.5, -0.5], [1.0, 1.0], [0.5, -0.5]]
    """
    mu = _check_mu(mu)
    n = _unit(normal, "normal")
    t = np.array([n[1], -n[0]])
    return np.column_stack(
        [contact_wrench(point, n + mu * t, cg, rho), contact_wrench(point, n - mu * t, cg, rho)]
    )


def cone_combination(cones: Sequence[np.ndarray]) -> np.ndarray:
    """Generators of the cone combination (Minkowski sum) of several cones, side by side."""
    mats = [np.atleast_2d(np.asarray(c, dtype=float)) for c in cones]
    if not mats:
        raise InputError("cones", [], "at least one cone")
    rows = {m.shape[0] for m in mats}
    if len(rows) != 1:
        raise InputError("cones", sorted(rows), "generators of one dimension")
    return np.hstack(mats)


def gravity_wrench(weight: float = 1.0) -> np.ndarray:
    """Wrench of the part's weight applied at the CG (gravity along -y): ``(0, -weight, 0)``."""
    return np.array([0.0, -float(weight), 0.0])

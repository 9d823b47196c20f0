r"""Planar geometry -> :class:`~fscells.symbolic.SymbolicSystem`, in sympy.

A contact is a point ``p`` on the object with the unit normal ``n`` pointing *into the object*
(the direction in which the manipulator or the fixed surface pushes), on a manipulator link or
on the fixed base. Wrenches take moments about a reference point ``r`` (the paper's Fig. 4 uses
the world origin on the finger's joint axis)::

    w_n = (n_x, n_y, (p - r) x n),   t = (n_y, -n_x),   w_t = (t_x, t_y, (p - r) x t),

with ``a x b = a_x b_y - a_y b_x`` (so torques are counterclockwise positive). The joints form
one serial chain: a contact on link ``L`` moves with joints ``0..L``. A revolute joint at pivot
``a`` gives the Jacobian entries :math:`j_n = (p - a) \times n`, :math:`j_t = (p - a) \times t`
(velocity of the manipulator's contact point ``thetadot * z x (p - a)`` projected on n, t); a
prismatic joint along the unit axis ``u`` gives :math:`j_n = u \cdot n`, :math:`j_t = u \cdot t`.
Gravity (weight ``mg`` along -y) acts at the object's CG ``c``:
``g_obj = (0, -mg, (c - r) x (0, -mg))``.

>>> import sympy as sp
>>> th = sp.Symbol("theta")
>>> S = planar_symbolic_system(
...     [PlanarContact("tip", (1, 1), (sp.sin(th), -sp.cos(th)), link=0, mu=0)],
...     [PlanarJoint("finger", (0, 0))], weight=1, cg=(1, 0), parameters=(th,))
>>> S.W_n.T
Matrix([[sin(theta), -cos(theta), -sin(theta) - cos(theta)]])
>>> S.J_n
Matrix([[-sin(theta) - cos(theta)]])
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import sympy as sp

from quasistatic.errors import InputError

from .symbolic import SymbolicContact, SymbolicSystem

__all__ = ["PlanarContact", "PlanarJoint", "planar_symbolic_system", "cross2"]


def cross2(a: Sequence[Any], b: Sequence[Any]) -> sp.Expr:
    """Planar cross product ``a_x b_y - a_y b_x`` (sympy)."""
    return sp.sympify(a[0]) * b[1] - sp.sympify(a[1]) * b[0]


@dataclass(frozen=True)
class PlanarContact:
    """A point contact: ``point`` on the object, unit inward ``normal``, on ``link`` (None = base).

    ``slide`` is ``(+-1, 0)``: the sign of the object's velocity relative to the manipulator along
    ``t = (n_y, -n_x)``, or None (then compute it with
    :func:`fscells.symbolic.with_sliding_from_velocity`).
    """

    name: str
    point: tuple[Any, Any]
    normal: tuple[Any, Any]
    link: int | None = None
    interaction: str = "sliding"
    mu: Any = 0
    slide: tuple[Any, Any] | None = None


@dataclass(frozen=True)
class PlanarJoint:
    """A joint of the serial chain: revolute at ``pivot`` or prismatic along unit ``axis``."""

    name: str
    pivot: tuple[Any, Any] | None = None
    axis: tuple[Any, Any] | None = None

    def __post_init__(self) -> None:
        if (self.pivot is None) == (self.axis is None):
            raise InputError(f"joints[{self.name}]", (self.pivot, self.axis),
                             "exactly one of pivot (revolute) or axis (prismatic)")


def planar_symbolic_system(
    contacts: Sequence[PlanarContact],
    joints: Sequence[PlanarJoint],
    *,
    weight: Any,
    cg: tuple[Any, Any],
    parameters: Sequence[sp.Symbol],
    reference: tuple[Any, Any] = (0, 0),
    effort_joints: Sequence[str] = (),
    planned: Sequence[Any] | None = None,
    g_man: Sequence[Any] | None = None,
) -> SymbolicSystem:
    """Build W_n, W_t, J_n, J_t, g_obj of a planar system from its geometry (module docstring)."""
    nt = len(joints)
    r = tuple(sp.sympify(v) for v in reference)
    wn_cols, wt_cols, jn_rows, jt_rows, scs = [], [], [], [], []
    for c in contacts:
        if c.link is not None and not 0 <= c.link < nt:
            raise InputError(f"contacts[{c.name}].link", c.link,
                             f"None (fixed base) or a link index in 0..{nt - 1}")
        p = tuple(sp.sympify(v) for v in c.point)
        n = tuple(sp.sympify(v) for v in c.normal)
        t = (n[1], -n[0])
        rel = (p[0] - r[0], p[1] - r[1])
        wn_cols.append([n[0], n[1], cross2(rel, n)])
        wt_cols.append([t[0], t[1], cross2(rel, t)])
        jn, jt = [], []
        for k, jnt in enumerate(joints):
            if c.link is None or k > c.link:
                jn.append(0)
                jt.append(0)
            elif jnt.pivot is not None:
                a = (p[0] - jnt.pivot[0], p[1] - jnt.pivot[1])
                jn.append(cross2(a, n))
                jt.append(cross2(a, t))
            else:
                u = jnt.axis
                assert u is not None  # PlanarJoint: exactly one of pivot / axis
                jn.append(u[0] * n[0] + u[1] * n[1])
                jt.append(u[0] * t[0] + u[1] * t[1])
        jn_rows.append(jn)
        jt_rows.append(jt)
        scs.append(SymbolicContact(c.name, c.interaction, c.mu, c.slide))
    mg = sp.sympify(weight)
    g_obj = sp.Matrix([0, -mg, cross2((cg[0] - r[0], cg[1] - r[1]), (0, -mg))])
    nc = len(contacts)
    return SymbolicSystem(
        dimension=2,
        W_n=sp.Matrix(wn_cols).T if nc else sp.zeros(3, 0),
        W_t=sp.Matrix(wt_cols).T if nc else sp.zeros(3, 0),
        J_n=sp.Matrix(nc, nt, [e for row in jn_rows for e in row]),
        J_t=sp.Matrix(nc, nt, [e for row in jt_rows for e in row]),
        g_obj=g_obj,
        contacts=tuple(scs),
        joints=tuple(j.name for j in joints),
        parameters=tuple(parameters),
        g_man=None if g_man is None else sp.Matrix(list(g_man)),
        effort_joints=tuple(effort_joints),
        planned=() if planned is None else tuple(planned),
    )

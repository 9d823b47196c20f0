r"""Physical C-functions (eq. (15)-(17)), the sets S_P+ / S_P- (eq. (20)-(21)), tan-half-angle.

For a :class:`~fscells.symbolic.SymbolicSystem` in configuration variables (and the efforts
:math:`\tau`), with :math:`c = \operatorname{Adj}(Q_I) g_I / d`, :math:`d = \det Q_I`
(:func:`fscells.symbolic.applicable_intensities`; eq. (13) for frictionless systems):

.. math::

    h_{phy} = E_S\, c > 0 \quad (15), \qquad
    f_{phy1} = E_B\, c = 0 \quad (16), \qquad
    f_{phy2} = \tau_{II} - g_{man,II} - Q_{II}\, c = 0 \quad (17),

``E_S`` selecting the normal intensities of the maintained contacts, ``E_B`` those of the
contacts about to break (zero force), and ``tau_II`` the efforts of the position-controlled joints
(symbols ``tau_<joint>``). ``f_phy2`` has :math:`n_\theta - k` entries (``k`` effort-controlled
joints), i.e. :math:`6 + n_\theta - n_c` in a frictionless spatial system (the paper's text says
"length n_c - 6" once and "n_theta - (n_c - 6)" later; the latter is right). A frictional system
uses ``W_Amu, J_Amu`` in place of ``W_n, J_n`` (Sec. 5); eq. (15)-(17) are then the physical
C-functions of eq. (26) and (29)-(31).

Passive cells (no effort-controlled joint, ``Q_I = W_n``) split by the sign of the determinant,
eq. (20)-(21):

.. math::

    S_P^+ = \{-E_S \operatorname{Adj}(W_n) g_{obj} > 0 \wedge \det W_n > 0\}, \quad
    S_P^- = \{-E_S \operatorname{Adj}(W_n) g_{obj} < 0 \wedge \det W_n < 0\},

whose defining functions are trigonometric polynomials in the angles; the substitution
:math:`u = \tan(\phi/2)`, :math:`\sin\phi = 2u/(1+u^2)`, :math:`\cos\phi = (1-u^2)/(1+u^2)`
turns each into a rational function of ``u``, and :func:`polynomial_sign_form` into a polynomial
with the same sign (numerator times the denominator's factors of odd multiplicity that are not
positive, since :math:`1 + u^2 > 0`).

>>> phi, u = sp.symbols("phi u", real=True)
>>> tan_half_angle(sp.sin(phi) + sp.cos(phi), [phi], [u])[0]
(-u**2 + 2*u + 1)/(u**2 + 1)
>>> polynomial_sign_form(sp.sin(phi) + sp.cos(phi), [phi], [u])[0]
-u**2 + 2*u + 1
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import sympy as sp

from quasistatic.errors import InputError

from .symbolic import SymbolicSystem, applicable_intensities, friction_matrices

__all__ = [
    "PhysicalCFunctions",
    "physical_cfunctions",
    "PassiveSets",
    "passive_sets",
    "tan_half_angle",
    "polynomial_sign_form",
]


@dataclass(frozen=True)
class PhysicalCFunctions:
    """Eq. (15)-(17) for one choice of breaking contacts (sympy; ``to_dict`` gives strings).

    ``h_phy`` (> 0) are the normal intensities of ``maintained``; ``f_phy1`` (= 0) those of
    ``breaking``; ``f_phy2`` (= 0) one per position-controlled joint ``position_joints`` with its
    effort symbol in ``tau_II``; ``det`` is ``d = det Q_I``.
    """

    h_phy: sp.ImmutableMatrix
    f_phy1: sp.ImmutableMatrix
    f_phy2: sp.ImmutableMatrix
    det: sp.Expr
    maintained: tuple[str, ...]
    breaking: tuple[str, ...]
    position_joints: tuple[str, ...]
    tau_II: tuple[sp.Symbol, ...]

    def to_dict(self) -> dict[str, Any]:
        return {
            "h_phy": [str(e) for e in self.h_phy],
            "f_phy1": [str(e) for e in self.f_phy1],
            "f_phy2": [str(e) for e in self.f_phy2],
            "det": str(self.det),
            "maintained": list(self.maintained),
            "breaking": list(self.breaking),
            "position_joints": list(self.position_joints),
        }


def physical_cfunctions(system: SymbolicSystem, breaking: Sequence[str] = (),
                        simplify: str = "simplify") -> PhysicalCFunctions:
    r"""The physical C-functions (15)-(17) of ``system``; ``breaking`` names contacts whose
    normal force is to be zero (eq. (16)); the others must have positive normal force (15).
    Rolling contacts contribute their normal intensity to ``h_phy``/``f_phy1`` (their tangential
    ones are constrained by (25), not by (15)-(16)).
    """
    names = [c.name for c in system.contacts]
    for b in breaking:
        if b not in names:
            raise InputError("breaking", b, f"one of the contact names {names}")
    inten = applicable_intensities(system, simplify)
    labels = inten.labels
    pos = [system.joints[k] for k in system.position_index]
    tau_II = tuple(sp.Symbol(f"tau_{j}", real=True) for j in pos)
    g_man_II = [system.g_man[k] for k in system.position_index]
    maintained = tuple(n for n in names if n not in breaking)

    def column(entries: Sequence[sp.Expr]) -> sp.ImmutableMatrix:
        return sp.ImmutableMatrix(len(entries), 1, list(entries))

    def pick(which: Sequence[str]) -> sp.ImmutableMatrix:
        return column([inten.c_A[labels.index(f"{n}.n")] for n in which])

    f2 = [sp.simplify(t - g - q) if simplify == "simplify" else t - g - q
          for t, g, q in zip(tau_II, g_man_II, inten.Q_II * inten.c_A, strict=True)]
    return PhysicalCFunctions(h_phy=pick(maintained), f_phy1=pick(tuple(breaking)),
                              f_phy2=column(f2), det=inten.det,
                              maintained=maintained, breaking=tuple(breaking),
                              position_joints=tuple(pos), tau_II=tau_II)


@dataclass(frozen=True)
class PassiveSets:
    r"""Eq. (20)-(21): ``numerators = -E_S Adj(W) g_obj`` and ``det = det W`` (``W = W_n``, or
    ``W_Amu`` for a frictional system); ``plus``/``minus`` are the two conjunctions."""

    numerators: sp.ImmutableMatrix
    det: sp.Expr
    contacts: tuple[str, ...]

    @property
    def plus(self) -> tuple[sp.core.relational.Relational, ...]:
        return tuple(e > 0 for e in self.numerators) + (self.det > 0,)

    @property
    def minus(self) -> tuple[sp.core.relational.Relational, ...]:
        return tuple(e < 0 for e in self.numerators) + (self.det < 0,)

    def contains(self, values: Mapping[Any, Any]) -> bool:
        """Is the point ``values`` (a substitution dict) in :math:`S_P = S_P^+ \\cup S_P^-`?"""
        num = [float(e.subs(values)) for e in self.numerators]
        det = float(self.det.subs(values))
        return (all(v > 0 for v in num) and det > 0) or (all(v < 0 for v in num) and det < 0)


def passive_sets(system: SymbolicSystem, simplify: str = "simplify") -> PassiveSets:
    """S_P+ and S_P- of a passive system (eq. (20)-(21)); InputError if it is not passive.

    Passive: no effort-controlled joint and as many applicable intensities as object equations
    (``n_c = 6``, planar 3, frictionless; ``3 n_R + n_S = 6`` with friction).
    """
    fm = friction_matrices(system)
    W = sp.Matrix(fm.W_Amu)
    if system.effort_joints or W.rows != W.cols:
        raise InputError("system", f"{W.cols} intensities, effort joints {system.effort_joints}",
                         f"a passive system: {W.rows} intensities and no effort-controlled joint")
    adj = W.adjugate(method="berkowitz")
    num = -adj * sp.Matrix(system.g_obj)
    keep = [k for k, lab in enumerate(fm.labels) if lab.endswith(".n")]
    f = sp.simplify if simplify == "simplify" else (lambda e: e)
    return PassiveSets(numerators=sp.ImmutableMatrix([f(num[k]) for k in keep]),
                       det=f(W.det(method="berkowitz")),
                       contacts=tuple(fm.labels[k][:-2] for k in keep))


def tan_half_angle(expr: Any, angles: Sequence[sp.Symbol], u: Sequence[sp.Symbol] | None = None
                   ) -> tuple[sp.Expr, tuple[sp.Symbol, ...]]:
    r"""Substitute :math:`u_i = \tan(\phi_i/2)` in a trigonometric rational expression.

    Multiple angles are expanded first (``sin(2 phi)`` -> ``2 sin cos``). Returns the rational
    function of ``u`` (cancelled) and the ``u`` symbols (default ``u_<angle>``, real).
    """
    angles = tuple(angles)
    us = tuple(u) if u is not None else tuple(sp.Symbol(f"u_{a}", real=True) for a in angles)
    if len(us) != len(angles):
        raise InputError("u", us, f"{len(angles)} symbols (one per angle)")
    e = sp.sympify(expr)
    if e.has(sp.tan, sp.cot, sp.sec, sp.csc):
        e = e.rewrite(sp.sin).rewrite(sp.cos, sp.sin)
    e = sp.expand_trig(e)
    sub = {}
    for a, w in zip(angles, us, strict=True):
        sub[sp.sin(a)] = 2 * w / (1 + w**2)
        sub[sp.cos(a)] = (1 - w**2) / (1 + w**2)
    out = sp.cancel(sp.together(e.subs(sub)))
    left = [a for a in angles if out.has(a)]
    if left:
        raise InputError("expr", expr, f"a rational function of sin/cos of {list(angles)}")
    return out, us


def polynomial_sign_form(expr: Any, angles: Sequence[sp.Symbol],
                         u: Sequence[sp.Symbol] | None = None
                         ) -> tuple[sp.Expr, tuple[sp.Symbol, ...]]:
    r"""``(p, us)``: a polynomial ``p`` in :math:`u = \tan(\phi/2)` with the sign of ``expr``
    wherever both are defined, and the tuple ``us`` of its u symbols (one per angle).

    ``p`` is the numerator of ``expr`` in the u variables times the factors of its denominator
    of odd multiplicity that are not provably positive, so ``sign(p) = sign(expr)``. Unpack it:
    ``p, (u,) = polynomial_sign_form(expr, [theta])``.
    """
    r, us = tan_half_angle(expr, angles, u)
    num, den = sp.fraction(sp.cancel(r))
    _, factors = sp.factor_list(den)
    keep = sp.Integer(1)
    for fac, mult in factors:
        if mult % 2 == 1 and not fac.is_positive:
            keep *= fac
    return sp.expand(num * keep), us

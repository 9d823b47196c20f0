r"""The jamming example of the FS-cell paper (Fig. 4, eq. (41)-(44)), derived symbolically.

Geometry (world origin on the finger's joint axis, at the palm's height; gravity along -y)::

        y
        ^     finger: the line through 0 at angle theta (turning clockwise, thetadot < 0)
        |    /
        |   *-----------+   contact "finger": the block's upper-left corner p3 = (x, alpha)
        |  /|           |   on the finger's side, n3 = (sin theta, -cos theta) (into the block)
        | / |   block   |   alpha
   -----0---*-----------*------> x      palm y = 0: p1 = (x, 0), p2 = (x + beta, 0), n = (0, 1)
            x        x + beta

Configuration variables on the CF-cell of the three contacts: the block's left edge ``x`` (its
height and orientation are fixed by the two palm contacts) and the finger angle ``theta``, tied
by the finger contact's geometric C-function (eq. (1)): the corner lies on the finger's line,

.. math::  f_{geo}(x, \theta) = (p_3 - 0) \cdot n_3 = x \sin\theta - \alpha \cos\theta = 0,

whose branch with :math:`0 < \theta < \pi/2` gives :math:`\sin\theta = \alpha/\gamma`,
:math:`\cos\theta = x/\gamma`, :math:`\gamma = \sqrt{x^2 + \alpha^2}` ("maintaining the chosen
contact mode allows the elimination of the finger joint angle"). Every matrix is built from this
geometry by :func:`fscells.symbolic_planar.planar_symbolic_system` (nothing is typed in from
eq. (41)); the sliding directions come from eq. (4) with the planned velocity
:math:`\dot\theta = -\omega`, :math:`\omega > 0`.

``.venv/bin/python -c "from fscells.block_finger_symbolic import main; main()"`` prints the
derivation and the comparison with the paper (the numbers of notes/fscells-block-finger.md).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import sympy as sp

from .symbolic import (
    LambdifiedFSCell,
    SymbolicSystem,
    applicable_intensities,
    friction_matrices,
    lambdify_fscell,
    sliding_velocities,
    symbolic_jamming_matrix,
    with_sliding_from_velocity,
)
from .symbolic_planar import PlanarContact, PlanarJoint, cross2, planar_symbolic_system

__all__ = [
    "X", "ALPHA", "BETA", "MU", "MG", "THETA", "OMEGA",
    "PAPER_VALUES",
    "block_finger_configuration_system",
    "block_finger_symbolic_system",
    "block_finger_lambdified",
    "BlockFingerDerivation",
    "derive_block_finger",
    "paper_equations",
    "PaperComparison",
    "compare_with_paper",
    "cone_coefficients",
]

X, ALPHA, BETA, MU, MG = sp.symbols("x alpha beta mu mg", positive=True)
THETA = sp.Symbol("theta", real=True)
OMEGA = sp.Symbol("omega", positive=True)  #: the finger's planned speed: thetadot = -omega
GAMMA = sp.sqrt(X**2 + ALPHA**2)

#: The paper's values (Sec. 5, "Jamming Example"); mg stays a symbol.
PAPER_VALUES = {MU: sp.Rational(1, 2), ALPHA: sp.Integer(1), BETA: sp.Integer(2)}

#: Reference point fixing the sign of each sliding velocity (it is sign-definite, see
#: :func:`derive_block_finger`, so any point of the cell gives the same signs).
_REFERENCE = {X: sp.Rational(1, 2), ALPHA: 1, BETA: 2, MU: sp.Rational(1, 2), MG: 1, OMEGA: 1}

_ELIMINATE = {sp.sin(THETA): ALPHA / GAMMA, sp.cos(THETA): X / GAMMA}


def block_finger_configuration_system(slide: bool = True) -> SymbolicSystem:
    """The example in the configuration variables ``(x, theta)`` (before eliminating theta).

    With ``slide=False`` the sliding directions are left unset (frictionless use: pass
    ``mu = 0`` through :meth:`SymbolicSystem.subs`). Parameters: ``(x, theta, alpha, beta, mu,
    mg)``.
    """
    n3 = (sp.sin(THETA), -sp.cos(THETA))
    contacts = [
        PlanarContact("palm-left", (X, 0), (0, 1), None, "sliding", MU),
        PlanarContact("palm-right", (X + BETA, 0), (0, 1), None, "sliding", MU),
        PlanarContact("finger", (X, ALPHA), n3, 0, "sliding", MU),
    ]
    S = planar_symbolic_system(
        contacts, [PlanarJoint("finger", pivot=(0, 0))], weight=MG,
        cg=(X + BETA / 2, ALPHA / 2), parameters=(X, THETA, ALPHA, BETA, MU, MG),
        planned=(-1,),
    )
    if not slide:
        return S
    ref = {**_REFERENCE, THETA: sp.atan2(1, sp.Rational(1, 2))}
    return with_sliding_from_velocity(S, [-OMEGA], ref)


def _eliminate(S: SymbolicSystem) -> SymbolicSystem:
    out = S.subs(_ELIMINATE)
    return SymbolicSystem(**{**out.__dict__, "parameters": (X, ALPHA, BETA, MU, MG)})


@lru_cache(maxsize=1)
def block_finger_symbolic_system() -> SymbolicSystem:
    """The example on its CF-cell, theta eliminated: parameters ``(x, alpha, beta, mu, mg)``.

    The sliding directions are computed from eq. (4) with thetadot = -omega *after* elimination
    (on the CF-cell, where eq. (4) holds).
    """
    S = _eliminate(block_finger_configuration_system(slide=False))
    return with_sliding_from_velocity(S, [-OMEGA], _REFERENCE)


@lru_cache(maxsize=1)
def block_finger_lambdified() -> LambdifiedFSCell:
    """The lambdified symbolic route of the example; arguments ``(x, alpha, beta, mu, mg)``.

    >>> lf = block_finger_lambdified()
    >>> lf.contact_forces(0.5, 1.0, 2.0, 0.5, 1.0).round(6).tolist()  # eq. (43) at x = 1/2
    [1.75, 1.25, 2.236068]
    >>> bool(lf.classify(0.5, 1.0, 2.0, 0.5, 1.0).first_order_stable)
    True
    """
    return lambdify_fscell(block_finger_symbolic_system())


def cone_coefficients(d: Any, e1: Any, e2: Any) -> tuple[sp.Expr, sp.Expr]:
    """``(a, b)`` with ``d = a e1 + b e2`` (planar, sympy); d is strictly inside the cone spanned
    by the edges e1, e2 iff a > 0 and b > 0. (The numeric predicate of Nguyen's test is
    :func:`fscells.closure.cones_see_each_other`.)"""
    a, b = sp.symbols("_a _b")
    sol = sp.solve([a * e1[0] + b * e2[0] - d[0], a * e1[1] + b * e2[1] - d[1]], [a, b], dict=True)
    return sp.simplify(sol[0][a]), sp.simplify(sol[0][b])


@dataclass(frozen=True)
class BlockFingerDerivation:
    """Everything derived for the example (sympy expressions; ``to_dict`` gives strings)."""

    W_n: sp.ImmutableMatrix
    W_t: sp.ImmutableMatrix
    J_n: sp.ImmutableMatrix
    J_t: sp.ImmutableMatrix
    W_Amu: sp.ImmutableMatrix
    J_Amu: sp.ImmutableMatrix
    W_z: sp.ImmutableMatrix
    J_z: sp.ImmutableMatrix
    minus_g_obj: sp.ImmutableMatrix
    f_geo: sp.Expr
    sliding_velocity: dict
    det_W_n: sp.Expr
    det_W_Amu: sp.Expr
    singular_x: tuple
    parallel_edges: sp.Expr
    c_A: sp.ImmutableMatrix
    jamming: sp.ImmutableMatrix
    c_A_paper_values: sp.ImmutableMatrix
    jamming_paper_values: sp.ImmutableMatrix
    fs_cell_paper_values: Any
    see_each_other_x: sp.Expr
    omata_apex: tuple
    omata_x: sp.Expr
    c_roots: tuple
    fs_cell_general: Any

    def to_dict(self) -> dict[str, Any]:
        def s(v: Any) -> Any:
            if isinstance(v, dict):
                return {k: s(u) for k, u in v.items()}
            if isinstance(v, (tuple, list)):
                return [s(u) for u in v]
            if isinstance(v, sp.MatrixBase):
                return [[str(e) for e in v.row(i)] for i in range(v.rows)]
            return str(v)

        return {k: s(getattr(self, k)) for k in self.__dataclass_fields__}


def _simp(m: Any) -> Any:
    if isinstance(m, sp.MatrixBase):
        return sp.ImmutableMatrix(m.rows, m.cols, [sp.simplify(e) for e in m])
    return sp.simplify(m)


@lru_cache(maxsize=1)
def derive_block_finger() -> BlockFingerDerivation:
    """Derive the example: matrices, c_A, jamming matrix, singularity, FS-cell, cone claims."""
    S0 = block_finger_configuration_system(slide=False)
    S = block_finger_symbolic_system()
    fm = friction_matrices(S)
    inten = applicable_intensities(S)
    jam, _, _ = symbolic_jamming_matrix(S)
    vel = sliding_velocities(_eliminate(S0), [-OMEGA])
    # f_geo = (p3 - 0) . n3: the corner's signed distance from the finger's line
    f_geo = sp.expand(X * sp.sin(THETA) - ALPHA * sp.cos(THETA))
    assert sp.simplify(f_geo.subs(_ELIMINATE)) == 0
    det_wn = sp.simplify(S.W_n.det())
    det_q = sp.factor(sp.simplify(fm.W_Amu.det()))
    singular = tuple(sp.solve(sp.numer(sp.together(det_q)), X))
    # active cone edges: the palm's W_Amu force part vs the finger's
    palm_edge = fm.W_Amu[:2, 0]
    finger_edge = fm.W_Amu[:2, 2]
    parallel = sp.factor(sp.simplify(cross2(palm_edge, finger_edge)))
    c_pv = _simp(inten.c_A.subs(PAPER_VALUES))
    j_pv = _simp(jam.subs(PAPER_VALUES))
    cell = _fs_cell(c_pv, j_pv, det_q.subs(PAPER_VALUES))
    # "see each other": cone at the finger (edges n3 +- mu t3) and at palm-left (edges (+-mu, 1))
    n3 = (ALPHA / GAMMA, -X / GAMMA)
    t3 = (n3[1], -n3[0])
    finger_cone = ((n3[0] + MU * t3[0], n3[1] + MU * t3[1]),
                   (n3[0] - MU * t3[0], n3[1] - MU * t3[1]))
    a, b = cone_coefficients((0, -ALPHA), *finger_cone)  # palm-left -> finger direction negated
    see_x = _threshold(a, b)
    # Omata's equivalent cone: apex where the outer edges of the palm cones meet
    s = sp.Symbol("_s")
    apex_s = sp.solve(sp.Eq(X - MU * s, X + BETA + MU * s), s)[0]
    apex = (sp.simplify(X - MU * apex_s), sp.simplify(apex_s))
    a2, b2 = cone_coefficients((apex[0] - X, apex[1] - ALPHA), *finger_cone)
    omata_x = _threshold(a2, b2)
    # general cell: on x < x* (D < 0) c_3 > 0 and every jamming entry < 0; c_1 > 0 iff x > x_c1,
    # c_2 > 0 iff x < x_c2, and x_c2 - x* = alpha^2 (1 + mu^2) / (2 (alpha mu + beta)) > 0
    roots = tuple(sp.solve(sp.numer(sp.together(e)), X) for e in inten.c_A)
    x_c1, x_star = sp.simplify(roots[0][0]), singular[0]
    general = sp.Interval.open(sp.Max(0, x_c1), x_star)
    return BlockFingerDerivation(
        c_roots=roots, fs_cell_general=general,
        W_n=_simp(S.W_n), W_t=_simp(S.W_t), J_n=_simp(S.J_n), J_t=_simp(S.J_t),
        W_Amu=_simp(fm.W_Amu), J_Amu=_simp(fm.J_Amu), W_z=_simp(fm.W_z), J_z=_simp(fm.J_z),
        minus_g_obj=_simp(-S.g_obj), f_geo=f_geo, sliding_velocity=vel, det_W_n=det_wn,
        det_W_Amu=det_q, singular_x=singular, parallel_edges=parallel, c_A=inten.c_A,
        jamming=jam, c_A_paper_values=c_pv, jamming_paper_values=j_pv,
        fs_cell_paper_values=cell, see_each_other_x=see_x, omata_apex=apex, omata_x=omata_x,
    )


def _threshold(a: sp.Expr, b: sp.Expr) -> sp.Expr:
    """The x where the first of the cone coefficients a, b crosses zero (x > 0)."""
    roots = []
    for e in (a, b):
        roots += [r for r in sp.solve(sp.numer(sp.together(e)), X) if r.is_positive is not False]
    roots = [sp.simplify(r) for r in roots]
    return roots[0] if len(roots) == 1 else sp.Tuple(*roots)


def _fs_cell(c: sp.Matrix, jam: sp.Matrix, det: sp.Expr) -> sp.Set:
    """{x > 0 : det != 0, c_A > 0, every jamming entry <= 0} for the paper's values, mg > 0.

    One jamming row, no c_y: (39)-(40) is infeasible iff no entry is positive (Cor. 2, exact
    for one row)."""
    xr = sp.Symbol("xr", real=True)
    cell = sp.Interval.open(0, sp.oo)
    for e in list(c):
        e = sp.simplify(e.subs(MG, 1)).subs(X, xr)
        cell &= sp.solve_univariate_inequality(e > 0, xr, relational=False)
    for e in list(jam):
        e = sp.simplify(e).subs(X, xr)
        cell &= sp.solve_univariate_inequality(e <= 0, xr, relational=False)
    cell -= sp.FiniteSet(*[r for r in sp.solve(det.subs(X, xr), xr)])
    return cell


def paper_equations() -> dict[str, Any]:
    """Eq. (41)-(44) of the FS-cell paper, transcribed *for comparison only* (never used to
    build anything). theta-dependent entries in terms of sin/cos(theta); gamma = sqrt(x^2+a^2).
    """
    s, c, g, m = sp.sin(THETA), sp.cos(THETA), GAMMA, MU
    h = sp.Rational(3, 2)
    x = X
    return {
        "W_n": sp.Matrix([[0, 0, s], [1, 1, -c], [x, x + BETA, g]]),
        "J_n": sp.Matrix([[0], [0], [-g]]),
        "W_t": sp.Matrix([[-1, -1, c], [0, 0, s], [0, 0, 0]]),
        "J_t": sp.Matrix([[0], [0], [0]]),
        "W_Amu": sp.Matrix([[-m, -m, s - m * c], [1, 1, -c - m * s], [x, x + BETA, -g]]),
        "J_Amu": sp.Matrix([[0], [0], [-g]]),
        "W_z": sp.Matrix([[m, m, s + m * c], [1, 1, -c + m * s], [x, x + BETA, -g]]),
        "J_z": sp.Matrix([[0], [0], [-g]]),
        "minus_g_obj": sp.Matrix([0, MG, (x + BETA / 2) * MG]),
        "c_A": sp.Matrix([-(MG * (3 + x) / 4) / (2 * x - h),
                          -(5 * MG * (1 - x) / 4) / (2 * x - h),
                          -(MG * sp.sqrt(x**2 + 1)) / (2 * x - h)]),
        "jamming": sp.Matrix([[2 * (x**2 + 1) / (2 * x - h), 2 * (x**2 + 1) / (2 * x - h),
                               sp.sqrt(x**2 + 1)
                               - (2 * x - sp.Rational(5, 2)) * sp.sqrt(x**2 + 1) / (2 * x - h)]]),
        "singular_x": sp.Rational(3, 4),
        "fs_cell": sp.Interval.open(0, sp.Rational(3, 4)),
        "see_each_other_x": sp.Integer(2),
        "omata_apex_depth": sp.Integer(2),
        "omata_x": sp.Integer(1),
    }


@dataclass(frozen=True)
class PaperComparison:
    """One claim of the paper vs the derivation."""

    item: str
    paper: str
    derived: str
    agrees: bool
    remark: str = ""

    def to_dict(self) -> dict[str, Any]:
        return {"item": self.item, "paper": self.paper, "derived": self.derived,
                "agrees": self.agrees, "remark": self.remark}


def _mat_equal(a: sp.Matrix, b: sp.Matrix) -> bool:
    return a.shape == b.shape and all(sp.simplify(u - v) == 0 for u, v in zip(a, b, strict=True))


def compare_with_paper() -> tuple[PaperComparison, ...]:
    """Every checkable item of eq. (41)-(44) and of the example's text, derived vs paper."""
    D = derive_block_finger()
    P = paper_equations()
    out = []

    def el(m: Any) -> Any:
        return sp.ImmutableMatrix(m).subs(_ELIMINATE).applyfunc(sp.simplify)

    for key in ("W_n", "J_n", "W_t", "J_t", "W_Amu", "J_Amu", "W_z", "J_z", "minus_g_obj"):
        ours, theirs = getattr(D, key), el(P[key])
        agree = _mat_equal(ours, theirs)
        remark = ""
        if not agree and key == "W_t" and _mat_equal(ours, -theirs):
            remark = ("sign convention only: the paper's tangent is (-n_y, n_x), ours "
                      "(n_y, -n_x); with the sliding direction's sign flipped too, W_Amu agrees")
        elif not agree and key == "W_n":
            diff = (ours - theirs).applyfunc(sp.simplify)
            where = [(i, j) for i in range(3) for j in range(3) if diff[i, j] != 0]
            remark = (f"differs in {where}: the finger's normal moment is (p3 x n3) = -gamma "
                      "(as in the paper's own W_Amu, Z_I and J_n), the paper's W_n prints +gamma")
        out.append(PaperComparison(f"eq. (41)-(42) {key}", str(theirs.tolist()),
                                   str(ours.tolist()), agree, remark))
    for key, ours in (("c_A", D.c_A_paper_values), ("jamming", D.jamming_paper_values)):
        theirs = P[key].reshape(*ours.shape)
        agree = _mat_equal(ours, theirs)
        remark = ""
        if not agree:
            ratio = [sp.simplify(u / v) for u, v in zip(ours, theirs, strict=True)]
            remark = f"entry-wise ratio derived/paper = {ratio}"
        eqn = "(43)" if key == "c_A" else "(44)"
        out.append(PaperComparison(f"eq. {eqn} {key} (mu=1/2, alpha=1, beta=2)",
                                   str(list(theirs)), str(list(ours)), agree, remark))
    sing = [sp.nsimplify(r.subs(PAPER_VALUES)) for r in D.singular_x]
    out.append(PaperComparison("W_Amu singular at x = 3/4", "3/4", str(sing),
                               sing == [P["singular_x"]], f"general: x = {list(D.singular_x)}"))
    limit = sp.limit(D.det_W_n, X, sp.oo)
    out.append(PaperComparison("W_A (= W_n) singular only as x -> oo", "x = oo",
                               f"det W_n = {D.det_W_n}, limit {limit}",
                               bool(limit == 0 and sp.solve(D.det_W_n, X) == [])))
    out.append(PaperComparison("FS-cell", str(P["fs_cell"]), str(D.fs_cell_paper_values),
                               D.fs_cell_paper_values == P["fs_cell"]))
    par = [sp.nsimplify(r) for r in sp.solve(D.parallel_edges.subs(PAPER_VALUES), X)]
    out.append(PaperComparison("active cone edges parallel at x = 3/4", "3/4", str(par),
                               par == [sp.Rational(3, 4)],
                               f"palm x finger active edge = {D.parallel_edges}"))
    see = sp.nsimplify(sp.sympify(D.see_each_other_x).subs(PAPER_VALUES))
    out.append(PaperComparison("finger & palm-left cones first see each other beyond", "2.0",
                               str(see), see == 2, f"general: x > {D.see_each_other_x}"))
    depth = sp.simplify(-D.omata_apex[1].subs(PAPER_VALUES))
    out.append(PaperComparison("Omata's apex depth below the bottom's centre", "2",
                               str(depth), depth == 2 and
                               sp.simplify(D.omata_apex[0] - X - BETA / 2) == 0,
                               f"apex = {D.omata_apex}"))
    om = sp.nsimplify(sp.simplify(sp.sympify(D.omata_x).subs(PAPER_VALUES)))
    out.append(PaperComparison("Omata's cone & finger cone see each other beyond", "1.0",
                               str(om), om == 1, f"general: x > {D.omata_x}"))
    return tuple(out)


def main() -> int:  # pragma: no cover - the notes' regeneration command
    D = derive_block_finger()
    print("# derivation (fscells.block_finger_symbolic.main)")
    print(json.dumps(D.to_dict(), indent=1))
    print("# comparison with the paper")
    for c in compare_with_paper():
        print(json.dumps(c.to_dict()))
    print("# lambdified route vs eq. (43)-(44) (mu=0.5, alpha=1, beta=2, mg=1)")
    lf = block_finger_lambdified()
    P = paper_equations()
    f43 = sp.lambdify(X, list(P["c_A"].subs(MG, 1)), "math")
    f44 = sp.lambdify(X, list(P["jamming"]), "math")
    for xv in (0.25, 0.5, 0.7, 1.0, 1.5, 2.5):
        v = lf.classify(xv, 1.0, 2.0, 0.5, 1.0)
        print(json.dumps({
            "x": xv,
            "c_A": [round(float(c), 6) for c in lf.contact_forces(xv, 1.0, 2.0, 0.5, 1.0)],
            "c_A (43)": [round(c, 6) for c in f43(xv)],
            "M": [round(float(m), 6) for m in lf.jamming_matrix(xv, 1.0, 2.0, 0.5, 1.0)[0]],
            "M (44)": [round(m, 6) for m in f44(xv)],
            "first_order_stable": bool(v.first_order_stable),
            "jamming_possible": bool(v.jamming_possible)}))
    print("# C-functions in (x, theta), paper's mu, alpha, beta; u = tan(theta/2)")
    from .cfunctions import physical_cfunctions, polynomial_sign_form

    S = block_finger_configuration_system().subs(PAPER_VALUES)
    cf = physical_cfunctions(S)
    u = sp.Symbol("u", real=True)
    rows = {"f_geo": X * sp.sin(THETA) - ALPHA * sp.cos(THETA), "det Q_I": cf.det}
    rows.update({f"h_phy[{n}]": e for n, e in zip(cf.maintained, cf.h_phy, strict=True)})
    rows.update({f"f_phy2[{n}]": e for n, e in zip(cf.position_joints, cf.f_phy2, strict=True)})
    for name, e in rows.items():
        poly = polynomial_sign_form(e.subs(ALPHA, 1), [THETA], [u])[0]
        print(json.dumps({"function": name, "trig": str(e),
                          "sign polynomial": str(sp.factor(poly))}))
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())

r"""Symbolic route: c_A (Thm. 1 / eq. (13), eq. (29)) and the jamming matrix (eq. (39)) in sympy.

A :class:`SymbolicSystem` holds the matrices of Sec. 2.3-2.4 of the FS-cell paper as sympy
expressions in a few parameters (configuration variables, friction coefficients, weights, ...).
The derivations below are the paper's, redone in code; :func:`lambdify_fscell` turns them into
vectorized numpy functions that classify many parameter values at once.

Conventions (those of the paper, Sec. 2.3-2.4)
-----------------------------------------------
* ``W_n, W_t, W_o`` are ``(d, n_c)`` (``d = 3`` planar: ``(f_x, f_y, m_z)``; ``d = 6`` spatial),
  columns the unit wrenches of the contact frames (``n`` inward to the object). Any moment
  reference point may be used, as long as ``g_obj`` uses the same one: ``c_A`` and the jamming
  matrix are invariant under the change of reference point (a row operation on every wrench).
* ``J_n, J_t, J_o`` are ``(n_c, n_theta)``; ``W_A^T qdot - J_A thetadot = 0`` is eq. (4), so
  ``w^T qdot - j thetadot`` is the velocity of the object relative to the manipulator.
* Equilibrium (6)-(7): ``W_n c_n + W_t c_t + W_o c_o = -g_obj`` and
  ``J_n^T c_n + J_t^T c_t + J_o^T c_o = tau - g_man``.
* A sliding contact carries the unit sliding direction ``s = (s_t, s_o)`` of the object relative
  to the manipulator in its (t, o) frame; eq. (27)-(28) give the friction ``-mu c_n s``, so its
  column of ``W_Amu`` is :math:`w_n - \mu (s_t w_t + s_o w_o)` (the "x" edge of Fig. 3), the
  opposite cone edge :math:`w_z = w_n + \mu (s_t w_t + s_o w_o)` and the tangent
  :math:`w_y = -s_o w_t + s_t w_o` (spatial only); the same combinations of the Jacobian rows
  give ``J_Amu``, ``J_z``, ``J_y``. Like eq. (41), the cone-edge columns are *not* normalized.
* A rolling contact contributes all its components ``(c_n, c_t[, c_o])``.

With the effort-controlled joints :math:`I` (selection :math:`E_Q`) and the position-controlled
joints :math:`II`,

.. math::

    Q_I = \begin{bmatrix} W_{A\mu} \\ E_Q J_{A\mu}^T \end{bmatrix},\quad
    g_I = \begin{bmatrix} -g_{obj} \\ \tau_I - g_{man,I} \end{bmatrix},\quad
    c_A = \frac{\operatorname{Adj}(Q_I)\, g_I}{\det Q_I},\quad
    \tau_{II} = g_{man,II} + Q_{II} c_A,

which is eq. (13)-(14) when every contact is frictionless (then ``W_Amu = W_n``). The jamming
matrix (39) is

.. math::

    M_J = X E_J \left[(Y_{II} - Q_{II} Q_I^{-1} Y_I)\;\; (Z_{II} - Q_{II} Q_I^{-1} Z_I)\right],

with :math:`X = \mathrm{diag}(\operatorname{sgn} e_{II})` the sign of the joint errors after a jam,
i.e. the sign of the *planned* velocities of the jammed joints (a jam stops the motion, so the
error planned - actual has the sign of the planned velocity, as in the example's ``X = -1``), and
:math:`E_J` selecting the position-controlled joints with a non-zero planned velocity. (The
numeric route, :func:`fscells.jamming.jammed_joints`, refines this with the feasible motion
closest to the plan after the conversion; the two agree whenever the conversion stops every
planned joint, as in the example and in generic spatial systems with ``3 n_R + n_S = 6 + k``.)
In the plane ``c_y = 0`` by definition and only the ``Z`` block is kept.

Jamming is possible iff :math:`M_J [c_y; c_z] > 0` (strictly, row-wise) with :math:`c_z \ge 0` is
feasible (Thm. 2). The system is homogeneous, so the strict inequality is handled exactly by
asking for :math:`M_J c \ge 1` instead (any strict solution scaled up is one). Without jammed
joints (no rows) (39) is vacuous, hence feasible (nothing opposes a conversion to rolling), as in
:mod:`fscells.jamming`; without sliding contacts (no columns) nothing can convert.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, replace
from functools import cached_property
from typing import Any

import numpy as np
import sympy as sp

from quasistatic.errors import InputError

__all__ = [
    "SymbolicContact",
    "SymbolicSystem",
    "FrictionMatrices",
    "SymbolicIntensities",
    "LambdifiedFSCell",
    "FSCellClassification",
    "friction_matrices",
    "applicable_kinematics",
    "applicable_intensities",
    "symbolic_jamming_matrix",
    "sliding_velocities",
    "with_sliding_from_velocity",
    "lambdify_fscell",
    "jamming_feasible",
    "INTERACTIONS",
    "SINGULAR_TOL",
    "POSITIVE_TOL",
    "JAM_TOL",
]

#: Interactions a maintained contact may have (breaking contacts are not part of a system here;
#: :mod:`fscells.cfunctions` handles the "about to break" ones through eq. (16)).
INTERACTIONS = ("rolling", "sliding")

#: |det Q_I| below this fraction of Hadamard's bound prod_j |col_j| counts as singular: relative,
#: so that it does not depend on the units of forces and lengths; 1e-9 is far above the rounding
#: error of a lambdified 6x6 determinant (~1e-15) and far below any configuration we classify.
SINGULAR_TOL = 1e-9

#: c_i counts as strictly positive when c_i > POSITIVE_TOL * max_j |c_j| (relative, unit-free);
#: rounding in the lambdified rational functions is ~1e-15 relative.
POSITIVE_TOL = 1e-9

#: A jamming-matrix entry counts as positive when it exceeds JAM_TOL * max |entry| (relative,
#: unit-free). The entries are lambdified rational functions, exact to ~1e-15 relative, so 1e-9
#: only treats round-off around an exactly zero entry as zero. (Not the numeric route's
#: ``fscells.jamming.JAM_TOL``, which bounds the slack of an interior-point LP.)
JAM_TOL = 1e-9


def _matrix(
    value: Any, field_name: str, shape: tuple[int | None, int | None]
) -> sp.ImmutableMatrix:
    try:
        m = sp.ImmutableMatrix(value)
    except (TypeError, ValueError, sp.SympifyError) as exc:
        raise InputError(field_name, value, "a matrix of sympy expressions") from exc
    rows, cols = shape
    if (rows is not None and m.rows != rows) or (cols is not None and m.cols != cols):
        want = f"shape ({'*' if rows is None else rows}, {'*' if cols is None else cols})"
        raise InputError(field_name, m.shape, want)
    return m


@dataclass(frozen=True)
class SymbolicContact:
    """One maintained contact.

    ``slide`` is the unit sliding direction ``(s_t, s_o)`` of the object relative to the
    manipulator in the contact's (t, o) frame (planar: ``(+-1, 0)``); ``None`` for rolling
    contacts, and for sliding ones not yet known (see :func:`with_sliding_from_velocity`).
    """

    name: str
    interaction: str = "sliding"
    mu: Any = 0
    slide: tuple[Any, Any] | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise InputError("contact.name", self.name, "a non-empty string")
        if self.interaction not in INTERACTIONS:
            raise InputError(f"contacts[{self.name}].interaction", self.interaction,
                             " or ".join(INTERACTIONS))
        mu = sp.sympify(self.mu)
        if mu.is_number and (not mu.is_real or bool(mu < 0)):
            raise InputError(f"contacts[{self.name}].mu", self.mu, "a friction coefficient >= 0")
        object.__setattr__(self, "mu", mu)
        if self.slide is not None:
            if len(self.slide) != 2:
                raise InputError(f"contacts[{self.name}].slide", self.slide, "(s_t, s_o)")
            object.__setattr__(self, "slide", tuple(sp.sympify(s) for s in self.slide))


@dataclass(frozen=True)
class SymbolicSystem:
    r"""Matrices of Sec. 2.3-2.4 as sympy expressions (see the module docstring for conventions).

    ``parameters`` fixes the argument order of the lambdified functions; ``planned`` holds the
    sign (or a sign expression) of the planned velocity of every joint (empty: all 0; ignored for
    effort-controlled joints); ``tau`` the effort symbols of the effort-controlled joints
    (default ``tau_<joint name>``). ``W_o``/``J_o`` may be omitted in the plane.
    """

    dimension: int
    W_n: Any
    W_t: Any
    J_n: Any
    J_t: Any
    g_obj: Any
    contacts: tuple[SymbolicContact, ...]
    joints: tuple[str, ...]
    parameters: tuple[sp.Symbol, ...]
    W_o: Any = None
    J_o: Any = None
    g_man: Any = None
    effort_joints: tuple[str, ...] = ()
    planned: tuple[Any, ...] = ()
    tau: tuple[sp.Symbol, ...] = ()

    def __post_init__(self) -> None:
        if self.dimension not in (2, 3):
            raise InputError("dimension", self.dimension, "2 (planar) or 3 (spatial)")
        d = 3 if self.dimension == 2 else 6
        contacts = tuple(self.contacts)
        joints = tuple(self.joints)
        nc, nt = len(contacts), len(joints)
        if nc == 0:
            raise InputError("contacts", contacts, "at least one contact")
        names = [c.name for c in contacts]
        if len(set(names)) != nc:
            raise InputError("contacts", names, "distinct contact names")
        if len(set(joints)) != nt:
            raise InputError("joints", joints, "distinct joint names")
        object.__setattr__(self, "contacts", contacts)
        object.__setattr__(self, "joints", joints)
        zeros_w, zeros_j = sp.zeros(d, nc), sp.zeros(nc, nt)
        object.__setattr__(self, "W_n", _matrix(self.W_n, "W_n", (d, nc)))
        object.__setattr__(self, "W_t", _matrix(self.W_t, "W_t", (d, nc)))
        wo = zeros_w if self.W_o is None else self.W_o
        jo = zeros_j if self.J_o is None else self.J_o
        if self.dimension == 3 and (self.W_o is None or self.J_o is None):
            raise InputError("W_o", None, "W_o and J_o for a spatial system")
        object.__setattr__(self, "W_o", _matrix(wo, "W_o", (d, nc)))
        object.__setattr__(self, "J_n", _matrix(self.J_n if nt else zeros_j, "J_n", (nc, nt)))
        object.__setattr__(self, "J_t", _matrix(self.J_t if nt else zeros_j, "J_t", (nc, nt)))
        object.__setattr__(self, "J_o", _matrix(jo if nt else zeros_j, "J_o", (nc, nt)))
        object.__setattr__(self, "g_obj", _matrix(self.g_obj, "g_obj", (d, 1)))
        gm = sp.zeros(nt, 1) if self.g_man is None else self.g_man
        object.__setattr__(self, "g_man", _matrix(gm, "g_man", (nt, 1)))
        for j in self.effort_joints:
            if j not in joints:
                raise InputError("effort_joints", j, f"one of the joint names {list(joints)}")
        object.__setattr__(self, "effort_joints", tuple(self.effort_joints))
        planned = (0,) * nt if not self.planned else tuple(self.planned)
        if len(planned) != nt:
            raise InputError("planned", planned, f"{nt} planned-velocity signs (one per joint)")
        object.__setattr__(self, "planned", tuple(sp.sympify(p) for p in planned))
        tau = tuple(self.tau)
        if not tau:
            tau = tuple(sp.Symbol(f"tau_{j}", real=True) for j in self.effort_joints)
        if len(tau) != len(self.effort_joints):
            raise InputError("tau", tau, "one effort symbol per effort-controlled joint")
        object.__setattr__(self, "tau", tuple(tau))
        params = tuple(self.parameters)
        if not all(isinstance(p, sp.Symbol) for p in params):
            raise InputError("parameters", params, "a tuple of sympy Symbols")
        object.__setattr__(self, "parameters", params)
        for c in contacts:
            if c.interaction == "rolling" and c.mu == 0:
                raise InputError(f"contacts[{c.name}].interaction", "rolling",
                                 "sliding for a frictionless contact (mu = 0 cannot roll)")
            if self.dimension == 2 and c.slide is not None and c.slide[1] != 0:
                raise InputError(f"contacts[{c.name}].slide", c.slide, "(+-1, 0) in the plane")

    # -- small helpers -------------------------------------------------------------------
    @property
    def d(self) -> int:
        """Number of object velocity components (3 planar, 6 spatial)."""
        return 3 if self.dimension == 2 else 6

    @property
    def effort_index(self) -> tuple[int, ...]:
        return tuple(self.joints.index(j) for j in self.effort_joints)

    @property
    def position_index(self) -> tuple[int, ...]:
        eff = set(self.effort_index)
        return tuple(k for k in range(len(self.joints)) if k not in eff)

    @property
    def arguments(self) -> tuple[sp.Symbol, ...]:
        """Argument order of the lambdified functions: parameters, then the free efforts."""
        extra = tuple(t for t in self.tau if isinstance(t, sp.Symbol) and t not in self.parameters)
        return self.parameters + extra

    @property
    def frictionless(self) -> bool:
        return all(c.mu == 0 for c in self.contacts)

    def subs(self, values: Mapping[Any, Any]) -> SymbolicSystem:
        """The system with some symbols replaced (e.g. the paper's mu = 1/2, alpha = 1)."""
        keep = tuple(p for p in self.parameters if p not in values)

        def s(m: Any) -> Any:
            return m.subs(values)

        contacts = tuple(
            replace(c, mu=c.mu.subs(values),
                    slide=None if c.slide is None else tuple(v.subs(values) for v in c.slide))
            for c in self.contacts
        )
        return replace(self, W_n=s(self.W_n), W_t=s(self.W_t), W_o=s(self.W_o), J_n=s(self.J_n),
                       J_t=s(self.J_t), J_o=s(self.J_o), g_obj=s(self.g_obj),
                       g_man=s(self.g_man), contacts=contacts, parameters=keep,
                       planned=tuple(p.subs(values) for p in self.planned))


@dataclass(frozen=True)
class FrictionMatrices:
    """The applicable matrices of Sec. 5 (eq. (27)-(29), (33)): columns per applicable intensity.

    ``labels`` names each column of ``W_Amu`` ("<contact>.n", "<contact>.t", ...); ``Y``/``Z``
    columns follow the sliding contacts in order (``sliding``).
    """

    W_Amu: sp.ImmutableMatrix
    J_Amu: sp.ImmutableMatrix
    W_y: sp.ImmutableMatrix
    J_y: sp.ImmutableMatrix
    W_z: sp.ImmutableMatrix
    J_z: sp.ImmutableMatrix
    labels: tuple[str, ...]
    sliding: tuple[str, ...]


def friction_matrices(system: SymbolicSystem) -> FrictionMatrices:
    r"""``W_Amu, J_Amu`` (eq. (29)) and the jamming wrenches ``w_y, w_z`` (eq. (33)).

    For a sliding contact with direction :math:`s=(s_t,s_o)`:
    :math:`w_{A\mu} = w_n - \mu(s_t w_t + s_o w_o)`, :math:`w_z = w_n + \mu(s_t w_t + s_o w_o)`,
    :math:`w_y = -s_o w_t + s_t w_o`; the Jacobian columns (rows of ``J``) alike. Frictionless
    contacts (``mu = 0``) need no direction.
    """
    S = system
    wa, ja, wy, jy, wz, jz, labels, sliding = [], [], [], [], [], [], [], []
    for i, c in enumerate(S.contacts):
        wn, wt, wo = S.W_n[:, i], S.W_t[:, i], S.W_o[:, i]
        jn, jt, jo = S.J_n[i, :].T, S.J_t[i, :].T, S.J_o[i, :].T
        if c.interaction == "rolling":
            parts = [(wn, jn, "n"), (wt, jt, "t")]
            if S.dimension == 3:
                parts.append((wo, jo, "o"))
            for w, j, lab in parts:
                wa.append(w)
                ja.append(j)
                labels.append(f"{c.name}.{lab}")
            continue
        if c.slide is None:
            if c.mu != 0:
                raise InputError(f"contacts[{c.name}].slide", None,
                                 "a sliding direction (s_t, s_o) for a frictional sliding contact")
            st, so = sp.Integer(1), sp.Integer(0)
        else:
            st, so = c.slide
        ws, js = st * wt + so * wo, st * jt + so * jo
        wa.append(wn - c.mu * ws)
        ja.append(jn - c.mu * js)
        wz.append(wn + c.mu * ws)
        jz.append(jn + c.mu * js)
        wy.append(-so * wt + st * wo)
        jy.append(-so * jt + st * jo)
        labels.append(f"{c.name}.n")
        sliding.append(c.name)
    nt = len(S.joints)

    def cols(vs: list, rows: int) -> sp.ImmutableMatrix:
        return sp.ImmutableMatrix.hstack(*vs) if vs else sp.ImmutableMatrix.zeros(rows, 0)

    return FrictionMatrices(
        W_Amu=cols(wa, S.d), J_Amu=cols(ja, nt).T, W_y=cols(wy, S.d), J_y=cols(jy, nt).T,
        W_z=cols(wz, S.d), J_z=cols(jz, nt).T, labels=tuple(labels), sliding=tuple(sliding),
    )


def applicable_kinematics(system: SymbolicSystem) -> tuple[sp.ImmutableMatrix, sp.ImmutableMatrix]:
    """``(W_A, J_A)`` of eq. (4): the normal column of every contact, plus t (and o) if rolling.

    ``W_A`` is ``(d, n_A)``; ``J_A`` is ``(n_A, n_theta)`` (so eq. (4) reads
    ``W_A^T qdot - J_A thetadot = 0``).
    """
    S = system
    ws, js = [], []
    for i, c in enumerate(S.contacts):
        ws.append(S.W_n[:, i])
        js.append(S.J_n[i, :])
        if c.interaction == "rolling":
            ws.append(S.W_t[:, i])
            js.append(S.J_t[i, :])
            if S.dimension == 3:
                ws.append(S.W_o[:, i])
                js.append(S.J_o[i, :])
    return sp.ImmutableMatrix.hstack(*ws), sp.ImmutableMatrix.vstack(*js)


def _simplify(expr: sp.Expr, how: str) -> sp.Expr:
    if how == "none":
        return expr
    if how == "cancel":
        return sp.cancel(sp.together(expr))
    return sp.simplify(expr)


@dataclass(frozen=True)
class SymbolicIntensities:
    r"""c_A of eq. (13)/(29) as ``numerator / det``: ``c_A = numerator / det``.

    ``Q_I`` is the square matrix of eq. (31) (``P_I^T`` of eq. (13) in the frictionless case, up
    to the sign of its effort rows, see notes/fscells-block-finger.md), ``Q_II`` the rows of the
    position-controlled joints, ``tau_II`` eq. (14).
    """

    Q_I: sp.ImmutableMatrix
    Q_II: sp.ImmutableMatrix
    g_I: sp.ImmutableMatrix
    det: sp.Expr
    numerator: sp.ImmutableMatrix
    c_A: sp.ImmutableMatrix
    tau_II: sp.ImmutableMatrix
    labels: tuple[str, ...]


def _split(system: SymbolicSystem, W: sp.Matrix, J: sp.Matrix) -> tuple[sp.Matrix, sp.Matrix]:
    """Stack ``[W; E_Q J^T]`` (rows of the effort joints) and ``E_II J^T`` (the others)."""
    JT = J.T
    top = sp.Matrix.vstack(sp.Matrix(W), *[JT[k, :] for k in system.effort_index])
    pos = system.position_index
    bottom = sp.Matrix.vstack(*[JT[k, :] for k in pos]) if pos else sp.zeros(0, W.cols)
    return top, bottom


def applicable_intensities(system: SymbolicSystem, simplify: str = "simplify"
                           ) -> SymbolicIntensities:
    r"""Applicable wrench intensities :math:`c_A = \operatorname{Adj}(Q_I) g_I / \det Q_I`.

    Frictionless systems give eq. (13) (``W_Amu = W_n``); frictional ones eq. (29)-(31).
    ``simplify`` is "simplify" (sympy.simplify on every entry), "cancel" (rational cancel only,
    fast) or "none". Raises InputError when ``Q_I`` is not square (Cor. 1 / Cor. 3 counts).
    """
    S = system
    fm = friction_matrices(S)
    Q_I, Q_II = _split(S, fm.W_Amu, fm.J_Amu)
    if Q_I.rows != Q_I.cols:
        raise InputError(
            "effort_joints", S.effort_joints,
            f"{Q_I.cols - S.d} effort-controlled joints: there are {Q_I.cols} applicable "
            f"intensities and {S.d} object equations (Q_I must be square)",
        )
    eff = S.effort_index
    g_I = sp.Matrix.vstack(-sp.Matrix(S.g_obj),
                           *[sp.Matrix([[S.tau[n] - S.g_man[k]]]) for n, k in enumerate(eff)])
    det = _simplify(Q_I.det(method="berkowitz"), simplify)
    num = Q_I.adjugate(method="berkowitz") * g_I
    num = sp.ImmutableMatrix([_simplify(e, simplify) for e in num])
    c_A = sp.ImmutableMatrix([_simplify(e / det, simplify) for e in num])
    gII = sp.Matrix([S.g_man[k] for k in S.position_index]) if S.position_index else sp.zeros(0, 1)
    tau_II = sp.ImmutableMatrix([_simplify(e, simplify) for e in gII + Q_II * c_A])
    return SymbolicIntensities(Q_I=sp.ImmutableMatrix(Q_I), Q_II=sp.ImmutableMatrix(Q_II),
                               g_I=sp.ImmutableMatrix(g_I), det=det, numerator=num, c_A=c_A,
                               tau_II=tau_II, labels=fm.labels)


def _jam_parts(system: SymbolicSystem) -> tuple[sp.Matrix, list[int], int]:
    """Unsimplified jamming matrix, the jammed joint indices, and the number of c_y columns."""
    S = system
    fm = friction_matrices(S)
    Q_I, Q_II = _split(S, fm.W_Amu, fm.J_Amu)
    Z_I, Z_II = _split(S, fm.W_z, fm.J_z)
    blocks_I, blocks_II = [Z_I], [Z_II]
    n_free = 0
    if S.dimension == 3:
        Y_I, Y_II = _split(S, fm.W_y, fm.J_y)
        blocks_I, blocks_II = [Y_I, Z_I], [Y_II, Z_II]
        n_free = Y_I.cols
    R_I = sp.Matrix.hstack(*blocks_I)
    R_II = sp.Matrix.hstack(*blocks_II)
    pos = S.position_index
    jammed = [r for r, k in enumerate(pos) if S.planned[k] != 0]
    if Q_I.rows != Q_I.cols:
        raise InputError("effort_joints", S.effort_joints, "a square Q_I (see c_A)")
    if Q_I.rows:  # Q_I^{-1} R_I = Adj(Q_I) R_I / det Q_I: no pivoting on symbolic entries
        det = Q_I.det(method="berkowitz")
        full = (R_II * det - Q_II * (Q_I.adjugate(method="berkowitz") * R_I)) / det
    else:
        full = R_II - Q_II * R_I
    X = [sp.sign(S.planned[pos[r]]) for r in jammed]
    rows = [full[r, :] * X[n] for n, r in enumerate(jammed)]
    M = sp.Matrix.vstack(*rows) if rows else sp.zeros(0, R_I.cols)
    return M, [pos[r] for r in jammed], n_free


def symbolic_jamming_matrix(system: SymbolicSystem, simplify: str = "simplify"
                            ) -> tuple[sp.ImmutableMatrix, tuple[str, ...], int]:
    r"""The jamming matrix (39), its row joints (the jammed ones), and its number of c_y columns.

    Rows: the position-controlled joints with a non-zero planned velocity (``E_J``), each
    multiplied by the sign of its planned velocity (``X``). Columns: ``c_y`` of every sliding
    contact (spatial only) then ``c_z`` of every sliding contact.
    """
    M, jammed, n_free = _jam_parts(system)
    M = sp.ImmutableMatrix(M.rows, M.cols, [_simplify(e, simplify) for e in M])
    return M, tuple(system.joints[k] for k in jammed), n_free


def sliding_velocities(system: SymbolicSystem, theta_dot: Sequence[Any],
                       simplify: str = "simplify") -> dict[str, tuple[sp.Expr, sp.Expr]]:
    r"""Relative sliding velocities :math:`(v_t, v_o)` of the sliding contacts from eq. (4).

    ``theta_dot`` holds the planned velocities of the position-controlled joints (in joint
    order, one per position-controlled joint). Solves
    :math:`[W_A^T\; -J_A E_P^T] [\dot q; \dot\theta_I] = J_A E_{II}^T \dot\theta_{II}` (eq. (11)),
    then :math:`v_t = w_t^T \dot q - j_t \dot\theta` (and ``v_o``) as below eq. (28).
    """
    S = system
    pos, eff = S.position_index, S.effort_index
    if len(theta_dot) != len(pos):
        raise InputError("theta_dot", theta_dot,
                         f"{len(pos)} planned velocities (the position-controlled joints)")
    W_A, J_A = applicable_kinematics(S)
    P_I = sp.Matrix.hstack(sp.Matrix(W_A.T), *[-J_A[:, k] for k in eff])
    if P_I.rows != P_I.cols:
        raise InputError("effort_joints", S.effort_joints,
                         f"a square P_I: {P_I.rows} constraints for {P_I.cols} unknowns")
    rhs = sp.zeros(P_I.rows, 1)
    for n, k in enumerate(pos):
        rhs += J_A[:, k] * sp.sympify(theta_dot[n])
    sol = P_I.LUsolve(rhs)
    qdot = sol[: S.d, :]
    thetadot = sp.zeros(len(S.joints), 1)
    for n, k in enumerate(pos):
        thetadot[k] = sp.sympify(theta_dot[n])
    for n, k in enumerate(eff):
        thetadot[k] = sol[S.d + n]
    out = {}
    for i, c in enumerate(S.contacts):
        if c.interaction != "sliding":
            continue
        vt = (S.W_t[:, i].T * qdot)[0] - (S.J_t[i, :] * thetadot)[0]
        vo = (S.W_o[:, i].T * qdot)[0] - (S.J_o[i, :] * thetadot)[0]
        out[c.name] = (_simplify(vt, simplify), _simplify(vo, simplify))
    return out


def with_sliding_from_velocity(system: SymbolicSystem, theta_dot: Sequence[Any],
                               at: Mapping[Any, Any]) -> SymbolicSystem:
    r"""The system with the sliding directions of eq. (27)-(28) computed from ``theta_dot``.

    Planar: :math:`s_t = \operatorname{sgn} v_t` evaluated at the reference parameter values
    ``at`` (the sign is constant on a cell where :math:`v_t \ne 0`, which a caller can check on
    the symbolic :math:`v_t` of :func:`sliding_velocities`). Spatial: :math:`s = v/|v|`
    symbolically (its value at ``at`` must be non-zero). A zero relative velocity at ``at``
    (the contact does not slide) raises InputError.
    """
    vel = sliding_velocities(system, theta_dot, simplify="none")  # only evaluated at ``at``
    contacts = []
    for c in system.contacts:
        if c.name not in vel:
            contacts.append(c)
            continue
        vt, vo = vel[c.name]
        vt0, vo0 = float(vt.subs(at)), float(vo.subs(at))
        if np.hypot(vt0, vo0) == 0.0:
            raise InputError(f"contacts[{c.name}].slide", (vt0, vo0),
                             "a non-zero relative velocity at the reference point")
        if system.dimension == 2:
            slide = (sp.Integer(int(np.sign(vt0))), sp.Integer(0))
        else:
            norm = sp.sqrt(vt**2 + vo**2)
            slide = (vt / norm, vo / norm)
        contacts.append(replace(c, slide=slide))
    return replace(system, contacts=tuple(contacts))


# ---------------------------------------------------------------------------------------
# Lambdified route
# ---------------------------------------------------------------------------------------
def _vectorized(exprs: Sequence[sp.Expr], args: Sequence[sp.Symbol]
                ) -> Callable[..., np.ndarray]:
    """One numpy function returning ``(*broadcast(args).shape, len(exprs))``."""
    f = sp.lambdify(tuple(args), list(exprs), modules="numpy", cse=True)

    def call(*values: Any) -> np.ndarray:
        arrays = [np.asarray(v, dtype=float) for v in values]
        shape = np.broadcast_shapes(*(a.shape for a in arrays)) if arrays else ()
        with np.errstate(divide="ignore", invalid="ignore"):
            out = f(*arrays)
        cols = [np.broadcast_to(np.asarray(o, dtype=float), shape) for o in out]
        return np.stack(cols, axis=-1) if cols else np.zeros(shape + (0,))

    return call


@dataclass(frozen=True)
class FSCellClassification:
    """Vectorized FS-cell verdicts (arrays broadcast over the arguments).

    ``rank_ok``: P_I nonsingular (eq. (23)-(24)) and Q_I nonsingular (eq. (30)-(31)), both for
    the given effort-controlled joints (E_P = E_Q); ``forces_ok``: c_A > 0 (eq. (26); rolling
    contacts also need (25), checked on their (n, t, o) components); ``jamming_possible``:
    (39)-(40) feasible, and False where no sliding contact has friction (nothing can convert to
    rolling: Thm. 1 applies); ``first_order_stable``: all of it (Thm. 3, with the joints' control
    modes as given, i.e. E_P = E_Q).
    """

    rank_ok: np.ndarray
    forces_ok: np.ndarray
    jamming_possible: np.ndarray
    first_order_stable: np.ndarray

    def to_dict(self) -> dict[str, Any]:
        return {k: np.asarray(getattr(self, k)).tolist() for k in
                ("rank_ok", "forces_ok", "jamming_possible", "first_order_stable")}


def jamming_feasible(M: Any, n_free: int = 0) -> bool:
    r"""Is :math:`M [c_y; c_z] > 0` with :math:`c_z \ge 0` (``c_y`` = first ``n_free``) feasible?

    Strictness: the system is a cone, so it is feasible iff :math:`M c \ge 1` is (scale any
    strict solution). A row with every ``c_z`` entry <= 0 and no ``c_y`` entry makes it
    infeasible at once (Cor. 2, with the sign its proof needs: *nonpositive*); one row without
    ``c_y`` and a positive entry is feasible; otherwise :func:`fscells.jamming.jamming_lp` (the
    normalized LP on :func:`quasistatic.cone.solve_lp`) decides.

    >>> jamming_feasible([[-1.0, -2.0]]), jamming_feasible([[-1.0, 2.0]])
    (False, True)
    """
    A = np.asarray(M, dtype=float)
    if A.ndim != 2:
        raise InputError("jamming_matrix", A.shape, "a 2-D matrix")
    if A.shape[1] == 0:
        return False  # no sliding contact: nothing can convert to rolling
    if A.shape[0] == 0:
        return True  # no jammed joint: (39) is vacuous, nothing opposes the conversion
    scale = float(np.max(np.abs(A))) if A.size else 0.0
    if scale == 0.0:
        return False
    tol = JAM_TOL * scale
    Az = A[:, n_free:]
    if n_free == 0 and np.any(np.all(Az <= tol, axis=1)):
        return False
    if A.shape[0] == 1 and n_free == 0:
        return True
    from .jamming import jamming_lp  # the project's Theorem-2 LP (on quasistatic.cone)

    return jamming_lp(A, n_free).feasible


@dataclass(frozen=True)
class LambdifiedFSCell:
    r"""The symbolic route compiled to numpy: c_A, det Q_I and the jamming matrix.

    ``contact_forces(*args)`` has shape ``(..., n_A)`` (c_A in ``labels`` order),
    ``jamming_matrix(*args)`` ``(..., rows, cols)``, ``det(*args)`` and ``hadamard(*args)``
    ``(...)``; ``args`` in the order :attr:`arguments`.
    """

    system: SymbolicSystem
    intensities: SymbolicIntensities
    jamming: sp.ImmutableMatrix
    jam_joints: tuple[str, ...]
    n_free: int

    @property
    def arguments(self) -> tuple[sp.Symbol, ...]:
        return self.system.arguments

    @property
    def labels(self) -> tuple[str, ...]:
        return self.intensities.labels

    @cached_property
    def _f_c(self) -> Callable[..., np.ndarray]:
        return _vectorized(list(self.intensities.c_A), self.arguments)

    @cached_property
    def _f_det(self) -> Callable[..., np.ndarray]:
        Q = self.intensities.Q_I
        had = sp.Integer(1)
        for j in range(Q.cols):
            had *= sp.sqrt(sum(Q[i, j] ** 2 for i in range(Q.rows)))
        return _vectorized([self.intensities.det, had], self.arguments)

    @cached_property
    def _f_detP(self) -> Callable[..., np.ndarray]:
        W_A, J_A = applicable_kinematics(self.system)
        P = sp.Matrix.hstack(sp.Matrix(W_A.T), *[-J_A[:, k] for k in self.system.effort_index])
        if P.rows != P.cols:
            return _vectorized([sp.Integer(0), sp.Integer(1)], self.arguments)
        had = sp.Integer(1)
        for j in range(P.cols):
            had *= sp.sqrt(sum(P[i, j] ** 2 for i in range(P.rows)))
        return _vectorized([P.det(method="berkowitz"), had], self.arguments)

    @cached_property
    def _f_jam(self) -> Callable[..., np.ndarray]:
        return _vectorized(list(self.jamming), self.arguments)

    @cached_property
    def _f_mu(self) -> Callable[..., np.ndarray]:
        return _vectorized([c.mu for c in self.system.contacts], self.arguments)

    def friction(self, name: str, *args: Any) -> np.ndarray:
        """mu of contact ``name`` at the (broadcast) arguments."""
        k = [c.name for c in self.system.contacts].index(name)
        return self._f_mu(*args)[..., k]

    def contact_forces(self, *args: Any) -> np.ndarray:
        return self._f_c(*args)

    def det(self, *args: Any) -> np.ndarray:
        return self._f_det(*args)[..., 0]

    def hadamard(self, *args: Any) -> np.ndarray:
        return self._f_det(*args)[..., 1]

    def jamming_matrix(self, *args: Any) -> np.ndarray:
        flat = self._f_jam(*args)
        return flat.reshape(flat.shape[:-1] + tuple(self.jamming.shape))

    def classify(self, *args: Any) -> FSCellClassification:
        """Thm. 3 verdicts at every (broadcast) argument point, vectorized."""
        dh = self._f_det(*args)
        dp = self._f_detP(*args)
        rank_ok = (np.abs(dh[..., 0]) > SINGULAR_TOL * dh[..., 1]) & (
            np.abs(dp[..., 0]) > SINGULAR_TOL * dp[..., 1])
        c = self._f_c(*args)
        cmax = np.max(np.abs(c), axis=-1, initial=0.0)
        forces_ok = rank_ok & _forces_positive(self, c, cmax, args)
        J = self.jamming_matrix(*args)
        jam = _jamming_vectorized(J, self.n_free)
        # only a sliding contact with friction can convert to rolling (mu = 0: Thm. 1, no jam)
        mus = self._f_mu(*args)
        sliding = [k for k, c in enumerate(self.system.contacts) if c.interaction == "sliding"]
        frictional = np.zeros(rank_ok.shape, dtype=bool)
        for k in sliding:
            frictional = frictional | (np.broadcast_to(mus[..., k], rank_ok.shape) > 0)
        jam = jam & rank_ok & frictional
        stable = rank_ok & forces_ok & ~jam
        return FSCellClassification(rank_ok=rank_ok, forces_ok=forces_ok,
                                    jamming_possible=jam, first_order_stable=stable)


def _forces_positive(lf: LambdifiedFSCell, c: np.ndarray, cmax: np.ndarray,
                     args: Sequence[Any] = ()) -> np.ndarray:
    """(26) c_n > 0 for every contact and (25) strictly inside the cone for rolling ones."""
    tol = POSITIVE_TOL * cmax
    ok = np.ones(c.shape[:-1], dtype=bool)
    labels = lf.labels
    for k, lab in enumerate(labels):
        if lab.endswith(".n"):
            ok &= c[..., k] > tol
    for contact in lf.system.contacts:
        if contact.interaction != "rolling":
            continue
        idx = [labels.index(f"{contact.name}.{p}") for p in ("n", "t", "o")
               if f"{contact.name}.{p}" in labels]
        mu = np.broadcast_to(lf.friction(contact.name, *args), c.shape[:-1])
        cn = c[..., idx[0]]
        ct2 = sum(c[..., j] ** 2 for j in idx[1:])
        ok &= (mu * cn) ** 2 - ct2 > tol**2
    return ok


def _jamming_vectorized(J: np.ndarray, n_free: int) -> np.ndarray:
    """(39)-(40) feasibility at every point: closed form for one row, else Cor. 2 then LPs."""
    rows, cols = J.shape[-2], J.shape[-1]
    shape = J.shape[:-2]
    if rows == 0 or cols == 0:  # vacuous (39) is feasible; no sliding contact is not
        return np.full(shape, rows == 0 and cols > 0, dtype=bool)
    scale = np.max(np.abs(J), axis=(-2, -1))
    tol = (JAM_TOL * scale)[..., None, None]
    if n_free == 0:
        infeasible = np.any(np.all(J <= tol, axis=-1), axis=-1)
        if rows == 1:
            return ~infeasible & (scale > 0)
    else:
        infeasible = np.zeros(shape, dtype=bool)
    out = np.zeros(shape, dtype=bool)
    flatJ = J.reshape(-1, rows, cols)
    flat_inf = infeasible.reshape(-1)
    flat_out = out.reshape(-1)
    for k in range(flatJ.shape[0]):
        if not flat_inf[k] and np.all(np.isfinite(flatJ[k])):
            flat_out[k] = jamming_feasible(flatJ[k], n_free)
    return flat_out.reshape(shape)


def lambdify_fscell(system: SymbolicSystem, simplify: str = "simplify") -> LambdifiedFSCell:
    """Derive c_A and the jamming matrix of ``system`` and compile them (see the module doc).

    >>> import sympy as sp
    >>> a = sp.Symbol("a", positive=True)
    >>> # frictionless: two vertical supports at x = -1 and x = a, one wall force (1, 0) at y = 0
    >>> W = sp.Matrix([[0, 0, 1], [1, 1, 0], [-1, a, 0]])
    >>> S = SymbolicSystem(2, W, sp.zeros(3, 3), sp.zeros(3, 0), sp.zeros(3, 0),
    ...                    sp.Matrix([0, -2, 0]), tuple(SymbolicContact(n) for n in "ABC"),
    ...                    (), (a,))
    >>> lf = lambdify_fscell(S)
    >>> lf.intensities.c_A.T
    Matrix([[2*a/(a + 1), 2/(a + 1), 0]])
    >>> lf.contact_forces([1.0, 3.0]).round(3).tolist()
    [[1.0, 1.0, 0.0], [1.5, 0.5, 0.0]]
    """
    inten = applicable_intensities(system, simplify)
    M, jam_joints, n_free = symbolic_jamming_matrix(system, simplify)
    return LambdifiedFSCell(system=system, intensities=inten, jamming=M,
                            jam_joints=jam_joints, n_free=n_free)

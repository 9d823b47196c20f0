r"""First-order stability cells: frictionless (Sec. 4, Thm. 1, Cor. 1) and frictional (Sec. 5).

Frictionless (all :math:`\mu_i = 0`, no rolling contact): with :math:`E_P` selecting the
effort-controlled joints :math:`\theta_I`, the equilibrium (12) restricted to the rows of the
object and of :math:`\theta_I` is a square system

.. math::

    Q_I\, c_n = g_I, \qquad Q_I = \begin{bmatrix} W_n \\ E_P J_n^T \end{bmatrix}, \qquad
    g_I = \begin{bmatrix} -g_{obj} \\ \tau_I - g_{man,I} \end{bmatrix},

    c_n = \operatorname{Adj}(Q_I)\, g_I / \det Q_I \quad (13), \qquad
    \tau_{II} = g_{man,II} + E_{II} J_n^T c_n \quad (14).

The paper writes (13) with :math:`P_I^T = [W_n;\ -E_P J_n^T]`; that matrix has the joint rows of
:math:`Q_I` negated, which does not change its (non)singularity but would flip the sign of
:math:`\tau_I` in (13) relative to (7) (:math:`J^T c = \tau - g_{man}`). We use :math:`Q_I`,
consistent with (7) and with the paper's own :math:`Q_I` of (31); ``notes/fscells-model.md``.

Theorem 1: first-order stable iff (10) :math:`\text{rank}\,W_n = \text{dof}`, (11) :math:`P_I`
nonsingular for the effort-controlled set, and :math:`c_n > 0`. The cell is *passive* when
:math:`E_P` is empty (:math:`n_c = \text{dof}`: all joints position-controlled, :math:`c_n`
independent of :math:`\tau`), *active* otherwise. Cor. 1:
:math:`\text{dof} \le n_c \le \text{dof} + n_\theta` (dof = 6, or 3 in the plane).

Frictional (Sec. 5): the applicable wrench intensities :math:`c_A` (all components of a rolling
contact, the normal of a sliding one) solve (29)

.. math::

    Q_I\, c_A = g_I, \qquad Q_I = \begin{bmatrix} W_{A\mu} \\ E_Q J_{A\mu}^T \end{bmatrix}
    \quad (31),

where the sliding columns of :math:`W_{A\mu}` are the active friction-cone edges
:math:`w_{in} - \mu_i (u_{it} w_{it} + u_{io} w_{io})` (from (27)-(28), :math:`u_i` the unit
sliding direction; the paper's "unit wrench scaled by :math:`\sqrt{1+\mu^2}`"), with
:math:`J_{A\mu}` built alike. Conditions (23)-(24) (kinematics, :mod:`fscells.kinematics`),
(25) :math:`\mu_i^2 c_{in}^2 - c_{it}^2 - c_{io}^2 > 0` for rolling contacts, (26)
:math:`c_{in} > 0`, (30) :math:`\text{rank}\,W_{A\mu} = \text{dof}`, (31) :math:`Q_I` nonsingular,
with :math:`E_P = E_Q` = the effort-controlled joints.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from quasistatic.errors import InputError

from .kinematics import (
    SlidingDirection,
    constraint_matrices,
    constraint_rows,
    is_nonsingular,
    matrix_rank,
    p_matrix,
    selection_matrix,
)
from .system import ContactSystem

__all__ = [
    "FORCE_TOL",
    "force_tolerance",
    "adjugate",
    "contact_count_ok",
    "FrictionlessCell",
    "frictionless_fs_cell",
    "FrictionMatrices",
    "friction_matrices",
    "applicable_forces",
    "force_conditions",
    "force_labels",
]

#: A wrench intensity (or the cone margin of (25)) counts as strictly positive when it exceeds
#: FORCE_TOL times the size of the applied load |g_I|: c_A solves a well-conditioned linear system
#: (SINGULAR_TOL guards the conditioning) to ~1e-14 relative, so 1e-9 separates a true zero
#: (a contact about to break, the FS-cell's boundary) from round-off.
FORCE_TOL = 1e-9


def adjugate(M: Any) -> np.ndarray:
    """The adjugate :math:`\\operatorname{Adj}(M) = C^T` (cofactors), defined also when singular.

    >>> adjugate([[1.0, 2.0], [3.0, 4.0]]).tolist()
    [[4.0, -2.0], [-3.0, 1.0]]
    """
    try:
        A = np.asarray(M, dtype=float)
    except (TypeError, ValueError):
        raise InputError("M", M, "a square matrix of numbers") from None
    if A.ndim != 2 or A.shape[0] != A.shape[1]:
        raise InputError("M", A.shape, "a square matrix")
    n = A.shape[0]
    if n == 0:
        return np.zeros((0, 0))
    if n == 1:
        return np.ones((1, 1))
    C = np.empty((n, n))
    for i in range(n):
        for j in range(n):
            minor = np.delete(np.delete(A, i, axis=0), j, axis=1)
            C[i, j] = (-1) ** (i + j) * np.linalg.det(minor)
    return C.T


def contact_count_ok(system: ContactSystem) -> bool:
    """Cor. 1 / Cor. 3: :math:`\\text{dof} \\le m \\le \\text{dof} + n_\\theta` constraint rows."""
    m = len(constraint_rows(system))
    return system.dof <= m <= system.dof + len(system.joints)


def _effort_indices(system: ContactSystem) -> tuple[int, ...]:
    return tuple(k for k, j in enumerate(system.joints) if j.mode == "effort")


def _g_I(system: ContactSystem, effort: tuple[int, ...]) -> np.ndarray:
    tau_I = np.array([system.joints[k].effort for k in effort], dtype=float)
    return np.concatenate([-system.g_obj, tau_I - system.g_man[list(effort)]])  # type: ignore


@dataclass(frozen=True)
class FrictionlessCell:
    """Theorem 1's verdict for a frictionless system (see the module docstring)."""

    count_ok: bool
    rank_ok: bool
    p_nonsingular: bool
    effort_joints: tuple[str, ...]
    det: float
    c_n: np.ndarray | None
    tau_II: dict[str, float] | None
    positive: bool
    passive: bool
    first_order_stable: bool
    reasons: tuple[str, ...]

    def to_dict(self) -> dict[str, Any]:
        return {
            "count_ok": self.count_ok,
            "rank_ok": self.rank_ok,
            "p_nonsingular": self.p_nonsingular,
            "effort_joints": list(self.effort_joints),
            "det": self.det,
            "c_n": None if self.c_n is None else self.c_n.tolist(),
            "tau_II": self.tau_II,
            "positive": self.positive,
            "passive": self.passive,
            "first_order_stable": self.first_order_stable,
            "reasons": list(self.reasons),
        }


def frictionless_fs_cell(system: ContactSystem) -> FrictionlessCell:
    r"""Theorem 1 by eq. (10), (11), (13), (14) with the adjugate (the paper's route).

    Arguments: a system with :math:`\mu = 0` at every contact (InputError otherwise); breaking
    contacts carry no force and are left out of :math:`c_n`.

    >>> from fscells.example import block_finger_system
    >>> cell = frictionless_fs_cell(block_finger_system(mu=0.0))
    >>> cell.passive, cell.first_order_stable, cell.c_n.round(4).tolist()
    (True, False, [0.5, 0.5, 0.0])
    """
    if not system.frictionless:
        bad = [c.name for c in system.contacts if c.mu != 0.0]
        raise InputError("system.mu", bad, "mu = 0 at every contact (Theorem 1)")
    W, J = constraint_matrices(system)
    d, m = W.shape
    effort = _effort_indices(system)
    names = tuple(system.joints[k].name for k in effort)
    pos = tuple(k for k in range(len(system.joints)) if k not in effort)
    reasons = []
    count_ok = d <= m <= d + len(system.joints)
    if not count_ok:
        reasons.append(f"Cor. 1: {m} contacts, expected {d} <= n_c <= {d + len(system.joints)}")
    rank = matrix_rank(W)
    rank_ok = rank == d
    if not rank_ok:
        reasons.append(f"(10) rank W_n = {rank} < {d}: the object velocity is not unique")
    square = len(effort) == m - d
    if not square:
        reasons.append(f"(11) needs {max(m - d, 0)} effort-controlled joint(s), got {len(effort)}")
    P = p_matrix(W, J, effort)
    p_ok = square and is_nonsingular(P)
    if square and not p_ok:
        reasons.append(f"(11) P_I singular for effort joints {list(names)}")
    c_n = tau = None
    det = float("nan")
    positive = False
    if square:
        Q = np.vstack([W, selection_matrix(effort, len(system.joints)) @ J.T])
        det = float(np.linalg.det(Q))
        if p_ok:
            g = _g_I(system, effort)
            c_n = adjugate(Q) @ g / det
            tau_II = system.g_man[list(pos)] + J[:, list(pos)].T @ c_n  # type: ignore[index]
            tau = {system.joints[k].name: float(v) for k, v in zip(pos, tau_II, strict=True)}
            scale = max(float(np.linalg.norm(g)), np.finfo(float).tiny)
            positive = bool(np.all(c_n > FORCE_TOL * scale))
            rows = constraint_rows(system)
            for r, v in zip(rows, c_n, strict=True):
                if v <= FORCE_TOL * scale:
                    reasons.append(f"(13) contact {system.contacts[r.contact].name}: "
                                   f"c_n = {v:.6g} is not > 0")
    stable = count_ok and rank_ok and p_ok and positive
    return FrictionlessCell(count_ok, rank_ok, p_ok, names, det, c_n, tau, positive,
                            len(effort) == 0 and m == d, stable, tuple(reasons))


def force_labels(system: ContactSystem) -> tuple[str, ...]:
    """Labels ``"<contact>:<component>"`` of the entries of :math:`c_A`, in order."""
    return tuple(f"{system.contacts[r.contact].name}:{r.component}"
                 for r in constraint_rows(system))


@dataclass(frozen=True)
class FrictionMatrices:
    """:math:`W_{A\\mu}, J_{A\\mu}` (eq. (29)) and the jamming wrenches of Sec. 5.

    ``W_y, J_y`` (3D only; ``(dof, n_S)``/``(n_S, n_theta)``): the unit tangential force
    perpendicular to the sliding friction (zero at a frictionless contact); ``W_z, J_z``: the
    opposite cone edge :math:`w_{in} + \\mu_i(u_{it} w_{it} + u_{io} w_{io})` (scaled like the
    columns of :math:`W_{A\\mu}`). ``sliding``: the sliding contacts' indices, one column each.
    """

    W_Amu: np.ndarray
    J_Amu: np.ndarray
    W_y: np.ndarray
    J_y: np.ndarray
    W_z: np.ndarray
    J_z: np.ndarray
    sliding: tuple[int, ...]


def friction_matrices(system: ContactSystem,
                      directions: tuple[SlidingDirection, ...]) -> FrictionMatrices | None:
    """Build :math:`W_{A\\mu}, J_{A\\mu}, W_y, J_y, W_z, J_z` from the sliding directions.

    ``None`` when a frictional sliding contact has no direction (undetermined).
    """
    by_name = {s.contact: s for s in directions}
    W, J = constraint_matrices(system)
    rows = constraint_rows(system)
    Wmu, Jmu = W.copy(), J.copy()
    tang = system.components[1:]
    sliding = tuple(i for i, c in enumerate(system.contacts) if c.interaction == "sliding")
    d, nj = system.dof, len(system.joints)
    Wy, Jy = np.zeros((d, len(sliding))), np.zeros((len(sliding), nj))
    Wz, Jz = np.zeros((d, len(sliding))), np.zeros((len(sliding), nj))
    col_of = {r.contact: k for k, r in enumerate(rows) if r.component == "n"}
    for s_k, i in enumerate(sliding):
        c = system.contacts[i]
        k = col_of[i]
        if c.mu == 0.0:
            Wz[:, s_k], Jz[s_k, :] = W[:, k], J[k, :]
            continue
        u = by_name[c.name].direction
        if u is None:
            return None
        wf = sum(u[a] * system.W(comp)[:, i] for a, comp in enumerate(tang))
        jf = sum(u[a] * system.J(comp)[i, :] for a, comp in enumerate(tang))
        Wmu[:, k] = W[:, k] - c.mu * wf
        Jmu[k, :] = J[k, :] - c.mu * jf
        Wz[:, s_k] = W[:, k] + c.mu * wf
        Jz[s_k, :] = J[k, :] + c.mu * jf
        if system.dimension == 3:
            Wy[:, s_k] = -u[1] * system.W_t[:, i] + u[0] * system.W_o[:, i]  # type: ignore
            Jy[s_k, :] = -u[1] * system.J_t[i, :] + u[0] * system.J_o[i, :]  # type: ignore
    if system.dimension == 2:
        Wy, Jy = np.zeros((d, 0)), np.zeros((0, nj))
    return FrictionMatrices(Wmu, Jmu, Wy, Jy, Wz, Jz, sliding)


def applicable_forces(system: ContactSystem, fm: FrictionMatrices,
                      effort: tuple[int, ...]) -> tuple[np.ndarray | None, np.ndarray | None]:
    """Solve (29) for :math:`c_A` with :math:`E_Q` = ``effort``: ``(c_A, tau_II)``, or
    ``(None, None)`` when :math:`Q_I` is not square and nonsingular (31)."""
    d, m = fm.W_Amu.shape
    if len(effort) != m - d:
        return None, None
    nj = len(system.joints)
    Q_I = np.vstack([fm.W_Amu, selection_matrix(effort, nj) @ fm.J_Amu.T])
    if not is_nonsingular(Q_I):
        return None, None
    c = np.linalg.solve(Q_I, _g_I(system, effort))
    pos = [k for k in range(nj) if k not in effort]
    tau_II = system.g_man[pos] + fm.J_Amu[:, pos].T @ c  # type: ignore[index]
    return c, tau_II


def force_tolerance(system: ContactSystem, effort: tuple[int, ...]) -> float:
    """``FORCE_TOL * |g_I|``: contact-force components this small are round-off zeros."""
    return FORCE_TOL * max(float(np.linalg.norm(_g_I(system, effort))), np.finfo(float).tiny)


def force_conditions(system: ContactSystem, c_A: np.ndarray,
                     effort: tuple[int, ...]) -> tuple[str, ...]:
    """Failed conditions (25)-(26) for :math:`c_A` (empty tuple when all hold)."""
    rows = constraint_rows(system)
    tol = force_tolerance(system, effort)
    reasons = []
    for i, c in enumerate(system.contacts):
        idx = [k for k, r in enumerate(rows) if r.contact == i]
        if not idx:
            continue
        cn = float(c_A[idx[0]])
        if abs(cn) <= tol:
            reasons.append(f"(26) contact {c.name}: c_n = 0 (within the round-off tolerance "
                           f"{tol:.1g}) is not > 0")
        elif cn < 0:
            reasons.append(f"(26) contact {c.name}: c_n = {cn:.6g} is not > 0")
        if c.interaction == "rolling":
            ct = c_A[idx[1:]]
            margin = c.mu * c.mu * cn * cn - float(ct @ ct)
            if not (cn > tol and margin > tol * tol):
                reasons.append(f"(25) rolling contact {c.name}: mu^2 c_n^2 - |c_tan|^2 = "
                               f"{margin:.6g} is not > 0 (force not strictly inside its cone)")
    return tuple(reasons)

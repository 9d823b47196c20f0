r"""Jamming: the jamming matrix (39), Theorem 2's LP on (39)-(40), Corollary 2, eq. (32)-(36).

Suppose the sliding contacts convert to rolling. The force at sliding contact :math:`i` may then
move off its cone edge :math:`w_{ix}` (the column of :math:`W_{A\mu}`) by :math:`c_{iy} w_{iy}`
(tangential, perpendicular to the friction; 3D only, any sign) and :math:`c_{iz} w_{iz}`
(the opposite cone edge, :math:`c_{iz} \ge 0`). Partitioning (33) with :math:`E_Q` gives the
change of the position-controlled joints' efforts (35):

.. math::

    \Delta\tau_{II} = (Y_{II} - Q_{II} Q_I^{-1} Y_I)\, c_y + (Z_{II} - Q_{II} Q_I^{-1} Z_I)\, c_z,

    Q_I = \begin{bmatrix} W_{A\mu}\\ E_Q J_{A\mu}^T\end{bmatrix},\;
    Q_{II} = E_{II} J_{A\mu}^T,\;
    Y_I = \begin{bmatrix} W_y\\ E_Q J_y^T\end{bmatrix},\; Y_{II} = E_{II} J_y^T
    \ (\text{and } Z \text{ alike}).

PID position servos make the effort change follow the error (32):
:math:`\operatorname{sgn}(\Delta\tau_j) = \operatorname{sgn}(e_j)` on the jammed joints, with
:math:`e = \dot\theta^{plan}_{II} - \dot\theta^{actual}_{II}` (planned minus achieved: in the
example the finger is planned clockwise and stops, :math:`e < 0`, :math:`X = -1`). Jamming is
possible only if (39)-(40) is feasible:

.. math::

    \underbrace{X E_J\,[\,Y_{II} - Q_{II} Q_I^{-1} Y_I \;\;\; Z_{II} - Q_{II} Q_I^{-1} Z_I\,]}_{
    \text{jamming matrix } M}
    \begin{bmatrix} c_y\\ c_z\end{bmatrix} > 0, \qquad c_z \ge 0.

Jammed joints :math:`E_J` and signs :math:`X` (:func:`jammed_joints`): the position-controlled
joints whose planned motion the new rolling constraints alter. We add the tangential rows of every
frictional sliding contact to (4), find the feasible joint motion closest (least squares) to the
plan with the effort-controlled joints free, and take :math:`e` = plan - that motion; the joints
with :math:`e_j \ne 0` are jammed, :math:`X = \operatorname{diag}(\operatorname{sgn} e_j)`. (The
least-squares choice models equally stiff servos; the paper leaves this step to the reader.)

**Theorem 2's LP (the strict inequality).** (39) is homogeneous, so it is feasible iff it is
feasible with the variables normalized to a box; we solve

.. math::

    \max_{c_y, c_z, s}\; s \quad\text{s.t.}\quad M\,[c_y; c_z] \ge s\,\mathbf{1},\quad
    -1 \le c_y \le 1,\quad 0 \le c_z \le 1,\quad 0 \le s \le 1

with :func:`quasistatic.cone.solve_lp` (:math:`c_y = c_y^+ - c_y^-`) after scaling :math:`M` to
:math:`\max|M| = 1`, and call (39)-(40) feasible iff the optimal slack :math:`s^* >`
:data:`JAM_TOL` (a zero matrix is infeasible outright: :math:`0 > 0` fails). The optimal
:math:`(c_y, c_z)` is a witness direction of the effort change. A jamming matrix without rows
(no joint altered) makes (39) vacuous, hence feasible: nothing opposes the conversion.

**Corollary 2 (planar).** There are no :math:`c_y`; if some row of :math:`M` has all entries
:math:`\le 0`, that row of :math:`M c_z` is :math:`\le 0` for every :math:`c_z \ge 0`, so (39) is
infeasible: jamming is impossible. The statement's sign ("nonpositive") is the one the argument
needs; the proof's text says "nonnegative", which does not follow (a row of nonnegative entries
can be made positive by :math:`c_z`). By Ville's alternative, (39)-(40) is infeasible iff some
:math:`\lambda \ge 0, \lambda \ne 0` has :math:`\lambda^T M \le 0`; Cor. 2 is the case of
:math:`\lambda` a unit vector, so it is exact with one jammed joint and only sufficient otherwise.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from quasistatic.cone import solve_lp
from quasistatic.errors import InputError
from quasistatic.numbers import is_integer

from .fscell import FrictionMatrices
from .kinematics import constraint_matrices, is_nonsingular, null_space, selection_matrix
from .system import ContactSystem

__all__ = [
    "JAM_TOL",
    "ERROR_TOL",
    "JammedJoints",
    "jammed_joints",
    "jamming_matrix",
    "JammingTest",
    "jamming_lp",
    "corollary2_no_jam",
]

#: The optimal slack s* of the normalized LP (M scaled to max|M| = 1, variables in a unit box)
#: counts as positive (strict (39) feasible) above JAM_TOL: Clarabel meets its constraints to
#: ~1e-8, so a slack below 1e-7 cannot be told from the equality case of (36), which the paper
#: sets aside (an all-zero M gives s* ~ 2e-9 from the interior-point method).
JAM_TOL = 1e-7

#: A joint's error e_j (plan minus closest feasible motion) counts as non-zero above ERROR_TOL
#: times max|plan|: the least-squares solution is accurate to ~1e-15 relative.
ERROR_TOL = 1e-9


@dataclass(frozen=True)
class JammedJoints:
    """The jammed joints (indices, in joint order) and their error signs (X's diagonal)."""

    indices: tuple[int, ...]
    signs: tuple[float, ...]
    errors: tuple[float, ...]


def jammed_joints(system: ContactSystem, fm: FrictionMatrices,
                  effort: tuple[int, ...]) -> JammedJoints:
    """:math:`E_J` and :math:`X` of (32)/(36) (see the module docstring for the construction)."""
    W, J = constraint_matrices(system)
    nj = len(system.joints)
    extra_W, extra_J = [], []
    for i in fm.sliding:
        c = system.contacts[i]
        if c.mu == 0.0:
            continue
        for comp in system.components[1:]:
            extra_W.append(system.W(comp)[:, i])
            extra_J.append(system.J(comp)[i, :])
    pos = [k for k in range(nj) if k not in effort]
    planned = np.array([system.joints[k].velocity for k in pos], dtype=float)
    if not pos or not extra_W:
        return JammedJoints((), (), ())
    Wa = np.column_stack([W] + [w[:, None] for w in extra_W])
    Ja = np.vstack([J] + [j[None, :] for j in extra_J])
    A = np.hstack([Wa.T, -Ja])  # acting on (q_dot, theta_dot)
    N = null_space(A)
    S = np.zeros((len(pos), A.shape[1]))
    for r, k in enumerate(pos):
        S[r, system.dof + k] = 1.0
    if N.shape[1]:
        z, *_ = np.linalg.lstsq(S @ N, planned, rcond=None)
        actual = S @ N @ z
    else:
        actual = np.zeros(len(pos))
    err = planned - actual
    scale = max(float(np.max(np.abs(planned))), np.finfo(float).tiny)
    jam = [r for r in range(len(pos)) if abs(err[r]) > ERROR_TOL * scale]
    return JammedJoints(tuple(pos[r] for r in jam), tuple(float(np.sign(err[r])) for r in jam),
                        tuple(float(err[r]) for r in jam))


def jamming_matrix(system: ContactSystem, fm: FrictionMatrices, effort: tuple[int, ...],
                   jam: JammedJoints) -> np.ndarray | None:
    """The jamming matrix of (39): rows = jammed joints, columns = ``[c_y (3D) ; c_z]``.

    ``None`` when :math:`Q_I` is singular or not square (the matrix is undefined).
    """
    d, m = fm.W_Amu.shape
    nj = len(system.joints)
    if len(effort) != m - d:
        return None
    E_Q = selection_matrix(effort, nj)
    Q_I = np.vstack([fm.W_Amu, E_Q @ fm.J_Amu.T])
    if not is_nonsingular(Q_I):
        return None
    E_J = selection_matrix(jam.indices, nj)
    Q_II = E_J @ fm.J_Amu.T
    blocks = []
    for Wk, Jk in ((fm.W_y, fm.J_y), (fm.W_z, fm.J_z)):
        K_I = np.vstack([Wk, E_Q @ Jk.T])
        K_II = E_J @ Jk.T
        blocks.append(K_II - Q_II @ np.linalg.solve(Q_I, K_I))
    X = np.diag(np.asarray(jam.signs, dtype=float)) if jam.signs else np.zeros((0, 0))
    return X @ np.hstack(blocks)


@dataclass(frozen=True)
class JammingTest:
    """Theorem 2's LP: ``feasible`` (jamming possible), the optimal slack ``margin`` and the
    witness ``(c_y, c_z)`` (``None`` if infeasible); the slack is that of the LP with ``M``
    scaled to ``max|M| = 1``."""

    feasible: bool
    margin: float
    c_y: np.ndarray | None
    c_z: np.ndarray | None
    status: str

    def to_dict(self) -> dict[str, Any]:
        return {
            "feasible": self.feasible,
            "margin": self.margin,
            "c_y": None if self.c_y is None else self.c_y.tolist(),
            "c_z": None if self.c_z is None else self.c_z.tolist(),
            "status": self.status,
        }


def jamming_lp(M: Any, n_free: int = 0, method: str = "clarabel") -> JammingTest:
    r"""Decide (39)-(40), :math:`M [c_y; c_z] > 0`, :math:`c_z \ge 0`, by the normalized LP.

    The first ``n_free`` columns of ``M`` multiply the free :math:`c_y`, the others :math:`c_z`.

    >>> jamming_lp([[1.0, -1.0]]).feasible, jamming_lp([[-1.0, -2.0]]).feasible
    (True, False)
    >>> jamming_lp([[-1.0, 0.5]], n_free=1).feasible       # c_y < 0 makes the row positive
    True
    """
    try:
        M = np.asarray(M, dtype=float)
    except (TypeError, ValueError):
        raise InputError("M", M, "a matrix of numbers (the jamming matrix)") from None
    if M.ndim != 2:
        M = M.reshape(0, 0) if M.size == 0 else M.reshape(1, -1)
    if not np.all(np.isfinite(M)):
        raise InputError("M", M.tolist(), "finite entries")
    rows, cols = M.shape
    if not is_integer(n_free) or not 0 <= n_free <= cols:
        raise InputError("n_free", n_free, f"an integer in [0, {cols}] (the c_y columns of M)")
    n_free = int(n_free)
    if rows == 0:
        return JammingTest(True, float("inf"), np.zeros(n_free), np.zeros(cols - n_free),
                           "vacuous")
    scale = float(np.max(np.abs(M))) if M.size else 0.0
    if cols == 0 or scale == 0.0:
        return JammingTest(False, 0.0, None, None, "zero matrix")
    M = M / scale  # (39) is homogeneous: normalize so that the slack test is scale-free
    # variables: c_y+ (n_free), c_y- (n_free), c_z (cols - n_free), s
    My, Mz = M[:, :n_free], M[:, n_free:]
    nv = 2 * n_free + (cols - n_free) + 1
    q = np.zeros(nv)
    q[-1] = -1.0
    A_ub = [np.hstack([-My, My, -Mz, np.ones((rows, 1))])]  # s - M v <= 0
    A_ub.append(np.eye(nv))                                   # every variable <= 1
    b_ub = np.concatenate([np.zeros(rows), np.ones(nv)])
    res = solve_lp(q, A_ub=np.vstack(A_ub), b_ub=b_ub, method=method)
    if res.status != "optimal" or res.x is None:
        return JammingTest(False, 0.0, None, None, res.status)
    x = res.x
    s = float(x[-1])
    feasible = s > JAM_TOL
    c_y = x[:n_free] - x[n_free:2 * n_free]
    c_z = np.maximum(x[2 * n_free:-1], 0.0)  # interior-point round-off (~-1e-10) clipped
    return JammingTest(bool(feasible), s, c_y if feasible else None,
                       c_z if feasible else None, res.status)


def corollary2_no_jam(M: Any) -> bool:
    """Corollary 2 (planar): True (jamming impossible) if some row of ``M`` is all <= 0.

    Entries within ``JAM_TOL * max|M|`` of zero count as zero.

    >>> corollary2_no_jam([[-1.0, -0.5], [2.0, 1.0]]), corollary2_no_jam([[1.0, -1.0]])
    (True, False)
    """
    try:
        M = np.asarray(M, dtype=float)
    except (TypeError, ValueError):
        raise InputError("M", M, "a matrix of numbers (the jamming matrix)") from None
    if M.ndim != 2 or M.shape[0] == 0:
        return False
    scale = max(float(np.max(np.abs(M))) if M.size else 0.0, np.finfo(float).tiny)
    return bool(np.any(np.all(M <= JAM_TOL * scale, axis=1)))

r"""Kinematics of a contact mode: eq. (4)-(5), (10)-(11), (23)-(24), (27)-(28) (FS-cell paper).

For the contact mode of a :class:`~fscells.system.ContactSystem` the maintained contacts give
:math:`m = 3 n_R + n_S` constraint rows (planar: :math:`2 n_R + n_S`): all components
:math:`(n, t[, o])` of a rolling contact and the normal of a sliding one, in contact order:

.. math::

    W_A^T \dot q - J_A \dot\theta = 0 \quad (4), \qquad
    W_{nB}^T \dot q - J_{nB} \dot\theta > 0 \quad (5)\ \text{(breaking contacts separate)}.

With a selection :math:`E_P` of :math:`m - \text{dof}` joints (the effort-controlled ones,
:math:`\theta_I = E_P\theta`; the rest :math:`\theta_{II}` are position-controlled),

.. math::

    P_I = [\,W_A^T \;\; -J_A E_P^T\,] \ (m \times m), \qquad
    P_I \begin{bmatrix}\dot q\\ \dot\theta_I\end{bmatrix} = J_A E_{II}^T \dot\theta_{II},

so the object's velocity is unique for every planned :math:`\dot\theta_{II}` iff
:math:`\text{rank}(W_A) = \text{dof}` (10)/(23) and :math:`P_I` is nonsingular (11)/(24)
(the rank condition is implied by the second; both are reported). :func:`admissible_selections`
enumerates every :math:`E_P` (as joint-index tuples) with :math:`P_I` nonsingular.

The sliding velocity of contact :math:`i` is :math:`v_{it} = w_{it}^T\dot q - j_{it}\dot\theta`
(and :math:`v_{io}`): the object's velocity relative to the manipulator along :math:`t_i`
(:math:`o_i`); its direction :math:`u_i = (v_{it}, v_{io})/|v_i|` fixes the friction force
:math:`c_{it} = -\mu_i c_{in} u_{it}` (27), :math:`c_{io} = -\mu_i c_{in} u_{io}` (28).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from typing import Any

import numpy as np

from quasistatic.errors import InputError

from .system import ContactSystem

__all__ = [
    "SINGULAR_TOL",
    "SLIDE_TOL",
    "SPEED_TOL",
    "ConstraintRow",
    "constraint_rows",
    "constraint_matrices",
    "breaking_matrices",
    "velocity_constraints",
    "matrix_rank",
    "is_nonsingular",
    "selection_matrix",
    "p_matrix",
    "admissible_selections",
    "VelocitySolution",
    "solve_velocities",
    "SlidingDirection",
    "sliding_directions",
    "joint_indices",
]

#: Relative singular-value threshold: a square matrix is singular when
#: sigma_min <= SINGULAR_TOL * sigma_max (and a rank counts singular values above it). The
#: matrices mix unit forces, moments of O(scene size) and Jacobian entries of the same order, so
#: sigma_max is O(1)..O(10); round-off leaves sigma_min ~ 1e-16 * sigma_max at a singular point,
#: and 1e-10 keeps six orders of margin above it while flagging only true singularities (at
#: x = 3/4 +- 1e-9 the example's W_Amu has sigma_min / sigma_max ~ 1e-9).
SINGULAR_TOL = 1e-10

#: Relative threshold on a separation speed (relative to the size of the terms w^T q_dot and
#: j theta_dot that make it up): below it a breaking contact does not separate under the plan
#: (the terms cancel to round-off, ~1e-16 relative).
SPEED_TOL = 1e-9

#: Relative threshold on a sliding speed |v_i| (relative to the largest of the terms w^T q_dot
#: and j theta_dot of the contact's components, the normal one included: the speeds at the
#: contact): below it the contact is not sliding under the plan. A tangential speed that is zero
#: by the geometry (a squeeze's far contact at phi = pi/2) is ~1e-16 of the contact's speeds;
#: 1e-12 keeps four orders of margin, the threshold of the symbolic route's sliding sign
#: (:func:`fscells.device.mu_jam.slide_sign`), so that the two routes agree there.
SLIDE_TOL = 1e-12


@dataclass(frozen=True)
class ConstraintRow:
    """One row of eq. (4): contact ``contact`` (index), component ``"n"``, ``"t"`` or ``"o"``."""

    contact: int
    component: str


def joint_indices(system: ContactSystem, names: Any) -> tuple[int, ...]:
    """Joint indices of ``names`` (sorted, InputError for an unknown name)."""
    if isinstance(names, str):
        names = [names]
    return tuple(sorted(system.joint_index(n) for n in names))


def constraint_rows(system: ContactSystem) -> tuple[ConstraintRow, ...]:
    """The rows of eq. (4): every component of a rolling contact, the normal of a sliding one."""
    rows: list[ConstraintRow] = []
    for i, c in enumerate(system.contacts):
        if c.interaction == "rolling":
            rows.extend(ConstraintRow(i, comp) for comp in system.components)
        elif c.interaction == "sliding":
            rows.append(ConstraintRow(i, "n"))
    return tuple(rows)


def constraint_matrices(system: ContactSystem) -> tuple[np.ndarray, np.ndarray]:
    """``(W_A, J_A)``: ``(dof, m)`` and ``(m, n_theta)`` of eq. (4)."""
    rows = constraint_rows(system)
    d, nj = system.dof, len(system.joints)
    W = np.zeros((d, len(rows)))
    J = np.zeros((len(rows), nj))
    for k, r in enumerate(rows):
        W[:, k] = system.W(r.component)[:, r.contact]
        J[k, :] = system.J(r.component)[r.contact, :]
    return W, J


def breaking_matrices(system: ContactSystem) -> tuple[np.ndarray, np.ndarray, tuple[int, ...]]:
    """``(W_nB, J_nB, indices)`` of the breaking contacts (eq. (5))."""
    idx = tuple(i for i, c in enumerate(system.contacts) if c.interaction == "breaking")
    return system.W_n[:, list(idx)], system.J_n[list(idx), :], idx  # type: ignore[index]


def velocity_constraints(system: ContactSystem) -> tuple[np.ndarray, np.ndarray]:
    r"""``(A_eq, A_gt)``: (4) ``A_eq z = 0``, (5) ``A_gt z > 0``, z = (q_dot, theta_dot).

    >>> from fscells.example import block_finger_system
    >>> A_eq, A_gt = velocity_constraints(block_finger_system())
    >>> A_eq.shape, A_gt.shape
    ((3, 4), (0, 4))
    """
    W, J = constraint_matrices(system)
    WB, JB, _ = breaking_matrices(system)
    return np.hstack([W.T, -J]), np.hstack([WB.T, -JB])


def _sv(M: np.ndarray) -> np.ndarray:
    if M.size == 0:
        return np.zeros(0)
    return np.linalg.svd(M, compute_uv=False)


def matrix_rank(M: np.ndarray) -> int:
    """Rank with the relative threshold :data:`SINGULAR_TOL`."""
    s = _sv(np.asarray(M, dtype=float))
    if s.size == 0 or s[0] == 0.0:
        return 0
    return int(np.sum(s > SINGULAR_TOL * s[0]))


def is_nonsingular(M: np.ndarray) -> bool:
    """True for a square matrix with sigma_min > SINGULAR_TOL * sigma_max (0 x 0 counts as
    nonsingular)."""
    M = np.asarray(M, dtype=float)
    if M.ndim != 2 or M.shape[0] != M.shape[1]:
        return False
    if M.size == 0:
        return True
    s = _sv(M)
    return bool(s[0] > 0.0 and s[-1] > SINGULAR_TOL * s[0])


def selection_matrix(indices: tuple[int, ...], n: int) -> np.ndarray:
    """``E`` (len(indices) x n): the rows of the identity at ``indices`` (E theta = theta_I)."""
    E = np.zeros((len(indices), n))
    for r, k in enumerate(indices):
        E[r, k] = 1.0
    return E


def _matrix(value: Any, field_name: str) -> np.ndarray:
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError(field_name, value, "a matrix of numbers") from None
    if a.ndim != 2 or not np.all(np.isfinite(a)):
        raise InputError(field_name, f"shape {a.shape}", "a finite 2-D matrix")
    return a


def p_matrix(W_A: np.ndarray, J_A: np.ndarray, effort: tuple[int, ...]) -> np.ndarray:
    """:math:`P_I = [W_A^T \\; -J_A E_P^T]` for the effort-joint indices ``effort``."""
    return np.hstack([W_A.T, -J_A[:, list(effort)]])


def admissible_selections(W_A: np.ndarray, J_A: np.ndarray) -> tuple[tuple[int, ...], ...]:
    """Every joint subset ``I`` of size ``m - dof`` with :math:`P_I` nonsingular (eq. (11)/(24)).

    Empty when ``m < dof`` or ``m > dof + n_theta`` (Cor. 1 / Cor. 3).
    """
    W_A, J_A = _matrix(W_A, "W_A"), _matrix(J_A, "J_A")
    d, m = W_A.shape
    if J_A.shape[0] != m:
        raise InputError("J_A", f"shape {J_A.shape}",
                         f"{m} rows (one per column of W_A, i.e. per constraint)")
    k = m - d
    nj = J_A.shape[1]
    if k < 0 or k > nj:
        return ()
    return tuple(I for I in itertools.combinations(range(nj), k)
                 if is_nonsingular(p_matrix(W_A, J_A, I)))


@dataclass(frozen=True)
class VelocitySolution:
    """Velocities from eq. (4) for the planned ``theta_dot_II``: ``q_dot`` (dof) and the full
    ``theta_dot`` (planned entries + solved effort-joint entries); ``None`` when P_I is singular."""

    unique: bool
    q_dot: np.ndarray | None
    theta_dot: np.ndarray | None

    def to_dict(self) -> dict[str, Any]:
        return {
            "unique": self.unique,
            "q_dot": None if self.q_dot is None else self.q_dot.tolist(),
            "theta_dot": None if self.theta_dot is None else self.theta_dot.tolist(),
        }


def solve_velocities(system: ContactSystem,
                     effort: tuple[int, ...] | None = None) -> VelocitySolution:
    r"""Solve (4) for :math:`(\dot q, \dot\theta_I)` given the planned :math:`\dot\theta_{II}`.

    ``effort`` (joint indices, default the system's effort-controlled joints) is :math:`E_P`; the
    other joints move with their planned velocities (position-controlled joints carry one).
    """
    W, J = constraint_matrices(system)
    nj = len(system.joints)
    if effort is None:
        effort = tuple(k for k, j in enumerate(system.joints) if j.mode == "effort")
    pos = tuple(k for k in range(nj) if k not in effort)
    planned = np.array([system.joints[k].velocity for k in pos], dtype=float)
    if any(system.joints[k].velocity is None for k in pos):
        raise InputError("joints", [system.joints[k].name for k in pos],
                         "position-controlled joints (with planned velocities) outside E_P")
    P = p_matrix(W, J, effort)
    if not is_nonsingular(P):
        return VelocitySolution(False, None, None)
    rhs = J[:, list(pos)] @ planned if pos else np.zeros(W.shape[1])
    z = np.linalg.solve(P, rhs)
    theta = np.zeros(nj)
    theta[list(pos)] = planned
    theta[list(effort)] = z[system.dof:]
    return VelocitySolution(True, z[: system.dof], theta)


@dataclass(frozen=True)
class SlidingDirection:
    """Sliding direction of one sliding contact.

    ``direction``: unit components along ``(t,)`` / ``(t, o)`` (``None`` if undetermined);
    ``source``: ``"given"``, ``"computed"`` or ``"undetermined"``; ``velocity``: the computed
    sliding velocity components (``None`` when the velocities are not unique); ``consistent``:
    False when a given direction disagrees with the planned motion or the planned motion does not
    slide the contact.
    """

    contact: str
    direction: tuple[float, ...] | None
    source: str
    velocity: tuple[float, ...] | None
    consistent: bool

    def to_dict(self) -> dict[str, Any]:
        return {
            "contact": self.contact,
            "direction": None if self.direction is None else list(self.direction),
            "source": self.source,
            "velocity": None if self.velocity is None else list(self.velocity),
            "consistent": self.consistent,
        }


#: A given sliding direction agrees with the computed one when the cosine of their angle exceeds
#: 1 - DIRECTION_TOL (an angle below ~1.4e-3 rad: typed unit vectors carry a few digits).
DIRECTION_TOL = 1e-6


def sliding_directions(system: ContactSystem,
                       velocities: VelocitySolution | None = None) -> tuple[SlidingDirection, ...]:
    """Sliding directions of the sliding contacts (given, else from the planned motion by (4))."""
    if velocities is None:
        velocities = solve_velocities(system)
    tang = system.components[1:]
    out = []
    for i, c in enumerate(system.contacts):
        if c.interaction != "sliding":
            continue
        vel: np.ndarray | None = None
        moving = False
        if velocities.unique:
            q, th = velocities.q_dot, velocities.theta_dot
            terms = []
            comps = []
            # the terms of every component, the normal's too, set the contact's speed scale: a
            # tangential speed that is zero by the geometry (its own terms round-off) is judged
            # against the speeds at the contact, not against its own round-off
            for comp in system.components:
                a = float(system.W(comp)[:, i] @ q)
                b = float(system.J(comp)[i, :] @ th)
                if comp in tang:
                    comps.append(a - b)
                terms.append(abs(a) + abs(b))
            vel = np.array(comps)
            scale = max(terms)
            moving = bool(np.linalg.norm(vel) > SLIDE_TOL * scale and scale > 0)
        computed = vel / np.linalg.norm(vel) if (vel is not None and moving) else None
        vtuple = None if vel is None else tuple(float(v) for v in vel)
        if c.sliding is not None:
            given = np.asarray(c.sliding, dtype=float)
            given = given / np.linalg.norm(given)
            ok = True
            if vel is not None:
                ok = computed is not None and float(given @ computed) > 1.0 - DIRECTION_TOL
            out.append(SlidingDirection(c.name, tuple(given.tolist()), "given", vtuple, ok))
        elif computed is not None:
            out.append(SlidingDirection(c.name, tuple(computed.tolist()), "computed", vtuple, True))
        else:
            out.append(SlidingDirection(c.name, None, "undetermined", vtuple, vel is None))
    return tuple(out)


def null_space(A: np.ndarray) -> np.ndarray:
    """Orthonormal basis of the null space of ``A`` (relative threshold SINGULAR_TOL)."""
    if A.shape[0] == 0:
        return np.eye(A.shape[1])
    import scipy.linalg  # heavy: imported on first use, never by ``import fscells``

    return scipy.linalg.null_space(A, rcond=SINGULAR_TOL)

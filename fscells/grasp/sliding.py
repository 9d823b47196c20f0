r"""Resultant wrenches under constant joint torques and the sliding condition (Theorem 1).

Eq. numbers are those of the enveloping-grasp paper (``001_aeebfb616ae6600d.txt``), re-derived
in ``notes/forceflow.md``.

Under a constant torque command :math:`\tau`, every :math:`\lambda \ge 0` with
:math:`J^\top V \lambda = \tau` (eq. 21) is a possible set of contact forces, and the object
receives the resultant wrench (eq. 22, gravity :math:`Mg` acting at the centre of gravity)

.. math::

    \psi_o = W \lambda + \begin{bmatrix} Mg \\ 0 \end{bmatrix}, \qquad
    \Psi = \{\psi_o : \lambda \ge 0,\; J^\top V \lambda = \tau\},

a convex polyhedron (Fig. 4 (a)). If :math:`0 \in \Psi` the command can hold the object at
rest. The *admissible external force space* (eq. 23) is
:math:`\Phi_{ext} = \{\psi_{ext} : \psi_o + \psi_{ext} = 0,\ \psi_o \in \Psi\} = -\Psi`.

Theorem 1 (sliding condition) for a unit axis :math:`u` in wrench space:

.. math::

    f^{min} = \min_{\lambda} u^\top \psi_o, \qquad f^{max} = \max_{\lambda} u^\top \psi_o
    \qquad \text{s.t. } J^\top V\lambda = \tau,\ \lambda \ge 0,

two explicit LPs; with several configurations (the object's orientations), the outer
:math:`\{f^{min}\}^{min}` and :math:`\{f^{max}\}^{max}` range over them too. If
:math:`\{f^{min}\}^{min}\{f^{max}\}^{max} > 0` the object is guaranteed to slide toward
:math:`\mathrm{sgn}\{f^{min}\}^{min}` along :math:`u`; otherwise it may stop.

Routes (``method``): ``"cvxpy"`` -- the LP exactly as written, one cvxpy Problem per LP (the
formulation and the benchmark's baseline); ``"clarabel"`` -- Clarabel's own API on persistent
solvers; ``"exact"`` (default) -- the LP splits into independent LPs, one per group of joints
coupled by contacts (one per finger for eq. (15)'s block-diagonal :math:`J^\top`), each with as
many rows as joints, solved for many configurations at once by the vectorized basis
enumeration :func:`quasistatic.cone.solve_lp_batch`. All three use :mod:`quasistatic.cone`.

>>> from fscells.grasp.grasp import Contact, Hand, friction_cone
>>> V = friction_cone([0.0, 1.0], alpha=0.0, edges=3)       # frictionless push along +y
>>> c = Contact(0, [1.0, 0.0], V, jacobian=[[0.0], [1.0]])  # tau = f_y * 1 m
>>> r = sliding_condition(Hand([1], [c]), torques=[2.0], weight=[0.0, -1.0], cg=[1.0, 0.0])
>>> r.bound("y").minimum, r.bound("y").maximum, r.bound("y").verdict
(1.0, 1.0, 'guaranteed to slide toward +')
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from quasistatic.cone import PersistentLP, solve_lp, solve_lp_batch
from quasistatic.errors import InputError

from .grasp import Hand, wrench_dimension

__all__ = [
    "FORCE_TOL",
    "UNLOADED_TORQUE_TOL",
    "METHODS",
    "AxisBound",
    "SlidingResult",
    "ResultantWrenchSpace",
    "sliding_condition",
    "resultant_wrench_space",
    "axis_directions",
    "bounds_many",
    "bounds_stacked",
    "verdict_sign",
]

#: A resultant force whose bound lies within FORCE_TOL (newtons, relative to max(1, |Mg|)) of
#: zero counts as zero, i.e. "may stop": the exact route is exact to ~1e-12 and interior-point
#: routes to ~1e-8 relative, so 1e-7 separates round-off from a genuine sign.
FORCE_TOL = 1e-7

#: A joint that no contact can load (an all-zero row of J^T V) makes the command infeasible
#: unless its torque is zero; |tau_j| <= UNLOADED_TORQUE_TOL * max(1, max|tau|) counts as zero.
#: Torques are typed or computed to ~1e-16 relative, so 1e-12 only forgives round-off.
UNLOADED_TORQUE_TOL = 1e-12

#: Methods accepted by the LP routes.
METHODS = ("exact", "clarabel", "cvxpy")

VERDICTS = {
    1: "guaranteed to slide toward +",
    -1: "guaranteed to slide toward -",
    0: "may stop",
}

_AXIS_NAMES = {2: ("x", "y", "m"), 3: ("x", "y", "z", "mx", "my", "mz")}


def axis_directions(axes: Any, d: int) -> tuple[tuple[str, ...], np.ndarray]:
    """Names and unit wrench-space directions ``(k, w)`` of ``axes``.

    ``axes`` is a string of force-axis letters (``"xyz"``), a list of names (``"x"``, ``"mz"``),
    or an array of directions with ``d`` (force only) or ``w`` (wrench) components.
    """
    w = wrench_dimension(d)
    names = _AXIS_NAMES[d]
    if isinstance(axes, str):
        axes = list(axes) if all(a in "xyz" for a in axes) else [axes]
    if isinstance(axes, (list, tuple)) and axes and all(isinstance(a, str) for a in axes):
        out = np.zeros((len(axes), w))
        for k, a in enumerate(axes):
            if a not in names:
                raise InputError("axes", a, f"one of {names}")
            out[k, names.index(a)] = 1.0
        return tuple(axes), out
    try:
        U = np.atleast_2d(np.array(axes, dtype=float))
    except (TypeError, ValueError) as err:
        raise InputError("axes", axes, "axis names or direction vectors") from err
    if U.ndim != 2 or U.shape[1] not in (d, w) or len(U) == 0 or not np.all(np.isfinite(U)):
        raise InputError("axes", axes, f"directions with {d} (force) or {w} (wrench) entries")
    if U.shape[1] == d:
        U = np.hstack([U, np.zeros((len(U), w - d))])
    norms = np.linalg.norm(U, axis=1)
    if np.any(norms == 0):
        raise InputError("axes", axes, "non-zero directions")
    U = U / norms[:, None]
    return tuple(f"u{k}" for k in range(len(U))), U


def _weight(weight: Any, d: int) -> np.ndarray:
    try:
        g = np.array(weight, dtype=float).reshape(-1)
    except (TypeError, ValueError) as err:
        raise InputError("weight", weight, f"Mg as a number or a vector of length {d}") from err
    if g.shape == (1,):
        g = np.concatenate([np.zeros(d - 1), g])  # a scalar acts along the last axis (z or y)
    if g.shape != (d,) or not np.all(np.isfinite(g)):
        raise InputError("weight", weight, f"Mg as a number or a finite vector of length {d}")
    return g


def _point(cg: Any, d: int) -> np.ndarray:
    try:
        p = np.array(cg, dtype=float).reshape(-1)
    except (TypeError, ValueError) as err:
        raise InputError("cg", cg, f"a point with {d} coordinates") from err
    if p.shape != (d,) or not np.all(np.isfinite(p)):
        raise InputError("cg", cg, f"a finite point with {d} coordinates")
    return p


def verdict_sign(minimum: float, maximum: float, scale: float = 1.0) -> int:
    """Theorem 1: +1 / -1 when min and max share a sign (beyond FORCE_TOL * scale), else 0."""
    tol = FORCE_TOL * max(1.0, scale)
    if np.isnan(minimum) or np.isnan(maximum):
        return 0
    if minimum > tol:
        return 1
    if maximum < -tol:
        return -1
    return 0


@dataclass(frozen=True)
class AxisBound:
    r"""Resultant bounds along one axis: :math:`\{f^{min}\}^{min}`, :math:`\{f^{max}\}^{max}`.

    ``minimum`` is ``-inf`` (``maximum`` ``+inf``) when the LP is unbounded (the command admits
    arbitrarily large internal forces along the axis) and ``nan`` when no configuration is
    consistent with the command. ``sign`` is Theorem 1's verdict (+1, -1, or 0 = may stop).
    """

    axis: str
    direction: tuple[float, ...]
    minimum: float
    maximum: float
    sign: int

    @property
    def verdict(self) -> str:
        if np.isnan(self.minimum):
            return "infeasible"
        return VERDICTS[self.sign]

    def to_dict(self) -> dict[str, Any]:
        return {
            "axis": self.axis,
            "direction": list(self.direction),
            "min": self.minimum,
            "max": self.maximum,
            "sign": self.sign,
            "verdict": self.verdict,
        }


@dataclass(frozen=True)
class SlidingResult:
    """Theorem 1 at one centre of gravity, over one or several configurations (orientations).

    Attributes
    ----------
    cg:
        The centre of gravity used for the moments.
    bounds:
        One :class:`AxisBound` per requested axis.
    feasible:
        ``(configurations,)`` whether each configuration admits a :math:`\\lambda` (eq. 21).
    method:
        The LP route.
    """

    cg: tuple[float, ...]
    bounds: tuple[AxisBound, ...]
    feasible: tuple[bool, ...]
    method: str

    def bound(self, axis: str) -> AxisBound:
        for b in self.bounds:
            if b.axis == axis:
                return b
        raise InputError("axis", axis, f"one of {[b.axis for b in self.bounds]}")

    @property
    def verdicts(self) -> dict[str, str]:
        return {b.axis: b.verdict for b in self.bounds}

    def to_dict(self) -> dict[str, Any]:
        return {
            "cg": list(self.cg),
            "bounds": [b.to_dict() for b in self.bounds],
            "feasible": list(self.feasible),
            "method": self.method,
        }


# ============================================================================ the LP core
_COMPONENT_CACHE: dict[tuple[tuple[int, int], bytes], list[tuple[np.ndarray, np.ndarray]]] = {}


def _components(A: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """Independent blocks of ``A lambda = tau``: (rows, cols) coupled by non-zero entries."""
    key = (A.shape, np.packbits(A != 0).tobytes())
    hit = _COMPONENT_CACHE.get(key)
    if hit is None:
        hit = _components_uncached(A)
        if len(_COMPONENT_CACHE) < 256:  # sparsity patterns repeat across configurations
            _COMPONENT_CACHE[key] = hit
    return hit


def _components_uncached(A: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    nr, nc = A.shape
    rr, cc = np.nonzero(A)
    from scipy.sparse import csr_matrix  # heavy: imported on first use
    from scipy.sparse.csgraph import connected_components

    adj = csr_matrix((np.ones(len(rr)), (rr, nr + cc)), shape=(nr + nc, nr + nc))
    _, labels = connected_components(adj, directed=False)
    out = []
    for lab in np.unique(labels):
        members = np.flatnonzero(labels == lab)
        rows = members[members < nr]
        cols = members[members >= nr] - nr
        out.append((rows, cols))
    return out


def _zero_row_violation(rows: np.ndarray, cols: np.ndarray, tau: np.ndarray) -> bool:
    # a joint no contact can load: its torque must vanish (relative to the command's size)
    scale = max(1.0, float(np.abs(tau).max()) if tau.size else 1.0)
    return len(cols) == 0 and bool(np.any(np.abs(tau[rows]) > UNLOADED_TORQUE_TOL * scale))


def bounds_many(
    problems: Sequence[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]],
    directions: np.ndarray,
    method: str = "exact",
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    r"""Min and max of :math:`u_k^\top(W\lambda + g)`, :math:`A\lambda = \tau`, :math:`\lambda\ge0`.

    Parameters
    ----------
    problems:
        ``(A, W, tau, g)`` per configuration: :math:`J^\top V`, :math:`W`, the command and the
        gravity wrench.
    directions:
        ``(D, w)`` unit axes :math:`u_k`, or ``(P, D, w)``: axes of their own per configuration.
    method:
        ``"exact"``, ``"clarabel"`` or ``"cvxpy"``.

    Returns
    -------
    ``(mins, maxs, feasible)`` of shapes ``(P, D)``, ``(P, D)``, ``(P,)``; infeasible rows are nan.
    """
    if method not in METHODS:
        raise InputError("method", method, f"one of {METHODS}")
    P = len(problems)
    U = np.asarray(directions, dtype=float)
    if U.ndim == 2:
        U = np.broadcast_to(U, (P,) + U.shape)
    if U.ndim != 3 or U.shape[0] != P:
        raise InputError("directions", U.shape, f"(D, w) or ({P}, D, w)")
    D = U.shape[1]
    mins = np.zeros((P, D))
    maxs = np.zeros((P, D))
    feasible = np.ones(P, dtype=bool)
    for k, (_, _, _, g) in enumerate(problems):
        mins[k] += U[k] @ g
        maxs[k] += U[k] @ g
    if method == "cvxpy":
        from quasistatic.progress import progress

        for k, (A, W, tau, _) in progress(enumerate(problems), total=P, unit="configuration",
                                          desc="force-flow LPs (cvxpy)"):
            for j in range(D):
                c = W.T @ U[k, j]
                lo = solve_lp(c, A_eq=A, b_eq=tau, method="cvxpy")
                if lo.status == "infeasible":
                    feasible[k] = False
                    break
                hi = solve_lp(-c, A_eq=A, b_eq=tau, method="cvxpy")
                lo_v, hi_v = lo.objective, hi.objective  # None unless "optimal"
                mins[k, j] += lo_v if lo.status == "optimal" and lo_v is not None else -np.inf
                maxs[k, j] += -hi_v if hi.status == "optimal" and hi_v is not None else np.inf
        mins[~feasible] = np.nan
        maxs[~feasible] = np.nan
        return mins, maxs, feasible
    # exact / clarabel: split into independent blocks, group blocks of one shape
    groups: dict[tuple[int, int], list[tuple[int, np.ndarray, np.ndarray, np.ndarray]]]
    groups = defaultdict(list)
    for k, (A, W, tau, _) in enumerate(problems):
        C = W.T @ U[k].T  # n_lambda x D: objective coefficients per axis
        for rows, cols in _components(A):
            if _zero_row_violation(rows, cols, tau):
                feasible[k] = False
                continue
            if len(cols) == 0:
                continue
            Q = np.concatenate([C[cols].T, -C[cols].T], axis=0)  # 2D x n
            groups[(len(rows), len(cols))].append((k, A[np.ix_(rows, cols)], tau[rows], Q))
    for (m, n), items in groups.items():
        idx = np.array([it[0] for it in items])
        Qs = np.stack([it[3] for it in items])
        if method == "exact":
            As = np.stack([it[1] for it in items]).reshape(len(items), m, n)
            bs = np.stack([it[2] for it in items]).reshape(len(items), m)
            res = solve_lp_batch(Qs, As, bs)
            status, obj = res.status, res.objective
        else:
            lp = PersistentLP(n, m, 0, True)
            status = np.empty((len(items), 2 * D), dtype=object)
            obj = np.zeros((len(items), 2 * D))
            from quasistatic.progress import progress

            for t, (_, Ab, tb, Q) in progress(enumerate(items), total=len(items), unit="block",
                                              desc=f"force-flow LPs (clarabel, {m} x {n})"):
                for j in range(2 * D):
                    r = lp.solve(Q[j], Ab, tb)
                    status[t, j] = r.status
                    obj[t, j] = r.objective if r.status == "optimal" else -np.inf
        infeasible = np.any(status == "infeasible", axis=1)
        feasible[idx[infeasible]] = False
        obj = np.where(status == "unbounded", -np.inf, obj)
        np.add.at(mins, idx, obj[:, :D])
        np.add.at(maxs, idx, -obj[:, D:])
    mins[~feasible] = np.nan
    maxs[~feasible] = np.nan
    return mins, maxs, feasible


def bounds_stacked(
    A: np.ndarray,
    W: np.ndarray,
    tau: np.ndarray,
    g: np.ndarray,
    directions: np.ndarray,
    method: str = "exact",
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    r""":func:`bounds_many` for ``P`` configurations stacked in arrays of one shape.

    ``A`` (P, n_j, N), ``W`` (P, w, N), one command ``tau`` (n_j,), gravity wrench ``g``
    (w,) and ``directions`` (D, w) or (P, D, w). The blocks come from the union of the
    sparsity patterns (a coarser split is still exact), so each block is one call of
    :func:`~quasistatic.cone.solve_lp_batch` for all ``P`` at once. ``method="cvxpy"`` and
    ``"clarabel"`` go through :func:`bounds_many` problem by problem.
    """
    if method not in METHODS:
        raise InputError("method", method, f"one of {METHODS}")
    A = np.asarray(A, dtype=float)
    W = np.asarray(W, dtype=float)
    P = A.shape[0]
    U = np.asarray(directions, dtype=float)
    if U.ndim == 2:  # one set of axes for all, or (P, D, w): axes of their own
        U = np.broadcast_to(U, (P,) + U.shape)
    D = U.shape[1]
    if method != "exact" or P == 0:
        return bounds_many([(A[k], W[k], tau, g) for k in range(P)], U, method)
    mins = U @ g
    maxs = mins.copy()
    feasible = np.ones(P, dtype=bool)
    for rows, cols in _components(np.any(A != 0, axis=0)):
        if _zero_row_violation(rows, cols, tau):
            feasible[:] = False
            continue
        if len(cols) == 0:
            continue
        Cc = np.einsum("pwn,pdw->pdn", W[:, :, cols], U)  # P x D x n
        Q = np.concatenate([Cc, -Cc], axis=1)
        As = A[:, rows][:, :, cols]
        res = solve_lp_batch(Q, As, np.broadcast_to(tau[rows], (P, len(rows))))
        obj = np.where(res.status == "unbounded", -np.inf, res.objective)
        feasible &= ~np.any(res.status == "infeasible", axis=1)
        mins += obj[:, :D]
        maxs -= obj[:, D:]
    mins[~feasible] = np.nan
    maxs[~feasible] = np.nan
    return mins, maxs, feasible


def _problem(hand: Hand, tau: np.ndarray, g: np.ndarray, cg: np.ndarray):
    w = wrench_dimension(hand.dimension)
    gw = np.zeros(w)
    gw[: hand.dimension] = g
    return hand.torque_map(), hand.wrench_map(cg), tau, gw


def _as_hands(hand: Hand | Sequence[Hand]) -> tuple[Hand, ...]:
    hands = (hand,) if isinstance(hand, Hand) else tuple(hand)
    if not hands or not all(isinstance(h, Hand) for h in hands):
        raise InputError("hand", hand, "a Hand or a non-empty list of Hands (orientations)")
    if len({h.dimension for h in hands}) != 1 or len({h.joints for h in hands}) != 1:
        raise InputError("hand", [h.joints for h in hands], "configurations of one hand")
    return hands


def combine_orientations(
    mins: np.ndarray, maxs: np.ndarray, feasible: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    r"""Outer :math:`\{f^{min}\}^{min}`, :math:`\{f^{max}\}^{max}` over feasible configurations.

    ``mins``/``maxs`` are ``(O, D)``; configurations the command cannot realize are skipped (they
    cannot occur); with none left both are nan.
    """
    if not np.any(feasible):
        nan = np.full(mins.shape[1], np.nan)
        return nan, nan.copy()
    return mins[feasible].min(axis=0), maxs[feasible].max(axis=0)


def sliding_condition(
    hand: Hand | Sequence[Hand],
    torques: Any,
    weight: Any,
    cg: Any,
    axes: Any = "xyz",
    method: str = "exact",
) -> SlidingResult:
    r"""Theorem 1 for a user-supplied hand: the sliding verdict along each axis.

    Parameters
    ----------
    hand:
        A :class:`~fscells.grasp.grasp.Hand` (contacts with positions, cone edges :math:`V_{ij}`,
        Jacobians :math:`J_{ij}`), or a list of them -- the configurations the object can
        take (e.g. its orientations) -- for the outer min/max.
    torques:
        The constant command :math:`\tau` (:math:`\sum n_i` values, eq. 14).
    weight:
        :math:`Mg`: a vector (d,) or a number along the last axis (z in space, y in the plane).
    cg:
        :math:`r_G`, the centre of gravity (moments are taken about it).
    axes:
        ``"xyz"`` (default; ``"xy"`` in the plane), names like ``"mz"``, or direction vectors.
    method:
        ``"exact"`` (default), ``"clarabel"`` or ``"cvxpy"``.
    """
    hands = _as_hands(hand)
    d = hands[0].dimension
    if isinstance(axes, str) and axes == "xyz" and d == 2:
        axes = "xy"
    names, U = axis_directions(axes, d)
    tau = hands[0].check_torques(torques)
    g = _weight(weight, d)
    r = _point(cg, d)
    probs = [_problem(h, tau, g, r) for h in hands]
    mins, maxs, feas = bounds_many(probs, U, method)
    lo, hi = combine_orientations(mins, maxs, feas)
    scale = float(np.linalg.norm(g))
    bounds = tuple(
        AxisBound(
            names[j],
            tuple(float(v) for v in U[j]),
            float(lo[j]),
            float(hi[j]),
            verdict_sign(lo[j], hi[j], scale),
        )
        for j in range(len(U))
    )
    return SlidingResult(tuple(float(v) for v in r), bounds, tuple(bool(f) for f in feas), method)


@dataclass(frozen=True)
class ResultantWrenchSpace:
    r"""The polyhedron :math:`\Psi` of eq. (22) and its mirror :math:`\Phi_{ext} = -\Psi` (eq. 23).

    Built by :func:`resultant_wrench_space`. :meth:`support` gives
    :math:`\max_{\psi\in\Psi} u^\top\psi` (``inf`` if unbounded, ``nan`` if empty).
    """

    torque_map: np.ndarray
    wrench_map: np.ndarray
    torques: np.ndarray
    gravity: np.ndarray

    def _solve(self, u: np.ndarray, method: str) -> float:
        mins, maxs, feas = bounds_many(
            [(self.torque_map, self.wrench_map, self.torques, self.gravity)], u[None, :], method
        )
        return float(maxs[0, 0])

    def _direction(self, u: Any) -> np.ndarray:
        w = self.gravity.shape[0]
        v = np.array(u, dtype=float).reshape(-1)
        if v.shape[0] < w:
            v = np.concatenate([v, np.zeros(w - v.shape[0])])
        if v.shape != (w,) or not np.all(np.isfinite(v)):
            raise InputError("direction", u, f"a finite vector of length <= {w}")
        return v

    def support(self, u: Any, method: str = "exact") -> float:
        r""":math:`\max u^\top \psi_o` over :math:`\Psi` (not normalized)."""
        return self._solve(self._direction(u), method)

    def external_support(self, u: Any, method: str = "exact") -> float:
        r""":math:`\max u^\top \psi_{ext}` over :math:`\Phi_{ext}` (= support of -u on Psi)."""
        return self._solve(-self._direction(u), method)

    @property
    def is_empty(self) -> bool:
        return bool(np.isnan(self.support(np.eye(self.gravity.shape[0])[0])))

    def contains(self, psi: Any, method: str = "clarabel") -> bool:
        r"""Whether :math:`\psi \in \Psi`: :math:`\exists\lambda\ge0`, :math:`J^\top V\lambda=\tau`,
        :math:`W\lambda = \psi - g` (a feasibility LP)."""
        w = self.gravity.shape[0]
        v = np.array(psi, dtype=float).reshape(-1)
        if v.shape != (w,) or not np.all(np.isfinite(v)):
            raise InputError("psi", psi, f"a finite wrench of length {w}")
        A = np.vstack([self.torque_map, self.wrench_map])
        b = np.concatenate([self.torques, v - self.gravity])
        r = solve_lp(np.zeros(A.shape[1]), A_eq=A, b_eq=b, method=method)
        return r.status == "optimal"

    def external_contains(self, psi_ext: Any, method: str = "clarabel") -> bool:
        r"""Eq. (23): :math:`\psi_{ext}` is resisted without changing :math:`\tau` iff
        :math:`-\psi_{ext} \in \Psi`."""
        return self.contains(-np.array(psi_ext, dtype=float), method)

    @property
    def holds_at_rest(self) -> bool:
        """``0 in Psi``: the command admits an equilibrium, the object may stop here."""
        return self.contains(np.zeros(self.gravity.shape[0]))


def resultant_wrench_space(hand: Hand, torques: Any, weight: Any, cg: Any) -> ResultantWrenchSpace:
    r""":math:`\Psi` (eq. 22) of ``hand`` under ``torques`` with gravity ``weight`` at ``cg``."""
    if not isinstance(hand, Hand):
        raise InputError("hand", hand, "a Hand")
    d = hand.dimension
    A, W, tau, g = _problem(hand, hand.check_torques(torques), _weight(weight, d), _point(cg, d))
    return ResultantWrenchSpace(A, W, tau, g)

r"""Feasibility of postulated quasistatic motions (eq. (2.3) / (4.1) of the thesis).

Under the quasistatic assumption the part's configuration-space acceleration has the direction of
its twist :math:`a = (v_x, v_y, \rho\,\omega)` (CG velocity, rho-scaled angular velocity; the
mass matrix is the identity in these units). A motion class (:mod:`quasistatic.reuleaux`) with
contact-force cone :math:`CF` is *feasible* under the applied wrench :math:`F_A` iff some twist
of the class is a non-negative combination of :math:`F_A` and :math:`CF` (eq. (2.3)):

.. math::

    \exists\, a \in \text{class},\; c \ge 0,\; \lambda > 0:\quad a = \lambda F_A + CF\,c .

For a class consisting of one twist direction (a fixed center, e.g. rolling about a vertex, or one
translation direction) this is literally the cone containment :math:`a \in CF \oplus F_A` of
Sec. 2.4 (:func:`twist_in_cone`). For a class with a 1- or 2-dimensional set of centers (a ray of a
normal line, a cell), the class is the relatively open polyhedral cone
:math:`\{a : E a = 0,\ G a > 0\}` and the question is one LP with a margin :math:`\tau`:

.. math::

    \max \tau \quad\text{s.t.}\quad a - CF\,c - \lambda F_A = 0,\; E a = 0,\;
    G a \ge \tau,\; \lambda \ge \tau,\; c \ge 0,\; \lambda \ge 0,\;
    \|a\|_\infty \le 1,\; \lambda \le 1,\; \tau \le 1,

feasible iff :math:`\tau^* >` :data:`MOTION_TOL` (``tau = 0`` is always attainable, so the LP is
never infeasible; the margin is scale-free because the problem is homogeneous). With the
friction forces opposing the sliding, the contact forces never do positive work, so
:math:`\lambda = 0` would force :math:`a = 0`: the condition :math:`\lambda > 0` only excludes
round-off. Sticking (all ``f``, :math:`a = 0`) is feasible iff :math:`-F_A \in CF`.

Part on one palm
----------------
:func:`feasible_motions` puts the part on edge ``I`` (contacts at its two vertices, first vertex
first) on a palm tilted by :math:`\beta` (rad, ccw positive; gravity along -y). In the part's
input frame, with :math:`d` the edge direction (first -> second vertex) and :math:`n` its inward
normal, the world's "up" is :math:`\sin\beta\, d + \cos\beta\, n` and the weight (unit) is
:math:`F_A = -(\sin\beta\, d + \cos\beta\, n, 0)`. For :math:`\beta > 0` the first vertex is
downhill.
"""

from __future__ import annotations

import math
import threading
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .cone import PersistentLP, _lp_highs, contains
from .errors import InputError, SolverError
from .numbers import is_real, real_number
from .part import Part, require_part
from .reuleaux import (
    MotionClass,
    PointContact,
    class_twist_constraints,
    contact_force_cone,
    enumerate_motion_classes,
)
from .wrench import normal_wrench, tangent_wrench

__all__ = [
    "MAX_MU",
    "MOTION_TOL",
    "CERT_TOL",
    "ClassFeasibility",
    "FeasibleMotion",
    "MotionsResult",
    "class_feasibility",
    "feasible_classes",
    "twist_in_cone",
    "palm_contacts",
    "palm_gravity",
    "feasible_motions",
    "motion_label",
]

#: Margin (in units of a twist normalized to ||a||_inf <= 1 and an applied-force weight <= 1)
#: below which a class counts as infeasible. Clarabel's default feasibility and gap tolerances
#: are 1e-8, so margins below ~1e-7 cannot be told from a class on the boundary (e.g. exactly at
#: the tilt where sliding starts).
MOTION_TOL = 1e-7

#: A witness (a, c, lambda) of a feasible class must satisfy the LP's constraints with violations
#: below CERT_TOL times its margin, recomputed from the returned point (never trusted from the
#: solver). Genuine witnesses have violations ~1e-12 of their margin; a "margin" produced by the
#: interior-point feasibility tolerance (~1e-8 absolute) next to a threshold has a ratio ~1e-3.
CERT_TOL = 1e-6

_SENSE = {1: "ccw", -1: "cw", 0: None}
#: The persistent LPs of the motion classes, one per shape and thread: a Clarabel solver cannot
#: be updated by two threads at once, so threads running motion queries side by side (a
#: parameter sweep in a thread pool, a Dask worker's threads) each keep their own.
_SOLVERS = threading.local()


def _solver(n: int, m_eq: int, m_ub: int) -> PersistentLP:
    mine: dict[tuple[int, int, int], PersistentLP] | None = getattr(_SOLVERS, "by_shape", None)
    if mine is None:
        mine = _SOLVERS.by_shape = {}
    key = (n, m_eq, m_ub)
    lp = mine.get(key)
    if lp is None:
        lp = mine[key] = PersistentLP(n, m_eq, m_ub, nonneg=False)
    return lp


@dataclass(frozen=True)
class ClassFeasibility:
    """Verdict for one motion class: ``feasible``, the LP margin, a witness twist and center."""

    mclass: MotionClass
    feasible: bool
    margin: float
    twist: np.ndarray | None
    center: np.ndarray | None
    lp_method: str

    def to_dict(self) -> dict[str, Any]:
        return {
            **self.mclass.to_dict(),
            "feasible": self.feasible,
            "margin": self.margin,
            "twist": None if self.twist is None else self.twist.tolist(),
            "witness_center": None if self.center is None else self.center.tolist(),
            "lp_method": self.lp_method,
        }


#: Largest friction coefficient of the motion LPs. The cone edges N +- mu T grow with mu; past
#: ~1e9 the LPs lose their certificates (Clarabel's NumericalError, then no class certified at
#: all). Above 1e6 the cone's edges are within 1e-6 rad of the contact tangent, so a larger mu
#: describes no different contact.
MAX_MU = 1e6


def _check_mu(mu: Any) -> float:
    if not is_real(mu):
        raise InputError("mu", mu, "a friction coefficient >= 0")
    try:
        value = float(mu)
    except OverflowError:
        value = math.inf
    if not math.isfinite(value) or value < 0:
        raise InputError("mu", mu, "a friction coefficient >= 0")
    if value > MAX_MU:
        raise InputError("mu", mu, f"a friction coefficient of at most {MAX_MU:g} (MAX_MU)")
    return value


def class_feasibility(
    contacts: Sequence[Any],
    mclass: MotionClass,
    applied: Any,
    mu: float,
    cg: Any,
    rho: float,
) -> ClassFeasibility:
    """Decide eq. (2.3) for one class by the margin LP of the module docstring.

    Parameters
    ----------
    contacts:
        The contacts the class was enumerated for.
    mclass:
        A class from :func:`~quasistatic.reuleaux.enumerate_motion_classes`.
    applied:
        :math:`F_A`, a configuration-space wrench (3,) about ``cg`` in units of ``rho``.
    mu, cg, rho:
        Friction coefficient, center of gravity (input frame), radius of gyration.
    """
    mu = _check_mu(mu)
    F = _check_applied(applied)
    M = contact_force_cone(contacts, mclass.modes, mu, cg, rho)
    E, G = class_twist_constraints(contacts, mclass, cg, rho)
    return _solve_class(mclass, M, E, G, F, cg, rho)


def _check_applied(applied: Any) -> np.ndarray:
    F = np.asarray(applied, dtype=float)
    if F.shape != (3,) or not np.all(np.isfinite(F)):
        raise InputError("applied", applied, "a finite wrench (fx, fy, tau/rho)")
    return F


def _solve_class(
    mclass: MotionClass,
    M: np.ndarray,
    E: np.ndarray,
    G: np.ndarray,
    F: np.ndarray,
    cg: Any,
    rho: float,
) -> ClassFeasibility:
    """The margin LP; variables ``(a[3], c[N], lambda, tau)``, all free, bounds as rows."""
    N, me, mg = M.shape[1], E.shape[0], G.shape[0]
    n = 3 + N + 2
    ic, il, it = 3, 3 + N, 4 + N
    A_eq = np.zeros((3 + me, n))
    A_eq[:3, :3] = np.eye(3)
    A_eq[:3, ic:il] = -M
    A_eq[:3, il] = -F
    A_eq[3:, :3] = E
    m_ub = N + 2 + mg + 8
    A_ub = np.zeros((m_ub, n))
    b_ub = np.zeros(m_ub)
    A_ub[np.arange(N), ic + np.arange(N)] = -1.0  # c >= 0
    A_ub[N, il] = -1.0  # lambda >= 0
    A_ub[N + 1, il], A_ub[N + 1, it] = -1.0, 1.0  # tau <= lambda
    r = N + 2
    A_ub[r:r + mg, :3] = -G  # tau <= G a
    A_ub[r:r + mg, it] = 1.0
    r += mg
    A_ub[r:r + 3, :3] = np.eye(3)  # |a|_inf <= 1
    A_ub[r + 3:r + 6, :3] = -np.eye(3)
    A_ub[r + 6, il] = 1.0  # lambda <= 1
    A_ub[r + 7, it] = 1.0  # tau <= 1
    b_ub[r:] = 1.0
    q = np.zeros(n)
    q[it] = -1.0
    b_eq = np.zeros(3 + me)
    res = _solver(n, 3 + me, m_ub).solve(q, A_eq, b_eq, A_ub, b_ub)
    ok, tau = _certified(res, A_eq, A_ub, b_ub, it)
    if not ok and res.method == "clarabel" and tau > MOTION_TOL:
        # a margin without a certificate: ask the simplex (vertex solutions, exact residuals)
        res = _lp_highs(q, A_eq, b_eq, A_ub, b_ub, False, res.solver_status)
        ok, tau = _certified(res, A_eq, A_ub, b_ub, it)
    if res.x is None:  # cannot happen: tau = 0 is always feasible
        return ClassFeasibility(mclass, False, float("nan"), None, None, res.method)
    a = np.asarray(res.x[:3], dtype=float)
    center = None
    if ok and mclass.sense != 0 and abs(a[2]) > 0:
        g = np.asarray(cg, dtype=float)
        center = np.array([g[0] - rho * a[1] / a[2], g[1] + rho * a[0] / a[2]])
    return ClassFeasibility(mclass, ok, tau, a if ok else None, center, res.method)


def _certified(res: Any, A_eq: np.ndarray, A_ub: np.ndarray, b_ub: np.ndarray, it: int):
    """(verdict, margin): margin > MOTION_TOL and the witness's recomputed constraint
    violations are below CERT_TOL times its margin (the witness, scaled to margin 1, is genuine)."""
    if res.status != "optimal" or res.x is None:
        return False, float("nan")
    x = np.asarray(res.x, dtype=float)
    tau = float(x[it])
    if not tau > MOTION_TOL:
        return False, tau
    eq_res = float(np.max(np.abs(A_eq @ x))) if len(A_eq) else 0.0
    ub_res = float(np.max(A_ub @ x - b_ub, initial=0.0))
    return max(eq_res, ub_res) <= CERT_TOL * tau, tau


_CLASS_CACHE: dict[bytes, tuple[MotionClass, ...]] = {}
_CLASS_CACHE_SIZE = 4096


def _classes(contacts: Sequence[PointContact]) -> tuple[MotionClass, ...]:
    """Enumerated classes, memoized on the exact contact data (pure kinematics)."""
    key = np.concatenate([np.r_[c.point, c.normal] for c in contacts]).tobytes()
    got = _CLASS_CACHE.get(key)
    if got is None:
        if len(_CLASS_CACHE) >= _CLASS_CACHE_SIZE:
            _CLASS_CACHE.clear()
        got = _CLASS_CACHE[key] = enumerate_motion_classes(contacts)
    return got


def feasible_classes(
    contacts: Sequence[Any], applied: Any, mu: float, cg: Any, rho: float
) -> tuple[ClassFeasibility, ...]:
    r""":func:`class_feasibility` for every admissible class of the contacts.

    The contact wrenches are computed once: :math:`N_i, T_i` (eq. (2.1), (2.2)) and the cone
    edges :math:`N_i \pm \mu T_i` (the wrench map is linear in the force).
    """
    mu = _check_mu(mu)
    F = _check_applied(applied)
    cs = [c if isinstance(c, PointContact) else PointContact.create(*c) for c in contacts]
    Nw = np.array([normal_wrench(c.point, c.normal, cg, rho) for c in cs])
    Tw = np.array([tangent_wrench(c.point, c.normal, cg, rho) for c in cs])
    e3 = np.array([0.0, 0.0, 1.0])
    out = []
    for mc in _classes(cs):
        cols, eq, strict = [], [], []
        if mc.kind == "stick":
            eq = [np.eye(3)[0], np.eye(3)[1], e3]
        for i, ch in enumerate(mc.modes):
            if ch in "lf":
                cols.append(Nw[i] + mu * Tw[i])
            if ch in "rf":
                cols.append(Nw[i] - mu * Tw[i])
            if mc.kind == "stick":
                continue
            if ch == "b":
                strict.append(Nw[i])
                continue
            eq.append(Nw[i])
            if ch == "f":
                eq.append(Tw[i])
            else:
                strict.append(-Tw[i] if ch == "l" else Tw[i])
        if mc.kind != "stick":
            (eq if mc.sense == 0 else strict).append(e3 if mc.sense == 0 else mc.sense * e3)
        M = np.array(cols, dtype=float).reshape(-1, 3).T
        E = np.array(eq, dtype=float).reshape(-1, 3)
        G = np.array(strict, dtype=float).reshape(-1, 3)
        out.append(_solve_class(mc, M, E, G, F, cg, rho))
    return tuple(out)


def twist_in_cone(twist: Any, cf: Any, applied: Any, method: str = "facets") -> bool:
    r"""Eq. (2.3) for one postulated twist: :math:`a \in CF \oplus F_A` (Sec. 2.4 containment).

    >>> bool(twist_in_cone([0, -1, 0], np.zeros((3, 0)), [0, -1, 0]))   # free fall
    True
    """
    cf = np.asarray(cf, dtype=float).reshape(3, -1)
    M = np.column_stack([cf, np.asarray(applied, dtype=float)])
    return bool(contains(M, np.asarray(twist, dtype=float), method=method).contained)


# ============================================================================ part on a palm
def palm_contacts(part: Part, edge: Any) -> tuple[PointContact, PointContact]:
    """The two vertex contacts of edge ``edge`` resting on a palm (first vertex first)."""
    e = part.edge(edge)
    n = e.inward_normal
    return PointContact.create(e.start, n), PointContact.create(e.end, n)


def palm_gravity(part: Part, edge: Any, tilt: float) -> np.ndarray:
    r"""Unit weight as a configuration-space wrench in the part's frame, palm tilted by ``tilt``.

    :math:`F_A = -(\sin\beta\, d + \cos\beta\, n,\ 0)` (applied at the CG: no torque).
    """
    e = part.edge(edge)
    b = real_number(tilt, "tilt", "a finite angle in radians")
    up = math.sin(b) * e.direction + math.cos(b) * e.inward_normal
    return np.array([-up[0], -up[1], 0.0])


def motion_label(mclass: MotionClass) -> str:
    """``stick`` (all f), ``slide`` (translation, every contact sliding the same way), ``roll``
    (rotation about a contact point: one ``f``, the others break), otherwise ``other``."""
    m = mclass.modes
    if mclass.kind == "stick":
        return "stick"
    if mclass.kind == "translation" and len(set(m)) == 1 and m[0] in "lr":
        return "slide"
    if mclass.kind == "point" and m.count("f") == 1 and set(m) <= {"f", "b"}:
        return "roll"
    return "other"


@dataclass(frozen=True)
class FeasibleMotion:
    """One feasible motion of :func:`feasible_motions` (``to_dict`` = the CLI contract)."""

    motion: str
    modes: str
    center: np.ndarray | None
    sense: str | None
    kind: str
    margin: float

    def to_dict(self) -> dict[str, Any]:
        return {
            "motion": self.motion,
            "modes": self.modes,
            "center": None if self.center is None else self.center.tolist(),
            "sense": self.sense,
        }


@dataclass(frozen=True)
class MotionsResult:
    """Feasible quasistatic motions of a part resting on one edge on a tilted palm.

    ``to_dict()`` is the ``quasistatic motions --json`` contract:
    ``{"feasible": [{"motion", "modes", "center", "sense"}], "classes_tested": int}``.
    """

    part: str
    edge: int
    tilt: float
    mu: float
    feasible: tuple[FeasibleMotion, ...]
    classes_tested: int
    verdicts: tuple[ClassFeasibility, ...] = field(repr=False, default=())

    def motions(self) -> set[str]:
        return {m.motion for m in self.feasible}

    def has(self, motion: str, modes: str | None = None) -> bool:
        return any(
            m.motion == motion and (modes is None or m.modes == modes) for m in self.feasible
        )

    def to_dict(self) -> dict[str, Any]:
        return {
            "feasible": [m.to_dict() for m in self.feasible],
            "classes_tested": self.classes_tested,
        }


def feasible_motions(part: Part, edge: Any, tilt: float, mu: float) -> MotionsResult:
    r"""Feasible motions of ``part`` resting on ``edge`` on one palm tilted by ``tilt``.

    Every admissible class of the two vertex contacts (:mod:`quasistatic.reuleaux`) is tested
    with the LP of eq. (2.3) under the part's weight. ``modes`` lists the first vertex, then the
    second; ``center`` is in the part's input frame (the fixed vertex for a roll, an LP witness
    for a class with a region of centers, ``None`` for translations and sticking).

    >>> from quasistatic.part import builtin_part
    >>> r = feasible_motions(builtin_part("rectangle-3x2"), 0, 0.3, 0.5)
    >>> [(m.motion, m.modes) for m in r.feasible], r.classes_tested
    ([('stick', 'ff')], 12)
    >>> sorted(m.modes for m in feasible_motions(builtin_part("square"), 0, 0.6, 0.2).feasible)
    ['ll']
    """
    require_part(part)
    mu = _check_mu(mu)
    contacts = palm_contacts(part, edge)
    F = palm_gravity(part, edge, tilt)
    verdicts = feasible_classes(contacts, F, mu, part.cg, part.radius_of_gyration)
    out = []
    for v in verdicts:
        if not v.feasible:
            continue
        c = v.mclass
        center = c.center if c.kind == "point" else v.center
        out.append(FeasibleMotion(motion_label(c), c.modes,
                                  None if center is None else center.copy(),
                                  _SENSE[c.sense], c.kind, v.margin))
    if not out:  # some motion (sticking included) always satisfies eq. (2.3): never say none
        methods = sorted({v.lp_method for v in verdicts})
        raise SolverError("/".join(methods), "no motion class certified",
                          f"edge {int(edge)}, tilt {float(tilt):g}, mu {mu:g}: no class has a "
                          f"margin above MOTION_TOL = {MOTION_TOL:g}; the tilt is within "
                          "round-off of a boundary between motions, or the LPs are "
                          "ill-conditioned for this part")
    return MotionsResult(part.name, int(edge), float(tilt), mu, tuple(out), len(verdicts),
                         verdicts)

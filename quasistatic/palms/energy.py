r"""Potential energy of a part in two-palm contact, its equilibria and frictionless descent.

Model (Sec. 3.1 of the thesis; frictionless palms, quasistatic motion)
------------------------------------------------------------------------
For a cone :math:`(\phi, \beta)` and a part orientation :math:`\theta` (conventions of
:mod:`quasistatic.palms.manipulator`) the lowest pose touches both palms, and the CG height is

.. math::

    U(\theta) = c_L\, s_L(\theta) + c_R\, s_R(\theta), \qquad
    c_L = \frac{\sin(\delta + \beta)}{2 \sin(\phi/2) \sin\delta}, \quad
    c_R = \frac{\sin(\delta - \beta)}{2 \sin(\phi/2) \sin\delta}, \quad
    \delta = \frac{\pi - \phi}{2}

(solve :math:`n_L \cdot c = s_L`, :math:`n_R \cdot c = s_R` for the CG's height; at
:math:`\phi = \pi`, :math:`c_L = c_R = 1/2`). :math:`s_P(\theta) = \max_k g_{P,k}(\theta)`,
:math:`g_{P,k} = -n_P \cdot R(\theta)(p_k - g)`. Between two consecutive *breakpoints* (an edge flat
on a palm) the contact vertices are fixed and :math:`U = A\cos\theta + B\sin\theta`: a sinusoid
*without constant term*, because both palm lines pass through the hinge. Hence
:math:`U'' = -U < 0` wherever :math:`U > 0` (the CG is strictly above the hinge inside an upward
cone), so every critical point inside a piece is a maximum: each contact pair's curve is monotone
or has a single interior maximum (Appendix A, Thm. 17/19). At a breakpoint the max-of-functions
has a convex kink, so minima sit at breakpoints only: a stable part always has an edge flat on a
palm.

Frictionless quasistatic descent: the part slides down :math:`U(\theta)` (at fixed cone) to the
local minimum of its basin (:func:`descend`).

>>> import math
>>> from quasistatic.part import builtin_part
>>> sq = builtin_part("square")
>>> round(potential_energy(sq, 0.0, math.pi, 0.0), 12)          # flat floor: CG height 1/2
0.5
>>> eq = equilibria(sq, math.pi / 2, 0.0)
>>> [round(t, 6) for t in eq.stable]                              # square wedged in a right angle
[-2.356194, -0.785398, 0.785398, 2.356194]
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import InputError
from ..numbers import is_real
from ..part import Part
from .manipulator import (
    FLAT_TOL,
    check_cone,
    check_palm,
    palm_angles,
    wrap_angle,
)

__all__ = [
    "SLOPE_TOL",
    "ANGLE_TOL",
    "SLIVER_TOL",
    "REST_TOL",
    "TRACK_TOL",
    "Equilibria",
    "EnergyPiece",
    "potential_energy",
    "energy_slopes",
    "equilibria",
    "energy_pieces",
    "breakpoints",
    "descend",
    "resting_node",
    "is_local_minimum",
    "symbolic_weights",
]

#: Relative slope tolerance (times the part's size): dU/dtheta is a sum of a few O(size) products,
#: so |slope| below 1e-10 * size is round-off and the point is treated as flat (an equilibrium).
SLOPE_TOL = 1e-10

#: Two breakpoints closer than this (rad) coincide (four-point contact, or the flat floor); ties
#: of the support function within this relative amount count as simultaneous contacts.
ANGLE_TOL = 1e-9

#: An orientation within this (rad) of a breakpoint has that edge flat on that palm
#: (:func:`resting_node`); user-supplied angles may carry printed-decimal round-off.
REST_TOL = 1e-7

#: Labelling tolerance (rad) inside the executor and the event-driven tilt: descend() returns a
#: breakpoint value itself, equal to the formula's value up to ~1e-15, while two *different*
#: breakpoints can pass within 1e-9 of each other during a squeeze (near four-point contact).
TRACK_TOL = 1e-12

_MAX_PIECES_FACTOR = 4  # descend visits at most this many times 2m breakpoints (safety bound)


class _Geometry:
    """Per-part arrays: hull vectors from the CG, their quarter-turns, edge angles."""

    __slots__ = ("r", "jr", "alpha", "m", "size", "rx", "ry", "jx", "jy", "rl", "jl")

    def __init__(self, part: Part) -> None:
        self.r = np.ascontiguousarray(part.hull_vertices - part.cg, dtype=float)
        self.jr = np.column_stack([-self.r[:, 1], self.r[:, 0]])
        self.m = len(self.r)
        d = np.roll(self.r, -1, axis=0) - self.r
        self.alpha = np.arctan2(d[:, 1], d[:, 0])
        self.size = part.size
        # the coordinates as contiguous columns and as Python lists, for the support products
        # x_k m_x + y_k m_y of _support and _one_sided
        self.rx, self.ry = self.r[:, 0].copy(), self.r[:, 1].copy()
        self.jx, self.jy = self.jr[:, 0].copy(), self.jr[:, 1].copy()
        self.rl, self.jl = self.r.tolist(), self.jr.tolist()


class _Cone:
    """Per-cone scalars: palm angles, inward normals, the energy weights c_L, c_R."""

    __slots__ = ("phi", "beta", "psi_l", "psi_r", "n_l", "n_r", "c_l", "c_r", "flat")

    def __init__(self, phi: float, beta: float) -> None:
        self.phi, self.beta = phi, beta
        self.psi_l, self.psi_r = palm_angles(phi, beta)
        self.n_l = (math.sin(self.psi_l), -math.cos(self.psi_l))
        self.n_r = (-math.sin(self.psi_r), math.cos(self.psi_r))
        delta = 0.5 * (math.pi - phi)
        self.flat = delta <= FLAT_TOL
        if self.flat:
            self.c_l = self.c_r = 0.5
        else:
            k = 2.0 * math.sin(0.5 * phi) * math.sin(delta)
            self.c_l = math.sin(delta + beta) / k
            self.c_r = math.sin(delta - beta) / k

    def breakpoint(self, alpha: float, palm: str) -> float:
        return wrap_angle(self.psi_l + math.pi - alpha if palm == "left" else self.psi_r - alpha)


#: Hull size up to which :func:`_one_sided` runs on Python floats (a list of a few dozen
#: products costs less than the numpy calls' overhead); both forms give the same bits.
_SCALAR_SUPPORT_MAX = 48


def _support(geo: _Geometry, n: tuple[float, float], theta: float
             ) -> tuple[float, np.ndarray, np.ndarray]:
    r"""g_k = -n . R(theta) r_k and g_k' for all hull vertices.

    Every product is :math:`x_k m_x + y_k m_y` with :math:`m = -R(\theta)^T n`, two roundings
    and an add, as in the executor's fused probes (``simulate._rests_at``) and the batched
    tilt (``partition._support_at``): not a matrix product, whose BLAS kernel may fuse the
    multiply-add and round differently on different machines."""
    c, s = math.cos(theta), math.sin(theta)
    mx, my = -(c * n[0] + s * n[1]), -(-s * n[0] + c * n[1])  # -R(theta)^T n
    g = geo.rx * mx + geo.ry * my
    dg = geo.jx * mx + geo.jy * my
    return float(g.max()), g, dg


def _one_sided(geo: _Geometry, n: tuple[float, float], theta: float
               ) -> tuple[float, float, float, int, int]:
    r"""(s, left derivative, right derivative, active vertex on the left, on the right).

    The support :math:`s = \max_k g_k` (:func:`_support`'s products) and, among the vertices
    tied with it within ``ANGLE_TOL * size``, the smallest and largest :math:`g_k'` and the
    first vertex that has each. Small hulls run on Python floats, large ones on arrays: the
    same operations, so the same bits."""
    c, s = math.cos(theta), math.sin(theta)
    mx, my = -(c * n[0] + s * n[1]), -(-s * n[0] + c * n[1])  # -R(theta)^T n
    tie = ANGLE_TOL * geo.size
    if geo.m <= _SCALAR_SUPPORT_MAX:
        g = [x * mx + y * my for x, y in geo.rl]
        smax = max(g)
        k = g.index(smax)
        lim = smax - tie
        ties = [i for i, v in enumerate(g) if v >= lim]
        jl = geo.jl
        if len(ties) == 1:
            j = jl[k]
            d = j[0] * mx + j[1] * my
            return smax, d, d, k, k
        ds = [jl[i][0] * mx + jl[i][1] * my for i in ties]
        lo, hi = min(ds), max(ds)
        return smax, lo, hi, ties[ds.index(lo)], ties[ds.index(hi)]
    ga = geo.rx * mx + geo.ry * my
    k = int(ga.argmax())
    smax = float(ga[k])
    ta = np.flatnonzero(ga >= smax - tie)
    if ta.size == 1:  # one contact vertex: the common case, no tie-breaking needed
        d = float(geo.jx[k] * mx + geo.jy[k] * my)
        return smax, d, d, k, k
    da = geo.jx[ta] * mx + geo.jy[ta] * my
    kl, kr = int(ta[int(np.argmin(da))]), int(ta[int(np.argmax(da))])
    return smax, float(da.min()), float(da.max()), kl, kr


def _slopes(geo: _Geometry, cone: _Cone, theta: float) -> tuple[float, float, float, tuple, tuple]:
    """U, U'(theta-), U'(theta+), (left-vertex, right-vertex) active below and above theta."""
    s_l, dl_l, dr_l, kl_l, kr_l = _one_sided(geo, cone.n_l, theta)
    s_r, dl_r, dr_r, kl_r, kr_r = _one_sided(geo, cone.n_r, theta)
    u = cone.c_l * s_l + cone.c_r * s_r
    return (u, cone.c_l * dl_l + cone.c_r * dl_r, cone.c_l * dr_l + cone.c_r * dr_r,
            (kl_l, kl_r), (kr_l, kr_r))


def _breakpoints(geo: _Geometry, cone: _Cone) -> np.ndarray:
    """All 2m breakpoints, wrapped to (-pi, pi]: first the m left ones, then the m right ones."""
    raw = np.concatenate([cone.psi_l + math.pi - geo.alpha, cone.psi_r - geo.alpha])
    return np.mod(raw + math.pi, 2.0 * math.pi) - math.pi


def _cone(phi: float, beta: float) -> _Cone:
    p, b = check_cone(phi, beta)
    return _Cone(p, b)


def _theta(theta: Any) -> float:
    if not is_real(theta):
        raise InputError("theta", theta, "a finite part orientation (radians)")
    t = float(theta)
    if not math.isfinite(t):
        raise InputError("theta", theta, "a finite part orientation (radians)")
    return t


def potential_energy(part: Part, theta: Any, phi: float, beta: float) -> Any:
    r"""CG height :math:`U(\theta)` of ``part`` in two-palm contact in the cone ``(phi, beta)``.

    .. math::

        U(\theta) = \frac{\cos(\beta - \phi/2)}{\sin\phi}\, s_L(\theta)
                   + \frac{\cos(\beta + \phi/2)}{\sin\phi}\, s_R(\theta),
        \qquad s_P(\theta) = \max_k\, -n_P \cdot R(\theta)(p_k - g)

    (:math:`U = s_L = s_R` at :math:`\phi = \pi`). ``theta`` (rad, the part's rotation from its
    input frame) may be a float or an array (then an array is returned). Units: the part's length
    unit (energy per unit weight); the hinge is at height 0.
    """
    cone = _cone(phi, beta)
    geo = _Geometry(part)
    if np.ndim(theta) == 0:
        t = _theta(theta)
        return cone.c_l * _support(geo, cone.n_l, t)[0] + cone.c_r * _support(geo, cone.n_r, t)[0]
    th = np.asarray(theta, dtype=float)
    c, s = np.cos(th)[..., None], np.sin(th)[..., None]
    out = 0.0
    for n, w in ((cone.n_l, cone.c_l), (cone.n_r, cone.c_r)):
        mx, my = c * n[0] + s * n[1], -s * n[0] + c * n[1]
        g = -(geo.r[:, 0] * mx + geo.r[:, 1] * my)
        out = out + w * g.max(axis=-1)
    return out


def energy_slopes(part: Part, theta: float, phi: float, beta: float) -> tuple[float, float]:
    """One-sided derivatives :math:`(U'(\\theta^-), U'(\\theta^+))` (equal off breakpoints)."""
    cone = _cone(phi, beta)
    _, dl, dr, _, _ = _slopes(_Geometry(part), cone, _theta(theta))
    return dl, dr


def breakpoints(part: Part, phi: float, beta: float) -> tuple[tuple[float, int, str], ...]:
    """``(theta, edge, palm)`` for every edge flat on every palm, sorted by theta."""
    cone = _cone(phi, beta)
    geo = _Geometry(part)
    b = _breakpoints(geo, cone)
    m = geo.m
    rows = [(float(b[k]), k % m, "left" if k < m else "right") for k in range(2 * m)]
    return tuple(sorted(rows))


def _is_min(geo: _Geometry, cone: _Cone, theta: float) -> bool:
    _, dl, dr, _, _ = _slopes(geo, cone, theta)
    tol = SLOPE_TOL * geo.size
    return dl <= tol and dr >= -tol


def is_local_minimum(part: Part, theta: float, phi: float, beta: float) -> bool:
    """Whether :math:`U` has a (weak) local minimum at ``theta``: U'(theta-) <= 0 <= U'(theta+)."""
    return _is_min(_Geometry(part), _cone(phi, beta), _theta(theta))


@dataclass(frozen=True)
class EnergyPiece:
    r"""A smooth piece of :math:`U`: contact vertices fixed, :math:`U = A\cos\theta + B\sin\theta`.

    ``lo < hi`` (rad, ``hi`` may exceed pi by the wrap); ``left_vertex``/``right_vertex`` are hull
    vertex indices touching the left/right palm.
    """

    lo: float
    hi: float
    left_vertex: int
    right_vertex: int
    a: float
    b: float

    def value(self, theta: Any) -> Any:
        return self.a * np.cos(theta) + self.b * np.sin(theta)

    def critical_points(self) -> tuple[float, ...]:
        """Critical points of the sinusoid strictly inside (lo, hi)."""
        if self.a == 0.0 and self.b == 0.0:
            return ()
        t0 = math.atan2(self.b, self.a)  # U = R cos(theta - t0): critical at t0 + k pi
        out = []
        for k in range(-4, 5):
            t = t0 + k * math.pi
            if self.lo + ANGLE_TOL < t < self.hi - ANGLE_TOL:
                out.append(t)
        return tuple(out)

    def to_dict(self) -> dict[str, Any]:
        return {"lo": self.lo, "hi": self.hi, "left_vertex": self.left_vertex,
                "right_vertex": self.right_vertex, "a": self.a, "b": self.b}


def _pieces(geo: _Geometry, cone: _Cone) -> list[EnergyPiece]:
    b = np.sort(_breakpoints(geo, cone))
    # merge coincident breakpoints
    pts: list[float] = []
    for x in b:
        if not pts or x - pts[-1] > ANGLE_TOL:
            pts.append(float(x))
    if len(pts) > 1 and pts[0] + 2.0 * math.pi - pts[-1] <= ANGLE_TOL:
        pts.pop()
    out = []
    for i, lo in enumerate(pts):
        hi = pts[i + 1] if i + 1 < len(pts) else pts[0] + 2.0 * math.pi
        mid = 0.5 * (lo + hi)
        u, _, du, _, (kl, kr) = _slopes(geo, cone, mid)
        a = u * math.cos(mid) - du * math.sin(mid)
        bb = u * math.sin(mid) + du * math.cos(mid)
        out.append(EnergyPiece(lo, hi, kl, kr, a, bb))
    return out


def energy_pieces(part: Part, phi: float, beta: float) -> tuple[EnergyPiece, ...]:
    """The smooth pieces of :math:`U` over one turn, in increasing theta (Appendix A's curves)."""
    return tuple(_pieces(_Geometry(part), _cone(phi, beta)))


@dataclass(frozen=True)
class Equilibria:
    """Stable (local minima) and unstable (local maxima) orientations of U at a fixed cone.

    ``stable_nodes[i]`` is :func:`resting_node` of ``stable[i]``.
    """

    opening: float
    tilt: float
    stable: tuple[float, ...]
    unstable: tuple[float, ...]
    stable_nodes: tuple[tuple[int, str] | None, ...]

    def to_dict(self) -> dict[str, Any]:
        return {
            "opening": self.opening,
            "tilt": self.tilt,
            "stable": list(self.stable),
            "unstable": list(self.unstable),
            "stable_nodes": [None if n is None else {"edge": n[0], "palm": n[1]}
                             for n in self.stable_nodes],
        }


def equilibria(part: Part, phi: float, beta: float) -> Equilibria:
    r"""Stable and unstable equilibria of ``part`` in the cone ``(phi, beta)`` (Fig. 3.3).

    Stable: breakpoints with :math:`U'(\theta^-) \le 0 \le U'(\theta^+)`. Unstable: interior
    critical points of the pieces (all maxima, Appendix A). Angles in :math:`(-\pi, \pi]`, sorted.
    """
    cone = _cone(phi, beta)
    geo = _Geometry(part)
    pieces = _pieces(geo, cone)
    stable: list[float] = []
    for p in pieces:
        if _is_min(geo, cone, p.lo) and all(abs(wrap_angle(p.lo - t)) > ANGLE_TOL for t in stable):
            stable.append(p.lo)
    unstable = []
    for p in pieces:
        for t in p.critical_points():
            if p.value(t) > 0:  # a maximum (U'' = -U)
                unstable.append(wrap_angle(t))
    st = tuple(float(wrap_angle(t)) for t in stable)
    st = tuple(sorted(st))
    nodes = tuple(_resting(geo, cone, t, None) for t in st)
    return Equilibria(cone.phi, cone.beta, st, tuple(sorted(unstable)), nodes)


#: The descent's fallback step rule (rad): a breakpoint beyond this is the next one even within
#: ANGLE_TOL. Far above the round-off of a breakpoint reached by a step (~1e-14 at unwrapped
#: orientations of a few turns), far below ANGLE_TOL.
SLIVER_TOL = 1e-12


def _next_breakpoint(bps: np.ndarray, theta: float, direction: int, skip: float = ANGLE_TOL
                     ) -> float:
    """The nearest breakpoint strictly beyond theta (by ``skip``) in the given direction."""
    d = np.mod(direction * (bps - theta), 2.0 * math.pi)
    d = d[d > skip]
    if d.size == 0:
        return theta + direction * 2.0 * math.pi
    return theta + direction * float(d.min())


def _transfer_ahead(geo: _Geometry, cone: _Cone, bps: np.ndarray, theta: float, direction: int,
                    kl: int, kr: int, skip: float = ANGLE_TOL) -> bool:
    """Whether the piece ahead is a sliding transfer of edge ``kl`` across the hinge.

    That piece has the edge's first vertex on the left palm and its second on the right palm
    (the edge bridges the corner), and it runs from the edge lying flat on one palm (its other
    end at the hinge) to the same edge lying flat on the other palm.
    """
    if kr != (kl + 1) % geo.m or not _edge_flat_at(geo, cone, kl, theta):
        return False
    return _edge_flat_at(geo, cone, kl, _next_breakpoint(bps, theta, direction, skip))


def _descend(geo: _Geometry, cone: _Cone, theta: float, forbid_transfer: bool = False
             ) -> tuple[float, bool]:
    """Descend U from theta; returns (final theta, whether a sliding transfer was crossed)."""
    theta, crossed, _ = _descend_to(geo, cone, theta, forbid_transfer)
    return theta, crossed


def _descend_to(geo: _Geometry, cone: _Cone, theta: float, forbid_transfer: bool = False
                ) -> tuple[float, bool, float | None]:
    """:func:`_descend`, and the unwrapped orientation where it found ``_is_min`` true (None if
    it stopped elsewhere): when that equals the returned orientation, ``_is_min`` there is True
    without recomputing it (the same slopes of the same arguments).

    The descent steps from breakpoint to breakpoint, skipping those within ANGLE_TOL ahead
    (coincident ones). Two breakpoints of different palms can lie just within ANGLE_TOL of each
    other while the support's tie rule (``ANGLE_TOL * size`` on the support values) still tells
    them apart, so the slopes see the sliver between them as a piece that the step then skips:
    near such a pair (a regular part whose edges lie almost flush on both palms) the descent can
    jump over the sliver's minimum again and again. A descent that finds no minimum within its
    budget of pieces is therefore done again stepping to every breakpoint beyond
    :data:`SLIVER_TOL`, which visits the sliver."""
    try:
        return _descend_pieces(geo, cone, theta, forbid_transfer, ANGLE_TOL)
    except _NoMinimum:
        pass
    try:
        return _descend_pieces(geo, cone, theta, forbid_transfer, SLIVER_TOL)
    except _NoMinimum as err:
        raise InputError("theta", theta, "an orientation from which U descends to a minimum"
                         ) from err


class _NoMinimum(Exception):
    """A descent that found no minimum within its budget of pieces (internal)."""


def _descend_pieces(geo: _Geometry, cone: _Cone, theta: float, forbid_transfer: bool,
                    skip: float) -> tuple[float, bool, float | None]:
    """:func:`_descend_to` with breakpoints within ``skip`` ahead skipped."""
    bps = _breakpoints(geo, cone)
    tol = SLOPE_TOL * geo.size
    m = geo.m
    crossed = False
    for _ in range(_MAX_PIECES_FACTOR * 2 * m + 4):
        u, dl, dr, below, above = _slopes(geo, cone, theta)
        down_plus, down_minus = dr < -tol, dl > tol
        if down_plus and down_minus:
            direction = 1 if -dr >= dl else -1
        elif down_plus:
            direction = 1
        elif down_minus:
            direction = -1
        else:
            return wrap_angle(theta), crossed, (theta if dl <= tol and dr >= -tol else None)
        kl, kr = above if direction > 0 else below
        if _transfer_ahead(geo, cone, bps, theta, direction, kl, kr, skip):
            if forbid_transfer:
                # the device's obstruction at the hinge holds the part (no sliding transfer)
                return wrap_angle(theta), crossed, None
            crossed = True
        nxt = _next_breakpoint(bps, theta, direction, skip)
        # Appendix A: no interior minimum on a piece (kept as a guard against degenerate input)
        du = dr if direction > 0 else dl
        a = u * math.cos(theta) - du * math.sin(theta)
        b = u * math.sin(theta) + du * math.cos(theta)
        stop = _interior_min(a, b, theta, nxt)
        if stop is not None:
            return wrap_angle(stop), crossed, None
        theta = nxt
    raise _NoMinimum


def _edge_flat_at(geo: _Geometry, cone: _Cone, edge: int, theta: float) -> bool:
    a = float(geo.alpha[edge])
    return any(abs(wrap_angle(theta - cone.breakpoint(a, p))) <= REST_TOL
               for p in ("left", "right"))


def _interior_min(a: float, b: float, t0: float, t1: float) -> float | None:
    lo, hi = min(t0, t1), max(t0, t1)
    tc = math.atan2(b, a)
    for k in range(-4, 5):
        t = tc + k * math.pi
        if lo + ANGLE_TOL < t < hi - ANGLE_TOL and a * math.cos(t) + b * math.sin(t) < 0:
            return t
    return None


def descend(part: Part, theta0: float, phi: float, beta: float, *,
            sliding_transfer: bool = True) -> float:
    r"""Frictionless quasistatic settling: follow :math:`-U'(\theta)` from ``theta0`` to a minimum.

    The part slides down the piecewise-sinusoidal :math:`U` at the fixed cone ``(phi, beta)``;
    it stops at the first local minimum (a breakpoint: an edge flat on a palm). At an exact
    maximum it leaves on the steeper side. With ``sliding_transfer=False`` the device has an
    obstruction at the hinge: the part also stops where an edge lying flat on one palm, its end
    at the hinge, would slide across the hinge onto the other palm (the piece ahead has that
    edge's first vertex on the left palm and its second on the right, and ends with the same edge
    flat on the other palm). Returns the final orientation in :math:`(-\pi, \pi]`.
    """
    return _descend(_Geometry(part), _cone(phi, beta), _theta(theta0), not sliding_transfer)[0]


def _flat_edges(geo: _Geometry, cone: _Cone, theta: float, tol: float) -> list[tuple[int, str]]:
    bps = _breakpoints(geo, cone)
    d = np.abs(np.mod(bps - theta + math.pi, 2.0 * math.pi) - math.pi)
    m = geo.m
    return [(int(k) % m, "left" if k < m else "right") for k in np.flatnonzero(d <= tol)]


def _resting(geo: _Geometry, cone: _Cone, theta: float, prefer: str | None,
             tol: float = REST_TOL) -> tuple[int, str] | None:
    return _pick_resting(cone, _flat_edges(geo, cone, theta, tol), prefer)


def _pick_resting(cone: _Cone, cands: list[tuple[int, str]], prefer: str | None
                  ) -> tuple[int, str] | None:
    """:func:`_resting` given the flat edges ``cands`` (:func:`_flat_edges`)."""
    if not cands:
        return None
    if len(cands) == 1:
        return cands[0]
    if prefer is not None:
        pref = [c for c in cands if c[1] == prefer]
        if cone.flat and pref:
            return pref[0]
    slope_l = abs(math.pi - cone.psi_l)
    slope_r = abs(cone.psi_r)
    palms = [c[1] for c in cands]
    if "left" in palms and "right" in palms:
        if abs(slope_l - slope_r) <= ANGLE_TOL:
            best = prefer if prefer in ("left", "right") else "left"
        else:
            best = "left" if slope_l < slope_r else "right"
        return next(c for c in cands if c[1] == best)
    return cands[0]


def resting_node(part: Part, theta: float, phi: float, beta: float,
                 prefer: str | None = None) -> tuple[int, str] | None:
    """``(edge, palm)`` with that edge flat on that palm at orientation ``theta``, else None.

    None means the part touches each palm with a vertex only (never a minimum, Appendix A). When
    two edges are flat at once (four-point contact) the one on the palm nearer the horizontal is
    reported. At :math:`\\phi = \\pi` both palms lie on one line and the model cannot say which
    palm carries the part: ``prefer`` (the palm it was on) decides, else ``"left"``.
    """
    if prefer is not None:
        check_palm(prefer, "prefer")
    return _resting(_Geometry(part), _cone(phi, beta), _theta(theta), prefer)


def symbolic_weights() -> tuple[Any, Any, Any]:
    r"""sympy derivation of :math:`c_L, c_R`: solve :math:`n_L\cdot c = s_L,\ n_R\cdot c = s_R`.

    Returns ``(c_L, c_R, f)`` with the simplified sympy expressions in ``phi``, ``beta`` and the
    lambdified ``f(phi, beta) -> (c_L, c_R)`` (compared with the closed form in the tests).
    """
    import sympy as sp

    phi, beta, s_l, s_r, cx, cy = sp.symbols("phi beta s_L s_R c_x c_y", real=True)
    psi_l = (sp.pi + phi) / 2 + beta
    psi_r = (sp.pi - phi) / 2 + beta
    sol = sp.solve([sp.sin(psi_l) * cx - sp.cos(psi_l) * cy - s_l,
                    -sp.sin(psi_r) * cx + sp.cos(psi_r) * cy - s_r], [cx, cy], dict=True)[0]
    height = sp.expand(sol[cy])
    c_l = sp.simplify(sp.diff(height, s_l))
    c_r = sp.simplify(sp.diff(height, s_r))
    return c_l, c_r, sp.lambdify((phi, beta), (c_l, c_r), "math")

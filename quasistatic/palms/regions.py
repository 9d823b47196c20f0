r"""Equivalence regions (Def. 3.3), shadows (Fig. 3.6), tilts and fixed-theta squeezes, Thm. 8.

The equivalence region of ``(edge, palm)`` is the set of :math:`(\phi, \beta, \theta)` in which the
part rests stably with ``edge`` flat on ``palm``: :math:`\theta` is that edge's breakpoint (see
:mod:`quasistatic.palms.manipulator`) and it is a local minimum of :math:`U`
(:mod:`quasistatic.palms.energy`). Because
:math:`\theta = \beta - \tfrac{\epsilon}{2}\phi + \text{const}` there (eq. (3.3) of the thesis,
:math:`\epsilon = -1` left, +1 right) the region is a piece of a plane, and we work with its
*shadow* in the :math:`(\phi, \beta)` plane.

Per opening (Thm. 5)
--------------------
At fixed :math:`\phi` the whole scene rotates rigidly with :math:`\beta`, so the one-sided
derivatives :math:`g'_{P\pm}` of the support distances at the breakpoint do not depend on
:math:`\beta`; only the weights change:

.. math::

    U'(\theta_b^\pm) \propto g'_{L\pm}\sin(\delta + \beta) + g'_{R\pm}\sin(\delta - \beta),
    \qquad \delta = (\pi - \phi)/2 .

Each condition (:math:`U'(\theta_b^-) \le 0`, :math:`U'(\theta_b^+) \ge 0`) is a sinusoid in
:math:`\beta` with at most one zero on :math:`[-\delta, \delta]` (length < pi), so it holds on a
sub-interval touching one end; their intersection is one interval: a pure tilt between two points
of a region at the same opening stays inside (Thm. 5). :func:`tilt_range` gives it in closed form;
:func:`in_region` tests membership directly on :math:`U` (the two are compared in the tests).

Fixed-theta squeezes (Thm. 6) move along :math:`d\beta/d\phi = \epsilon/2`: the resting palm stays
fixed in the world and the other palm swings. The *baseline* :math:`\beta = -\epsilon(\pi-\phi)/2`
(resting palm horizontal) is such a line and lies in the region of every stable edge, which gives
Thm. 8's decomposition (:func:`decompose`): tilt to the baseline, squeeze along it, tilt back out.

>>> import math
>>> from quasistatic.part import builtin_part
>>> lo, hi = tilt_range(builtin_part("square"), 0, "left", math.pi / 2)
>>> round(lo, 6), round(hi, 6)          # the square stays wedged at every tilt of a right angle
(-0.785398, 0.785398)
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import InputError
from ..part import Part
from .energy import (
    SLOPE_TOL,
    _breakpoints,
    _Cone,
    _Geometry,
    _is_min,
    _one_sided,
    _transfer_ahead,
)
from .manipulator import (
    BETA_TOL,
    CONTACT_TOL,
    FLAT_TOL,
    baseline_tilt,
    beta_max,
    check_cone,
    check_opening,
    check_palm,
    palm_sign,
)

__all__ = [
    "DECOMPOSE_TOL",
    "SEGMENT_SAMPLES",
    "MotionStep",
    "RegionShadow",
    "in_region",
    "tilt_range",
    "region_shadow",
    "equivalence_regions",
    "other_palm_contacts",
    "vertex_equivalent",
    "is_pure_tilt",
    "is_fixed_theta_squeeze",
    "squeeze_tilt",
    "segment_in_region",
    "decompose",
]

#: Two control points whose openings (or fixed-theta offsets) differ by less than this (rad) are on
#: one pure tilt (one fixed-theta line); planners print points to ~1e-12, far below.
DECOMPOSE_TOL = 1e-9

#: Samples per segment for :func:`segment_in_region` (a direct check, independent of Thm. 5/6).
SEGMENT_SAMPLES = 64


def _point(p: Any, field: str) -> tuple[float, float]:
    try:
        a, b = p
    except (TypeError, ValueError) as err:
        raise InputError(field, p, "an (opening, tilt) pair") from err
    return check_cone(a, b, field)


def in_region(part: Part, edge: int, palm: str, phi: float, beta: float) -> bool:
    """Whether ``(phi, beta)`` is in the shadow of the region of ``(edge, palm)`` (Def. 3.3)."""
    e = part.edge(edge).index
    pm = check_palm(palm)
    p, b = check_cone(phi, beta)
    geo = _Geometry(part)
    cone = _Cone(p, b)
    return _is_min(geo, cone, cone.breakpoint(float(geo.alpha[e]), pm))


_TWO_PI = 2.0 * math.pi


def _nonneg_interval(p: float, q: float, lo: float, hi: float, tol: float
                     ) -> tuple[float, float] | None:
    r"""Sub-interval of [lo, hi] where :math:`f(b) = p \cos b + q \sin b \ge -tol` (the hull
    of the pieces where it holds; ``lo``, ``hi`` in (-pi/2, pi/2)).

    With :math:`f = R \cos(b - a)`, :math:`R = \sqrt{p^2 + q^2}`, :math:`a = atan2(q, p)`,
    :math:`f = -tol` at :math:`b = a \pm \arccos(-tol / R)` (mod 2 pi); for :math:`R \le tol`
    it holds everywhere. The interval ends at those crossings, so just past an end
    :math:`f < -tol`: the minimum test (``energy._is_min``, the same tolerance) fails there."""
    cuts = [lo, hi]
    r = math.hypot(p, q)
    if r > tol:
        a = math.atan2(q, p)
        w = math.acos(-tol / r)
        for c in (a - w, a + w):
            for shift in (-_TWO_PI, 0.0, _TWO_PI):
                z = c + shift
                if lo < z < hi:
                    cuts.append(z)
    cuts.sort()
    keep: list[tuple[float, float]] = []
    for a0, b0 in zip(cuts[:-1], cuts[1:], strict=True):
        mid = 0.5 * (a0 + b0)
        if p * math.cos(mid) + q * math.sin(mid) >= -tol:
            keep.append((a0, b0))
    if not keep:
        v = [x for x in (lo, hi) if p * math.cos(x) + q * math.sin(x) >= -tol]
        return (v[0], v[0]) if v else None
    return keep[0][0], keep[-1][1]


def _stay_interval(geo: _Geometry, edge: int, palm: str, phi: float,
                   forbid_transfer: bool = False) -> tuple[float, float] | None:
    """Tilts at which a part at (edge, palm)'s breakpoint stays there (closed form).

    Without ``forbid_transfer`` this is the region's tilt interval. With it, a side whose piece
    ahead is a (blocked) sliding transfer imposes no condition: the hinge holds the part.
    """
    d = beta_max(phi)
    if d <= FLAT_TOL:
        cone = _Cone(phi, 0.0)
        return (0.0, 0.0) if _is_min(geo, cone, cone.breakpoint(float(geo.alpha[edge]),
                                                                 palm)) else None
    cone = _Cone(phi, 0.0)
    th = cone.breakpoint(float(geo.alpha[edge]), palm)
    _, dl_l, dr_l, bl_l, ab_l = _one_sided(geo, cone.n_l, th)
    _, dl_r, dr_r, bl_r, ab_r = _one_sided(geo, cone.n_r, th)
    free_minus = free_plus = False
    if forbid_transfer:
        bps = _breakpoints(geo, cone)
        free_minus = _transfer_ahead(geo, cone, bps, th, -1, bl_l, bl_r)
        free_plus = _transfer_ahead(geo, cone, bps, th, 1, ab_l, ab_r)
    k = 2.0 * math.sin(0.5 * phi) * math.sin(d)
    tol = SLOPE_TOL * geo.size * k
    sd, cd = math.sin(d), math.cos(d)
    # x sin(d + b) + y sin(d - b) = (x + y) sin d cos b + (x - y) cos d sin b
    a = (-d, d) if free_minus else _nonneg_interval(-(dl_l + dl_r) * sd, -(dl_l - dl_r) * cd,
                                                     -d, d, tol)             # U'(-) <= 0
    b = (-d, d) if free_plus else _nonneg_interval((dr_l + dr_r) * sd, (dr_l - dr_r) * cd,
                                                    -d, d, tol)              # U'(+) >= 0
    if a is None or b is None:
        return None
    lo, hi = max(a[0], b[0]), min(a[1], b[1])
    if lo > hi + BETA_TOL:
        return None
    return lo, max(lo, hi)


def tilt_range(part: Part, edge: int, palm: str, phi: float) -> tuple[float, float] | None:
    r"""The interval :math:`[\beta_{lo}, \beta_{hi}]` of tilts in the region at opening ``phi``.

    None if no tilt keeps ``edge`` stably flat on ``palm`` at that opening. Closed form (see the
    module docstring); Thm. 5 is the statement that this set is one interval.
    """
    e = part.edge(edge).index
    pm = check_palm(palm)
    p = check_opening(phi)
    return _stay_interval(_Geometry(part), e, pm, p)


@dataclass(frozen=True)
class RegionShadow:
    """Sampled shadow of the region of ``(edge, palm)``: per opening the tilt interval (Fig. 3.6).

    ``lo[i]``/``hi[i]`` are None where the region is empty at ``openings[i]``.
    """

    edge: int
    palm: str
    stable_edge: bool
    openings: tuple[float, ...]
    lo: tuple[float | None, ...]
    hi: tuple[float | None, ...]

    def contains(self, phi: float, beta: float) -> bool:
        """Membership by linear interpolation of the sampled bounds (for plots; exact test:
        :func:`in_region`). False outside the sampled openings or next to an empty sample."""
        ph = self.openings
        i = int(np.searchsorted(ph, phi))
        if i < len(ph) and abs(ph[i] - phi) <= DECOMPOSE_TOL:
            lo, hi = self.lo[i], self.hi[i]
            return lo is not None and hi is not None and lo <= beta <= hi
        if i == 0 or i == len(ph):
            return False
        a, b = i - 1, i
        if None in (self.lo[a], self.hi[a], self.lo[b], self.hi[b]):
            return False
        w = (phi - ph[a]) / (ph[b] - ph[a])
        lo = (1 - w) * self.lo[a] + w * self.lo[b]  # type: ignore[operator]
        hi = (1 - w) * self.hi[a] + w * self.hi[b]  # type: ignore[operator]
        return lo <= beta <= hi

    def to_dict(self) -> dict[str, Any]:
        return {"edge": self.edge, "palm": self.palm, "stable_edge": self.stable_edge,
                "openings": list(self.openings), "lo": list(self.lo), "hi": list(self.hi)}


def region_shadow(part: Part, edge: int, palm: str, openings: Sequence[float] | None = None,
                  samples: int = 91) -> RegionShadow:
    """The shadow of ``(edge, palm)`` sampled at ``openings`` (default: ``samples`` in (0, pi])."""
    e = part.edge(edge).index
    pm = check_palm(palm)
    if openings is None:
        ph = tuple(float(x) for x in np.linspace(math.pi / samples, math.pi, samples))
    else:
        ph = tuple(check_opening(x, "openings") for x in openings)
    lo: list[float | None] = []
    hi: list[float | None] = []
    for p in ph:
        iv = tilt_range(part, e, pm, p)
        lo.append(None if iv is None else iv[0])
        hi.append(None if iv is None else iv[1])
    return RegionShadow(e, pm, part.edges[e].stable, ph, tuple(lo), tuple(hi))


def equivalence_regions(part: Part, samples: int = 91) -> tuple[RegionShadow, ...]:
    """Shadows of the regions of every (edge, palm) of ``part``, edges in order, left first."""
    return tuple(region_shadow(part, e.index, pm, samples=samples)
                 for e in part.edges for pm in ("left", "right"))


def other_palm_contacts(part: Part, edge: int, palm: str, phi: float) -> tuple[int, ...]:
    """Hull vertices touching the *other* palm while ``edge`` is flat on ``palm`` (any tilt)."""
    e = part.edge(edge).index
    pm = check_palm(palm)
    p = check_opening(phi)
    geo = _Geometry(part)
    cone = _Cone(p, 0.0)
    th = cone.breakpoint(float(geo.alpha[e]), pm)
    n = cone.n_r if pm == "left" else cone.n_l
    c, s = math.cos(th), math.sin(th)
    mx, my = c * n[0] + s * n[1], -s * n[0] + c * n[1]
    g = -(geo.r[:, 0] * mx + geo.r[:, 1] * my)
    return tuple(int(k) for k in np.flatnonzero(g >= g.max() - CONTACT_TOL * geo.size))


def vertex_equivalent(part: Part, edge: int, palm: str, a: Any, b: Any) -> bool:
    """Thm. 6's premise: the other palm touches the same vertex set at ``a`` and ``b``."""
    pa, pb = _point(a, "start"), _point(b, "end")
    return other_palm_contacts(part, edge, palm, pa[0]) == other_palm_contacts(part, edge, palm,
                                                                                pb[0])


def is_pure_tilt(a: Any, b: Any) -> bool:
    """Same opening (a pure tilt, Thm. 5)."""
    return abs(float(a[0]) - float(b[0])) <= DECOMPOSE_TOL


def squeeze_tilt(palm: str, start: Any, phi: float) -> float:
    r"""Tilt reached from ``start`` by a fixed-theta squeeze to opening ``phi``:
    :math:`\beta = \beta_0 + \tfrac{\epsilon}{2}(\phi - \phi_0)`."""
    return float(start[1]) + 0.5 * palm_sign(palm) * (float(phi) - float(start[0]))


def is_fixed_theta_squeeze(palm: str, a: Any, b: Any) -> bool:
    r"""Whether segment a-b has slope :math:`d\beta/d\phi = \epsilon/2` for ``palm`` (Thm. 6)."""
    return abs(squeeze_tilt(palm, a, float(b[0])) - float(b[1])) <= DECOMPOSE_TOL


def segment_in_region(part: Part, edge: int, palm: str, a: Any, b: Any,
                      samples: int = SEGMENT_SAMPLES) -> bool:
    """Direct check that all ``samples + 1`` evenly spaced points of a-b are in the region."""
    pa, pb = _point(a, "start"), _point(b, "end")
    e = part.edge(edge).index
    pm = check_palm(palm)
    geo = _Geometry(part)
    alpha = float(geo.alpha[e])
    for t in np.linspace(0.0, 1.0, samples + 1):
        p, bb = check_cone(pa[0] + t * (pb[0] - pa[0]), pa[1] + t * (pb[1] - pa[1]))
        cone = _Cone(p, bb)
        if not _is_min(geo, cone, cone.breakpoint(alpha, pm)):
            return False
    return True


@dataclass(frozen=True)
class MotionStep:
    """One palm motion: ``"tilt"`` (phi fixed) or ``"squeeze"`` (fixed theta), start -> end."""

    motion: str
    start: tuple[float, float]
    end: tuple[float, float]

    def __iter__(self):  # (motion, start, end) unpacking
        return iter((self.motion, self.start, self.end))

    def to_dict(self) -> dict[str, Any]:
        return {"motion": self.motion,
                "start": {"opening": self.start[0], "tilt": self.start[1]},
                "end": {"opening": self.end[0], "tilt": self.end[1]}}


def _steps(*pts: tuple[str, tuple[float, float], tuple[float, float]]) -> tuple[MotionStep, ...]:
    out = []
    for motion, a, b in pts:
        if abs(a[0] - b[0]) > DECOMPOSE_TOL or abs(a[1] - b[1]) > DECOMPOSE_TOL:
            out.append(MotionStep(motion, a, b))
    return tuple(out)


def decompose(part: Part, edge: int, palm: str, start: Any, end: Any) -> tuple[MotionStep, ...]:
    r"""Thm. 8: a path from ``start`` to ``end`` inside the region of ``(edge, palm)``.

    At most two pure tilts and one fixed-theta squeeze:

    1. one pure tilt if the openings agree (Thm. 5);
    2. one fixed-theta squeeze if both points lie on one line :math:`d\beta/d\phi=\epsilon/2` and
       the other palm touches the same vertices at both (Thm. 6);
    3. otherwise tilt to the baseline :math:`\beta = -\epsilon(\pi-\phi)/2` (resting palm
       horizontal), squeeze along it, tilt to the end (stable edges; the baseline is in their
       region).

    For an unstable edge, 1 and 2 and the two-step paths (squeeze then tilt, tilt then squeeze)
    are tried with a direct sampled check; if none stays inside, :class:`InputError`.
    ``start``/``end`` are ``(opening, tilt)`` pairs in the region (else :class:`InputError`).
    Zero-length steps are omitted.
    """
    e = part.edge(edge).index
    pm = check_palm(palm)
    a, b = _point(start, "start"), _point(end, "end")
    for name, pt in (("start", a), ("end", b)):
        if not in_region(part, e, pm, pt[0], pt[1]):
            raise InputError(name, list(pt), f"a point of the region of edge {e} on the {pm} palm")
    if is_pure_tilt(a, b):
        return _steps(("tilt", a, b))
    if is_fixed_theta_squeeze(pm, a, b) and vertex_equivalent(part, e, pm, a, b):
        return _steps(("squeeze", a, b))
    if part.edges[e].stable:
        ba = (a[0], baseline_tilt(pm, a[0]))
        bb = (b[0], baseline_tilt(pm, b[0]))
        return _steps(("tilt", a, ba), ("squeeze", ba, bb), ("tilt", bb, b))
    # unstable edge: short paths checked directly
    candidates: list[tuple[tuple[str, tuple[float, float], tuple[float, float]], ...]] = []
    if is_fixed_theta_squeeze(pm, a, b):
        candidates.append((("squeeze", a, b),))
    mid1 = (b[0], squeeze_tilt(pm, a, b[0]))   # squeeze first, then tilt
    mid2 = (a[0], squeeze_tilt(pm, b, a[0]))   # tilt first, then squeeze
    for mid, order in ((mid1, ("squeeze", "tilt")), (mid2, ("tilt", "squeeze"))):
        if abs(mid[1]) <= beta_max(mid[0]) + BETA_TOL:
            mid = check_cone(*mid)
            candidates.append(((order[0], a, mid), (order[1], mid, b)))
    for cand in candidates:
        if all(segment_in_region(part, e, pm, s[1], s[2]) for s in cand):
            return _steps(*cand)
    raise InputError("edge", e, "a stable edge, or points joined by at most two motions inside "
                     "the region (Thm. 8 covers stable edges)")

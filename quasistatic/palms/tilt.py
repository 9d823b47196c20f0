r"""Outcomes of pure tilts: Lemma 9, the circle construction C_P (Sec. 7.4, Fig. 7.13).

The motion
----------
The part rests stably on edge :math:`e_0` on the left palm, the left palm horizontal
(:math:`\beta = +(\pi-\phi)/2`). The cone tilts clockwise at fixed opening :math:`\phi` until the
right palm is horizontal (:math:`\beta = -(\pi-\phi)/2`). From the right palm the tilt is
counterclockwise, mirror image. Palms infinite and frictionless, motion quasistatic.

Lemma 9 as a ray test (our derivation, ``notes/cone-manipulator.md``)
---------------------------------------------------------------------
Put the part in the frame :math:`F_0` in which :math:`e_0` lies along +x with the part above it
(the start pose). Let :math:`\gamma_k` be the direction angle of :math:`v_k = p_k - g` (CG to
hull vertex k) in :math:`F_0`. :math:`\phi^\star_k` is the opening at which the right palm is
perpendicular to :math:`v_k` (the thesis's definition), i.e. :math:`v_k` is antiparallel to the
right palm's inward normal:

.. math::

    \phi^\star_k = \pi/2 - \gamma_k \pmod{2\pi} \quad\text{(left start)}, \qquad
    \phi^\star_k = \gamma_k - \pi/2 \pmod{2\pi} \quad\text{(right start)}.

Since :math:`\gamma_k` increases with k, :math:`\phi^\star_{k+1} < \phi < \phi^\star_k` says
that the ray from the CG at angle :math:`\omega = \pi/2 - \phi` (left start; :math:`\pi/2 + \phi`
from the right palm) -- the perpendicular from the CG onto the *other* palm -- crosses edge
:math:`e_k`. Lemma 9 then says the part lands on :math:`e_k`; with unstable edges the part rolls on
to the stable edge of :math:`e_k`'s arc of :math:`C_P` (each unstable edge coloured with the
stable edge it rolls to on a flat floor). Equivalently: at the end of the tilt the right palm is
horizontal, the potential is the floor's (:math:`U = s_R`), and the part ends in the floor basin
that contains the orientation it would have if it had been carried rigidly by the left palm.

Two routes
----------
:func:`lemma9_outcome` / :func:`lemma9_intervals` are this closed form (the thesis's prediction).
:func:`tilt_outcome` / :func:`tilt_intervals` (default ``method="exact"``) compute the outcome in
the project's frictionless quasistatic energy model, event by event (the part stays while the tilt
is inside its node's region interval, closed form in :mod:`quasistatic.palms.regions`, then descends
:math:`U`); the step-by-step executor :func:`quasistatic.palms.simulate.execute` agrees with it. The
two routes coincide on the built-in parts but not always: Lemma 9's proof has gaps (overshoot past
an edge that is not yet stable on the sloped palm, rolling on the start palm, unstable edges of
the start arc, a blocked part tipping back), documented with numbers in
``notes/cone-manipulator.md``.

Outcomes and their representation (``TiltOutcome.kind``)
--------------------------------------------------------
* ``"transfer"``: to stable edge J on the other palm.
* ``"sliding-transfer"``: the route slid an edge across the hinge (Lemma 9 item 3: the ray hits
  the start edge's own arc, :math:`\phi > \phi^\star_1`, and the part ends on the same edge on
  the other palm). ``sliding_transfer`` is then true in ``to_dict()``.
* ``"blocked"``: the device forbids sliding transfers (``sliding_transfer=False``) and the part
  ends on its start palm, pressed into the hinge (Lemma 9: ``to`` equals ``from``); the graph
  has no arc for it.
* ``"balanced"``: a critical opening: the outcomes just below and above differ, the part ends
  balanced on a vertex in unstable equilibrium and the model does not decide; ``to`` is None
  (JSON ``null``).

With infinite palms and :math:`|\beta| \le (\pi-\phi)/2` the part never falls off. At
:math:`\phi = \pi` the tilt has zero length; its outcome is the limit :math:`\phi \to \pi^-`
(a sliding transfer if allowed).

>>> from quasistatic.part import builtin_part
>>> rect = builtin_part("rectangle-3x2")
>>> tilt_outcome(rect, 0, "left", 1.5).to_dict()["to"]
{'edge': 1, 'palm': 'right'}
>>> [(round(iv.lo, 4), round(iv.hi, 4), iv.to_edge, iv.to_palm)
...  for iv in tilt_intervals(rect, 0, "left")]
[(0.0, 0.9828, 2, 'right'), (0.9828, 2.1588, 1, 'right'), (2.1588, 3.1416, 0, 'right')]
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import InputError
from ..numbers import is_real
from ..part import Part, require_part
from .energy import TRACK_TOL, _Cone, _descend, _Geometry, _resting
from .manipulator import BETA_TOL, beta_max, check_opening, check_palm, other_palm, tilt_sense
from .regions import _stay_interval

__all__ = [
    "CRITICAL_TOL",
    "TILT_KINDS",
    "CircleArc",
    "CriticalOpening",
    "TiltOutcome",
    "TiltInterval",
    "floor_stable_edge",
    "circle_arcs",
    "lemma9_openings",
    "critical_openings",
    "tilt_outcome",
    "tilt_intervals",
    "lemma9_outcome",
    "lemma9_intervals",
    "model_intervals",
    "check_stable_edge",
    "EVENT_STEP",
    "FLAT_PHI_MARGIN",
    "MIN_MODEL_OPENING",
    "BALANCE_PROBE",
    "INTERVAL_SAMPLES",
    "MIN_INTERVAL_WIDTH",
]

#: An opening within this (rad) of a critical opening phi*_k leaves the part balanced on vertex k
#: at the end of the tilt; the angles come from one atan2 each, so 1e-9 is well above round-off.
CRITICAL_TOL = 1e-9

TILT_KINDS = ("transfer", "sliding-transfer", "blocked", "balanced")


def check_stable_edge(part: Part, edge: Any, field: str = "edge") -> int:
    """``edge`` if it is an in-range *stable* edge of ``part``, else :class:`InputError`."""
    require_part(part)
    e = part.edge(edge)
    if not e.stable:
        raise InputError(
            field, edge, "a stable edge (the CG's foot inside the edge): one of "
            + str(list(part.stable_edges))
        )
    return e.index


def floor_stable_edge(part: Part, edge: int) -> int:
    """The stable edge the part rolls to when put on ``edge`` on a flat floor (its C_P colour).

    The CG's foot beyond the edge's second vertex tips the part over that vertex onto the next
    edge (counterclockwise index), before the first vertex onto the previous edge; the rolling
    never reverses (a vertex is never a minimum of the floor potential).
    """
    e = part.edge(edge)
    m = len(part.edges)
    step = 1 if e.foot >= e.length else -1
    i = e.index
    for _ in range(m):
        if part.edges[i].stable:
            return i
        i = (i + step) % m
    raise InputError("part", part.name, "a part with at least one stable edge")  # pragma: no cover


@dataclass(frozen=True)
class CircleArc:
    """An arc of C_P: the run of hull edges ``edges`` that roll to ``stable_edge``.

    ``first_vertex``/``last_vertex`` are hull vertex indices of its ends (counterclockwise);
    ``start_angle``/``end_angle`` their directions from the CG in the input frame (rad, ccw).
    """

    stable_edge: int
    edges: tuple[int, ...]
    first_vertex: int
    last_vertex: int
    start_angle: float
    end_angle: float

    def to_dict(self) -> dict[str, Any]:
        return {"stable_edge": self.stable_edge, "edges": list(self.edges),
                "first_vertex": self.first_vertex, "last_vertex": self.last_vertex,
                "start_angle": self.start_angle, "end_angle": self.end_angle}


#: Parts whose C_P arcs were computed last (parts are immutable; the Lemma 9 route asks for the
#: arcs of one part at every opening it classifies).
_ARC_CACHE: list[tuple[Part, tuple[CircleArc, ...]]] = []
_ARC_CACHE_SIZE = 8


def circle_arcs(part: Part) -> tuple[CircleArc, ...]:
    """The coloured arcs of C_P (Fig. 7.13), one per stable edge, in counterclockwise order.

    Computed once per part (the last few parts are kept).
    """
    for p, arcs in _ARC_CACHE:
        if p is part:
            return arcs
    arcs = _circle_arcs(part)
    _ARC_CACHE.insert(0, (part, arcs))
    del _ARC_CACHE[_ARC_CACHE_SIZE:]
    return arcs


def _circle_arcs(part: Part) -> tuple[CircleArc, ...]:
    m = len(part.edges)
    colour = [floor_stable_edge(part, i) for i in range(m)]
    # rotate so that index 0 starts a run
    start = next((i for i in range(m) if colour[i] != colour[i - 1]), 0)
    r = part.hull_vertices - part.cg
    ang = np.arctan2(r[:, 1], r[:, 0])
    arcs = []
    i = start
    count = 0
    while count < m:
        c = colour[i]
        run = []
        while count < m and colour[i] == c:
            run.append(i)
            i = (i + 1) % m
            count += 1
        first, last = run[0], (run[-1] + 1) % m
        arcs.append(CircleArc(c, tuple(run), first, last, float(ang[first]), float(ang[last])))
    return tuple(arcs)


def _frame_angles(part: Part, edge: int) -> np.ndarray:
    """gamma_k: directions of the CG-to-vertex vectors in the frame with ``edge`` along +x."""
    d = part.edge(edge).direction
    a = math.atan2(float(d[1]), float(d[0]))
    r = part.hull_vertices - part.cg
    return np.arctan2(r[:, 1], r[:, 0]) - a


def _openings_of(gamma: np.ndarray, palm: str) -> np.ndarray:
    """phi*: the openings whose perpendicular ray (to the other palm) points along gamma."""
    x = (0.5 * math.pi - gamma) if palm == "left" else (gamma - 0.5 * math.pi)
    x = np.fmod(x, 2.0 * math.pi)
    return np.where(x <= 0.0, x + 2.0 * math.pi, x)


def lemma9_values(part: Part, palm: str) -> np.ndarray:
    r"""Lemma 9's openings :math:`\phi^\star_k` in (0, pi) of every edge on ``palm`` (the values
    of :func:`lemma9_openings` over all edges, unsorted)."""
    return _lemma9_by_edge(part, palm)[0]


def _lemma9_by_edge(part: Part, palm: str) -> tuple[np.ndarray, np.ndarray]:
    """:func:`lemma9_values` (in the same order) and the edge each belongs to."""
    check_palm(palm)
    x = [_openings_of(_frame_angles(part, e), palm) for e in range(len(part.edges))]
    edge = np.repeat(np.arange(len(x)), [v.size for v in x])
    x_all = np.concatenate(x)
    keep = x_all < math.pi
    return x_all[keep], edge[keep]


def _ray(palm: str, phi: float) -> float:
    return math.pi / 2 - phi if palm == "left" else math.pi / 2 + phi


@dataclass(frozen=True)
class CriticalOpening:
    """A critical opening phi*_k in (0, pi): the other palm is perpendicular to v_k (CG->vertex)."""

    opening: float
    vertex: int

    def to_dict(self) -> dict[str, Any]:
        return {"opening": self.opening, "vertex": self.vertex}


def lemma9_openings(part: Part, edge: int, palm: str) -> tuple[CriticalOpening, ...]:
    r"""Lemma 9's :math:`\phi^\star_k` for each hull vertex k with :math:`\phi^\star_k \in (0,\pi)`.

    Sorted by decreasing opening (k = 1, 2, ... from the left palm).
    """
    check_palm(palm)
    ph = _openings_of(_frame_angles(part, edge), palm)
    out = [CriticalOpening(float(x), k) for k, x in enumerate(ph.tolist()) if x < math.pi]
    return tuple(sorted(out, key=lambda c: -c.opening))


def _arc_ends(part: Part) -> set[int]:
    """Hull vertices between two differently coloured arcs (none if there is one stable edge)."""
    arcs = circle_arcs(part)
    return {a.first_vertex for a in arcs} if len(arcs) > 1 else set()


def critical_openings(part: Part, edge: int, palm: str) -> tuple[CriticalOpening, ...]:
    r"""The :math:`\phi^\star_i` of Sec. 7.4: Lemma 9's openings at the ends of C_P's arcs only."""
    ends = _arc_ends(part)
    return tuple(c for c in lemma9_openings(part, edge, palm) if c.vertex in ends)


def _hit(part: Part, edge: int, palm: str, phi: float) -> tuple[int, float, int]:
    """(edge whose radial arc holds the ray, angle to the nearest arc end, that vertex)."""
    g = _frame_angles(part, edge)
    w = _ray(palm, phi)
    two_pi = 2.0 * math.pi
    d = np.mod(w - g, two_pi)
    span = np.mod(np.roll(g, -1) - g, two_pi)
    inside = np.flatnonzero(d < span)
    j = int(inside[0]) if inside.size else int(np.argmin(np.minimum(d, two_pi - d)))
    ends = sorted(_arc_ends(part))
    best, vbest = math.inf, -1
    for v in ends:
        dv = abs(math.remainder(w - float(g[v]), two_pi))
        if dv < best:
            best, vbest = dv, v
    return j, best, vbest


@dataclass(frozen=True)
class TiltOutcome:
    """The result of a pure tilt from ``(from_edge, from_palm)`` at opening ``opening``.

    ``to_edge``/``to_palm`` are None when ``kind == "balanced"``. ``lemma9_edge`` is the hull
    edge the ray crosses (before rolling to its C_P colour); ``balanced_vertex`` the vertex the
    part balances on for ``kind == "balanced"``. See the module docstring for ``kind``.
    ``to_dict()`` is the ``quasistatic tilt --json`` document.
    """

    from_edge: int
    from_palm: str
    opening: float
    tilt: str
    to_edge: int | None
    to_palm: str | None
    sliding_transfer: bool
    kind: str = "transfer"
    lemma9_edge: int | None = None
    balanced_vertex: int | None = None

    @property
    def to(self) -> tuple[int, str] | None:
        return None if self.to_edge is None else (self.to_edge, str(self.to_palm))

    def to_dict(self) -> dict[str, Any]:
        return {
            "from": {"edge": self.from_edge, "palm": self.from_palm},
            "opening": self.opening,
            "tilt": self.tilt,
            "to": None if self.to_edge is None else {"edge": self.to_edge, "palm": self.to_palm},
            "sliding_transfer": self.sliding_transfer,
        }


def lemma9_outcome(part: Part, edge: Any, palm: Any, opening: Any,
                   sliding_transfer: bool = True) -> TiltOutcome:
    r"""The thesis's prediction (Lemma 9 / Sec. 7.4) of a pure tilt from ``edge`` on ``palm``.

    .. math::

        \omega = \pi/2 \mp \phi, \qquad e_k \ni \text{ray}(g, \omega), \qquad
        J = \mathrm{colour}_{C_P}(e_k)

    Parameters
    ----------
    part:
        The part.
    edge:
        Start edge index (must be stable, else :class:`InputError`).
    palm:
        ``"left"`` (clockwise tilt) or ``"right"`` (counterclockwise tilt).
    opening:
        :math:`\phi \in (0, \pi]` (rad), else :class:`InputError`.
    sliding_transfer:
        Whether the device lets the part slide across the hinge (Lemma 9 item 3).
    """
    e = check_stable_edge(part, edge)
    p = check_palm(palm)
    phi = check_opening(opening)
    j, dist, vertex = _hit(part, e, p, phi)
    sense = tilt_sense(p)
    if dist <= CRITICAL_TOL:
        return TiltOutcome(e, p, phi, sense, None, None, False, "balanced", j, vertex)
    target = floor_stable_edge(part, j)
    if target != e:
        return TiltOutcome(e, p, phi, sense, target, other_palm(p), False, "transfer", j)
    if sliding_transfer:
        return TiltOutcome(e, p, phi, sense, e, other_palm(p), True, "sliding-transfer", j)
    return TiltOutcome(e, p, phi, sense, e, p, False, "blocked", j)


@dataclass(frozen=True)
class TiltInterval:
    """Openings ``lo < phi < hi`` (open at critical openings) with one tilt outcome.

    ``kind == "blocked"`` marks the sliding-transfer openings of a device without sliding transfer:
    the part stays on its start node (``to`` equals the start), so the graph has no arc for them.
    """

    lo: float
    hi: float
    to_edge: int
    to_palm: str
    sliding_transfer: bool
    kind: str = "transfer"

    def to_dict(self) -> dict[str, Any]:
        return {"lo": self.lo, "hi": self.hi, "to": {"edge": self.to_edge, "palm": self.to_palm},
                "sliding_transfer": self.sliding_transfer, "kind": self.kind}


def lemma9_intervals(part: Part, edge: Any, palm: Any, *, sliding_transfer: bool = True,
                     min_opening: Any = 0.0) -> tuple[TiltInterval, ...]:
    r"""Lemma 9's partition of :math:`[\phi_{min}, \pi]` (the thesis's prediction).

    The ends are the critical openings of :func:`critical_openings` (Sec. 7.4), ``min_opening``
    and :math:`\pi`. ``min_opening`` (device limit, rad) must be in :math:`[0, \pi)`.
    """
    e = check_stable_edge(part, edge)
    p = check_palm(palm)
    if not is_real(min_opening):
        raise InputError("min_opening", min_opening, "a minimum opening in [0, pi)")
    lo_lim = float(min_opening)
    if not (math.isfinite(lo_lim) and 0.0 <= lo_lim < math.pi):
        raise InputError("min_opening", min_opening, "a minimum opening in [0, pi)")
    cuts = sorted(c.opening for c in critical_openings(part, e, p) if c.opening > lo_lim)
    ends = [lo_lim, *cuts, math.pi]
    out: list[TiltInterval] = []
    for a, b in zip(ends[:-1], ends[1:], strict=True):
        if b - a <= 2.0 * CRITICAL_TOL:
            continue
        o = lemma9_outcome(part, e, p, 0.5 * (a + b), sliding_transfer)
        assert o.to_edge is not None and o.to_palm is not None
        if out and (out[-1].to_edge, out[-1].to_palm, out[-1].kind) == (o.to_edge, o.to_palm,
                                                                          o.kind):
            last = out[-1]
            out[-1] = TiltInterval(last.lo, b, last.to_edge, last.to_palm, last.sliding_transfer,
                                   last.kind)
        else:
            out.append(TiltInterval(a, b, o.to_edge, o.to_palm, o.sliding_transfer, o.kind))
    return tuple(out)


# ------------------------------------------------------------------ the model's own tilt outcome
def _min_opening(min_opening: Any) -> float:
    if not is_real(min_opening):
        raise InputError("min_opening", min_opening, "a minimum opening in [0, pi)")
    lo_lim = float(min_opening)
    if not (math.isfinite(lo_lim) and 0.0 <= lo_lim < math.pi):
        raise InputError("min_opening", min_opening, "a minimum opening in [0, pi)")
    return lo_lim


@dataclass(frozen=True)
class _Tilt:
    final: tuple[int, str] | None
    crossed: bool
    route: tuple[tuple[int, str] | None, ...]


def _model_tilt(geo: _Geometry, edge: int, palm: str, phi: float, forbid: bool) -> _Tilt:
    """Event-driven pure tilt in the energy model (exact event tilts from the closed form)."""
    if math.pi - phi <= FLAT_PHI_MARGIN:
        phi = math.pi - FLAT_PHI_MARGIN  # zero-length tilt: the outcome is the limit phi -> pi-
    phi = max(phi, MIN_MODEL_OPENING)  # a nearly closed cone: the limit phi -> 0+
    s = -1.0 if palm == "left" else 1.0  # direction of beta during the tilt
    b = -s * beta_max(phi)
    cone = _Cone(phi, b)
    theta, crossed = _descend(geo, cone, cone.breakpoint(float(geo.alpha[edge]), palm), forbid)
    node = _resting(geo, cone, theta, palm, TRACK_TOL)
    return _tilt_events(geo, phi, s, b, node, EVENT_STEP, crossed, forbid, [node],
                        _MAX_EVENTS_FACTOR * geo.m + 8)


def _tilt_events(geo: _Geometry, phi: float, s: float, b: float, node: tuple[int, str] | None,
                 push: float, crossed: bool, forbid: bool, route: list, events: int) -> _Tilt:
    """The event loop of :func:`_model_tilt` from the part resting on ``node`` at tilt ``b``
    (``s``: direction of beta; ``push``: the current re-settling distance past an event)."""
    b_end = s * beta_max(phi)
    for _ in range(events):
        if node is None:  # pragma: no cover - a minimum always has an edge flat on a palm
            break
        iv = _stay_interval(geo, node[0], node[1], phi, forbid)
        if iv is not None and iv[0] - BETA_TOL <= b <= iv[1] + BETA_TOL:
            exit_b = iv[0] if s < 0 else iv[1]
            if (exit_b - b_end) * s >= 0.0:
                break  # stays to the end of the tilt
            nb = exit_b + s * push
        else:
            nb = b + s * push
        if (nb - b_end) * s > 0.0:
            nb = b_end
        cone = _Cone(phi, nb)
        start = cone.breakpoint(float(geo.alpha[node[0]]), node[1])
        theta, cr = _descend(geo, cone, start, forbid)
        crossed = crossed or cr
        new = _resting(geo, cone, theta, node[1], TRACK_TOL)
        push = EVENT_STEP if new != node else 10.0 * push
        if new != node:
            route.append(new)
        node, b = new, nb
        if b == b_end:
            break
    if node is not None:  # relabel at the end: in a four-point contact the horizontal palm wins
        cone = _Cone(phi, b_end)
        final = _resting(geo, cone, cone.breakpoint(float(geo.alpha[node[0]]), node[1]), node[1],
                         TRACK_TOL)
        if final is not None and final[0] != node[0]:
            node = final
            route.append(node)
    return _Tilt(node, crossed, tuple(route))


#: Distance (rad) past an event (the region boundary in beta) at which the part is re-settled:
#: the one-sided slope there is ~1e-8 * size, two orders above SLOPE_TOL * size.
EVENT_STEP = 1e-8

#: At phi = pi the tilt has zero length; its outcome is taken at pi - FLAT_PHI_MARGIN (the limit).
#: It stays well above energy.REST_TOL so that the two palms remain distinguishable.
FLAT_PHI_MARGIN = 1e-5

#: Smallest opening the model tilts at; smaller openings take its outcome (the limit phi -> 0+).
#: The part then sits ~size/phi from the hinge, and below ~1e-8 the round-off of its contact
#: positions (~1e-16 size/phi) exceeds CONTACT_TOL (1e-9 size): the rectangle at phi = 1e-10
#: came out "blocked" although sliding transfers were allowed (Lemma 9: the opposite edge).
#: 1e-6 is two orders above that and below any device's resolution (cf. MIN_INTERVAL_WIDTH).
MIN_MODEL_OPENING = 1e-6

#: Openings phi +- BALANCE_PROBE are compared to detect a critical opening (a knife-edge outcome).
#: Two orders above CRITICAL_TOL, so the probes straddle a critical opening located to that
#: accuracy, and below MIN_INTERVAL_WIDTH, so a genuine run of openings is never stepped over.
#: The model route therefore reports "balanced" within ~BALANCE_PROBE of a critical opening.
BALANCE_PROBE = 1e-7

#: Uniform opening samples per node in :func:`tilt_intervals` on top of Lemma 9's openings; an
#: outcome change that Lemma 9 does not predict is then located by bisection to CRITICAL_TOL.
INTERVAL_SAMPLES = 48

_MAX_EVENTS_FACTOR = 8
_CUT_ROUNDS = 4  # rounds of adding the Lemma 9 openings of nodes met on the sampled routes

#: Runs of openings narrower than this (rad) are knife-edge slivers between two outcomes (found
#: only by bisection to CRITICAL_TOL); no device holds an opening that precisely.
MIN_INTERVAL_WIDTH = 1e-6


def _overlay(a: Sequence[TiltInterval], c: Sequence[TiltInterval],
             min_width: float = MIN_INTERVAL_WIDTH
             ) -> Iterator[tuple[float, float, TiltInterval, TiltInterval]]:
    """Two partitions of one range of openings overlaid: ``(lo, hi, run of a, run of c)`` for
    every piece between consecutive ends of either, skipping pieces narrower than ``min_width``
    (slivers between two outcomes), each run the one that holds the piece's middle."""
    ends = sorted({iv.lo for iv in a} | {iv.hi for iv in a} | {iv.lo for iv in c}
                  | {iv.hi for iv in c})
    for lo, hi in zip(ends[:-1], ends[1:], strict=True):
        if hi - lo < min_width:
            continue
        x = 0.5 * (lo + hi)
        yield (lo, hi, next(iv for iv in a if iv.lo <= x <= iv.hi),
               next(iv for iv in c if iv.lo <= x <= iv.hi))


def _outcome(part: Part, geo: _Geometry, e: int, p: str, phi: float, forbid: bool,
             probe: bool) -> TiltOutcome:
    sense = tilt_sense(p)
    t = _model_tilt(geo, e, p, phi, forbid)
    if probe:
        others = [_model_tilt(geo, e, p, x, forbid).final
                  for x in (phi - BALANCE_PROBE, phi + BALANCE_PROBE) if 0.0 < x < math.pi]
        if any(f != others[0] for f in others) or (len(others) == 2 and t.final != others[0]):
            j, _, vertex = _hit(part, e, p, phi)
            return TiltOutcome(e, p, phi, sense, None, None, False, "balanced", j, vertex)
    lemma_edge = _hit(part, e, p, phi)[0] if probe else None
    if t.final is None:  # pragma: no cover
        return TiltOutcome(e, p, phi, sense, None, None, False, "balanced", lemma_edge)
    j, q = t.final
    if q == p:
        kind = "blocked"
    else:
        kind = "sliding-transfer" if t.crossed else "transfer"
    return TiltOutcome(e, p, phi, sense, j, q, bool(t.crossed and q != p), kind, lemma_edge)


def tilt_outcome(part: Part, edge: Any, palm: Any, opening: Any,
                 sliding_transfer: bool = True) -> TiltOutcome:
    r"""Outcome of the pure tilt from stable ``edge`` on ``palm`` at opening :math:`\phi`.

    Computed in the project's frictionless quasistatic model, event by event: the part stays on
    its node while the tilt is inside the node's region interval (closed form,
    :func:`quasistatic.palms.regions.tilt_range`), then descends :math:`U` to the next minimum
    (:func:`quasistatic.palms.energy.descend`), until the other palm is horizontal. Lemma 9's
    prediction is :func:`lemma9_outcome`; the two agree except where the thesis's argument has a
    gap (``notes/cone-manipulator.md``). ``kind``: ``"transfer"``, ``"sliding-transfer"`` (the
    route slid an edge across the hinge), ``"blocked"`` (the part ends on the start palm, held by
    the hinge when sliding transfers are forbidden), ``"balanced"`` (a critical opening: the
    outcome on either side differs; ``to`` is None).

    Parameters
    ----------
    part:
        The part.
    edge:
        Start edge index (must be stable, else :class:`InputError`).
    palm:
        ``"left"`` (clockwise tilt) or ``"right"`` (counterclockwise tilt).
    opening:
        :math:`\phi \in (0, \pi]` (rad), else :class:`InputError`.
    sliding_transfer:
        Whether the device lets an edge slide across the hinge (Lemma 9 item 3).
    """
    e = check_stable_edge(part, edge)
    p = check_palm(palm)
    phi = check_opening(opening)
    return _outcome(part, _Geometry(part), e, p, phi, not sliding_transfer, True)


def tilt_intervals(part: Part, edge: Any, palm: Any, *, sliding_transfer: bool = True,
                   min_opening: Any = 0.0, method: str = "exact") -> tuple[TiltInterval, ...]:
    r"""Partition of the allowed openings :math:`[\phi_{min}, \pi]` into maximal equal-outcome runs.

    ``method="exact"`` (default): the model's outcomes with the ends at the critical openings
    (:func:`quasistatic.palms.partition.tilt_partition`). ``method="model"``: the same outcomes
    by probing (uniform samples, Lemma 9's openings, bisection; :func:`model_intervals`), the
    slow reference the exact route is tested against; it can step over narrow runs.
    ``method="lemma9"``: the thesis's closed-form partition (Lemma 9 with C_P, Sec. 7.4;
    :func:`lemma9_intervals`), fastest; it differs from the model's where the thesis's argument
    has a gap (``notes/cone-manipulator.md``; identical for the built-in parts).
    ``min_opening`` (device limit, rad) must be in :math:`[0, \pi)`. A run of ``kind ==
    "blocked"`` leaves the part on its start palm: no arc of the graph.
    """
    if method == "lemma9":
        return lemma9_intervals(part, edge, palm, sliding_transfer=sliding_transfer,
                                min_opening=min_opening)
    if method == "exact":
        from .partition import tilt_partition

        return tilt_partition(part, edge, palm, sliding_transfer=sliding_transfer,
                              min_opening=min_opening)
    if method != "model":
        raise InputError("method", method, '"exact", "model" or "lemma9"')
    return model_intervals(part, edge, palm, sliding_transfer=sliding_transfer,
                           min_opening=min_opening)


def model_intervals(part: Part, edge: Any, palm: Any, *, sliding_transfer: bool = True,
                    min_opening: Any = 0.0) -> tuple[TiltInterval, ...]:
    r"""The partition of :math:`[\phi_{min}, \pi]` by the model's outcomes (:func:`tilt_outcome`).

    Candidate ends: Lemma 9's openings :math:`\phi^\star_k` of the start node and of every node
    on the tilting palm that the sampled tilts pass through (the part may come to rest on another
    edge of that palm first), and :data:`INTERVAL_SAMPLES` uniform openings; a change of outcome
    between two samples that no :math:`\phi^\star_k` explains is located by bisection to
    :data:`CRITICAL_TOL`. Changes closer together than the sampling can still be missed (the
    executor that validates plans is the backstop). Intervals are open at their inner ends.
    """
    e = check_stable_edge(part, edge)
    p = check_palm(palm)
    lo_lim = _min_opening(min_opening)
    forbid = not sliding_transfer
    geo = _Geometry(part)
    cache: dict[float, tuple] = {}
    seen: set[tuple[int, str]] = set()

    def key(x: float) -> tuple:
        if x not in cache:
            t = _model_tilt(geo, e, p, x, forbid)
            seen.update(n for n in t.route if n is not None)
            cache[x] = _tilt_key(t, p)
        return cache[x]

    def openings_of(nodes: set[tuple[int, str]]) -> set[float]:
        out: set[float] = set()
        for j, q in nodes:
            if q == p:  # nodes on the tilting palm: their own Lemma 9 openings
                out.update(c.opening for c in lemma9_openings(part, j, q) if c.opening > lo_lim)
        return out

    grid = np.linspace(lo_lim, math.pi, INTERVAL_SAMPLES + 1)
    cuts_set = openings_of({(e, p)})
    done: set[tuple[int, str]] = set()
    for _ in range(_CUT_ROUNDS):
        pts = sorted({*grid.tolist(), *cuts_set})
        mids = [0.5 * (a + b) for a, b in zip(pts[:-1], pts[1:], strict=True)
                if b - a > 4.0 * CRITICAL_TOL]
        for x in mids:
            key(x)
        new = seen - done
        done |= seen
        more = openings_of(new) - cuts_set
        if not more:
            break
        cuts_set |= more
    cuts = sorted(cuts_set)
    runs: list[list[Any]] = []  # [lo, hi, key]

    def boundary(a: float, b: float, ka: tuple, kb: tuple) -> list[tuple[float, tuple]]:
        """Change points in (a, b) from key ka to kb: [(x, key right of x), ...]."""
        for c in cuts:
            if a < c < b and key(c - BALANCE_PROBE) == ka and key(c + BALANCE_PROBE) == kb:
                return [(c, kb)]
        if b - a <= CRITICAL_TOL:
            return [(0.5 * (a + b), kb)]
        m = 0.5 * (a + b)
        km = key(m)
        if km == ka:
            return boundary(m, b, ka, kb)
        if km == kb:
            return boundary(a, m, ka, kb)
        return boundary(a, m, ka, km) + boundary(m, b, km, kb)

    prev_x, prev_k = mids[0], key(mids[0])
    runs.append([lo_lim, None, prev_k])
    for x in mids[1:]:
        k = key(x)
        if k != prev_k:
            for c, kr in boundary(prev_x, x, prev_k, k):
                runs[-1][1] = c
                runs.append([c, None, kr])
        prev_x, prev_k = x, k
    runs[-1][1] = math.pi
    return _finish_runs(runs)


def _tilt_key(t: _Tilt, palm: str) -> tuple:
    """``(to_edge, to_palm, kind)`` of a model tilt from ``palm``."""
    if t.final is None:  # pragma: no cover
        return (None, None, "balanced")
    q = t.final[1]
    return (t.final[0], q, "blocked" if q == palm else
            ("sliding-transfer" if t.crossed else "transfer"))


def _finish_runs(runs: list[list[Any]]) -> tuple[TiltInterval, ...]:
    """Runs ``[lo, hi, key]`` covering the openings, in order, as merged :class:`TiltInterval`s.

    Knife-edge slivers (a third outcome inside a bisection bracket, narrower than
    :data:`MIN_INTERVAL_WIDTH`) are not openings a device can hold: their width goes to the
    neighbours.
    """
    i = 0
    while len(runs) > 1 and i < len(runs):
        lo, hi, _ = runs[i]
        if hi - lo < MIN_INTERVAL_WIDTH:
            if i == 0:
                runs[1][0] = lo
            elif i == len(runs) - 1:
                runs[i - 1][1] = hi
            else:
                runs[i - 1][1] = runs[i + 1][0] = 0.5 * (lo + hi)
            del runs[i]
            i = max(i - 1, 0)
        else:
            i += 1
    out: list[TiltInterval] = []
    for lo, hi, (j, q, kind) in runs:
        if out and (out[-1].to_edge, out[-1].to_palm, out[-1].kind) == (j, q, kind):
            last = out[-1]
            out[-1] = TiltInterval(last.lo, hi, j, q, last.sliding_transfer, kind)
        else:
            out.append(TiltInterval(lo, hi, j, q, kind == "sliding-transfer", kind))
    return tuple(out)

r"""Execute palm control sequences in the frictionless quasistatic model (energy descent).

Given a start node (the part resting on ``start_edge`` flat on ``start_palm``) and control points
:math:`(\phi_i, \beta_i)` joined by straight segments in the :math:`(\phi, \beta)` plane, the
executor steps along each segment in increments of at most ``step`` (rad, max-norm) and
re-settles the part after every increment:

1. while the part rests with one edge flat on a palm it moves with that palm: its orientation is
   set to that edge's breakpoint in the new cone (eqs. (3.1)-(3.3) of the thesis), as long as
   that breakpoint is a minimum of :math:`U`;
2. if it stops being one inside the increment, the place is located by bisection on the
   increment and the part descends the potential :math:`U(\theta)` of that cone to the local
   minimum of its basin (:func:`quasistatic.energy.descend`; frictionless, quasistatic, no kinetic
   energy); then the increment is continued from there.

In a four-point contact (two edges flat) step 1 is skipped and the part descends from where it
was. The executor knows nothing of Lemma 9, regions or the transition graph: it is the
independent check of plans and of :func:`quasistatic.tilt.tilt_outcome`.

With ``sliding_transfer=False`` the device has an obstruction at the hinge: an edge lying flat on
one palm with its end vertex at the hinge cannot slide across the hinge until it lies flat on the
other palm (the motion of a sliding transfer: that edge's first vertex on the left palm, its second
on the right, all the way from one breakpoint of the edge to its other one); the part stays pressed
against the hinge instead. Other motions in which an edge spans the corner are not affected.

>>> import math
>>> from quasistatic.part import builtin_part
>>> res = execute(builtin_part("rectangle-3x2"), 0, "left",
...               [(1.5, (math.pi - 1.5) / 2), (1.5, -(math.pi - 1.5) / 2)])
>>> res.visited, res.final
(((0, 'left'), (1, 'right')), (1, 'right'))
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from .energy import (
    ANGLE_TOL,
    SLOPE_TOL,
    TRACK_TOL,
    _Cone,
    _descend,
    _flat_edges,
    _Geometry,
    _is_min,
    _resting,
)
from .errors import InputError
from .manipulator import check_cone, check_palm
from .part import Part

__all__ = ["STEP", "ExecutionResult", "execute"]

#: Default largest increment (rad) along a control segment. A minimum moves by at most about one
#: increment between two re-settlings, so events are located to within ~0.01 rad; plans keep
#: openings >= ~0.05 rad from interval ends, well beyond that.
STEP = 0.01

_REST_TRACK_TOL = TRACK_TOL  # orientation within this of a breakpoint: the part rests on that edge

#: Bisections locating, inside one increment, where the resting node stops being a minimum:
#: 2^-40 of an increment (~1e-14 rad), so the part re-settles right at the event and a short-lived
#: intermediate state is not skipped.
_EVENT_BISECTIONS = 40
_MAX_EVENTS_PER_STEP = 16
_NO_MOVE = 1e-12  # rad: a re-settling that moved the part less than this did not happen
#: First re-settling distance past a flat event, as a fraction of the rest of the increment
#: (then x10 per retry): small, so a short-lived state just past the event is not skipped.
_PUSH_FRACTION = 1e-6


@dataclass(frozen=True)
class ExecutionResult:
    """What the part did: visited resting nodes (consecutive duplicates removed) and final state.

    ``visited`` starts with the start node (or where the part settled if the start pose was not an
    equilibrium: ``start_stable`` False); ``final`` is the resting node at the last control point
    (None only if the part were left on two vertices, which a minimum never is). ``trajectory``
    lists ``(phi, beta, theta)`` after every increment; ``hinge_crossings`` counts the sliding
    transfers (an edge sliding across the hinge from one palm to the other).
    """

    start: tuple[int, str]
    controls: tuple[tuple[float, float], ...]
    visited: tuple[tuple[int, str] | None, ...]
    final: tuple[int, str] | None
    final_theta: float
    start_stable: bool
    sliding_transfer: bool
    hinge_crossings: int
    trajectory: tuple[tuple[float, float, float], ...]

    def to_dict(self) -> dict[str, Any]:
        def node(n: tuple[int, str] | None) -> dict[str, Any] | None:
            return None if n is None else {"edge": n[0], "palm": n[1]}

        return {
            "start": node(self.start),
            "controls": [{"opening": p, "tilt": b} for p, b in self.controls],
            "visited": [node(n) for n in self.visited],
            "final": node(self.final),
            "final_theta": self.final_theta,
            "start_stable": self.start_stable,
            "sliding_transfer": self.sliding_transfer,
            "hinge_crossings": self.hinge_crossings,
        }


def _controls(controls: Any) -> list[tuple[float, float]]:
    try:
        pts = [tuple(c) for c in controls]
    except TypeError as err:
        raise InputError("controls", controls, "a list of (opening, tilt) pairs") from err
    if not pts:
        raise InputError("controls", controls, "at least one (opening, tilt) control point")
    out = []
    for i, c in enumerate(pts):
        if len(c) != 2:
            raise InputError(f"controls[{i}]", c, "an (opening, tilt) pair")
        out.append(check_cone(c[0], c[1], f"controls[{i}]"))
    return out


def _multi(geo: _Geometry, cone: _Cone, theta: float) -> bool:
    """Whether two different edges lie flat at theta (four-point contact)."""
    return len({f[0] for f in _flat_edges(geo, cone, theta, _REST_TRACK_TOL)}) > 1


def _still_resting(geo: _Geometry, cone: _Cone, node: tuple[int, str], theta: float) -> bool:
    """Is the breakpoint ``theta`` of ``node`` a (weak) minimum of U? Same test as energy._is_min.

    The resting palm's active vertices are the edge's two ends; only the other palm needs the
    support search. This is the executor's hot path (called at every increment and probe), so
    it runs on plain Python floats (:func:`_vertex_lists`): the same IEEE operations in the same
    order as the array form, so the verdict is bit-for-bit that of the numpy version, at a
    fraction of the per-call overhead for the few dozen vertices of a part.
    """
    e, palm = node
    rl, jl = _vertex_lists(geo)
    c, s = math.cos(theta), math.sin(theta)
    n_p, n_q = (cone.n_l, cone.n_r) if palm == "left" else (cone.n_r, cone.n_l)
    w_p, w_q = (cone.c_l, cone.c_r) if palm == "left" else (cone.c_r, cone.c_l)
    mx, my = c * n_p[0] + s * n_p[1], -s * n_p[0] + c * n_p[1]
    j1, j2 = jl[e], jl[(e + 1) % geo.m]
    d1, d2 = -(j1[0] * mx + j1[1] * my), -(j2[0] * mx + j2[1] * my)
    dl_p, dr_p = min(d1, d2), max(d1, d2)
    qx, qy = c * n_q[0] + s * n_q[1], -s * n_q[0] + c * n_q[1]
    g = [-(x * qx + y * qy) for x, y in rl]
    threshold = max(g) - ANGLE_TOL * geo.size
    dq = [-(j[0] * qx + j[1] * qy) for j, gk in zip(jl, g, strict=True) if gk >= threshold]
    dl_q, dr_q = min(dq), max(dq)
    tol = SLOPE_TOL * geo.size
    return w_p * dl_p + w_q * dl_q <= tol and w_p * dr_p + w_q * dr_q >= -tol


_LISTS: dict[int, tuple[_Geometry, list[list[float]], list[list[float]]]] = {}


def _vertex_lists(geo: _Geometry) -> tuple[list[list[float]], list[list[float]]]:
    """``geo.r`` and ``geo.jr`` as nested Python lists, converted once per geometry object."""
    hit = _LISTS.get(id(geo))
    if hit is None or hit[0] is not geo:
        _LISTS.clear()  # one geometry per execution: keep only the current one
        hit = (geo, geo.r.tolist(), geo.jr.tolist())
        _LISTS[id(geo)] = hit
    return hit[1], hit[2]


def execute(part: Part, start_edge: Any, start_palm: Any, controls: Sequence[Any], *,
            sliding_transfer: bool = True, step: float = STEP) -> ExecutionResult:
    r"""Run the control polyline ``controls`` from ``(start_edge, start_palm)``.

    Parameters
    ----------
    part:
        The part.
    start_edge, start_palm:
        The part starts with that edge flat on that palm at the first control point.
    controls:
        :math:`(\phi, \beta)` points (rad), each with :math:`0 < \phi \le \pi`,
        :math:`|\beta| \le (\pi - \phi)/2`; consecutive points are joined by straight segments.
    sliding_transfer:
        False: edges may not bridge the hinge (see the module docstring).
    step:
        Largest increment along a segment (rad).
    """
    e0 = part.edge(start_edge).index
    p0 = check_palm(start_palm, "start_palm")
    pts = _controls(controls)
    if isinstance(step, bool) or not isinstance(step, (int, float)) or not 0 < step <= 0.5:
        raise InputError("step", step, "an increment in (0, 0.5] rad")
    geo = _Geometry(part)
    forbid = not sliding_transfer
    cone = _Cone(*pts[0])
    theta = cone.breakpoint(float(geo.alpha[e0]), p0)
    start_stable = _is_min(geo, cone, theta)
    theta, crossed = _descend(geo, cone, theta, forbid)
    crossings = int(crossed)
    node = _resting(geo, cone, theta, p0, _REST_TRACK_TOL)
    visited: list[tuple[int, str] | None] = [node]
    traj = [(cone.phi, cone.beta, theta)]
    multi = _multi(geo, cone, theta)
    held = False  # resting on a node that is not a minimum (pressed into the hinge)

    def settle(c: _Cone, start: float) -> None:
        nonlocal theta, node, multi, crossings, held, cone
        cone = c
        theta, crossed = _descend(geo, cone, start, forbid)
        crossings += int(crossed)
        prefer = node[1] if node is not None else None
        new_node = _resting(geo, cone, theta, prefer, _REST_TRACK_TOL)
        held = new_node is not None and not _is_min(geo, cone, theta)
        node = new_node
        multi = _multi(geo, cone, theta)
        if node != visited[-1]:
            visited.append(node)

    for (pa, ba), (pb, bb) in zip(pts[:-1], pts[1:], strict=True):
        n = max(1, math.ceil(max(abs(pb - pa), abs(bb - ba)) / step))

        def at(t: float, pa: float = pa, ba: float = ba, pb: float = pb, bb: float = bb
               ) -> _Cone:
            return _Cone(pa + t * (pb - pa), ba + t * (bb - ba))

        t_now = 0.0
        for k in range(1, n + 1):
            t_end = k / n
            for _ in range(_MAX_EVENTS_PER_STEP):
                if node is None or multi or held:
                    settle(at(t_end), theta if (node is None or multi) else
                           at(t_end).breakpoint(float(geo.alpha[node[0]]), node[1]))
                    t_now = t_end
                    break
                c_end = at(t_end)
                b_end = c_end.breakpoint(float(geo.alpha[node[0]]), node[1])
                if _still_resting(geo, c_end, node, b_end):
                    cone, theta, t_now = c_end, b_end, t_end  # moved with its palm (fast path)
                    break
                # the node stops being a minimum inside (t_now, t_end]: locate the event
                lo, hi = t_now, t_end
                for _ in range(_EVENT_BISECTIONS):
                    mid = 0.5 * (lo + hi)
                    c_mid = at(mid)
                    if _still_resting(geo, c_mid, node, c_mid.breakpoint(
                            float(geo.alpha[node[0]]), node[1])):
                        lo = mid
                    else:
                        hi = mid
                c_hi = at(hi)
                before = node
                start_hi = c_hi.breakpoint(float(geo.alpha[node[0]]), node[1])
                settle(c_hi, start_hi)
                t_now = hi
                if node == before and not held and abs(theta - start_hi) <= _NO_MOVE:
                    # just past the event the slope is still within SLOPE_TOL: re-settle a little
                    # further on (at most at the end of the increment, the plain stepping rule)
                    push = _PUSH_FRACTION * (t_end - t_now)
                    while True:
                        t_try = min(t_end, hi + push)
                        c_try = at(t_try)
                        settle(c_try, c_try.breakpoint(float(geo.alpha[before[0]]), before[1]))
                        t_now = t_try
                        if node != before or held or t_try >= t_end:
                            break
                        push *= 10.0
                    if t_now >= t_end:
                        break
                    continue
                if node == before and held:
                    continue  # pressed into the hinge: carried on by the held branch above
                if t_now >= t_end:
                    break
            traj.append((cone.phi, cone.beta, theta))
    return ExecutionResult((e0, p0), tuple(pts), tuple(visited), node, theta, start_stable,
                           bool(sliding_transfer), crossings, tuple(traj))

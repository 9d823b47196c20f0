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
   minimum of its basin (:func:`quasistatic.palms.energy.descend`; frictionless, quasistatic, no
   kinetic energy); then the increment is continued from there.

In a four-point contact (two edges flat) step 1 is skipped and the part descends from where it
was. The executor knows nothing of Lemma 9, regions or the transition graph: it is the
independent check of plans and of :func:`quasistatic.palms.tilt.tilt_outcome`.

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

from ..errors import InputError
from ..numbers import real_number
from ..part import Part
from .energy import (
    ANGLE_TOL,
    SLOPE_TOL,
    TRACK_TOL,
    _Cone,
    _descend,
    _descend_to,
    _flat_edges,
    _Geometry,
    _is_min,
    _pick_resting,
)
from .manipulator import FLAT_TOL, check_cone, check_palm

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


def _multi(flats: list[tuple[int, str]]) -> bool:
    """Whether two different edges lie flat (``flats``: :func:`_flat_edges` at
    ``_REST_TRACK_TOL``): a four-point contact."""
    return len({f[0] for f in flats}) > 1


#: The last part executed and its geometry, as one tuple: read and replaced whole, so that
#: threads executing different parts never mix them up.
_GEOMETRY: tuple[Part, Any] | None = None


def _geometry(part: Part) -> tuple[_Geometry, list[float], float]:
    """``_Geometry(part)`` (its ``rl``, ``jl``: the hull vectors as Python lists), ``geo.alpha``
    as a Python list and the largest vertex distance from the CG; kept for the last part (a plan
    executes one part many times; parts are immutable, and the executor only reads these)."""
    global _GEOMETRY
    last = _GEOMETRY
    if last is not None and last[0] is part:
        return last[1]
    geo = _Geometry(part)
    hit = (geo, geo.alpha.tolist(), max(math.hypot(x, y) for x, y in geo.rl))
    _GEOMETRY = (part, hit)
    return hit


def _rests_at(rl: list[list[float]], jl: list[list[float]], j1: list[float], j2: list[float],
              left: bool, alpha: float, tie: float, tol: float, phi: float, beta: float
              ) -> float | None:
    """Breakpoint of node ``(e, "left" if left else "right")`` in the cone ``(phi, beta)`` if it
    is a (weak) minimum of U there, else None. Same test as energy._is_min.

    This is the executor's hot path (every increment and every bisection probe), so it is fused:
    it computes only what the test needs of :class:`quasistatic.palms.energy._Cone` (palm angles,
    normals, weights; no object), the breakpoint (``_Cone.breakpoint`` and ``wrap_angle``
    inlined) and the slopes on plain Python floats (``rl``, ``jl``: ``geo.r``, ``geo.jr`` as
    lists; or only the candidates of :func:`_support_candidates`, which give the same support
    and ties). Every value goes through the same IEEE operations in the same order as those
    functions and the array form of energy._is_min (negations, which are exact, aside), so the
    verdict and the breakpoint are bit-for-bit theirs. The resting palm's active vertices are
    the edge's two ends ``j1``, ``j2`` (quarter-turned); only the other palm needs the support
    search. ``tie`` and ``tol`` are ``ANGLE_TOL * geo.size`` and ``SLOPE_TOL * geo.size``.
    """
    pi = math.pi
    psi_l = 0.5 * (pi + phi) + beta  # manipulator.palm_angles
    psi_r = 0.5 * (pi - phi) + beta
    delta = 0.5 * (pi - phi)
    if delta <= FLAT_TOL:
        c_l = c_r = 0.5
    else:
        k = 2.0 * math.sin(0.5 * phi) * math.sin(delta)
        c_l = math.sin(delta + beta) / k
        c_r = math.sin(delta - beta) / k
    # inward normals n_L = (sin psi_L, -cos psi_L), n_R = (-sin psi_R, cos psi_R)
    sl, cl, sr, cr = math.sin(psi_l), math.cos(psi_l), math.sin(psi_r), math.cos(psi_r)
    if left:
        x = psi_l + pi - alpha
        p0, p1, q0, q1, w_p, w_q = sl, -cl, -sr, cr, c_l, c_r
    else:
        x = psi_r - alpha
        p0, p1, q0, q1, w_p, w_q = -sr, cr, sl, -cl, c_r, c_l
    y = math.fmod(x + pi, 2.0 * pi)  # manipulator.wrap_angle
    if y <= 0.0:
        y += 2.0 * pi
    theta = y - pi
    c, s = math.cos(theta), math.sin(theta)
    mx, my = c * p0 + s * p1, -s * p0 + c * p1
    d1, d2 = -(j1[0] * mx + j1[1] * my), -(j2[0] * mx + j2[1] * my)
    dl_p = d2 if d2 < d1 else d1  # min(d1, d2)
    dr_p = d2 if d2 > d1 else d1  # max(d1, d2)
    qx, qy = c * q0 + s * q1, -s * q0 + c * q1
    if len(jl) == 1:  # a single candidate: it is the support, and its own only tie
        jk = jl[0]
        dl_q = dr_q = -(jk[0] * qx + jk[1] * qy)
    else:
        # support of the other palm: g_k = -h_k; g_k >= max(g) - tie  <=>  h_k <= min(h) + tie
        h = [xk * qx + yk * qy for xk, yk in rl]
        lim = min(h) + tie
        dq = [jk[0] * qx + jk[1] * qy for jk, hk in zip(jl, h, strict=True) if hk <= lim]
        dl_q, dr_q = -max(dq), -min(dq)  # min and max of -(j_k . q)
    if w_p * dl_p + w_q * dl_q <= tol and w_p * dr_p + w_q * dr_q >= -tol:
        return theta
    return None


def _locate_event(rl: list[list[float]], jl: list[list[float]], j1: list[float],
                  j2: list[float], left: bool, alpha: float, tie: float, tol: float,
                  pa: float, dp: float, ba: float, db: float, lo: float, hi: float) -> float:
    """Bisect ``_EVENT_BISECTIONS`` times on ``[lo, hi]`` (the node rests at ``lo``, not at
    ``hi``) in the cones ``(pa + t dp, ba + t db)``; returns the final ``hi``.

    The probe is :func:`_rests_at` inlined (the same operations in the same order, so the
    verdicts, and ``hi``, are bit-for-bit those of calling it), with the function lookups and
    the per-call overhead taken out of the loop.
    """
    sin, cos, fmod = math.sin, math.cos, math.fmod
    pi = math.pi
    two_pi = 2.0 * pi
    single = len(jl) == 1
    jk0 = jl[0]
    for _ in range(_EVENT_BISECTIONS):
        mid = 0.5 * (lo + hi)
        phi, beta = pa + mid * dp, ba + mid * db
        psi_l = 0.5 * (pi + phi) + beta
        psi_r = 0.5 * (pi - phi) + beta
        delta = 0.5 * (pi - phi)
        if delta <= FLAT_TOL:
            c_l = c_r = 0.5
        else:
            k = 2.0 * sin(0.5 * phi) * sin(delta)
            c_l = sin(delta + beta) / k
            c_r = sin(delta - beta) / k
        sl, cl, sr, cr = sin(psi_l), cos(psi_l), sin(psi_r), cos(psi_r)
        if left:
            x = psi_l + pi - alpha
            p0, p1, q0, q1, w_p, w_q = sl, -cl, -sr, cr, c_l, c_r
        else:
            x = psi_r - alpha
            p0, p1, q0, q1, w_p, w_q = -sr, cr, sl, -cl, c_r, c_l
        y = fmod(x + pi, two_pi)
        if y <= 0.0:
            y += two_pi
        theta = y - pi
        c, s = cos(theta), sin(theta)
        mx, my = c * p0 + s * p1, -s * p0 + c * p1
        d1, d2 = -(j1[0] * mx + j1[1] * my), -(j2[0] * mx + j2[1] * my)
        dl_p = d2 if d2 < d1 else d1
        dr_p = d2 if d2 > d1 else d1
        qx, qy = c * q0 + s * q1, -s * q0 + c * q1
        if single:
            dl_q = dr_q = -(jk0[0] * qx + jk0[1] * qy)
        else:
            h = [xk * qx + yk * qy for xk, yk in rl]
            lim = min(h) + tie
            dq = [jk[0] * qx + jk[1] * qy for jk, hk in zip(jl, h, strict=True) if hk <= lim]
            dl_q, dr_q = -max(dq), -min(dq)
        if w_p * dl_p + w_q * dl_q <= tol and w_p * dr_p + w_q * dr_q >= -tol:
            lo = mid
        else:
            hi = mid
    return hi


#: Opening range (rad) around which the candidate support vertices of the resting node's other
#: palm are found for the plain increments (:func:`_support_candidates`): a few increments at
#: the validation step, so one search serves several increments and the candidate set stays small.
_SUPPORT_WINDOW = 0.1

#: Slack (rad) added to the opening range a candidate set must cover, and (times the part's
#: size) to its support margin: far above the ~1e-15 round-off of the computed angles and
#: supports, so no vertex that can be a support or a tie of one inside the range is dropped.
_CANDIDATE_SLACK = 1e-9


def _support_candidates(rl: list[list[float]], jl: list[list[float]], left: bool, alpha: float,
                        tie: float, size: float, radius: float, phi: float, beta: float,
                        width: float) -> tuple[list[list[float]], list[list[float]]]:
    """The other palm's vertices that can support it (or tie) while ``(e, palm)`` rests flat.

    With edge ``e`` flat on one palm, the other palm's normal in the part's frame is at the
    angle ``alpha_e - phi - pi/2`` (left palm) or ``alpha_e + phi - pi/2`` (right palm): it does
    not depend on the tilt and turns by ``|phi' - phi|`` between openings. A vertex's support
    ``h_k = r_k . q`` then changes by at most ``|r_k| |phi' - phi| <= radius * width``, so every
    vertex that is the support or within ``tie`` of it at some opening within ``width`` of
    ``phi`` has ``h_k(phi) <= min h(phi) + tie + 2 radius width`` (plus round-off slack). The
    subsets (in vertex order) hold all of them: :func:`_rests_at` computes the same support,
    ties and slopes from them as from all vertices, for any cone in that range.
    """
    pi = math.pi
    if left:
        psi = 0.5 * (pi - phi) + beta
        q0, q1, x = -math.sin(psi), math.cos(psi), 0.5 * (pi + phi) + beta + pi - alpha
    else:
        psi = 0.5 * (pi + phi) + beta
        q0, q1, x = math.sin(psi), -math.cos(psi), 0.5 * (pi - phi) + beta - alpha
    c, s = math.cos(x), math.sin(x)
    qx, qy = c * q0 + s * q1, -s * q0 + c * q1
    h = [xk * qx + yk * qy for xk, yk in rl]
    lim = (min(h) + tie + 2.0 * radius * (width + _CANDIDATE_SLACK)
           + _CANDIDATE_SLACK * size)
    keep = [k for k, hk in enumerate(h) if hk <= lim]
    return [rl[k] for k in keep], [jl[k] for k in keep]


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
    expected_step = "an increment in (0, 0.5] rad"
    step_in = step
    step = real_number(step, "step", expected_step)
    if not 0 < step <= 0.5:
        raise InputError("step", step_in, expected_step)
    geo, al, radius = _geometry(part)
    rl, jl = geo.rl, geo.jl
    tie, tol = ANGLE_TOL * geo.size, SLOPE_TOL * geo.size
    # candidate support vertices for the plain increments: valid for cand_node, openings within
    # _SUPPORT_WINDOW of cand_phi
    cand_node: tuple[int, str] | None = None
    cand_phi, cand_r, cand_j = 0.0, rl, jl
    forbid = not sliding_transfer
    cone = _Cone(*pts[0])
    theta = cone.breakpoint(al[e0], p0)
    start_stable = _is_min(geo, cone, theta)
    theta, crossed = _descend(geo, cone, theta, forbid)
    crossings = int(crossed)
    flats = _flat_edges(geo, cone, theta, _REST_TRACK_TOL)
    node = _pick_resting(cone, flats, p0)
    visited: list[tuple[int, str] | None] = [node]
    phi_now, beta_now = cone.phi, cone.beta  # the cone the part is in (for the trajectory)
    traj = [(phi_now, beta_now, theta)]
    multi = _multi(flats)
    held = False  # resting on a node that is not a minimum (pressed into the hinge)

    def settle(c: _Cone, start: float) -> None:
        nonlocal theta, node, multi, crossings, held, phi_now, beta_now
        phi_now, beta_now = c.phi, c.beta
        theta, crossed, at_min = _descend_to(geo, c, start, forbid)
        crossings += int(crossed)
        prefer = node[1] if node is not None else None
        flats = _flat_edges(geo, c, theta, _REST_TRACK_TOL)  # as _resting and _multi find them
        new_node = _pick_resting(c, flats, prefer)
        # _is_min(theta) is known True if descend found it at this very (nonzero) theta
        held = new_node is not None and not (
            (at_min == theta and theta != 0.0) or _is_min(geo, c, theta))
        node = new_node
        multi = _multi(flats)
        if node != visited[-1]:
            visited.append(node)

    for (pa, ba), (pb, bb) in zip(pts[:-1], pts[1:], strict=True):
        n = max(1, math.ceil(max(abs(pb - pa), abs(bb - ba)) / step))
        dp, db = pb - pa, bb - ba  # the cone at parameter t is (pa + t * dp, ba + t * db)

        t_now = 0.0
        for k in range(1, n + 1):
            t_end = k / n
            for _ in range(_MAX_EVENTS_PER_STEP):
                if node is None or multi or held:
                    c_end = _Cone(pa + t_end * dp, ba + t_end * db)
                    settle(c_end, theta if (node is None or multi) else
                           c_end.breakpoint(al[node[0]], node[1]))
                    t_now = t_end
                    break
                e, left = node[0], node[1] == "left"
                a_e, j1, j2 = al[e], jl[e], jl[(e + 1) % geo.m]
                phi_end, beta_end = pa + t_end * dp, ba + t_end * db
                if cand_node != node or not abs(phi_end - cand_phi) <= _SUPPORT_WINDOW:
                    cand_node, cand_phi = node, phi_end
                    cand_r, cand_j = _support_candidates(rl, jl, left, a_e, tie, geo.size, radius,
                                                         phi_end, beta_end, _SUPPORT_WINDOW)
                b_end = _rests_at(cand_r, cand_j, j1, j2, left, a_e, tie, tol, phi_end,
                                  beta_end)
                if b_end is not None:  # moved with its palm (fast path)
                    phi_now, beta_now, theta, t_now = phi_end, beta_end, b_end, t_end
                    break
                # the node stops being a minimum inside (t_now, t_end]: locate the event
                lo, hi = t_now, t_end
                # all probes have openings between those at t_now and t_end
                rq, jq = _support_candidates(rl, jl, left, a_e, tie, geo.size, radius, phi_end,
                                             beta_end, abs(dp) * (t_end - t_now))
                hi = _locate_event(rq, jq, j1, j2, left, a_e, tie, tol, pa, dp, ba, db, lo, hi)
                c_hi = _Cone(pa + hi * dp, ba + hi * db)
                before = node
                start_hi = c_hi.breakpoint(a_e, node[1])
                settle(c_hi, start_hi)
                t_now = hi
                if node == before and not held and abs(theta - start_hi) <= _NO_MOVE:
                    # just past the event the slope is still within SLOPE_TOL: re-settle a little
                    # further on (at most at the end of the increment, the plain stepping rule)
                    push = _PUSH_FRACTION * (t_end - t_now)
                    while True:
                        t_try = min(t_end, hi + push)
                        c_try = _Cone(pa + t_try * dp, ba + t_try * db)
                        settle(c_try, c_try.breakpoint(al[before[0]], before[1]))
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
            traj.append((phi_now, beta_now, theta))
    return ExecutionResult((e0, p0), tuple(pts), tuple(visited), node, theta, start_stable,
                           bool(sliding_transfer), crossings, tuple(traj))

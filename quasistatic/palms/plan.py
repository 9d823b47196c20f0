r"""Reorientation plans for the two-palm cone manipulator (Sec. 3.3, Thm. 8, Fig. 3.9).

A plan takes the part from a start state ``(edge, palm)`` to a goal ``(edge, palm)`` or
``(edge, any palm)``:

1. **Search**: breadth-first search over the transition graph (:mod:`quasistatic.palms.graph`,
   by default the model's exact arcs) gives a shortest path of states (to the nearer palm for an
   "any" goal) using only arcs with an opening interval at least ``2 * margin`` wide. If the
   model refuses an arc at every candidate opening (step 3), that arc is removed and the search
   repeated, at most :data:`MAX_PATHS` times.
2. **Instantiation**: each arc is a pure tilt at one opening :math:`\phi_k` chosen inside the
   arc's opening intervals with the widest margin from their ends first (the midpoint of the
   widest interval; the margin, in radians from the nearest end, is reported per step), and at
   least ``margin`` (:data:`OPENING_MARGIN` by default) from the ends for every candidate
   (:func:`candidate_openings`). A tilt from
   the left palm runs from the left palm horizontal to the right palm horizontal,

   .. math::

       (\phi_k, +\beta_{max}(\phi_k)) \to (\phi_k, -\beta_{max}(\phi_k)), \qquad
       \beta_{max}(\phi) = \frac{\pi - \phi}{2},

   and conversely from the right palm (the cone frame of Sec. 3.1: bisector +y, the left palm at
   :math:`\pi/2 + \phi/2 + \beta`, the right palm at :math:`\pi/2 - \phi/2 + \beta`). Between two
   tilts the part rests on the baseline of its region (its palm horizontal); the motion from one
   opening to the next is found by Thm. 8 (:func:`quasistatic.palms.regions.decompose`: at most two
   tilts and one fixed-theta squeeze, here a single fixed-theta squeeze along the baseline,
   :math:`d\beta/d\phi = \epsilon/2`). The plan starts with the start palm horizontal at the
   first tilt's opening.
3. **Validation**: the plan is executed in the frictionless quasistatic model
   (:func:`quasistatic.palms.simulate.execute`: the part descends the potential energy after every
   small increment of every motion) and every step must end in the path's next state (a tilt of
   a nearly round part may pass transient rests on its way; the arc is the tilt's outcome). A
   tilt that ends elsewhere makes the planner try that arc's next candidate opening (and execute
   the whole plan again), then the next path; a plan that fails is never returned
   (``found=False`` with the reason).

>>> from quasistatic.part import builtin_part
>>> p = plan(builtin_part("square"), "0:left", "1:any")
>>> p.found, [str(n) for n in p.path], [s.motion for s in p.steps]
(True, ['0:left', '1:right'], ['tilt'])
>>> plan(builtin_part("triangle"), "0:left", "0:right",
...      sliding_transfer=False).reason  # doctest: +ELLIPSIS
'No path between 0:left and 0:right: ...'
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

from ..errors import InputError
from ..numbers import is_integer, real_number
from ..part import Part, require_part
from .graph import (
    PALMS,
    GraphArc,
    Node,
    TransitionGraph,
    check_graph_size,
    check_opening,
    transition_graph,
)
from .manipulator import baseline_tilt, beta_max

__all__ = [
    "OPENING_MARGIN",
    "NARROW_MARGIN_FRACTION",
    "MAX_PATHS",
    "ANGLE_MATCH_TOL",
    "WEDGE_TOL",
    "PlanStep",
    "Plan",
    "plan",
    "parse_state",
    "beta_max",
    "candidate_openings",
    "opening_margin",
    "SqueezePredicate",
    "PREDICATE_CANDIDATES",
]

#: A caller's test of one squeeze segment: ``accept(node, start, end)`` with ``start``/``end`` the
#: cone configurations ``(phi, beta)`` of a fixed-theta squeeze along ``node``'s baseline; False
#: rejects it (e.g. fscells' "this closing squeeze may jam at mu").
SqueezePredicate = Callable[["Node", tuple[float, float], tuple[float, float]], bool]

#: With a squeeze predicate, each usable opening interval also offers this many evenly spaced
#: openings (inside its margins) after the usual candidates, so that the planner has squeezes to
#: choose from when the predicate rejects the usual ones.
PREDICATE_CANDIDATES = 8

#: Distance (rad, ~2.9 deg) kept between a chosen tilt opening and the ends of its interval: the
#: ends are critical openings phi*_k where the outcome changes (Lemma 9), so a real device's
#: positioning error must not carry the plan across one (Ch. 8.1.2 asks for "a little slack").
OPENING_MARGIN = 0.05

#: Kept for compatibility: intervals narrower than twice the plan margin are no longer used
#: (a plan needs an opening ``margin`` from both ends), so no fraction of a width is taken.
NARROW_MARGIN_FRACTION = 0.25

#: How many graph paths are tried (each search drops the arcs the model refused) before the
#: planner gives up on validation.
MAX_PATHS = 16

#: Two cone configurations closer than this (rad) are the same control point: a squeeze of zero
#: length is left out of the plan (openings are chosen to ~1e-15; 1e-12 is far below any margin).
ANGLE_MATCH_TOL = 1e-12

#: Largest increment (rad) of the validating execution. The executor locates every event inside
#: an increment by bisection, so the increment only bounds how far a minimum can drift between
#: re-settlings; 0.05 rad equals OPENING_MARGIN. On 120 random plans (5- to 24-gons, seed 1) the
#: visited sequences at 0.01, 0.05 and 0.15 rad were identical, and 0.05 is ~3x faster than the
#: executor's default (examples/bench_graph.py measures the plan time).
VALIDATION_STEP = 0.05

#: A tilt opening this close (rad) to one of the part's four-point contacts (two edges flush on
#: the two palms: a regular part wedged in the cone, e.g. the triangle at pi/3) is where the
#: state the part is labelled with rests on round-off, and the outcome may depend on the
#: execution's increment: a plan with such an opening is also executed at the executor's default
#: step, and an opening that fails there is replaced like one the validation refuses. The
#: widest-margin openings hit four-point contacts to round-off (~1e-15); 1e-6 is SNAP_TOL.
WEDGE_TOL = 1e-6


# ---------------------------------------------------------------------------------- records
@dataclass(frozen=True)
class PlanStep:
    """One palm motion from ``start`` to ``end`` (each ``(phi, beta)``, radians).

    ``motion`` is "tilt" (phi fixed) or "squeeze" (a fixed-theta squeeze, the resting palm fixed,
    :math:`d\\beta/d\\phi = \\epsilon/2`). ``margin`` (tilts only, else None) is the distance
    (rad) of the tilt's opening from the nearest end of its arc's opening interval: an opening
    error smaller than that keeps the outcome.
    """

    motion: str
    start: tuple[float, float]
    end: tuple[float, float]
    margin: float | None = None

    def to_dict(self) -> dict[str, Any]:
        return {
            "motion": self.motion,
            "start": {"opening": self.start[0], "tilt": self.start[1]},
            "end": {"opening": self.end[0], "tilt": self.end[1]},
            "margin": self.margin,
        }


@dataclass(frozen=True)
class Plan:
    """A reorientation plan (or the reason there is none).

    ``path`` is the sequence of states from start to goal (empty when not found), ``steps`` the
    palm motions, ``openings`` the tilt opening chosen for each arc, ``reason`` None when found;
    ``graph_method`` the tilt outcomes of the graph the path was found in.
    """

    found: bool
    path: tuple[Node, ...]
    steps: tuple[PlanStep, ...]
    reason: str | None
    start: Node | None = None
    goal: tuple[int, str | None] | None = None
    openings: tuple[float, ...] = ()
    sliding_transfer: bool = True
    min_opening: float = 0.0
    paths_tried: int = field(default=0, compare=False)
    graph_method: str = "exact"

    @property
    def controls(self) -> tuple[tuple[float, float], ...]:
        """The control points ``(phi, beta)`` of the plan, in order (first = start pose)."""
        return controls_of(self.steps)

    def to_dict(self) -> dict[str, Any]:
        return {
            "found": self.found,
            "path": [n.to_dict() for n in self.path],
            "steps": [s.to_dict() for s in self.steps],
            "reason": self.reason,
        }


def controls_of(steps: Sequence[PlanStep]) -> tuple[tuple[float, float], ...]:
    """The control points ``(phi, beta)`` of consecutive ``steps``: the first start, then every
    end (consecutive steps share their end points)."""
    pts: list[tuple[float, float]] = []
    for s in steps:
        if not pts:
            pts.append(s.start)
        pts.append(s.end)
    return tuple(pts)


# ---------------------------------------------------------------------------------- inputs
def parse_state(spec: Any, field_name: str, *, allow_any: bool = False) -> tuple[int, str | None]:
    """Parse ``"I:left"``, ``"I:right"`` (and ``"I:any"`` if ``allow_any``) or ``(I, palm)``.

    Returns ``(edge, palm)`` with palm None for "any". Malformed input raises InputError.

    >>> parse_state("2:left", "start"), parse_state((1, "any"), "goal", allow_any=True)
    ((2, 'left'), (1, None))
    """
    palms = PALMS + (("any",) if allow_any else ())
    expected = "EDGE:" + "|".join(palms) + " (e.g. 0:left)"
    if isinstance(spec, Node):
        return spec.edge, spec.palm
    if isinstance(spec, str):
        parts = spec.strip().split(":")
        if len(parts) != 2:
            raise InputError(field_name, spec, expected)
        edge_txt, palm = parts[0].strip(), parts[1].strip().lower()
        try:
            edge = int(edge_txt)
        except ValueError:
            raise InputError(field_name, spec, expected) from None
    elif isinstance(spec, (tuple, list)) and len(spec) == 2:
        edge, palm = spec
        if palm is None and allow_any:
            palm = "any"
        if not is_integer(edge) or not isinstance(palm, str):
            raise InputError(field_name, spec, expected)
        edge = int(edge)
    else:
        raise InputError(field_name, spec, expected)
    if palm not in palms:
        raise InputError(field_name, spec, expected)
    return int(edge), (None if palm == "any" else palm)


def _baseline(phi: float, palm: str) -> tuple[float, float]:
    """The cone with ``palm`` horizontal at opening ``phi`` (its region's baseline)."""
    return (phi, baseline_tilt(palm, phi))


def candidate_openings(arc: GraphArc, previous: float | None = None,
                       margin: float = OPENING_MARGIN, extra: int = 0) -> list[float]:
    r"""Tilt openings to try for ``arc``, widest margin first, each ``margin`` inside its interval.

    Only intervals :math:`[lo, hi)` of width :math:`w \ge 2\,\text{margin}` are used; their
    candidates are the midpoint (margin :math:`w/2`, the widest interval first), the point of
    :math:`[lo + \text{margin}, hi - \text{margin}]` nearest the previous opening (Ch. 8.1.2:
    small changes of opening between tilts), and the two ends of that range. ``extra`` > 0
    appends that many evenly spaced openings of every such range.
    """
    out: list[float] = []
    for lo, hi in sorted(arc.openings, key=lambda iv: -(iv[1] - iv[0])):
        if hi - lo < 2.0 * margin:
            continue
        a, b = lo + margin, hi - margin
        picks = [0.5 * (lo + hi)]
        if previous is not None:
            picks.append(min(max(previous, a), b))
        picks += [a, b]
        for x in picks:
            if all(abs(x - y) > ANGLE_MATCH_TOL for y in out):
                out.append(x)
    for lo, hi in sorted(arc.openings, key=lambda iv: -(iv[1] - iv[0])) if extra > 0 else ():
        if hi - lo < 2.0 * margin:
            continue
        for j in range(extra):
            x = lo + margin + (hi - lo - 2.0 * margin) * (j + 0.5) / extra
            if all(abs(x - y) > ANGLE_MATCH_TOL for y in out):
                out.append(x)
    return out


def opening_margin(arc: GraphArc, phi: float) -> float:
    """Distance (rad) of ``phi`` from the nearest end of the ``arc`` interval holding it (0 if
    none holds it)."""
    return max((min(phi - lo, hi - phi) for lo, hi in arc.openings if lo <= phi <= hi),
               default=0.0)


def _usable(arc: GraphArc, margin: float) -> bool:
    return any(hi - lo >= 2.0 * margin for lo, hi in arc.openings)


# ---------------------------------------------------------------------------------- mechanics
def _decompose(part: Part, node: Node, start: tuple[float, float], end: tuple[float, float]
               ) -> list[PlanStep]:
    """Thm. 8 motions inside ``node``'s region from ``start`` to ``end`` (mechanics module).

    Both ends are on the region's baseline here, where Thm. 8's answer is the single fixed-theta
    squeeze along the baseline; that is also the fallback while :mod:`quasistatic.palms.regions` is
    not available.
    """
    try:
        from .regions import decompose
    except ImportError:
        segs: list[Any] = [("squeeze", start, end)]
    else:
        segs = list(decompose(part, node.edge, node.palm, start=start, end=end))
    steps = []
    for seg in segs:
        motion, a, b = _segment_fields(seg)
        if abs(a[0] - b[0]) <= ANGLE_MATCH_TOL and abs(a[1] - b[1]) <= ANGLE_MATCH_TOL:
            continue
        steps.append(PlanStep(motion, a, b))
    return steps


def _segment_fields(seg: Any) -> tuple[str, tuple[float, float], tuple[float, float]]:
    if isinstance(seg, (tuple, list)) and len(seg) == 3:
        motion, a, b = seg
    else:
        motion, a, b = seg.motion, seg.start, seg.end
    return str(motion), (float(a[0]), float(a[1])), (float(b[0]), float(b[1]))


def _execute(part: Part, node: Node, controls: Sequence[tuple[float, float]],
             sliding_transfer: bool = True, step: float = VALIDATION_STEP
             ) -> tuple[Node | None, tuple[Node, ...]]:
    """Run ``controls`` from ``node`` in the frictionless model at increments of ``step``;
    (final state, visited states)."""
    from .simulate import execute

    res = execute(part, node.edge, node.palm, controls=list(controls),
                  sliding_transfer=sliding_transfer, step=step)
    final = _as_node(res.final)
    visited = tuple(n for n in (_as_node(v) for v in res.visited) if n is not None)
    return final, visited


def _as_node(x: Any) -> Node | None:
    if x is None:
        return None
    if isinstance(x, Node):
        return x
    if isinstance(x, (tuple, list)):
        return Node(int(x[0]), str(x[1]))
    return Node(int(x.edge), str(x.palm))


def _dedup(seq: Sequence[Node]) -> tuple[Node, ...]:
    out: list[Node] = []
    for n in seq:
        if not out or out[-1] != n:
            out.append(n)
    return tuple(out)


# ---------------------------------------------------------------------------------- planner
def _shortest_path(graph: TransitionGraph, start: Node, targets: Sequence[Node],
                   bad: set[tuple[Node, Node]], margin: float | None = None
                   ) -> list[Node] | None:
    """A BFS shortest path from ``start`` to the nearest target avoiding the arcs in ``bad``
    (and, given ``margin``, the arcs with no interval ``2 * margin`` wide)."""
    import networkx as nx

    dg = graph.digraph

    def keep(u: Node, v: Node) -> bool:
        return (u, v) not in bad and (margin is None or _usable(dg[u][v]["arc"], margin))

    view = nx.subgraph_view(dg, filter_edge=keep)
    best: list[Node] | None = None
    for t in targets:
        try:
            p = nx.shortest_path(view, start, t)
        except nx.NetworkXNoPath:
            continue
        if best is None or (len(p), p) < (len(best), best):
            best = p
    return best


def _build(part: Part, path: Sequence[Node], openings: Sequence[float],
           margins: Sequence[float | None] | None = None) -> list[PlanStep]:
    """The palm motions for ``path`` with the tilt openings ``openings`` (no execution)."""
    steps: list[PlanStep] = []
    here: tuple[float, float] | None = None  # the current cone configuration
    for k, phi in enumerate(openings):
        src, dst = path[k], path[k + 1]
        t0, t1 = _baseline(phi, src.palm), _baseline(phi, dst.palm)
        if here is not None:
            steps += _decompose(part, src, here, t0)
        steps.append(PlanStep("tilt", t0, t1, None if margins is None else margins[k]))
        here = t1
    return steps


def _first_deviation(path: Sequence[Node], visited: Sequence[Node]) -> int:
    """Index of the first arc of ``path`` whose tilt did not end where the path says."""
    for j in range(1, len(path)):
        if j >= len(visited) or visited[j] != path[j]:
            return j - 1
    return len(path) - 2  # the path was followed but the part moved on: blame the last tilt


def _step_run(part: Part, graph: TransitionGraph, path: Sequence[Node],
              openings: Sequence[float], k: int, phi: float
              ) -> tuple[Node | None, tuple[Node, ...]]:
    """Arc ``k`` of ``path`` tilted at ``phi`` (after the squeeze from the previous tilt's end),
    executed alone from ``path[k]`` in the model: (final state, visited states)."""
    src, dst = path[k], path[k + 1]
    t0, t1 = _baseline(phi, src.palm), _baseline(phi, dst.palm)
    if k == 0:
        controls = [t0, t1]
    else:
        here = _baseline(openings[k - 1], src.palm)
        controls = [here] + [s.end for s in _decompose(part, src, here, t0)] + [t1]
    return _execute(part, src, controls, graph.sliding_transfer)


def _step_ok(part: Part, graph: TransitionGraph, path: Sequence[Node], openings: Sequence[float],
             k: int, phi: float) -> bool:
    """Whether arc ``k`` of ``path`` tilted at ``phi`` ends in ``path[k + 1]`` in the model, alone
    (a tilt may pass transient rests on its way: the arc is the tilt's outcome)."""
    return _step_run(part, graph, path, openings, k, phi)[0] == path[k + 1]


def _wedge_failure(part: Part, graph: TransitionGraph, path: Sequence[Node],
                   openings: Sequence[float], controls: Sequence[tuple[float, float]]
                   ) -> tuple[int, tuple[Node, ...]] | None:
    """The first tilt at a four-point contact (:data:`WEDGE_TOL`) when the plan, executed at
    the executor's default step, does not end in its goal (with what it visited); None if no
    opening is at one or the plan ends in its goal there too."""
    from .partition import four_point_contacts
    from .simulate import STEP, _geometry

    wedges = four_point_contacts(_geometry(part)[0].alpha)[0].tolist()  # the executor's geometry
    at = [k for k, phi in enumerate(openings) if any(abs(w - phi) <= WEDGE_TOL for w in wedges)]
    if not at:
        return None
    final, visited = _execute(part, path[0], controls, graph.sliding_transfer, STEP)
    return None if final == path[-1] else (at[0], visited)


def _first_failing_step(part: Part, graph: TransitionGraph, path: Sequence[Node],
                        openings: Sequence[float]) -> tuple[int, tuple[Node, ...]] | None:
    """The first step that does not end in its path state when executed alone (with what it
    visited), None if every step does."""
    for k, phi in enumerate(openings):
        final, visited = _step_run(part, graph, path, openings, k, phi)
        if final != path[k + 1]:
            return k, visited
    return None


def _validated(part: Part, graph: TransitionGraph, path: Sequence[Node],
               margin: float = OPENING_MARGIN, accept: SqueezePredicate | None = None
               ) -> tuple[list[PlanStep], list[float]] | tuple[int, str]:
    """Steps and openings for ``path`` that the model executes exactly, or why there are none.

    The plan with every arc's first candidate opening is executed as a whole
    (:func:`quasistatic.palms.simulate.execute` re-settles the part after every small increment and
    reports the visited states). A plan whose execution visits exactly the path is returned; else
    each step is executed alone (the part rests flat on its palm at the step's start, so the
    step's outcome depends only on its own controls), and a plan whose every step ends in its
    path state is returned too (its tilts pass transient rests). At the first step that ends
    elsewhere that arc's next candidate openings are tried until one does; then the whole plan
    is executed again. With a squeeze predicate ``accept`` every squeeze between two tilts
    must be accepted by it: the openings are the first candidates (in order) whose squeezes it
    accepts (:func:`_accepted_choice`), and a replacement opening must keep them accepted.
    """
    arcs: list[GraphArc] = []
    for k in range(len(path) - 1):
        got = graph.arc(path[k], path[k + 1])
        if got is None:  # the path comes from a search of this graph
            raise InputError("path", f"{path[k]} -> {path[k + 1]}", "an arc of the graph")
        arcs.append(got)
    cands: list[list[float]] = []
    for arc in arcs:
        cands.append(candidate_openings(arc, cands[-1][0] if cands else None, margin,
                                        PREDICATE_CANDIDATES if accept is not None else 0))
        if not cands[-1]:
            return len(cands) - 1, (f"the arc {path[len(cands) - 1]} -> {path[len(cands)]} has "
                                    f"no opening interval {2 * margin:.6g} rad wide")
    choice = [0] * len(arcs)
    if accept is not None:
        picked = _accepted_choice(path, cands, accept)
        if isinstance(picked, int):
            return picked, (f"every candidate opening of the tilt {path[picked]} -> "
                            f"{path[picked + 1]} needs a squeeze that the squeeze predicate "
                            "rejects")
        choice = picked
    openings = [c[j] for c, j in zip(cands, choice, strict=True)]
    for _ in range(sum(len(c) for c in cands) + 1):
        margins = [opening_margin(a, x) for a, x in zip(arcs, openings, strict=True)]
        steps = _build(part, path, openings, margins)
        controls = [steps[0].start] + [s.end for s in steps]
        final, visited = _execute(part, path[0], controls, graph.sliding_transfer)
        seen = _dedup(visited)
        bad = None
        good = final == path[-1] and seen == tuple(path)
        if not good:
            # the tilts may pass transient rests: each step must end in its path state
            bad = _first_failing_step(part, graph, path, openings)
            good = bad is None and final == path[-1]
        if good:
            wedge = _wedge_failure(part, graph, path, openings, controls)
            if wedge is None:
                return steps, openings
            k, step_seen = wedge
        elif bad is None:  # the steps alone end right, the whole plan does not
            k, step_seen = _first_deviation(path, seen), seen
        else:
            k, step_seen = bad
        failure = (f"the tilt {path[k]} -> {path[k + 1]} at opening {openings[k]:.6g} "
                   f"visited {[str(n) for n in _dedup(step_seen)]} in the model")
        while True:
            choice[k] += 1
            if choice[k] >= len(cands[k]):
                return k, failure + "; no other candidate opening of that arc works"
            phi = cands[k][choice[k]]
            if (_squeeze_accepted(accept, path, openings, k, phi)
                    and _step_ok(part, graph, path, openings, k, phi)):
                openings[k] = phi
                break
        for j in range(k + 1, len(arcs)):  # keep the later squeezes accepted
            if _squeeze_accepted(accept, path, openings, j, openings[j]):
                break
            ok = [i for i, phi in enumerate(cands[j])
                  if _squeeze_accepted(accept, path, openings, j, phi)]
            if not ok:
                return j, failure + "; the squeeze predicate rejects every squeeze after it"
            choice[j], openings[j] = ok[0], cands[j][ok[0]]
    return 0, "validation did not converge"  # pragma: no cover - bounded by the candidates


def _squeeze_accepted(accept: SqueezePredicate | None, path: Sequence[Node],
                      openings: Sequence[float], k: int, phi: float) -> bool:
    """Whether the squeeze before tilt ``k`` (from ``openings[k - 1]`` to ``phi`` along the
    baseline of ``path[k]``) is accepted; always without a predicate, for the first tilt (no
    squeeze before it) and for a squeeze of zero length."""
    if accept is None or k == 0 or abs(openings[k - 1] - phi) <= ANGLE_MATCH_TOL:
        return True
    node = path[k]
    return bool(accept(node, _baseline(openings[k - 1], node.palm), _baseline(phi, node.palm)))


def _accepted_choice(path: Sequence[Node], cands: Sequence[Sequence[float]],
                     accept: SqueezePredicate) -> list[int] | int:
    """Candidate indices, one per arc, first in candidate order (depth first, memoized on the
    previous opening) whose squeezes ``accept`` accepts; else the first arc with no candidate
    accepted after the greedy choice of the arcs before it."""
    memo: dict[tuple[int, float | None], list[int] | None] = {}

    def rest(k: int, prev: float | None) -> list[int] | None:
        if k == len(cands):
            return []
        if (k, prev) not in memo:
            memo[k, prev] = None
            for j, phi in enumerate(cands[k]):
                if prev is not None and not _squeeze_accepted(accept, path, [prev] * k, k, phi):
                    continue
                tail = rest(k + 1, phi)
                if tail is not None:
                    memo[k, prev] = [j] + tail
                    break
        return memo[k, prev]

    found = rest(0, None)
    if found is not None:
        return found
    prev = None
    for k in range(len(cands)):
        ok = [phi for phi in cands[k]
              if prev is None or _squeeze_accepted(accept, path, [prev] * k, k, phi)]
        if not ok:
            return k
        prev = ok[0]
    return 0  # pragma: no cover - a greedy choice exists whenever some choice does


def plan(part: Part, start: Any, goal: Any, *, sliding_transfer: bool = True,
         min_opening: float = 0.0, graph: TransitionGraph | None = None,
         method: str = "exact", margin: float = OPENING_MARGIN,
         accept_squeeze: SqueezePredicate | None = None) -> Plan:
    r"""A validated reorientation plan from ``start`` to ``goal`` (Sec. 3.3, Thm. 8).

    Parameters
    ----------
    part:
        The part.
    start:
        ``"I:left"``/``"I:right"`` or ``(I, palm)``: the part rests on stable edge I on that palm,
        the palm horizontal.
    goal:
        ``"J:left"``, ``"J:right"`` or ``"J:any"`` (either palm), or ``(J, palm | None)``.
    sliding_transfer, min_opening:
        Device limits as in :func:`quasistatic.palms.graph.transition_graph`
        (:math:`\phi_{min} \in [0, \pi]`).
    graph:
        A transition graph of ``part`` built with the same options, to save rebuilding it.
    method:
        Tilt outcomes of the graph searched: ``"exact"`` (default, the model's own arcs),
        ``"lemma9"`` or ``"model"`` (see :func:`quasistatic.palms.graph.transition_graph`);
        plans are validated in the model either way, so a Lemma 9 arc the model does not follow
        is never part of a returned plan.
    margin:
        Plan margin (rad, > 0): every tilt opening is at least this far from the ends of its
        arc's interval (the outcome survives an opening error below it); arcs with no interval
        ``2 * margin`` wide are not used.
    accept_squeeze:
        Optional caller-supplied predicate ``accept_squeeze(node, start, end) -> bool`` on each
        fixed-theta squeeze between two tilts (``start``/``end`` the cone configurations
        ``(phi, beta)`` on ``node``'s baseline). The planner chooses its tilt openings, and so
        its squeezes, among the candidates whose squeezes it accepts; a path whose squeezes it
        rejects at every choice is dropped like a path the model refuses (``fscells`` supplies
        one that rejects closing squeezes that may jam at a given mu).

    Returns a frozen :class:`Plan`; ``found=False`` with a reason when the goal is unreachable or
    no path survives re-execution. Bad input raises :class:`~quasistatic.errors.InputError`: an
    out-of-range or unstable start edge, an out-of-range goal edge, a malformed state, a minimum
    opening outside [0, pi].
    """
    require_part(part)
    check_graph_size(part)
    s_edge, s_palm = parse_state(start, "start")
    g_edge, g_palm = parse_state(goal, "goal", allow_any=True)
    m = len(part.edges)
    if not 0 <= s_edge < m:
        raise InputError("start", start, f"an edge index in [0, {m - 1}] and a palm")
    if not 0 <= g_edge < m:
        raise InputError("goal", goal, f"an edge index in [0, {m - 1}] and a palm or 'any'")
    if not part.edges[s_edge].stable:
        raise InputError("start", start, "a stable edge (stable edges: "
                         + ", ".join(str(i) for i in part.stable_edges) + ")")
    phi_min = check_opening(min_opening, "min_opening", allow_zero=True)
    expected_margin = "a plan margin in (0, pi/2) rad"
    margin_in = margin
    margin = real_number(margin, "margin", expected_margin)
    if not 0.0 < margin < 0.5 * math.pi:
        raise InputError("margin", margin_in, expected_margin)
    if accept_squeeze is not None and not callable(accept_squeeze):
        raise InputError("accept_squeeze", type(accept_squeeze).__name__,
                         "None or a callable (node, start, end) -> bool")
    sliding = bool(sliding_transfer)
    assert s_palm is not None
    src = Node(s_edge, s_palm)
    goal_key = (g_edge, g_palm)
    common: dict[str, Any] = dict(start=src, goal=goal_key, sliding_transfer=sliding,
                                  min_opening=phi_min)
    goal_txt = f"{g_edge}:{g_palm or 'any'}"

    if not part.edges[g_edge].stable:
        return Plan(False, (), (), f"goal edge {g_edge} is unstable: the part cannot rest on it "
                    "(stable edges: " + ", ".join(str(i) for i in part.stable_edges) + ")",
                    **common)
    targets = [Node(g_edge, p) for p in PALMS] if g_palm is None else [Node(g_edge, g_palm)]
    if src in targets:
        return Plan(True, (src,), (), None, **common)

    if graph is None:
        graph = transition_graph(part, sliding_transfer=sliding, min_opening=phi_min,
                                 method=method, annotate=False)
    elif (graph.sliding_transfer, graph.min_opening, graph.method) != (sliding, phi_min, method):
        raise InputError("graph", "options differ", "a graph built with the same "
                         "sliding_transfer, min_opening and method")

    result = _search(part, graph, src, targets, margin, accept_squeeze)
    if isinstance(result, _Found):
        return Plan(True, tuple(result.path), tuple(result.steps), None,
                    openings=tuple(result.openings), paths_tried=result.tried,
                    graph_method=graph.method, **common)
    tried, failure = result
    if tried == 0:
        narrow = _narrow_reason(graph, src, targets, goal_txt, margin)
        return Plan(False, (), (), narrow or _no_path_reason(graph, src, targets, goal_txt),
                    graph_method=graph.method, **common)
    also = "" if accept_squeeze is None else " and the squeeze predicate"
    return Plan(False, (), (), f"no plan from {src} to {goal_txt} survived re-execution in the "
                f"frictionless model{also} ({tried} graph path(s) tried; last failure: {failure})",
                paths_tried=tried, graph_method=graph.method, **common)


def _narrow_reason(graph: TransitionGraph, src: Node, targets: Sequence[Node], goal_txt: str,
                   margin: float) -> str | None:
    """Why there is no path with the plan margin although the graph has one (None if it has
    none): the narrowest interval on a shortest path of the whole graph."""
    path = _shortest_path(graph, src, targets, set(), None)
    if path is None:
        return None
    arcs = [graph.arc(path[k], path[k + 1]) for k in range(len(path) - 1)]
    narrow = [(hi - lo, lo, hi, a) for a in arcs if a is not None and not _usable(a, margin)
              for lo, hi in a.openings]
    if not narrow:  # pragma: no cover - a path of usable arcs would have been searched
        return None
    w, lo, hi, a = min(narrow, key=lambda t: t[0])
    return (f"No path between {src} and {goal_txt} with the plan margin {margin:.6g} rad: "
            f"every path needs an arc whose opening intervals are all narrower than "
            f"{2 * margin:.6g} rad; the narrowest on a shortest path is {a.source} -> {a.target} "
            f"({lo:.6g}, {hi:.6g}), {w:.3g} rad wide")


@dataclass(frozen=True)
class _Found:
    """A validated plan found by :func:`_search`."""

    path: list[Node]
    steps: list[PlanStep]
    openings: list[float]
    tried: int


def _search(part: Part, graph: TransitionGraph, src: Node, targets: Sequence[Node],
            margin: float = OPENING_MARGIN, accept: SqueezePredicate | None = None
            ) -> _Found | tuple[int, str]:
    """BFS over the arcs usable with ``margin`` + validation, dropping refused arcs; a
    :class:`_Found` or (paths tried, failure)."""
    tried = 0
    failure = ""
    bad: set[tuple[Node, Node]] = set()  # arcs the model follows at none of their candidates
    while tried < MAX_PATHS:
        path = _shortest_path(graph, src, targets, bad, margin)
        if path is None:
            break
        tried += 1
        res = _validated(part, graph, path, margin, accept)
        if isinstance(res[0], int):
            k, failure = res  # type: ignore[misc]
            bad.add((path[k], path[k + 1]))
            continue
        steps, openings = res  # type: ignore[misc]
        return _Found(path, steps, openings, tried)
    return tried, failure


def _no_path_reason(graph: TransitionGraph, src: Node, targets: Sequence[Node],
                    goal_txt: str) -> str:
    import networkx as nx

    reach = sorted(nx.descendants(graph.digraph, src) | {src})
    limits = []
    if not graph.sliding_transfer:
        limits.append("no sliding transfers")
    if graph.min_opening > 0:
        limits.append(f"min opening {graph.min_opening:.6g}")
    lim = f" with {' and '.join(limits)}" if limits else ""
    return (f"No path between {src} and {goal_txt}: pure tilts{lim} reach only "
            f"{', '.join(str(n) for n in reach)} from {src}")

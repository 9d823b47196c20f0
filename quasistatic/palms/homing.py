r"""Sensorless homing sequences for the two-palm cone manipulator (Ch. 5, Thm. 16, Sec. 8.1).

A homing sequence (Def. 5.1 of the thesis) is a fixed sequence of palm motions that brings the
part from *any* of its start states to one known final state, without sensing.

Motion set (Thm. 16, Sec. 8.1.2)
--------------------------------
For each palm :math:`P`, the critical openings of the tilt outcomes of *all* stable edges on
:math:`P` (the ends of their outcome partitions, :func:`partition`) are pooled and sorted; they
cut :math:`[\phi_{min}, \pi]` into elementary intervals in which no start state changes its tilt
outcome. One tilt per elementary interval, at its midpoint (the largest slack from both ends):

.. math::

    (\phi_k, +\beta_{max}(\phi_k)) \to (\phi_k, -\beta_{max}(\phi_k))\ \text{(cw, from the left
    palm)}, \qquad \beta_{max}(\phi) = (\pi - \phi)/2,

and the mirror image (ccw) at each right-palm opening. Between tilts the part rests on the palm
that is horizontal; the cone moves to the next tilt's opening by a fixed-theta squeeze along that
palm's baseline (:math:`d\beta/d\phi = \epsilon/2`), so tilts alternate cw / ccw. The first motion
starts at the *flat pose* :math:`(\phi, \beta) = (\pi, 0)`, both palms one horizontal floor, where
the part can rest on any stable edge on either palm.

Outcomes
--------
* A state on the palm that is horizontal when the tilt starts: the outcome partition of that
  state (the library's frictionless model), looked up at the tilt's opening.
* A state on the *other* palm (at the flat pose, or left pressed into the hinge by a blocked tilt
  when sliding transfers are forbidden) is carried by the squeeze and the tilt exactly as the
  executor :func:`quasistatic.palms.simulate.execute` says. At the flat pose with sliding
  transfers, the squeeze along the left baseline slides a part resting on edge j of the right
  palm across the hinge onto edge j of the left palm (it descends toward the hinge as the right
  palm rises); without sliding transfers it tips over the vertex at the hinge onto the left palm
  (or stays pressed into the hinge). Such outcomes depend on the cone's previous opening, which
  is then part of the search node.
* Friction (Def. 4.1, Sec. 4.2, 5.2): given :math:`\mu`, a state that is frictionally unstable
  for the tilt about to start (:func:`quasistatic.mu_crit.frictionally_unstable`) may also roll
  once about its downhill vertex before the tilt carries it. With the library's counterclockwise
  edge numbering the downhill vertex of edge j is its second vertex on the left palm (cw tilt):
  the part rolls onto edge j+1; on the right palm (ccw tilt) about the first vertex onto edge
  j-1. A rolled-to edge that is unstable keeps rolling to the stable edge of its arc of
  :math:`C_P` (:func:`quasistatic.palms.tilt.floor_stable_edge`; the palm is still nearly
  horizontal); if that is the edge it came from, the roll adds nothing. A rolled-to edge that is
  itself frictionally unstable for the same tilt may roll again (the closure is taken): more
  conservative than the thesis's single roll, and monotone in :math:`\mu`, so a sequence found
  for :math:`\mu` is valid for every :math:`\mu' \le \mu`.

Search and validation
---------------------
Breadth-first search over sets of states (the power-set graph of Sec. 5.1), from the set of all
start states at the flat pose to a set inside the goal (shortest in number of tilts). Only
reachable sets are expanded, and not those that hold every state of another set with the same
palm and pose expanded before them (the other set reaches every goal they reach, in as few
tilts: :func:`_undominated`); a search that creates :data:`MAX_SETS` sets (``max_sets``) stops
with a reason. With a non-trivial rotation group of outline and CG (Sec. 8.1.1,
:func:`rotation_symmetry`) states in one orbit are indistinguishable and the goal is an orbit.
Every sequence is executed in the model from every start state (and, with friction, from every
rolled state at the start of its tilt) before it is returned; a sequence that fails is never
returned: the failing outcome is replaced by the model's and the search is repeated.

>>> from quasistatic.part import builtin_part
>>> h = home(builtin_part("rectangle-3x2"))
>>> h.found, h.symmetry, [str(n) for n in h.final]
(True, 2, ['0:left', '2:left'])
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass, field
from typing import Any

from ..errors import InputError
from ..mu_crit import frictionally_unstable
from ..numbers import whole_number
from ..part import Part, require_part
from .graph import PALMS, Node, check_graph_size, check_mu, check_opening
from .manipulator import baseline_tilt, other_palm, tilt_sense
from .plan import VALIDATION_STEP, PlanStep, SqueezePredicate, controls_of, parse_state
from .symmetry import rotation_symmetry
from .tilt import MIN_INTERVAL_WIDTH, TiltInterval, floor_stable_edge

__all__ = [
    "FLAT_POSE",
    "MAX_ATTEMPTS",
    "MAX_SETS",
    "MAX_POWER_SET_EDGES",
    "HomingMotion",
    "HomingSequence",
    "OutcomeTables",
    "home",
    "motion_set",
    "outcome_tables",
    "partition",
    "power_set_graph",
    "rotation_symmetry",
    "state_orbits",
    "state_sets",
]

#: The pose of the first control point: opening pi, tilt 0 (both palms one horizontal floor).
#: Every stable edge rests stably on it on either palm, so the part can start in any state.
FLAT_POSE = (math.pi, 0.0)

#: How often a failed validation may correct an outcome and restart the search.
MAX_ATTEMPTS = 12

#: Default limit on the state sets one search may create (``max_sets`` of :func:`home`). The
#: reachable sets can grow exponentially with the number of stable states: on a near-regular
#: 12-gon without sliding transfers each level is 5-10 times the one before (70, 1107, 9334,
#: 42595 sets, with the cone's pose part of a set pressed into the hinge). Each created set costs
#: about 0.15-0.2 ms and 2-3 KB: 120,000 bound a search to about 20 s and 350 MB. The benchmark
#: parts create at most a few hundred; near-regular N-gons with sliding transfers home in N - 1
#: tilts and create about 6,200 (N = 12), 26,000 (N = 14) and 104,000 (N = 16, 22 s).
MAX_SETS = 120_000

#: Most stable edges of a part whose full power-set graph (:func:`power_set_graph`) is built: it
#: has 2^(N+1) - 1 nodes (8,191 for 12), each tried with every motion; :func:`home` searches
#: only the reachable sets and has no such limit.
MAX_POWER_SET_EDGES = 12

#: Length (rad) of the short squeeze that first settles a state off the horizontal palm (one
#: validation increment): if it then rests on a stable edge of that palm it stays for the rest
#: of the squeeze, and the whole baseline need not be followed.
SWEEP_PROBE = VALIDATION_STEP


# ------------------------------------------------------------------------------ partition
def partition(part: Part, edge: int, palm: str, *, sliding_transfer: bool = True,
              min_opening: float = 0.0) -> tuple[TiltInterval, ...]:
    """The outcome partition of the tilt from ``(edge, palm)`` that homing is built on.

    The frictionless model's exact partition (:func:`quasistatic.palms.tilt.tilt_intervals` with
    ``method="exact"``: critical openings from the geometry, the model's outcome per interval),
    never Lemma 9's closed form.
    """
    return _partitions(part, [Node(edge, palm)], sliding_transfer, min_opening)[Node(edge, palm)]


def _partitions(part: Part, states: Sequence[Node], sliding_transfer: bool,
                min_opening: float) -> dict[Node, tuple[TiltInterval, ...]]:
    """:func:`partition` of several states in one batch (the exact route computes them
    together)."""
    from .partition import tilt_partitions

    got = tilt_partitions(part, [(s.edge, s.palm) for s in states],
                          sliding_transfer=sliding_transfer, min_opening=min_opening)
    return {s: got[(s.edge, s.palm)] for s in states}


# ------------------------------------------------------------------------------ symmetry
def state_orbits(part: Part) -> dict[Node, frozenset[Node]]:
    """Each stable state's orbit under the rotation group (states of one palm)."""
    order, shift = rotation_symmetry(part)
    m = len(part.edges)
    out = {}
    for e in part.stable_edges:
        for p in PALMS:
            out[Node(e, p)] = frozenset(Node((e + k * shift) % m, p) for k in range(order))
    return out


# ------------------------------------------------------------------------------ motions
@dataclass(frozen=True)
class HomingMotion:
    """A pure tilt from ``palm`` horizontal at ``opening`` (rad): "cw" from left, "ccw" from right.

    ``interval`` is the elementary interval of the motion set it represents; ``slack`` the
    distance (rad) from the opening to the nearest end of that interval or closed-form special
    opening inside it (a four-point contact, where the model's tilt is degenerate).
    """

    tilt: str
    opening: float
    palm: str
    interval: tuple[float, float] = (0.0, math.pi)
    slack: float = 0.0

    def to_dict(self) -> dict[str, Any]:
        return {"tilt": self.tilt, "opening": self.opening}


def _cluster_end(cluster: list[float], min_opening: float) -> float:
    """The representative of a cluster of nearly equal interval ends (the device limits win)."""
    if cluster[-1] == math.pi:
        return math.pi
    if cluster[0] == min_opening:
        return min_opening
    return 0.5 * (cluster[0] + cluster[-1])


def _pooled_motions(part: Part, parts_by_palm: dict[str, list[tuple[TiltInterval, ...]]],
                    min_opening: float) -> tuple[HomingMotion, ...]:
    from .partition import closed_form_openings

    out = []
    for palm in PALMS:
        special = [float(x) for x in closed_form_openings(part, palm)]
        ends = {min_opening, math.pi}
        for ivs in parts_by_palm[palm]:
            ends.update(iv.lo for iv in ivs)
            ends.update(iv.hi for iv in ivs)
        # one critical opening found from several edges differs by round-off; ends closer
        # than MIN_INTERVAL_WIDTH bound slivers no device can hold: one end for each cluster
        pts: list[float] = []
        cluster: list[float] = []
        for x in sorted(x for x in ends if min_opening <= x <= math.pi):
            if cluster and x - cluster[-1] > MIN_INTERVAL_WIDTH:
                pts.append(_cluster_end(cluster, min_opening))
                cluster = []
            cluster.append(x)
        pts.append(_cluster_end(cluster, min_opening))
        for a, b in zip(pts[:-1], pts[1:], strict=True):
            # the outcome is constant inside; keep away from the four-point contacts too (the
            # triangle's interval (0, 2 pi/3) has one at its midpoint pi/3)
            cuts = [a, *sorted(x for x in special if a + MIN_INTERVAL_WIDTH < x
                               < b - MIN_INTERVAL_WIDTH), b]
            lo, hi = max(zip(cuts[:-1], cuts[1:], strict=True), key=lambda g: g[1] - g[0])
            out.append(HomingMotion(tilt_sense(palm), 0.5 * (lo + hi), palm, (a, b),
                                    0.5 * (hi - lo)))
    # largest slack first: on ties the search keeps the first
    return tuple(sorted(out, key=lambda mo: (-mo.slack, mo.palm, mo.opening)))


def motion_set(part: Part, *, sliding_transfer: bool = True,
               min_opening: float = 0.0) -> tuple[HomingMotion, ...]:
    """The finite motion set of Thm. 16 (one tilt per elementary interval of each palm)."""
    return outcome_tables(part, sliding_transfer=sliding_transfer,
                          min_opening=min_opening).motions


# ------------------------------------------------------------------------------ outcome tables
@dataclass(frozen=True)
class OutcomeTables:
    """Frictionless tilt outcomes of every stable state for every motion of the motion set.

    ``outcome[(state, k)]`` is the state after motion ``k`` for a state resting on the palm the
    motion tilts from (the palm is horizontal when the tilt starts); ``partitions[state]`` the
    outcome partition it was read from.
    """

    part: Part
    states: tuple[Node, ...]
    motions: tuple[HomingMotion, ...]
    outcome: dict[tuple[Node, int], Node] = field(repr=False)
    partitions: dict[Node, tuple[TiltInterval, ...]] = field(repr=False)
    sliding_transfer: bool = True
    min_opening: float = 0.0


def outcome_tables(part: Part, *, sliding_transfer: bool = True,
                   min_opening: float = 0.0) -> OutcomeTables:
    """Motion set and frictionless outcome table of ``part`` (Thm. 16)."""
    require_part(part)
    phi_min = check_opening(min_opening, "min_opening", allow_zero=True)
    states = tuple(Node(e, p) for p in PALMS for e in part.stable_edges)
    parts: dict[Node, tuple[TiltInterval, ...]] = {}
    if phi_min < math.pi:
        parts = _partitions(part, states, bool(sliding_transfer), phi_min)
    motions = (_pooled_motions(part, {p: [parts[s] for s in states if s.palm == p] for p in PALMS},
                               phi_min) if parts else ())
    outcome: dict[tuple[Node, int], Node] = {}
    for k, mo in enumerate(motions):
        for s in states:
            if s.palm != mo.palm:
                continue
            for iv in parts[s]:
                if iv.lo < mo.opening < iv.hi:
                    outcome[(s, k)] = Node(iv.to_edge, iv.to_palm)
                    break
    return OutcomeTables(part, states, motions, outcome, parts, bool(sliding_transfer), phi_min)


def _rolls(part: Part, state: Node, mu: float | None) -> frozenset[Node]:
    """The state and every state it may roll to by friction as its palm starts to tilt."""
    if mu is None:
        return frozenset((state,))
    m = len(part.edges)
    step = 1 if state.palm == "left" else -1  # downhill vertex: second (left), first (right)
    out = {state}
    todo = [state]
    while todo:
        s = todo.pop()
        if not frictionally_unstable(part, s.edge, s.palm, mu):
            continue
        to = floor_stable_edge(part, (s.edge + step) % m)
        n = Node(to, s.palm)
        if n not in out:
            out.add(n)
            todo.append(n)
    return frozenset(out)


# ------------------------------------------------------------------------------ result
@dataclass(frozen=True)
class HomingSequence:
    """A validated homing sequence (or why there is none).

    ``motions[k]`` is the k-th tilt, ``state_sets[k]`` the set of states after it, ``final`` the
    set the sequence ends in (one state, or a symmetry orbit), ``steps`` the palm motions from
    the flat pose :data:`FLAT_POSE`, ``expanded`` the number of state sets the search expanded,
    ``created`` the number it created (what ``max_sets`` limits; not in the JSON), ``symmetry``
    the order of the part's rotation group. ``to_dict()`` is the ``quasistatic home --json``
    document.
    """

    found: bool
    starts: tuple[Node, ...]
    final: tuple[Node, ...]
    motions: tuple[HomingMotion, ...]
    steps: tuple[PlanStep, ...]
    state_sets: tuple[tuple[Node, ...], ...]
    symmetry: int
    expanded: int
    reason: str | None
    goal: tuple[int, str | None] | None = None
    mu: float | None = None
    sliding_transfer: bool = True
    min_opening: float = 0.0
    motion_set_size: int = 0
    attempts: int = field(default=1, compare=False)
    created: int = field(default=0, compare=False)

    @property
    def controls(self) -> tuple[tuple[float, float], ...]:
        """The control points ``(phi, beta)`` in order (the first is :data:`FLAT_POSE`)."""
        return controls_of(self.steps)

    def to_dict(self) -> dict[str, Any]:
        return {
            "found": self.found,
            "starts": [n.to_dict() for n in self.starts],
            "final": [n.to_dict() for n in self.final],
            "motions": [mo.to_dict() for mo in self.motions],
            "steps": [s.to_dict() for s in self.steps],
            "state_sets": [[n.to_dict() for n in ss] for ss in self.state_sets],
            "symmetry": self.symmetry,
            "expanded": self.expanded,
            "reason": self.reason,
        }


# ------------------------------------------------------------------------------ mechanics
def _baseline(phi: float, palm: str) -> tuple[float, float]:
    return (phi, baseline_tilt(palm, phi))


def _motion_controls(pose: tuple[float, float], mo: HomingMotion) -> list[tuple[float, float]]:
    """Control points after ``pose``: the squeeze to the tilt's start (if any), the tilt's end."""
    start = _baseline(mo.opening, mo.palm)
    out = []
    if abs(start[0] - pose[0]) > 1e-12 or abs(start[1] - pose[1]) > 1e-12:
        out.append(start)
    out.append(_baseline(mo.opening, other_palm(mo.palm)))
    return out


def _steps(motions: Sequence[HomingMotion]) -> list[PlanStep]:
    steps: list[PlanStep] = []
    here = FLAT_POSE
    for mo in motions:
        start = _baseline(mo.opening, mo.palm)
        if abs(start[0] - here[0]) > 1e-12 or abs(start[1] - here[1]) > 1e-12:
            steps.append(PlanStep("squeeze", here, start))
        end = _baseline(mo.opening, other_palm(mo.palm))
        steps.append(PlanStep("tilt", start, end))
        here = end
    return steps


def _execute(part: Part, state: Node, controls: Sequence[tuple[float, float]],
             sliding_transfer: bool) -> Node | None:
    from .simulate import execute

    res = execute(part, state.edge, state.palm, controls=list(controls),
                  sliding_transfer=sliding_transfer, step=VALIDATION_STEP)
    return None if res.final is None else Node(int(res.final[0]), str(res.final[1]))


class _Search:
    """The power-set search with its outcome caches (one part, one device, one mu)."""

    def __init__(self, tables: OutcomeTables, mu: float | None,
                 accept: SqueezePredicate | None = None) -> None:
        self.t = tables
        self.part = tables.part
        self.mu = mu
        self.accept = accept
        # squeeze verdicts per (pose, motion): bit masks of states accepted and rejected
        self.verdicts: dict[tuple[tuple[float, float], int], tuple[int, int]] = {}
        self.rolled: dict[Node, frozenset[Node]] = {}
        self.stable = frozenset(tables.states)
        self.openings = {p: sorted({mo.opening for mo in tables.motions if mo.palm == p})
                         for p in PALMS}
        self.index = {(mo.palm, mo.opening): k for k, mo in enumerate(tables.motions)}
        self.sweeps: dict[tuple[Node, tuple[float, float], str], dict[float, Node | None]] = {}
        self.held: dict[tuple[Node, int], Node | None] = {}
        self.override: dict[tuple[Node, tuple[float, float] | None, int], frozenset[Node]] = {}
        # the search's hot path works on bit masks: bit i is node i of every (edge, palm)
        m = len(self.part.edges)
        self.nodes = [Node(i % m, PALMS[i // m]) for i in range(2 * m)]
        self.bit = {n: 1 << i for i, n in enumerate(self.nodes)}
        self.markov_mask = {p: sum(self.bit[st] for st in tables.states if st.palm == p)
                            for p in PALMS}
        self.after = [self.pose_after(k) for k in range(len(tables.motions))]
        self.rows: dict[int, list[int | None]] = {}
        # the images of the other states, by (pose, motion): they depend on the pose too
        self.pose_rows: dict[tuple[tuple[float, float], int], list[int | None]] = {}

    def pose_after(self, k: int) -> tuple[float, float]:
        mo = self.t.motions[k]
        return _baseline(mo.opening, other_palm(mo.palm))

    def markov(self, state: Node, palm: str | None) -> bool:
        """Whether ``state`` rests flat on a stable edge on the horizontal ``palm``: its next
        tilt's outcome is then the table's, whatever the cone did before. Otherwise (on the
        other palm, pressed into the hinge, or on an edge that is unstable on a floor and
        propped by the other palm) the model carries it from the actual pose."""
        return state.palm == palm and state in self.stable

    def sweep(self, state: Node, pose: tuple[float, float], palm: str) -> dict[float, Node | None]:
        """Where ``state``, resting at ``pose``, is when the squeeze along ``palm``'s baseline
        reaches each opening of ``palm``'s motions: one model execution up, one down."""
        key = (state, pose, palm)
        if key in self.sweeps:
            return self.sweeps[key]
        out: dict[float, Node | None] = {}
        ops = self.openings[palm]
        for sign, way in ((1.0, [x for x in ops if x > pose[0]]),
                          (-1.0, [x for x in reversed(ops) if x < pose[0]])):
            if not way:
                continue
            # a part that comes to rest on a stable edge of the horizontal palm stays there for
            # the rest of the squeeze (the baseline lies in that edge's region): a short first
            # squeeze settles most states without following the whole baseline
            first = min(abs(way[0] - pose[0]), SWEEP_PROBE)
            probe = pose[0] + sign * first
            r = _nodes_at(self.part, state, pose, [_baseline(probe, palm)],
                          self.t.sliding_transfer)[0]
            if r is not None and self.markov(r, palm):
                out.update(dict.fromkeys(way, r))
            else:
                out.update(zip(way, _nodes_at(self.part, state, pose,
                                              [_baseline(x, palm) for x in way],
                                              self.t.sliding_transfer), strict=True))
        if any(x == pose[0] for x in ops):
            out[pose[0]] = state
        self.sweeps[key] = out
        return out

    def tilt_start_states(self, state: Node, pose: tuple[float, float], k: int
                          ) -> tuple[frozenset[Node], bool]:
        """The states at the start of tilt k for ``state`` resting at ``pose`` and whether they
        are Markov (then friction rolls are included; else it is the one state the model says,
        for the tilt to carry)."""
        mo = self.t.motions[k]
        if self.markov(state, mo.palm):  # on the palm that is horizontal: the squeeze keeps it
            return self.rolls(state), True
        r = self.sweep(state, pose, mo.palm).get(mo.opening)
        if r is not None and self.markov(r, mo.palm):
            return self.rolls(r), True
        return frozenset(() if r is None else (r,)), False

    def rolls(self, state: Node) -> frozenset[Node]:
        """:func:`_rolls` of ``state`` at the search's mu (cached: it depends on nothing else)."""
        if state not in self.rolled:
            self.rolled[state] = _rolls(self.part, state, self.mu)
        return self.rolled[state]

    def squeezed(self, state: Node, pose: tuple[float, float], k: int) -> Node | None:
        """The state pressed against the rising palm by the squeeze before tilt ``k``: ``state``
        itself if it rests on a stable edge of the horizontal palm, else the state the model
        leaves it in at the tilt's start if that is one (it came onto the horizontal palm during
        the squeeze: it slid across the hinge or tipped off the other palm), else None (held in
        the hinge on the other palm: no squeeze between the palms)."""
        palm = self.t.motions[k].palm
        if self.markov(state, palm):
            return state
        r = self.sweep(state, pose, palm).get(self.t.motions[k].opening)
        return r if r is not None and self.markov(r, palm) else None

    def squeeze_accepted(self, mask: int, pose: tuple[float, float], k: int) -> bool:
        """Whether the squeeze predicate accepts the squeeze from ``pose`` to the start of tilt
        ``k`` for every state of ``mask`` it squeezes (always without a predicate). Each state's
        verdict is asked once per (pose, motion) and kept as bits of two masks."""
        if self.accept is None:
            return True
        mo = self.t.motions[k]
        start = _baseline(mo.opening, mo.palm)
        if abs(start[0] - pose[0]) <= 1e-12 and abs(start[1] - pose[1]) <= 1e-12:
            return True  # no squeeze
        key = (pose, k)
        ok, bad = self.verdicts.get(key, (0, 0))
        if mask & bad:
            return False
        todo = mask & ~ok
        accepted = True
        while todo:
            low = todo & -todo
            todo ^= low
            r = self.squeezed(self.nodes[low.bit_length() - 1], pose, k)
            if r is None or self.accept(r, pose, start):
                ok |= low
            else:
                bad |= low
                accepted = False
                break
        self.verdicts[key] = (ok, bad)
        return accepted

    def tilt_image(self, r: Node, k: int) -> frozenset[Node]:
        """Outcome of tilt ``k`` for ``r`` resting on the palm it tilts from (Markov: the part
        lies flat on a horizontal palm, so the previous opening does not matter)."""
        key = (r, None, k)
        if key in self.override:
            return self.override[key]
        return frozenset((self.t.outcome[(r, k)],))

    def held_image(self, r: Node, k: int) -> frozenset[Node]:
        """Outcome of tilt ``k`` for a non-Markov ``r`` at the tilt's start (its configuration
        there is fixed by ``r`` and the cone, so one model execution per (r, k))."""
        if (r, k) not in self.held:
            mo = self.t.motions[k]
            self.held[(r, k)] = _execute(self.part, r, [_baseline(mo.opening, mo.palm),
                                                        self.pose_after(k)],
                                         self.t.sliding_transfer)
        f = self.held[(r, k)]
        return frozenset(() if f is None else (f,))

    def image(self, state: Node, pose: tuple[float, float], k: int) -> frozenset[Node]:
        """Every state ``state`` (resting at ``pose``) can be in after motion ``k``."""
        key = (state, pose, k)
        if key in self.override:
            return self.override[key]
        starts, markov = self.tilt_start_states(state, pose, k)
        out: frozenset[Node] = frozenset()
        for r in starts:
            out |= self.tilt_image(r, k) if markov else self.held_image(r, k)
        return out

    def mask(self, states: Iterable[Node]) -> int:
        out = 0
        for st in states:
            out |= self.bit[st]
        return out

    def states_of(self, mask: int) -> frozenset[Node]:
        out = []
        while mask:
            low = mask & -mask
            out.append(self.nodes[low.bit_length() - 1])
            mask ^= low
        return frozenset(out)

    def mask_image(self, mask: int, pose: tuple[float, float], k: int) -> int:
        """The union of :meth:`image` over the states of ``mask``, each state's image as a mask
        cached per motion for the Markov ones (their outcome does not depend on the pose) and per
        (pose, motion) for the others."""
        row = self.rows.get(k)
        if row is None:
            row = self.rows[k] = [None] * len(self.nodes)
        markov = self.markov_mask[self.t.motions[k].palm]
        prow: list[int | None] | None = None
        out = 0
        while mask:
            low = mask & -mask
            mask ^= low
            i = low.bit_length() - 1
            if low & markov:
                r = row
            else:
                if prow is None:
                    prow = self.pose_rows.get((pose, k))
                    if prow is None:
                        prow = self.pose_rows[(pose, k)] = [None] * len(self.nodes)
                r = prow
            b = r[i]
            if b is None:
                b = r[i] = self.mask(self.image(self.nodes[i], pose, k))
            out |= b
        return out

    def markov_image(self, mask: int, k: int) -> int:
        """The part of :meth:`mask_image` that the states of ``mask`` resting on the tilting
        palm give (table outcomes, whatever the pose): a subset of the whole image, computed
        without executing anything."""
        return self.mask_image(mask & self.markov_mask[self.t.motions[k].palm], FLAT_POSE, k)

    def correct(self, state: Node, pose: tuple[float, float], k: int, got: Node | None) -> None:
        """Add the model's outcome ``got`` of motion ``k`` for ``state`` (a failed validation)."""
        if got is None:
            return
        self.rows.clear()
        self.pose_rows.clear()
        if self.markov(state, self.t.motions[k].palm):
            self.override[(state, None, k)] = self.tilt_image(state, k) | {got}
        else:
            self.override[(state, pose, k)] = self.image(state, pose, k) | {got}


def _nodes_at(part: Part, state: Node, pose: tuple[float, float],
              points: Sequence[tuple[float, float]], sliding_transfer: bool
              ) -> list[Node | None]:
    """The resting node at each of ``points`` when the executor runs the polyline
    ``pose, *points`` from ``state``: read from its trajectory, which has one entry at every
    control point (the end of each segment's last increment); the last is its final node."""
    from .energy import TRACK_TOL, _Cone, _Geometry, _resting
    from .simulate import execute

    res = execute(part, state.edge, state.palm, controls=[pose, *points],
                  sliding_transfer=sliding_transfer, step=VALIDATION_STEP)
    geo = _Geometry(part)
    out: list[Node | None] = []
    idx = 0
    prev = pose
    palm = state.palm
    for i, (pb, bb) in enumerate(points):
        idx += max(1, math.ceil(max(abs(pb - prev[0]), abs(bb - prev[1])) / VALIDATION_STEP))
        prev = (pb, bb)
        if i == len(points) - 1:
            node = res.final
        else:
            phi, beta, theta = res.trajectory[idx]
            node = _resting(geo, _Cone(phi, beta), theta, palm, TRACK_TOL)
        out.append(None if node is None else Node(int(node[0]), str(node[1])))
        if node is not None:
            palm = str(node[1])
    return out


def _bfs(search: _Search, starts: frozenset[Node], goal_sets: Sequence[frozenset[Node]],
         max_sets: int = MAX_SETS
         ) -> tuple[list[int] | None, list[frozenset[Node]], int, int, int]:
    """Shortest motion sequence (indices) from ``starts`` at the flat pose into a goal set.

    Level by level; among the shortest sequences the one whose smallest slack (distance of a
    tilt's opening from the ends of its elementary interval) is largest (Sec. 8.1.2).
    Returns (motion indices or None, the state set after each motion, sets expanded, depth, sets
    created): ``depth`` is 0 when the search ended by itself, else the number of tilts at which
    it stopped because it had created ``max_sets`` state sets (no sequence of fewer tilts
    reaches a goal; a longer one may).
    """
    motions = search.t.motions
    by_palm = {p: [k for k, mo in enumerate(motions) if mo.palm == p] for p in PALMS}
    goals_m = [search.mask(g) for g in goal_sets]
    markov = search.markov_mask
    # node: (state mask, horizontal palm or None at the flat pose, pose if it matters else None);
    # with a squeeze predicate the pose always matters (it is where the next squeeze starts)
    keep_pose = search.accept is not None
    root = (search.mask(starts), None, FLAT_POSE)
    info: dict[Any, tuple[float, Any, int]] = {root: (math.inf, None, -1)}
    level = [root]
    expanded = 0
    depth = 0
    earlier: dict[tuple[Any, Any], set[int]] = {(None, FLAT_POSE): {root[0]}}

    # the goal sets holding each state: a set lies in a goal set only if one holding its
    # lowest state does
    goals_of = [[g for g in goals_m if g >> i & 1] for i in range(len(search.nodes))]

    def fits(img: int, palm: str) -> bool:
        """Whether ``img`` holds only states resting on the horizontal ``palm``, inside one goal
        set (a goal is such a set, and not empty)."""
        if img & ~markov[palm]:
            return False
        if not img:
            return bool(goals_m)
        return any(img & ~g == 0 for g in goals_of[(img & -img).bit_length() - 1])

    while level:
        depth += 1
        # the motions each node of the level admits, in order
        moves = []
        for node in level:
            mask, palm, pose = node
            expanded += 1
            here = FLAT_POSE if pose is None else pose  # pose None: every state is Markov
            for k in (range(len(motions)) if palm is None else by_palm[palm]):
                if search.squeeze_accepted(mask, here, k):
                    moves.append((node, here, k))
        # a child is a goal only if the image of its states on the tilting palm already fits
        # one: those are known from the tables, so the states carried from elsewhere (model
        # executions) are followed first only where a goal can come out
        hopeful = [mv for mv in moves
                   if fits(search.markov_image(mv[0][0], mv[2]), other_palm(motions[mv[2]].palm))]
        nxt: dict[Any, tuple[float, Any, int]] = {}
        for batch in ((hopeful, moves) if hopeful else (moves,)):
            nxt = {}
            for node, here, k in batch:
                mask = node[0]
                mo = motions[k]
                img = search.mask_image(mask, here, k)
                new_palm = other_palm(mo.palm)
                held = img & ~markov[new_palm]
                child = (img, new_palm, search.after[k] if held or keep_pose else None)
                if child in info:
                    continue
                cand = min(info[node][0], mo.slack)
                if child not in nxt:
                    if len(info) + len(nxt) >= max_sets:
                        return None, [], expanded, depth, len(info) + len(nxt)
                    nxt[child] = (cand, node, k)
                elif cand > nxt[child][0]:
                    nxt[child] = (cand, node, k)
            goals = [c for c in nxt if c[0] and fits(c[0], c[1])]
            if goals:
                info.update(nxt)
                cur = max(goals, key=lambda c: nxt[c][0])  # first of the best on ties
                seq: list[int] = []
                sets: list[frozenset[Node]] = []
                while info[cur][1] is not None:
                    _, prev, kk = info[cur]
                    seq.append(kk)
                    sets.append(search.states_of(cur[0]))
                    cur = prev
                return seq[::-1], sets[::-1], expanded, 0, len(info)
        info.update(nxt)
        level = _undominated(list(nxt), info, earlier)
    return None, [], expanded, 0, len(info)


def _undominated(level: list[Any], info: dict[Any, tuple[float, Any, int]],
                 earlier: dict[tuple[Any, Any], set[int]]) -> list[Any]:
    """The nodes of a new search level worth expanding, in their order: without those that
    another node *dominates*, and with their state masks added to ``earlier`` (kept nodes of
    every level, by horizontal palm and pose).

    A node ``A`` dominates ``B`` when both have the same palm and pose and ``A``'s states are a
    subset of ``B``'s. Every image is a union over the states (:meth:`_Search.mask_image`), and
    a squeeze accepted for ``B``'s states is accepted for ``A``'s, so each motion sequence
    takes ``A`` to a subset of where it takes ``B``: a goal that ``B``'s sequence reaches,
    ``A``'s reaches with the same motions (a subset of a goal set lies in it; a state whose
    image is empty would make ``B``'s sequence fail validation anyway). ``B`` is dropped when
    ``A`` is of an earlier level (then ``A`` reaches every goal of ``B`` in fewer tilts), or of
    the same level with at least ``B``'s slack (ties: ``A`` comes first), so neither the length
    of the shortest sequence nor the slack it is chosen by changes. An empty set (every state's
    image empty) is dropped, never kept: it dominates nothing, since it is never a goal."""
    groups: dict[tuple[Any, Any], list[int]] = {}
    for pos, node in enumerate(level):
        groups.setdefault((node[1], node[2]), []).append(pos)
    keep: list[int] = []
    for key, members in groups.items():
        old = earlier.setdefault(key, set())
        members.sort(key=lambda p: level[p][0].bit_count())  # a subset has fewer states
        kept: dict[int, tuple[float, int]] = {}  # mask -> (slack, position) of the level's kept
        for p in members:
            mask = level[p][0]
            if not mask:
                continue  # every state vanished (the model ends nowhere): no goal comes of it
            s = info[level[p]][0]
            if next(_subsets_in(mask, old), None) is not None:
                continue
            if any(a != mask and (kept[a][0] > s or (kept[a][0] == s and kept[a][1] < p))
                   for a in _subsets_in(mask, kept)):
                continue
            kept[mask] = (s, p)
        old.update(kept)
        keep += [p for _, p in kept.values()]
    return [level[p] for p in sorted(keep)]


def _subsets_in(mask: int, masks: set[int] | dict[int, Any]) -> Iterator[int]:
    """The masks of ``masks`` that are subsets of ``mask`` (none is empty; in some order): by
    enumerating the subsets of ``mask`` when there are fewer of them than masks, else by
    scanning the masks."""
    if 1 << mask.bit_count() <= len(masks):
        sub = mask
        while sub:
            if sub in masks:
                yield sub
            sub = (sub - 1) & mask
    else:
        yield from (a for a in masks if a & ~mask == 0)


def _node_pose(search: _Search, seq: Sequence[int], j: int) -> tuple[float, float]:
    return FLAT_POSE if j == 0 else search.pose_after(seq[j - 1])


def _validate(search: _Search, starts: Iterable[Node], seq: list[int],
              sets: list[frozenset[Node]]) -> tuple[Node, int, Node | None] | None:
    """Execute the sequence from every start (and every friction-rolled state from the pose
    before its tilt) in one run each. None if after every motion the part is in that motion's
    predicted set; else (state before, motion index, model's state after) of the first motion
    whose predicted outcome the model did not follow."""
    t = search.t
    motions = [t.motions[k] for k in seq]
    controls: list[tuple[float, float]] = [FLAT_POSE]
    first: list[int] = []  # index in controls of each motion's pose before its squeeze
    ends: list[int] = []  # index in controls of each motion's tilt end
    for mo in motions:
        first.append(len(controls) - 1)
        controls += _motion_controls(controls[-1], mo)
        ends.append(len(controls) - 1)
    checks: list[tuple[Node, int]] = [(s, 0) for s in starts]
    if search.mu is not None:  # rolled states: from the pose before their tilt to the end
        prev: frozenset[Node] = frozenset(starts)
        for j, k in enumerate(seq):
            pose = _node_pose(search, seq, j)
            for s in prev:
                got, markov = search.tilt_start_states(s, pose, k)
                if markov:
                    checks += [(r, j) for r in got if r != s]
            prev = sets[j]
    for s, j in dict.fromkeys(checks):
        nodes = _nodes_at(search.part, s, controls[first[j]], controls[first[j] + 1:],
                          t.sliding_transfer)
        before = s
        for jj in range(j, len(seq)):
            after = nodes[ends[jj] - first[j] - 1]
            if after not in sets[jj]:
                return before, jj, after
            assert after is not None
            before = after
    return None


def home(part: Part, goal: Any = None, *, mu: Any = None, sliding_transfer: bool = True,
         min_opening: Any = 0.0, starts: Any = None,
         tables: OutcomeTables | None = None,
         accept_squeeze: SqueezePredicate | None = None,
         max_sets: Any = MAX_SETS) -> HomingSequence:
    r"""A validated homing sequence for ``part`` (Def. 5.1, Thm. 16; Sec. 8.1.1 symmetry).

    Parameters
    ----------
    part:
        The part.
    goal:
        ``None`` (any single state, or orbit), ``"J:left"``, ``"J:right"``, ``"J:any"`` or
        ``(J, palm | None)``: the final state (its orbit for a symmetric part).
    mu:
        Friction coefficient bound :math:`\mu \ge 0` for the friction-augmented outcomes
        (Def. 4.1, Sec. 5.2), or None (frictionless). The sequence is valid for every
        :math:`\mu' \le \mu`.
    sliding_transfer, min_opening:
        Device limits as in :func:`quasistatic.palms.plan.plan` (:math:`\phi_{min} \in [0,\pi]`).
    starts:
        The possible start states (``"I:palm"`` or ``(I, palm)``); default: every stable state.
    tables:
        Precomputed :func:`outcome_tables` of ``part`` with the same device limits.
    accept_squeeze:
        Optional caller-supplied predicate ``accept_squeeze(node, start, end) -> bool``, as in
        :func:`quasistatic.palms.plan.plan`, on each squeeze before a tilt: ``node`` is a state
        the squeeze presses against the rising palm (every state the part may be in that rests
        on a stable edge of the horizontal palm when the tilt starts; one that came onto that
        palm during the squeeze, across the hinge or tipping off the other palm, is passed with
        the squeeze's whole extent),
        ``start``/``end`` the cone configurations ``(phi, beta)`` of the squeeze. The search uses
        only motions whose squeezes it accepts for every such state (``fscells`` supplies one
        that rejects closing squeezes that may jam at a given mu).
    max_sets:
        Most state sets the search may create (an integer >= 1; default :data:`MAX_SETS`).
        Reaching it ends the search with ``found=False`` and a reason that says how many tilts
        were searched through: the reachable sets can grow exponentially (near-regular parts
        without sliding transfers), and a longer sequence may exist.

    Returns a frozen :class:`HomingSequence`; ``found=False`` with a reason when no set reachable
    from the starts lies inside the goal. Bad input raises :class:`~quasistatic.errors.InputError`.
    """
    require_part(part)
    check_graph_size(part)  # the same MAX_GRAPH_EDGES as graphs and plans
    mu_v = check_mu(mu)
    phi_min = check_opening(min_opening, "min_opening", allow_zero=True)
    n_sets = whole_number(max_sets, "max_sets", 1)
    if accept_squeeze is not None and not callable(accept_squeeze):
        raise InputError("accept_squeeze", type(accept_squeeze).__name__,
                         "None or a callable (node, start, end) -> bool")
    sliding = bool(sliding_transfer)
    m = len(part.edges)
    all_states = tuple(Node(e, p) for p in PALMS for e in part.stable_edges)
    if starts is None:
        start_set = frozenset(all_states)
    else:
        if isinstance(starts, (str, Node)) or not isinstance(starts, Iterable):
            raise InputError("starts", starts, "a list of states I:left / I:right")
        sl = []
        for spec in starts:
            e, p = parse_state(spec, "starts")
            if not 0 <= e < m or not part.edges[e].stable:
                raise InputError("starts", spec, "a stable edge (stable edges: "
                                 + ", ".join(str(i) for i in part.stable_edges) + ") and a palm")
            sl.append(Node(e, str(p)))
        if not sl:
            raise InputError("starts", starts, "at least one start state")
        start_set = frozenset(sl)
    goal_key: tuple[int, str | None] | None = None
    if goal is not None:
        ge, gp = parse_state(goal, "goal", allow_any=True)
        if not 0 <= ge < m:
            raise InputError("goal", goal, f"an edge index in [0, {m - 1}] and a palm or 'any'")
        goal_key = (ge, gp)
    order, _ = rotation_symmetry(part)
    orbits = state_orbits(part)
    common: dict[str, Any] = dict(goal=goal_key, mu=mu_v, sliding_transfer=sliding,
                                  min_opening=phi_min)
    starts_t = tuple(sorted(start_set, key=_order))

    def not_found(reason: str, expanded: int = 0, size: int = 0, created: int = 0
                  ) -> HomingSequence:
        return HomingSequence(False, starts_t, (), (), (), (), order, expanded, reason,
                              motion_set_size=size, created=created, **common)

    if goal_key is not None and not part.edges[goal_key[0]].stable:
        return not_found(f"goal edge {goal_key[0]} is unstable: the part cannot rest on it "
                         "(stable edges: " + ", ".join(str(i) for i in part.stable_edges) + ")")
    if goal_key is None:
        goal_sets = sorted(set(orbits.values()), key=lambda o: sorted(map(_order, o)))
    else:
        palms = PALMS if goal_key[1] is None else (goal_key[1],)
        goal_sets = [orbits[Node(goal_key[0], p)] for p in palms]
    if tables is None:
        tables = outcome_tables(part, sliding_transfer=sliding, min_opening=phi_min)
    elif (tables.part is not part or tables.sliding_transfer != sliding
          or tables.min_opening != phi_min):
        raise InputError("tables", "options differ", "outcome tables of the same part built "
                         "with the same sliding_transfer and min_opening")
    size = len(tables.motions)
    if not tables.motions:
        return not_found(f"no tilt is possible: the minimum opening {phi_min:.6g} leaves no "
                         "opening below pi")
    search = _Search(tables, mu_v, accept_squeeze)
    expanded_total = created_total = 0
    for attempt in range(1, MAX_ATTEMPTS + 1):
        seq, sets, expanded, depth, created = _bfs(search, start_set, goal_sets, n_sets)
        expanded_total += expanded
        created_total += created
        if seq is None:
            return not_found(_no_sequence_reason(part, start_set, goal_key, order, expanded,
                                                 mu_v, sliding, phi_min,
                                                 accept_squeeze is not None, depth,
                                                 n_sets),
                             expanded_total, size, created_total)
        bad = _validate(search, start_set, seq, sets)
        if bad is None:
            motions = tuple(tables.motions[k] for k in seq)
            final = tuple(sorted(sets[-1], key=_order))
            reason = _symmetry_note(part, order, final)
            return HomingSequence(True, starts_t, final, motions, tuple(_steps(motions)),
                                  tuple(tuple(sorted(s, key=_order)) for s in sets), order,
                                  expanded_total, reason, motion_set_size=size,
                                  attempts=attempt, created=created_total, **common)
        state, j, got = bad
        search.correct(state, _node_pose(search, seq, j), seq[j], got)
    return not_found(f"no homing sequence survived re-execution in the frictionless model after "
                     f"{MAX_ATTEMPTS} corrected searches", expanded_total, size, created_total)


def state_sets(tables: OutcomeTables, motions: Sequence[HomingMotion], *, mu: Any = None,
               starts: Iterable[Node] | None = None) -> list[frozenset[Node]]:
    """The sets of states after each of ``motions`` (members of ``tables.motions``), from
    ``starts`` (default: every stable state) at the flat pose, with friction rolls up to ``mu``.

    The same outcomes the search uses (without its validation); for checking a sequence under
    other assumptions, e.g. a smaller friction coefficient.
    """
    search = _Search(tables, check_mu(mu))
    index = {mo: k for k, mo in enumerate(tables.motions)}
    cur = frozenset(tables.states if starts is None else starts)
    pose = FLAT_POSE
    out = []
    for mo in motions:
        if mo not in index:
            raise InputError("motions", mo, "motions of tables.motions")
        k = index[mo]
        img: set[Node] = set()
        for st in cur:
            img |= search.image(st, pose, k)
        cur = frozenset(img)
        pose = search.pose_after(k)
        out.append(cur)
    return out


def _order(n: Node) -> tuple[int, int]:
    return (PALMS.index(n.palm), n.edge)


def _symmetry_note(part: Part, order: int, final: Sequence[Node]) -> str | None:
    if order == 1:
        return None
    stable = len(part.stable_edges)
    if len(final) == stable:
        return (f"the part's rotation group has order {order} and maps every stable edge to "
                f"every other (a regular polygon): all stable edges behave alike in every "
                f"motion, so nothing can be homed beyond the orbit, i.e. the palm "
                f"({final[0].palm})")
    return (f"homed modulo the part's rotation group (order {order}): the states of an orbit "
            "are indistinguishable, so the final state is the orbit "
            + "{" + ", ".join(str(n) for n in final) + "}")


def _no_sequence_reason(part: Part, starts: frozenset[Node], goal: tuple[int, str | None] | None,
                        order: int, expanded: int, mu: float | None, sliding: bool,
                        phi_min: float, predicate: bool = False, depth: int = 0,
                        max_sets: int = MAX_SETS) -> str:
    what = "one state" if order == 1 else f"one orbit of the rotation group (order {order})"
    if goal is not None:
        what = f"{goal[0]}:{goal[1] or 'any'}" + ("" if order == 1 else " (modulo symmetry)")
    limits = []
    if not sliding:
        limits.append("no sliding transfers")
    if phi_min > 0:
        limits.append(f"min opening {phi_min:.6g}")
    if mu is not None:
        limits.append(f"friction up to mu = {mu:.6g}")
    if predicate:
        limits.append("only squeezes the squeeze predicate accepts")
    lim = f" with {' and '.join(limits)}" if limits else ""
    if depth:
        return (f"No homing sequence to {what}{lim} of at most {depth - 1} tilt(s): the search "
                f"stopped at its limit of {max_sets} state sets (max_sets; {expanded} expanded) "
                f"while trying {depth} tilts; a longer sequence may exist (a larger max_sets "
                "searches further)")
    return (f"No homing sequence to {what}{lim}: none of the state sets reachable from the "
            f"{len(starts)} start states by the motion set lies inside the goal ({expanded} "
            "expanded)")


# ------------------------------------------------------------------------------ full graph
def power_set_graph(part: Part, *, sliding_transfer: bool = True, min_opening: float = 0.0,
                    mu: Any = None, tables: OutcomeTables | None = None
                    ) -> dict[frozenset[Node], dict[int, frozenset[Node]]]:
    r"""The full power-set graph of Sec. 5.1: every node and its arcs under the motion set.

    Nodes: the set of all stable states, every non-empty set of left-palm states and every
    non-empty set of right-palm states, :math:`2(2^N - 1) + 1 = 2^{N+1} - 1` for N stable edges.
    Arcs: motion k from a one-palm set (tilting from that palm) or from the set of all states (at
    the flat pose) to its image; images that leave some state pressed into the hinge (blocked
    tilts) are not nodes of this construction and get no arc. Exponential in N: for parts with
    at most :data:`MAX_POWER_SET_EDGES` stable edges (else
    :class:`~quasistatic.errors.InputError`).
    """
    from itertools import combinations

    require_part(part)
    n_stable = len(part.stable_edges)
    if n_stable > MAX_POWER_SET_EDGES:
        raise InputError("part", f"{part.name} with {n_stable} stable edges",
                         f"at most {MAX_POWER_SET_EDGES} stable edges for the full power-set "
                         f"graph (2^(N+1) - 1 = {2 ** (n_stable + 1) - 1} nodes here); home() "
                         "searches only the reachable sets")
    mu_v = check_mu(mu)
    if tables is None:
        tables = outcome_tables(part, sliding_transfer=sliding_transfer,
                                min_opening=min_opening)
    search = _Search(tables, mu_v)
    everything = frozenset(tables.states)
    nodes: list[frozenset[Node]] = [everything]
    for p in PALMS:
        ps = [s for s in tables.states if s.palm == p]
        for r in range(1, len(ps) + 1):
            nodes += [frozenset(c) for c in combinations(ps, r)]
    graph: dict[frozenset[Node], dict[int, frozenset[Node]]] = {}
    for node in nodes:
        arcs: dict[int, frozenset[Node]] = {}
        palms = {s.palm for s in node}
        for k, mo in enumerate(tables.motions):
            if node is not everything and palms != {mo.palm}:
                continue
            img: set[Node] = set()
            for s in node:
                img |= search.image(s, FLAT_POSE, k)
            if img and {s.palm for s in img} == {other_palm(mo.palm)}:
                arcs[k] = frozenset(img)
        graph[node] = arcs
    return graph

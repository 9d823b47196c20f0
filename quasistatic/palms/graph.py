r"""The transition graph of a part in the two-palm cone manipulator (Sec. 3.3, Ch. 7 of the thesis).

Construction (Sec. 3.3, steps 1-3)
----------------------------------
1. Nodes are the equivalence regions of the *stable* edges: one node ``(i, palm)`` per stable edge
   ``i`` and palm (``"left"`` or ``"right"``); the part rests on edge ``i`` on that palm.
2. The boundary of a region is cut into intervals of cone openings :math:`\phi` (the thesis uses
   Lemma 9; by default the cuts here are the critical openings of the frictionless model itself,
   :func:`quasistatic.palms.partition.tilt_partition`): a pure tilt at any opening of one interval
   ends in the same region. From the left palm the tilt is clockwise (the left palm rises until
   the right palm is horizontal), from the right palm counterclockwise. The intervals come from
   the mechanics module (:func:`quasistatic.palms.tilt.tilt_intervals`, which honours the device
   limits: no sliding transfer, a minimum opening).
3. An arc ``(i, P) -> (j, Q)`` carries its tilt direction and the union of the opening intervals
   that lead there; adjacent intervals with the same target are merged.

::

    cone frame (bisector +y), tilt beta ccw:      a tilt from the left palm at opening phi

        left palm \   phi   / right palm          (phi, +(pi - phi)/2)  left palm horizontal
                   \   |   /                               |  cw, beta decreasing
                    \  |  /                                v
                     \ | /                        (phi, -(pi - phi)/2)  right palm horizontal
                      \|/  hinge

Each node carries :math:`\mu_{crit}` (Ch. 4, from :func:`quasistatic.mu_crit.mu_crit`) and, given
a friction coefficient :math:`\mu`, the flag "frictionally unstable" of Def. 4.1.

Orientability (Ch. 7)
---------------------
A part is *orientable* when its stable states form one strongly connected component (Sec. 7.3).
The sufficient conditions of Theorems 12, 14, 15 and Corollary 13 are predicates here
(:func:`theorem12_premise`, :func:`corollary13_premise`, :func:`theorem14_premise`,
:func:`theorem15_premise`); where a premise holds the graph must be strongly connected, which the
test suite checks on seeded random polygons. The theorems assume palms of infinite length, i.e.
``min_opening = 0``.

Relative angles: :math:`\alpha_{ij} = \alpha_j - \alpha_i \in [0, 2\pi)`, the counterclockwise
angle from edge i's direction to edge j's (Fig. 7.8).

>>> from quasistatic.part import builtin_part
>>> tri = builtin_part("triangle")
>>> theorem12_condition2(tri), theorem12_premise(tri, sliding_transfer=True)
(False, True)
>>> round(relative_angle(tri, 0, 1), 6) == round(2 * math.pi / 3, 6)
True
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np

from ..errors import InputError
from ..numbers import real_number
from ..part import GEOMETRY_TOL, Part, require_part

__all__ = [
    "PALMS",
    "METHODS",
    "OPENING_MERGE_TOL",
    "MIN_INTERVAL_WIDTH",
    "THEOREM_ANGLE_TOL",
    "Node",
    "GraphNode",
    "GraphArc",
    "TransitionGraph",
    "Lemma9Difference",
    "SubPolygon",
    "transition_graph",
    "lemma9_differences",
    "check_opening",
    "check_mu",
    "MAX_GRAPH_EDGES",
    "check_graph_size",
    "relative_angle",
    "theorem12_condition2",
    "theorem12_premise",
    "subpolygon",
    "corollary13_premise",
    "theorem14_premise",
    "theorem15_premise",
    "arc_start_vertices",
]

PALMS = ("left", "right")

#: Sources of tilt outcomes for the graph (see :func:`transition_graph`).
METHODS = ("exact", "lemma9", "model")

#: Two opening intervals of one partition (from ``tilt_intervals``) are "adjacent" when the end of
#: one and the start of the next differ by at most this much: both are the same critical opening
#: phi*_k computed twice from O(1) coordinates, so they agree to round-off (~1e-15), and any real
#: gap between outcomes is a whole interval, far wider than 1e-9 rad.
OPENING_MERGE_TOL = 1e-9

#: Opening intervals narrower than this (rad) are not arcs: they are the knife edges around a
#: critical opening that a bisection to ~1e-9 (quasistatic.palms.tilt.CRITICAL_TOL) leaves behind,
#: far below the executor's resolution (quasistatic.palms.simulate.STEP = 0.01) and any device's
#: accuracy, so no plan could ever use them.
MIN_INTERVAL_WIDTH = 1e-6

#: Slack on relative angles compared with pi in Thm. 12 (condition 2): atan2 of edge directions
#: built from O(1) coordinates is exact to ~1e-15; a rectangle's opposite edges (alpha = pi
#: exactly) must count as "<= pi", and Lemma 11 stays true slightly beyond pi (the start vertex of
#: the far edge is then still strictly in the open right half plane), so 1e-9 is safe.
THEOREM_ANGLE_TOL = 1e-9


# ---------------------------------------------------------------------------------- records
@dataclass(frozen=True, order=True)
class Node:
    """A state of the graph: the part resting on ``edge`` on ``palm`` ("left" or "right")."""

    edge: int
    palm: str

    def to_dict(self) -> dict[str, Any]:
        return {"edge": self.edge, "palm": self.palm}

    def __str__(self) -> str:
        return f"{self.edge}:{self.palm}"


@dataclass(frozen=True)
class GraphNode:
    """A node with its friction annotation (Ch. 4, Def. 4.1).

    ``mu_crit`` is the critical friction coefficient of the resting edge on that palm for the
    direction of the next tilt (cw from the left palm, ccw from the right; None where the mu_crit
    module gives none); ``frictionally_unstable`` is the mu_crit module's verdict for the
    graph's ``mu`` (the edge tends to roll rather than slide when the tilt starts), None when no
    ``mu`` was given.
    """

    node: Node
    mu_crit: float | None
    frictionally_unstable: bool | None

    def to_dict(self) -> dict[str, Any]:
        return {
            "edge": self.node.edge,
            "palm": self.node.palm,
            "mu_crit": self.mu_crit,
            "frictionally_unstable": self.frictionally_unstable,
        }


@dataclass(frozen=True)
class GraphArc:
    """A directed arc: a pure tilt at any opening in ``openings`` takes ``source`` to ``target``.

    ``openings`` is a sorted tuple of disjoint intervals ``(lo, hi)`` (radians; their inner
    ends are critical openings, where the part balances and the outcome is undecided);
    ``tilt`` is "cw" from the left palm and "ccw" from the right palm; ``sliding_transfer`` says
    whether the arc is a sliding transfer (same edge, other palm, Lemma 9 item 3).
    """

    source: Node
    target: Node
    tilt: str
    openings: tuple[tuple[float, float], ...]
    sliding_transfer: bool = False

    @property
    def width(self) -> float:
        """Total length of the opening intervals."""
        return float(sum(hi - lo for lo, hi in self.openings))

    def to_dict(self) -> dict[str, Any]:
        return {
            "from": self.source.to_dict(),
            "to": self.target.to_dict(),
            "tilt": self.tilt,
            "openings": [[lo, hi] for lo, hi in self.openings],
        }


@dataclass(frozen=True)
class TransitionGraph:
    """The transition graph G of a part (Sec. 3.3): nodes, labelled arcs, components.

    ``components`` are the strongly connected components (each sorted, largest first, ties by
    their first node); ``orientable`` is True iff all stable states form one component.
    ``digraph`` is the same graph as a :class:`networkx.DiGraph` whose arcs carry the
    :class:`GraphArc` under the key ``"arc"`` (built on first use: networkx is imported then).
    """

    part_name: str
    sliding_transfer: bool
    min_opening: float
    mu: float | None
    nodes: tuple[GraphNode, ...]
    arcs: tuple[GraphArc, ...]
    components: tuple[tuple[Node, ...], ...]
    orientable: bool
    method: str = "exact"
    lemma9_differences: tuple[Lemma9Difference, ...] | None = None

    @property
    def states(self) -> tuple[Node, ...]:
        return tuple(n.node for n in self.nodes)

    @cached_property
    def digraph(self) -> Any:
        """The graph as a :class:`networkx.DiGraph`: the states in order, each arc with its
        :class:`GraphArc` under ``"arc"``."""
        import networkx as nx

        dg = nx.DiGraph()
        dg.add_nodes_from(self.states)
        for a in self.arcs:
            dg.add_edge(a.source, a.target, arc=a)
        return dg

    @cached_property
    def _arc_of(self) -> dict[tuple[Node, Node], GraphArc]:
        return {(a.source, a.target): a for a in self.arcs}

    def has_node(self, node: Node) -> bool:
        return node in self.states

    def arc(self, source: Node, target: Node) -> GraphArc | None:
        """The arc ``source -> target``, or None."""
        try:
            return self._arc_of.get((source, target))
        except TypeError:  # an unhashable "node" is no node of the graph
            return None

    def arcs_from(self, source: Node) -> tuple[GraphArc, ...]:
        return tuple(a for a in self.arcs if a.source == source)

    def to_dict(self) -> dict[str, Any]:
        out = {
            "nodes": [n.to_dict() for n in self.nodes],
            "arcs": [a.to_dict() for a in self.arcs],
            "components": [[n.to_dict() for n in comp] for comp in self.components],
            "orientable": self.orientable,
        }
        if self.lemma9_differences is not None:
            out["lemma9_differences"] = [d.to_dict() for d in self.lemma9_differences]
        return out


@dataclass(frozen=True)
class Lemma9Difference:
    """Openings ``lo < phi < hi`` at which the tilt from ``source`` ends elsewhere in the model
    (``model``) than Lemma 9 says (``lemma9``); None: the tilt gives no arc there (the part stays
    on its start node, or a sliding transfer the device forbids)."""

    source: Node
    lo: float
    hi: float
    lemma9: Node | None
    model: Node | None

    def to_dict(self) -> dict[str, Any]:
        return {"from": self.source.to_dict(), "opening": [self.lo, self.hi],
                "lemma9": None if self.lemma9 is None else self.lemma9.to_dict(),
                "model": None if self.model is None else self.model.to_dict()}


# ---------------------------------------------------------------------------------- checks
def check_opening(value: Any, field_name: str = "min_opening", *, allow_zero: bool = True) -> float:
    """A cone opening in (0, pi] (or [0, pi] with ``allow_zero``, for a *minimum* opening)."""
    phi = real_number(value, field_name, "an angle in radians in (0, pi]")
    lo_ok = phi >= 0.0 if allow_zero else phi > 0.0
    if not (math.isfinite(phi) and lo_ok and phi <= math.pi):
        raise InputError(field_name, value, ("[0, pi]" if allow_zero else "(0, pi]")
                         + " (a cone opening in radians)")
    return phi


#: Most hull edges of a part whose transition graph (and plan) is computed. The graph has up to
#: two states per edge and the tilt outcomes of every state are computed over its whole opening
#: range: a regular 64-gon takes 15-70 s (a loaded 2-core machine), growing about quadratically.
MAX_GRAPH_EDGES = 64


def check_graph_size(part: Part) -> None:
    """Refuse a part with more than :data:`MAX_GRAPH_EDGES` hull edges (InputError)."""
    if len(part.edges) > MAX_GRAPH_EDGES:
        raise InputError("part", f"{part.name!r} with {len(part.edges)} hull edges",
                         f"at most {MAX_GRAPH_EDGES} hull edges for a transition graph or plan "
                         "(MAX_GRAPH_EDGES)")


def check_mu(value: Any) -> float | None:
    """A friction coefficient: None or a finite number >= 0."""
    if value is None:
        return None
    mu = real_number(value, "mu", "a friction coefficient >= 0")
    if not mu >= 0.0:
        raise InputError("mu", value, "a finite friction coefficient >= 0")
    return mu


# ---------------------------------------------------------------------------------- mechanics
def _tilt_intervals(part: Part, edge: int, palm: str, sliding_transfer: bool,
                    min_opening: float, method: str = "exact") -> Sequence[Any]:
    """The opening partition of one state from the mechanics module (imported on first use).

    ``"exact"``: the frictionless energy model's outcomes (the model that validates plans) with
    the ends at the critical openings (:func:`quasistatic.palms.partition.tilt_partition`);
    ``"model"``: the same outcomes by probing (:func:`quasistatic.palms.tilt.model_intervals`);
    ``"lemma9"``: the thesis's closed form, Lemma 9 with C_P
    (:func:`quasistatic.palms.tilt.lemma9_intervals`).
    """
    from .tilt import tilt_intervals

    return tilt_intervals(part, edge, palm, sliding_transfer=sliding_transfer,
                          min_opening=min_opening, method=method)


def _mu_annotation(part: Part, edge: int, palm: str, mu: float | None
                   ) -> tuple[float | None, bool | None]:
    from ..mu_crit import frictionally_unstable, mu_crit

    crit = mu_crit(part, edge, palm)
    crit_f = None if crit is None else float(crit)
    flag = None if mu is None else frictionally_unstable(part, edge, palm, mu)
    return crit_f, (None if flag is None else bool(flag))


def merge_intervals(intervals: Iterable[tuple[float, float]],
                    tol: float = OPENING_MERGE_TOL) -> tuple[tuple[float, float], ...]:
    """Sorted union of intervals, merging those that touch within ``tol``.

    >>> merge_intervals([(1.0, 2.0), (0.5, 1.0), (2.5, 3.0)])
    ((0.5, 2.0), (2.5, 3.0))
    """
    out: list[list[float]] = []
    for lo, hi in sorted((float(a), float(b)) for a, b in intervals):
        if hi <= lo:
            continue
        if out and lo <= out[-1][1] + tol:
            out[-1][1] = max(out[-1][1], hi)
        else:
            out.append([lo, hi])
    return tuple((a, b) for a, b in out)


# ---------------------------------------------------------------------------------- graph
def transition_graph(part: Part, *, sliding_transfer: bool = True, min_opening: float = 0.0,
                     mu: float | None = None, method: str = "exact",
                     annotate: bool = True, compare: bool = False) -> TransitionGraph:
    r"""Build the transition graph G of ``part`` (Sec. 3.3, steps 1-3).

    .. math::

        V = \{(i, P) : e_i \text{ stable},\ P \in \{\text{left}, \text{right}\}\}, \qquad
        (i, P) \xrightarrow{\ \text{tilt},\ \bigcup_k (\phi_k^{lo}, \phi_k^{hi})\ } (j, Q)

    Parameters
    ----------
    part:
        The part (CG and edges as in :mod:`quasistatic.part`).
    sliding_transfer:
        Whether the device allows a sliding transfer across the hinge (Lemma 9, item 3).
    min_opening:
        The smallest cone opening :math:`\phi_{min} \in [0, \pi]` the device reaches (radians).
    mu:
        If given (>= 0), each node is flagged frictionally unstable or not (Def. 4.1).
    method:
        Where the tilt outcomes come from: ``"exact"`` (default) -- the project's frictionless
        energy model, the model plans are validated in, with the interval ends at the critical
        openings (:func:`quasistatic.palms.partition.tilt_partition`); ``"lemma9"`` -- the
        thesis's closed-form Lemma 9 / C_P partition (Sec. 3.3 step 2,
        :func:`quasistatic.palms.tilt.lemma9_intervals`), wrong for a few percent of tilts
        (``notes/graph-and-plans.md``; identical for the built-in parts); ``"model"`` -- the
        model's outcomes by probing (:func:`quasistatic.palms.tilt.model_intervals`), the slow
        reference of the exact route.
    annotate:
        False skips the mu_crit annotations (``mu_crit`` and ``frictionally_unstable`` None):
        planning needs only the arcs.
    compare:
        True adds :func:`lemma9_differences` (``"lemma9_differences"`` in ``to_dict()``).

    Returns a frozen :class:`TransitionGraph`. Dropped from the mechanics' partition: targets
    that are not stable states (never reported), "blocked" runs (the part stays put), sliding
    transfers on a device without them, and intervals narrower than :data:`MIN_INTERVAL_WIDTH`.

    >>> from quasistatic.part import builtin_part
    >>> g = transition_graph(builtin_part("triangle"), sliding_transfer=False)
    >>> len(g.components), g.orientable                      # Fig. 7.7: three 2-cliques
    (3, False)
    >>> [str(n) for n in g.components[0]], g.arcs[0].tilt, g.arcs[0].openings[0][1]
    (['0:left', '1:right'], 'cw', 2.0943951023931953)
    """
    require_part(part)
    check_graph_size(part)
    phi_min = check_opening(min_opening, "min_opening", allow_zero=True)
    mu_f = check_mu(mu)
    sliding = bool(sliding_transfer)
    if method not in METHODS:
        raise InputError("method", method, " or ".join(repr(m) for m in METHODS))

    states = [Node(i, p) for i in part.stable_edges for p in PALMS]
    state_keys = {(n.edge, n.palm) for n in states}  # (edge, palm): hashed without Python calls
    nodes = []
    for s in states:
        crit, flag = _mu_annotation(part, s.edge, s.palm, mu_f) if annotate else (None, None)
        nodes.append(GraphNode(s, crit, flag))

    if method == "exact" and phi_min < math.pi:
        from .partition import tilt_partitions

        tilt_partitions(part, [(n.edge, n.palm) for n in states], sliding_transfer=sliding,
                        min_opening=phi_min)  # all nodes in one batch (cached for the loop)
    arcs: list[GraphArc] = []
    for s in states if phi_min < math.pi else ():  # at phi_min = pi no opening is left
        by_target: dict[tuple[int, str], list[tuple[float, float]]] = {}
        slide_of: dict[tuple[int, str], bool] = {}
        own = (s.edge, s.palm)
        for iv in _tilt_intervals(part, s.edge, s.palm, sliding, phi_min, method):
            if iv.to_edge is None:
                continue
            target = (int(iv.to_edge), str(iv.to_palm))
            if target not in state_keys or target == own:
                continue
            if bool(iv.sliding_transfer) and not sliding:
                continue  # defensive: such a device reports these openings as "blocked"
            by_target.setdefault(target, []).append((float(iv.lo), float(iv.hi)))
            slide_of[target] = slide_of.get(target, False) or bool(iv.sliding_transfer)
        for target in sorted(by_target):  # the order of Node (edge, then palm)
            openings = tuple(iv for iv in merge_intervals(by_target[target])
                             if iv[1] - iv[0] >= MIN_INTERVAL_WIDTH)
            if not openings:
                continue
            arc = GraphArc(s, Node(*target), "cw" if s.palm == "left" else "ccw", openings,
                           slide_of[target])
            arcs.append(arc)

    comps = [tuple(sorted(c)) for c in _strongly_connected_components(
        states, [(a.source, a.target) for a in arcs])]
    comps.sort(key=lambda c: (-len(c), c[0]))
    orientable = len(states) > 0 and len(comps) == 1
    diffs = (lemma9_differences(part, sliding_transfer=sliding, min_opening=phi_min)
             if compare else None)
    return TransitionGraph(part.name, sliding, phi_min, mu_f, tuple(nodes), tuple(arcs),
                           tuple(comps), orientable, method, diffs)


def _strongly_connected_components(
    nodes: Sequence[Any], arcs: Iterable[tuple[Any, Any]]
) -> list[set[Any]]:
    """The strongly connected components of the digraph (``nodes``, ``arcs``), Tarjan's
    algorithm without recursion (the graph command does not import networkx for it).

    Every node is in exactly one component; arcs between unknown nodes are refused.

    >>> sorted(sorted(c) for c in _strongly_connected_components(
    ...     [1, 2, 3, 4], [(1, 2), (2, 1), (2, 3), (4, 4)]))
    [[1, 2], [3], [4]]
    """
    # the search runs on the nodes' positions (each node hashed once, not at every step)
    position: dict[Any, int] = {}
    for n in nodes:
        position.setdefault(n, len(position))
    labels = list(position)
    succ: list[list[int]] = [[] for _ in labels]
    for u, v in arcs:
        iu, iv = position.get(u), position.get(v)
        if iu is None or iv is None:
            raise InputError("arcs", (u, v), "arcs between the given nodes")
        succ[iu].append(iv)
    index = [-1] * len(labels)  # discovery order
    low = [-1] * len(labels)  # smallest index reachable through the DFS subtree and one back arc
    on_stack = [False] * len(labels)
    stack: list[int] = []
    out: list[set[Any]] = []
    count = 0
    for root in range(len(labels)):
        if index[root] >= 0:
            continue
        index[root] = low[root] = count
        count += 1
        stack.append(root)
        on_stack[root] = True
        work = [(root, iter(succ[root]))]
        while work:
            v, children = work[-1]
            for w in children:
                if index[w] < 0:
                    index[w] = low[w] = count
                    count += 1
                    stack.append(w)
                    on_stack[w] = True
                    work.append((w, iter(succ[w])))
                    break
                if on_stack[w]:
                    low[v] = min(low[v], index[w])
            else:
                work.pop()
                if work:
                    parent = work[-1][0]
                    low[parent] = min(low[parent], low[v])
                if low[v] == index[v]:
                    comp = set()
                    while True:
                        w = stack.pop()
                        on_stack[w] = False
                        comp.add(labels[w])
                        if w == v:
                            break
                    out.append(comp)
    return out


def _arc_target(iv: Any, start: Node, sliding: bool) -> Node | None:
    """The graph arc's target of one partition run (None: no arc)."""
    if iv.to_edge is None or iv.kind == "blocked" or (iv.sliding_transfer and not sliding):
        return None
    t = Node(int(iv.to_edge), str(iv.to_palm))
    return None if t == start else t


def lemma9_differences(part: Part, *, sliding_transfer: bool = True, min_opening: float = 0.0
                       ) -> tuple[Lemma9Difference, ...]:
    """Where Lemma 9's arcs differ from the model's (the exact partition), per stable node.

    The two partitions of each node are overlaid; every run of openings (wider than
    :data:`MIN_INTERVAL_WIDTH`) on which the arc targets differ is one :class:`Lemma9Difference`
    (adjacent runs with the same pair merged), in node order, then by opening.

    >>> from quasistatic.part import builtin_part
    >>> lemma9_differences(builtin_part("rectangle-3x2"))     # identical on the built-ins
    ()
    """
    from .partition import tilt_partitions
    from .tilt import _overlay, lemma9_intervals

    require_part(part)
    phi_min = check_opening(min_opening, "min_opening", allow_zero=True)
    sliding = bool(sliding_transfer)
    states = [Node(i, p) for i in part.stable_edges for p in PALMS]
    if phi_min >= math.pi:
        return ()
    exact = tilt_partitions(part, [(n.edge, n.palm) for n in states], sliding_transfer=sliding,
                            min_opening=phi_min)
    out: list[Lemma9Difference] = []
    for s in states:
        lem = lemma9_intervals(part, s.edge, s.palm, sliding_transfer=sliding,
                               min_opening=phi_min)
        runs: list[list[Any]] = []
        for lo, hi, a, b in _overlay(lem, exact[(s.edge, s.palm)], MIN_INTERVAL_WIDTH):
            pair = (_arc_target(a, s, sliding), _arc_target(b, s, sliding))
            if pair[0] == pair[1]:
                continue
            if runs and runs[-1][2] == pair and abs(runs[-1][1] - lo) <= MIN_INTERVAL_WIDTH:
                runs[-1][1] = hi
            else:
                runs.append([lo, hi, pair])
        out += [Lemma9Difference(s, lo, hi, p[0], p[1]) for lo, hi, p in runs]
    return tuple(out)


# ---------------------------------------------------------------------------------- theorems
def _edge_angle(part: Part, i: int) -> float:
    d = part.edges[i].direction
    return math.atan2(float(d[1]), float(d[0]))


def relative_angle(part: Part, i: int, j: int) -> float:
    r"""The relative angle :math:`\alpha_{ij} = \alpha_j - \alpha_i \in [0, 2\pi)` (Fig. 7.8)."""
    part.edge(i)
    part.edge(j)
    return (_edge_angle(part, j) - _edge_angle(part, i)) % (2.0 * math.pi)


def _condition2(part: Part, edges: Sequence[int]) -> bool:
    """Every edge in ``edges`` has at least two others at relative angle <= pi."""
    if len(edges) < 3:
        return False
    for i in edges:
        near = sum(1 for j in edges
                   if j != i and relative_angle(part, i, j) <= math.pi + THEOREM_ANGLE_TOL)
        if near < 2:
            return False
    return True


def theorem12_condition2(part: Part) -> bool:
    r"""Condition 2 of Thm. 12: each edge e_i has two edges with :math:`\alpha_{ij} \le \pi`.

    (Only the edges ``i+1`` and ``i+2`` can qualify, the relative angles grow going ccw.)
    """
    return _condition2(part, range(len(part.edges)))


def theorem12_premise(part: Part, *, sliding_transfer: bool) -> bool:
    """Thm. 12: all edges stable, and sliding transfers possible or condition 2."""
    if not all(e.stable for e in part.edges):
        return False
    return bool(sliding_transfer) or theorem12_condition2(part)


def theorem14_premise(part: Part, *, sliding_transfer: bool) -> bool:
    """Thm. 14: with sliding transfers, any polygon is orientable."""
    del part
    return bool(sliding_transfer)


@dataclass(frozen=True)
class SubPolygon:
    """The subpolygon P' of Sec. 7.3 (Fig. 7.12): the stable edges' lines, unstable ones dropped.

    ``edges`` are the stable edges of P (in ccw order), one per edge of P'; ``vertices`` the
    vertices of P' (vertex k starts the P' edge of ``edges[k]``), None when P' is unbounded.
    """

    edges: tuple[int, ...]
    bounded: bool
    vertices: np.ndarray | None = field(default=None, compare=False)


def _line_intersection(p: np.ndarray, d: np.ndarray, q: np.ndarray, e: np.ndarray
                       ) -> np.ndarray | None:
    den = float(d[0] * e[1] - d[1] * e[0])
    if abs(den) <= GEOMETRY_TOL:
        return None
    w = q - p
    t = float(w[0] * e[1] - w[1] * e[0]) / den
    return p + t * d


def subpolygon(part: Part) -> SubPolygon:
    """Construct P' (Sec. 7.3, before Cor. 13).

    Every vertex of P between two stable edges is a vertex of P'. For each unstable edge
    :math:`e_u`, the nearest stable edges clockwise and counterclockwise, :math:`e_{CW}` and
    :math:`e_{CCW}`, are extended to meet at x; if x lies in the closed outer half plane
    :math:`H_u` of :math:`e_u` it is a vertex of P', otherwise P' is unbounded there.
    """
    m = len(part.edges)
    stable = [e.index for e in part.edges if e.stable]
    if len(stable) < 3:
        return SubPolygon(tuple(stable), False, None)
    verts: list[np.ndarray] = []
    for k, s in enumerate(stable):
        prev = stable[k - 1]
        if (prev + 1) % m == s:
            verts.append(np.array(part.edges[s].start, dtype=float))
            continue
        ep, es = part.edges[prev], part.edges[s]
        x = _line_intersection(ep.start, ep.direction, es.start, es.direction)
        if x is None:
            return SubPolygon(tuple(stable), False, None)
        u = (prev + 1) % m
        scale = part.size
        while u != s:  # every unstable edge between them must have x on its outer side
            eu = part.edges[u]
            outward = -eu.inward_normal
            if float(np.dot(x - eu.start, outward)) < -GEOMETRY_TOL * scale:
                return SubPolygon(tuple(stable), False, None)
            u = (u + 1) % m
        verts.append(x)
    return SubPolygon(tuple(stable), True, np.array(verts))


def corollary13_premise(part: Part, *, sliding_transfer: bool) -> bool:
    """Cor. 13: P' bounded and satisfying Thm. 12 (sliding transfers, or condition 2 on P').

    P' has the stable edges' directions, so its relative angles are those of P's stable edges,
    and its edges are all stable (each contains a stable edge of P, hence the CG's foot).
    """
    sub = subpolygon(part)
    if not sub.bounded:
        return False
    return bool(sliding_transfer) or _condition2(part, sub.edges)


def _rolls_to(part: Part) -> list[int]:
    """For each edge, the stable edge the part rolls to from it (itself when stable).

    Resting on an unstable edge with the CG's foot beyond its second vertex, the part tips over
    that vertex onto the next edge counterclockwise (and over the first vertex onto the previous
    edge), descending the potential energy until a stable edge.
    """
    m = len(part.edges)
    out = []
    for i in range(m):
        j = i
        for _ in range(m):
            e = part.edges[j]
            if e.stable:
                break
            j = (j + 1) % m if e.foot >= e.length / 2 else (j - 1) % m
        out.append(j)
    return out


def arc_start_vertices(part: Part) -> dict[int, np.ndarray]:
    """The circle diagram C_P of Sec. 7.3: for each stable edge, its arc's first (cw) vertex.

    Edges are coloured by the stable edge they roll to; the arc of stable edge s starts at the
    first vertex (going ccw) of the run of edges coloured s.
    """
    m = len(part.edges)
    colour = _rolls_to(part)
    starts: dict[int, np.ndarray] = {}
    for i in range(m):
        if colour[i] != colour[(i - 1) % m]:
            starts[colour[i]] = np.array(part.edges[i].start, dtype=float)
    if not starts:  # a single colour: one stable edge
        s = colour[0]
        starts[s] = np.array(part.edges[s].start, dtype=float)
    return starts


def theorem15_premise(part: Part, *, sliding_transfer: bool) -> bool:
    r"""Thm. 15 (no sliding transfers): each stable arc reaches the next two going ccw.

    With :math:`n_i` the inward normal of stable edge :math:`e_{\sigma_i}` and :math:`t_i` its
    direction, arc :math:`\sigma_j` reaches into the open right half plane of :math:`n_i` iff its
    first vertex :math:`v` has :math:`(v - cg)\cdot t_i > 0` (the arcs after :math:`\sigma_i` start
    beyond the bottom of the circle). The premise is that this holds for
    :math:`\sigma_{i+1}, \sigma_{i+2}` for every i (clockwise tilts from the left palm), or -- "the
    analogous result in the counterclockwise case" -- its mirror image for
    :math:`\sigma_{i-1}, \sigma_{i-2}` (counterclockwise tilts from the right palm). At least three
    stable edges are needed for three distinct arcs.
    """
    if sliding_transfer:
        return False
    stable = list(part.stable_edges)
    M = len(stable)
    if M < 3:
        return False
    starts = arc_start_vertices(part)
    ends = {}  # the last (ccw) vertex of each arc = first vertex of the next arc
    for k, s in enumerate(stable):
        ends[s] = starts[stable[(k + 1) % M]]
    cg = part.cg

    def cw_ok() -> bool:
        for k, s in enumerate(stable):
            t = part.edges[s].direction
            for step in (1, 2):
                v = starts[stable[(k + step) % M]]
                if float(np.dot(v - cg, t)) <= GEOMETRY_TOL * part.size:
                    return False
        return True

    def ccw_ok() -> bool:
        for k, s in enumerate(stable):
            t = part.edges[s].direction
            for step in (1, 2):
                v = ends[stable[(k - step) % M]]
                if float(np.dot(v - cg, t)) >= -GEOMETRY_TOL * part.size:
                    return False
        return True

    return cw_ok() or ccw_ok()

r"""Squeeze steps, jam-aware plans and graph annotations of the two-palm device.

Along the baseline of a node (part on edge I of palm P, P horizontal, :math:`\theta` fixed) the
part's shape in the canonical frame of :mod:`fscells.device.mu_jam` is fixed and only slides along
P, so the configuration at opening :math:`\phi` follows in closed form: the vertex touching Q is
the support vertex :math:`k(\phi) = \arg\max_j (-\sin\phi\, X_j + \cos\phi\, Y_j)` (X relative
to the edge's vertex nearer the hinge), it changes where Q is parallel to a hull edge
(:math:`\phi = \nu_j - \pi/2`, :math:`\nu_j` the edge's outward normal angle), and

.. math:: a = Y_k \cot\phi - X_k, \quad b = a + |e_I|, \quad r = Y_k / \sin\phi,
          \quad g = a + X_g .

When the near vertex itself is the support vertex the part is at the hinge (degenerate: Q turns
about the touching point and does not push). Every configuration is checked against
:func:`fscells.device.squeeze.squeeze_configuration` (the library's contact pose) in the tests.

* :func:`squeeze_walk`: a squeeze from one opening to another, through the configurations it
  visits (one per touching vertex; the baseline lies in the node's region, Thm. 6 and
  ``notes/cone-manipulator.md``, so the model never tips the part there), annotated with the
  worst verdict and the smallest mu_jam;
* :func:`squeeze_predicate` / :func:`jam_aware_plan`: plans whose closing squeezes cannot jam;
* :func:`squeeze_graph`: per node, the openings where a closing squeeze is FS without jamming and
  mu_jam sampled over the baseline.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from quasistatic.palms.graph import Node, TransitionGraph, check_opening, transition_graph
from quasistatic.palms.manipulator import check_palm
from quasistatic.palms.plan import Plan, plan
from quasistatic.part import Part, require_part

from .squeeze import _edge_index, check_mu, squeeze_configuration

__all__ = [
    "WALK_SAMPLES",
    "GRAPH_SAMPLES",
    "FS_GRID",
    "BOUNDARY_TOL",
    "BaselineShape",
    "baseline_shape",
    "SqueezeWalk",
    "squeeze_walk",
    "squeeze_predicate",
    "jam_openings",
    "annotate_plan",
    "JamAwarePlan",
    "jam_aware_plan",
    "NodeSqueeze",
    "node_squeeze",
    "node_squeezes",
    "SqueezeGraph",
    "squeeze_graph",
]

#: Openings sampled per configuration of a squeeze walk (the verdicts and mu_jam are smooth
#: inside a configuration; its ends are sampled too).
WALK_SAMPLES = 33

#: Openings of the sampled mu_jam curve of a graph node (uniform on the node's baseline).
GRAPH_SAMPLES = 48

#: Grid openings per node on which the FS openings are located before bisection.
FS_GRID = 240

#: Bisection of an FS-opening boundary stops at this width (rad), far below any device's accuracy.
BOUNDARY_TOL = 1e-9

#: A touching vertex whose support toward Q is below this fraction of the part's size is on the
#: hinge (the part touches Q at the hinge: degenerate, no squeeze verdict).
HINGE_TOL = 1e-9

#: Two openings closer than this (rad) are the same (a zero-length squeeze; ties of the support).
ANGLE_TOL = 1e-12


@dataclass(frozen=True)
class BaselineShape:
    """The part on its node's baseline in the canonical frame (P along +x, mirrored if left).

    ``X``, ``Y``: hull vertices relative to the near vertex of edge I; ``xg`` the CG's X;
    ``length`` the edge's length; ``near`` its hull index; ``critical`` the openings in
    (0, pi) where Q is parallel to a hull edge (the touching vertex changes).
    """

    part: Part
    edge: int
    palm: str
    X: np.ndarray
    Y: np.ndarray
    xg: float
    length: float
    near: int
    critical: tuple[float, ...]

    def touching(self, phi: Any) -> np.ndarray:
        """Hull index of the support vertex toward Q at each opening."""
        p = np.asarray(phi, dtype=float)[..., None]
        return np.argmax(-np.sin(p) * self.X + np.cos(p) * self.Y, axis=-1)

    def parameters(self, phi: Any) -> tuple[np.ndarray, ...]:
        """``(a, b, r, g, s, c, hinge)`` at each opening (hinge: the part is at the hinge)."""
        p = np.asarray(phi, dtype=float)
        flat = _parameters_many([self], np.zeros(p.size, dtype=np.intp), p.ravel())
        return tuple(v.reshape(p.shape) for v in flat)


def baseline_shape(part: Part, edge: Any, palm: Any) -> BaselineShape:
    """The :class:`BaselineShape` of stable ``edge`` on ``palm`` (InputError otherwise)."""
    require_part(part)
    e = _edge_index(part, edge)
    pm = check_palm(palm)
    cfg = squeeze_configuration(part, e, pm, math.pi / 2)  # any opening: the shape is fixed
    sx = 1.0 if pm == "right" else -1.0
    near = cfg.contacts[0].hull
    V = cfg.vertices
    X = sx * (V[:, 0] - V[near, 0])
    Y = V[:, 1] - V[near, 1]
    xg = sx * (cfg.cg[0] - V[near, 0])
    m = len(X)
    crit = set()
    for j in range(m):  # outward normal of the edge j -> j+1 (counterclockwise in canonical?)
        dx, dy = X[(j + 1) % m] - X[j], Y[(j + 1) % m] - Y[j]
        for nx, ny in ((dy, -dx), (-dy, dx)):  # either orientation (mirroring flips it)
            phi = (math.atan2(ny, nx) - math.pi / 2) % (2 * math.pi)
            if ANGLE_TOL < phi < math.pi - ANGLE_TOL:
                crit.add(round(phi, 15))
    return BaselineShape(part, e, pm, X, Y, float(xg), float(part.edges[e].length), near,
                         tuple(sorted(crit)))


def _split_configurations(shape: BaselineShape, lo: float, hi: float
                          ) -> list[tuple[float, float, int]]:
    """The configurations ``(from, to, touching vertex)`` of the openings ``[lo, hi]``."""
    cuts = [lo] + [p for p in shape.critical if lo + ANGLE_TOL < p < hi - ANGLE_TOL] + [hi]
    out: list[tuple[float, float, int]] = []
    for p, q in zip(cuts, cuts[1:], strict=False):
        if q - p <= ANGLE_TOL:
            continue
        k = int(shape.touching(0.5 * (p + q)))
        if out and out[-1][2] == k:
            out[-1] = (out[-1][0], q, k)
        else:
            out.append((p, q, k))
    return out


@dataclass(frozen=True)
class SqueezeWalk:
    """A squeeze step's annotation (``to_dict``: the plan step's ``"jamming"`` object).

    ``closing``: the opening decreases. Over the configurations visited (``configurations``:
    one per touching vertex, degenerate ones included) ``first_order_stable`` is the worst
    verdict, ``jamming_possible`` True if any configuration may jam, ``mu_jam`` the smallest;
    an opening squeeze has ``first_order_stable`` None, ``jamming_possible`` False and
    ``mu_jam`` None (the contact with Q breaks); a step that is not a squeeze has all verdicts
    None and 0 configurations.
    """

    closing: bool
    first_order_stable: bool | None
    jamming_possible: bool | None
    mu_jam: float | None
    configurations: int

    def to_dict(self) -> dict[str, Any]:
        return {"closing": self.closing, "first_order_stable": self.first_order_stable,
                "jamming_possible": self.jamming_possible, "mu_jam": self.mu_jam,
                "configurations": self.configurations}


#: The annotation of a step that is not a squeeze.
NOT_A_SQUEEZE = SqueezeWalk(False, None, None, None, 0)


def _samples(p: float, q: float, n: int, ends: tuple[float, ...]) -> np.ndarray:
    inner = p + (q - p) * (np.arange(n) + 0.5) / n
    extra = [x for x in ends if p <= x <= q]
    return np.concatenate([inner, np.asarray(extra, dtype=float)])


def squeeze_walk(part: Part, edge: Any, palm: Any, start: Any, end: Any, mu: Any,
                 shape: BaselineShape | None = None) -> SqueezeWalk:
    """Walk the squeeze of ``part`` on ``edge`` of ``palm`` from opening ``start`` to ``end``.

    >>> from quasistatic import builtin_part
    >>> w = squeeze_walk(builtin_part("rectangle-3x2"), 0, "right", 1.4, 1.0, 0.5)
    >>> w.closing, w.first_order_stable, w.configurations, round(w.mu_jam, 6) == round(
    ...     math.tan(0.5), 6)
    (True, True, 1, True)
    """
    from .mu_jam import classify, mu_jam_batch, slide_sign

    f = check_mu(mu)
    p0, p1 = check_opening(start, "start"), check_opening(end, "end")
    if shape is None:
        shape = baseline_shape(part, edge, palm)
    lo, hi = min(p0, p1), max(p0, p1)
    if hi - lo <= ANGLE_TOL:
        return NOT_A_SQUEEZE
    configs = _split_configurations(shape, lo, hi)
    closing = p1 < p0
    if not closing:
        return SqueezeWalk(False, None, False, None, len(configs))
    crit = set(shape.critical)
    ends = tuple(x for x in (lo, hi) if all(abs(x - y) > ANGLE_TOL for y in crit))
    phis = np.concatenate([_samples(p, q, WALK_SAMPLES, ends) for p, q, _ in configs])
    phis = phis[phis < math.pi]
    a, b, r, g, s, c, hinge = shape.parameters(phis)
    keep = ~hinge
    if not np.any(keep):
        return SqueezeWalk(True, None, None, None, len(configs))
    args = (a[keep], b[keep], r[keep], g[keep], s[keep], c[keep])
    u = slide_sign(*args)
    stable, jam = classify(*args, u, f)
    mj = mu_jam_batch(*args, u)
    finite = mj[~np.isnan(mj)]
    return SqueezeWalk(True, bool(np.all(stable)), bool(np.any(jam)),
                       float(np.min(finite)) if finite.size else None, len(configs))


def squeeze_predicate(part: Part, mu: Any) -> Callable[[Node, tuple[float, float],
                                                        tuple[float, float]], bool]:
    """The predicate for :func:`quasistatic.palms.plan.plan` and
    :func:`quasistatic.palms.homing.home` (``accept_squeeze``): rejects a closing squeeze whose
    openings meet the :func:`jam_openings` of its node at ``mu`` (located once per node, then
    one interval test per squeeze). The jam openings are bisected to BOUNDARY_TOL, so a squeeze
    it accepts has no opening where jamming is possible, in particular none of the openings that
    :func:`squeeze_walk` samples."""
    f = check_mu(mu)
    jams: dict[Node, tuple[tuple[float, float], ...]] = {}

    def accept(node: Node, start: tuple[float, float], end: tuple[float, float]) -> bool:
        p0, p1 = float(start[0]), float(end[0])
        if p1 >= p0 - ANGLE_TOL:
            return True  # an opening squeeze (the contact with Q breaks) or none
        if node not in jams:
            jams[node] = jam_openings(baseline_shape(part, node.edge, node.palm), f)
        return not any(a <= p0 and b >= p1 for a, b in jams[node])

    return accept


def annotate_plan(part: Part, p: Plan, mu: Any) -> tuple[SqueezeWalk, ...]:
    """The :class:`SqueezeWalk` of every step of ``p`` (a squeeze runs along the baseline of the
    state the last tilt reached; a step that is not a squeeze gets null verdicts)."""
    mu = check_mu(mu)
    out = []
    k = 0
    shapes: dict[Node, BaselineShape] = {}
    for step in p.steps:
        if step.motion != "squeeze":
            out.append(NOT_A_SQUEEZE)
            k += step.motion == "tilt"
            continue
        node = p.path[min(k, len(p.path) - 1)]
        if node not in shapes:
            shapes[node] = baseline_shape(part, node.edge, node.palm)
        out.append(squeeze_walk(part, node.edge, node.palm, step.start[0], step.end[0], mu,
                                shapes[node]))
    return tuple(out)


@dataclass(frozen=True)
class JamAwarePlan:
    """A validated plan whose closing squeezes cannot jam at ``mu`` (``to_dict``: the
    ``quasistatic plan`` JSON, each step with its ``"jamming"`` annotation)."""

    plan: Plan
    mu: float
    jamming: tuple[SqueezeWalk, ...]

    @property
    def found(self) -> bool:
        return self.plan.found

    def to_dict(self) -> dict[str, Any]:
        doc = self.plan.to_dict()
        for step, w in zip(doc["steps"], self.jamming, strict=True):
            step["jamming"] = w.to_dict()
        return doc


def jam_aware_plan(part: Part, start: Any, goal: Any, mu: Any, *, sliding_transfer: bool = True,
                   min_opening: float = 0.0, method: str = "exact") -> JamAwarePlan:
    """:func:`quasistatic.palms.plan.plan` with the squeeze predicate of ``mu``; every step of
    the result is annotated (:func:`squeeze_walk`). When no plan avoids jamming but the plain
    planner finds one, the result is ``found: false`` and the reason says so."""
    f = check_mu(mu)
    opts: dict[str, Any] = dict(sliding_transfer=sliding_transfer, min_opening=min_opening,
                                method=method)
    p = plan(part, start, goal, accept_squeeze=squeeze_predicate(part, f), **opts)
    if not p.found:
        plain = plan(part, start, goal, **opts)
        if plain.found:
            walks = annotate_plan(part, plain, f)
            bad = sum(w.jamming_possible is True for w in walks)
            reason = (f"every plan found needs a closing squeeze that may jam at mu = {f:g} (the "
                      f"plain plan has {bad} such squeeze(s)); {p.reason}")
            from dataclasses import replace

            p = replace(p, reason=reason)
    return JamAwarePlan(p, f, annotate_plan(part, p, f))


@dataclass(frozen=True)
class NodeSqueeze:
    """A node's squeeze annotation: ``fs_openings`` (intervals of its baseline where a closing
    squeeze is FS without jamming at the graph's mu) and ``mu_jam`` (``(phi, mu_jam|None)``)."""

    node: Node
    fs_openings: tuple[tuple[float, float], ...]
    mu_jam: tuple[tuple[float, float | None], ...]

    def to_dict(self) -> dict[str, Any]:
        return {"fs_openings": [[lo, hi] for lo, hi in self.fs_openings],
                "mu_jam": [[p, v] for p, v in self.mu_jam]}


@dataclass(frozen=True)
class SqueezeGraph:
    """The transition graph with a :class:`NodeSqueeze` per node (``to_dict``: the ``quasistatic
    graph`` JSON, each node with its ``"squeeze"`` object)."""

    graph: TransitionGraph
    mu: float
    squeeze: tuple[NodeSqueeze, ...]

    def to_dict(self) -> dict[str, Any]:
        doc = self.graph.to_dict()
        for node, sq in zip(doc["nodes"], self.squeeze, strict=True):
            node["squeeze"] = sq.to_dict()
        return doc


def _parameters_many(shapes: list[BaselineShape], own: np.ndarray, p: np.ndarray
                     ) -> tuple[np.ndarray, ...]:
    """:meth:`BaselineShape.parameters` of ``shapes[own[i]]`` at the opening ``p[i]``: one
    vectorized pass when all shapes have the same number of hull vertices (the same operations
    elementwise, so the same values as shape by shape)."""
    if p.size == 0:
        return tuple(np.zeros(0) for _ in range(6)) + (np.zeros(0, dtype=bool),)
    if len({sh.X.size for sh in shapes}) > 1:  # shape by shape (each one vectorized)
        out = [np.zeros(p.size) for _ in range(6)] + [np.zeros(p.size, dtype=bool)]
        for i, sh in enumerate(shapes):
            sel = np.flatnonzero(own == i)
            for k, v in enumerate(sh.parameters(p[sel])):
                out[k][sel] = v
        return tuple(out)
    X = np.array([sh.X for sh in shapes])[own]
    Y = np.array([sh.Y for sh in shapes])[own]
    s, c = np.sin(p), np.cos(p)
    k = np.argmax(-s[:, None] * X + c[:, None] * Y, axis=-1)
    rows = np.arange(p.size)
    Xk, Yk = X[rows, k], Y[rows, k]
    near = np.array([sh.near for sh in shapes])[own]
    scale = np.array([sh.part.size for sh in shapes])[own]
    support = -s * Xk + c * Yk
    hinge = (k == near) | (support <= HINGE_TOL * scale)
    with np.errstate(divide="ignore", invalid="ignore"):
        a = Yk * c / s - Xk
        r = Yk / s
    length = np.array([sh.length for sh in shapes])[own]
    xg = np.array([sh.xg for sh in shapes])[own]
    return a, a + length, r, a + xg, s, c, hinge


def _verdicts(shapes: list[BaselineShape], own: np.ndarray, p: np.ndarray, mu: float,
              jam: bool) -> np.ndarray:
    """At the opening ``p[i]`` of ``shapes[own[i]]``, with one classification call for all: a
    closing squeeze FS without jamming (``jam`` False) or one that may jam (``jam`` True);
    False where the part is at the hinge."""
    from .mu_jam import classify, slide_sign

    a, b, r, g, s, c, hinge = _parameters_many(shapes, own, p)
    stable, jams = classify(a, b, r, g, s, c, slide_sign(a, b, r, g, s, c), mu)
    return (jams if jam else stable) & ~hinge.astype(bool)


def _opening_runs(shapes: list[BaselineShape], mu: float, lo: float, jam: bool = False
                  ) -> list[tuple[tuple[float, float], ...]]:
    """Per shape, the intervals of ``[lo, pi]`` where a closing squeeze is FS without jamming
    (``jam`` False) or may jam (``jam`` True): located on a grid of FS_GRID openings and
    bisected to BOUNDARY_TOL (all shapes per classification call)."""
    grid = lo + (math.pi - lo) * (np.arange(FS_GRID) + 0.5) / FS_GRID
    n = len(shapes)
    own = np.repeat(np.arange(n), FS_GRID)
    ok = _verdicts(shapes, own, np.tile(grid, n), mu, jam).reshape(n, FS_GRID)
    who, change = np.nonzero(ok[:, 1:] != ok[:, :-1])
    left, right = grid[change].copy(), grid[change + 1].copy()
    want = ok[who, change]  # True: the verdict holds on the left of the boundary
    while left.size and np.max(right - left) > BOUNDARY_TOL:
        mid = 0.5 * (left + right)
        go_right = _verdicts(shapes, who, mid, mu, jam) == want
        left = np.where(go_right, mid, left)
        right = np.where(go_right, right, mid)
    ends = 0.5 * (left + right)
    out = []
    for i in range(n):
        runs: list[tuple[float, float]] = []
        start = lo if ok[i, 0] else None
        sel = who == i
        for x, w in zip(ends[sel].tolist(), want[sel].tolist(), strict=True):
            if w and start is not None:
                runs.append((start, float(x)))
                start = None
            elif not w:
                start = float(x)
        if start is not None:
            runs.append((start, math.pi))
        out.append(tuple(runs))
    return out


def jam_openings(shape: BaselineShape, mu: Any, min_opening: float = 0.0
                 ) -> tuple[tuple[float, float], ...]:
    """The intervals of openings in ``[min_opening, pi]`` of ``shape``'s baseline where a closing
    squeeze may jam at ``mu`` (grid of FS_GRID openings, ends bisected to BOUNDARY_TOL).

    >>> from quasistatic import builtin_part
    >>> [(round(a, 6), round(b, 6)) for a, b in jam_openings(
    ...     baseline_shape(builtin_part("rectangle-3x2"), 0, "right"), 0.5)]
    [(0.0, 0.927295)]
    """
    return _opening_runs([shape], check_mu(mu), max(min_opening, 0.0), jam=True)[0]


def node_squeezes(shapes: list[BaselineShape], mu: float, min_opening: float = 0.0
                  ) -> list[NodeSqueeze]:
    """The :class:`NodeSqueeze` of each node: FS openings located on a grid of FS_GRID openings
    and bisected to BOUNDARY_TOL (all nodes per classification call), mu_jam at GRAPH_SAMPLES
    openings."""
    from .mu_jam import mu_jam_batch, slide_sign

    lo = max(min_opening, 0.0)
    fs_runs = _opening_runs(shapes, mu, lo)
    phis = lo + (math.pi - lo) * (np.arange(GRAPH_SAMPLES) + 0.5) / GRAPH_SAMPLES
    a, b, r, g, s, c, hinge = _parameters_many(shapes, np.repeat(np.arange(len(shapes)), phis.size),
                                                np.tile(phis, len(shapes)))
    mj = np.full(a.shape, np.nan)
    keep = ~hinge.astype(bool)
    if np.any(keep):
        args = (a[keep], b[keep], r[keep], g[keep], s[keep], c[keep])
        mj[keep] = mu_jam_batch(*args, slide_sign(*args))
    out = []
    for i, sh in enumerate(shapes):
        vals = mj[i * GRAPH_SAMPLES:(i + 1) * GRAPH_SAMPLES]
        curve = tuple((float(p), None if math.isnan(v) else float(v))
                      for p, v in zip(phis, vals, strict=True))
        out.append(NodeSqueeze(Node(sh.edge, sh.palm), fs_runs[i], curve))
    return out


def node_squeeze(shape: BaselineShape, mu: float, min_opening: float = 0.0) -> NodeSqueeze:
    """The :class:`NodeSqueeze` of one node (:func:`node_squeezes`)."""
    return node_squeezes([shape], mu, min_opening)[0]


def squeeze_graph(part: Part, mu: Any, *, sliding_transfer: bool = True,
                  min_opening: float = 0.0, method: str = "exact") -> SqueezeGraph:
    """:func:`quasistatic.palms.graph.transition_graph` (with ``mu``) and its squeeze
    annotations: :func:`node_squeeze` for every node."""
    f = check_mu(mu)
    g = transition_graph(part, sliding_transfer=sliding_transfer, min_opening=min_opening,
                         mu=f, method=method)
    shapes = [baseline_shape(part, n.node.edge, n.node.palm) for n in g.nodes]
    ann = tuple(node_squeezes(shapes, f, g.min_opening))
    return SqueezeGraph(g, f, ann)

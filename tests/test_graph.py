"""Transition graph (Sec. 3.3), orientability (Thm. 12, 14, 15, Cor. 13) and Fig. 7.7."""

from __future__ import annotations

import importlib
import json
import math
from collections import namedtuple

import networkx as nx
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial import ConvexHull

from quasistatic.errors import InputError
from quasistatic.palms.graph import (
    Node,
    corollary13_premise,
    merge_intervals,
    relative_angle,
    subpolygon,
    theorem12_condition2,
    theorem12_premise,
    theorem14_premise,
    theorem15_premise,
    transition_graph,
)
from quasistatic.part import Part, builtin_part

G = importlib.import_module("quasistatic.palms.graph")
TI = namedtuple("TI", "lo hi to_edge to_palm sliding_transfer")

#: The reference below and the mechanics module compute the same critical openings phi*_k from
#: the same coordinates by different formulas; they agree to round-off, 1e-7 leaves room for a
#: root-finder in the mechanics module.
OPENING_AGREEMENT = 1e-7


# ---------------------------------------------------------------------------------- helpers
def random_polygon(rng: np.random.Generator, n: int, cg_jitter: float = 0.0) -> Part:
    """A convex polygon from n random points on/near a circle, the CG optionally displaced."""
    ang = np.sort(rng.uniform(0.0, 2 * np.pi, n))
    r = rng.uniform(0.6, 1.4, n)
    pts = np.c_[r * np.cos(ang), r * np.sin(ang)]
    hull = ConvexHull(pts)
    v = pts[hull.vertices]  # counterclockwise in 2-D
    if cg_jitter == 0.0:
        return Part.create(v, name="random")
    centroid = Part.create(v).cg
    for _ in range(50):
        cg = centroid + rng.normal(scale=cg_jitter, size=2)
        try:
            return Part.create(v, cg=cg, name="random-cg")
        except InputError:
            continue
    return Part.create(v, name="random")


def mirror_map(part: Part, mir: Part) -> dict[int, int]:
    """Edge i of ``part`` -> the edge of its mirror image along the reflected segment."""
    out = {}
    for e in part.edges:
        a, b = e.start * [-1, 1], e.end * [-1, 1]
        for f in mir.edges:
            if np.allclose(f.start, b) and np.allclose(f.end, a):
                out[e.index] = f.index
    assert len(out) == len(part.edges)
    return out


def lemma9_reference(part: Part, edge: int, palm: str, sliding_transfer: bool = True,
                     min_opening: float = 0.0) -> tuple[TI, ...]:
    """Lemma 9 re-derived independently, for parts whose edges are ALL stable.

    Resting on edge e_0 on the left palm (palm horizontal, e_0 pointing +x), the right palm at
    opening phi has outward normal (sin phi, cos phi); it is perpendicular to v_k - cg when
    phi*_k = pi - psi_k, psi_k the ccw angle of v_k - cg from -y. Vertices v_1, v_2, ... in the
    open right half plane (psi < pi) give decreasing phi*_k; a cw tilt at phi in
    (phi*_{k+1}, phi*_k) lands on e_k (phi*_0 = pi: the sliding transfer; phi*_{K+1} = 0).
    The right palm is the mirror image.
    """
    if palm == "right":
        mir = part.mirrored()
        mp = mirror_map(part, mir)
        back = {v: k for k, v in mp.items()}
        return tuple(TI(t.lo, t.hi, back[t.to_edge], "left", t.sliding_transfer)
                     for t in lemma9_reference(mir, mp[edge], "left", sliding_transfer,
                                               min_opening))
    m = len(part.edges)
    d = part.edges[edge].direction
    rot = np.array([[d[0], d[1]], [-d[1], d[0]]])
    crit = []
    k = (edge + 1) % m
    while k != edge:
        w = rot @ (part.edges[k].start - part.cg)
        if w[0] <= 0:
            break
        psi = (math.atan2(w[1], w[0]) + math.pi / 2) % (2 * math.pi)
        crit.append((math.pi - psi, k))
        k = (k + 1) % m
    pieces = []
    hi, target = math.pi, edge
    for phi_k, kk in crit:
        pieces.append((phi_k, hi, target))
        hi, target = phi_k, kk
    pieces.append((0.0, hi, target))
    out = []
    for lo, hi, t in pieces:
        if t == edge and not sliding_transfer:
            continue
        lo = max(lo, min_opening)
        if hi > lo:
            out.append(TI(lo, hi, t, "right", t == edge))
    return tuple(sorted(out))


def arcs_of(g) -> dict[tuple[Node, Node], tuple[tuple[float, float], ...]]:
    return {(a.source, a.target): a.openings for a in g.arcs}


def strongly_connected(g) -> bool:
    return nx.is_strongly_connected(g.digraph)


# ---------------------------------------------------------------------------------- pure logic
def test_merge_intervals_joins_touching_and_sorts():
    assert merge_intervals([(1.0, 2.0), (0.5, 1.0 - 1e-12), (2.5, 3.0)]) == ((0.5, 2.0),
                                                                              (2.5, 3.0))
    assert merge_intervals([(0.0, 1.0), (0.2, 0.5)]) == ((0.0, 1.0),)
    assert merge_intervals([(1.0, 1.0)]) == ()  # empty intervals vanish


def test_graph_logic_with_fake_intervals(monkeypatch):
    """Adjacent intervals with one target merge; unstable targets are dropped; SCCs by nx."""
    square = builtin_part("square")

    def fake(part, edge, palm, sliding, min_opening, method="model"):
        other = "right" if palm == "left" else "left"
        step = 1 if palm == "left" else -1
        return (TI(0.1, 0.5, (edge + step) % 4, other, False),
                TI(0.5, 1.0, (edge + step) % 4, other, False),   # adjacent: merged
                TI(1.0, 1.5, 99, other, False),                  # not a state: dropped
                TI(2.0, 3.0, (edge + 2) % 4, other, False))

    monkeypatch.setattr(G, "_tilt_intervals", fake)
    monkeypatch.setattr(G, "_mu_annotation", lambda p, e, pa, mu: (0.25, None if mu is None
                                                                   else mu < 0.25))
    g = transition_graph(square, mu=0.1)
    a = g.arc(Node(0, "left"), Node(1, "right"))
    assert a is not None and a.openings == ((0.1, 1.0),) and a.tilt == "cw"
    assert g.arc(Node(1, "right"), Node(0, "left")).tilt == "ccw"
    assert len(g.arcs) == 16
    assert all(n.frictionally_unstable is True and n.mu_crit == 0.25 for n in g.nodes)
    assert g.orientable == nx.is_strongly_connected(g.digraph)


# ---------------------------------------------------------------------------------- Fig. 7.7
def test_fig_7_7_triangle_three_pairs_without_sliding_transfers():
    """Hand-derived: from (e_i, left) only v_{i+1} is right of the CG (the apex v_{i+2} lies
    straight above it), so a cw tilt can only reach e_{i+1}; the graph is three 2-cliques."""
    g = transition_graph(builtin_part("triangle"), sliding_transfer=False)
    comps = {frozenset(str(n) for n in c) for c in g.components}
    assert comps == {frozenset({"0:left", "1:right"}), frozenset({"1:left", "2:right"}),
                     frozenset({"2:left", "0:right"})}
    assert not g.orientable
    # each pair is a 2-clique: arcs both ways, opening interval (0, 2 pi / 3)
    for i in range(3):
        fwd = g.arc(Node(i, "left"), Node((i + 1) % 3, "right"))
        back = g.arc(Node((i + 1) % 3, "right"), Node(i, "left"))
        assert fwd is not None and back is not None
        assert fwd.openings[0][1] == pytest.approx(2 * math.pi / 3, abs=1e-9)


def test_fig_7_7_triangle_strongly_connected_with_sliding_transfers():
    g = transition_graph(builtin_part("triangle"), sliding_transfer=True)
    assert g.orientable and len(g.components) == 1 and len(g.components[0]) == 6
    slide = g.arc(Node(0, "left"), Node(0, "right"))
    assert slide is not None and slide.sliding_transfer
    assert slide.openings[-1][0] == pytest.approx(2 * math.pi / 3, abs=1e-9)


# ---------------------------------------------------------------------------------- Lemma 9 arcs
@pytest.mark.parametrize("method", ["lemma9", "model"])
@pytest.mark.parametrize("name", ["square", "rectangle-3x2", "hexagon", "triangle"])
def test_builtin_arcs_match_lemma9_reference(name, method):
    """Symmetric built-ins: the thesis's Lemma 9 and the energy model agree with our reference."""
    part = builtin_part(name)
    for sliding in (True, False):
        g = transition_graph(part, sliding_transfer=sliding, method=method)
        want: dict = {}
        for s in g.states:
            for iv in lemma9_reference(part, s.edge, s.palm, sliding):
                want.setdefault((s, Node(iv.to_edge, iv.to_palm)), []).append((iv.lo, iv.hi))
        got = arcs_of(g)
        assert set(got) == set(want)
        for key, ivs in want.items():
            ref = merge_intervals(ivs)
            assert len(got[key]) == len(ref)
            for (a, b), (c, d) in zip(got[key], ref, strict=True):
                assert a == pytest.approx(c, abs=OPENING_AGREEMENT)
                assert b == pytest.approx(d, abs=OPENING_AGREEMENT)


def test_rectangle_hand_derived_openings():
    """3 x 2 rectangle on its long edge 0, CG (1.5, 1): v_1 - cg = (1.5, -1) lies atan(1.5) ccw
    of -y, so phi*_1 = pi - atan(1.5) = pi/2 + atan(2/3); v_2 - cg = (1.5, 1) gives
    phi*_2 = pi/2 - atan(2/3); v_3 - cg = (-1.5, 1) is left of the CG (no phi*_3)."""
    g = transition_graph(builtin_part("rectangle-3x2"), sliding_transfer=True)
    p1, p2 = math.pi / 2 + math.atan(2 / 3), math.pi / 2 - math.atan(2 / 3)
    a01 = g.arc(Node(0, "left"), Node(1, "right")).openings
    a02 = g.arc(Node(0, "left"), Node(2, "right")).openings
    a00 = g.arc(Node(0, "left"), Node(0, "right")).openings
    assert np.allclose(a01, [(p2, p1)], atol=OPENING_AGREEMENT)
    assert np.allclose(a02, [(0.0, p2)], atol=OPENING_AGREEMENT)
    assert np.allclose(a00, [(p1, math.pi)], atol=OPENING_AGREEMENT)
    assert g.arc(Node(0, "left"), Node(3, "right")) is None


def test_random_all_stable_polygons_match_lemma9_reference():
    """Two derivations of Lemma 9 (ours above, the mechanics module's C_P ray test) agree."""
    rng = np.random.default_rng(7)
    checked = 0
    while checked < 6:
        part = random_polygon(rng, int(rng.integers(4, 9)))
        if not all(e.stable for e in part.edges):
            continue
        checked += 1
        g = transition_graph(part, sliding_transfer=False, method="lemma9")
        got = arcs_of(g)
        for s in g.states:
            targets = {Node(iv.to_edge, iv.to_palm)
                       for iv in lemma9_reference(part, s.edge, s.palm, False)}
            assert {t for (a, t) in got if a == s} == targets


def _executor_disagreements(part, sliding):
    """Arcs of the model graph whose tilt, at the midpoint of the arc's widest interval, ends
    elsewhere in the step-by-step executor (an independent code path)."""
    from quasistatic.palms.plan import beta_max
    from quasistatic.palms.simulate import execute

    bad = []
    g = transition_graph(part, sliding_transfer=sliding, method="model")
    for a in g.arcs:
        lo, hi = max(a.openings, key=lambda iv: iv[1] - iv[0])
        if hi - lo < 0.05:
            continue  # too narrow for the executor's 0.01 rad increments
        phi = 0.5 * (lo + hi)
        b = beta_max(phi) * (1 if a.source.palm == "left" else -1)
        res = execute(part, a.source.edge, a.source.palm, [(phi, b), (phi, -b)],
                      sliding_transfer=sliding)
        if tuple(res.final) != (a.target.edge, a.target.palm):
            bad.append((a, phi, res.visited))
    return bad


@pytest.mark.parametrize("name", ["square", "rectangle-3x2", "triangle"])
def test_model_arcs_agree_with_the_executor_builtin(name):
    for sliding in (True, False):
        assert _executor_disagreements(builtin_part(name), sliding) == []


def test_model_arcs_agree_with_the_executor_random():
    """Random polygons (these two exposed a disagreement, fixed in the mechanics module)."""
    rng = np.random.default_rng(21)
    bad = []
    for k in range(2):
        part = random_polygon(rng, int(rng.integers(4, 7)), cg_jitter=0.2 * (k % 2))
        for sliding in (True, False):
            bad += _executor_disagreements(part, sliding)
    assert bad == []


def test_no_sliding_transfer_arcs_or_slivers_without_sliding_transfers():
    for part in _random_parts(seed=8, count=2):
        g = transition_graph(part, sliding_transfer=False, method="model")
        assert all(not a.sliding_transfer for a in g.arcs)
        assert all(hi - lo >= G.MIN_INTERVAL_WIDTH for a in g.arcs for lo, hi in a.openings)


# ---------------------------------------------------------------------------------- theorems
def test_premise_predicates_hand_cases():
    tri, sq, hexa = builtin_part("triangle"), builtin_part("square"), builtin_part("hexagon")
    assert relative_angle(sq, 0, 2) == pytest.approx(math.pi)
    assert relative_angle(tri, 0, 2) == pytest.approx(4 * math.pi / 3)
    assert not theorem12_condition2(tri)       # "a triangle ... not Condition 2"
    assert theorem12_premise(tri, sliding_transfer=True)
    assert theorem12_condition2(sq) and theorem12_condition2(hexa)
    assert theorem14_premise(tri, sliding_transfer=True)
    assert not theorem14_premise(tri, sliding_transfer=False)
    # the triangle's apex is straight above the CG: e_{i+2}'s arc does not reach the open right
    # half plane, so Thm. 15 does not apply either (and the graph is indeed disconnected)
    assert not theorem15_premise(tri, sliding_transfer=False)
    assert theorem15_premise(sq, sliding_transfer=False)


def test_subpolygon_of_a_chamfered_square():
    """A unit square with one corner cut by a steep unstable chamfer: P' is the square again."""
    part = Part.create([[0, 0], [1, 0], [1, 0.7], [0.98, 1], [0, 1]])
    assert [e.stable for e in part.edges] == [True, True, False, True, True]
    sub = subpolygon(part)
    assert sub.bounded and sub.edges == (0, 1, 3, 4)
    assert np.allclose(sub.vertices, [[0, 0], [1, 0], [1, 1], [0, 1]])
    assert corollary13_premise(part, sliding_transfer=False)
    g = transition_graph(part, sliding_transfer=False)
    assert g.orientable


def test_subpolygon_unbounded_with_two_stable_edges():
    # a thin slab: two stable edges, nearly parallel, their lines never close the subpolygon
    part = Part.create([[0, 0], [6, 0], [6.2, 0.4], [0.2, 0.6]])
    sub = subpolygon(part)
    assert len(part.stable_edges) < 3 and not sub.bounded
    assert not corollary13_premise(part, sliding_transfer=True)


def _random_parts(seed: int, count: int):
    rng = np.random.default_rng(seed)
    for k in range(count):
        n = int(rng.integers(3, 10))
        yield random_polygon(rng, n, cg_jitter=0.0 if k % 2 == 0 else 0.25)


def _check_theorems(parts, method: str) -> dict[str, int]:
    held = {"12": 0, "13": 0, "14": 0, "15": 0}
    for part in parts:
        for sliding in (True, False):
            g = transition_graph(part, sliding_transfer=sliding, method=method)
            assert g.orientable == strongly_connected(g)
            checks = {
                "12": theorem12_premise(part, sliding_transfer=sliding),
                "13": corollary13_premise(part, sliding_transfer=sliding),
                "14": theorem14_premise(part, sliding_transfer=sliding),
                "15": theorem15_premise(part, sliding_transfer=sliding),
            }
            for name, ok in checks.items():
                if ok:
                    held[name] += 1
                    assert g.orientable, (name, part.vertices.tolist(), part.cg.tolist(), sliding)
    return held


def test_orientability_theorems_on_random_polygons_lemma9():
    """Where a premise of Thm. 12, 14, 15 or Cor. 13 holds, G (Lemma 9 outcomes) must be
    strongly connected: 40 seeded polygons, half with a displaced CG (unstable edges)."""
    held = _check_theorems(_random_parts(seed=12, count=40), "lemma9")
    # the test is not vacuous: every premise held on several polygons
    assert all(v >= 3 for v in held.values()), held


def test_orientability_theorems_on_random_polygons_model():
    """The same with the energy model's outcomes (fewer polygons: the model route is slower;
    notes/graph-and-plans.md reports 20 more, no violation)."""
    held = _check_theorems(_random_parts(seed=13, count=3), "model")
    assert held["14"] == 3 and sum(held.values()) >= 5, held


def test_theorem12_path_length_bound():
    """Thm. 12/14: with sliding transfers, shortest plans have at most N (all stable) arcs."""
    for part in _random_parts(seed=3, count=10):
        g = transition_graph(part, sliding_transfer=True, method="lemma9")
        lengths = dict(nx.all_pairs_shortest_path_length(g.digraph))
        longest = max(max(d.values()) for d in lengths.values())
        if all(e.stable for e in part.edges):
            assert longest <= len(part.edges)
        assert longest <= 2 * len(part.stable_edges)


# ---------------------------------------------------------------------------------- symmetry
def test_mirror_image_graph():
    """Mirroring swaps the palms and the tilt senses and keeps every opening interval."""
    cases = [(p, "lemma9") for p in _random_parts(seed=5, count=6)]
    cases += [(next(iter(_random_parts(seed=6, count=1))), "model"),
              (builtin_part("rectangle-3x2"), "model")]
    for part, method in cases:
        mir = part.mirrored()
        mp = mirror_map(part, mir)
        swap = {"left": "right", "right": "left"}
        for sliding in (True, False):
            g = transition_graph(part, sliding_transfer=sliding, method=method)
            h = transition_graph(mir, sliding_transfer=sliding, method=method)
            ga = arcs_of(g)
            ha = arcs_of(h)
            assert len(ga) == len(ha)
            for (s, t), ivs in ga.items():
                key = (Node(mp[s.edge], swap[s.palm]), Node(mp[t.edge], swap[t.palm]))
                assert key in ha
                assert np.allclose(ha[key], ivs, atol=OPENING_AGREEMENT)
            assert g.orientable == h.orientable


def test_rigid_motion_and_scale_invariance():
    part = builtin_part("rectangle-3x2")
    moved = part.transformed(angle=0.7, offset=(3.0, -2.0), scale=2.5)
    for sliding in (True, False):
        a = arcs_of(transition_graph(part, sliding_transfer=sliding))
        b = arcs_of(transition_graph(moved, sliding_transfer=sliding))
        assert set(a) == set(b)
        for k in a:
            assert np.allclose(a[k], b[k], atol=OPENING_AGREEMENT)


# ---------------------------------------------------------------------------------- options
def test_min_opening_cuts_intervals():
    part = builtin_part("rectangle-3x2")
    g = transition_graph(part, min_opening=0.5)
    assert all(lo >= 0.5 - 1e-12 for a in g.arcs for lo, _ in a.openings)
    # with the widest possible minimum (the flat cone) only sliding transfers can remain
    flat = transition_graph(part, min_opening=math.pi, sliding_transfer=False)
    assert flat.arcs == () and not flat.orientable


def test_mu_annotations_follow_mu_crit_module():
    from quasistatic.mu_crit import frictionally_unstable, mu_crit

    part = builtin_part("rectangle-3x2")
    g0 = transition_graph(part)
    assert all(n.frictionally_unstable is None for n in g0.nodes)
    g = transition_graph(part, mu=0.5)
    for n in g.nodes:
        crit = mu_crit(part, n.node.edge, n.node.palm)
        assert n.mu_crit == (None if crit is None else pytest.approx(crit))
        assert n.frictionally_unstable == frictionally_unstable(part, n.node.edge,
                                                                n.node.palm, 0.5)


def test_to_dict_is_exactly_the_contract():
    g = transition_graph(builtin_part("square"), mu=0.3)
    doc = json.loads(json.dumps(g.to_dict()))
    assert set(doc) == {"nodes", "arcs", "components", "orientable"}
    assert set(doc["nodes"][0]) == {"edge", "palm", "mu_crit", "frictionally_unstable"}
    assert set(doc["arcs"][0]) == {"from", "to", "tilt", "openings"}
    assert set(doc["arcs"][0]["from"]) == {"edge", "palm"}
    assert all(len(iv) == 2 for a in doc["arcs"] for iv in a["openings"])
    assert set(doc["components"][0][0]) == {"edge", "palm"}
    assert isinstance(doc["orientable"], bool)


@pytest.mark.parametrize("kwargs", [{"min_opening": -0.1}, {"min_opening": 4.0},
                                    {"min_opening": float("nan")}, {"min_opening": "1"},
                                    {"mu": -1.0}, {"mu": float("inf")}, {"mu": True}])
def test_bad_options_raise_input_error(kwargs):
    with pytest.raises(InputError):
        transition_graph(builtin_part("square"), **kwargs)


def test_bad_part_raises_input_error():
    with pytest.raises(InputError):
        transition_graph("square")  # type: ignore[arg-type]


# ---------------------------------------------------------------------------------- properties
@settings(deadline=None, max_examples=15)
@given(seed=st.integers(0, 10_000), n=st.integers(3, 12), jitter=st.sampled_from([0.0, 0.2]),
       sliding=st.booleans(), phi_min=st.sampled_from([0.0, 0.3, 1.2]))
def test_arcs_partition_the_allowed_openings(seed, n, jitter, sliding, phi_min):
    """From one state, the arcs' opening sets are disjoint and inside [phi_min, pi]; every arc
    has the tilt sense of its palm; the SCCs partition the states."""
    part = random_polygon(np.random.default_rng(seed), n, cg_jitter=jitter)
    g = transition_graph(part, sliding_transfer=sliding, min_opening=phi_min)
    for s in g.states:
        ivs = sorted(iv for a in g.arcs_from(s) for iv in a.openings)
        for (_, hi), (lo2, _) in zip(ivs, ivs[1:], strict=False):
            assert hi <= lo2 + G.OPENING_MERGE_TOL
        assert all(phi_min - 1e-12 <= lo < hi <= math.pi + 1e-12 for lo, hi in ivs)
        for a in g.arcs_from(s):
            assert a.tilt == ("cw" if s.palm == "left" else "ccw")
            assert sliding or not a.sliding_transfer
    assert sorted(n for c in g.components for n in c) == sorted(g.states)


OVERSHOOT_PENTAGON = {"name": "overshoot-pentagon",
                      "vertices": [[1.17, 0.625], [0.841, 0.993], [0.329, 0.765],
                                   [-0.231, -0.808], [0.002, -0.945]], "cg": [0.551, 0.364]}


def test_lemma9_differences_two_routes():
    """Every listed difference is one: at its midpoint Lemma 9's outcome is the ``lemma9``
    target and the model's tilt the ``model`` target (None: no arc). The overshoot pentagon
    (notes/cone-manipulator.md, sec. 7) differs from 0:left at phi = 2.5 (Lemma 9: 1:right,
    model: 2:right); the built-ins have no difference."""
    from quasistatic.palms.graph import lemma9_differences
    from quasistatic.palms.tilt import lemma9_outcome, tilt_outcome
    from quasistatic.part import part_from_dict

    part = part_from_dict(OVERSHOOT_PENTAGON)
    for sliding in (True, False):
        diffs = lemma9_differences(part, sliding_transfer=sliding)
        assert diffs
        for d in diffs:
            x = 0.5 * (d.lo + d.hi)
            lem = lemma9_outcome(part, d.source.edge, d.source.palm, x, sliding)
            mod = tilt_outcome(part, d.source.edge, d.source.palm, x, sliding)
            for want, o in ((d.lemma9, lem), (d.model, mod)):
                got = (None if o.kind in ("blocked", "balanced") or o.to == (d.source.edge,
                                                                              d.source.palm)
                       else Node(*o.to))
                assert got == want
            assert d.lemma9 != d.model
    hit = [d for d in lemma9_differences(part) if d.source == Node(0, "left")
           and d.lo < 2.5 < d.hi]
    assert hit and hit[0].lemma9 == Node(1, "right") and hit[0].model == Node(2, "right")
    doc = hit[0].to_dict()
    assert set(doc) == {"from", "opening", "lemma9", "model"} and len(doc["opening"]) == 2
    for name in ("square", "triangle", "hexagon", "rectangle-3x2"):
        assert lemma9_differences(builtin_part(name)) == ()
    g = transition_graph(part, compare=True, annotate=False)
    assert g.lemma9_differences == lemma9_differences(part)
    assert "lemma9_differences" in g.to_dict()
    assert "lemma9_differences" not in transition_graph(part, annotate=False).to_dict()


def test_default_graph_is_the_exact_model_graph():
    """The default arcs are the model's (method "exact"): on the overshoot pentagon they equal
    the probing route's arcs within its accuracy, and differ from Lemma 9's."""
    from quasistatic.part import part_from_dict

    part = part_from_dict(OVERSHOOT_PENTAGON)
    g = transition_graph(part, annotate=False)
    assert g.method == "exact"
    probe = transition_graph(part, method="model", annotate=False)
    assert {(a.source, a.target) for a in g.arcs} >= {(a.source, a.target) for a in probe.arcs}
    for a in probe.arcs:
        b = g.arc(a.source, a.target)
        for lo, hi in a.openings:
            assert any(c - 2e-7 <= lo and hi <= d + 2e-7 for c, d in b.openings)
    lem = transition_graph(part, method="lemma9", annotate=False)
    assert g.arc(Node(0, "left"), Node(2, "right")) != lem.arc(Node(0, "left"), Node(2, "right"))


# ---------------------------------------------------------------------- components, digraph
def _random_digraph(rng: np.random.Generator, n: int, p: float) -> tuple[list[int], list]:
    nodes = [int(i) for i in rng.permutation(n)]
    arcs = [(u, v) for u in range(n) for v in range(n) if rng.random() < p]
    return nodes, arcs


@pytest.mark.parametrize("seed", range(40))
def test_components_agree_with_networkx_on_random_digraphs(seed):
    """Two independent routes: the graph's own Tarjan and networkx, on seeded random digraphs
    (self-loops, isolated nodes, sparse chains and dense tangles)."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 30))
    nodes, arcs = _random_digraph(rng, n, float(rng.choice([0.02, 0.08, 0.2, 0.5])))
    ours = G._strongly_connected_components(nodes, arcs)
    dg = nx.DiGraph()
    dg.add_nodes_from(nodes)
    dg.add_edges_from(arcs)
    theirs = list(nx.strongly_connected_components(dg))
    assert sorted(map(sorted, ours)) == sorted(map(sorted, theirs))
    assert sum(map(len, ours)) == n  # a partition of the nodes


def test_components_of_degenerate_digraphs():
    assert G._strongly_connected_components([], []) == []
    assert G._strongly_connected_components(["a"], [("a", "a")]) == [{"a"}]
    ring = list(range(500))  # one long cycle: no recursion limit
    assert G._strongly_connected_components(ring, [(i, (i + 1) % 500) for i in ring]) == [
        set(ring)]
    with pytest.raises(InputError, match="arcs"):
        G._strongly_connected_components([1], [(1, 2)])


@pytest.mark.parametrize("name", ["square", "rectangle-3x2", "triangle", "hexagon"])
def test_digraph_is_the_graph(name):
    """The networkx view (built on first use) has the states and the arcs, each with its
    GraphArc; its components are the graph's."""
    g = transition_graph(builtin_part(name))
    assert list(g.digraph.nodes) == list(g.states)
    assert [(u, v, d["arc"]) for u, v, d in g.digraph.edges(data=True)] == [
        (a.source, a.target, a) for a in g.arcs]
    assert {frozenset(c) for c in nx.strongly_connected_components(g.digraph)} == {
        frozenset(c) for c in g.components}
    assert g.digraph is g.digraph  # built once
    assert all(g.has_node(s) for s in g.states) and not g.has_node(Node(99, "left"))
    assert g.arc(Node(99, "left"), g.states[0]) is None
    assert all(g.arc(a.source, a.target) is a for a in g.arcs)

"""Reorientation plans: BFS over the graph, Thm. 8 instantiation, re-execution in the model."""

from __future__ import annotations

import importlib
import json
import math
from types import SimpleNamespace

import networkx as nx
import numpy as np
import pytest
from scipy.spatial import ConvexHull

from quasistatic.errors import InputError
from quasistatic.palms.graph import Node, transition_graph
from quasistatic.palms.manipulator import baseline_tilt
from quasistatic.palms.plan import (
    NARROW_MARGIN_FRACTION,
    OPENING_MARGIN,
    VALIDATION_STEP,
    beta_max,
    candidate_openings,
    parse_state,
    plan,
)
from quasistatic.palms.simulate import execute
from quasistatic.part import Part, builtin_part

# the module (the package attribute ``quasistatic.palms.plan`` is the function of that name)
P = importlib.import_module("quasistatic.palms.plan")

#: Control points are computed from phi by one subtraction and a halving; a step is a pure tilt
#: or a fixed-theta squeeze if its slope matches to round-off.
SLOPE_TOL = 1e-9


def random_polygon(rng: np.random.Generator, n: int, cg_jitter: float = 0.0) -> Part:
    ang = np.sort(rng.uniform(0.0, 2 * np.pi, n))
    r = rng.uniform(0.6, 1.4, n)
    pts = np.c_[r * np.cos(ang), r * np.sin(ang)]
    v = pts[ConvexHull(pts).vertices]
    if cg_jitter:
        c = Part.create(v).cg
        for _ in range(50):
            try:
                return Part.create(v, cg=c + rng.normal(scale=cg_jitter, size=2))
            except InputError:
                pass
    return Part.create(v)


def final_node(res) -> Node:
    f = res.final
    return f if isinstance(f, Node) else Node(int(f[0]), str(f[1])) if isinstance(
        f, (tuple, list)) else Node(int(f.edge), str(f.palm))


def reexecute(part: Part, p) -> Node:
    """Run the plan's control points in the model from its start state; the final state."""
    start = p.path[0]
    return final_node(execute(part, start.edge, start.palm, controls=list(p.controls)))


def assert_pure_motions(p) -> None:
    """Every step is a pure tilt (phi fixed) or a fixed-theta squeeze (dbeta/dphi = eps/2)."""
    node_k = 0
    for s in p.steps:
        (f0, b0), (f1, b1) = s.start, s.end
        if s.motion == "tilt":
            assert f0 == f1
            node_k += 1
        else:
            assert s.motion == "squeeze"
            eps = -1.0 if p.path[node_k].palm == "left" else 1.0
            assert (b1 - b0) == pytest.approx(eps / 2 * (f1 - f0), abs=SLOPE_TOL)
    assert node_k == len(p.path) - 1
    # consecutive steps join
    for a, b in zip(p.steps, p.steps[1:], strict=False):
        assert a.end == b.start


def assert_openings_inside_with_margin(part, p, **opts) -> None:
    g = transition_graph(part, method=p.graph_method, **opts)
    tilts = [s for s in p.steps if s.motion == "tilt"]
    for k, s in enumerate(tilts):
        arc = g.arc(p.path[k], p.path[k + 1])
        phi = s.start[0]
        ok = False
        for lo, hi in arc.openings:
            ok |= lo + OPENING_MARGIN - 1e-12 <= phi <= hi - OPENING_MARGIN + 1e-12
        assert ok, (phi, arc.openings)
        # the reported margin is the distance to the nearest end of that interval
        assert s.margin == pytest.approx(max(min(phi - lo, hi - phi) for lo, hi in arc.openings
                                             if lo <= phi <= hi), abs=1e-12)
        assert s.margin >= OPENING_MARGIN - 1e-12
        # the tilt runs between the two baselines: start palm horizontal -> other palm horizontal
        sign = 1.0 if p.path[k].palm == "left" else -1.0
        assert s.start[1] == pytest.approx(sign * beta_max(phi))
        assert s.end[1] == pytest.approx(-sign * beta_max(phi))


# ---------------------------------------------------------------------------------- known plans
def test_square_one_tilt_hand_derived():
    """Square on e0, left palm: a cw tilt at phi in (pi/4, 3pi/4) lands on e1, right palm."""
    sq = builtin_part("square")
    p = plan(sq, "0:left", "1:right")
    assert p.found and p.reason is None
    assert [str(n) for n in p.path] == ["0:left", "1:right"]
    assert [s.motion for s in p.steps] == ["tilt"]
    phi = p.steps[0].start[0]
    assert math.pi / 4 + OPENING_MARGIN <= phi <= 3 * math.pi / 4 - OPENING_MARGIN
    assert p.steps[0].start == (phi, pytest.approx((math.pi - phi) / 2))
    assert reexecute(sq, p) == Node(1, "right")


def test_triangle_fig_7_7_plans():
    tri = builtin_part("triangle")
    none = plan(tri, "0:left", "0:right", sliding_transfer=False)
    assert not none.found and none.path == () and none.steps == ()
    assert none.reason.startswith("No path between 0:left and 0:right")
    assert "no sliding transfers" in none.reason
    ok = plan(tri, "0:left", "0:right", sliding_transfer=True)
    assert ok.found and len(ok.path) == 2 and reexecute(tri, ok) == Node(0, "right")
    pair = plan(tri, "0:left", "1:right", sliding_transfer=False)
    assert pair.found and reexecute(tri, pair) == Node(1, "right")


def test_start_equals_goal_and_goal_any():
    rect = builtin_part("rectangle-3x2")
    same = plan(rect, "0:left", "0:any")
    assert same.found and same.path == (Node(0, "left"),) and same.steps == ()
    anyp = plan(rect, (0, "left"), (1, None))
    assert anyp.found and anyp.path[-1].edge == 1 and len(anyp.path) == 2


def test_all_pairs_of_an_orientable_part_have_validated_plans():
    rect = builtin_part("rectangle-3x2")
    g = transition_graph(rect)
    assert g.orientable
    dist = dict(nx.all_pairs_shortest_path_length(g.digraph))
    for s in (Node(0, "left"), Node(1, "right")):  # the others follow by symmetry
        for t in g.states:
            p = plan(rect, s, t, graph=g)
            assert p.found, (s, t, p.reason)
            assert p.path[0] == s and p.path[-1] == t
            assert len(p.path) - 1 == dist[s][t]  # BFS: a shortest path
            assert_pure_motions(p)
            assert_openings_inside_with_margin(rect, p)
            if p.steps:
                assert reexecute(rect, p) == t


@pytest.mark.parametrize("sliding", [True, False])
def test_random_polygon_plans_reexecute_in_model(sliding):
    rng = np.random.default_rng(41 if sliding else 42)
    found = 0
    for k in range(6):
        part = random_polygon(rng, int(rng.integers(4, 9)), cg_jitter=0.2 if k % 2 else 0.0)
        g = transition_graph(part, sliding_transfer=sliding)
        states = g.states
        for _ in range(3):
            s = states[int(rng.integers(len(states)))]
            t = states[int(rng.integers(len(states)))]
            p = plan(part, s, t, sliding_transfer=sliding, graph=g)
            reachable = nx.has_path(g.digraph, s, t)
            if not p.found:
                assert p.reason
                # only unreachable goals, or paths the model refused, may fail
                assert not reachable or "re-execution" in p.reason
                continue
            found += 1
            assert_pure_motions(p)
            assert_openings_inside_with_margin(part, p, sliding_transfer=sliding)
            if p.steps:
                assert reexecute(part, p) == t
    assert found >= 8


def test_min_opening_respected():
    rect = builtin_part("rectangle-3x2")
    p = plan(rect, "0:left", "2:left", min_opening=0.6)
    assert p.found
    assert all(s.start[0] >= 0.6 and s.end[0] >= 0.6 for s in p.steps)
    assert reexecute(rect, p) == Node(2, "left")


def test_mirror_symmetry_of_plans():
    """The mirror image of a plan (palms swapped, tilts negated) works on the mirrored part."""
    rng = np.random.default_rng(9)
    swap = {"left": "right", "right": "left"}
    for _ in range(4):
        part = random_polygon(rng, int(rng.integers(4, 8)))
        mir = part.mirrored()
        mp = {}
        for e in part.edges:
            for f in mir.edges:
                if np.allclose(f.start, e.end * [-1, 1]) and np.allclose(f.end, e.start * [-1, 1]):
                    mp[e.index] = f.index
        g = transition_graph(part)
        s, t = g.states[0], g.states[-1]
        p = plan(part, s, t, graph=g)
        q = plan(mir, Node(mp[s.edge], swap[s.palm]), Node(mp[t.edge], swap[t.palm]))
        assert p.found == q.found and len(p.path) == len(q.path)
        if p.found and p.steps:
            controls = [(phi, -beta) for phi, beta in p.controls]
            res = execute(mir, mp[s.edge], swap[s.palm], controls=controls)
            assert final_node(res) == Node(mp[t.edge], swap[t.palm])


# ---------------------------------------------------------------------------------- inputs
@pytest.mark.parametrize("start,goal", [("7:left", "0:any"), ("-1:left", "0:any"),
                                        ("0:middle", "1:any"), ("0", "1:any"),
                                        ("a:left", "1:any"), ("0:left", "1:up"),
                                        ("0:left", "9:any"), ("0:any", "1:left"),
                                        ((0.5, "left"), "1:any"), (None, "1:any")])
def test_bad_states_raise_input_error(start, goal):
    with pytest.raises(InputError):
        plan(builtin_part("rectangle-3x2"), start, goal)


def test_unstable_start_is_input_error_unstable_goal_is_not_found():
    part = Part.create([[0, 0], [1, 0], [1, 0.7], [0.98, 1], [0, 1]])
    assert not part.edges[2].stable
    with pytest.raises(InputError, match="stable edge"):
        plan(part, "2:left", "0:any")
    p = plan(part, "0:left", "2:any")
    assert not p.found and "unstable" in p.reason


@pytest.mark.parametrize("phi", [-0.1, 3.5, float("nan")])
def test_bad_min_opening(phi):
    with pytest.raises(InputError):
        plan(builtin_part("square"), "0:left", "1:any", min_opening=phi)


def test_parse_state():
    assert parse_state(" 3:RIGHT ", "start") == (3, "right")
    assert parse_state("3:any", "goal", allow_any=True) == (3, None)
    with pytest.raises(InputError):
        parse_state("3:any", "start")


def test_to_dict_is_exactly_the_contract():
    doc = json.loads(json.dumps(plan(builtin_part("square"), "0:left", "2:any").to_dict()))
    assert set(doc) == {"found", "path", "steps", "reason"}
    assert set(doc["path"][0]) == {"edge", "palm"}
    assert set(doc["steps"][0]) == {"motion", "start", "end", "margin"}
    # one tilt to the opposite edge 2:right at the midpoint of its interval (0, pi/4)
    assert doc["steps"][0]["margin"] == pytest.approx(math.pi / 8)
    assert set(doc["steps"][0]["start"]) == {"opening", "tilt"}
    assert doc["reason"] is None
    miss = plan(builtin_part("triangle"), "0:left", "0:right", sliding_transfer=False).to_dict()
    assert miss["found"] is False and miss["path"] == [] and isinstance(miss["reason"], str)


# ---------------------------------------------------------------------------------- planner logic
def test_candidate_openings_keep_the_margin():
    """Widest margin first (the midpoint of the widest interval); intervals narrower than twice
    the plan margin are not used; a smaller margin admits them."""
    arc = SimpleNamespace(openings=((0.2, 1.0), (1.5, 1.52)))
    c = candidate_openings(arc, previous=0.1)
    assert c[0] == pytest.approx(0.6)
    assert 0.2 + OPENING_MARGIN in c and 1.0 - OPENING_MARGIN in c
    assert not [x for x in c if x > 1.4]
    small = candidate_openings(arc, margin=0.005)
    assert any(1.505 - 1e-12 <= x <= 1.515 + 1e-12 for x in small)
    assert P.opening_margin(arc, 0.6) == pytest.approx(0.4)
    assert P.opening_margin(arc, 1.2) == 0.0
    assert NARROW_MARGIN_FRACTION == 0.25


def _fake_model(part, refuse=lambda phi: False):
    """A stand-in model: a tilt follows the graph's arc at that opening unless refused (at any
    execution step)."""
    g = transition_graph(part)

    def fake_execute(p, node, controls, sliding_transfer=True, step=None):
        here = node
        visited = [node]
        for (f0, b0), (f1, b1) in zip(controls, controls[1:], strict=False):
            if f0 == f1 and b0 != b1:  # a tilt
                nxt = None
                for a in g.arcs_from(here):
                    if any(lo <= f0 < hi for lo, hi in a.openings):
                        nxt = a.target
                if nxt is None or refuse(f0):
                    nxt = Node(here.edge, here.palm)  # "stays": a failed transition
                here = nxt
                visited.append(here)
        return here, tuple(visited)

    return fake_execute


def test_planner_skips_openings_the_model_refuses(monkeypatch):
    sq = builtin_part("square")
    mid = math.pi / 2  # the first candidate for 0:left -> 1:right
    monkeypatch.setattr(P, "_execute", _fake_model(sq, refuse=lambda phi: abs(phi - mid) < 1e-9))
    monkeypatch.setattr(P, "_decompose", lambda part, node, a, b: [P.PlanStep("squeeze", a, b)])
    p = plan(sq, "0:left", "1:right")
    assert p.found and abs(p.openings[0] - mid) > 1e-6


def test_planner_never_returns_a_refused_plan(monkeypatch):
    sq = builtin_part("square")
    monkeypatch.setattr(P, "_execute", _fake_model(sq, refuse=lambda phi: True))
    monkeypatch.setattr(P, "_decompose", lambda part, node, a, b: [P.PlanStep("squeeze", a, b)])
    p = plan(sq, "0:left", "1:right")
    assert not p.found and p.steps == () and "re-execution" in p.reason


def test_tilts_through_transient_rests_are_valid(monkeypatch):
    """A tilt that passes a transient rest on its way and ends in the arc's target (as on
    nearly round parts) is a valid step: the plan is returned, its path without the rest."""
    sq = builtin_part("square")
    step_model = _fake_model(sq)

    def via_rest(part, node, controls, sliding_transfer=True, step=None):
        final, visited = step_model(part, node, controls, sliding_transfer)
        return final, (visited[0], Node(3, "left"), *visited[1:])

    monkeypatch.setattr(P, "_decompose", lambda part, node, a, b: [P.PlanStep("squeeze", a, b)])
    monkeypatch.setattr(P, "_execute", step_model)
    direct = plan(sq, "0:left", "2:left", sliding_transfer=False)
    monkeypatch.setattr(P, "_execute", via_rest)
    p = plan(sq, "0:left", "2:left", sliding_transfer=False)
    assert direct.found and p.found
    assert p.path == direct.path and p.openings == direct.openings


def test_whole_plan_revalidation(monkeypatch):
    """A plan whose tilts follow the path but whose final state is wrong is rejected."""
    sq = builtin_part("square")
    step_model = _fake_model(sq)

    def flaky(part, node, controls, sliding_transfer=True, step=None):
        final, visited = step_model(part, node, controls, sliding_transfer)
        if len(controls) > 3:  # the whole-plan replay of a multi-step plan
            return Node(3, "left"), visited
        return final, visited

    monkeypatch.setattr(P, "_execute", flaky)
    monkeypatch.setattr(P, "_decompose", lambda part, node, a, b: [P.PlanStep("squeeze", a, b)])
    p = plan(sq, "0:left", "2:left", sliding_transfer=False)
    assert not p.found and p.steps == () and "survived re-execution" in p.reason


def test_arcs_narrower_than_the_plan_margin(monkeypatch):
    """A part whose only route needs an arc narrower than twice the plan margin: found false,
    the reason names that narrowest interval; a smaller margin finds the plan (the square's arc
    0:left -> 1:right is (pi/4, 3pi/4), 1.571 rad wide)."""
    sq = builtin_part("square")
    p = plan(sq, "0:left", "1:right", margin=0.8)
    assert not p.found and "plan margin 0.8" in p.reason
    assert "0:left -> 1:right (0.785398, 2.35619)" in p.reason
    ok = plan(sq, "0:left", "1:right", margin=0.7)
    assert ok.found and ok.steps[0].margin == pytest.approx(math.pi / 4)
    with pytest.raises(InputError, match="margin"):
        plan(sq, "0:left", "1:right", margin=0.0)


def test_no_fallback_graph_is_built(monkeypatch):
    """The plan searches the exact graph only: no second (model-route) graph."""
    sq = builtin_part("square")
    built = []
    real = P.transition_graph

    def counting(part, **kw):
        built.append(kw.get("method"))
        return real(part, **kw)

    monkeypatch.setattr(P, "transition_graph", counting)
    monkeypatch.setattr(P, "_execute", _fake_model(sq, refuse=lambda phi: True))
    monkeypatch.setattr(P, "_decompose", lambda part, node, a, b: [P.PlanStep("squeeze", a, b)])
    p = plan(sq, "0:left", "1:right")
    assert not p.found and built == ["exact"] and p.graph_method == "exact"


# ------------------------------------------------------------------------------ squeeze predicate
#: A squeeze predicate for the tests: rejects closing squeezes that end below this opening (rad).
PREDICATE_MIN_END = 1.8


def _reject_low_closing(node, start, end):
    return end[0] >= start[0] or end[0] >= PREDICATE_MIN_END


def _squeezes(p):
    return [s for s in p.steps if s.motion == "squeeze"]


def test_squeeze_predicate_none_changes_nothing():
    rect = builtin_part("rectangle-3x2")
    assert plan(rect, "0:left", "3:any", accept_squeeze=None) == plan(rect, "0:left", "3:any")


def test_squeeze_predicate_sees_baseline_squeezes_and_rejecting_all_is_not_found():
    rect = builtin_part("rectangle-3x2")
    seen = []

    def reject(node, start, end):
        seen.append((node, start, end))
        return False

    p = plan(rect, "0:left", "3:any", accept_squeeze=reject)
    assert not p.found and p.steps == () and "squeeze predicate" in p.reason
    assert seen
    for node, start, end in seen:  # every squeeze offered runs along its node's baseline
        for phi, beta in (start, end):
            assert beta == pytest.approx(baseline_tilt(node.palm, phi), abs=1e-12)
    with pytest.raises(InputError, match="accept_squeeze"):
        plan(rect, "0:left", "3:any", accept_squeeze=1.0)


def test_squeeze_predicate_reroutes_plans_on_random_polygons():
    """Plans whose squeezes the predicate rejects are replaced by validated plans whose squeezes
    it accepts (other openings or another path); none returned breaks the predicate."""
    rng = np.random.default_rng(5)
    changed = 0
    for _ in range(6):
        part = random_polygon(rng, 7)
        st = part.stable_edges
        for s in st[:2]:
            for g in st[-2:]:
                p0 = plan(part, f"{s}:left", f"{g}:any")
                if not p0.found or not p0.steps:
                    continue
                p = plan(part, f"{s}:left", f"{g}:any", accept_squeeze=_reject_low_closing)
                if not p.found:
                    continue
                assert all(_reject_low_closing(None, x.start, x.end) for x in _squeezes(p))
                final, visited = P._execute(part, p.path[0], p.controls)
                assert final == p.path[-1]
                if not all(_reject_low_closing(None, x.start, x.end) for x in _squeezes(p0)):
                    changed += 1
                    assert p.openings != p0.openings or p.path != p0.path
    assert changed >= 3


@pytest.mark.parametrize("angle", [0.01 + 2.0 * math.pi * k / 36 for k in range(4)])
def test_plans_of_the_rotated_triangle_are_those_of_the_triangle(angle):
    """Rotating a part changes no plan: every plan between two states of the equilateral
    triangle, rotated, is found with the same path and reaches its goal when executed. Its
    plans squeeze through the opening pi/3 at which two edges lie flush on both palms, where the
    descent meets breakpoints of the two palms just within ANGLE_TOL of each other
    (``tests/test_energy.py``), and where the part is wedged: a plan tilting there is also
    validated at the executor's default step (``WEDGE_TOL``)."""
    tri = builtin_part("triangle")
    rot = tri.transformed(angle=angle)
    states = [f"{e}:{p}" for e in tri.stable_edges for p in ("left", "right")]
    for sliding in (True, False):
        for s in states:
            for t in states:
                if s == t:
                    continue
                ref = plan(tri, s, t, sliding_transfer=sliding)
                got = plan(rot, s, t, sliding_transfer=sliding)
                assert got.found == ref.found and got.path == ref.path
                if got.found:  # as the planner validates it, and at the default step
                    for step in (VALIDATION_STEP, 0.01):
                        res = execute(rot, got.path[0].edge, got.path[0].palm,
                                      controls=got.controls, sliding_transfer=sliding,
                                      step=step)
                        assert Node(*res.final) == got.path[-1]

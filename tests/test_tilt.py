"""Pure-tilt outcomes: Lemma 9 / Sec. 7.4 of the thesis and the frictionless model's own."""

from __future__ import annotations

import math

import numpy as np
import pytest

from quasistatic import InputError, Part, builtin_part
from quasistatic.palms.energy import descend, resting_node
from quasistatic.palms.manipulator import beta_max, resting_orientation
from quasistatic.palms.regions import tilt_range
from quasistatic.palms.simulate import execute
from quasistatic.palms.tilt import (
    circle_arcs,
    critical_openings,
    floor_stable_edge,
    lemma9_intervals,
    lemma9_openings,
    lemma9_outcome,
    tilt_intervals,
    tilt_outcome,
)
from tests.polygons import random_controls, random_part

ATAN23 = math.atan(2.0 / 3.0)


def simulate_tilt(part, edge, palm, phi, sliding_transfer=True, step=0.01):
    bm = beta_max(phi)
    s = 1.0 if palm == "left" else -1.0
    return execute(part, edge, palm, [(phi, s * bm), (phi, -s * bm)],
                   sliding_transfer=sliding_transfer, step=step)


def test_rectangle_long_edge_on_left_palm_hand_derived():
    """Rectangle 3x2, CG (1.5, 1), resting on edge 0 (long side) on the left palm, the hinge at
    vertex 1 = (3, 0). v1 - cg = (1.5, -1) is atan(1.5) ccw of straight down, so the right palm is
    perpendicular to it at phi*_1 = pi - atan(1.5) = pi/2 + atan(2/3) ~ 2.159; v2 - cg = (1.5, 1)
    gives phi*_2 = pi/2 - atan(2/3) ~ 0.983; v3 - cg = (-1.5, 1) points left of vertical (no
    critical opening in (0, pi)). Lemma 9: (0, phi*_2) -> edge 2, the opposite long side;
    (phi*_2, phi*_1) -> edge 1 (short side); (phi*_1, pi] -> edge 0 itself: sliding transfer."""
    rect = builtin_part("rectangle-3x2")
    p1, p2 = math.pi / 2 + ATAN23, math.pi / 2 - ATAN23
    assert [c.opening for c in critical_openings(rect, 0, "left")] == pytest.approx([p1, p2])
    for phi, want in ((0.3, 2), (p2 - 1e-4, 2), (p2 + 1e-4, 1), (1.5, 1), (p1 - 1e-4, 1)):
        o = tilt_outcome(rect, 0, "left", phi)
        assert o.to == (want, "right") and o.tilt == "cw" and o.kind == "transfer"
    for phi in (p1 + 1e-4, 3.0, math.pi):
        o = tilt_outcome(rect, 0, "left", phi)
        assert o.to == (0, "right") and o.sliding_transfer and o.kind == "sliding-transfer"
        b = tilt_outcome(rect, 0, "left", phi, sliding_transfer=False)
        assert b.to == (0, "left") and not b.sliding_transfer and b.kind == "blocked"
    for method in ("lemma9", "model"):
        ivs = tilt_intervals(rect, 0, "left", method=method)
        assert [(iv.to_edge, iv.to_palm) for iv in ivs] == [(2, "right"), (1, "right"),
                                                            (0, "right")]
        assert [iv.hi for iv in ivs] == pytest.approx([p2, p1, math.pi], abs=1e-8)


def test_rectangle_short_edge_on_right_palm_hand_derived():
    """Edge 1 = (3,0)->(3,2) on the right palm, hinge at vertex 1 (left end). In the frame with
    edge 1 along +x the CG-to-vertex vectors are v2: (1, -1.5), v3: (1, 1.5), v0: (-1, 1.5),
    v1: (-1, -1.5). From the right palm the ray to the other palm is at pi/2 + phi: it crosses
    v0's direction at phi = pi/2 - atan(1.5) = atan(2/3) ~ 0.588 and v1's at phi = pi/2 + atan(1.5)
    ~ 2.554: (0, 0.588) -> edge 3, (0.588, 2.554) -> edge 0, (2.554, pi] -> edge 1 (sliding)."""
    rect = builtin_part("rectangle-3x2")
    a, b = ATAN23, math.pi / 2 + math.atan(1.5)
    assert tilt_outcome(rect, 1, "right", 0.3).to == (3, "left")
    assert tilt_outcome(rect, 1, "right", 1.5).to == (0, "left")
    assert tilt_outcome(rect, 1, "right", 3.0).to == (1, "left")
    ivs = tilt_intervals(rect, 1, "right", method="model")
    assert [iv.hi for iv in ivs] == pytest.approx([a, b, math.pi], abs=1e-8)
    assert all(iv.to_palm == "left" for iv in ivs)
    assert tilt_outcome(rect, 1, "right", 1.5).tilt == "ccw"


def test_square_hand_derived_and_critical_openings():
    """Unit square, CG at the centre: the CG-to-vertex directions are 45 degrees off the edges,
    so phi*_1 = 3 pi/4 and phi*_2 = pi/4 from edge 0 on either palm. At a critical opening the part
    ends balanced on a vertex (to = None)."""
    sq = builtin_part("square")
    for palm, side, opp, nxt in (("left", "right", 2, 1), ("right", "left", 2, 3)):
        assert tilt_outcome(sq, 0, palm, 0.5).to == (opp, side)
        assert tilt_outcome(sq, 0, palm, math.pi / 2).to == (nxt, side)
        assert tilt_outcome(sq, 0, palm, 2.5).to == (0, side)
        for crit in (math.pi / 4, 3 * math.pi / 4):
            o = tilt_outcome(sq, 0, palm, crit)
            assert o.to is None and o.kind == "balanced"
            assert o.to_dict()["to"] is None
            assert tilt_outcome(sq, 0, palm, crit - 1e-6).to != tilt_outcome(
                sq, 0, palm, crit + 1e-6).to


def test_boundary_openings():
    rect = builtin_part("rectangle-3x2")
    assert tilt_outcome(rect, 0, "left", 1e-3).to == (2, "right")  # nearly closed: flips over
    o = tilt_outcome(rect, 0, "left", math.pi)  # flat floor: the limit phi -> pi-
    assert o.to == (0, "right") and o.sliding_transfer
    assert tilt_outcome(rect, 2, "right", math.pi, sliding_transfer=False).to == (2, "right")


@pytest.mark.parametrize("phi", [1e-300, 1e-12, 1e-10, 1e-8])
def test_nearly_closed_cone_is_the_limit_phi_to_zero(phi):
    """Below MIN_MODEL_OPENING the model takes the limit phi -> 0+ (at phi = 1e-10 it used to
    report the rectangle "blocked" on its start palm with sliding transfers allowed). Hand
    values: below the smallest phi*_k the ray from the CG is nearly vertical, so a part flips
    onto the edge opposite its start edge (rectangle 0 -> 2, square 0 -> 2, hexagon 0 -> 3); the
    triangle's top vertex is straight above the CG (phi*_2 = 0), so it lands on edge 1."""
    for name, want in (("rectangle-3x2", 2), ("square", 2), ("hexagon", 3), ("triangle", 1)):
        part = builtin_part(name)
        for st in (True, False):
            o = tilt_outcome(part, 0, "left", phi, sliding_transfer=st)
            assert (o.kind, o.to) == ("transfer", (want, "right")), (name, st, o)


@pytest.mark.parametrize("bad", [0.0, -1.0, math.pi + 1e-3, float("nan"), "wide"])
def test_bad_openings(bad):
    with pytest.raises(InputError, match="opening"):
        tilt_outcome(builtin_part("square"), 0, "left", bad)


def test_bad_edges_and_palms():
    sq = builtin_part("square")
    with pytest.raises(InputError, match="edge"):
        tilt_outcome(sq, 4, "left", 1.0)
    with pytest.raises(InputError, match="palm"):
        tilt_outcome(sq, 0, "top", 1.0)
    # a part with an unstable edge: CG pushed toward vertex 1, beyond edge 0's end
    part = Part.create([[0, 0], [1, 0], [2, 2]], cg=[1.2, 0.6])
    bad = [e.index for e in part.edges if not e.stable]
    assert bad
    with pytest.raises(InputError, match="stable"):
        tilt_outcome(part, bad[0], "left", 1.0)
    with pytest.raises(InputError, match="min_opening"):
        tilt_intervals(sq, 0, "left", min_opening=math.pi)
    with pytest.raises(InputError, match="method"):
        tilt_intervals(sq, 0, "left", method="guess")


def test_to_dict_is_the_contract():
    d = tilt_outcome(builtin_part("rectangle-3x2"), 0, "left", 1.5).to_dict()
    assert d == {"from": {"edge": 0, "palm": "left"}, "opening": 1.5, "tilt": "cw",
                 "to": {"edge": 1, "palm": "right"}, "sliding_transfer": False}


def test_builtins_model_equals_lemma9():
    """On the built-in parts the model's tilt intervals are exactly Lemma 9's."""
    for name in ("rectangle-3x2", "square", "triangle", "hexagon"):
        part = builtin_part(name)
        for e in part.stable_edges:
            for palm in ("left", "right"):
                for st in (True, False):
                    a = tilt_intervals(part, e, palm, sliding_transfer=st, method="model")
                    b = lemma9_intervals(part, e, palm, sliding_transfer=st)
                    assert [(x.to_edge, x.to_palm, x.kind) for x in a] == [
                        (x.to_edge, x.to_palm, x.kind) for x in b]
                    assert [x.hi for x in a] == pytest.approx([x.hi for x in b], abs=1e-8)


def test_triangle_fig_7_7():
    """Equilateral triangle: from edge i on the left palm a tilt reaches only edge i+1 on the
    right palm and (sliding transfer) edge i itself: three clique pairs without sliding."""
    tri = builtin_part("triangle")
    for e in range(3):
        targets = {(iv.to_edge, iv.to_palm) for iv in tilt_intervals(tri, e, "left")}
        assert targets == {((e + 1) % 3, "right"), (e, "right")}
        no_slide = {(iv.to_edge, iv.to_palm) for iv in tilt_intervals(
            tri, e, "left", sliding_transfer=False) if iv.kind != "blocked"}
        assert no_slide == {((e + 1) % 3, "right")}


def test_model_agrees_with_independent_execution():
    """tilt_outcome (event-driven) vs execute (fine steps, knows nothing of events or Lemma 9)."""
    rng = np.random.default_rng(31)
    checked = 0
    for _ in range(10):
        part = random_part(rng, int(rng.integers(3, 8)))
        for e in part.stable_edges:
            palm = str(rng.choice(["left", "right"]))
            phi = float(rng.uniform(0.05, 3.1))
            for st in (True, False):
                o = tilt_outcome(part, e, palm, phi, sliding_transfer=st)
                if o.kind == "balanced":
                    continue
                res = simulate_tilt(part, e, palm, phi, sliding_transfer=st)
                assert res.final == o.to
                assert (res.hinge_crossings > 0) == o.sliding_transfer
                checked += 1
    assert checked > 30


def test_interval_outcomes_match_pointwise_outcomes():
    rng = np.random.default_rng(32)
    for _ in range(4):
        part = random_part(rng, int(rng.integers(4, 8)))
        e = part.stable_edges[0]
        for palm in ("left", "right"):
            for method, point in (("model", tilt_outcome), ("lemma9", lemma9_outcome)):
                ivs = tilt_intervals(part, e, palm, min_opening=0.2, method=method)
                assert ivs[0].lo == 0.2 and ivs[-1].hi == math.pi
                for a, b in zip(ivs[:-1], ivs[1:], strict=True):
                    assert a.hi == b.lo and (a.to_edge, a.to_palm, a.kind) != (
                        b.to_edge, b.to_palm, b.kind)
                for iv in ivs:
                    mid = 0.5 * (iv.lo + iv.hi)
                    assert point(part, e, palm, mid).to == (iv.to_edge, iv.to_palm)


def test_lemma9_gap_overshoot_counterexample():
    """A pentagon (all edges stable) where Lemma 9 predicts edge 1 on the right palm at
    phi = 2.5 but the part overshoots to edge 2: when it leaves edge 0 (beta ~ -0.088) the right
    palm is still sloped, and with the left palm touching, edge 1 is stable there only for
    beta <= -0.187 (tilt_range). The executor agrees with the model."""
    part = Part.create([[1.17, 0.625], [0.841, 0.993], [0.329, 0.765], [-0.231, -0.808],
                        [0.002, -0.945]], cg=[0.551, 0.364])
    phi = 2.5
    assert lemma9_outcome(part, 0, "left", phi).to == (1, "right")
    o = tilt_outcome(part, 0, "left", phi)
    assert o.to == (2, "right") and o.lemma9_edge == 1
    leave = tilt_range(part, 0, "left", phi)[0]
    arrive = tilt_range(part, 1, "right", phi)
    assert arrive[1] < leave  # edge 1 on the right palm is not yet stable when the part leaves
    assert simulate_tilt(part, 0, "left", phi).final == (2, "right")
    # the model's partition has a run to edge 2 inside Lemma 9's edge-1 interval
    lem = [(iv.lo, iv.hi, iv.to_edge) for iv in lemma9_intervals(part, 0, "left")]
    mod = [(iv.lo, iv.hi, iv.to_edge) for iv in tilt_intervals(part, 0, "left", method="model")]
    assert any(lo < phi < hi and j == 1 for lo, hi, j in lem)
    assert any(lo < phi < hi and j == 2 for lo, hi, j in mod)


def test_mirror_symmetry_swaps_palms_and_senses():
    rng = np.random.default_rng(33)
    for _ in range(6):
        part = random_part(rng, 6)
        mirror = part.mirrored()

        def image(i, part=part, mirror=mirror):
            e = part.edges[i]
            ends = {tuple(np.round(e.start * [-1, 1], 9)), tuple(np.round(e.end * [-1, 1], 9))}
            return next(f.index for f in mirror.edges
                        if {tuple(np.round(f.start, 9)), tuple(np.round(f.end, 9))} == ends)

        for e in part.stable_edges:
            for phi in (0.3, 1.2, 2.2):
                a = tilt_outcome(part, e, "left", phi)
                b = tilt_outcome(mirror, image(e), "right", phi)
                assert a.tilt == "cw" and b.tilt == "ccw"
                if a.to is None:
                    assert b.to is None
                    continue
                assert b.to == (image(a.to_edge), "left" if a.to_palm == "right" else "right")


def test_circle_construction_colours_by_floor_descent():
    """C_P (Fig. 7.13): each edge's colour is where the part rolls on a flat floor; checked
    against energy descent at phi = pi. Arcs are contiguous and cover the hull once."""
    rng = np.random.default_rng(34)
    for _ in range(8):
        part = random_part(rng, int(rng.integers(4, 9)))
        for e in part.edges:
            th = resting_orientation(part, e.index, "left", math.pi, 0.0)
            t = descend(part, th, math.pi, 0.0)
            assert resting_node(part, t, math.pi, 0.0) == (floor_stable_edge(part, e.index), "left")
        arcs = circle_arcs(part)
        assert sorted(a.stable_edge for a in arcs) == list(part.stable_edges)
        assert sorted(i for a in arcs for i in a.edges) == list(range(len(part.edges)))
        for a in arcs:
            assert all(floor_stable_edge(part, i) == a.stable_edge for i in a.edges)


def test_sec_7_4_item_3_sliding_above_first_arc_end():
    """Lemma 9 item 3: from the left palm the sliding transfer happens for phi > phi*_1, the
    opening of the first C_P arc end counterclockwise of the start edge."""
    for name in ("rectangle-3x2", "square", "hexagon", "triangle"):
        part = builtin_part(name)
        for e in part.stable_edges:
            p1 = critical_openings(part, e, "left")[0].opening
            assert lemma9_openings(part, e, "left")[0].opening == pytest.approx(p1)
            for method in ("lemma9", "model"):
                ivs = tilt_intervals(part, e, "left", method=method)
                assert ivs[-1].kind == "sliding-transfer" and ivs[-1].lo == pytest.approx(p1)


def test_executor_edge_cases():
    rect = builtin_part("rectangle-3x2")
    one = execute(rect, 0, "left", [(1.0, 0.3)])
    assert one.visited == ((0, "left"),) and one.final == (0, "left") and one.start_stable
    # through the flat floor and back: the part keeps its palm (the executor's history decides)
    res = execute(rect, 0, "left", [(2.0, beta_max(2.0)), (math.pi, 0.0), (2.0, beta_max(2.0))])
    assert res.final == (0, "left")
    # an unstable start pose settles at once: edge 1 on the left palm with the right palm far away
    part = Part.create([[0, 0], [1, 0], [2, 2]], cg=[1.2, 0.6])
    bad = next(e.index for e in part.edges if not e.stable)
    r = execute(part, bad, "left", [(math.pi, 0.0)])
    assert not r.start_stable and r.final is not None and r.final[0] != bad
    d = r.to_dict()
    assert set(d) >= {"start", "controls", "visited", "final", "hinge_crossings"}
    for controls in ([], [(1.0, 2.0)], [(0.0, 0.0)], [(1.0,)], 5):
        with pytest.raises(InputError):
            execute(rect, 0, "left", controls)
    with pytest.raises(InputError):
        execute(rect, 0, "left", [(1.0, 0.0)], step=0.0)


def test_executor_does_not_depend_on_its_increment():
    """Random control polylines (tilts and squeezes mixed): 0.01 and 0.0025 rad increments visit
    the same nodes (events are located inside increments by bisection)."""
    rng = np.random.default_rng(35)
    for _ in range(10):
        part = random_part(rng, int(rng.integers(3, 8)), uniform=True)
        e = int(rng.choice(part.stable_edges))
        palm = str(rng.choice(["left", "right"]))
        pts = random_controls(rng)
        for st in (True, False):
            a = execute(part, e, palm, pts, sliding_transfer=st, step=0.01)
            b = execute(part, e, palm, pts, sliding_transfer=st, step=0.0025)
            assert a.visited == b.visited


def test_circle_arcs_cached_per_part_equal_the_construction():
    """circle_arcs is computed once per part and equals the construction itself."""
    from quasistatic.palms import tilt as T

    rng = np.random.default_rng(4)
    for n in (5, 8):
        part = random_part(rng, n)
        first = circle_arcs(part)
        assert circle_arcs(part) is first
        assert first == T._circle_arcs(part)
    other = Part.create([[0, 0], [2, 0], [2, 1], [0, 1]])
    assert circle_arcs(other) == T._circle_arcs(other)

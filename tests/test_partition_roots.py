"""The hop machinery of the exact partition: tables, point hops, support data and roots.

Each fast route is checked against an independent one on seeded random polygons: the per-opening
walk tables against the model's descent (``_hops``), the normal-cone support data against the
full support search (``_one_sided``), the root finder against closed-form roots, and the whole
partition against the scalar model tilt in the middle of every run of 16- and 20-gons (where
narrow runs inside one grid cell occur).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from quasistatic.palms import hops as H
from quasistatic.palms import partition as P
from quasistatic.palms.energy import _Geometry
from quasistatic.palms.partition import LOCATE_TOL, tilt_partitions
from quasistatic.palms.tilt import _model_tilt, _tilt_key
from tests.polygons import random_part

#: Round-off of the support data by angle against the support search at the breakpoint's
#: orientation: a few ulps of O(size) products.
DATA_TOL = 1e-12

#: Distance (rad) from a partition end within which an opening is not compared with the scalar
#: model: the model's flicker at a critical opening (<= 1e-7) and the root finder's tolerance.
END_PROBE = 1e-6


def _grid(k=64):
    return H._clamp((np.arange(k) + 0.5) * (math.pi / k))


@pytest.mark.parametrize("n", [3, 5, 9, 24])
def test_support_data_by_angle_equals_the_support_search(n):
    rng = np.random.default_rng(100 + n)
    part = random_part(rng, n)
    b = P._Batch(part)
    phi = rng.uniform(1e-6, math.pi - 1e-5, 500)
    codes = rng.integers(0, 2 * b.m, phi.size)
    got = P._bp_data(b, codes, phi)
    c = P._Cones(phi, np.zeros_like(phi))
    th = P._bp(b, c, codes)
    left = P._one_sided(b, c.nlx, c.nly, th)
    right = P._one_sided(b, c.nrx, c.nry, th)
    want = (th, left[1], left[2], right[1], right[2], left[3], left[4], right[3], right[4])
    assert np.abs(P._wrap(got[0] - want[0])).max() <= DATA_TOL
    for g, w in zip(got[1:5], want[1:5], strict=True):
        assert np.abs(g - w).max() <= DATA_TOL * part.size
    for g, w in zip(got[5:], want[5:], strict=True):
        assert np.array_equal(g, w)


@pytest.mark.parametrize("sliding", [True, False])
def test_tabulated_hops_equal_the_model_descent(sliding):
    """Every hop of every node at 64 openings, both tilt directions: the walk on the tables
    takes the decisions of the model's batched descent."""
    rng = np.random.default_rng(7)
    for n in (4, 7, 12, 20):
        part = random_part(rng, n)
        b = P._Batch(part)
        ph = _grid()
        m2 = 2 * b.m
        codes = np.repeat(np.arange(m2), ph.size)
        for s in (-1.0, 1.0):
            old = [a.reshape(m2, ph.size) for a in H._hops(b, codes, np.tile(ph, m2), s,
                                                              not sliding)]
            new = H._table_hops(b, ph, s, not sliding)
            # the tables leave only openings with coinciding breakpoints to the model
            extra = (new[0] == H._UNSURE) & (old[0] != H._UNSURE)
            assert not extra[:, ~new[8]].any()
            sure = ~extra
            for o, w in zip(old[:2] + old[3:5], new[:2] + new[3:5], strict=True):
                assert np.array_equal(o[sure], w[sure])
            for o, w in zip(old[5:7] + old[2:3], new[5:7] + new[2:3], strict=True):
                assert np.allclose(o, w, atol=1e-12)


def test_point_hops_equal_the_model_descent():
    rng = np.random.default_rng(8)
    for n in (5, 10, 30):
        part = random_part(rng, n)
        b = P._Batch(part)
        for s in (-1.0, 1.0):
            for forbid in (False, True):
                xs = rng.uniform(0.0, math.pi, 400)
                codes = rng.integers(0, 2 * b.m, xs.size)
                want = H._hop_keys(b, codes, xs, s, forbid)
                got = H._point_hop_keys(b, codes, xs, s, forbid)
                assert got == want


def test_roots_of_smooth_and_kinked_conditions():
    """Closed-form roots: sin(x) - c on brackets around asin(c) (smooth, Chandrupatla), and
    |x - r| - 1e-3 kinked at r (the multisection of slow brackets)."""
    rng = np.random.default_rng(9)
    c = rng.uniform(-0.9, 0.9, 50)
    root = np.arcsin(c)
    lo, hi = root - rng.uniform(1e-3, 0.02, 50), root + rng.uniform(1e-3, 0.02, 50)

    def smooth(x, idx):
        return np.sin(x) - c[idx]

    a, z = H._roots(smooth, lo, hi, smooth(lo, np.arange(50)), smooth(hi, np.arange(50)))
    assert np.all(z - a <= LOCATE_TOL) and np.all((a <= root + 1e-12) & (root - 1e-12 <= z))
    r = rng.uniform(0.1, 3.0, 20)
    lo2, hi2 = r - 0.02, r + 1e-3 * (1.0 + rng.uniform(0.0, 1.0, 20))

    def kinked(x, idx):
        return np.abs(x - r[idx]) * np.where(x > r[idx], 1.0, 40.0) - 1e-3 * (x > r[idx])

    f0, f1 = kinked(lo2, np.arange(20)), kinked(hi2, np.arange(20))
    ok = (f0 >= 0) != (f1 >= 0)
    a2, z2 = H._roots(kinked, lo2[ok], hi2[ok], f0[ok], f1[ok])
    want = r[ok] + 1e-3
    assert np.all(z2 - a2 <= LOCATE_TOL) and np.allclose(0.5 * (a2 + z2), want, atol=1e-9)


@pytest.mark.parametrize("n, seed", [(16, 21), (20, 22)])
def test_every_run_has_the_scalar_model_outcome(n, seed):
    """Every run of every stable node of a seeded 16- and 20-gon (both device modes) has the
    scalar model tilt's outcome at its midpoint: the runs narrower than the hop grid's cells
    (pi / HOP_GRID) that the conditions' roots find are the model's too."""
    rng = np.random.default_rng(seed)
    part = random_part(rng, n)
    geo = _Geometry(part)
    narrow = 0
    for sliding in (True, False):
        nodes = [(e, p) for e in part.stable_edges for p in ("left", "right")]
        P._LAST = None  # partition afresh (the cache keeps the last part)
        for (e, p), runs in tilt_partitions(part, nodes, sliding_transfer=sliding).items():
            for iv in runs:
                x = 0.5 * (iv.lo + iv.hi)
                want = _tilt_key(_model_tilt(geo, e, p, x, not sliding), p)
                assert (iv.to_edge, iv.to_palm, iv.kind) == want
                narrow += iv.hi - iv.lo < math.pi / H.HOP_GRID
    assert narrow > 0


def test_dips_flag_two_sign_changes_inside_and_not_monotone_or_far_conditions():
    """_dips on hand-made conditions over [0, 1] (ends and one-sided differences 1e-6 inside):
    (x - 0.3)(x - 0.4) changes sign twice inside (flagged, either sign); 1 + x and
    (x - 0.5)^2 + 1 keep their sign far from zero (not flagged); 0.2 - x changes sign once
    (not a dip: the roots of a sign change are found as such)."""
    h = 1e-6
    funcs = [lambda x: (x - 0.3) * (x - 0.4), lambda x: -(x - 0.3) * (x - 0.4),
             lambda x: 1.0 + x, lambda x: (x - 0.5) ** 2 + 1.0, lambda x: 0.2 - x]
    def at(x):
        return np.array([f(x) for f in funcs])

    got, t = H._dips(at(0.0), at(h), at(1.0), at(1.0 - h), np.array(1.0), np.array(h),
                     np.array(h))
    assert got.tolist() == [True, True, False, False, False]
    assert t[:2, 0] == pytest.approx([0.35, 0.35], abs=1.0 / 32)  # the dip's middle


def test_dips_flag_a_dip_next_to_a_steep_end_that_the_interpolant_rule_misses():
    """-(x - 0.1)(x - 0.3)(x + 0.05) on [0, 1] is positive on (0.1, 0.3) and negative at both
    ends. Its magnitude first rises inward from 0, so the interpolant rule (the magnitude
    falling inward from both ends) does not apply; the steep tangent at 1 reaches zero inside,
    and the interval is flagged, to be read where that tangent reaches zero."""
    h = 1e-6
    f = lambda x: -(x - 0.1) * (x - 0.3) * (x + 0.05)  # noqa: E731
    assert -(f(h) - f(0.0)) / h > 0.0  # the magnitude rises inward from 0
    got, pts = H._dips(*(np.array([v]) for v in (f(0.0), f(h), f(1.0), f(1.0 - h), 1.0, h, h)))
    assert got.tolist() == [True]
    assert np.isnan(pts[0, 0]) and np.isnan(pts[0, 1])  # neither the interpolant nor end 0
    gb, mb = -f(1.0), -(f(1.0) - f(1.0 - h)) / h
    assert pts[0, 2] == pytest.approx(1.0 - gb / mb, abs=1e-6)


def _ellipse_ngons(seed: int, count: int, sizes: list[int] | None = None) -> list:
    """The random N-gons of ``examples/dense_check.py`` (``random_ngon`` of
    ``examples/bench_graph.py``: N points on an ellipse with axes 1 and 1..2, the CG displaced),
    N drawn in 5..30, or N = ``sizes[i]`` in turn for the i-th (no draw)."""
    from quasistatic import Part

    rng = np.random.default_rng(seed)
    out = []
    for i in range(count):
        n = int(rng.integers(5, 31)) if sizes is None else sizes[i % len(sizes)]
        while True:
            ang = np.sort(rng.uniform(0.0, 2 * math.pi, n))
            if np.min(np.diff(np.r_[ang, ang[0] + 2 * math.pi])) < 0.2 / n:
                continue
            pts = np.c_[rng.uniform(1.0, 2.0) * np.cos(ang), np.sin(ang)]
            try:
                part = Part.create(pts, cg=rng.uniform(-0.3, 0.3, 2), name=f"{n}-gon")
            except ValueError:
                continue
            break
        out.append(part)
    return out


@pytest.mark.parametrize("seed, index, edge, palm, lo, hi", [
    # a slope condition at a breakpoint the descent passes dips through zero and back inside
    # one cell (two sign changes): runs of 23:right and 17:right (a 29-gon)
    (11, 8, 17, "left", 1.38, 1.42),
    # a piece's middle lies past the end of a run that a four-point contact closes: 18:left
    # (a 23-gon)
    (11, 6, 21, "right", 2.73, 2.77),
    # runs checked at their middles, slivers of the model's flicker included: 10:right (a
    # 24-gon)
    (11, 9, 5, "left", 1.66, 1.69),
    # a dip inside a segment that a four-point contact ends (the condition jumps there, so the
    # cell's ends show no dip): 1:left on (2.6846, 2.6863) (a 12-gon)
    (21, 6, 3, "left", 2.68, 2.69),
    # a slope condition at the breakpoint the hop ends on dips through zero next to a cell's
    # end where it is small and steep, the interpolant of the ends too smooth to show it: runs
    # of 7:left and 8:left on (0.2356, 0.2453) (a 20-gon)
    (-7, 20, 16, "right", 0.233, 0.250),
])
def test_runs_inside_one_cell_found_on_seeded_ngons(seed, index, edge, palm, lo, hi):
    """Runs narrower than a cell of the hop grid that dense probing with the scalar model
    finds on seeded random N-gons (no sliding transfer): the partition has each of them.
    Checked at 241 openings of ``[lo, hi]``, away from the partition's ends."""
    # a negative seed: the N-gons of the benchmark's fixed sizes (examples/bench_graph.py)
    sizes = [5, 8, 12, 16, 20, 20, 25, 30] if seed < 0 else None
    part = _ellipse_ngons(abs(seed), index + 1, sizes)[index]
    seen = _window_outcomes(part, edge, palm, False, np.linspace(lo, hi, 241))
    assert len(seen) >= 2  # the window holds a run narrower than a cell and its neighbours


def _window_outcomes(part, edge: int, palm: str, sliding: bool, xs: np.ndarray,
                     min_opening: float = 0.0) -> set:
    """The outcomes of node (edge, palm)'s partition at the openings ``xs`` (those within
    END_PROBE of an end skipped), each asserted equal to the scalar model tilt's there."""
    geo = _Geometry(part)
    runs = tilt_partitions(part, [(edge, palm)], sliding_transfer=sliding,
                           min_opening=min_opening)[(edge, palm)]
    ends = np.array([iv.hi for iv in runs])
    seen = set()
    for x in xs:
        iv = runs[min(int(np.searchsorted(ends, x)), len(runs) - 1)]
        if min(x - iv.lo, iv.hi - x) < END_PROBE:
            continue
        want = _tilt_key(_model_tilt(geo, edge, palm, float(x), not sliding), palm)
        assert (iv.to_edge, iv.to_palm, iv.kind) == want, x
        seen.add(want)
    return seen


def test_a_run_inside_the_last_cell_of_a_coarse_grid_is_found(monkeypatch):
    """The cell that ends at phi = pi, where the model reads the outcome at pi - 1e-5 (a
    clamped opening, as 1e-6 rad inside pi is): the dip test's one-sided differences there are
    taken after the clamping. A seeded 20-gon (the benchmark's sizes, seed 8) from 1:right with
    sliding transfers has a run to 3:left on (3.1226, 3.1271) inside the last cell of a
    64-opening grid; checked at 201 openings of [3.118, 3.135] against the scalar model."""
    monkeypatch.setattr(H, "HOP_GRID", 64)
    part = _ellipse_ngons(8, 13, [5, 8, 12, 16, 20, 20, 25, 30])[12]
    seen = {key[:2] for key in _window_outcomes(part, 1, "right", True,
                                                 np.linspace(3.118, 3.135, 201))}
    assert (3, "left") in seen and (1, "left") in seen  # the run and its neighbours


def test_a_run_inside_a_cell_whose_chain_the_hops_do_not_follow(monkeypatch):
    """At both ends of a cell the hops do not follow the start's chain (its own hop depends on
    more than the node and the opening, and the outcome there is the model's): the cell is
    examined with the model at 1/16 of its width. A seeded 30-gon (the benchmark's sizes, seed
    15) from 1:left, minimum opening 0.5, has a run to 26:right on (0.7118, 0.7245) inside one
    cell of a 144-opening grid, between runs to 17:right; checked at 141 openings of
    [0.70, 0.735] against the scalar model."""
    monkeypatch.setattr(H, "HOP_GRID", 144)
    part = _ellipse_ngons(15, 16, [5, 8, 12, 16, 20, 20, 25, 30])[15]
    for sliding in (True, False):
        seen = {key[:2] for key in _window_outcomes(part, 1, "left", sliding,
                                                     np.linspace(0.70, 0.735, 141), 0.5)}
        assert (26, "right") in seen and (17, "right") in seen


def test_partitions_do_not_depend_on_the_hop_grid(monkeypatch):
    """The hop grid only decides where the partition looks (the cells, the points the dip test
    reads): on two seeded random 20-gons (the benchmark's sizes, seeds 7 and 8: the parts of
    the two cases above), both device modes, the partitions at grids of 64, 96 and 128 openings
    have the same outcome everywhere (``examples/grid_check.py`` at four grids on more parts;
    pieces within 1e-6 rad of an end, the model's flicker, aside). On the 96 grid the runs of
    the seed-7 part from 2:right and 3:right on (0.0503, 0.0568) are found only because the dip
    test reads the condition at every point it predicts."""
    from quasistatic.palms.partition import _Batch
    from quasistatic.palms.tilt import _overlay

    sizes = [5, 8, 12, 16, 20, 20, 25, 30]
    compared = 0
    for part in (_ellipse_ngons(7, 21, sizes)[20], _ellipse_ngons(8, 13, sizes)[12]):
        nodes = [(e, p) for e in part.stable_edges for p in ("left", "right")]
        for sliding in (True, False):
            got = []
            for grid in (128, 64, 96):
                monkeypatch.setattr(H, "HOP_GRID", grid)
                got.append(H._hop_partitions(part, _Batch(part), nodes, sliding, 0.0))
            for other in got[1:]:
                for node in nodes:
                    for lo, hi, ra, rc in _overlay(got[0][node], other[node], END_PROBE):
                        assert ((ra.to_edge, ra.to_palm, ra.kind)
                                == (rc.to_edge, rc.to_palm, rc.kind)), (sliding, node, lo, hi)
                        compared += 1
    assert compared > 1000  # many pieces of many runs


def test_lemma9_values_hand_derived_and_equal_to_lemma9_openings():
    """The 3 x 2 rectangle, hand-derived: edge i of length L with the other side H has
    phi* = pi/2 -+ atan(H / L) on either palm (the CG-to-vertex rays at +-atan(H / L) from the
    edge's direction); and the all-edge values are those of lemma9_openings, to the last bit (the
    snapped run ends and the README's printed openings depend on them)."""
    from quasistatic import builtin_part
    from quasistatic.palms.tilt import lemma9_openings, lemma9_values

    rect = builtin_part("rectangle-3x2")
    a, c = math.atan(2.0 / 3.0), math.atan(3.0 / 2.0)
    want = sorted([0.5 * math.pi - a, 0.5 * math.pi + a] * 2 + [0.5 * math.pi - c,
                                                                0.5 * math.pi + c] * 2)
    for palm in ("left", "right"):
        assert sorted(lemma9_values(rect, palm)) == pytest.approx(want, abs=1e-12)
    rng = np.random.default_rng(12)
    parts = [builtin_part(n) for n in ("square", "triangle", "hexagon", "rectangle-3x2")]
    parts += [random_part(rng, n) for n in (5, 9, 20)]
    for part in parts:
        for palm in ("left", "right"):
            got = np.sort(lemma9_values(part, palm))
            want_bits = np.sort([c.opening for e in range(len(part.edges))
                                 for c in lemma9_openings(part, e, palm)])
            assert np.array_equal(got, want_bits)


def test_outcome_keys_of_a_table_equal_the_scalar_rule():
    rng = np.random.default_rng(13)
    b = P._Batch(random_part(rng, 9))
    starts = np.array([0, 3, b.m + 2, b.m + 5])
    final = rng.integers(-1, 2 * b.m, (4, 50))
    crossed = rng.random((4, 50)) < 0.5
    want = [[H._key_of(b, int(starts[j]), int(final[j, i]), bool(crossed[j, i]))
             for i in range(50)] for j in range(4)]
    assert H._keys_of(b, starts, final, crossed) == want


@pytest.mark.parametrize("n", [3, 4, 7, 20, 60])
def test_next_breakpoint_by_bisection_equals_the_minimum_over_all(n):
    """The next breakpoint of a cone (``_next_bp_of``: bisection of the sorted edge directions,
    three candidates per palm) equals the minimum distance over all 2m breakpoints
    (``_all_bps``), bit for bit, at random cones and orientations, both directions; also at
    orientations on a breakpoint and just beside one."""
    rng = np.random.default_rng(300 + n)
    part = random_part(rng, n)
    b = P._Batch(part)
    k = 500
    phi = rng.uniform(1e-3, math.pi, k)
    beta = rng.uniform(-1.0, 1.0, k) * 0.5 * (math.pi - phi)
    c = P._Cones(phi, beta)
    bps = P._all_bps(b, c)
    on = bps[rng.integers(0, 2 * b.m, k), np.arange(k)]
    for theta in (rng.uniform(-4.0, 4.0, k), on, on + 1e-13, on - 0.5 * P.ANGLE_TOL):
        for direction in (np.ones(k), -np.ones(k), np.where(rng.random(k) < 0.5, 1.0, -1.0)):
            d = np.mod(direction * (bps - theta), P._TWO_PI)
            dm = np.where(d > P.ANGLE_TOL, d, np.inf).min(axis=0)
            want = np.where(np.isfinite(dm), theta + direction * dm, theta + direction * P._TWO_PI)
            assert np.array_equal(P._next_bp_of(b, c, theta, direction), want)


def test_unique_points_index_every_point():
    rng = np.random.default_rng(12)
    job = rng.integers(0, 5, 200)
    xs = [np.round(rng.uniform(0.0, 1.0, 200), 2) for _ in range(2)]
    px, pj, idx = H._unique_points(job, *xs)
    pairs = set(zip(pj.tolist(), px.tolist(), strict=True))
    assert len(pairs) == px.size  # no repeats
    assert pairs == {(j, v) for x in xs for j, v in zip(job.tolist(), x.tolist(), strict=True)}
    for x, i in zip(xs, idx, strict=True):
        assert np.array_equal(px[i], x) and np.array_equal(pj[i], job)


@pytest.mark.parametrize("n,sliding", [(8, True), (8, False), (13, True), (13, False)])
def test_conditions_jump_only_at_their_own_contacts(n, sliding):
    """The conditions of a hop from node n are split only at the four-point contacts of n, of
    the breakpoint c they are taken at, and (without sliding transfers) of n's edge on the
    other palm (``hops._locate_pass``): across every other contact each condition is
    continuous, while some condition of n does jump at a contact of n."""
    rng = np.random.default_rng(400 + n)
    part = random_part(rng, n)
    b = P._Batch(part)
    m2 = 2 * b.m
    forbid = not sliding
    cf, c1, c2 = H._four_point_contacts(b)
    keep = (cf > 0.1) & (cf < math.pi - 0.1)
    cf, c1, c2 = cf[keep], c1[keep], c2[keep]
    # beyond the tie tolerance of the support data (ANGLE_TOL = 1e-9 rad), inside which both
    # sides of a contact give the same values
    delta = 1e-7
    jumped = 0
    for x0, a1, a2 in zip(cf.tolist(), c1.tolist(), c2.tolist(), strict=True):
        # random (node, breakpoint) pairs, the contact's own two codes, and the nodes whose edge
        # on the other palm is one of them
        r = rng.integers(0, m2, 6)
        nodes = np.r_[rng.integers(0, m2, 6), a1, a2, (a1 + b.m) % m2, (a2 + b.m) % m2]
        codes = np.r_[r, a2, a1, r[:2]]
        for s in (-1.0, 1.0):
            for node, c in zip(nodes.tolist(), codes.tolist(), strict=True):
                own = {node, c} | ({(node + b.m) % m2} if forbid else set())
                kinds = np.arange(H._DOWN_MINUS + 1)
                nn = np.full(kinds.size, node)
                cc = np.full(kinds.size, c)
                lo = H._conditions(b, nn, cc, kinds, np.full(kinds.size, x0 - delta), s, forbid)
                hi = H._conditions(b, nn, cc, kinds, np.full(kinds.size, x0 + delta), s, forbid)
                gap = np.abs(hi - lo)
                if {a1, a2} & own:
                    jumped += int((gap > 1e-4).any())
                else:
                    # smooth: slopes of O(1) to O(10) over 2e-7 rad, jumps of O(0.1) and more
                    assert (gap <= 1e-5 * np.maximum(1.0, np.abs(lo))).all(), (x0, node, c)
    assert jumped > 0


@pytest.mark.parametrize("sliding", [True, False])
def test_conditions_are_continuous_at_other_nodes_balance_openings(sliding):
    """Lemma 9's balance opening of node e (its exit reaches the end of the tilt) splits only
    e's conditions: every condition of another node's hop is continuous across it, away from
    that node's own contacts."""
    rng = np.random.default_rng(500)
    part = random_part(rng, 9)
    b = P._Batch(part)
    m2 = 2 * b.m
    forbid = not sliding
    cf, c1, c2 = H._four_point_contacts(b)
    delta = 1e-7
    checked = 0
    for s in (-1.0, 1.0):
        bal, bal_code = H._balance_openings(b, s)
        for x0, e in zip(bal.tolist(), bal_code.tolist(), strict=True):
            if not 0.1 < x0 < math.pi - 0.1 or np.min(np.abs(cf - x0)) < 1e-5:
                continue
            for node in range(m2):
                if node == e:
                    continue
                kinds = np.arange(H._DOWN_MINUS + 1)
                cc = rng.integers(0, m2, kinds.size)
                nn = np.full(kinds.size, node)
                lo = H._conditions(b, nn, cc, kinds, np.full(kinds.size, x0 - delta), s, forbid)
                hi = H._conditions(b, nn, cc, kinds, np.full(kinds.size, x0 + delta), s, forbid)
                assert (np.abs(hi - lo) <= 1e-5 * np.maximum(1.0, np.abs(lo))).all(), (x0, e, node)
                checked += 1
    assert checked > 50


@pytest.mark.parametrize("n,sliding", [(9, True), (14, False)])
def test_hop_changes_by_roots_equal_multisection_of_the_hop(n, sliding):
    """Two routes to where a tabulated hop changes inside a grid cell: the roots of its
    conditions (``_locate_by_roots``) and the multisection of the hop itself
    (``_multisect_hops``) give the same hop everywhere in the cell except within the model's
    flicker at a critical opening (where either may report two changes 1e-7 apart)."""
    rng = np.random.default_rng(600 + n)
    part = random_part(rng, n)
    b = P._Batch(part)
    forbid = not sliding
    k = 65
    xs = np.concatenate([[0.0], (np.arange(k - 2) + 0.5) * (math.pi / (k - 2)), [math.pi]])
    walk = H._walk_tables(b, H._clamp(xs))
    for s in (-1.0, 1.0):
        table = H._HopTable(b, H._clamp(xs), s, forbid, walk)
        jobs = [job for job in table.jobs([(c, i) for c in range(2 * b.m) for i in range(k - 1)],
                                          xs.tolist())
                if job[4] != job[5] and min(job[4][0], job[5][0]) >= 0]
        assert jobs
        roots = H._locate_by_roots(b, table, walk, xs, jobs, s, forbid)
        multi = H._multisect_hops(b, jobs, s, forbid, [(j[0], j[1]) for j in jobs])
        for job in jobs:
            key = (job[0], job[1])
            ends = sorted({x for x, _ in roots[key]} | {x for x, _ in multi[key]})
            pts = [job[2], *ends, job[3]]
            for lo, hi in zip(pts[:-1], pts[1:], strict=True):
                if hi - lo <= 3 * H.FLICKER_WIDTH:
                    continue  # the model's flicker at a critical opening: either may report it
                x = 0.5 * (lo + hi)
                a = [h for c, h in roots[key] if c < x]
                z = [h for c, h in multi[key] if c < x]
                assert (a[-1] if a else job[4]) == (z[-1] if z else job[4]), (key, x)


def test_merged_cuts_equal_the_running_midpoint_rule_job_by_job():
    """The cuts of a pass, merged for all jobs at once (``hops._merged_cuts``), equal the rule
    applied to each job's sorted cuts in turn: cuts outside the cell dropped, a cut within
    FLICKER_WIDTH of the last kept one merged into their midpoint (which may bring the next
    cut within reach), duplicates included."""
    rng = np.random.default_rng(3)
    w = H.FLICKER_WIDTH
    for _ in range(200):
        n_jobs = int(rng.integers(1, 6))
        cell_a = rng.uniform(0.0, 1.0, n_jobs)
        cell_z = cell_a + rng.uniform(1e-6, 0.05, n_jobs)
        cut_j, cut_x = [], []
        for j in range(n_jobs):
            base = rng.uniform(cell_a[j] - 0.01, cell_z[j] + 0.01, int(rng.integers(0, 6)))
            # clusters of cuts a fraction of FLICKER_WIDTH apart, chains just over it, repeats
            near = [x + w * np.array([0.4, 0.8, 1.3]) for x in base[:2]]
            xs = np.concatenate([base, *near, base[:1]])
            cut_j += [j] * xs.size
            cut_x += xs.tolist()
        got_j, got_x = H._merged_cuts(np.array(cut_j, dtype=np.intp), np.array(cut_x),
                                      cell_a, cell_z)
        want_j, want_x = [], []
        for j in range(n_jobs):
            merged: list[float] = []
            for x in sorted(x for jj, x in zip(cut_j, cut_x, strict=True) if jj == j):
                if cell_a[j] < x < cell_z[j]:
                    if merged and x - merged[-1] <= w:
                        merged[-1] = 0.5 * (merged[-1] + x)
                    else:
                        merged.append(x)
            want_j += [j] * len(merged)
            want_x += merged
        assert got_j.tolist() == want_j
        assert got_x.tolist() == want_x


@pytest.mark.parametrize("grid", [80, 96])
def test_grid_clear_of_closed_forms_and_no_fallback_on_the_regular_64_gon(monkeypatch, grid):
    """The regular 64-gon's four-point contacts lie at odd multiples of pi / 64 (pi / 32 apart
    from 3 pi / 64 on), on centres of an 80- and a 96-cell grid. Hops tabulated right at a
    contact are the model's decision there, not the cells' on either side: the grid moves such
    centres off the closed-form openings, and every run then passes the model check at its
    midpoint (no node falls back to the batched model route), in both device modes."""
    from quasistatic import Part

    monkeypatch.setattr(H, "HOP_GRID", grid)
    ang = 2 * math.pi * np.arange(64) / 64
    part = Part.create(np.c_[np.cos(ang), np.sin(ang)], name="regular 64-gon")
    b = P._Batch(part)
    xs = H._hop_grid(b, 0.0)
    cf = np.concatenate([H._closed_forms(b, "left"), H._closed_forms(b, "right")])
    naive = (np.arange(grid) + 0.5) * math.pi / grid
    assert np.min(np.abs(naive[:, None] - cf[None, :])) < 1e-12  # the plain grid hits them
    assert np.min(np.abs(xs[1:-1, None] - cf[None, :])) >= H.GRID_CLEARANCE
    assert np.all(np.diff(xs) > 0.0)

    def no_fallback(*args, **kwargs):
        raise AssertionError("a node fell back to the batched model route")

    monkeypatch.setattr(H, "_partitions", no_fallback)
    geo = _Geometry(part)
    for sliding in (True, False):
        P._LAST = None
        runs = tilt_partitions(part, [(0, "left"), (0, "right")], sliding_transfer=sliding)
        for (e, p), rr in runs.items():
            for iv in rr[:: max(1, len(rr) // 12)]:  # a sample of runs against the scalar model
                want = _tilt_key(_model_tilt(geo, e, p, 0.5 * (iv.lo + iv.hi), not sliding), p)
                assert (iv.to_edge, iv.to_palm, iv.kind) == want


def test_support_vertex_taken_alone_equals_the_window_tie_rule():
    """``partition._support_at`` takes the support vertex found by angle alone where its g
    exceeds both neighbours' beyond the tie tolerance (plus a margin): the one-sided derivatives
    and vertices equal, bit for bit, those of the window tie rule (``_support_window``) at every
    direction: random ones, edge normals and directions 1e-13 to 1e-6 rad off them (ties),
    on seeded random, regular and nearly degenerate polygons (a vertex 1e-10 off an edge's
    line)."""
    from quasistatic import Part

    rng = np.random.default_rng(8)
    parts = [random_part(rng, int(rng.integers(3, 31))) for _ in range(30)]
    for n in (3, 4, 6, 17, 64):
        ang = 2 * math.pi * np.arange(n) / n
        parts.append(Part.create(np.c_[np.cos(ang), np.sin(ang)], name=f"regular {n}-gon"))
    parts.append(Part.create([[0.0, 0.0], [1.0, 0.0], [2.0, 1e-10], [1.0, 1.0]], name="flat"))
    offsets = np.array([0.0, 1e-13, -1e-13, 1e-10, -1e-10, 1e-9, -1e-9, 3e-9, -3e-9, 1e-6, -1e-6])
    alone = window = 0
    for part in parts:
        b = P._Batch(part)
        ang = np.concatenate([rng.uniform(-3 * math.pi, 3 * math.pi, 500),
                              (b.n_sorted[:, None] + offsets[None, :]).ravel(),
                              (b.n_sorted[:, None] + offsets[None, :]).ravel() + 2 * math.pi])
        got = P._support_at(b, ang)
        a = P._wrap(ang)
        ew = b.n_order_w.take(np.searchsorted(b.n_sorted, a))
        want = P._support_window(b, ew, np.cos(a), np.sin(a))
        for x, y in zip(got, want, strict=True):
            assert np.array_equal(x, y), part.name
        ux, uy = np.cos(a), np.sin(a)
        g_e = b.r0w.take(ew) * ux + b.r1w.take(ew) * uy
        g_nb = np.maximum(b.r0w.take(ew - 1) * ux + b.r1w.take(ew - 1) * uy,
                          b.r0w.take(ew + 1) * ux + b.r1w.take(ew + 1) * uy)
        by_window = g_e - g_nb <= b.tie + P._ALONE_MARGIN * b.size
        window += int(by_window.sum())
        alone += int((~by_window).sum())
    assert alone > window > 0  # both routes taken

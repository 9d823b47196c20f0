"""The exact tilt-outcome partition against the model's own tilts and the probing route."""

from __future__ import annotations

import math

import numpy as np
import pytest

from quasistatic import builtin_part
from quasistatic.palms.energy import _Geometry
from quasistatic.palms.partition import (
    LOCATE_TOL,
    batched_tilt,
    closed_form_openings,
    tilt_partition,
    tilt_partitions,
)
from quasistatic.palms.tilt import (
    BALANCE_PROBE,
    MIN_INTERVAL_WIDTH,
    _model_tilt,
    _tilt_key,
    lemma9_intervals,
    model_intervals,
    tilt_intervals,
)
from tests.polygons import random_part

#: The probing route places an end that coincides with a Lemma 9 opening at that opening when the
#: outcomes at +-BALANCE_PROBE differ, else bisects to tilt.CRITICAL_TOL (1e-9); where the model's
#: own switch is a little off the closed form (its tolerances act within ~1e-7 of it) the probe's
#: end can be off by one BALANCE_PROBE. Two of them are the tolerance on matching ends.
PROBE_MATCH_TOL = 2.0 * BALANCE_PROBE

#: Distance (rad) from an interval end at which its outcome is checked in the scalar model: above
#: the flicker of the model's tolerances at a critical opening (<= 1e-7), below any real run.
END_PROBE = 1e-6


def key(iv):
    return (iv.to_edge, iv.to_palm, iv.kind)


def scalar_key(part, edge, palm, phi, sliding):
    return _tilt_key(_model_tilt(_Geometry(part), edge, palm, phi, not sliding), palm)


def test_builtins_hand_derived_and_equal_to_lemma9():
    """Rectangle 3x2 on edge 0 (left): ends phi*_2 = pi/2 - atan(2/3), phi*_1 = pi/2 + atan(2/3)
    (hand-derived, the Lemma 9 openings); on the built-ins the model's partition is Lemma 9's."""
    rect = builtin_part("rectangle-3x2")
    ivs = tilt_partition(rect, 0, "left")
    a = math.atan(2.0 / 3.0)
    assert [iv.hi for iv in ivs] == pytest.approx([math.pi / 2 - a, math.pi / 2 + a, math.pi],
                                                  abs=1e-12)
    assert [key(iv) for iv in ivs] == [(2, "right", "transfer"), (1, "right", "transfer"),
                                       (0, "right", "sliding-transfer")]
    for name in ("square", "triangle", "hexagon", "rectangle-3x2"):
        part = builtin_part(name)
        for e in part.stable_edges:
            for palm in ("left", "right"):
                for sliding in (True, False):
                    ex = tilt_partition(part, e, palm, sliding_transfer=sliding)
                    lm = lemma9_intervals(part, e, palm, sliding_transfer=sliding)
                    assert [key(iv) for iv in ex] == [key(iv) for iv in lm]
                    assert [iv.hi for iv in ex] == pytest.approx([iv.hi for iv in lm], abs=1e-9)


def test_batched_tilt_equals_the_scalar_model_tilt():
    """The batched event-driven tilt takes the scalar tilt's decisions at every opening (seeded
    random parts, both palms, both device modes, 60 random openings each)."""
    rng = np.random.default_rng(11)
    for n in (4, 6, 9, 14):
        part = random_part(rng, n)
        for e in part.stable_edges[:3]:
            for palm in ("left", "right"):
                for sliding in (True, False):
                    phis = rng.uniform(1e-3, math.pi, 60)
                    got = batched_tilt(part, e, palm, phis, sliding_transfer=sliding)
                    want = [scalar_key(part, e, palm, float(x), sliding) for x in phis]
                    assert got == want


def _check_against_probe(part, e, palm, sliding, stats):
    ex = tilt_partition(part, e, palm, sliding_transfer=sliding)
    pr = model_intervals(part, e, palm, sliding_transfer=sliding)
    assert ex[0].lo == pr[0].lo and ex[-1].hi == pr[-1].hi == math.pi
    ends_ex = [iv.hi for iv in ex[:-1]]
    # every end of the probing route is an end of the exact route (same outcomes on both sides)
    for a, b in zip(pr[:-1], pr[1:], strict=True):
        j = int(np.argmin([abs(c - a.hi) for c in ends_ex]))
        assert abs(ends_ex[j] - a.hi) <= PROBE_MATCH_TOL
        assert key(ex[j]) == key(a) and key(ex[j + 1]) == key(b)
    # every exact interval has the model's outcome inside and next to both of its ends: where
    # the routes differ the probe stepped over a run
    for iv in ex:
        xs = [0.5 * (iv.lo + iv.hi)]
        if iv.hi - iv.lo > 4 * END_PROBE:
            xs += [iv.lo + END_PROBE, iv.hi - END_PROBE]
        for x in xs:
            if x > 1e-3:
                assert scalar_key(part, e, palm, x, sliding) == key(iv)
    # the exact partition refines the probe's: it has every end of the probe and maybe more
    assert len(ex) >= len(pr)
    stats["intervals"] += len(ex)


def test_equals_the_probing_route_on_random_polygons():
    """Two routes: the exact partition contains every end of the probing route (within
    PROBE_MATCH_TOL, same outcomes either side), and each of its intervals -- also the ones the
    probe stepped over -- has the scalar model's outcome at its midpoint and 1e-6 from its ends.
    Seeded random parts with unstable edges, every stable node, both device modes."""
    rng = np.random.default_rng(5)
    stats = {"intervals": 0}
    for n in (4, 5, 7):
        part = random_part(rng, n)
        for e in part.stable_edges:
            for palm in ("left", "right"):
                for sliding in (True, False):
                    _check_against_probe(part, e, palm, sliding, stats)
    assert stats["intervals"] > 40


def test_ends_snap_to_closed_forms_and_degenerate_limits():
    """Lemma 9 ends of the square are exactly pi/4 and 3 pi/4 (closed form, not a located
    root); a device limit above every critical opening leaves one run; min_opening is honoured;
    the method switch of tilt_intervals routes here."""
    sq = builtin_part("square")
    ivs = tilt_partition(sq, 0, "left")
    assert [iv.hi for iv in ivs[:-1]] == [pytest.approx(math.pi / 4, abs=1e-15),
                                         pytest.approx(3 * math.pi / 4, abs=1e-15)]
    assert all(c in closed_form_openings(sq, "left") for c in (ivs[0].hi, ivs[1].hi))
    one = tilt_partition(sq, 0, "left", min_opening=3.0)
    assert len(one) == 1 and one[0].lo == 3.0 and one[0].kind == "sliding-transfer"
    assert tilt_intervals(sq, 0, "left") == ivs
    assert all(iv.hi - iv.lo >= MIN_INTERVAL_WIDTH for iv in ivs)
    assert LOCATE_TOL < BALANCE_PROBE


@pytest.mark.parametrize("sliding", [True, False])
def test_symmetric_parts_partition_once_per_orbit(monkeypatch, sliding):
    """A part that a rotation about its CG maps onto itself (edge i to i + shift) has, from node
    (e + shift, P), the partition of (e, P) with every outcome edge moved by the shift: the
    partitions computed once per orbit equal the ones computed node by node."""
    import quasistatic.palms.partition as partition_module
    from quasistatic import Part
    from quasistatic.palms.partition import tilt_partitions

    ang = 2 * math.pi * np.arange(12) / 12 + 0.3
    hexagon2 = np.array([[2.0, 0.0], [1.0, 1.0], [-1.0, 1.2], [-2.0, 0.0], [-1.0, -1.0],
                         [1.0, -1.2]])  # centrally symmetric only: order 2, shift 3
    shapes = [(builtin_part(n).vertices, n) for n in ("rectangle-3x2", "square", "hexagon")]
    shapes += [(np.c_[np.cos(ang), np.sin(ang)], "regular 12-gon"), (hexagon2, "hexagon2")]
    for vertices, name in shapes:
        def fresh(vertices=vertices, name=name):
            return Part.create(vertices, name=name)  # the partitions are cached per part object

        part = fresh()
        nodes = [(e, p) for e in part.stable_edges for p in ("left", "right")]
        by_orbit = tilt_partitions(part, nodes, sliding_transfer=sliding, min_opening=0.2)
        with monkeypatch.context() as mp:
            mp.setattr(partition_module, "rotation_symmetry", lambda part: (1, 0))
            direct = tilt_partitions(fresh(), nodes, sliding_transfer=sliding, min_opening=0.2)
        for n in nodes:
            a, b = by_orbit[n], direct[n]
            assert [key(iv) for iv in a] == [key(iv) for iv in b], (name, n)
            ends = [x for iv in a for x in (iv.lo, iv.hi)]
            assert ends == pytest.approx([x for iv in b for x in (iv.lo, iv.hi)],
                                         abs=LOCATE_TOL), (name, n)


def test_partitions_and_plans_from_threads_side_by_side_agree_with_one_by_one():
    # the batch arrays (with their partitions) and the executor's geometry are kept for the last
    # part as one tuple: threads working on different parts never get each other's
    from concurrent.futures import ThreadPoolExecutor

    from quasistatic.palms.plan import plan
    from quasistatic.part import Part

    names = ["triangle", "rectangle-3x2", "hexagon", "square"]

    def fresh(name: str) -> Part:
        p = builtin_part(name)
        return Part.create(p.vertices, cg=p.cg, name=name)

    def work(name: str) -> tuple:
        part = fresh(name)
        nodes = [(e, pl) for pl in ("left", "right") for e in part.stable_edges]
        runs = tilt_partitions(part, nodes)
        e = part.stable_edges[0]
        goal = f"{part.stable_edges[-1]}:any"
        return ({n: [(iv.lo, iv.hi, iv.to_edge, iv.to_palm) for iv in r] for n, r in runs.items()},
                plan(part, f"{e}:left", goal).to_dict())

    alone = [work(n) for n in names]
    with ThreadPoolExecutor(max_workers=4) as pool:
        together = list(pool.map(work, names * 3))
    assert together == alone * 3


def test_partitions_leave_the_cyclic_garbage_collector_as_they_found_it(monkeypatch):
    """The partition pauses the cyclic collector while it runs: enabled before means enabled
    after (also when the partition raises), disabled before means disabled after."""
    import gc

    import quasistatic.palms.hops as hops_module
    from quasistatic import Part

    square = builtin_part("square")

    def fresh():
        return Part.create(square.vertices, name="square")  # partitions are cached per part

    seen = []
    real = hops_module._hop_partitions

    def spy(*args, **kwargs):
        seen.append(gc.isenabled())
        return real(*args, **kwargs)

    monkeypatch.setattr(hops_module, "_hop_partitions", spy)
    was = gc.isenabled()
    try:
        gc.enable()
        part = fresh()
        tilt_partitions(part, [(part.stable_edges[0], "left")])
        assert gc.isenabled() and seen == [False]
        gc.disable()
        part = fresh()
        tilt_partitions(part, [(part.stable_edges[0], "left")])
        assert not gc.isenabled() and seen == [False, False]
        gc.enable()

        def boom(*args, **kwargs):
            raise RuntimeError("inside the partition")

        monkeypatch.setattr(hops_module, "_hop_partitions", boom)
        part = fresh()
        with pytest.raises(RuntimeError, match="inside the partition"):
            tilt_partitions(part, [(part.stable_edges[0], "left")])
        assert gc.isenabled()
    finally:
        (gc.enable if was else gc.disable)()

"""Feasibility of quasistatic motions (eq. 2.3 / 4.1) for a part on one tilted palm.

Known answers: the hand-derived thresholds of a rectangle (stick iff tan|beta| <= mu, roll about
the downhill vertex for tan beta in (w/h, T_max(mu)] from the sympy derivation), two independent
routes (the margin LP over a class vs. the Sec. 2.4 cone containment of one postulated twist)
agreeing, frame equivariance, the degenerate CG-above-a-vertex case and mu = 0.
"""

import math

import numpy as np
import pytest

from quasistatic import Cone, InputError, Part, builtin_part, feasible_motions
from quasistatic.motions import palm_contacts, palm_gravity, twist_in_cone
from quasistatic.mu_crit import mu_crit, roll_window_function
from quasistatic.reuleaux import contact_force_cone
from tests.polygons import random_polygon

RECT = builtin_part("rectangle-3x2")

#: Distance (rad) kept from a hand-derived threshold tilt: far above the LP's MOTION_TOL.
STEP = 1e-3

#: Facet margin below which a postulated twist is on the cone's boundary, where the LP and the
#: containment routes may legitimately differ (both work at ~1e-8).
BOUNDARY_MARGIN = 1e-6


def test_flat_palm_and_small_tilts():
    assert [(m.motion, m.modes) for m in feasible_motions(RECT, 0, 0.0, 0.5).feasible] == [
        ("stick", "ff")]
    # mu = 0, flat: sticking is still feasible (both normal forces balance the weight)
    assert feasible_motions(RECT, 0, 0.0, 0.0).motions() == {"stick"}
    # mu = 0, tilted: the part slides downhill; beta > 0 -> first vertex downhill -> 'l'
    r = feasible_motions(RECT, 0, 0.1, 0.0)
    assert [(m.motion, m.modes, m.center, m.sense) for m in r.feasible] == [
        ("slide", "ll", None, None)]
    assert [m.modes for m in feasible_motions(RECT, 0, -0.1, 0.0).feasible] == ["rr"]
    assert r.classes_tested == 12


@pytest.mark.parametrize("mu", [0.3, 0.5, 1.2])
def test_stick_slide_threshold_is_arctan_mu(mu):
    # edge 0: w/h = 1.5 > mu, so the part slides (never rolls) at tan(beta) = mu
    b = math.atan(mu)
    below, above = feasible_motions(RECT, 0, b - STEP, mu), feasible_motions(RECT, 0, b + STEP, mu)
    assert below.motions() == {"stick"}
    assert above.motions() == {"slide"} and above.has("slide", "ll")
    assert feasible_motions(RECT, 0, -(b + STEP), mu).has("slide", "rr")


def test_roll_window_matches_symbolic_bounds():
    # edge 1 of the rectangle: w = 1, h = 1.5 (mu_crit 2/3); mu = 0.9 rolls about vertex 1
    w, h, rho, mu = 1.0, 1.5, RECT.radius_of_gyration, 0.9
    t_max = float(roll_window_function()(w, h, rho, mu))
    lo, hi = math.atan(w / h), math.atan(t_max)
    assert feasible_motions(RECT, 1, lo - STEP, mu).motions() == {"stick"}
    for b in (lo + STEP, 0.5 * (lo + hi), hi - STEP):
        r = feasible_motions(RECT, 1, b, mu)
        assert r.motions() == {"roll"}
        (m,) = r.feasible
        assert m.modes == "fb" and m.sense == "ccw"
        np.testing.assert_allclose(m.center, RECT.vertices[1])  # the downhill vertex, input frame
    beyond = feasible_motions(RECT, 1, hi + STEP, mu)
    assert not beyond.has("roll") and beyond.has("other", "lb")  # rolls while slipping


def test_roll_window_on_random_polygons():
    rng = np.random.default_rng(77)
    checked = 0
    for _ in range(4):
        part = random_polygon(rng, 6)
        for e in part.stable_edges:
            edge = part.edge(e)
            for palm, sign in (("right", 1.0), ("left", -1.0)):
                mc = mu_crit(part, e, palm)
                mu = 1.4 * mc
                w = edge.foot if palm == "right" else edge.length - edge.foot
                t_max = float(roll_window_function()(w, edge.height, part.radius_of_gyration, mu))
                t_max = t_max if t_max > 0 else math.inf  # bound <= 0: no upper bound
                lo, hi = math.atan(w / edge.height), math.atan(t_max)
                if hi - lo < 4 * STEP or lo > math.pi / 2 - 0.05:
                    continue
                mid = sign * min(0.5 * (lo + hi), lo + 0.1)
                r = feasible_motions(part, e, mid, mu)
                roll = "fb" if palm == "right" else "bf"
                assert r.has("roll", roll) and not r.has("slide")
                assert not feasible_motions(part, e, sign * (lo - STEP), mu).has("roll")
                checked += 1
    assert checked >= 8


def _point_class_routes(part, e, tilt, mu):
    """(LP verdict, containment verdict, margin) for stick, roll and slide classes."""
    out = []
    contacts = palm_contacts(part, e)
    F = palm_gravity(part, e, tilt)
    cg, rho = part.cg, part.radius_of_gyration
    res = feasible_motions(part, e, tilt, mu)
    for v in res.verdicts:
        c = v.mclass
        if c.kind not in ("stick", "point", "translation") or c.modes == "bb":
            continue
        cf = contact_force_cone(contacts, c.modes, mu, cg, rho)
        if c.kind == "stick":
            M, x = cf, -F
        else:
            if c.center is None:
                x = np.array([c.direction[0], c.direction[1], 0.0])
            else:
                r = (c.center - cg) / rho
                x = c.sense * np.array([r[1], -r[0], 1.0])
            M = np.column_stack([cf, F])
        cone = Cone(M)
        ok = twist_in_cone(x, cf, F) if c.kind != "stick" else bool(cone.contains(x))
        out.append((c.key, v.feasible, ok, cone.margin(x)))
    return out


def test_lp_route_agrees_with_cone_containment():
    rng = np.random.default_rng(31)
    agree = 0
    for _ in range(5):
        part = random_polygon(rng, 6)
        for e in part.stable_edges[:3]:
            for tilt in rng.uniform(-1.2, 1.2, 3):
                mu = float(rng.uniform(0.0, 1.5))
                for key, lp_ok, cone_ok, margin in _point_class_routes(part, e, tilt, mu):
                    if abs(margin) < BOUNDARY_MARGIN:
                        continue  # on the boundary: either verdict is legitimate
                    assert lp_ok == cone_ok, (key, tilt, mu, margin)
                    agree += 1
    assert agree > 100


def test_cg_above_a_vertex():
    # CG exactly above vertex 0 of edge 0 (the foot at the edge's end): zero lever arm
    part = Part.create([[0, 0], [2, 0], [2, 1], [-1, 1]], cg=[0.0, 0.5])
    assert feasible_motions(part, 0, 0.0, 0.5).motions() == {"stick"}  # roll has rate 0 there
    tipped = feasible_motions(part, 0, 0.05, 0.5)  # first vertex downhill: it tips at once
    assert tipped.has("roll", "fb") and not tipped.has("stick")
    back = feasible_motions(part, 0, -0.05, 0.5)
    assert back.motions() == {"stick"}


def test_mu_zero_never_rolls():
    for e in (0, 1):
        for tilt in np.linspace(0.05, 1.5, 8):
            r = feasible_motions(RECT, e, float(tilt), 0.0)
            assert not r.has("roll") and not r.has("stick")
            assert r.has("slide", "ll")


def test_frame_equivariance():
    moved = RECT.transformed(0.9, (3.0, -2.0), 1.7)
    for e, tilt, mu in ((1, 0.8, 0.9), (0, 0.9, 0.3), (1, 1.2, 0.9)):
        a, b = feasible_motions(RECT, e, tilt, mu), feasible_motions(moved, e, tilt, mu)
        assert [(m.motion, m.modes, m.sense) for m in a.feasible] == [
            (m.motion, m.modes, m.sense) for m in b.feasible]
        c, s = math.cos(0.9), math.sin(0.9)
        for ma, mb in zip(a.feasible, b.feasible, strict=True):
            if ma.center is None or ma.motion != "roll":
                continue
            expect = 1.7 * np.array([[c, -s], [s, c]]) @ ma.center + [3.0, -2.0]
            np.testing.assert_allclose(mb.center, expect, atol=1e-9)


def test_witness_centers_lie_on_the_sliding_normal_line():
    r = feasible_motions(RECT, 1, 1.2, 0.9)
    (m,) = [m for m in r.feasible if m.modes == "lb"]
    # edge 1 is the side x = 3 (inward normal -x); contact 0 = vertex (3, 0) slides, so the center
    # lies on its normal line y = 0, beyond the vertex (x > 3: below the palm's surface)
    assert m.center[1] == pytest.approx(0.0, abs=1e-6) and m.center[0] > 3 and m.sense == "ccw"


def test_bad_inputs():
    for mu in (-1.0, float("nan"), "0.3"):
        with pytest.raises(InputError, match="mu"):
            feasible_motions(RECT, 0, 0.1, mu)
    with pytest.raises(InputError, match=r"edge: got 4"):
        feasible_motions(RECT, 4, 0.1, 0.3)
    with pytest.raises(InputError, match="tilt"):
        feasible_motions(RECT, 0, float("inf"), 0.3)


def test_no_certified_class_is_a_solver_error_never_an_empty_answer(monkeypatch):
    # Every class's LP reported without a certified margin (as at a tilt within round-off of a
    # boundary between motions): the answer is a SolverError naming the LP methods, not [].
    import dataclasses

    import quasistatic.motions as motions
    from quasistatic.errors import SolverError

    real = motions.feasible_classes

    def uncertified(*args, **kwargs):
        return [dataclasses.replace(v, feasible=False) for v in real(*args, **kwargs)]

    monkeypatch.setattr(motions, "feasible_classes", uncertified)
    with pytest.raises(SolverError, match="no class has a margin above MOTION_TOL"):
        motions.feasible_motions(builtin_part("rectangle-3x2"), 0, 0.3, 0.5)


def test_motion_queries_from_threads_side_by_side_agree_with_one_by_one():
    # the motion LPs are kept per thread: a thread pool sweeping tilts gets the sequential answers
    from concurrent.futures import ThreadPoolExecutor

    rng = np.random.default_rng(8)
    queries = [(e, float(t), float(mu)) for e in RECT.stable_edges
               for t, mu in zip(rng.uniform(-1.2, 1.2, 12), rng.uniform(0.0, 1.2, 12),
                                strict=True)]

    def motions(q: tuple[int, float, float]) -> tuple:
        res = feasible_motions(RECT, *q)
        return tuple(sorted(res.motions())), res.to_dict()

    alone = [motions(q) for q in queries]
    with ThreadPoolExecutor(max_workers=4) as pool:
        together = list(pool.map(motions, queries * 3))
    assert together == alone * 3
    assert len({m for m, _ in alone}) > 1  # the sweep meets more than one kind of motion

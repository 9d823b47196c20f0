"""Equivalence regions (Def. 3.3), Thm. 5 (tilts), Thm. 6 (fixed-theta squeezes), Thm. 8."""

from __future__ import annotations

import math

import numpy as np
import pytest

from quasistatic import InputError, builtin_part
from quasistatic.palms.manipulator import baseline_tilt, beta_max, palm_sign, resting_orientation
from quasistatic.palms.regions import (
    decompose,
    equivalence_regions,
    in_region,
    is_fixed_theta_squeeze,
    is_pure_tilt,
    other_palm_contacts,
    region_shadow,
    segment_in_region,
    squeeze_tilt,
    tilt_range,
    vertex_equivalent,
)
from quasistatic.palms.simulate import execute
from tests.polygons import random_part


def test_right_angle_corner_holds_at_every_tilt():
    """phi = pi/2: a rectangle (or the square) with one edge on each palm is stable for every
    admissible tilt |beta| <= pi/4 (both palm reactions stay compressive)."""
    for name in ("square", "rectangle-3x2"):
        part = builtin_part(name)
        for e in range(4):
            for palm in ("left", "right"):
                lo, hi = tilt_range(part, e, palm, math.pi / 2)
                assert lo == pytest.approx(-math.pi / 4) and hi == pytest.approx(math.pi / 4)


def test_tilt_range_closed_form_vs_direct_membership():
    """Two routes: the closed-form beta interval against in_region on a dense beta grid."""
    rng = np.random.default_rng(21)
    nonempty = 0
    for _ in range(6):
        part = random_part(rng, int(rng.integers(3, 8)))
        phi = float(rng.uniform(0.1, 3.0))
        bm = beta_max(phi)
        betas = np.linspace(-bm, bm, 121)
        for e in range(len(part.edges)):
            for palm in ("left", "right"):
                iv = tilt_range(part, e, palm, phi)
                member = np.array([in_region(part, e, palm, phi, b) for b in betas])
                if iv is None:
                    assert not member.any()
                    continue
                inside = (betas > iv[0] + 1e-9) & (betas < iv[1] - 1e-9)
                outside = (betas < iv[0] - 1e-9) | (betas > iv[1] + 1e-9)
                # Thm. 5: the membership set is exactly one interval
                assert member[inside].all() and not member[outside].any()
                nonempty += member.any()
    assert nonempty >= 30  # most (edge, palm, phi) have a region: the check is not vacuous


def test_baseline_is_in_every_stable_region():
    """A stable edge on a horizontal palm is stable whatever the other palm does."""
    rng = np.random.default_rng(22)
    for _ in range(10):
        part = random_part(rng, 6)
        for e in part.stable_edges:
            for palm in ("left", "right"):
                for phi in (0.05, 0.7, 1.9, 3.1, math.pi):
                    assert in_region(part, e, palm, phi, baseline_tilt(palm, phi))


def test_eq_3_3_orientation_in_a_region():
    """d(theta) = d(beta) - (epsilon / 2) d(phi) while the edge stays flat (eqs. 3.1-3.3)."""
    rect = builtin_part("rectangle-3x2")
    h = 1e-6
    for palm in ("left", "right"):
        eps = palm_sign(palm)
        t0 = resting_orientation(rect, 1, palm, 1.2, 0.1)
        assert resting_orientation(rect, 1, palm, 1.2, 0.1 + h) - t0 == pytest.approx(h)
        assert resting_orientation(rect, 1, palm, 1.2 + h, 0.1) - t0 == pytest.approx(-eps * h / 2)


def _random_region_point(rng, part, e, palm):
    for _ in range(200):
        phi = float(rng.uniform(0.05, 3.1))
        iv = tilt_range(part, e, palm, phi)
        if iv is not None and iv[1] - iv[0] > 1e-3:
            return phi, float(rng.uniform(iv[0], iv[1]))
    return None


def test_theorem5_pure_tilts_stay_inside():
    rng = np.random.default_rng(23)
    for _ in range(12):
        part = random_part(rng, int(rng.integers(3, 8)))
        e = int(rng.choice(part.stable_edges))
        palm = str(rng.choice(["left", "right"]))
        p = _random_region_point(rng, part, e, palm)
        lo, hi = tilt_range(part, e, palm, p[0])
        q = (p[0], float(rng.uniform(lo, hi)))
        assert is_pure_tilt(p, q)
        assert segment_in_region(part, e, palm, p, q, samples=100)


def test_theorem6_fixed_theta_squeezes_stay_inside():
    """Vertex-equivalent endpoints on a line d(beta)/d(phi) = epsilon/2: the whole segment is in the
    region and the part does not turn (theta fixed)."""
    rng = np.random.default_rng(24)
    tested = 0
    while tested < 15:
        part = random_part(rng, int(rng.integers(3, 8)))
        e = int(rng.choice(part.stable_edges))
        palm = str(rng.choice(["left", "right"]))
        p = _random_region_point(rng, part, e, palm)
        phi2 = float(rng.uniform(0.05, 3.1))
        q = (phi2, squeeze_tilt(palm, p, phi2))
        if abs(q[1]) > beta_max(phi2) or not in_region(part, e, palm, *q):
            continue
        if not vertex_equivalent(part, e, palm, p, q):
            continue
        tested += 1
        assert is_fixed_theta_squeeze(palm, p, q)
        assert segment_in_region(part, e, palm, p, q, samples=100)
        assert resting_orientation(part, e, palm, *p) == pytest.approx(
            resting_orientation(part, e, palm, *q), abs=1e-12)


def test_theorem8_decomposition_and_execution():
    """Any two points of a stable region: <= 2 tilts + 1 squeeze, every step a pure tilt or a
    fixed-theta squeeze inside the region, and the executor keeps the part on its node."""
    rng = np.random.default_rng(25)
    for _ in range(10):
        part = random_part(rng, int(rng.integers(3, 8)))
        e = int(rng.choice(part.stable_edges))
        palm = str(rng.choice(["left", "right"]))
        a = _random_region_point(rng, part, e, palm)
        b = _random_region_point(rng, part, e, palm)
        steps = decompose(part, e, palm, start=a, end=b)
        assert 1 <= len(steps) <= 3
        assert sum(s.motion == "tilt" for s in steps) <= 2
        assert sum(s.motion == "squeeze" for s in steps) <= 1
        assert steps[0].start == pytest.approx(a) and steps[-1].end == pytest.approx(b)
        for s0, s1 in zip(steps[:-1], steps[1:], strict=True):
            assert s0.end == s1.start
        for s in steps:
            if s.motion == "tilt":
                assert is_pure_tilt(s.start, s.end)
            else:
                assert is_fixed_theta_squeeze(palm, s.start, s.end)
            assert segment_in_region(part, e, palm, s.start, s.end, samples=40)
        controls = [steps[0].start] + [s.end for s in steps]
        res = execute(part, e, palm, controls, step=0.02)
        assert res.visited == ((e, palm),) and res.final == (e, palm)


def test_decompose_single_motions_and_errors():
    rect = builtin_part("rectangle-3x2")
    one = decompose(rect, 0, "left", (1.0, 0.2), (1.0, 0.9))
    assert [s.motion for s in one] == ["tilt"]
    a = (1.0, 0.5)
    b = (1.3, squeeze_tilt("left", a, 1.3))
    assert vertex_equivalent(rect, 0, "left", a, b)
    assert [s.motion for s in decompose(rect, 0, "left", a, b)] == ["squeeze"]
    assert decompose(rect, 0, "left", a, a) == ()
    d = decompose(rect, 0, "left", (1.0, 0.2), (2.0, -0.3)).__iter__()
    assert [s.to_dict()["motion"] for s in d] == ["tilt", "squeeze", "tilt"]
    with pytest.raises(InputError, match="region"):
        decompose(rect, 0, "left", (1.0, -1.07), (1.0, 0.0))  # past the region's lower end
    with pytest.raises(InputError):
        decompose(rect, 0, "left", (1.0, 2.0), (1.0, 0.0))   # not a cone at all


def test_mirror_symmetry_of_regions():
    """Mirroring swaps the palms and negates the tilt: edge i on the left <-> its image, right."""
    rng = np.random.default_rng(26)
    for _ in range(6):
        part = random_part(rng, 6, uniform=True)
        mirror = part.mirrored()
        for e in part.edges:
            # the mirror's edge with the same (reflected, reversed) endpoints
            ends = {tuple(np.round(e.start * [-1, 1], 9)), tuple(np.round(e.end * [-1, 1], 9))}
            em = next(f.index for f in mirror.edges
                      if {tuple(np.round(f.start, 9)), tuple(np.round(f.end, 9))} == ends)
            for phi in (0.4, 1.5, 2.8):
                a = tilt_range(part, e.index, "left", phi)
                b = tilt_range(mirror, em, "right", phi)
                assert (a is None) == (b is None)
                if a is not None:
                    assert a == pytest.approx((-b[1], -b[0]), abs=1e-9)


def test_shadows_cover_every_node():
    rect = builtin_part("rectangle-3x2")
    shadows = equivalence_regions(rect, samples=19)
    assert len(shadows) == 8
    s = region_shadow(rect, 0, "left", openings=[1.0, 2.0])
    assert s.contains(1.0, 0.0) and not s.contains(1.0, -1.06)
    assert s.contains(1.5, 0.0) and not s.contains(1.5, 0.9) and not s.contains(2.5, 0.0)
    assert s.to_dict()["lo"][0] == pytest.approx(tilt_range(rect, 0, "left", 1.0)[0])
    # the other palm touches vertex 2 of the rectangle at phi = 1 (opposite corner of edge 0)
    assert other_palm_contacts(rect, 0, "left", 1.0) == (2,)


def test_region_ends_where_the_minimum_test_fails():
    """The region interval ends where a one-sided slope crosses the minimum test's tolerance,
    so 1e-8 rad past an end (the model's first re-settling push) the breakpoint is no longer a
    minimum: the tilt re-settles there, without growing pushes. (Ends at the slopes' zeros
    would leave two of these seeded cases minima.)"""
    from quasistatic.palms.energy import _Cone, _Geometry, _is_min
    from quasistatic.palms.regions import _stay_interval
    from quasistatic.palms.tilt import EVENT_STEP

    rng = np.random.default_rng(21)
    checked = 0
    for _ in range(60):
        geo = _Geometry(random_part(rng, int(rng.integers(3, 12))))
        for phi in rng.uniform(0.05, 3.1, 12).tolist():
            d = beta_max(phi)
            for e in range(geo.m):
                for palm in ("left", "right"):
                    iv = _stay_interval(geo, e, palm, phi)
                    if iv is None:
                        continue
                    for end, s in ((iv[0], -1.0), (iv[1], 1.0)):
                        past = end + s * EVENT_STEP
                        if abs(past) >= d:
                            continue  # the end of the tilt range, not a region boundary
                        cone = _Cone(phi, past)
                        assert not _is_min(geo, cone, cone.breakpoint(float(geo.alpha[e]), palm))
                        checked += 1
    assert checked > 5000


def test_region_interval_scalar_and_batched_same_bits():
    """``regions._nonneg_interval`` (the model's) and ``partition._nonneg`` (the exact
    partition's, per column) give the same interval, bit for bit, on seeded sinusoids: amplitudes
    below, at and just above the tolerance, crossings near the ends, and nearly closed cones
    (two crossings inside)."""
    from quasistatic.palms.partition import _nonneg
    from quasistatic.palms.regions import _nonneg_interval

    rng = np.random.default_rng(22)
    n = 4000
    amp = np.concatenate([rng.uniform(0.0, 2.0, n - 400), rng.uniform(0.5, 2.0, 200) * 1e-10,
                          np.full(200, 1e-10)])
    ang = rng.uniform(-math.pi, math.pi, n)
    p, q = amp * np.cos(ang), amp * np.sin(ang)
    d = np.concatenate([rng.uniform(0.01, 0.5 * math.pi - 1e-3, n - 100),
                        np.full(100, 0.5 * math.pi - 1e-11)])
    tol = np.full(n, 1e-10)
    valid, lo, hi = _nonneg(p, q, d, tol, np.cos(d), np.sin(d))
    for i in range(n):
        got = _nonneg_interval(float(p[i]), float(q[i]), float(-d[i]), float(d[i]), 1e-10)
        assert (got is not None) == bool(valid[i])
        if got is not None:
            assert got == (lo[i], hi[i])
    assert n // 2 < valid.sum() < n
    # coverage: the cases with both crossings of -tol inside (-d, d)
    r = np.hypot(p, q)
    w = np.arccos(-1e-10 / np.maximum(r, 1e-10))
    inside = [np.abs(np.angle(np.exp(1j * (np.arctan2(q, p) + sg * w)))) < d for sg in (-1, 1)]
    assert (inside[0] & inside[1] & (r > 1e-10)).sum() >= 5

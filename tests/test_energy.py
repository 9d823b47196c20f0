"""Potential energy U(theta) in two-palm contact, equilibria, descent (Sec. 3.1, Appendix A)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from quasistatic import InputError, Part, builtin_part
from quasistatic.palms.energy import (
    ANGLE_TOL,
    SLOPE_TOL,
    _Cone,
    _Geometry,
    _is_min,
    _one_sided,
    _support,
    breakpoints,
    descend,
    energy_pieces,
    energy_slopes,
    equilibria,
    is_local_minimum,
    potential_energy,
    resting_node,
    symbolic_weights,
)
from quasistatic.palms.manipulator import beta_max, contact_pose, resting_orientation
from tests.polygons import random_part


def random_cone(rng: np.random.Generator) -> tuple[float, float]:
    phi = float(rng.uniform(0.05, math.pi - 0.01))
    return phi, float(rng.uniform(-1.0, 1.0) * beta_max(phi))


def test_flat_floor_heights_hand_derived():
    """phi = pi is a horizontal floor: the CG height of the 3x2 rectangle is 1 on edge 0
    (theta = 0), 1.5 on edge 1 (theta = -pi/2), and |v - cg| = sqrt(1.5^2 + 1) standing on a
    corner with the CG straight above it."""
    rect = builtin_part("rectangle-3x2")
    assert potential_energy(rect, 0.0, math.pi, 0.0) == pytest.approx(1.0)
    assert potential_energy(rect, -math.pi / 2, math.pi, 0.0) == pytest.approx(1.5)
    corner = -math.pi / 2 - math.atan2(-1.0, -1.5)  # rotate v0 - cg to straight down
    assert potential_energy(rect, corner, math.pi, 0.0) == pytest.approx(math.hypot(1.5, 1.0))
    eq = equilibria(rect, math.pi, 0.0)
    assert np.allclose(sorted(eq.stable), [-math.pi / 2, 0.0, math.pi / 2, math.pi])
    assert len(eq.unstable) == 4 and any(abs(t - corner) < 1e-9 for t in eq.unstable)


def test_weights_symbolic_vs_closed_form():
    """sympy solve of n_L.c = s_L, n_R.c = s_R (lambdified) against the closed-form weights."""
    c_l, c_r, f = symbolic_weights()
    rng = np.random.default_rng(0)
    for _ in range(20):
        phi, beta = random_cone(rng)
        cone = _Cone(phi, beta)
        assert f(phi, beta) == pytest.approx((cone.c_l, cone.c_r), rel=1e-12)
    # left palm horizontal: U is the height above that palm alone (c_R = 0, c_L = 1)
    assert f(1.0, beta_max(1.0)) == pytest.approx((1.0, 0.0), abs=1e-12)


def test_energy_is_cone_frame_cg_projected_on_gravity():
    """Sec. 3.1: U = CG_x sin(beta) + CG_y cos(beta) with the CG in the cone frame."""
    rng = np.random.default_rng(1)
    for _ in range(20):
        part = random_part(rng, 5)
        phi, beta = random_cone(rng)
        theta = float(rng.uniform(-3, 3))
        cg = np.array(contact_pose(part, theta, phi, beta).cg)
        c, s = math.cos(beta), math.sin(beta)
        cg_cone = np.array([c * cg[0] + s * cg[1], -s * cg[0] + c * cg[1]])
        u = cg_cone[0] * math.sin(beta) + cg_cone[1] * math.cos(beta)
        assert potential_energy(part, theta, phi, beta) == pytest.approx(u, abs=1e-9)


def test_slopes_match_finite_differences():
    rng = np.random.default_rng(2)
    h = 1e-6
    checked = 0
    for _ in range(40):
        part = random_part(rng, int(rng.integers(3, 8)))
        phi, beta = random_cone(rng)
        theta = float(rng.uniform(-3, 3))
        if min(abs(math.remainder(theta - b[0], 2 * math.pi))
               for b in breakpoints(part, phi, beta)) < 1e-4:
            continue
        fd = (potential_energy(part, theta + h, phi, beta)
              - potential_energy(part, theta - h, phi, beta)) / (2 * h)
        dl, dr = energy_slopes(part, theta, phi, beta)
        assert dl == pytest.approx(dr, abs=1e-9)
        assert dl == pytest.approx(fd, abs=1e-6)
        checked += 1
    assert checked >= 30  # few orientations fall within 1e-4 of a breakpoint


def test_square_wedged_in_a_right_angle():
    """phi = pi/2, beta = 0: the square rests with one edge flat on each palm (diagonal vertical),
    at theta = +-pi/4, +-3pi/4, CG at half the diagonal, sqrt(2)/2, above the hinge. At theta = 0,
    +-pi/2, pi an edge is horizontal and its two ends touch the palms (the 45-degree palms are 1
    apart at height 1/2): CG at 1/2 + 1/2 = 1, the maxima."""
    sq = builtin_part("square")
    eq = equilibria(sq, math.pi / 2, 0.0)
    assert np.allclose(eq.stable, [-3 * math.pi / 4, -math.pi / 4, math.pi / 4, 3 * math.pi / 4])
    assert np.allclose(eq.unstable, [-math.pi / 2, 0.0, math.pi / 2, math.pi])
    # at the minimum both edges touch: CG at height sqrt(2)/2 (diagonal/2 above the hinge)
    assert potential_energy(sq, math.pi / 4, math.pi / 2, 0.0) == pytest.approx(math.sqrt(0.5))
    assert potential_energy(sq, 0.0, math.pi / 2, 0.0) == pytest.approx(1.0)
    # theta = pi/4 turns edge 0's outward normal to -45 deg (flat on the right palm) and edge 3's
    # to -135 deg (flat on the left palm): a four-point contact, both palms equally steep
    pose = contact_pose(sq, math.pi / 4, math.pi / 2, 0.0)
    assert (pose.left_edge, pose.right_edge) == (3, 0)
    assert resting_node(sq, math.pi / 4, math.pi / 2, 0.0) in {(3, "left"), (0, "right")}


def _pieces_check(part: Part, phi: float, beta: float) -> None:
    pieces = energy_pieces(part, phi, beta)
    # the pieces tile one full turn of theta, end to start (no gap, no overlap)
    assert pieces and sum(pc.hi - pc.lo for pc in pieces) == pytest.approx(2 * math.pi)
    assert all(a.hi == pytest.approx(b.lo) for a, b in zip(pieces[:-1], pieces[1:], strict=True))
    for piece in pieces:
        ts = np.linspace(piece.lo, piece.hi, 41)[1:-1]
        u = potential_energy(part, ts, phi, beta)
        # the piece is the sinusoid A cos + B sin (no constant term: palms through the hinge)
        assert np.allclose(piece.value(ts), u, atol=1e-9)
        # Appendix A (Thm. 17/19): monotone or a single interior maximum, never a minimum
        du = np.diff(u)
        tol = 1e-12 * part.size
        signs = [int(np.sign(x)) for x in du if abs(x) > tol]
        changes = [(a, b) for a, b in zip(signs[:-1], signs[1:], strict=True) if a != b]
        assert len(changes) <= 1
        assert all(a > 0 > b for a, b in changes)
        for t in piece.critical_points():
            assert piece.value(t) > 0  # U'' = -U < 0: a maximum


@settings(deadline=None, max_examples=25)
@given(seed=st.integers(0, 10_000), phi_frac=st.floats(0.02, 0.999),
       beta_frac=st.floats(-1.0, 1.0))
def test_appendix_a_each_contact_curve_monotone_or_single_max(seed, phi_frac, beta_frac):
    rng = np.random.default_rng(seed)
    part = random_part(rng, int(rng.integers(3, 9)))
    phi = phi_frac * math.pi
    _pieces_check(part, phi, beta_frac * beta_max(phi))


def test_appendix_a_boundary_cones():
    """Palm horizontal (beta = +-beta_max), the flat floor, and a very narrow cone."""
    rng = np.random.default_rng(9)
    part = random_part(rng, 6)
    for phi, beta in ((1.0, beta_max(1.0)), (1.0, -beta_max(1.0)), (math.pi, 0.0), (0.02, 0.0)):
        _pieces_check(part, phi, beta)


def test_minima_only_at_breakpoints_and_descend_reaches_one():
    """Grid descent (independent of the piecewise closed form) ends where descend ends."""
    rng = np.random.default_rng(4)
    grid = np.linspace(-math.pi, math.pi, 20000, endpoint=False)
    for _ in range(12):
        part = random_part(rng, int(rng.integers(3, 8)))
        phi, beta = random_cone(rng)
        u = potential_energy(part, grid, phi, beta)
        bps = np.array([b[0] for b in breakpoints(part, phi, beta)])
        eq = equilibria(part, phi, beta)
        # every discrete local minimum of the sampled curve is near a breakpoint and a stable eq
        um, up = np.roll(u, 1), np.roll(u, -1)
        for t in grid[(u <= um) & (u <= up)]:
            assert np.min(np.abs(np.remainder(bps - t + math.pi, 2 * math.pi) - math.pi)) < 1e-3
            assert np.min(np.abs(np.remainder(np.array(eq.stable) - t + math.pi, 2 * math.pi)
                                 - math.pi)) < 1e-3
        for _ in range(5):
            t0 = float(rng.uniform(-math.pi, math.pi))
            t1 = descend(part, t0, phi, beta)
            assert is_local_minimum(part, t1, phi, beta)
            assert potential_energy(part, t1, phi, beta) <= potential_energy(
                part, t0, phi, beta) + 1e-12
            # walk the grid downhill from t0
            i = int(np.argmin(np.abs(grid - t0)))
            n = len(grid)
            while True:
                j = min(((i - 1) % n, (i + 1) % n), key=lambda k: u[k])
                if u[j] >= u[i]:
                    break
                i = j
            assert abs(math.remainder(grid[i] - t1, 2 * math.pi)) < 2e-3
            assert resting_node(part, t1, phi, beta) is not None


def test_mirror_symmetry_of_the_energy():
    """Mirroring the world in the vertical swaps the palms: U(P', -theta, phi, -beta) = U."""
    rng = np.random.default_rng(6)
    for _ in range(10):
        part = random_part(rng, 6)
        mirror = part.mirrored()
        phi, beta = random_cone(rng)
        ts = rng.uniform(-3, 3, 7)
        assert np.allclose(potential_energy(mirror, -ts, phi, -beta),
                           potential_energy(part, ts, phi, beta))


def test_resting_node_conventions():
    rect = builtin_part("rectangle-3x2")
    assert resting_node(rect, 0.0, math.pi, 0.0) == (0, "left")
    assert resting_node(rect, 0.0, math.pi, 0.0, prefer="right") == (0, "right")
    assert resting_node(rect, 0.3, math.pi, 0.0) is None
    # four-point contact: left palm horizontal, right palm vertical -> the horizontal one
    sq = builtin_part("square")
    assert resting_node(sq, 0.0, math.pi / 2, math.pi / 4) == (0, "left")
    assert resting_node(sq, -math.pi / 2, math.pi / 2, -math.pi / 4) == (1, "right")
    th = resting_orientation(rect, 2, "right", 1.0, -0.2)
    assert resting_node(rect, th, 1.0, -0.2) == (2, "right")


def test_slope_tolerance_at_a_balanced_vertex():
    """CG exactly above the contact: the rectangle on a corner on the floor is an equilibrium."""
    rect = builtin_part("rectangle-3x2")
    corner = -math.pi / 2 - math.atan2(-1.0, -1.5)
    dl, dr = energy_slopes(rect, corner, math.pi, 0.0)
    assert abs(dl) < 1e3 * SLOPE_TOL and abs(dr) < 1e3 * SLOPE_TOL
    assert not is_local_minimum(rect, corner + 1e-3, math.pi, 0.0)


def test_bad_input():
    rect = builtin_part("rectangle-3x2")
    with pytest.raises(InputError):
        potential_energy(rect, float("nan"), 1.0, 0.0)
    with pytest.raises(InputError):
        equilibria(rect, 1.0, 2.0)
    with pytest.raises(InputError):
        resting_node(rect, 0.0, 1.0, 0.0, prefer="middle")


def _tied_cases(rng: np.random.Generator) -> list[tuple[_Geometry, tuple[float, float], float]]:
    """(geometry, palm normal, orientation) on seeded random parts: at random orientations, and
    at breakpoints (an edge flat on the palm: its two ends tie for the support)."""
    out = []
    for _ in range(40):
        geo = _Geometry(random_part(rng, int(rng.integers(3, 12))))
        cone = _Cone(*random_cone(rng))
        e = int(rng.integers(geo.m))
        for palm, n in (("left", cone.n_l), ("right", cone.n_r)):
            out.append((geo, n, float(rng.uniform(-math.pi, math.pi))))
            out.append((geo, n, cone.breakpoint(float(geo.alpha[e]), palm)))
    return out


def test_support_on_floats_and_on_arrays_same_bits(monkeypatch):
    """The support search of small hulls on Python floats and of large ones on arrays: the same
    support, one-sided derivatives and active vertices, bit for bit, ties included."""
    from quasistatic.palms import energy

    cases = _tied_cases(np.random.default_rng(11))
    floats = [_one_sided(geo, n, t) for geo, n, t in cases]
    monkeypatch.setattr(energy, "_SCALAR_SUPPORT_MAX", 0)
    arrays = [_one_sided(geo, n, t) for geo, n, t in cases]
    assert floats == arrays
    ties = sum(r[3] != r[4] for r in floats)
    assert ties >= 40  # every breakpoint case has two active vertices
    for (geo, n, t), r in zip(cases, floats, strict=True):
        s, g, dg = _support(geo, n, t)
        tie = ANGLE_TOL * geo.size
        assert s == r[0] == g.max()
        assert min(g[r[3]], g[r[4]]) >= s - tie  # the active vertices are tied with the support
        assert (dg[r[3]], dg[r[4]]) == (r[1], r[2])


def test_executor_rest_probe_is_the_energy_minimum_test():
    """The executor's fused probe (``simulate._rests_at``) gives ``_is_min``'s verdict at the
    node's breakpoint, and that breakpoint, bit for bit, on seeded random parts and cones."""
    from quasistatic.palms.simulate import _rests_at

    rng = np.random.default_rng(12)
    rests = 0
    for _ in range(60):
        geo = _Geometry(random_part(rng, int(rng.integers(3, 12))))
        phi, beta = random_cone(rng)
        cone = _Cone(phi, beta)
        tie, tol = ANGLE_TOL * geo.size, SLOPE_TOL * geo.size
        for e in range(geo.m):
            for palm in ("left", "right"):
                theta = cone.breakpoint(float(geo.alpha[e]), palm)
                got = _rests_at(geo.rl, geo.jl, geo.jl[e], geo.jl[(e + 1) % geo.m],
                                palm == "left", float(geo.alpha[e]), tie, tol, phi, beta)
                assert (got is not None) == _is_min(geo, cone, theta)
                assert got is None or got == theta
                rests += got is not None
    assert rests >= 60


#: A cone an executor's squeeze reached with the built-in triangle rotated by 0.01 rad: opening
#: pi/3 + 0.99999524e-9, so the triangle's edges lie flush on both palms to within the
#: opening's excess, and each palm's breakpoint has the other palm's one just under ANGLE_TOL
#: away. The support's tie rule still tells the two apart, so the sliver between them is a piece
#: of U (its lower end the minimum); the breakpoint step skips it.
SLIVER_CONE = (1.04719755219655, -1.0471975506966216)
SLIVER_STARTS = (-2.1043951013932425, 2.084395103393148, -0.009999999000047666)


@pytest.mark.parametrize("theta0", SLIVER_STARTS)
def test_descent_visits_a_sliver_between_breakpoints_just_within_angle_tol(theta0):
    part = builtin_part("triangle").transformed(angle=0.01)
    phi, beta = SLIVER_CONE
    theta = descend(part, theta0, phi, beta)
    assert is_local_minimum(part, theta, phi, beta)
    u = potential_energy(part, np.linspace(theta - 1e-3, theta + 1e-3, 2001), phi, beta)
    u_min = potential_energy(part, theta, phi, beta)
    assert u_min <= potential_energy(part, theta0, phi, beta)
    assert u.min() >= u_min - 1e-12  # nothing lower around it: a minimum of U, not a stop

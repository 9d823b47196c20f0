"""fscells.kinematics / fscells.fscell / fscells.analysis: Theorems 1 and 3, Cor. 1, passive/active.

Known answers are hand derivations (see notes/fscells-model.md for the block-finger ones):

* block-finger, with D = alpha (1 - mu^2) - 2 mu x and gamma = sqrt(x^2 + alpha^2):
  c_3 = mu mg gamma / D, c_1 + c_2 = (alpha - mu x) mg / D,
  c_2 = ((x + beta/2) mg + gamma c_3 - x (c_1 + c_2)) / beta;  tau = -gamma c_3;
  q_dot = (gamma^2 / alpha, 0, 0) for theta_dot = -1;
* frictionless incline with a stop (passive), wall + effort finger (active), 3-2-1 fixture (3D
  passive) and 3-2-1 + force-controlled pusher (3D active): statics solved by hand below.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fscells.analysis import analyze
from fscells.example import block_finger_system
from fscells.fscell import adjugate, frictionless_fs_cell
from fscells.kinematics import (
    admissible_selections,
    constraint_matrices,
    sliding_directions,
    solve_velocities,
    velocity_constraints,
)
from fscells.planar import LinkEdgeContact, RevoluteChain, SurfaceContact, planar_system
from fscells.system import Contact, ContactSystem, Joint
from quasistatic.errors import InputError
from quasistatic.part import Part

#: Hand closed forms vs one well-conditioned 3 x 3 (or 6 x 6) solve with O(1) entries:
#: round-off is ~1e-15, so 1e-12 leaves three orders of margin.
EXACT_TOL = 1e-12

#: Relative, for quantities that go through Q_I^{-1} at the tested x (cond W_Amu ~ 1e2 at
#: x = 0.7, 0.8, next to the singular x = 3/4, amplifies round-off to ~1e-14).
SOLVE_TOL = 1e-10

#: Relative, at seeded random parameter sets, some close to the singular x* (worse conditioned).
RANDOM_TOL = 1e-9


def hand_block_finger(x, mu=0.5, alpha=1.0, beta=2.0, mg=1.0):
    g = math.hypot(x, alpha)
    D = alpha * (1 - mu * mu) - 2 * mu * x
    c3 = mu * mg * g / D
    S = (alpha - mu * x) * mg / D
    c2 = ((x + beta / 2) * mg + g * c3 - x * S) / beta
    return np.array([S - c2, c2, c3]), -g * c3


# ---------------------------------------------------------------------------- the example


@pytest.mark.parametrize("x", [0.05, 0.25, 0.5, 0.7, 0.8, 1.0, 1.5, 2.5])
def test_block_finger_contact_forces_at_several_x(x):
    r = analyze(block_finger_system(x=x))
    c, tau = hand_block_finger(x)
    np.testing.assert_allclose(r.contact_forces, c, rtol=SOLVE_TOL, atol=EXACT_TOL)
    assert r.position_efforts["finger"] == pytest.approx(tau, rel=SOLVE_TOL)
    assert r.contact_force_labels == ("palm-left:n", "palm-right:n", "finger:n")
    # the paper's (43) with mu = 1/2, alpha = 1, beta = 2 (re-derived, see notes)
    d = 2 * x - 1.5
    paper = [-(3 + x) / 4 / d, -5 * (1 - x) / 4 / d, -math.sqrt(x * x + 1) / d]
    np.testing.assert_allclose(r.contact_forces, paper, rtol=SOLVE_TOL, atol=EXACT_TOL)


@pytest.mark.parametrize("seed", range(5))
def test_block_finger_forces_at_random_parameters(seed):
    rng = np.random.default_rng(seed)
    p = dict(x=rng.uniform(0.1, 2.0), mu=rng.uniform(0.05, 0.9), alpha=rng.uniform(0.5, 2.0),
             beta=rng.uniform(0.5, 3.0), mg=rng.uniform(0.5, 2.0))
    r = analyze(block_finger_system(**p))
    c, tau = hand_block_finger(**p)
    np.testing.assert_allclose(r.contact_forces, c, rtol=RANDOM_TOL)
    assert r.forces_ok == bool(np.all(c > 0))


@pytest.mark.parametrize("x,stable", [(0.01, True), (0.3, True), (0.6, True), (0.749, True),
                                      (0.751, False), (1.0, False), (2.0, False), (3.0, False)])
def test_block_finger_fs_cell_is_the_open_interval_to_three_quarters(x, stable):
    r = analyze(block_finger_system(x=x))
    assert r.first_order_stable is stable
    assert r.passive and r.rank_ok and r.effort_joints == () and r.theorem == "3"
    assert (r.reasons == ()) is stable
    assert r.jamming_possible is (not stable)


@pytest.mark.parametrize("x", [-0.5, 0.0])
def test_block_finger_outside_the_cell_is_not_stable(x):
    r = analyze(block_finger_system(x=x))
    assert not r.first_order_stable and not r.geometry_ok
    assert r.reasons[0].startswith("(1) outside the contact-formation cell")
    assert analyze(block_finger_system(x=0.5)).geometry_ok


def test_block_finger_singular_at_three_quarters():
    r = analyze(block_finger_system(x=0.75))
    assert not r.rank_ok and not r.first_order_stable
    assert r.contact_forces is None and r.jamming_matrix is None and r.jamming_possible is None
    assert r.rank_W_A == 3 and r.rank_W_Amu == 2
    assert any(s.startswith("(31)") for s in r.reasons)
    assert any(s.startswith("(30)") for s in r.reasons)


def test_block_finger_velocities_and_sliding_directions():
    for x in (0.3, 0.5, 1.2):
        s = block_finger_system(x=x)
        g2 = x * x + 1.0
        v = solve_velocities(s)
        assert v.unique
        np.testing.assert_allclose(v.q_dot, [g2, 0.0, 0.0], atol=EXACT_TOL)  # theta_dot = -1
        A_eq, A_gt = velocity_constraints(s)
        np.testing.assert_allclose(A_eq @ np.concatenate([v.q_dot, v.theta_dot]), 0, atol=EXACT_TOL)
        dirs = sliding_directions(s, v)
        assert [d.direction for d in dirs] == [(1.0,), (1.0,), (-1.0,)]
        assert dirs[2].velocity[0] == pytest.approx(-math.sqrt(g2) * x)  # -gamma x / alpha
        assert all(d.source == "computed" and d.consistent for d in dirs)


def test_given_sliding_direction_must_agree_with_the_plan():
    s = block_finger_system(x=0.5)
    bad = ContactSystem(2, (s.contacts[0].__class__(
        "palm-left", 0.5, "sliding", s.contacts[0].point, s.contacts[0].n, s.contacts[0].t,
        sliding=(-1.0,)),) + s.contacts[1:], s.joints, s.W_n, s.W_t, None, s.J_n, s.J_t,
        None, s.g_obj, s.g_man)
    r = analyze(bad)
    assert not r.first_order_stable
    assert any("disagrees" in m for m in r.reasons)
    still = s.with_joints({"finger": {"mode": "position", "velocity": 0.0}})
    r0 = analyze(still)
    assert any("does not slide" in m for m in r0.reasons) and not r0.first_order_stable


def test_frictionless_block_finger():
    for x in (0.3, 0.5, 2.0):
        s = block_finger_system(x=x, mu=0.0)
        r = analyze(s)
        cell = frictionless_fs_cell(s)
        # hand: the finger normal is the only force with a horizontal part, so c_3 = 0 and the
        # palm carries mg/2 at each corner for every x
        np.testing.assert_allclose(r.contact_forces, [0.5, 0.5, 0.0], atol=EXACT_TOL)
        np.testing.assert_allclose(cell.c_n, r.contact_forces, atol=EXACT_TOL)
        assert r.theorem == "1" and r.jamming_possible is False and not r.first_order_stable
        assert any("finger" in m and "(26)" in m for m in r.reasons)
        # an exact zero is reported as 0, not -0 (JSON and the reason line)
        assert not any(v == 0 and math.copysign(1.0, v) < 0 for v in r.contact_forces)
        assert not any("c_n = -0 " in m for m in r.reasons)


# ---------------------------------------------------------------------------- passive / active


def _rotate(points, a):
    R = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
    return [tuple(R @ np.asarray(p, float)) for p in points], R


def incline_system(psi, beta=2.0, h=1.0, mg=1.0):
    """Frictionless block on an incline of angle psi, its lower-left corner against a stop."""
    verts, R = _rotate([(0, 0), (beta, 0), (beta, h), (0, h)], psi)
    cg, _ = _rotate([(beta / 2, h / 2)], psi)
    part = Part.create(verts, cg=cg[0])
    up = tuple(R @ np.array([0.0, 1.0]))
    along = tuple(R @ np.array([1.0, 0.0]))
    contacts = [SurfaceContact("incline-left", 0, (0, 0), up, 0.0),
                SurfaceContact("incline-right", 1, (0, 0), up, 0.0),
                SurfaceContact("stop", 0, (0, 0), along, 0.0)]
    return planar_system(part, mg, [], contacts, [])


@pytest.mark.parametrize("psi", [0.1, 0.3, 0.45, 0.5, 0.7])
def test_passive_frictionless_incline(psi):
    beta, h = 2.0, 1.0
    s = incline_system(psi, beta, h)
    r = analyze(s)
    c2 = (beta * math.cos(psi) - h * math.sin(psi)) / (2 * beta)
    hand = [math.cos(psi) - c2, c2, math.sin(psi)]
    np.testing.assert_allclose(r.contact_forces, hand, atol=EXACT_TOL)
    assert r.passive and r.theorem == "1" and r.jamming_possible is False
    assert r.first_order_stable is (math.tan(psi) < beta / h)
    cell = frictionless_fs_cell(s)
    assert cell.passive and cell.first_order_stable is r.first_order_stable
    np.testing.assert_allclose(cell.c_n, hand, atol=EXACT_TOL)


def wall_finger_system(x=0.5, tau=-1.0, alpha=1.0, beta=2.0, mg=1.0, mode="effort"):
    """Frictionless block on a palm, against a wall at its lower-right corner, pressed by the
    stick finger of Fig. 4 under effort control (torque tau)."""
    block = Part.create([(x, 0), (x + beta, 0), (x + beta, alpha), (x, alpha)],
                        cg=(x + beta / 2, alpha / 2))
    g = math.hypot(x, alpha)
    finger = RevoluteChain(("finger",), (0, 0), (math.atan2(alpha, x),), (g + 1,))
    contacts = [SurfaceContact("palm-left", 0, (0, 0), (0, 1), 0.0),
                SurfaceContact("palm-right", 1, (0, 0), (0, 1), 0.0),
                LinkEdgeContact("finger", 0, 0, 3, 0.0),
                SurfaceContact("wall", 1, (x + beta, 0), (-1, 0), 0.0)]
    joint = (Joint("finger", "effort", effort=tau) if mode == "effort"
             else Joint("finger", "position", velocity=-1.0))
    return planar_system(block, mg, [finger], contacts, [joint])


@pytest.mark.parametrize("x,tau", [(0.5, -1.0), (0.5, -3.0), (1.5, -0.5), (0.5, 0.5)])
def test_active_frictionless_wall_finger(x, tau):
    alpha, beta, mg = 1.0, 2.0, 1.0
    s = wall_finger_system(x, tau)
    r = analyze(s)
    g = math.hypot(x, alpha)
    c3 = -tau / g
    c4 = (alpha / g) * c3
    c2 = mg / 2 + alpha ** 2 * c3 / (g * beta)
    c1 = mg / 2 + c3 * (x * beta - alpha ** 2) / (g * beta)
    np.testing.assert_allclose(r.contact_forces, [c1, c2, c3, c4], atol=EXACT_TOL)
    assert not r.passive and r.effort_joints == ("finger",)
    assert r.first_order_stable is bool(min(c1, c2, c3, c4) > 0)
    cell = frictionless_fs_cell(s)
    np.testing.assert_allclose(cell.c_n, [c1, c2, c3, c4], atol=EXACT_TOL)
    assert not cell.passive and cell.tau_II == {}


def test_active_mode_needs_the_right_effort_joints():
    r = analyze(wall_finger_system(mode="position"))
    assert not r.rank_ok and not r.first_order_stable
    assert r.admissible_effort_joints == (("finger",),)
    assert any("needs exactly 1 effort-controlled" in m for m in r.reasons)
    r2 = analyze(block_finger_system().with_joints({"finger": Joint("finger", "effort",
                                                                   effort=-1.0)}))
    assert not r2.rank_ok and any("needs exactly 0" in m for m in r2.reasons)
    # the only admissible selection is the empty one, and the reason line says so
    assert r2.admissible_effort_joints == ((),)
    assert "admissible effort-joint selections: none (no effort joint)" in r2.reasons
    assert "admissible effort-joint selections: ['finger']" in r.reasons


@pytest.mark.parametrize("n_theta", [1, 3])
def test_corollary1_counts_with_generic_matrices(n_theta):
    """Admissible selections exist iff dof <= n_c <= dof + n_theta, C(n_theta, n_c - dof) of
    them for generic matrices (Cor. 1)."""
    rng = np.random.default_rng(7)
    for nc in range(1, 3 + n_theta + 3):
        W, J = rng.normal(size=(3, nc)), rng.normal(size=(nc, n_theta))
        sel = admissible_selections(W, J)
        want = math.comb(n_theta, nc - 3) if 3 <= nc <= 3 + n_theta else 0
        assert len(sel) == want
        contacts = tuple(Contact(f"c{i}", 0.0) for i in range(nc))
        joints = tuple(Joint(f"j{k}", velocity=1.0) for k in range(n_theta))
        s = ContactSystem(2, contacts, joints, W, rng.normal(size=(3, nc)), None, J,
                          np.zeros((nc, n_theta)), None, [0, -1, 0])
        cell = frictionless_fs_cell(s)
        assert cell.count_ok is (3 <= nc <= 3 + n_theta)
        assert analyze(s).count_ok is cell.count_ok
        if not cell.count_ok:
            assert any("Cor. 1" in m for m in cell.reasons)


def test_selection_singular_for_a_joint_that_does_not_touch():
    # a second joint with zero Jacobian column can never make P_I nonsingular
    s = wall_finger_system()
    W, J = constraint_matrices(s)
    J2 = np.hstack([J, np.zeros((J.shape[0], 1))])
    assert admissible_selections(W, J2) == ((0,),)


def test_adjugate_matches_inverse_and_singular_case():
    rng = np.random.default_rng(3)
    for n in (1, 2, 4):
        A = rng.normal(size=(n, n))
        np.testing.assert_allclose(adjugate(A), np.linalg.det(A) * np.linalg.inv(A), atol=SOLVE_TOL)
    S = np.array([[1.0, 2.0], [2.0, 4.0]])
    np.testing.assert_allclose(adjugate(S) @ S, 0, atol=EXACT_TOL)


def test_frictionless_route_refuses_friction():
    with pytest.raises(InputError, match="mu"):
        frictionless_fs_cell(block_finger_system())


# ---------------------------------------------------------------------------- rolling + breaking


def tipping_system(x=0.5, alpha=2.0, beta=1.0, mu_palm=0.5, mu_finger=0.2, mg=1.0):
    """The block tips about its lower-right corner (rolling), its lower-left corner leaves the
    palm (breaking), the finger slides along the upper-left corner."""
    block = Part.create([(x, 0), (x + beta, 0), (x + beta, alpha), (x, alpha)],
                        cg=(x + beta / 2, alpha / 2))
    g = math.hypot(x, alpha)
    finger = RevoluteChain(("finger",), (0, 0), (math.atan2(alpha, x),), (g + 1,))
    contacts = [SurfaceContact("palm-left", 0, (0, 0), (0, 1), mu_palm, "breaking"),
                SurfaceContact("palm-right", 1, (0, 0), (0, 1), mu_palm, "rolling"),
                LinkEdgeContact("finger", 0, 0, 3, mu_finger)]
    return planar_system(block, mg, [finger], contacts, [Joint("finger", velocity=-1.0)])


def test_tipping_rolling_and_breaking_contacts():
    x, alpha, beta, mu, mg = 0.5, 2.0, 1.0, 0.2, 1.0
    s = tipping_system(x, alpha, beta, 0.5, mu, mg)
    r = analyze(s)
    g = math.hypot(x, alpha)
    # moment about the pivot of the finger force c3 (n - mu s) and of gravity (hand):
    m_x = (beta * x - alpha ** 2 + mu * alpha * (beta + x)) / g
    m_z = (beta * x - alpha ** 2 - mu * alpha * (beta + x)) / g
    c3 = -beta * mg / 2 / m_x
    f = c3 * np.array([alpha - mu * x, -x - mu * alpha]) / g
    Rn, Rt = mg - f[1], -f[0]
    np.testing.assert_allclose(r.contact_forces, [Rn, Rt, c3], atol=EXACT_TOL)
    assert r.contact_force_labels == ("palm-right:n", "palm-right:t", "finger:n")
    # the block turns clockwise about (x + beta, 0): q_dot = (0, -(x + beta) w, w), w < 0
    q = np.array(r.object_velocity)
    assert q[2] < 0 and q[0] == pytest.approx(0, abs=EXACT_TOL)
    assert q[1] == pytest.approx(-(x + beta) * q[2])
    # jamming: dtau/dc_z = -gamma (1 - m_z / m_x), X = -1
    np.testing.assert_allclose(r.jamming_matrix, [[g * (1 - m_z / m_x)]], atol=EXACT_TOL)
    assert r.forces_ok and r.jamming_possible is False and r.first_order_stable
    assert r.jammed_joints == ("finger",)
    # (25): a rolling force outside its cone
    r2 = analyze(tipping_system(x, alpha, beta, 0.2, mu, mg))
    assert not r2.forces_ok and any(m.startswith("(25)") for m in r2.reasons)


def test_breaking_contact_must_separate():
    # the left corner cannot "break" while the block slides flat along the palm
    s = block_finger_system(x=0.5).with_interactions({"palm-right": "breaking"})
    r = analyze(s)
    assert r.constraint_count == 2 and not r.rank_ok and not r.first_order_stable
    # with the tipping geometry reversed (pivot left), the right corner would move down: (5)
    s2 = tipping_system().with_interactions({"palm-left": "rolling", "palm-right": "breaking"})
    r2 = analyze(s2)
    assert any(m.startswith("(5)") for m in r2.reasons) and not r2.first_order_stable


# ---------------------------------------------------------------------------- spatial cases


def fixture_321(gravity, pusher_force=None):
    """Unit cube in a frictionless 3-2-1 fixture: floor z = 0 (3 contacts), wall x = 0 (2),
    wall y = 0 (1); optionally a force-controlled prismatic pusher on the face x = 1."""
    pts = [((0.2, 0.2, 0.0), (0, 0, 1)), ((0.8, 0.2, 0.0), (0, 0, 1)),
           ((0.5, 0.8, 0.0), (0, 0, 1)), ((0.0, 0.2, 0.5), (1, 0, 0)),
           ((0.0, 0.8, 0.5), (1, 0, 0)), ((0.0 + 0.5, 0.0, 0.5), (0, 1, 0))]
    names = ["floor-1", "floor-2", "floor-3", "wall-x1", "wall-x2", "wall-y"]
    joints: tuple[Joint, ...] = ()
    if pusher_force is not None:
        pts.append(((1.0, 0.5, 0.5), (-1, 0, 0)))
        names.append("pusher")
        joints = (Joint("push", "effort", effort=pusher_force),)
    contacts = []
    for name, (p, n) in zip(names, pts, strict=True):
        n = np.array(n, float)
        t = np.roll(n, 1)
        contacts.append(Contact(name, 0.0, "sliding", p, tuple(n), tuple(t),
                                tuple(np.cross(n, t))))
    nc = len(contacts)
    J = np.zeros((nc, len(joints)))
    if joints:
        J[-1, 0] = 1.0  # the pusher moves along -x = its contact normal: j_n = n . d = 1
    g = np.asarray(gravity, float)
    cg = np.array([0.5, 0.5, 0.5])
    return ContactSystem(3, tuple(contacts), joints, J_n=J, J_t=np.zeros_like(J),
                         J_o=np.zeros_like(J), g_obj=np.concatenate([g, np.cross(cg, g)]))


@pytest.mark.parametrize("gravity", [(-0.2, -0.3, -1.0), (-1.0, -0.1, -0.5), (0.2, -0.3, -1.0)])
def test_spatial_passive_fixture(gravity):
    gx, gy, gz = -np.asarray(gravity)
    r = analyze(fixture_321(gravity))
    # hand: floor F1 = F2 = gz/4, F3 = gz/2; wall-x f1 = f2 = gx/2; wall-y gy
    hand = [gz / 4, gz / 4, gz / 2, gx / 2, gx / 2, gy]
    np.testing.assert_allclose(r.contact_forces, hand, atol=EXACT_TOL)
    assert r.dimension == 3 and r.passive and r.rank_ok
    assert r.first_order_stable is bool(min(hand) > 0)


@pytest.mark.parametrize("F", [0.5, 2.0, -1.0])
def test_spatial_active_fixture_with_pusher(F):
    gravity = (-0.2, -0.3, -1.0)
    gx, gy, gz = -np.asarray(gravity)
    s = fixture_321(gravity, pusher_force=F)
    r = analyze(s)
    hand = [gz / 4, gz / 4, gz / 2, (gx + F) / 2, (gx + F) / 2, gy, F]
    np.testing.assert_allclose(r.contact_forces, hand, atol=EXACT_TOL)
    assert not r.passive and r.effort_joints == ("push",)
    assert r.first_order_stable is (F > 0)
    np.testing.assert_allclose(frictionless_fs_cell(s).c_n, hand, atol=EXACT_TOL)


def pushed_box(mu=0.4, velocity=1.0):
    """A unit box sliding in +x on a floor (2 sliding contacts) and along a side wall y = 0
    (1 sliding contact), pushed by a position-controlled prismatic pusher (axis +x) through a
    rolling contact on its back face x = 0."""
    pts = {"floor-1": (0.1, 0.3, 0.0), "floor-2": (0.9, 0.6, 0.0), "wall": (0.5, 0.0, 0.4),
           "pusher": (0.0, 0.6, 0.3)}
    frames = {"floor-1": ((0, 0, 1), (1, 0, 0), (0, 1, 0)),
              "floor-2": ((0, 0, 1), (1, 0, 0), (0, 1, 0)),
              "wall": ((0, 1, 0), (1, 0, 0), (0, 0, -1)),
              "pusher": ((1, 0, 0), (0, 1, 0), (0, 0, 1))}
    contacts = [Contact(k, mu, "rolling" if k == "pusher" else "sliding", pts[k], *frames[k])
                for k in pts]
    # the pusher point moves with theta_dot along +x: j = (axis . n, axis . t, axis . o)
    J_n = np.array([[0.0], [0.0], [0.0], [1.0]])
    zero = np.zeros((4, 1))
    g = np.array([0.0, 0.0, -1.0])
    cg = np.array([0.5, 0.5, 0.5])
    s = ContactSystem(3, tuple(contacts), (Joint("push", velocity=velocity),), J_n=J_n,
                      J_t=zero, J_o=zero, g_obj=np.concatenate([g, np.cross(cg, g)]))
    return s, pts, frames


def test_spatial_frictional_pushing():
    mu = 0.4
    s, pts, frames = pushed_box(mu)
    r = analyze(s)
    assert r.rank_ok and r.dimension == 3 and r.passive
    np.testing.assert_allclose(r.object_velocity, [1, 0, 0, 0, 0, 0], atol=EXACT_TOL)
    assert [d["direction"] for d in r.sliding_directions] == [[1.0, 0.0]] * 3
    c = np.array(r.contact_forces)
    F1, F2, Fw, Pn, Pt, Po = c
    # hand: x balance P_n = mu (F1 + F2 + Fw), y balance P_t + Fw = 0, z: F1 + F2 + P_o = mg
    assert Pn == pytest.approx(mu * (F1 + F2 + Fw))
    assert Pt + Fw == pytest.approx(0.0, abs=EXACT_TOL)
    assert F1 + F2 + Po == pytest.approx(1.0)
    assert r.position_efforts["push"] == pytest.approx(Pn)
    assert r.forces_ok and r.jammed_joints == ("push",)
    # second route for (35): push each extra unit force (the c_y direction o_i, the opposite
    # cone edge n_i + mu u_i) into the equilibrium and read the change of the pusher's effort
    from fscells.system import unit_wrench

    u = np.array([1.0, 0.0, 0.0])
    cols, Q = [], []
    for k in ("floor-1", "floor-2", "wall"):
        n = np.array(frames[k][0], float)
        Q.append(unit_wrench(pts[k], n - mu * u))
    for axis in frames["pusher"]:
        Q.append(unit_wrench(pts["pusher"], np.array(axis, float)))
    Q = np.column_stack(Q)
    extra_y = [unit_wrench(pts[k], np.array(frames[k][2], float)) for k in ("floor-1", "floor-2",
                                                                           "wall")]
    extra_z = [unit_wrench(pts[k], np.array(frames[k][0], float) + mu * u)
               for k in ("floor-1", "floor-2", "wall")]
    for w in extra_y + extra_z:
        dc = np.linalg.solve(Q, -w)
        cols.append(dc[3])  # delta tau = j_pusher,n * delta c_pusher,n, X = sgn(e) = +1
    np.testing.assert_allclose(r.jamming_matrix, [cols], atol=EXACT_TOL)
    # a non-zero c_y column (free sign) makes (39) feasible: jamming possible in 3D
    assert r.jamming_possible is True and not r.first_order_stable
    v = np.array(r.jamming_witness["c_y"] + r.jamming_witness["c_z"])
    assert (np.array(r.jamming_matrix) @ v)[0] > 0


def test_spatial_fixture_rejects_rolling_without_friction():
    with pytest.raises(InputError, match="rolling"):
        fixture_321((-0.2, -0.3, -1.0)).with_interactions({"wall-y": "rolling"})


def test_every_effort_subset_of_generic_system_is_listed():
    rng = np.random.default_rng(11)
    W, J = rng.normal(size=(6, 8)), rng.normal(size=(8, 4))
    sel = admissible_selections(W, J)
    assert set(sel) == set(itertools.combinations(range(4), 2))


# ---------------------------------------------------------------------------- symmetries


def _shift_reference(s, r):
    """The same system with moments about r instead of the world origin (a change of basis of
    q_dot: m' = m - r x f)."""
    T = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [r[1], -r[0], 1.0]])
    return ContactSystem(2, s.contacts, s.joints, T @ s.W_n, T @ s.W_t, None, s.J_n, s.J_t,
                         None, T @ s.g_obj, s.g_man)


@pytest.mark.parametrize("make", [lambda: block_finger_system(x=0.3),
                                  lambda: block_finger_system(x=1.2), lambda: tipping_system()])
def test_verdict_independent_of_the_moment_reference(make):
    s = make()
    a = analyze(s)
    b = analyze(_shift_reference(s, (1.7, -0.4)))
    np.testing.assert_allclose(b.contact_forces, a.contact_forces, rtol=SOLVE_TOL)
    np.testing.assert_allclose(b.jamming_matrix, a.jamming_matrix, rtol=SOLVE_TOL)
    assert b.first_order_stable == a.first_order_stable
    # the twist transforms contragrediently (W'^T q' = W^T q); a translation is unchanged
    T = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [-0.4, -1.7, 1.0]])
    np.testing.assert_allclose(b.object_velocity, np.linalg.solve(T.T, a.object_velocity),
                               atol=EXACT_TOL)


@pytest.mark.parametrize("k", [0.5, 3.0])
def test_forces_scale_with_the_load(k):
    a = analyze(block_finger_system(x=0.4))
    b = analyze(block_finger_system(x=0.4, mg=k))
    np.testing.assert_allclose(b.contact_forces, k * np.array(a.contact_forces), rtol=EXACT_TOL)
    np.testing.assert_allclose(b.jamming_matrix, a.jamming_matrix, rtol=EXACT_TOL)


@settings(deadline=None, max_examples=25)
@given(st.integers(0, 100_000))
def test_random_systems_give_consistent_reports(seed):
    """analyze never fails on a valid system, and 'stable' means every condition holds."""
    rng = np.random.default_rng(seed)
    dim = int(rng.choice([2, 3]))
    d = 3 if dim == 2 else 6
    nc, nj = int(rng.integers(1, 6)), int(rng.integers(0, 3))
    contacts = []
    for i in range(nc):
        inter = str(rng.choice(["rolling", "sliding", "breaking"]))
        mu = float(rng.choice([0.0, 0.3, 0.8])) if inter != "rolling" else 0.5
        contacts.append(Contact(f"c{i}", mu, inter))
    joints = [Joint(f"j{k}", "effort", effort=float(rng.normal())) if rng.random() < 0.4
              else Joint(f"j{k}", velocity=float(rng.normal())) for k in range(nj)]
    kw = dict(W_n=rng.normal(size=(d, nc)), W_t=rng.normal(size=(d, nc)),
              J_n=rng.normal(size=(nc, nj)), J_t=rng.normal(size=(nc, nj)),
              g_obj=rng.normal(size=d))
    if dim == 3:
        kw.update(W_o=rng.normal(size=(d, nc)), J_o=rng.normal(size=(nc, nj)))
    r = analyze(ContactSystem(dim, tuple(contacts), tuple(joints), **kw))
    doc = r.to_dict()
    assert doc["dimension"] == dim and len(doc["contacts"]) == nc
    if r.first_order_stable:
        assert r.rank_ok and r.forces_ok and r.jamming_possible is False and r.reasons == ()
        assert all(c > 0 for c, lab in zip(r.contact_forces, r.contact_force_labels,
                                           strict=True) if lab.endswith(":n"))
    else:
        assert r.reasons


@pytest.mark.parametrize("mu,sliding", [(0.0, None), (0.5, (1.0,))])
def test_parallel_normals_are_singular(mu, sliding):
    """Three palm contacts with one normal (0, 1): the columns (0, 1, x_k) of W_n (and the
    friction columns (-mu, 1, x_k) of W_Amu) span only a plane, so nothing fixes the horizontal
    motion or the contact forces: rank 2, (23)/(30) fail and c_A is undefined."""
    contacts = tuple(Contact(f"c{k}", mu, "sliding", (float(k), 0.0), (0.0, 1.0), (1.0, 0.0),
                             None, sliding) for k in range(3))
    r = analyze(ContactSystem(2, contacts, (), g_obj=(0.0, -1.0, -1.0)))
    assert (r.rank_W_A, r.rank_W_Amu) == (2, 2)
    assert not r.rank_ok and r.contact_forces is None and not r.first_order_stable
    assert any(s.startswith("(23)") for s in r.reasons)
    assert any(s.startswith("(30)") for s in r.reasons)


def test_admissible_selections_rejects_inconsistent_shapes():
    # J_A needs one row per constraint (column of W_A)
    with pytest.raises(InputError, match="J_A"):
        admissible_selections(np.eye(3), np.zeros((2, 1)))
    with pytest.raises(InputError, match="W_A"):
        admissible_selections([[1.0, "a"]], np.zeros((2, 1)))
    # consistent shapes: 4 constraints in the plane need one effort joint, the only joint
    W = np.hstack([np.eye(3), np.ones((3, 1))])
    assert admissible_selections(W, np.array([[0.0], [0.0], [0.0], [1.0]])) == ((0,),)

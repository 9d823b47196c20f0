"""Theorem 1 (sliding condition), eq. (22)-(23), and the LP routes that decide it."""

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fscells import GraspContact as Contact
from fscells import (
    Hand,
    InputError,
    friction_cone,
    resultant_wrench_space,
    revolute_jacobian,
    sliding_condition,
)
from fscells.grasp.envelope import EnvelopingGrasp, sphere, tsuzumi
from fscells.grasp.sliding import bounds_many
from quasistatic.cone import solve_lp, solve_lp_batch

MU = 0.3

#: Bounds from the exact (basis-enumeration) route vs a hand value: round-off only.
EXACT_LP_TOL = 1e-9

#: LP bounds vs brute-force vertex enumeration of the same polyhedron (both direct solves).
VERTEX_TOL = 1e-7

#: An interior-point route (Clarabel, cvxpy) meets its optimum to ~1e-8 relative.
IPM_TOL = 1e-6

#: Two routes, one interior-point, on random hands with O(10) N bounds (notes: < 1e-6 N).
ROUTES_TOL = 1e-5


def _one_contact(tau_cg=(0.0, 0.0), mu=MU):
    # joint at the origin, contact at (1, 0) pushing up (+y): tau = f_y * 1 m
    V = friction_cone([0.0, 1.0], mu=mu, edges=3)
    J = revolute_jacobian([[0.0, 0.0]], None, [1.0, 0.0], link=0)
    return Hand([1], [Contact(0, [1.0, 0.0], V, J)])


def test_single_contact_by_hand():
    # f_y = tau exactly, f_x in [-mu f_y, mu f_y] (the cone's edges n +- mu t, normalized)
    hand = _one_contact()
    tau = 2.0
    r = sliding_condition(hand, [tau], weight=-1.0, cg=[0.0, 0.0], axes=["x", "y", "m"])
    y, x, m = r.bound("y"), r.bound("x"), r.bound("m")
    assert (y.minimum, y.maximum) == pytest.approx((tau - 1.0, tau - 1.0))
    assert (x.minimum, x.maximum) == pytest.approx((-MU * tau, MU * tau))
    assert (m.minimum, m.maximum) == pytest.approx((tau, tau))  # (1, 0) x f = f_y
    assert y.verdict == "guaranteed to slide toward +" and y.sign == 1
    assert x.verdict == "may stop" and x.sign == 0
    low = sliding_condition(hand, [0.5], weight=-1.0, cg=[0.0, 0.0])
    assert low.bound("y").sign == -1  # the weight wins: slides down


def test_single_contact_equilibrium_and_admissible_external_space():
    hand = _one_contact()
    # CG at the contact itself (the contact on the CG's vertical): no moment, weight balanced
    space = resultant_wrench_space(hand, [1.0], weight=[0.0, -1.0], cg=[1.0, 0.0])
    assert space.holds_at_rest
    assert space.support([1.0, 0.0]) == pytest.approx(MU)
    assert space.support([0.0, 1.0]) == pytest.approx(0.0, abs=EXACT_LP_TOL)
    # eq. (23): an external force is resisted iff its opposite is a resultant
    assert space.external_contains([0.5 * MU, 0.0, 0.0])
    assert not space.external_contains([2 * MU, 0.0, 0.0])
    assert space.external_support([1.0, 0.0]) == pytest.approx(MU)
    assert not resultant_wrench_space(hand, [1.0], -1.0, [0.0, 0.0]).holds_at_rest  # m = 1


def test_infeasible_command_is_a_status():
    hand = _one_contact()
    r = sliding_condition(hand, [-1.0], weight=-1.0, cg=[0.0, 0.0])  # a push cannot pull
    assert r.feasible == (False,)
    assert np.isnan(r.bound("y").minimum) and r.bound("y").verdict == "infeasible"


@pytest.mark.parametrize("method", ["exact", "clarabel", "cvxpy"])
def test_unbounded_internal_force(method):
    # inward normal (-1, 0) points at the joint: the normal force makes no torque, so the
    # command (tau = f_y) cannot bound it: f_x in (-inf, -f_y / mu], f_y = tau exactly.
    # An unbounded LP still decides Theorem 1: both bounds are negative.
    V = friction_cone([-1.0, 0.0], mu=MU, edges=3)
    J = revolute_jacobian([[0.0, 0.0]], None, [1.0, 0.0], link=0)
    hand = Hand([1], [Contact(0, [1.0, 0.0], V, J)])
    tau = 0.1
    r = sliding_condition(hand, [tau], weight=-1.0, cg=[0.0, 0.0], method=method)
    assert r.bound("x").minimum == -np.inf
    assert r.bound("x").maximum == pytest.approx(-tau / MU, rel=IPM_TOL)
    assert r.bound("x").sign == -1
    assert (r.bound("y").minimum, r.bound("y").maximum) == pytest.approx((tau - 1, tau - 1))
    # with zero torque (and no weight) f = 0 is possible: x in (-inf, 0], "may stop"
    r0 = sliding_condition(hand, [0.0], weight=0.0, cg=[0.0, 0.0], method=method)
    assert r0.bound("x").minimum == -np.inf
    assert r0.bound("x").maximum == pytest.approx(0.0, abs=IPM_TOL)
    assert r0.bound("x").sign == 0


def _two_finger_planar(mu, cg_x=0.0, weight=-1.0, tau=1.0):
    # two one-joint fingers, mirror images in the y axis, pushing the object up and inward
    contacts = []
    for i, s in enumerate((-1.0, 1.0)):
        q = np.array([s * 1.0, 1.0])
        p = np.array([s * 0.3, 0.0])
        n = np.array([-s * 1.0, 1.0])  # inward and upward
        V = friction_cone(n, mu=mu, edges=4)
        J = revolute_jacobian([q], None, p, link=0)
        contacts.append(Contact(i, p, V, J))
    hand = Hand([1, 1], contacts)
    torques = [tau, -tau]  # the mirror image of a counterclockwise torque is clockwise
    return sliding_condition(hand, torques, weight, [cg_x, 0.0], axes=["x", "y", "m"])


def test_symmetric_two_finger_grasp_frictionless_by_hand():
    # mu = 0: each normal force is fixed by its torque, f = tau / arm along n; x cancels
    r = _two_finger_planar(mu=0.0)
    n = np.array([1.0, 1.0]) / np.sqrt(2)
    # arm of the left finger: (p - q) x n with p - q = (0.7, -1)
    arm = 0.7 * n[1] - (-1.0) * n[0]
    f = 1.0 / arm
    assert r.bound("x").minimum == pytest.approx(0.0, abs=EXACT_LP_TOL)
    assert r.bound("x").maximum == pytest.approx(0.0, abs=EXACT_LP_TOL)
    assert r.bound("y").minimum == pytest.approx(2 * f * n[1] - 1.0)
    assert r.bound("x").sign == 0 and r.bound("y").sign == 1


def test_symmetric_two_finger_grasp_symmetry_with_friction():
    r = _two_finger_planar(mu=MU)
    x, m = r.bound("x"), r.bound("m")
    # the mirror maps the grasp to itself: x and moment ranges are symmetric about 0
    assert x.minimum == pytest.approx(-x.maximum)
    assert m.minimum == pytest.approx(-m.maximum)
    assert x.sign == 0 and m.sign == 0
    # a mirrored CG mirrors the bounds: min_x(-c) = -max_x(c), y unchanged
    a, b = _two_finger_planar(MU, cg_x=0.1), _two_finger_planar(MU, cg_x=-0.1)
    assert a.bound("x").minimum == pytest.approx(-b.bound("x").maximum)
    assert a.bound("y").minimum == pytest.approx(b.bound("y").minimum)
    assert a.bound("m").minimum == pytest.approx(-b.bound("m").maximum)


def _random_spatial_hand(rng, fingers=2, joints=2, edges=4, pushing=False):
    """Random fingers, one contact per link. ``pushing``: each contact pushes roughly along
    its own joint's motion (a closing finger), which makes every LP bounded."""
    contacts = []
    for i in range(fingers):
        Q = rng.normal(size=(joints, 3))
        axes = rng.normal(size=(joints, 3))
        for k in range(joints):
            p = rng.normal(size=3)
            J = revolute_jacobian(Q, axes, p, link=k)
            if pushing:
                n = J[:, k] / np.linalg.norm(J[:, k]) + 0.2 * rng.normal(size=3)
                V = friction_cone(n, mu=0.3, edges=edges)
            else:
                V = friction_cone(rng.normal(size=3), mu=0.4, edges=edges)
            contacts.append(Contact(i, p, V, J))
    return Hand([joints] * fingers, contacts)


def _vertices(A, b):
    """Brute force: every basic feasible solution of A x = b, x >= 0 (all m-column subsets)."""
    m, n = A.shape
    out = []
    for B in itertools.combinations(range(n), m):
        AB = A[:, B]
        if abs(np.linalg.det(AB)) < 1e-10:
            continue
        xB = np.linalg.solve(AB, b)
        if np.all(xB >= -1e-10):
            x = np.zeros(n)
            x[list(B)] = xB
            out.append(x)
    return np.array(out)


def test_lp_bounds_against_brute_force_sampled_lambda():
    rng = np.random.default_rng(11)
    checked = 0
    for trial in range(8):
        hand = _random_spatial_hand(rng, pushing=trial % 4 != 0)
        A = hand.torque_map()
        lam0 = rng.exponential(size=hand.n_lambda)
        tau = A @ lam0  # a command some lambda >= 0 realizes
        cg = rng.normal(size=3)
        r = sliding_condition(hand, tau, [0.0, 0.0, -1.0], cg)
        verts = _vertices(A, tau)
        W = hand.wrench_map(cg)
        # samples: random convex combinations of vertices, plus lam0 itself
        weights = rng.dirichlet(np.ones(len(verts)), size=400)
        lams = np.vstack([weights @ verts, lam0])
        assert np.allclose(lams @ A.T, tau)
        forces = lams @ W[:3].T + np.array([0.0, 0.0, -1.0])
        vert_forces = verts @ W[:3].T + np.array([0.0, 0.0, -1.0])
        for j, a in enumerate("xyz"):
            bnd = r.bound(a)
            if not np.isfinite(bnd.minimum) or not np.isfinite(bnd.maximum):
                continue  # unbounded: the vertices do not bound the polyhedron
            checked += 1
            assert forces[:, j].min() >= bnd.minimum - VERTEX_TOL
            assert forces[:, j].max() <= bnd.maximum + VERTEX_TOL
            # a bounded LP attains its optimum at a vertex
            assert vert_forces[:, j].min() == pytest.approx(bnd.minimum, abs=VERTEX_TOL)
            assert vert_forces[:, j].max() == pytest.approx(bnd.maximum, abs=VERTEX_TOL)
            if bnd.sign == 1:
                assert forces[:, j].min() > 0
            if bnd.sign == -1:
                assert forces[:, j].max() < 0
            if bnd.sign == 0:
                assert vert_forces[:, j].min() <= 1e-7 <= vert_forces[:, j].max() + 2e-7
    assert checked >= 15


def test_routes_agree_on_random_hands():
    rng = np.random.default_rng(5)
    probs = []
    for _ in range(6):
        hand = _random_spatial_hand(rng, fingers=3, joints=2, edges=5)
        A = hand.torque_map()
        tau = A @ rng.exponential(size=hand.n_lambda)
        probs.append((A, hand.wrench_map(np.zeros(3)), tau, np.array([0, 0, -1.0, 0, 0, 0])))
    U = np.eye(6)[:4]
    out = {m: bounds_many(probs, U, m) for m in ("exact", "clarabel", "cvxpy")}
    for m in ("clarabel", "cvxpy"):
        for a, b in zip(out["exact"][:2], out[m][:2], strict=True):
            finite = np.isfinite(a)
            assert np.array_equal(finite, np.isfinite(b))
            assert a[finite] == pytest.approx(b[finite], rel=ROUTES_TOL, abs=ROUTES_TOL)


def test_routes_agree_on_the_envelope_example():
    g = EnvelopingGrasp(tsuzumi(r=0.1))
    for cg in ([0.0, 0.0, 0.0], [0.05, -0.08, 0.03]):
        hand = g.configure(cg)
        res = [sliding_condition(hand, g.torques, g.gravity, cg, method=m)
               for m in ("exact", "clarabel", "cvxpy")]
        for r in res[1:]:
            for a, b in zip(res[0].bounds, r.bounds, strict=True):
                want = (b.minimum, b.maximum)
                assert (a.minimum, a.maximum) == pytest.approx(want, abs=ROUTES_TOL)
                assert a.sign == b.sign


def test_orientations_outer_min_max():
    g = EnvelopingGrasp(sphere())
    h1, h2 = g.configure([0.0, 0.0, 0.0]), g.configure([0.0, 0.06, 0.0])
    both = sliding_condition([h1, h2], g.torques, g.gravity, [0.0, 0.0, 0.0])
    one = [sliding_condition(h, g.torques, g.gravity, [0.0, 0.0, 0.0]) for h in (h1, h2)]
    for a in "xyz":
        assert both.bound(a).minimum == min(r.bound(a).minimum for r in one)
        assert both.bound(a).maximum == max(r.bound(a).maximum for r in one)


def test_sliding_input_errors():
    hand = _one_contact()
    with pytest.raises(InputError, match="torques"):
        sliding_condition(hand, [1.0, 2.0], -1.0, [0.0, 0.0])
    with pytest.raises(InputError, match="cg"):
        sliding_condition(hand, [1.0], -1.0, [0.0, 0.0, 0.0])
    with pytest.raises(InputError, match="weight"):
        sliding_condition(hand, [1.0], [0.0, 0.0, -1.0], [0.0, 0.0])
    with pytest.raises(InputError, match="method"):
        sliding_condition(hand, [1.0], -1.0, [0.0, 0.0], method="simplex")
    with pytest.raises(InputError, match="axes"):
        sliding_condition(hand, [1.0], -1.0, [0.0, 0.0], axes=["q"])


# ---------------------------------------------------------------- the batched LP route in cone.py
def _status(r):
    return r.status, (r.objective if r.status == "optimal" else None)


@settings(deadline=None, max_examples=25)
@given(st.integers(0, 10_000), st.integers(1, 3))
def test_solve_lp_batch_matches_an_lp_solver(seed, m):
    rng = np.random.default_rng(seed)
    n = 7
    A = rng.normal(size=(m, n))
    if seed % 2:  # make the feasible set bounded half of the time
        A[0] = np.abs(A[0]) + 0.1
    b = A @ rng.exponential(size=n) if seed % 3 else rng.normal(size=m)
    Q = rng.normal(size=(3, n))
    batch = solve_lp_batch(Q[None], A[None], b[None])
    for j in range(3):
        ref = solve_lp(Q[j], A_eq=A, b_eq=b, method="clarabel")
        assert batch.status[0, j] == ref.status
        if ref.status == "optimal":
            assert batch.objective[0, j] == pytest.approx(ref.objective, rel=IPM_TOL, abs=IPM_TOL)


def test_solve_lp_batch_rank_deficient_falls_back():
    A = np.array([[[1.0, 1.0, 0.0], [2.0, 2.0, 0.0]]])  # rank 1 < m = 2
    r = solve_lp_batch([[1.0, 2.0, 0.0]], A, [[1.0, 2.0]])
    assert r.status[0, 0] == "optimal" and r.objective[0, 0] == pytest.approx(1.0, abs=IPM_TOL)
    assert r.method[0] == "clarabel"

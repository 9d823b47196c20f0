"""The grasp model of the enveloping-grasp paper: tau = J^T V lambda (eq. 1-21), cones."""

import numpy as np
import pytest

from fscells import GraspContact as Contact
from fscells import Hand, InputError, friction_cone, revolute_jacobian
from fscells.grasp.envelope import EnvelopingGrasp, sphere, symbolic_normal, tsuzumi
from fscells.grasp.grasp import MIN_CONE_EDGES

#: Two closed forms of the same O(1) geometry: round-off ~1e-15.
EXACT_TOL = 1e-12

#: The sympy-derived (lambdified) normal vs the geometric one: round-off of a few operations.
SYMBOLIC_TOL = 1e-10

#: A forward difference with step h = 1e-6 on O(1) geometry: truncation ~h.
FD_TOL = 1e-5


def _rot(axis, angle):
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


def test_single_planar_contact_torque_by_hand():
    # joint at the origin, contact at (0, 1): tau = (p - q) x f = 0 * f_y - 1 * f_x = -f_x
    V = friction_cone([1.0, 0.0], mu=0.5, edges=3)
    J = revolute_jacobian([[0.0, 0.0]], None, [0.0, 1.0], link=0)
    assert J.tolist() == [[-1.0], [0.0]]
    hand = Hand([1], [Contact(0, [0.0, 1.0], V, J)])
    lam = np.array([0.3, 1.0, 2.0])
    f = V @ lam
    assert hand.torque_map() @ lam == pytest.approx([-f[0]])
    # wrench about cg = (1, 0): moment (p - cg) x f = (-1)(f_y) - (1)(f_x)
    W = hand.wrench_map([1.0, 0.0])
    assert W @ lam == pytest.approx([f[0], f[1], -f[1] - f[0]])
    assert hand.contact_forces(lam)[0] == pytest.approx(f)


def test_planar_cone_fan_and_spatial_cone_angle():
    V2 = friction_cone([0.0, 1.0], mu=0.2, edges=5)
    t = np.array([1.0, 0.0])  # t = (n_y, -n_x)
    ends = np.array([[0.0, 1.0] + 0.2 * t, [0.0, 1.0] - 0.2 * t]).T
    ends /= np.linalg.norm(ends, axis=0)
    assert V2[:, [0, -1]] == pytest.approx(ends)
    alpha = np.pi / 18
    n = np.array([0.3, -0.4, 0.5])
    V3 = friction_cone(n, alpha=alpha, edges=7)
    cosines = (n / np.linalg.norm(n)) @ V3
    assert np.linalg.norm(V3, axis=0) == pytest.approx(np.ones(7))
    assert cosines == pytest.approx(np.full(7, np.cos(alpha)))
    # the edges average to the normal (a regular polygon around the axis)
    assert V3.mean(axis=1) / np.cos(alpha) == pytest.approx(n / np.linalg.norm(n))


def test_frictionless_cone_is_the_normal():
    V = friction_cone([0.0, 0.0, 2.0], mu=0.0, edges=4)
    assert V == pytest.approx(np.tile([[0.0], [0.0], [1.0]], (1, 4)))


@pytest.mark.parametrize("planar", [True, False])
def test_revolute_jacobian_against_finite_differences(planar):
    rng = np.random.default_rng(3)
    d = 2 if planar else 3
    Q = rng.normal(size=(3, d))
    axes = None if planar else rng.normal(size=(3, 3))
    p = rng.normal(size=d)
    J = revolute_jacobian(Q, axes, p, link=1)  # joints 0 and 1 move link 1
    assert J[:, 2] == pytest.approx(np.zeros(d))
    h = 1e-6
    for k in range(2):
        if planar:
            c, s = np.cos(h), np.sin(h)
            R = np.array([[c, -s], [s, c]])
        else:
            R = _rot(axes[k], h)
        moved = Q[k] + R @ (p - Q[k])
        assert (moved - p) / h == pytest.approx(J[:, k], abs=FD_TOL)


def test_virtual_work_tau_equals_jacobian_transpose_force():
    # tau . dq = f . dp for the massless finger (Assumption 2): tau = J^T f
    rng = np.random.default_rng(4)
    Q = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
    axes = np.array([[0.0, -1.0, 0.0], [0.0, -1.0, 0.0]])
    p = np.array([0.2, 0.0, -1.5])
    J = revolute_jacobian(Q, axes, p, link=1)
    f = rng.normal(size=3)
    dq = rng.normal(size=2)
    assert (J.T @ f) @ dq == pytest.approx(f @ (J @ dq))


def test_validation():
    V3 = friction_cone([0.0, 0.0, 1.0], mu=0.3, edges=4)
    with pytest.raises(InputError, match="edges"):
        Contact(0, [0.0, 0.0, 0.0], V3[:, :2], np.zeros((3, 1)))
    with pytest.raises(InputError, match="edges"):
        friction_cone([0.0, 1.0], mu=0.3, edges=MIN_CONE_EDGES - 1)
    with pytest.raises(InputError, match="jacobian"):
        Contact(0, [0.0, 0.0, 0.0], V3, np.zeros((2, 1)))
    with pytest.raises(InputError, match="alpha"):
        friction_cone([0.0, 1.0], alpha=2.0)
    with pytest.raises(InputError):
        friction_cone([0.0, 1.0], alpha=0.1, mu=0.1)
    c = Contact(1, [0.0, 0.0, 0.0], V3, np.zeros((3, 2)))
    with pytest.raises(InputError, match="finger"):
        Hand([2], [c])
    with pytest.raises(InputError, match="jacobian"):
        Hand([2, 3], [c])
    hand = Hand([1, 2], [c])
    with pytest.raises(InputError, match="torques"):
        hand.check_torques([1.0, 2.0])
    with pytest.raises(InputError):
        Contact(0, [0.0, np.nan, 0.0], V3, np.zeros((3, 1)))


@pytest.mark.parametrize("obj", [sphere(), tsuzumi(r=0.1), tsuzumi(r=0.3)])
def test_envelope_every_link_touches_tangentially(obj):
    g = EnvelopingGrasp(obj)
    cg = np.array([0.03, -0.04, 0.02])
    hand = g.configure(cg)
    assert hand is not None and hand.joints == (2, 2, 2)
    for i, (y_i, sigma) in enumerate(g.fingers):
        geo = g.finger_geometry(i, cg)
        rho, _ = obj.profile(y_i - cg[1])
        C = np.array([sigma * cg[0], cg[2]])
        for k in range(2):
            t, q, p = geo.directions[k], geo.joints[k], geo.contacts[k]
            # on the cross-section circle, inside the link, and the link tangent there
            assert np.linalg.norm(p - C) == pytest.approx(rho)
            assert 0 < geo.distances[k] <= g.link_length
            assert (p - C) @ t == pytest.approx(0.0, abs=EXACT_TOL)
            # the object lies on the inner (left) side of the link: the finger curls inward
            assert t[0] * (C - q)[1] - t[1] * (C - q)[0] > 0
        # link 2 starts at the end of link 1
        assert geo.joints[1] == pytest.approx(geo.joints[0] + g.link_length * geo.directions[0])


def test_sphere_contact_normals_point_to_the_centre():
    # the surface-of-revolution normal (radial, -rho') must reduce to (p - c) / R on a sphere
    g = EnvelopingGrasp(sphere(0.2))
    cg = np.array([0.02, 0.07, -0.03])
    hand = g.configure(cg)
    for c in hand.contacts:
        axis = c.edges.mean(axis=1)
        axis /= np.linalg.norm(axis)  # the cone's axis: the inward normal
        assert axis == pytest.approx((cg - c.position) / 0.2, abs=EXACT_TOL)
        assert np.linalg.norm(c.position - cg) == pytest.approx(0.2)


def test_envelope_torque_map_is_jacobian_transpose():
    g = EnvelopingGrasp(tsuzumi(r=0.1))
    hand = g.configure([0.0, 0.02, 0.0])
    A = hand.torque_map()
    # the first link's contact loads only its finger's first joint (eq. 15: block structure)
    c0 = hand.contacts[0]
    assert np.count_nonzero(A[:, : c0.n_edges][1:]) == 0
    assert A[0, : c0.n_edges] == pytest.approx(c0.jacobian[:, 0] @ c0.edges)


def test_outside_u_g_is_none():
    g = EnvelopingGrasp(sphere(0.2))
    assert g.configure([0.0, 0.3, 0.0]) is None  # the plane y = 0 misses the sphere
    assert g.configure([0.0, 0.0, 2.0]) is None  # above the palm: no tangent
    with pytest.raises(InputError):
        g.configure([0.0, 0.0])
    with pytest.raises(InputError, match="torques"):
        EnvelopingGrasp(sphere(), torques=[1.0, 2.0])


@pytest.mark.parametrize("obj", [sphere(), tsuzumi(r=0.1), tsuzumi(r=0.3)])
def test_contact_normals_match_the_sympy_gradient(obj):
    normal = symbolic_normal(obj)
    g = EnvelopingGrasp(obj)
    rng = np.random.default_rng(8)
    for _ in range(3):
        cg = rng.uniform(-0.05, 0.05, size=3)
        hand = g.configure(cg)
        ok, A, W = g.configure_batch([cg])
        assert ok[0] and hand is not None
        # the vectorized route builds the same matrices as the per-contact one
        assert A[0] == pytest.approx(hand.torque_map(), abs=EXACT_TOL)
        assert W[0] == pytest.approx(hand.wrench_map(cg), abs=EXACT_TOL)
        for c in hand.contacts:
            axis = c.edges.mean(axis=1)
            want = normal(c.position, cg)
            assert -axis / np.linalg.norm(axis) == pytest.approx(want, abs=SYMBOLIC_TOL)

"""Configuration-space wrenches (eq. 2.1-2.2): hand cases, sign conventions, work pairing."""

import numpy as np
import pytest

from quasistatic import (
    InputError,
    cone_combination,
    contact_wrench,
    friction_cone_edges,
    gravity_wrench,
    normal_wrench,
    tangent_of,
    tangent_wrench,
)


def test_hand_cases():
    # a unit +y force 2 to the right of the CG: ccw torque 2, divided by rho = 4
    np.testing.assert_allclose(contact_wrench([3, 1], [0, 1], [1, 1], 4.0), [0, 1, 0.5])
    np.testing.assert_allclose(tangent_of([0, 1]), [1, 0])  # palm below: t = +x
    np.testing.assert_allclose(tangent_of([-1, 0]), [0, 1])
    np.testing.assert_allclose(normal_wrench([0, -1], [0, 2], [0, 0], 1.0), [0, 1, 0])
    np.testing.assert_allclose(tangent_wrench([0, -1], [0, 1], [0, 0], 1.0), [1, 0, 1])
    np.testing.assert_allclose(gravity_wrench(2.0), [0, -2, 0])


def test_friction_edges_and_mu_zero():
    E = friction_cone_edges([0, -1], [0, 1], 0.5, [0, 0], 1.0)
    N = normal_wrench([0, -1], [0, 1], [0, 0], 1.0)
    T = tangent_wrench([0, -1], [0, 1], [0, 0], 1.0)
    np.testing.assert_allclose(E[:, 0], N + 0.5 * T)
    np.testing.assert_allclose(E[:, 1], N - 0.5 * T)
    E0 = friction_cone_edges([0, -1], [0, 1], 0.0, [0, 0], 1.0)
    np.testing.assert_allclose(E0[:, 0], E0[:, 1])
    M = cone_combination([E, E0])
    assert M.shape == (3, 4)


def test_power_pairing_with_twists():
    """N . a is the contact point's normal speed for a twist a = (v_cg, rho * omega)."""
    rng = np.random.default_rng(11)
    for _ in range(50):
        p, cg, n = rng.normal(size=2), rng.normal(size=2), rng.normal(size=2)
        n /= np.linalg.norm(n)
        rho = rng.uniform(0.3, 3.0)
        v, omega = rng.normal(size=2), rng.normal()
        a = np.array([v[0], v[1], rho * omega])
        d = p - cg
        vp = v + omega * np.array([-d[1], d[0]])
        t = tangent_of(n)
        assert normal_wrench(p, n, cg, rho) @ a == pytest.approx(vp @ n)
        assert tangent_wrench(p, n, cg, rho) @ a == pytest.approx(vp @ t)


def test_bad_inputs():
    with pytest.raises(InputError, match="mu: got -0.1"):
        friction_cone_edges([0, 0], [0, 1], -0.1, [0, 0], 1.0)
    with pytest.raises(InputError, match="non-zero direction"):
        normal_wrench([0, 0], [0, 0], [0, 0], 1.0)
    with pytest.raises(InputError, match="rho"):
        contact_wrench([0, 0], [0, 1], [0, 0], 0.0)
    with pytest.raises(InputError, match="at least one cone"):
        cone_combination([])
    # not numbers: InputError naming the field, never a bare TypeError from numpy
    for mu in ("0.3", None, True, float("nan")):
        with pytest.raises(InputError, match="mu: got"):
            friction_cone_edges([0, 0], [0, 1], mu, [0, 0], 1.0)
    for rho in ("1", None, True, float("inf")):
        with pytest.raises(InputError, match="rho: got"):
            contact_wrench([0, 0], [0, 1], [0, 0], rho)

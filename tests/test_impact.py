"""Vertex impacts with restitution (eq. 2.4-2.10 of the thesis), eq. 6.5 and the escape test."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from quasistatic import InputError, builtin_part
from quasistatic.dynamics import (
    cspace_normal,
    escape_test,
    impact_angle,
    kinetic_energy_ratio,
    part_impact,
    symbolic_impulse,
    tumble_barrier,
    vertex_impact,
)

#: Identities below are exact in real arithmetic; 1e-9 (relative) covers the rounding of a
#: handful of float operations on O(1)-O(10) inputs with a wide margin.
EXACT = 1e-9

finite = st.floats(-10.0, 10.0, allow_nan=False)
restitution = st.floats(0.0, 1.0)
lever = st.floats(0.01, 5.0)
rho_s = st.floats(0.05, 5.0)
angle = st.floats(-math.pi, math.pi)


@settings(deadline=None, max_examples=200)
@given(finite, finite, finite, lever, angle, rho_s, restitution)
def test_normal_velocity_reverses_scaled_by_e(vt, vn, w, lev, gam, rho, e):
    v = [vt, vn, w]
    r = vertex_impact(v, lev, gam, rho, e)
    n = np.asarray(r.normal)
    if not r.approaching:
        assert r.velocity_after == r.velocity_before and r.energy_ratio == 1.0
        return
    assert n @ np.asarray(r.velocity_after) == pytest.approx(
        -e * (n @ np.asarray(v)), abs=EXACT * (1 + np.linalg.norm(v))
    )
    # the contact point's own normal speed too (eq. 2.5): v_nc+ = -e v_nc-
    vnc = vn + lev * (w / rho) * math.sin(gam)
    assert r.contact_normal_speed_after == pytest.approx(-e * vnc, abs=EXACT * (1 + abs(vnc)))
    # the component orthogonal to n-hat is untouched, so is v_t (frictionless palm)
    perp_before = np.asarray(v) - (n @ np.asarray(v)) * n
    perp_after = np.asarray(r.velocity_after) - (n @ np.asarray(r.velocity_after)) * n
    np.testing.assert_allclose(perp_after, perp_before, atol=EXACT * (1 + np.linalg.norm(v)))
    assert r.velocity_after[0] == pytest.approx(vt, abs=EXACT)


@settings(deadline=None, max_examples=200)
@given(finite, finite, finite, lever, angle, rho_s)
def test_elastic_impact_conserves_energy(vt, vn, w, lev, gam, rho):
    r = vertex_impact([vt, vn, w], lev, gam, rho, 1.0)
    assert r.kinetic_energy_after == pytest.approx(r.kinetic_energy_before, rel=EXACT, abs=EXACT)


@settings(deadline=None, max_examples=200)
@given(finite, finite, finite, lever, angle, rho_s, restitution)
def test_energy_ratio_is_eq_6_5(vt, vn, w, lev, gam, rho, e):
    v = [vt, vn, w]
    r = vertex_impact(v, lev, gam, rho, e)
    if not r.approaching or np.linalg.norm(v) < 1e-3:
        return
    alpha = impact_angle(v, r.normal)
    assert alpha == pytest.approx(r.alpha, abs=EXACT)
    assert r.energy_ratio == pytest.approx(kinetic_energy_ratio(alpha, e), abs=EXACT)
    assert e * e - EXACT <= r.energy_ratio <= 1.0 + EXACT  # dissipative, at most e^2 lost


@pytest.mark.parametrize("e", [0.0, 0.1, 0.5, 1.0])
@pytest.mark.parametrize("rho", [0.5, 1.0, 2.0])
def test_gamma_zero_flat_drop_keeps_e_squared(e, rho):
    # gamma = 0: the vertex under the CG, n-hat = (0, 1, 0); a pure drop bounces at e.
    r = vertex_impact([0.0, -3.0, 0.0], 2.0, 0.0, rho, e)
    assert r.normal == (0.0, 1.0, 0.0)
    assert r.energy_ratio == pytest.approx(e * e, abs=EXACT)
    assert r.velocity_after == pytest.approx((0.0, 3.0 * e, 0.0), abs=EXACT)
    assert r.impulse[2] == 0.0  # no moment arm: no angular impulse


@pytest.mark.parametrize("gam", [0.3, -1.1, 2.0])
def test_head_on_approach_keeps_e_squared_for_any_gamma(gam):
    n = cspace_normal(1.5, gam, 0.7)
    r = vertex_impact(-2.0 * n, 1.5, gam, 0.7, 0.3)
    assert r.alpha == pytest.approx(0.0, abs=EXACT)
    assert r.energy_ratio == pytest.approx(0.09, abs=EXACT)


def test_eq_2_8_follows_from_eq_2_9_symbolically():
    import sympy as sp

    d = symbolic_impulse()
    m, rho, l_, gamma, e, v_t, v_n, w = d["symbols"]
    # eq. 2.9: dv = -(1 + e)(n^T v) n with n = rho/sqrt(rho^2 + l^2 sin^2) (0, 1, l sin/rho)
    c2 = rho**2 + l_**2 * sp.sin(gamma) ** 2
    n = sp.Matrix([0, rho, l_ * sp.sin(gamma)]) / sp.sqrt(c2)
    v = sp.Matrix([v_t, v_n, w])
    dv_29 = -(1 + e) * (n.T * v)[0] * n
    assert sp.simplify(d["dv"] - dv_29) == sp.zeros(3, 1)
    # and the printed eq. 2.8 itself: P_n = -(1 + e) m rho^2/(rho^2 + l^2 sin^2) v_nc-
    v_nc = v_n + l_ * (w / rho) * sp.sin(gamma)
    assert sp.simplify(d["P_n"] + (1 + e) * m * rho**2 / c2 * v_nc) == 0
    assert sp.simplify(d["P_omega"] - l_ * sp.sin(gamma) * d["P_n"]) == 0


def test_eq_2_8_lambdified_matches_numeric_impact_on_seeded_inputs():
    f = symbolic_impulse()["dv_func"]
    rng = np.random.default_rng(11)
    for _ in range(200):
        m, rho, lev = rng.uniform(0.1, 3.0, size=3)
        gam = rng.uniform(-math.pi, math.pi)
        e = rng.uniform(0, 1)
        v = rng.normal(size=3) * 2
        r = vertex_impact(v, lev, gam, rho, e, mass=m)
        if not r.approaching:
            continue
        dv_sym = np.asarray(f(m, rho, lev, gam, e, *v))
        np.testing.assert_allclose(np.asarray(r.velocity_after) - v, dv_sym, atol=EXACT)
        # impulses of eq. 2.4 from the numeric route
        np.testing.assert_allclose(r.impulse, [0.0, m * dv_sym[1], m * rho * dv_sym[2]], atol=EXACT)


def test_part_impact_frame_change():
    rect = builtin_part("rectangle-3x2")  # CG (1.5, 1); vertex 0 = (0, 0)
    rho = rect.radius_of_gyration
    # falling straight down, rotating ccw, vertex 0 hits the floor (n = +y, t = +x)
    r = part_impact(rect, rect.vertices[0], [0, 2], [0.0, -1.0, 0.4], 0.2)
    assert r.lever == pytest.approx(math.hypot(1.5, 1.0))
    # p - c = (-1.5, -1) = l (sin g t - cos g n): sin g = -1.5/l, cos g = 1/l
    assert r.gamma == pytest.approx(math.atan2(-1.5, 1.0))
    assert r.velocity_before == pytest.approx((0.0, -1.0, 0.4 * rho))
    # the vertex velocity: v + omega x r = (0, -1) + 0.4 (1, -1.5) -> v_nc = -1.6
    vnc = -1.0 + 0.4 * (-1.5)
    assert r.contact_normal_speed_after == pytest.approx(-0.2 * vnc)


def test_separating_contact_has_no_impulse():
    r = vertex_impact([1.0, 0.5, 0.0], 1.0, 0.2, 1.0, 0.5)
    assert not r.approaching and r.impulse == (0.0, 0.0, 0.0) and r.alpha is None
    d = r.to_dict()
    assert d["approaching"] is False and d["kinetic_energy_after"] == d["kinetic_energy_before"]


def test_escape_barrier_of_the_rectangle():
    rect = builtin_part("rectangle-3x2")
    # long edge 0 (CG height 1), pivot over vertex 1 = (3, 0): barrier m g (sqrt(3.25) - 1)
    b = tumble_barrier(rect, 0, 1, mass=2.0, gravity=98.0)
    assert b == pytest.approx(2.0 * 98.0 * (math.sqrt(3.25) - 1.0))
    assert not escape_test(rect, 0, 1, b * 0.999, mass=2.0, gravity=98.0).escapes
    res = escape_test(rect, 0, 1, b * 1.001, mass=2.0, gravity=98.0)
    assert res.escapes and res.margin < 0 and res.to_dict()["barrier"] == pytest.approx(b)
    # a short edge (CG height 1.5): lower barrier, sqrt(3.25) - 1.5
    assert tumble_barrier(rect, 1, 2, gravity=1.0) == pytest.approx(math.sqrt(3.25) - 1.5)
    # exactly at the barrier the part does not escape (strict inequality)
    assert not escape_test(rect, 0, 1, b, mass=2.0, gravity=98.0).escapes


@pytest.mark.parametrize(
    ("call", "field"),
    [
        (lambda: vertex_impact([0, -1], 1, 0, 1, 0.5), "velocity"),
        (lambda: vertex_impact([0, -1, 0], -1, 0, 1, 0.5), "lever"),
        (lambda: vertex_impact([0, -1, 0], 1, 0, 0, 0.5), "rho"),
        (lambda: vertex_impact([0, -1, 0], 1, 0, 1, 1.5), "restitution"),
        (lambda: vertex_impact([0, -1, 0], 1, 0, 1, "x"), "restitution"),
        (lambda: vertex_impact([0, -1, 0], 1, 0, 1, 0.5, mass=0), "mass"),
        (lambda: vertex_impact([0, float("nan"), 0], 1, 0, 1, 0.5), "velocity"),
        (lambda: kinetic_energy_ratio(2.0, 0.5), "alpha"),
        (lambda: impact_angle([0, 1, 0], [0, 1, 0]), "velocity"),
        (lambda: tumble_barrier(builtin_part("rectangle-3x2"), 0, 2), "vertex"),
        (lambda: tumble_barrier(builtin_part("rectangle-3x2"), 9, 0), "edge"),
        (lambda: tumble_barrier(builtin_part("rectangle-3x2"), 0, 0, gravity=-1), "gravity"),
        (lambda: escape_test(builtin_part("rectangle-3x2"), 0, 0, -1.0), "kinetic_energy"),
        (lambda: part_impact("rect", [0, 0], [0, 1], [0, -1, 0], 0.5), "part"),
        (lambda: part_impact(builtin_part("square"), [0, 0], [0, 0], [0, -1, 0], 0.5), "normal"),
    ],
)
def test_bad_input_names_the_field(call, field):
    with pytest.raises(InputError) as info:
        call()
    assert info.value.field == field

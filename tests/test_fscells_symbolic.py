"""The symbolic route of fscells (issue 3, item 6): c_A, the jamming matrix, C-functions.

Known answers: eq. (43) of the FS-cell paper, the singularity x = 3/4, the FS-cell (0, 3/4), the
cone claims of the jamming example (x = 2.0 and 1.0), hand-derived frictionless cases; two
independent routes agreeing: the lambdified symbolic route vs numpy on matrices built with
``quasistatic.wrench`` (CG reference, radius of gyration: a different moment reference than the
symbolic route's world origin), and vs the numeric teammate's ``analyze``.
"""

from __future__ import annotations

import functools
import importlib
import math

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from fscells.block_finger_symbolic import (
    ALPHA,
    BETA,
    MG,
    MU,
    THETA,
    X,
    block_finger_configuration_system,
    block_finger_lambdified,
    block_finger_symbolic_system,
    compare_with_paper,
    derive_block_finger,
    paper_equations,
)
from fscells.cfunctions import (
    passive_sets,
    physical_cfunctions,
    polynomial_sign_form,
    tan_half_angle,
)
from fscells.symbolic import (
    SymbolicContact,
    SymbolicSystem,
    applicable_intensities,
    friction_matrices,
    jamming_feasible,
    lambdify_fscell,
    sliding_velocities,
    symbolic_jamming_matrix,
)
from fscells.symbolic_planar import PlanarContact, PlanarJoint, planar_symbolic_system
from quasistatic.cone import solve_lp
from quasistatic.errors import InputError
from quasistatic.wrench import contact_wrench

#: Agreement of two floating-point routes on well-conditioned 3x3 / 6x6 solves (each ~1e-14
#: relative; 1e-8 leaves room for the conditioning of random systems).
ROUTE_TOL = 1e-8
#: Same, against the numeric teammate's report (its own solves and rounding to report floats).
API_TOL = 1e-7
#: Exact-arithmetic identities evaluated in floating point (a few roundings only).
EXACT_TOL = 1e-12
#: Interior-point LP slack: above SLACK_FEASIBLE a strict solution exists; below SLACK_ZERO the
#: optimum is 0 up to Clarabel's tolerance (~1e-8); in between the test would be ambiguous.
SLACK_FEASIBLE, SLACK_ZERO = 1e-6, 1e-7
#: |value| below which a sign comparison is skipped (the point is on the zero set).
SIGN_ZERO = 1e-9
#: Sample points closer than this to a cell boundary (x = 3/4, x = 1 in paper units, scaled) are
#: skipped in verdict comparisons: there the verdict depends on each route's own tolerance.
BOUNDARY_MARGIN = 1e-3

PAPER = {"mu": 0.5, "alpha": 1.0, "beta": 2.0, "mg": 1.0}


# -------------------------------------------------------------------------------------------
# independent numeric route: the example's matrices with quasistatic.wrench (CG, rho)
# -------------------------------------------------------------------------------------------
def numeric_block_finger(x, mu, alpha, beta, mg, rho=1.7):
    """W_Amu, J_Amu, W_z, J_z, g_obj with moments about the CG divided by rho (not the origin)."""
    th = math.atan2(alpha, x)
    cg = np.array([x + beta / 2.0, alpha / 2.0])
    n3 = np.array([math.sin(th), -math.cos(th)])
    t3 = np.array([n3[1], -n3[0]])
    palm_n, palm_t = np.array([0.0, 1.0]), np.array([1.0, 0.0])
    pts = [np.array([x, 0.0]), np.array([x + beta, 0.0]), np.array([x, alpha])]
    # the block slides right on the palm (+t) and out along the finger (-t3): eq. (27)
    act = [palm_n - mu * palm_t, palm_n - mu * palm_t, n3 + mu * t3]
    opp = [palm_n + mu * palm_t, palm_n + mu * palm_t, n3 - mu * t3]
    W = np.column_stack([contact_wrench(p, f, cg, rho) for p, f in zip(pts, act, strict=True)])
    Z = np.column_stack([contact_wrench(p, f, cg, rho) for p, f in zip(pts, opp, strict=True)])
    # the finger joint at 0: the torque of -force at p3; the jacobian row is (p3 x f)
    J = np.array([0.0, 0.0, pts[2][0] * act[2][1] - pts[2][1] * act[2][0]])
    Jz = np.array([0.0, 0.0, pts[2][0] * opp[2][1] - pts[2][1] * opp[2][0]])
    g = contact_wrench(cg, [0.0, -mg], cg, rho)
    return W, J, Z, Jz, g


def numeric_c_and_jam(x, mu, alpha, beta, mg):
    W, J, Z, Jz, g = numeric_block_finger(x, mu, alpha, beta, mg)
    c = np.linalg.solve(W, -g)
    jam = -(Jz - J @ np.linalg.solve(W, Z))  # X = -1 (clockwise), E_J = 1
    return c, jam


def random_params(rng, n):
    """Seeded random example parameters away from the boundaries of the cell."""
    out = []
    while len(out) < n:
        mu = rng.uniform(0.1, 0.9)
        alpha = rng.uniform(0.5, 2.0)
        beta = rng.uniform(0.5, 3.0)
        mg = rng.uniform(0.5, 3.0)
        x = rng.uniform(0.05, 3.0)
        xs = alpha * (1 - mu**2) / (2 * mu)
        x1 = alpha * (2 * alpha * mu + beta * (1 - mu**2)) / (2 * mu * (alpha * mu + beta))
        if min(abs(x - xs), abs(x - x1)) < 0.02 * alpha:
            continue
        out.append((x, alpha, beta, mu, mg))
    return out


# -------------------------------------------------------------------------------------------
# the worked example (Fig. 4) against the paper
# -------------------------------------------------------------------------------------------
def test_c_A_matches_eq_43_exactly():
    D = derive_block_finger()
    P = paper_equations()["c_A"]
    for ours, theirs in zip(D.c_A_paper_values, P, strict=True):
        assert sp.simplify(ours - theirs) == 0


def test_jamming_matrix_vs_eq_44():
    """Entries 1-2 agree with eq. (44); entry 3 differs by the factor 2x + 1 (> 0 for x > 0),
    see notes/fscells-block-finger.md: recomputed by Cramer's rule here."""
    D = derive_block_finger()
    P = paper_equations()["jamming"]
    J = D.jamming_paper_values
    assert sp.simplify(J[0] - P[0]) == 0 and sp.simplify(J[1] - P[1]) == 0
    assert sp.simplify(J[2] / P[2] - (2 * X + 1)) == 0
    # independent: third entry = gamma (1 - r), r = det[q1, q2, z3] / det[q1, q2, q3]
    for x in (0.2, 0.5, 1.3, 2.7):
        W, Jr, Z, Jz, g = numeric_block_finger(x, 0.5, 1.0, 2.0, 1.0, rho=1.0)
        r = np.linalg.det(np.column_stack([W[:, 0], W[:, 1], Z[:, 2]])) / np.linalg.det(W)
        gamma = math.hypot(x, 1.0)
        assert float(J[2].subs(X, x)) == pytest.approx(gamma * (1 - r), rel=1e-12)
        assert float(J[2].subs(X, x)) == pytest.approx((2 * x + 1) * gamma / (2 * x - 1.5))


def test_singular_at_three_quarters_and_sign_changes():
    D = derive_block_finger()
    det = D.det_W_Amu.subs({MU: sp.Rational(1, 2), ALPHA: 1, BETA: 2})
    assert det.subs(X, sp.Rational(3, 4)) == 0
    assert det.subs(X, sp.Rational(1, 2)) > 0 > det.subs(X, 1)
    c = D.c_A_paper_values
    assert sp.simplify(c[1].subs(X, 1)) == 0  # palm-right force vanishes at x = 1
    assert all(sp.simplify(e.subs({X: sp.Rational(1, 2), MG: 1})) > 0 for e in c)
    assert sp.simplify(c[0].subs({X: sp.Rational(9, 10), MG: 1})) < 0
    lf = block_finger_lambdified()
    assert not bool(lf.classify(0.75, 1.0, 2.0, 0.5, 1.0).rank_ok)
    assert D.singular_x == (ALPHA * (1 - MU**2) / (2 * MU),)


def test_fs_cell_is_open_interval_0_to_three_quarters():
    D = derive_block_finger()
    assert D.fs_cell_paper_values == sp.Interval.open(0, sp.Rational(3, 4))
    lf = block_finger_lambdified()
    xs = np.array([0.01, 0.3, 0.7, 0.749, 0.751, 0.8, 1.5, 2.5])
    v = lf.classify(xs, 1.0, 2.0, 0.5, 1.0)
    assert v.first_order_stable.tolist() == [True] * 4 + [False] * 4
    assert v.jamming_possible.tolist() == [False] * 4 + [True] * 4


def test_active_cone_edges_parallel_exactly_at_singularity():
    for x, parallel in ((0.75, True), (0.5, False), (1.0, False)):
        W, *_ = numeric_block_finger(x, 0.5, 1.0, 2.0, 1.0)
        cross = W[0, 0] * W[1, 2] - W[1, 0] * W[0, 2]
        assert (abs(cross) < EXACT_TOL) == parallel


def test_cones_see_each_other_thresholds_by_direct_sweep():
    """Nguyen's test evaluated numerically on a sweep with the numeric teammate's predicate
    (fscells.closure), against the sympy thresholds alpha/mu and Omata's x."""
    closure = importlib.import_module("fscells.closure")
    see = closure.cones_see_each_other
    mu, alpha, beta = 0.5, 1.0, 2.0
    xs = np.arange(0.005, 4.0, 0.01)  # grid points never on a threshold
    first_pair, first_omata = None, None
    up = np.array([0.0, 1.0])
    for x in xs:
        th = math.atan2(alpha, x)
        n3 = np.array([math.sin(th), -math.cos(th)])
        p1, p2, p3 = (x, 0.0), (x + beta, 0.0), (x, alpha)
        for sign in (1.0, -1.0):  # the cones and the negative cones
            # palm-right/finger and palm/palm never see each other
            assert not see(p2, sign * up, mu, p3, sign * n3, mu)
            assert not see(p1, sign * up, mu, p2, sign * up, mu)
        assert not see(p1, -up, mu, p3, -n3, mu)
        if first_pair is None and see(p1, up, mu, p3, n3, mu):
            first_pair = x
        # Omata: apex where the outer edges (-mu, 1) at p1 and (mu, 1) at p2 meet
        A = np.array([[-mu, -mu], [1.0, -1.0]])
        s = np.linalg.solve(A, np.array(p2) - np.array(p1))
        apex = np.array(p1) + s[0] * np.array([-mu, 1.0])
        np.testing.assert_allclose(apex, closure.omata_apex(p1, p2, up, mu), atol=EXACT_TOL)
        assert apex[0] == pytest.approx(x + beta / 2) and apex[1] == pytest.approx(-2.0)
        if first_omata is None and see(apex, up, mu, p3, n3, mu):
            first_omata = x
    assert first_pair == pytest.approx(2.005, abs=EXACT_TOL)  # first grid point beyond 2.0
    assert first_omata == pytest.approx(1.005, abs=EXACT_TOL)
    D = derive_block_finger()
    assert D.see_each_other_x == ALPHA / MU
    assert sp.simplify(D.omata_x.subs({MU: sp.Rational(1, 2), ALPHA: 1, BETA: 2})) == 1


def test_compare_with_paper_records_every_item():
    items = {c.item: c for c in compare_with_paper()}
    assert not items["eq. (41)-(42) W_n"].agrees  # +gamma printed; -gamma derived
    assert "sign convention" in items["eq. (41)-(42) W_t"].remark
    for key in ("W_Amu", "J_Amu", "W_z", "J_z", "J_n", "J_t", "minus_g_obj"):
        assert items[f"eq. (41)-(42) {key}"].agrees
    assert items["eq. (43) c_A (mu=1/2, alpha=1, beta=2)"].agrees
    assert not items["eq. (44) jamming (mu=1/2, alpha=1, beta=2)"].agrees
    for k in ("FS-cell", "W_Amu singular at x = 3/4", "active cone edges parallel at x = 3/4",
              "Omata's cone & finger cone see each other beyond",
              "finger & palm-left cones first see each other beyond"):
        assert items[k].agrees


def test_sliding_directions_come_from_eq_4():
    S = block_finger_symbolic_system()
    assert [c.slide for c in S.contacts] == [(1, 0), (1, 0), (-1, 0)]
    v = derive_block_finger().sliding_velocity
    om = sp.Symbol("omega", positive=True)
    # the block's speed xdot = omega gamma^2 / alpha (palm) and -xdot cos(theta) on the finger
    assert sp.simplify(v["palm-left"][0] - om * (X**2 + ALPHA**2) / ALPHA) == 0
    assert v["finger"][0].is_negative and v["palm-right"][0].is_positive


# -------------------------------------------------------------------------------------------
# lambdified vs numeric, seeded random parameters
# -------------------------------------------------------------------------------------------
def test_lambdified_matches_independent_numpy_route():
    rng = np.random.default_rng(20240603)
    lf = block_finger_lambdified()
    pts = random_params(rng, 40)
    arr = np.array(pts).T
    C = lf.contact_forces(*arr)
    J = lf.jamming_matrix(*arr)
    for k, (x, alpha, beta, mu, mg) in enumerate(pts):
        c, jam = numeric_c_and_jam(x, mu, alpha, beta, mg)
        np.testing.assert_allclose(C[k], c, rtol=ROUTE_TOL, atol=ROUTE_TOL)
        np.testing.assert_allclose(J[k, 0], jam, rtol=ROUTE_TOL, atol=ROUTE_TOL)


def test_lambdified_is_vectorized_and_broadcasts():
    lf = block_finger_lambdified()
    xs = np.linspace(0.1, 2.0, 7)
    C = lf.contact_forces(xs, 1.0, 2.0, 0.5, 1.0)
    assert C.shape == (7, 3)
    for k, x in enumerate(xs):
        np.testing.assert_allclose(C[k], lf.contact_forces(x, 1.0, 2.0, 0.5, 1.0))
    assert lf.jamming_matrix(xs[:, None], 1.0, 2.0, np.array([0.3, 0.5]), 1.0).shape == (7, 2, 1, 3)


def _numeric_api():
    """The numeric route's analyze + block_finger_system (imported, never skipped: a broken
    numeric module must fail these comparisons, not hide them)."""
    from fscells.analysis import analyze
    from fscells.example import block_finger_system

    return analyze, block_finger_system


def _report_dict(rep):
    return rep.to_dict() if hasattr(rep, "to_dict") else dict(rep)


def test_symbolic_vs_numeric_analyze_random_parameters():
    analyze, block_finger_system = _numeric_api()
    rng = np.random.default_rng(7)
    lf = block_finger_lambdified()
    pts = random_params(rng, 25)
    arr = np.array(pts).T
    C = lf.contact_forces(*arr)
    J = lf.jamming_matrix(*arr)
    V = lf.classify(*arr)
    for k, (x, alpha, beta, mu, mg) in enumerate(pts):
        rep = _report_dict(analyze(block_finger_system(x=x, mu=mu, alpha=alpha, beta=beta,
                                                       mg=mg)))
        assert rep["contacts"] == ["palm-left", "palm-right", "finger"]
        np.testing.assert_allclose(rep["contact_forces"], C[k], rtol=API_TOL, atol=API_TOL)
        np.testing.assert_allclose(np.asarray(rep["jamming_matrix"], dtype=float), J[k],
                                   rtol=API_TOL, atol=API_TOL)
        assert rep["rank_ok"] == bool(V.rank_ok[k])
        assert rep["forces_ok"] == bool(V.forces_ok[k])
        assert rep["jamming_possible"] == bool(V.jamming_possible[k])
        assert rep["first_order_stable"] == bool(V.first_order_stable[k])


def test_symbolic_vs_numeric_at_paper_points():
    analyze, block_finger_system = _numeric_api()
    lf = block_finger_lambdified()
    for x in (0.1, 0.5, 0.7, 0.8, 1.0 + 0.25, 2.5):
        rep = _report_dict(analyze(block_finger_system(x=x)))
        v = lf.classify(x, 1.0, 2.0, 0.5, 1.0)
        assert rep["first_order_stable"] == bool(v.first_order_stable) == (x < 0.75)
        np.testing.assert_allclose(rep["contact_forces"],
                                   lf.contact_forces(x, 1.0, 2.0, 0.5, 1.0), rtol=ROUTE_TOL)


# -------------------------------------------------------------------------------------------
# physical C-functions (15)-(17), S_P+/- (20)-(21), tan-half-angle
# -------------------------------------------------------------------------------------------
def test_cfunctions_in_configuration_variables_vs_direct_numeric():
    """h_phy(x, theta) of the frictional example vs numpy at random (x, theta) (off the
    CF-cell too: the C-functions are functions on C-space)."""
    S = block_finger_configuration_system()
    cf = physical_cfunctions(S, simplify="cancel")
    f = sp.lambdify((X, THETA, ALPHA, BETA, MU, MG), list(cf.h_phy), "numpy")
    rng = np.random.default_rng(3)
    for _ in range(20):
        x, th = rng.uniform(0.1, 2.5), rng.uniform(0.1, 1.4)
        al, be, mu, mg = rng.uniform(0.5, 2), rng.uniform(0.5, 3), rng.uniform(0.1, 0.9), 1.3
        n3 = np.array([math.sin(th), -math.cos(th)])
        t3 = np.array([n3[1], -n3[0]])
        cg = [x + be / 2, al / 2]
        W = np.column_stack([
            contact_wrench([x, 0], [-mu, 1], cg, 1.0),
            contact_wrench([x + be, 0], [-mu, 1], cg, 1.0),
            contact_wrench([x, al], n3 + mu * t3, cg, 1.0),
        ])
        c = np.linalg.solve(W, -contact_wrench(cg, [0, -mg], cg, 1.0))
        np.testing.assert_allclose(f(x, th, al, be, mu, mg), c, rtol=ROUTE_TOL)
    assert cf.f_phy2.shape == (1, 1)  # one position-controlled joint: eq. (17) gives tau


def test_tan_half_angle_polynomial_has_the_trig_sign():
    S = block_finger_configuration_system().subs({ALPHA: 1, BETA: 2, MU: sp.Rational(1, 2)})
    cf = physical_cfunctions(S, simplify="cancel")
    u = sp.Symbol("u", real=True)
    exprs = list(cf.h_phy) + [cf.det]
    polys = [polynomial_sign_form(e, [THETA], [u])[0] for e in exprs]
    for p in polys:
        assert not p.has(THETA) and p.is_polynomial(u, X, MG)
    rng = np.random.default_rng(11)
    for _ in range(30):
        x, th = rng.uniform(0.05, 3.0), rng.uniform(-1.5, 1.5)
        for e, p in zip(exprs, polys, strict=True):
            a = float(e.subs({X: x, THETA: th, MG: 1}))
            b = float(p.subs({X: x, u: math.tan(th / 2), MG: 1}))
            if abs(a) > SIGN_ZERO:
                assert np.sign(a) == np.sign(b)
    # the geometric C-function becomes the polynomial 2 u x - alpha (1 - u^2) (over 1 + u^2)
    fg, _ = tan_half_angle(X * sp.sin(THETA) - ALPHA * sp.cos(THETA), [THETA], [u])
    assert sp.simplify(fg * (1 + u**2) - (2 * u * X - ALPHA * (1 - u**2))) == 0


def _three_contact_frictionless(angles):
    """Frictionless planar object touched at three fixed points with normals at angles phi_i."""
    pts = [(-1, 0), (1, 0), (0, 1)]
    contacts = [PlanarContact(f"c{i}", pts[i], (sp.cos(a), sp.sin(a))) for i, a in
                enumerate(angles)]
    return planar_symbolic_system(contacts, [], weight=1, cg=(0, sp.Rational(1, 2)),
                                  parameters=tuple(angles))


def test_passive_sets_vs_direct_positivity():
    phis = sp.symbols("phi0:3", real=True)
    S = _three_contact_frictionless(phis)
    sets = passive_sets(S, simplify="cancel")
    f = sp.lambdify(phis, list(applicable_intensities(S, "cancel").c_A), "numpy")
    rng = np.random.default_rng(5)
    hits = 0
    for _ in range(60):
        ph = rng.uniform(0, 2 * np.pi, 3)
        vals = dict(zip(phis, ph, strict=True))
        pts = [(-1.0, 0.0), (1.0, 0.0), (0.0, 1.0)]
        W = np.array([[math.cos(a) for a in ph], [math.sin(a) for a in ph],
                      [p[0] * math.sin(a) - p[1] * math.cos(a) for p, a in zip(pts, ph,
                                                                                strict=True)]])
        c = np.linalg.solve(W, -np.array([0.0, -1.0, 0.0]))
        np.testing.assert_allclose(f(*ph), c, rtol=ROUTE_TOL, atol=ROUTE_TOL)
        inside = bool(np.all(c > 0))
        hits += inside
        assert sets.contains(vals) == inside
        plus = all(bool(r.subs(vals)) for r in sets.plus)
        minus = all(bool(r.subs(vals)) for r in sets.minus)
        assert not (plus and minus) and (plus or minus) == inside
    assert 0 < hits < 60  # both outcomes were exercised


def test_frictionless_block_finger_finger_force_vanishes():
    """mu = 0: nothing balances the finger's horizontal push, so c_finger = 0 identically: the
    finger contact satisfies f_phy1 = 0 (eq. (16)) on the whole cell (hand derivation)."""
    S = block_finger_configuration_system(slide=False).subs({MU: 0})
    cf = physical_cfunctions(S, breaking=("finger",))
    assert sp.simplify(cf.f_phy1[0]) == 0
    # the palm forces then hold the weight about the CG: (beta/2, beta/2) mg / beta each
    assert [sp.simplify(e) for e in cf.h_phy] == [MG / 2, MG / 2]


def test_active_frictionless_cell_depends_on_tau():
    """Palm (2) + wall + torque-controlled finger: 4 contacts, 3 dof, 1 effort joint (Cor. 1:
    n_c = dof + k). c_n is linear in tau (eq. (13)); checked against numpy."""
    th, h, tau = sp.Symbol("theta"), sp.Rational(1, 2), sp.Symbol("tau_finger", real=True)
    x, al, be = sp.Rational(1, 2), 1, 2
    contacts = [
        PlanarContact("palm-left", (x, 0), (0, 1)),
        PlanarContact("palm-right", (x + be, 0), (0, 1)),
        PlanarContact("wall", (x + be, h), (-1, 0)),
        PlanarContact("finger", (x, al), (sp.sin(th), -sp.cos(th)), link=0),
    ]
    S = planar_symbolic_system(contacts, [PlanarJoint("finger", (0, 0))], weight=1,
                               cg=(x + be / 2, sp.Rational(1, 2)), parameters=(th,),
                               effort_joints=("finger",), planned=(0,))
    cf = physical_cfunctions(S, simplify="cancel")
    assert cf.f_phy2.shape == (0, 1)  # no position-controlled joint
    lf = lambdify_fscell(S, simplify="cancel")
    assert lf.arguments == (th, tau)
    thv = math.atan2(1, 0.5)
    for tv in (-3.0, -1.0, 0.5):
        n3 = [math.sin(thv), -math.cos(thv)]
        m3 = 0.5 * n3[1] - 1.0 * n3[0]  # (p3 x n3) = j_n of the finger (pivot at 0)
        Q = np.array([[0, 0, -1, n3[0]], [1, 1, 0, n3[1]], [0.5, 2.5, 0.5, m3], [0, 0, 0, m3]])
        c = np.linalg.solve(Q, [0, 1, 1.5, tv])
        np.testing.assert_allclose(lf.contact_forces(thv, tv), c, rtol=ROUTE_TOL, atol=EXACT_TOL)
    # frictionless: no contact can convert to rolling, so Thm. 1 decides (no jamming test)
    taus = np.array([-3.0, 0.5])
    v = lf.classify(thv, taus)
    assert not v.jamming_possible.any()
    assert v.first_order_stable.tolist() == [True, False]  # the finger must push: tau < 0
    # hand derivation: the finger's torque is j_n c_f = -gamma c_f, the wall balances its push
    gamma2 = 1.25
    C = lf.contact_forces(thv, taus)
    np.testing.assert_allclose(C[:, 3], -taus / math.sqrt(gamma2), rtol=EXACT_TOL)
    np.testing.assert_allclose(C[:, 2], -taus * 1.0 / gamma2, rtol=EXACT_TOL)
    with pytest.raises(InputError):  # more effort joints than n_c - dof (Cor. 1 violated)
        applicable_intensities(SymbolicSystem(**{**S.__dict__, "effort_joints": ()}))
    # the numeric route's Theorem 1 on the same matrices (skips only while it is absent)
    analyze, _ = _numeric_api()
    system_mod = importlib.import_module("fscells.system")

    def num(m):
        return np.array(sp.Matrix(m).subs(th, thv), dtype=float)

    for tv, stable in zip(taus, v.first_order_stable, strict=True):
        cs = system_mod.ContactSystem(
            2, tuple(system_mod.Contact(c.name, 0.0, "sliding") for c in S.contacts),
            (system_mod.Joint("finger", "effort", effort=float(tv)),), W_n=num(S.W_n),
            W_t=num(S.W_t), J_n=num(S.J_n), J_t=num(S.J_t), g_obj=num(S.g_obj).ravel())
        rep = _report_dict(analyze(cs))
        np.testing.assert_allclose(rep["contact_forces"], lf.contact_forces(thv, tv),
                                   rtol=ROUTE_TOL, atol=EXACT_TOL)
        assert rep["first_order_stable"] == bool(stable) and rep["passive"] is False


# -------------------------------------------------------------------------------------------
# 3D, jamming LP, invariance, errors
# -------------------------------------------------------------------------------------------
def _spatial_system(seed=0):
    """A spatial system with integer matrices; the parameter s moves contact 0's normal wrench
    (W_n = A + s B, B one column) so that the symbolic 6x6 solve stays small."""
    rng = np.random.default_rng(seed)
    s = sp.Symbol("s", real=True)
    nc, nt = 6, 2

    def ints(shape):
        return sp.Matrix(rng.integers(-3, 4, size=shape).tolist())

    B = sp.zeros(6, nc)
    B[:, 0] = ints((6, 1))
    W = {"n": ints((6, nc)) + sp.eye(6) * 4 + s * B, "t": ints((6, nc)), "o": ints((6, nc))}
    J = {k: ints((nc, nt)) for k in "nto"}
    R = sp.Rational
    dirs = [(R(3, 5), R(4, 5)), (R(-4, 5), R(3, 5)), (1, 0), (0, -1), (R(-3, 5), R(-4, 5)),
            (R(4, 5), R(-3, 5))]  # unit sliding directions (s_t, s_o)
    contacts = tuple(SymbolicContact(f"c{i}", "sliding", R(1, 2), d) for i, d in enumerate(dirs))
    # g_obj chosen so that c_A(s = 1/10) = (1, 2, 1, 2, 1, 2) > 0: both verdicts occur
    S0 = SymbolicSystem(3, W["n"], W["t"], J["n"], J["t"], sp.zeros(6, 1), contacts,
                        ("j0", "j1"), (s,), W_o=W["o"], J_o=J["o"], planned=(1, -1))
    W_Amu = friction_matrices(S0).W_Amu.subs(s, sp.Rational(1, 10))
    g = -W_Amu * sp.Matrix([1, 2, 1, 2, 1, 2])
    return SymbolicSystem(**{**S0.__dict__, "g_obj": g}), rng


@functools.lru_cache(maxsize=1)
def _spatial():
    S, _ = _spatial_system()
    return S, lambdify_fscell(S, simplify="cancel")


def test_spatial_lambdified_vs_numpy_formulas():
    S, lf = _spatial()
    assert lf.jamming.shape == (2, 12) and lf.n_free == 6
    for sv in (-0.7, 0.1, 1.3):
        sub = {S.parameters[0]: sv}
        Wn, Wt, Wo = (np.array(m.subs(sub), dtype=float) for m in (S.W_n, S.W_t, S.W_o))
        Jn, Jt, Jo = (np.array(m, dtype=float) for m in (S.J_n, S.J_t, S.J_o))
        sl = np.array([[float(c.slide[0]), float(c.slide[1])] for c in S.contacts])
        ws = Wt * sl[:, 0] + Wo * sl[:, 1]
        js = Jt * sl[:, :1] + Jo * sl[:, 1:]
        Wa, Ja = Wn - 0.5 * ws, Jn - 0.5 * js
        c = np.linalg.solve(Wa, -np.array(S.g_obj, dtype=float).ravel())
        np.testing.assert_allclose(lf.contact_forces(sv), c, rtol=ROUTE_TOL, atol=ROUTE_TOL)
        Wz, Jz = Wn + 0.5 * ws, Jn + 0.5 * js
        Wy = -Wt * sl[:, 1] + Wo * sl[:, 0]
        Jy = -Jt * sl[:, 1:] + Jo * sl[:, :1]
        R = np.hstack([Wy, Wz])
        RII = np.hstack([Jy.T, Jz.T])
        M = np.diag([1.0, -1.0]) @ (RII - Ja.T @ np.linalg.solve(Wa, R))
        np.testing.assert_allclose(lf.jamming_matrix(sv), M, rtol=ROUTE_TOL, atol=ROUTE_TOL)


def test_jamming_feasible_matches_brute_lp():
    rng = np.random.default_rng(9)
    for _ in range(30):
        rows, cols, free = rng.integers(1, 4), rng.integers(1, 4), rng.integers(0, 3)
        M = rng.normal(size=(rows, cols + free))
        ours = jamming_feasible(M, free)
        # brute: maximize t s.t. M c >= t, c_z >= 0, |c| <= 1 ; feasible iff t* > 0
        n = free * 2 + cols
        G = np.hstack([M[:, :free], -M[:, :free], M[:, free:]])
        q = np.zeros(n + 1)
        q[-1] = -1.0
        A_ub = np.vstack([np.hstack([-G, np.ones((rows, 1))]),
                          np.hstack([np.ones((1, n)), np.zeros((1, 1))])])
        b_ub = np.concatenate([np.zeros(rows), [1.0]])
        res = solve_lp(q, A_ub=A_ub, b_ub=b_ub)
        assert res.status == "optimal"
        t_star = -res.objective  # 0 when infeasible (up to the interior-point tolerance)
        assert t_star > SLACK_FEASIBLE or t_star < SLACK_ZERO  # never ambiguous here
        assert ours == (t_star > SLACK_FEASIBLE)
    # Cor. 2 with the sign its proof needs: a row all <= 0 makes jamming impossible
    assert not jamming_feasible([[-1.0, 0.0], [5.0, 3.0]])
    assert jamming_feasible([[1.0, 0.0], [0.0, 1.0]])


@settings(deadline=None, max_examples=5)
@given(rx=st.integers(-3, 3), ry=st.integers(-3, 3))
def test_c_A_and_jamming_invariant_under_moment_reference(rx, ry):
    """Moments about (rx, ry) instead of the joint axis: c_A and the jamming matrix unchanged."""
    S0 = block_finger_symbolic_system()
    S = SymbolicSystem(**{**S0.__dict__,
                          "W_n": S0.W_n + sp.Matrix([[0] * 3, [0] * 3,
                                                     [ry * S0.W_n[0, j] - rx * S0.W_n[1, j]
                                                      for j in range(3)]]),
                          "W_t": S0.W_t + sp.Matrix([[0] * 3, [0] * 3,
                                                     [ry * S0.W_t[0, j] - rx * S0.W_t[1, j]
                                                      for j in range(3)]]),
                          "g_obj": S0.g_obj + sp.Matrix([0, 0, ry * S0.g_obj[0]
                                                         - rx * S0.g_obj[1]])})
    vals = {X: sp.Rational(2, 5), ALPHA: 1, BETA: 2, MU: sp.Rational(1, 3), MG: 1}
    c0 = applicable_intensities(S0.subs(vals), "cancel").c_A
    c1 = applicable_intensities(S.subs(vals), "cancel").c_A
    assert all(sp.simplify(a - b) == 0 for a, b in zip(c0, c1, strict=True))
    j0 = symbolic_jamming_matrix(S0.subs(vals), "cancel")[0]
    j1 = symbolic_jamming_matrix(S.subs(vals), "cancel")[0]
    assert all(sp.simplify(a - b) == 0 for a, b in zip(j0, j1, strict=True))


def test_bad_input_raises_input_error():
    S = block_finger_symbolic_system()
    with pytest.raises(InputError, match="mu"):
        SymbolicContact("a", "sliding", -1)
    with pytest.raises(InputError, match="rolling"):
        SymbolicSystem(**{**S.__dict__, "contacts": (SymbolicContact("a", "rolling", 0),
                                                     *S.contacts[1:])})
    with pytest.raises(InputError, match="W_n"):
        SymbolicSystem(**{**S.__dict__, "W_n": sp.zeros(3, 2)})
    with pytest.raises(InputError, match="effort_joints"):
        SymbolicSystem(**{**S.__dict__, "effort_joints": ("elbow",)})
    with pytest.raises(InputError, match="theta_dot"):
        sliding_velocities(S, [])
    with pytest.raises(InputError, match="slide"):
        applicable_intensities(SymbolicSystem(**{**S.__dict__, "contacts": tuple(
            SymbolicContact(c.name, "sliding", c.mu) for c in S.contacts)}))


def test_spatial_symbolic_vs_numeric_analyze():
    """The 3D system above as explicit matrices in the numeric model: same c_A, jamming
    matrix (columns [c_y, c_z]) and verdicts."""
    analyze, _ = _numeric_api()
    system_mod = importlib.import_module("fscells.system")
    S, lf = _spatial()
    verdicts = set()
    for sv in (-0.7, 0.1, 0.2, 1.3):
        sub = {S.parameters[0]: sv}

        def num(m, sub=sub):
            return np.array(sp.Matrix(m).subs(sub), dtype=float)

        contacts = [system_mod.Contact(c.name, 0.5, "sliding",
                                       sliding=(float(c.slide[0]), float(c.slide[1])))
                    for c in S.contacts]
        joints = [system_mod.Joint("j0", "position", velocity=1.0),
                  system_mod.Joint("j1", "position", velocity=-1.0)]
        cs = system_mod.ContactSystem(3, tuple(contacts), tuple(joints), W_n=num(S.W_n),
                                      W_t=num(S.W_t), W_o=num(S.W_o), J_n=num(S.J_n),
                                      J_t=num(S.J_t), J_o=num(S.J_o),
                                      g_obj=num(S.g_obj).ravel())
        rep = _report_dict(analyze(cs))
        np.testing.assert_allclose(rep["contact_forces"], lf.contact_forces(sv), rtol=API_TOL,
                                   atol=API_TOL)
        np.testing.assert_allclose(np.asarray(rep["jamming_matrix"], dtype=float),
                                   lf.jamming_matrix(sv), rtol=API_TOL, atol=API_TOL)
        v = lf.classify(sv)
        assert rep["rank_ok"] == bool(v.rank_ok)
        assert rep["forces_ok"] == bool(v.forces_ok)
        assert rep["jamming_possible"] == bool(v.jamming_possible)
        assert rep["first_order_stable"] == bool(v.first_order_stable)
        verdicts.add((bool(v.forces_ok), bool(v.jamming_possible)))
    assert {f for f, _ in verdicts} == {True, False}  # c_A > 0 at s = 0.1 only


def test_palm_right_force_vanishes_where_omata_cone_sees_finger():
    """Derived identity (not in the paper): c_A[palm-right] = 0 exactly at Omata's threshold,
    for all alpha, beta, mu (the finger's active edge then passes through Omata's apex)."""
    D = derive_block_finger()
    roots = sp.solve(sp.numer(sp.together(D.c_A[1])), X)
    assert len(roots) == 1 and sp.simplify(roots[0] - D.omata_x) == 0


def test_rolling_contact_and_effort_joint_vs_numeric_analyze():
    """palm-left rolling (c_n, c_t), the others sliding, the finger torque-controlled: Q_I is
    4 x 4 (Cor. 3: 2 n_R + n_S = 3 + 1), c_A is linear in tau, (25) decides forces_ok; no
    position-controlled joint, so (39) is vacuous (jamming possible) in both routes."""
    analyze, _ = _numeric_api()
    system_mod = importlib.import_module("fscells.system")
    th = sp.Symbol("theta")
    contacts = [
        PlanarContact("palm-left", (X, 0), (0, 1), None, "rolling", MU),
        PlanarContact("palm-right", (X + 2, 0), (0, 1), None, "sliding", MU, (1, 0)),
        PlanarContact("finger", (X, 1), (sp.sin(th), -sp.cos(th)), 0, "sliding", MU, (-1, 0)),
    ]
    S = planar_symbolic_system(contacts, [PlanarJoint("finger", (0, 0))], weight=1,
                               cg=(X + 1, sp.Rational(1, 2)), parameters=(X, th, MU),
                               effort_joints=("finger",), planned=(0,))
    lf = lambdify_fscell(S, simplify="cancel")
    assert lf.labels == ("palm-left.n", "palm-left.t", "palm-right.n", "finger.n")
    rng = np.random.default_rng(12)
    seen = set()
    for _ in range(12):
        x, mu, tau = rng.uniform(0.2, 2.0), rng.uniform(0.2, 0.9), rng.uniform(-3.0, 0.5)
        thv = math.atan2(1.0, x)
        sub = {X: x, th: thv, MU: mu}

        def num(m, sub=sub):
            return np.array(sp.Matrix(m).subs(sub), dtype=float)

        cs = system_mod.ContactSystem(
            2,
            (system_mod.Contact("palm-left", mu, "rolling"),
             system_mod.Contact("palm-right", mu, "sliding", sliding=(1.0,)),
             system_mod.Contact("finger", mu, "sliding", sliding=(-1.0,))),
            (system_mod.Joint("finger", "effort", effort=tau),),
            W_n=num(S.W_n), W_t=num(S.W_t), J_n=num(S.J_n), J_t=num(S.J_t),
            g_obj=num(S.g_obj).ravel())
        rep = _report_dict(analyze(cs))
        v = lf.classify(x, thv, mu, tau)
        # same order (the numeric labels use ":" where ours use ".")
        assert [lab.replace(":", ".") for lab in rep["contact_force_labels"]] == list(lf.labels)
        np.testing.assert_allclose(rep["contact_forces"], lf.contact_forces(x, thv, mu, tau),
                                   rtol=API_TOL, atol=API_TOL)
        assert rep["forces_ok"] == bool(v.forces_ok)
        assert rep["jamming_possible"] == bool(v.jamming_possible) is True
        assert rep["first_order_stable"] == bool(v.first_order_stable) is False
        seen.add(bool(v.forces_ok))
    assert seen == {True, False}


def test_general_fs_cell_closed_form_vs_lambdified():
    """Derived (general parameters): FS-cell = (max(0, x_c1), x*), x_c1 the root of c_1,
    x* = alpha (1 - mu^2)/(2 mu); the root x_c2 of c_2 is always beyond x*."""
    D = derive_block_finger()
    x_c1, x_c2 = D.c_roots[0][0], D.c_roots[1][0]
    x_star = D.singular_x[0]
    assert sp.simplify(x_c1 - (2 * ALPHA * MU - BETA * (1 + MU**2)) / (2 * MU**2)) == 0
    assert sp.simplify(x_c2 - x_star - ALPHA**2 * (1 + MU**2) / (2 * (ALPHA * MU + BETA))) == 0
    lf = block_finger_lambdified()
    rng = np.random.default_rng(21)
    nonempty = 0
    for _ in range(40):
        al, be, mu, mg = rng.uniform(0.3, 2), rng.uniform(0.2, 3), rng.uniform(0.05, 1.2), 1.0
        vals = {ALPHA: al, BETA: be, MU: mu}
        lo = max(0.0, float(x_c1.subs(vals)))
        hi = float(x_star.subs(vals))
        xs = np.linspace(0.001, 4.0, 400)
        far = np.minimum(np.abs(xs - lo), np.abs(xs - hi)) > BOUNDARY_MARGIN
        expect = (xs > lo) & (xs < hi)
        got = lf.classify(xs, al, be, mu, mg).first_order_stable
        assert np.array_equal(got[far], expect[far])
        nonempty += bool(expect.any())
    assert 0 < nonempty < 40  # mu >= 1 (x* <= 0) or narrow tall blocks give an empty cell


def test_degenerate_parallel_normals_and_cg_on_a_contact_vertical():
    a, phi = sp.Symbol("a", positive=True), sp.Symbol("phi", real=True)
    # three vertical normals: W_n has rank 2, det = 0 identically; c_A is nan, never stable
    S = planar_symbolic_system([PlanarContact(n, (p, 0), (0, 1)) for n, p in
                                (("A", -1), ("B", a), ("C", 2))],
                               [], weight=1, cg=(0, 1), parameters=(a,))
    lf = lambdify_fscell(S)
    assert lf.intensities.det == 0
    v = lf.classify(np.array([0.5, 1.0]))
    assert not v.rank_ok.any() and not v.first_order_stable.any()
    assert np.isnan(lf.contact_forces(0.5)).all()
    # CG on the vertical of contact A: B carries nothing (c_B = 0 identically), and a horizontal
    # contact C cannot be balanced (c_C = 0): both are "about to break", eq. (16)
    S2 = planar_symbolic_system(
        [PlanarContact("A", (-1, 0), (0, 1)), PlanarContact("B", (1, 0), (0, 1)),
         PlanarContact("C", (0, 1), (sp.cos(phi), sp.sin(phi)))],
        [], weight=1, cg=(-1, sp.Rational(1, 2)), parameters=(phi,))
    cf = physical_cfunctions(S2, breaking=("B", "C"))
    assert list(cf.h_phy) == [1] and list(cf.f_phy1) == [0, 0]
    sets = passive_sets(S2)
    assert not sets.contains({phi: 0.3}) and not sets.contains({phi: -2.0})


def test_wrenches_are_gradients_of_geometric_cfunctions():
    """Sec. 2.3: w_n^T = df_geo/dq and j_n = -df_geo/dtheta (so that eq. (4) is d f_geo/dt = 0),
    with q = (q_x, q_y, phi) displacing the block rigidly about the world origin."""
    qx, qy, phi = sp.symbols("q_x q_y phi", real=True)
    R = sp.Matrix([[sp.cos(phi), -sp.sin(phi)], [sp.sin(phi), sp.cos(phi)]])
    S = block_finger_configuration_system(slide=False)
    corners = [sp.Matrix([X, 0]), sp.Matrix([X + BETA, 0]), sp.Matrix([X, ALPHA])]
    normals = [sp.Matrix([0, 1]), sp.Matrix([0, 1]), sp.Matrix([sp.sin(THETA), -sp.cos(THETA)])]
    at0 = {qx: 0, qy: 0, phi: 0}
    for i, (p, n) in enumerate(zip(corners, normals, strict=True)):
        f = ((R * p + sp.Matrix([qx, qy])).T * n)[0]  # signed distance from the contact line
        grad_q = [sp.diff(f, v).subs(at0) for v in (qx, qy, phi)]
        assert all(sp.simplify(g - w) == 0 for g, w in zip(grad_q, S.W_n[:, i], strict=True))
        assert sp.simplify(-sp.diff(f, THETA).subs(at0) - S.J_n[i, 0]) == 0

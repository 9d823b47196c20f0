"""fscells.jamming / fscells.closure: the jamming matrix (39), Theorem 2's LP, Corollary 2, and
the paper's remarks on the block-finger example (parallel cone edges, cones seeing each other).

Known answers: the jamming matrix derived by hand (notes/fscells-model.md),

    M = [-2 mu gamma^2 / D, -2 mu gamma^2 / D, -2 mu gamma (alpha mu + x) / D],
    D = alpha (1 - mu^2) - 2 mu x,

a second route for (35) (re-solving the equilibrium with an extra force), Ville's theorem of the
alternative for the LP, and closed-form cone-visibility thresholds (x = 2, Omata x = 1).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fscells import InputError
from fscells.analysis import analyze
from fscells.closure import cones_see_each_other, omata_apex
from fscells.example import block_finger_system
from fscells.fscell import friction_matrices
from fscells.jamming import corollary2_no_jam, jammed_joints, jamming_lp
from fscells.kinematics import sliding_directions
from fscells.planar import LinkEdgeContact, RevoluteChain, SurfaceContact, planar_system
from fscells.system import Joint, unit_wrench
from quasistatic.cone import solve_lp
from quasistatic.part import Part

#: Hand closed forms vs one well-conditioned small solve with O(1) entries: round-off ~1e-15.
EXACT_TOL = 1e-12

#: Relative, for quantities through Q_I^{-1} near the singular x = 3/4 (cond ~1e2 at 0.7, 0.8).
SOLVE_TOL = 1e-10

#: Relative, at seeded random parameter sets, some close to the singular x* (worse conditioned).
RANDOM_TOL = 1e-9


def hand_jamming_matrix(x, mu=0.5, alpha=1.0, beta=2.0):
    g = math.hypot(x, alpha)
    D = alpha * (1 - mu * mu) - 2 * mu * x
    palm = -2 * mu * g * g / D
    return np.array([[palm, palm, -2 * mu * g * (alpha * mu + x) / D]])


@pytest.mark.parametrize("x", [0.1, 0.5, 0.7, 0.8, 1.0, 2.0, 3.0])
def test_example_jamming_matrix_by_hand(x):
    r = analyze(block_finger_system(x=x))
    np.testing.assert_allclose(r.jamming_matrix, hand_jamming_matrix(x), rtol=SOLVE_TOL)
    assert r.jammed_joints == ("finger",)
    # eq. (44): the first two entries agree with the paper ...
    paper12 = 2 * (x * x + 1) / (2 * x - 1.5)
    np.testing.assert_allclose(r.jamming_matrix[0][:2], [paper12, paper12], rtol=SOLVE_TOL)
    # ... the third does not (paper: sqrt(x^2+1)/(2x - 3/2)), but it has the same sign for x > 0
    paper3 = math.sqrt(x * x + 1) - (2 * x - 2.5) * math.sqrt(x * x + 1) / (2 * x - 1.5)
    ours3 = r.jamming_matrix[0][2]
    assert ours3 == pytest.approx((2 * x + 1) * paper3, rel=SOLVE_TOL)
    assert np.sign(ours3) == np.sign(paper3)


@pytest.mark.parametrize("seed", range(5))
def test_example_jamming_matrix_random_parameters(seed):
    rng = np.random.default_rng(20 + seed)
    p = dict(x=rng.uniform(0.1, 2.0), mu=rng.uniform(0.05, 0.9), alpha=rng.uniform(0.5, 2.0),
             beta=rng.uniform(0.5, 3.0))
    r = analyze(block_finger_system(**p))
    np.testing.assert_allclose(r.jamming_matrix, hand_jamming_matrix(**p), rtol=RANDOM_TOL)


@pytest.mark.parametrize("x", [0.3, 1.4])
def test_jamming_matrix_second_route(x):
    """(35) directly: add c_z (n_i + mu s_i at contact i) to the equilibrium, re-solve the object
    rows for c_A, and read the finger effort change; X = -1 (planned clockwise)."""
    mu, alpha, beta = 0.5, 1.0, 2.0
    s = block_finger_system(x=x)
    g = math.hypot(x, alpha)
    n_f = np.array([alpha, -x]) / g
    s_f = np.array([x, alpha]) / g  # along the finger; the corner slides outward along it
    p_f = (x, alpha)
    Q = np.column_stack([unit_wrench((x, 0), (-mu, 1)), unit_wrench((x + beta, 0), (-mu, 1)),
                         unit_wrench(p_f, n_f - mu * s_f)])
    Z = [unit_wrench((x, 0), (mu, 1)), unit_wrench((x + beta, 0), (mu, 1)),
         unit_wrench(p_f, n_f + mu * s_f)]
    jz = [0.0, 0.0, -g]  # joint components of the z forces (finger: j_n + mu j_s = -gamma)
    row = []
    for w, j in zip(Z, jz, strict=True):
        dc = np.linalg.solve(Q, -w)
        dtau = j + (-g) * dc[2]
        row.append(-1.0 * dtau)
    np.testing.assert_allclose(analyze(s).jamming_matrix, [row], rtol=SOLVE_TOL)


def test_signs_of_the_example_jamming_matrix_on_a_grid():
    for x in np.linspace(0.02, 3.0, 60):
        r = analyze(block_finger_system(x=float(x)))
        if abs(x - 0.75) < 1e-9:
            continue
        M = np.array(r.jamming_matrix)
        if x < 0.75:
            assert np.all(M < 0) and r.jamming_possible is False and r.corollary2_no_jam
        else:
            assert np.all(M > 0) and r.jamming_possible is True and not r.corollary2_no_jam


def test_active_cone_edges_parallel_at_three_quarters():
    def edges(x):
        s = block_finger_system(x=x)
        fm = friction_matrices(s, sliding_directions(s))
        return fm.W_Amu[:2, :]  # force parts of the active edges

    E = edges(0.75)
    for a in range(3):
        for b in range(a + 1, 3):
            assert E[0, a] * E[1, b] - E[1, a] * E[0, b] == pytest.approx(0.0, abs=EXACT_TOL)
    E = edges(0.5)
    assert abs(E[0, 0] * E[1, 2] - E[1, 0] * E[0, 2]) > 0.1


def test_decoupled_moving_joint_is_not_jammed():
    """A position-controlled joint that touches nothing keeps its plan after the conversion, so
    E_J leaves it out (a zero row would wrongly make (39) infeasible)."""
    x, alpha, beta = 1.2, 1.0, 2.0
    block = Part.create([(x, 0), (x + beta, 0), (x + beta, alpha), (x, alpha)],
                        cg=(x + beta / 2, alpha / 2))
    g = math.hypot(x, alpha)
    finger = RevoluteChain(("finger",), (0, 0), (math.atan2(alpha, x),), (g + 1,))
    idle = RevoluteChain(("idle",), (-5.0, 0.0), (1.0,), (1.0,))
    contacts = [SurfaceContact("palm-left", 0, (0, 0), (0, 1), 0.5),
                SurfaceContact("palm-right", 1, (0, 0), (0, 1), 0.5),
                LinkEdgeContact("finger", 0, 0, 3, 0.5)]
    s = planar_system(block, 1.0, [finger, idle], contacts,
                      [Joint("finger", velocity=-1.0), Joint("idle", velocity=2.0)])
    r = analyze(s)
    assert r.jammed_joints == ("finger",)
    np.testing.assert_allclose(r.jamming_matrix, hand_jamming_matrix(x), rtol=SOLVE_TOL)
    assert r.jamming_possible is True


def test_error_sign_follows_the_plan():
    s = block_finger_system(x=0.5)
    fm = friction_matrices(s, sliding_directions(s))
    assert jammed_joints(s, fm, ()).signs == (-1.0,)
    rev = s.with_joints({"finger": {"mode": "position", "velocity": 1.0}})
    fm2 = friction_matrices(rev, sliding_directions(rev))
    assert jammed_joints(rev, fm2, ()).signs == (1.0,)


def test_frictionless_cannot_jam():
    # mu = 0: no sliding contact can convert to rolling, so no joint is jammed (E_J empty) and
    # the matrix has no rows; the opposite cone edge equals the active one (zero columns)
    s = block_finger_system(x=1.5, mu=0.0)
    r = analyze(s)
    assert r.jamming_matrix == () and r.jammed_joints == () and r.jamming_possible is False
    fm = friction_matrices(s, sliding_directions(s))
    np.testing.assert_allclose(fm.W_z, fm.W_Amu, atol=0)


# ---------------------------------------------------------------------------- the LP


def test_lp_small_cases():
    assert jamming_lp([[1.0, -3.0]]).feasible
    assert not jamming_lp([[-1.0, -3.0]]).feasible
    assert not jamming_lp([[0.0, 0.0]]).feasible          # 0 > 0 is false
    assert not jamming_lp([[1.0, 0.0], [-1.0, 0.0]]).feasible
    assert jamming_lp([[1.0, -1.0], [-1.0, 2.0]]).feasible  # c_z = (3, 2) gives (1, 1)
    assert jamming_lp([[1e-12, -1e-12]]).feasible            # scale-free
    assert jamming_lp(np.zeros((0, 2))).feasible             # vacuous
    assert jamming_lp([[0.0, -1.0]], n_free=1).feasible is False
    assert jamming_lp([[1e-3, -1.0]], n_free=1).feasible      # c_y free: any sign
    t = jamming_lp([[1.0, -1.0], [-1.0, 2.0]])
    assert np.all(np.array([[1.0, -1.0], [-1.0, 2.0]]) @ t.c_z > 0) and np.all(t.c_z >= 0)


def _ville_certificate(M, n_free):
    """Independent route: lambda >= 0, sum lambda = 1, lambda^T M_y = 0, lambda^T M_z <= 0."""
    M = np.asarray(M, float)
    rows = M.shape[0]
    A_eq = np.vstack([np.ones((1, rows)), M[:, :n_free].T]) if n_free else np.ones((1, rows))
    b_eq = np.concatenate([[1.0], np.zeros(n_free)])
    A_ub = M[:, n_free:].T
    res = solve_lp(np.zeros(rows), A_eq=A_eq, b_eq=b_eq,
                   A_ub=A_ub if A_ub.size else None, b_ub=np.zeros(A_ub.shape[0]) if A_ub.size
                   else None, method="cvxpy")
    return res.status == "optimal"


@settings(deadline=None, max_examples=40)
@given(st.integers(0, 10_000), st.integers(1, 3), st.integers(1, 4), st.integers(0, 2))
def test_lp_against_the_theorem_of_the_alternative(seed, rows, cols, n_free):
    rng = np.random.default_rng(seed)
    n_free = min(n_free, cols)
    M = rng.normal(size=(rows, cols)).round(2)
    t = jamming_lp(M, n_free)
    cert = _ville_certificate(M, n_free)
    assert t.feasible != cert  # exactly one of the two systems is solvable
    if t.feasible:
        v = np.concatenate([t.c_y, t.c_z])
        assert np.all(M @ v > 0) and np.all(t.c_z >= 0)
    if n_free == 0:
        if corollary2_no_jam(M):
            assert not t.feasible          # Cor. 2 is sufficient ...
        if rows == 1:
            assert corollary2_no_jam(M) == (not t.feasible)  # ... and exact with one row


def test_corollary2_sign():
    # a row of nonpositive entries rules jamming out; a row of nonnegative ones does not
    assert corollary2_no_jam([[-1.0, 0.0], [5.0, 5.0]])
    assert not corollary2_no_jam([[1.0, 0.0], [1.0, 2.0]])
    assert jamming_lp([[1.0, 0.0], [1.0, 2.0]]).feasible


# ---------------------------------------------------------------------------- cone remarks


def _cones(x):
    s = block_finger_system(x=x)
    c = s.contacts
    left = cones_see_each_other(c[0].point, c[0].n, 0.5, c[2].point, c[2].n, 0.5)
    right = cones_see_each_other(c[1].point, c[1].n, 0.5, c[2].point, c[2].n, 0.5)
    apex = omata_apex(c[0].point, c[1].point, c[0].n, 0.5)
    omata = cones_see_each_other(apex, c[0].n, 0.5, c[2].point, c[2].n, 0.5)
    return left, right, omata, apex


def test_cones_see_each_other_thresholds():
    # closed form: the finger cone contains (0, -1) iff x / gamma >= cos(atan mu) = 2/sqrt 5,
    # i.e. x >= 2; it contains the direction to Omata's apex (x + 1, -2) iff x >= 1
    for x, want_left, want_omata in [(0.5, False, False), (0.9, False, False),
                                     (1.1, False, True), (1.9, False, True), (2.1, True, True),
                                     (3.0, True, True)]:
        left, right, omata, apex = _cones(x)
        assert left is want_left and omata is want_omata and right is False
        np.testing.assert_allclose(apex, [x + 1.0, -2.0], atol=EXACT_TOL)



def test_closure_degenerate_cones():
    from fscells.closure import friction_cone

    # mu = 0: both generators are the unit normal (a one-ray cone); only the normal direction
    # is inside it, so two frictionless contacts see each other only along their common normal
    np.testing.assert_allclose(friction_cone([0.0, 3.0], 0.0), [[0.0, 0.0], [1.0, 1.0]])
    assert cones_see_each_other([0, 0], [0, 1], 0.0, [0, 2], [0, -1], 0.0)
    assert not cones_see_each_other([0, 0], [0, 1], 0.0, [0.1, 2], [0, -1], 0.0)
    # parallel palm normals with mu = 0 have parallel outer edges: no apex
    with pytest.raises(InputError):
        omata_apex([0, 0], [2, 0], [0, 1], 0.0)
    with pytest.raises(InputError):
        friction_cone([0.0, 0.0], 0.5)  # a zero normal has no direction
    with pytest.raises(InputError):
        omata_apex([0, 0], [2, 0.5], [0, 1], 0.5)  # b off a's palm line


# ---------------------------------------------------------------------------- modes beyond 3/4


def test_contact_modes_consistent_with_the_plan():
    """Sec. 5: beyond x = 3/4 no contact mode is consistent with the finger following its plan;
    only the jam (three rolling contacts, finger stopped) is statically possible. Below 3/4 the
    intended mode is the only one, in agreement with c_A > 0 from (29)."""
    from fscells.modes import check_mode, consistent_modes

    intended = ("sliding+", "sliding+", "sliding-")
    for x in (0.3, 0.7):
        s = block_finger_system(x=x)
        assert [m.mode for m in consistent_modes(s)] == [intended]
        assert analyze(s).forces_ok
    for x in (0.8, 1.5, 2.5):
        s = block_finger_system(x=x)
        assert consistent_modes(s) == ()
        assert [m.mode for m in consistent_modes(s, allow_stop=True)] == [("rolling",) * 3]
        # the intended mode fails on statics exactly where (29) gives a negative c_n
        mc = check_mode(s, intended)
        assert mc.kinematic and not mc.static and not analyze(s).forces_ok


@pytest.mark.parametrize("M,n_free,field", [
    ([[1.0]], 2, "n_free"),            # more free columns than columns
    ([[1.0, 2.0]], -1, "n_free"),
    ([[1.0, 2.0]], 1.5, "n_free"),
    ([[1.0, float("nan")]], 0, "M"),
    ([["a", 1.0]], 0, "M"),
])
def test_jamming_lp_bad_input(M, n_free, field):
    with pytest.raises(InputError, match=field):
        jamming_lp(M, n_free=n_free)


def test_corollary2_and_adjugate_reject_non_numbers():
    from fscells.fscell import adjugate

    with pytest.raises(InputError, match="M"):
        corollary2_no_jam([["a", 1.0]])
    with pytest.raises(InputError, match="M"):
        adjugate([["a", 1.0], [0.0, 1.0]])


@pytest.mark.parametrize("n_free", ["1", None, 1.0, float("nan"), float("inf"), True])
def test_jamming_lp_n_free_refuses_other_types_by_name(n_free):
    """``n_free`` is a whole number (a Python or numpy int): a string, None, a float (even
    1.0), nan, inf or a bool gets an InputError naming it, not a TypeError or OverflowError."""
    with pytest.raises(InputError, match="n_free"):
        jamming_lp([[1.0, -1.0]], n_free=n_free)
    # a numpy int is a whole number: the same test as with the Python int
    as_numpy, as_int = jamming_lp([[1e-3, -1.0]], n_free=np.int64(1)), jamming_lp([[1e-3, -1.0]],
                                                                                  n_free=1)
    assert as_numpy.feasible and as_numpy.to_dict() == as_int.to_dict()

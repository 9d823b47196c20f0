"""The three cone-containment routes agree, and infeasibility is a status, not an exception."""

import numpy as np
import pytest

from quasistatic import (
    CONE_TOL,
    Cone,
    ConeLP,
    InputError,
    contains,
    contains_batch,
    contains_lp,
    solve_lp,
)

#: Directions closer than this (radians) to a facet are excluded from the agreement test: the
#: routes may legitimately disagree within CONE_TOL of the boundary, and the LP solvers' own
#: feasibility tolerances (~1e-7 relative) are looser still.
AWAY_FROM_BOUNDARY = 1e-4


def _random_cones(rng, count, d=3, n=6):
    for _ in range(count):
        yield rng.normal(size=(d, n)), rng.normal(size=d)


def test_positive_quadrant_hand_case():
    M = np.eye(2)
    r = contains_lp(M, [1.0, 2.0])
    assert r.contained and r.status == "feasible"
    np.testing.assert_allclose(r.coefficients, [1.0, 2.0], atol=1e-7)
    assert r.residual < 1e-7
    bad = contains_lp(M, [-1.0, 2.0])
    assert not bad.contained and bad.status == "infeasible" and bad.coefficients is None


def test_routes_agree_on_random_3x6_cones():
    rng = np.random.default_rng(20261213)
    lp = ConeLP(3, 6)
    checked = 0
    for M, x in _random_cones(rng, 150):
        cone = Cone(M)
        if len(cone.inequalities) and abs(cone.margin(x)) < AWAY_FROM_BOUNDARY:
            continue
        expected = bool(cone.contains(x))
        assert contains_lp(M, x).contained == expected
        assert lp.contains(M, x).contained == expected
        checked += 1
    assert checked > 100


def test_batch_matches_single():
    rng = np.random.default_rng(7)
    Ms = rng.normal(size=(400, 3, 5))
    X = rng.normal(size=(400, 3))
    batch = contains_batch(Ms, X)
    single = np.array([Cone(M).contains(x) for M, x in zip(Ms, X, strict=True)])
    np.testing.assert_array_equal(batch, single)
    assert 0 < batch.sum() < len(batch)  # both verdicts occur


def test_degenerate_cones():
    # a planar cone in R^3 (rank 2): contains only vectors in its plane
    M = np.array([[1.0, 0.0], [0.0, 1.0], [0.0, 0.0]])
    cone = Cone(M)
    assert cone.rank == 2
    assert cone.contains([1.0, 1.0, 0.0])
    assert not cone.contains([1.0, 1.0, 1e-3])
    assert not cone.contains([-1.0, 1.0, 0.0])
    # parallel generators (mu = 0 friction cone): a ray
    ray = Cone(np.array([[0.0, 0.0], [1.0, 1.0], [0.5, 0.5]]))
    assert ray.rank == 1 and ray.contains([0.0, 2.0, 1.0]) and not ray.contains([0.0, -2.0, -1.0])
    # a cone that positively spans R^3 contains everything
    full = Cone(np.hstack([np.eye(3), -np.ones((3, 1))]))
    assert full.contains(np.random.default_rng(1).normal(size=(20, 3))).all()
    # a half-space
    half = Cone(np.array([[1, -1, 0, 0, 0], [0, 0, 1, -1, 0], [0, 0, 0, 0, 1.0]]))
    assert half.contains([3.0, -4.0, 0.0]) and not half.contains([0.0, 0.0, -1.0])
    # batch route sends degenerate cones through the exact single route
    Ms = np.stack([M, M])
    np.testing.assert_array_equal(contains_batch(Ms, [[1, 1, 0], [1, 1, 1]]), [True, False])


def test_boundary_tolerance_is_documented_constant():
    M = np.eye(2)
    # exactly on the boundary, and a hair outside it (well within CONE_TOL): contained
    assert Cone(M).contains([1.0, 0.0])
    assert Cone(M).contains([1.0, -0.1 * CONE_TOL])
    assert not Cone(M).contains([1.0, -10 * CONE_TOL])
    for method in ("facets", "clarabel", "cvxpy"):
        assert contains(M, [1.0, 0.0], method=method).contained


def test_solve_lp_statuses_and_routes():
    rng = np.random.default_rng(3)
    for _ in range(20):
        A = rng.normal(size=(2, 5))
        b = A @ rng.uniform(0, 1, size=5)
        q = rng.uniform(0.1, 1.0, size=5)
        a = solve_lp(q, A_eq=A, b_eq=b, method="clarabel")
        c = solve_lp(q, A_eq=A, b_eq=b, method="cvxpy")
        assert a.status == c.status == "optimal"
        assert a.objective == pytest.approx(c.objective, abs=1e-6)
    assert solve_lp([-1.0], A_ub=[[-1.0]], b_ub=[0.0]).status == "unbounded"
    assert solve_lp([1.0], A_eq=[[1.0]], b_eq=[-1.0], method="cvxpy").status == "infeasible"


@pytest.mark.parametrize("kw,field", [
    ({"A_eq": [[1.0, 1.0, 1.0]], "b_eq": [1.0]}, "A_eq"),       # 3 entries: cannot be reshaped
    ({"A_ub": [[1.0, 1.0, 1.0]] * 2, "b_ub": [1.0, 1.0]}, "A_ub"),  # 6 entries: could be
])
def test_solve_lp_wrong_width_is_an_input_error(kw, field):
    with pytest.raises(InputError, match=rf"{field}: got \(\d, 3\), expected 2 columns"):
        solve_lp([1.0, 1.0], **kw)


def test_cone_lp_hot_path_validation_and_boundary_fallback():
    lp = ConeLP(3, 4)
    M = np.array([[1.0, 0, 0, 1], [0, 1.0, 0, 1], [0, 0, 1.0, 1]])
    with pytest.raises(InputError, match="shape"):
        lp.contains(M[:, :3], [1, 1, 1])
    with pytest.raises(InputError):
        lp.contains(M, [1.0, float("nan"), 0.0])
    # the solver's arrays are rewritten per call: alternating data keeps the right verdicts
    for _ in range(3):
        assert lp.contains(M, [1, 2, 3]).contained
        assert not lp.contains(M, [-1, 2, 3]).contained
        assert lp.contains(-M, [-1, -2, -3]).contained
    # a hair inside the boundary (well within CONE_TOL): feasible by every route
    x = np.array([1.0, 1.0, -0.1 * CONE_TOL])
    assert lp.contains(M, x).contained == bool(Cone(M).contains(x)) is True
    r = lp.contains(M, [2.0, 3.0, 4.0])
    assert r.residual is not None and r.residual < 1e-6  # recomputed certificate


def test_zero_vector_and_rank_zero_cone():
    assert Cone(np.eye(3)).contains(np.zeros(3))
    zero = Cone(np.zeros((3, 2)))
    assert zero.rank == 0 and zero.contains(np.zeros(3)) and not zero.contains([1.0, 0, 0])


def test_single_query_facet_route_matches_cone():
    """contains(..., "facets") (no Cone object for full-rank 3-D cones) agrees with Cone."""
    rng = np.random.default_rng(99)
    for _ in range(300):
        n = int(rng.integers(3, 8))
        M, x = rng.normal(size=(3, n)), rng.normal(size=3)
        assert contains(M, x).contained == bool(Cone(M).contains(x))
    planar = np.array([[1.0, 0, 1, 2], [0, 1.0, 1, 1], [0, 0, 0, 0]])  # rank 2: Cone's route
    for x, ok in (([1, 1, 0], True), ([1, 1, 1e-3], False), ([-1, 1, 0], False)):
        assert contains(planar, x).contained is ok
    with_zero = np.array([[1.0, 0, 0, 0], [0, 1.0, 0, 0], [0, 0, 1.0, 0]])
    assert contains(with_zero, [1, 2, 3]).contained
    assert not contains(with_zero, [-1, 2, 3]).contained

"""Force-flow diagrams (Def. 3), transition stability (Def. 1-2) and the paper's findings."""

import json

import numpy as np
import pytest

from fscells import (
    EnvelopingGrasp,
    ForceFlowDiagram,
    GraspModel,
    InputError,
    VirtualPipe,
    force_flow,
    sphere,
    transition_stability,
    tsuzumi,
)
from fscells.grasp.forceflow import force_flow_model, grid_positions
from fscells.grasp.plot import plot_force_flow

GRID = 5

#: Mirror-image bounds from the exact route: equal up to round-off of O(10) N values.
SYMMETRY_TOL = 1e-9

#: The exact route vs an interior-point one (Clarabel, cvxpy): ~1e-8 relative on O(10) N.
ROUTES_TOL = 1e-5


@pytest.fixture(scope="module")
def diagrams():
    """Top views of the four objects of Figs. 8 and 10-12, and the sphere's side view."""
    return {
        "sphere": force_flow("sphere", grid=GRID, view="top"),
        "convex": force_flow("tsuzumi", r=0.3, grid=GRID, view="top"),
        "cylinder": force_flow("tsuzumi", r=0.2, grid=GRID, view="top"),
        "concave": force_flow("tsuzumi", r=0.1, grid=GRID, view="top"),
        "sphere-side": force_flow("sphere", grid=GRID, view="side", transition=False),
    }


def test_json_contract_exactly(diagrams):
    doc = json.loads(json.dumps(diagrams["sphere"].to_dict()))
    assert list(doc) == ["object", "view", "points", "transition_stable", "parameters"]
    assert doc["object"] == "sphere" and doc["view"] == "top"
    assert isinstance(doc["transition_stable"], bool)
    assert len(doc["points"]) == GRID * GRID
    for p in doc["points"]:
        assert list(p) == ["position", "flow", "min", "max"]
        assert len(p["position"]) == 3 and p["position"][2] == 0.0
        for key in ("flow", "min", "max"):
            assert list(p[key]) == ["x", "y", "z"]
        for a in "xyz":
            assert p["flow"][a] in (-1, 0, 1)
            lo, hi = p["min"][a], p["max"][a]
            assert lo <= hi
            # Def. 3: an arrow iff min and max share a sign, pointing to that sign
            assert p["flow"][a] == (1 if lo > 0 else -1 if hi < 0 else 0)
    assert force_flow("tsuzumi", r=0.1, grid=1, transition=False).to_dict()["object"] == "tsuzumi"


def test_grid_frame():
    top = grid_positions("top", 3, 0.1)
    side = grid_positions("side", 3, 0.1)
    assert top[4].tolist() == [0.0, 0.0, 0.0]  # the origin is the middle point
    assert top[:, 2].tolist() == [0.0] * 9 and side[:, 1].tolist() == [0.0] * 9
    assert top[1].tolist() == [0.0, -0.1, 0.0]  # the second coordinate is outermost
    assert side[-1].tolist() == [0.1, 0.0, 0.1]


def _by_y(diagram, y):
    return [p for p in diagram.points if np.isclose(p.position[1], y)]


def test_mirror_symmetry_of_the_top_view(diagrams):
    # the hand and the objects are symmetric under y -> -y: the y bounds swap and flip sign
    e = diagrams["sphere"].extent
    for d in diagrams.values():
        if d.view != "top":
            continue
        for p, q in zip(_by_y(d, e), _by_y(d, -e), strict=True):
            assert p.minimum["y"] == pytest.approx(-q.maximum["y"], abs=SYMMETRY_TOL)
            assert p.flow["y"] == -q.flow["y"]
            assert p.minimum["z"] == pytest.approx(q.minimum["z"], abs=SYMMETRY_TOL)


def test_sphere_top_view_pushes_away_from_the_axis(diagrams):
    # Fig. 8 (b): off the axis the object is pushed further away; no stable pipe exists
    d = diagrams["sphere"]
    e = d.extent
    assert all(p.flow["y"] == 1 for p in _by_y(d, e))
    assert all(p.flow["y"] == -1 for p in _by_y(d, -e))
    assert d.transition_stable is False


def test_convex_tsuzumi_is_unstable(diagrams):
    d = diagrams["convex"]
    assert all(p.flow["y"] == 1 for p in _by_y(d, d.extent))
    assert d.transition_stable is False


def test_cylinder_is_critical(diagrams):
    # Fig. 11: r = R; the normals have no y component, only friction acts along the axis:
    # the y range is symmetric about 0 everywhere, so "o" (may stop) at every point
    d = diagrams["cylinder"]
    for p in d.points:
        assert p.flow["y"] == 0
        assert p.minimum["y"] == pytest.approx(-p.maximum["y"], abs=SYMMETRY_TOL)
    assert d.transition_stable is False


def test_concave_tsuzumi_moves_toward_y0_and_is_stable(diagrams):
    # Fig. 12: the object always moves toward y = 0; the transition is stable
    d = diagrams["concave"]
    assert all(p.flow["y"] == -1 for p in _by_y(d, d.extent))
    assert all(p.flow["y"] == 1 for p in _by_y(d, -d.extent))
    assert d.transition_stable is True
    assert d.transition is not None and d.transition.stable


def test_sphere_side_view_lifts_toward_the_palm(diagrams):
    # Fig. 8 (a): below the origin the object is guaranteed to slide toward the palm (+z)
    d = diagrams["sphere-side"]
    lifted = [p.flow["z"] for p in d.points if p.position[2] <= 0]
    assert lifted and all(f == 1 for f in lifted)


def test_routes_agree_on_a_diagram():
    ref = force_flow("tsuzumi", r=0.1, grid=3, view="side", transition=False)
    for method in ("clarabel", "cvxpy"):
        other = force_flow("tsuzumi", r=0.1, grid=3, view="side", transition=False, method=method)
        for p, q in zip(ref.points, other.points, strict=True):
            assert p.flow == q.flow
            for a in "xyz":
                assert p.minimum[a] == pytest.approx(q.minimum[a], abs=ROUTES_TOL)


def test_transition_stability_definition_2():
    g = EnvelopingGrasp(tsuzumi(r=0.1))
    ok = transition_stability(g, VirtualPipe(0.1, -0.1, 0.1))
    assert ok.stable and ok.start_ok and ok.boundary_ok and ok.inside
    assert ok.axial_margin > 0 and ok.inward_margin > 0
    narrow = transition_stability(g, VirtualPipe(0.025, -0.1, 0.1))
    assert not narrow.stable and not narrow.boundary_ok and narrow.failures
    # a goal away from the palm: the object is lifted, so the axial condition fails
    down = transition_stability(g, VirtualPipe(0.1, 0.0, -0.1))
    assert not down.start_ok
    # a pipe leaving U_G (the fingers' planes miss the object) cannot be stable
    out = transition_stability(EnvelopingGrasp(sphere()), VirtualPipe(0.3, -0.05, 0.05))
    assert not out.inside and not out.stable and np.isnan(out.inward_margin)


def test_user_model_through_grasp_model():
    g = EnvelopingGrasp(sphere())
    model = GraspModel(g.configurations, g.torques, g.weight)
    pts = force_flow_model(model, [[0.0, 0.1, 0.0]])
    assert pts[0].flow["y"] == 1
    assert transition_stability(model, VirtualPipe(0.05, -0.05, 0.05)).stable is False


def test_outside_u_g_points_are_o_with_null_bounds():
    d = force_flow("sphere", grid=3, extent=0.3, transition=False)  # |y| = 0.3 > R
    corner = d.points[0].to_dict()
    assert corner["flow"] == {"x": 0, "y": 0, "z": 0}
    assert corner["min"] == {"x": None, "y": None, "z": None}
    json.dumps(d.to_dict())


@pytest.mark.parametrize(
    "kwargs",
    [
        {"grid": 4},
        {"grid": 0},
        {"grid": -3},
        {"grid": 2.5},
        {"R": 0.0},
        {"R": -0.2},
        {"r": -0.1, "object": "tsuzumi"},
        {"r": 0.0},
        {"view": "front"},
        {"object": "cube"},
        {"method": "simplex"},
        {"extent": -1.0},
        {"R": 1e300},  # lengths beyond the coordinate range overflowed (traceback, exit 1)
        {"R": 1e-300},
        {"extent": 1e300},
    ],
)
def test_bad_input(kwargs):
    args = {"object": "sphere", "grid": 3, "transition": False} | kwargs
    with pytest.raises(InputError):
        force_flow(**args)


def test_pipe_validation():
    with pytest.raises(InputError):
        VirtualPipe(0.0, 0.0, 1.0)
    with pytest.raises(InputError):
        VirtualPipe(0.1, 0.5, 0.5)


def test_plot_writes_a_png(tmp_path, diagrams):
    pytest.importorskip("matplotlib")
    path = tmp_path / "flow.png"
    plot_force_flow(diagrams["concave"], str(path))
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with pytest.raises(InputError):
        plot_force_flow("not a diagram", str(path))
    assert isinstance(diagrams["concave"], ForceFlowDiagram)


def test_flows_array_layout():
    # entry [i, j]: x = c[j], second coordinate = c[i], c ascending (row 0 at y = -extent);
    # the concave tsuzumi's y flow is +1 on the row y = -extent (pushed toward y = 0)
    d = force_flow("tsuzumi", r=0.1, grid=3, transition=False)
    F = d.flows("y")
    for k, p in enumerate(d.points):
        i, j = divmod(k, 3)
        assert p.position[0] == pytest.approx((j - 1) * d.extent)
        assert p.position[1] == pytest.approx((i - 1) * d.extent)
        assert F[i, j] == p.flow["y"]
    assert F[0].tolist() == [1, 1, 1] and F[-1].tolist() == [-1, -1, -1]


@pytest.mark.parametrize("value", ["2", None, 2.0, float("nan"), float("inf"), True, 0])
def test_whole_number_inputs_refuse_other_types_by_name(value):
    """The links of an enveloping grasp and the sampling counts of the transition test take
    whole numbers (Python or numpy ints): a string, None, a float (even 2.0), nan, inf or a bool
    is refused with an InputError naming the field, not a TypeError or OverflowError."""
    with pytest.raises(InputError, match="links"):
        EnvelopingGrasp(sphere(), links=value)
    pipe = VirtualPipe(0.1, -0.1, 0.1)
    g = EnvelopingGrasp(tsuzumi(r=0.1), links=np.int64(2))  # numpy ints are whole numbers
    for field in ("rings", "angles", "heights"):
        with pytest.raises(InputError, match=field):
            transition_stability(g, pipe, **{field: value})

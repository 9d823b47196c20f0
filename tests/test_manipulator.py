"""Cone manipulator frames, palms and two-palm contact poses (Ch. 3 of the thesis)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from quasistatic import InputError, builtin_part
from quasistatic.palms.energy import potential_energy
from quasistatic.palms.manipulator import (
    CONTACT_TOL,
    ConeManipulator,
    baseline_tilt,
    beta_max,
    check_cone,
    check_opening,
    check_palm,
    contact_pose,
    palm_sign,
    resting_orientation,
    tilt_sense,
)
from tests.polygons import random_part


def random_cone(rng: np.random.Generator) -> tuple[float, float]:
    phi = float(rng.uniform(0.05, math.pi))
    return phi, float(rng.uniform(-1.0, 1.0) * beta_max(phi))


def test_palms_horizontal_at_the_baselines():
    """beta = +(pi - phi)/2 puts the left palm along -x, beta = -(pi - phi)/2 the right along +x."""
    for phi in (0.3, 1.0, math.pi / 2, 2.5):
        left = ConeManipulator.create(phi, baseline_tilt("left", phi))
        right = ConeManipulator.create(phi, baseline_tilt("right", phi))
        assert np.allclose(left.left_direction, [-1.0, 0.0])
        assert np.allclose(left.left_normal, [0.0, 1.0])
        assert np.allclose(right.right_direction, [1.0, 0.0])
        assert np.allclose(right.right_normal, [0.0, 1.0])
        assert left.palm_slope("left") == pytest.approx(0.0, abs=1e-12)
        assert right.palm_slope("right") == pytest.approx(0.0, abs=1e-12)


def test_palm_geometry_opening_and_bisector():
    rng = np.random.default_rng(3)
    for _ in range(20):
        phi, beta = random_cone(rng)
        cone = ConeManipulator.create(phi, beta)
        dl, dr = cone.left_direction, cone.right_direction
        # the left ray is phi counterclockwise of the right ray
        assert math.atan2(dr[0] * dl[1] - dr[1] * dl[0], dr @ dl) == pytest.approx(phi)
        # the cone frame's +y (bisector) is the world up-vector rotated by beta
        bis = cone.to_world([0.0, 1.0])
        assert np.allclose(bis, [-math.sin(beta), math.cos(beta)])
        assert np.allclose((dl + dr) / np.linalg.norm(dl + dr), bis)
        # inward normals point into the cone, i.e. toward the bisector
        assert cone.left_normal @ bis > 0 and cone.right_normal @ bis > 0
        assert np.allclose(cone.to_cone(cone.to_world([0.3, -0.2])), [0.3, -0.2])


def test_signs_and_senses():
    assert palm_sign("left") == -1 and palm_sign("right") == 1
    assert tilt_sense("left") == "cw" and tilt_sense("right") == "ccw"


@pytest.mark.parametrize("bad", [0.0, -0.1, math.pi + 1e-6, float("nan"), float("inf"), "1", True])
def test_bad_openings(bad):
    with pytest.raises(InputError, match=r"opening: got .*expected a cone opening in \(0, pi\]"):
        check_opening(bad)


def test_bad_tilts_and_palms():
    with pytest.raises(InputError, match="tilt"):
        check_cone(1.0, beta_max(1.0) + 1e-6)
    with pytest.raises(InputError):
        check_cone(math.pi, 0.01)  # the flat floor admits no tilt
    assert check_cone(math.pi, 0.0) == (math.pi, 0.0)
    assert check_opening(3.1415926536) == math.pi  # pi typed to 10 decimals is pi
    assert check_cone(1.0, beta_max(1.0) + 1e-12)[1] == beta_max(1.0)  # round-off is clamped
    with pytest.raises(InputError, match="palm"):
        check_palm("up")


def test_resting_orientations_hand_derived():
    """Rectangle 3x2: edge 0 has direction +x (alpha = 0), edge 1 +y (alpha = pi/2). On a
    horizontal palm an edge points +x (left palm: toward the hinge; right palm: away from it),
    so theta = -alpha: 0 for edge 0, -pi/2 for edge 1, on either palm."""
    rect = builtin_part("rectangle-3x2")
    for phi in (0.4, 1.7):
        for palm in ("left", "right"):
            b = baseline_tilt(palm, phi)
            assert resting_orientation(rect, 0, palm, phi, b) == pytest.approx(0.0, abs=1e-12)
            assert resting_orientation(rect, 1, palm, phi, b) == pytest.approx(-math.pi / 2)


def test_square_in_right_angle_corner():
    """Left palm horizontal, right palm vertical (phi = pi/2, beta = pi/4): the square sits in the
    corner x <= 0, y >= 0, edge 0 on the left palm, edge 1 on the right palm, CG (-1/2, 1/2)."""
    pose = contact_pose(builtin_part("square"), 0.0, math.pi / 2, math.pi / 4)
    assert pose.left_edge == 0 and pose.right_edge == 1
    assert pose.cg == pytest.approx((-0.5, 0.5))
    assert pose.left_vertices == (0, 1) and pose.right_vertices == (1, 2)
    tri = pose.triangle
    assert tri.left == pytest.approx((-1.0, 0.0), abs=1e-12)
    assert tri.right == pytest.approx((0.0, 0.0), abs=1e-12)


def test_contact_pose_touches_both_palms_from_inside():
    rng = np.random.default_rng(11)
    for _ in range(30):
        part = random_part(rng, int(rng.integers(3, 9)))
        phi, beta = random_cone(rng)
        theta = float(rng.uniform(-math.pi, math.pi))
        pose = contact_pose(part, theta, phi, beta)
        cone = ConeManipulator.create(phi, beta)
        tol = 10 * CONTACT_TOL * part.size
        for n in (cone.left_normal, cone.right_normal):
            d = pose.vertices @ n
            assert d.min() == pytest.approx(0.0, abs=tol)  # touches the palm line ...
        # ... on the palm rays (inside the cone), not on their extensions past the hinge
        tri = pose.triangle
        for p, direc in ((tri.left, cone.left_direction), (tri.right, cone.right_direction)):
            assert np.dot(p, direc) >= -tol
        # the pose's CG height is the potential energy (two routes: 2x2 solve vs closed form)
        assert pose.height == pytest.approx(potential_energy(part, theta, phi, beta), abs=1e-9)


def test_rigid_motion_of_the_part_changes_nothing():
    rng = np.random.default_rng(5)
    part = random_part(rng, 6)
    moved = part.transformed(angle=0.7, offset=(3.0, -2.0))
    for _ in range(10):
        phi, beta = random_cone(rng)
        theta = float(rng.uniform(-3, 3))
        assert potential_energy(moved, theta - 0.7, phi, beta) == pytest.approx(
            potential_energy(part, theta, phi, beta))

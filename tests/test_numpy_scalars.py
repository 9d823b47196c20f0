"""numpy scalars where the API takes numbers: research scripts compute edges, openings, margins
and counts with numpy, and get the answers of the same Python numbers (bools stay refused)."""

from __future__ import annotations

import numpy as np
import pytest

from quasistatic import InputError, builtin_part, part_from_dict, plan
from quasistatic.dynamics.speed_limit import max_palm_speed
from quasistatic.numbers import is_integer, is_real
from quasistatic.palms.homing import home
from quasistatic.palms.simulate import execute

RECT = builtin_part("rectangle-3x2")


def test_plan_takes_numpy_edges_in_tuples_and_a_numpy_margin():
    want = plan(RECT, (0, "left"), (3, "any"), margin=0.05).to_dict()
    got = plan(RECT, (np.int64(0), "left"), (np.int32(3), "any"), margin=np.float32(0.05))
    assert got.to_dict()["found"] and got.to_dict()["path"] == want["path"]
    with pytest.raises(InputError, match="^start: "):
        plan(RECT, (np.bool_(True), "left"), (3, "any"))


def test_home_takes_a_numpy_goal_edge():
    assert (home(RECT, goal=(np.int64(0), "any")).to_dict()
            == home(RECT, goal=(0, "any")).to_dict())


def test_execute_takes_a_numpy_step():
    controls = [(np.pi, 0.0), (2.0, 0.0), (2.0, -0.5)]
    want = execute(RECT, 0, "left", controls, step=0.05)
    got = execute(RECT, 0, "left", controls, step=np.float32(0.05))
    assert got.to_dict() == want.to_dict()
    with pytest.raises(InputError, match="^step: "):
        execute(RECT, 0, "left", controls, step=np.float64(0.7))


def test_a_part_file_radius_of_gyration_may_be_a_numpy_number():
    doc = {"vertices": [[0, 0], [3, 0], [3, 2], [0, 2]]}
    a = part_from_dict({**doc, "radius_of_gyration": 1.25})
    b = part_from_dict({**doc, "radius_of_gyration": np.float32(1.25)})
    assert a.radius_of_gyration == b.radius_of_gyration == 1.25
    with pytest.raises(InputError, match="^part.radius_of_gyration: "):
        part_from_dict({**doc, "radius_of_gyration": True})


def test_speed_limit_grid_may_be_a_numpy_integer():
    kw = dict(barrier=0.3, speed_min=0.2, speed_max=2.0, tol=0.01)
    assert (max_palm_speed(1.0, grid=np.int64(4), **kw).to_dict()
            == max_palm_speed(1.0, grid=4, **kw).to_dict())
    with pytest.raises(InputError, match="^grid: "):
        max_palm_speed(1.0, grid=np.float64(4.0), **kw)


@pytest.mark.parametrize("value, integer, real", [
    (3, True, True), (np.int8(3), True, True), (np.uint64(3), True, True),
    (3.0, False, True), (np.float16(3), False, True), (True, False, False),
    (np.bool_(False), False, False), ("3", False, False), (None, False, False),
])
def test_what_counts_as_a_number(value, integer, real):
    assert is_integer(value) is integer and is_real(value) is real

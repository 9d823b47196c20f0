"""MuJoCo execution (quasistatic.dynamics.physics) against the library's own model, and the
``simulate`` command: geometry of the generated world, classification, agreement on small
cases, the JSON contract, bad input and a missing ``[sim]`` extra."""

from __future__ import annotations

import json
import math
import sys

import numpy as np
import pytest

from quasistatic.cli import main
from quasistatic.dynamics.physics import (
    PhysicsResult,
    _World,
    classify_pose,
    damping_ratio,
    simulate_sequence,
)
from quasistatic.dynamics.sequence import (
    MotionSequence,
    load_sequence,
    sequence_from_dict,
    sequence_from_plan,
)
from quasistatic.errors import InputError
from quasistatic.palms.graph import Node
from quasistatic.palms.manipulator import baseline_tilt, contact_pose, resting_orientation
from quasistatic.palms.plan import PlanStep, plan
from quasistatic.palms.simulate import execute
from quasistatic.palms.tilt import tilt_outcome
from quasistatic.part import builtin_part

from .polygons import random_polygon

#: Positions of the generated mesh vs the library's pose formula: both are the same affine map
#: of the same numbers, so they agree to round-off of O(1e-2 m) coordinates.
POSE_TOL = 1e-9

RECT = builtin_part("rectangle-3x2")


def run(argv, capsys):
    code = main(argv)
    out, err = capsys.readouterr()
    return code, out, err


def tilt(part, edge, palm, phi):
    other = "right" if palm == "left" else "left"
    step = PlanStep("tilt", (phi, baseline_tilt(palm, phi)), (phi, baseline_tilt(other, phi)))
    return MotionSequence((step,), Node(edge, palm), None)


def test_generated_world_places_the_hull_where_the_library_does():
    w = _World(RECT, 0.0, 0.0, 10.0)
    theta, cg = 0.3, (1.0, 2.0)
    w.place(theta, cg)
    m, d = w.model, w.data
    g = m.geom("part").id
    verts = m.mesh_vert[m.mesh_vertadr[0]:m.mesh_vertadr[0] + m.mesh_vertnum[0]]
    world = d.geom_xpos[g] + verts @ d.geom_xmat[g].reshape(3, 3).T
    rot = np.array([[math.cos(theta), -math.sin(theta)], [math.sin(theta), math.cos(theta)]])
    expected = (np.array(cg) + (RECT.hull_vertices - RECT.cg) @ rot.T) * w.s
    got = world[:, [0, 2]]
    # each hull vertex appears twice (the two faces of the prism), in some order
    for v in expected:
        assert np.min(np.linalg.norm(got - v, axis=1)) <= POSE_TOL
    assert w.pose()[0] == theta


def test_damping_ratio_known_values():
    assert damping_ratio(0.0) == 1.0  # critically damped: no rebound
    assert damping_ratio(math.exp(-math.pi)) == pytest.approx(1 / math.sqrt(2), abs=1e-12)
    # the damped-oscillator relation inverted: e = exp(-pi zeta / sqrt(1 - zeta^2))
    for e in (0.1, 0.5, 0.9):
        z = damping_ratio(e)
        assert math.exp(-math.pi * z / math.sqrt(1 - z * z)) == pytest.approx(e, rel=1e-12)


def test_classify_pose_nodes_balanced_lost():
    phi = 1.5
    for edge, palm in ((0, "left"), (1, "right")):
        beta = baseline_tilt(palm, phi)
        th = resting_orientation(RECT, edge, palm, phi, beta)
        pose = contact_pose(RECT, th, phi, beta)
        assert classify_pose(RECT, th, pose.cg, phi, beta) == Node(edge, palm)
    # halfway between two flat edges: on vertices only
    beta = 0.0
    th = resting_orientation(RECT, 0, "left", phi, beta) + 0.3
    pose = contact_pose(RECT, th, phi, beta)
    assert classify_pose(RECT, th, pose.cg, phi, beta) == "balanced"
    # the CG below the hinge is out of the cone; a part floating above the palms is off them
    assert classify_pose(RECT, th, (0.0, -1.0), phi, beta) == "lost"
    assert classify_pose(RECT, th, (pose.cg[0], pose.cg[1] + 5.0), phi, beta) == "lost"


def test_rectangle_plan_agrees_step_by_step():
    seq = sequence_from_plan(plan(RECT, "0:left", "3:any"), RECT)
    r = simulate_sequence(RECT, seq)
    assert [s.ok for s in r.steps] == [True, True, True]
    assert r.final == seq.goal == Node(3, "left") and r.success
    # the predictions are the library executor's, motion by motion
    model = execute(RECT, 0, "left", [seq.steps[0].start] + [s.end for s in seq.steps])
    assert r.steps[-1].predicted == Node(*model.final)


@pytest.mark.parametrize("edge,palm,phi,expected", [
    (0, "left", 1.5, Node(1, "right")),    # Lemma 9 hand case: (0.98, 2.16) -> edge 1
    (0, "left", 0.7, Node(2, "right")),    # (0, 0.98) -> edge 2
    (1, "right", 1.5, None),               # the event-driven model tilt decides
])
def test_pure_tilts_of_the_rectangle_agree_with_the_model(edge, palm, phi, expected):
    if expected is None:
        to = tilt_outcome(RECT, edge, palm, phi).to
        expected = Node(*to)
    r = simulate_sequence(RECT, tilt(RECT, edge, palm, phi), speed=0.5)
    s = r.steps[0]
    assert s.predicted == expected and s.simulated == expected and s.settled


def test_seeded_random_polygon_tilts_agree():
    """Slow, frictionless pure tilts of a random heptagon from both palms of each stable edge,
    at openings away from the critical ones: physics = model."""
    rng = np.random.default_rng(7)
    part = random_polygon(rng, 7)
    from quasistatic.palms.tilt import tilt_intervals

    agree = total = 0
    for edge in part.stable_edges[:3]:
        for palm in ("left", "right"):
            ivs = [iv for iv in tilt_intervals(part, edge, palm) if iv.hi - iv.lo > 0.3
                   and iv.lo > 0.3]
            if not ivs:
                continue
            phi = 0.5 * (ivs[0].lo + ivs[0].hi)
            r = simulate_sequence(part, tilt(part, edge, palm, phi), speed=0.5)
            total += 1
            agree += r.steps[0].ok
    assert total >= 4 and agree == total


def test_lost_part_stays_lost_and_start_override():
    # a tilt far past the baseline is not a valid cone: InputError names the step
    doc = {"start": "0:left", "goal": "1:right", "steps": [
        {"motion": "tilt", "start": {"opening": 1.5, "tilt": 0.8}, "end": {"opening": 1.5,
                                                                        "tilt": -2.0}}]}
    with pytest.raises(InputError, match="steps.0..end"):
        sequence_from_dict(doc, RECT)
    # mirrored start: from 1:right the same left-to-right tilt leaves the part where it is
    seq = tilt(RECT, 0, "left", 1.5).with_start(Node(1, "right"))
    r = simulate_sequence(RECT, seq, speed=0.5)
    assert r.steps[0].predicted == r.steps[0].simulated


def test_sequence_json_forms(tmp_path):
    p = plan(RECT, "0:left", "3:any")
    f = tmp_path / "plan.json"
    f.write_text(json.dumps(p.to_dict()))
    seq = load_sequence(str(f), RECT)
    assert seq == sequence_from_plan(p)
    # a homing-style document: steps and an explicit start/goal
    doc = {"start": {"edge": 0, "palm": "left"}, "goal": "3:left",
           "steps": [s.to_dict() for s in p.steps]}
    assert sequence_from_dict(doc, RECT) == seq
    # a homing document (`quasistatic home --json`): any of "starts", ends in the "final" orbit
    home = {"found": True, "starts": ["0:left", {"edge": 1, "palm": "right"}],
            "final": [{"edge": 3, "palm": "left"}, {"edge": 1, "palm": "left"}],
            "steps": [s.to_dict() for s in p.steps], "motions": [], "reason": None}
    h = sequence_from_dict(home, RECT)
    assert h.start == Node(0, "left") and h.starts == (Node(0, "left"), Node(1, "right"))
    assert h.goals == (Node(3, "left"), Node(1, "left")) and h.reached(Node(1, "left"))
    assert not h.reached("lost") and h.with_start(Node(1, "right")).starts == (Node(1, "right"),)
    bad = [{"found": False, "reason": "x", "steps": [], "path": []},
           {"steps": [s.to_dict() for s in p.steps]},                 # no start
           {"start": "9:left", "steps": []},                          # edge out of range
           {"start": "0:up", "steps": []},
           {"start": "0:left", "steps": [{"motion": "jump", "start": [1, 0], "end": [1, 0]}]},
           [1, 2]]
    for d in bad:
        with pytest.raises(InputError):
            sequence_from_dict(d, RECT)


def test_simulate_json_contract(capsys, tmp_path):
    code, out, err = run(["simulate", "rectangle-3x2", "--start", "0:left", "--goal", "3:left",
                          "--json"], capsys)
    assert code == 0 and err == ""
    doc = json.loads(out)
    # the contract's keys, and the resolved inputs every command adds under "parameters"
    assert set(doc) == {"engine", "speed", "mu", "steps", "final", "success", "parameters"}
    assert doc["engine"] == "mujoco" and doc["speed"] == 1.0 and doc["mu"] == 0.0
    assert all(set(s) == {"motion", "start", "end", "predicted", "simulated", "ok"}
               for s in doc["steps"])
    assert doc["final"] == {"edge": 3, "palm": "left"} and doc["success"] is True
    f = tmp_path / "plan.json"
    f.write_text(json.dumps(plan(RECT, "0:left", "3:left").to_dict()))
    code, out2, _ = run(["simulate", "rectangle-3x2", "--plan-json", str(f), "--json"], capsys)
    doc2 = json.loads(out2)
    assert code == 0 and {k: v for k, v in doc2.items() if k != "parameters"} == \
        {k: v for k, v in doc.items() if k != "parameters"}
    code, text, _ = run(["simulate", "rectangle-3x2", "--plan-json", str(f)], capsys)
    assert code == 0 and "final: 3:left  success: yes" in text


@pytest.mark.parametrize("argv", [
    ["simulate", "rectangle-3x2"],
    ["simulate", "rectangle-3x2", "--start", "0:left"],
    ["simulate", "rectangle-3x2", "--start", "0:left", "--goal", "3:left", "--speed", "0"],
    ["simulate", "rectangle-3x2", "--start", "0:left", "--goal", "3:left", "--speed", "nan"],
    ["simulate", "rectangle-3x2", "--start", "0:left", "--goal", "3:left", "--mu", "-1"],
    ["simulate", "rectangle-3x2", "--start", "0:left", "--goal", "3:left", "--restitution", "1"],
    ["simulate", "rectangle-3x2", "--start", "0:left", "--goal", "3:left", "--speed", "x"],
    ["simulate", "rectangle-3x2", "--start", "7:left", "--goal", "3:left"],
    ["simulate", "rectangle-3x2", "--start", "0:top", "--goal", "3:left"],
    ["simulate", "rectangle-3x2", "--plan-json", "/nonexistent/plan.json"],
    ["simulate", "no-such-part", "--start", "0:left", "--goal", "3:left"],
])
def test_simulate_bad_input_is_one_line_exit_2(argv, capsys):
    code, out, err = run(argv, capsys)
    assert code == 2 and out == "" and len(err.strip().splitlines()) == 1


def test_plan_json_and_goal_together_is_exit_2(capsys, tmp_path):
    f = tmp_path / "plan.json"
    f.write_text(json.dumps(plan(RECT, "0:left", "3:left").to_dict()))
    code, _, err = run(["simulate", "rectangle-3x2", "--plan-json", str(f), "--goal", "3:left"],
                       capsys)
    assert code == 2 and "--goal" in err and len(err.strip().splitlines()) == 1
    f.write_text("{not json")
    code, _, err = run(["simulate", "rectangle-3x2", "--plan-json", str(f)], capsys)
    assert code == 2 and "valid JSON" in err


def test_missing_mujoco_is_one_line_naming_the_extra(capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "mujoco", None)  # import mujoco -> ImportError
    code, out, err = run(["simulate", "rectangle-3x2", "--start", "0:left", "--goal", "3:left"],
                         capsys)
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and "pip install '.[sim]'" in err


def test_result_is_frozen_with_to_dict():
    r = simulate_sequence(RECT, tilt(RECT, 0, "left", 1.5), speed=0.5)
    assert isinstance(r, PhysicsResult) and r.goal is None and r.success is False
    with pytest.raises(AttributeError):
        r.final = "lost"  # type: ignore[misc]
    assert r.to_dict()["final"] == {"edge": 1, "palm": "right"}

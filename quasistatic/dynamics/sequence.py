r"""Palm motion sequences (plans and homing sequences) as inputs to execution engines.

A sequence is what a plan or a homing sequence prescribes to the device: palm motions
``(motion, start, end)`` with ``start``/``end`` cone configurations :math:`(\phi, \beta)` in
radians (:mod:`quasistatic.palms.manipulator`), a start state (the stable edge resting on a palm
when the first motion begins) and the goal state it should end in. The JSON form is the one the
``plan`` command prints (and a homing sequence uses the same ``"steps"``)::

    {"path": [{"edge": 0, "palm": "left"}, ...],          # plan: start = path[0], goal = path[-1]
     "starts": [...], "final": [...],                      # homing: any of starts, ends in final
     "start": "0:left" | {"edge": 0, "palm": "left"},     # optional (overrides path[0])
     "goal": "3:left" | {"edge": 3, "palm": "left"},      # optional (overrides path[-1])
     "steps": [{"motion": "tilt", "start": {"opening": phi, "tilt": beta},
                "end": {"opening": phi, "tilt": beta}}, ...]}

>>> from quasistatic.part import builtin_part
>>> from quasistatic.palms.plan import plan
>>> seq = sequence_from_plan(plan(builtin_part("square"), "0:left", "1:any"))
>>> str(seq.start), str(seq.goal), [s.motion for s in seq.steps]
('0:left', '1:right', ['tilt'])
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from ..errors import InputError
from ..numbers import real_number
from ..palms.graph import Node
from ..palms.manipulator import check_cone
from ..palms.plan import Plan, PlanStep, parse_state
from ..part import Part

__all__ = ["MotionSequence", "parse_node", "sequence_from_plan", "sequence_from_dict",
           "load_sequence"]

_MOTIONS = ("tilt", "squeeze", "move")


@dataclass(frozen=True)
class MotionSequence:
    """Palm motions with the state they start from and the state(s) they should end in.

    ``goal`` is None when the sequence names none (then nothing counts as success). A homing
    sequence may end in any state of a symmetry orbit (``goals``, which holds ``goal`` first)
    and works from any of its ``starts`` (``start`` first); a plan has one of each.
    """

    steps: tuple[PlanStep, ...]
    start: Node
    goal: Node | None
    goals: tuple[Node, ...] = ()
    starts: tuple[Node, ...] = ()

    def __post_init__(self) -> None:
        if not self.goals and self.goal is not None:
            object.__setattr__(self, "goals", (self.goal,))
        if not self.starts:
            object.__setattr__(self, "starts", (self.start,))

    def reached(self, state: Any) -> bool:
        """Whether ``state`` (a node, ``"balanced"`` or ``"lost"``) is a goal state."""
        return isinstance(state, Node) and state in self.goals

    def to_dict(self) -> dict[str, Any]:
        return {"start": self.start.to_dict(),
                "goal": None if self.goal is None else self.goal.to_dict(),
                "steps": [s.to_dict() for s in self.steps]}

    def with_start(self, start: Node) -> MotionSequence:
        return MotionSequence(self.steps, start, self.goal, self.goals, (start,))


def parse_node(spec: Any, field: str) -> Node:
    """A state ``"I:left"``, ``(I, palm)`` or ``{"edge": I, "palm": palm}`` as a :class:`Node`."""
    if isinstance(spec, Node):
        return spec
    if isinstance(spec, dict):
        if set(spec) != {"edge", "palm"}:
            raise InputError(field, spec, 'a state {"edge": I, "palm": "left"|"right"}')
        spec = (spec["edge"], spec["palm"])
    edge, palm = parse_state(spec, field)
    assert palm is not None
    return Node(edge, palm)


def _cone(doc: Any, field: str) -> tuple[float, float]:
    if isinstance(doc, dict):
        if set(doc) != {"opening", "tilt"}:
            raise InputError(field, doc, 'a cone {"opening": phi, "tilt": beta} (radians)')
        return check_cone(doc["opening"], doc["tilt"], field)
    if isinstance(doc, (list, tuple)) and len(doc) == 2:
        return check_cone(doc[0], doc[1], field)
    raise InputError(field, doc, 'a cone {"opening": phi, "tilt": beta} (radians)')


def _step(doc: Any, k: int) -> PlanStep:
    if isinstance(doc, PlanStep):
        return PlanStep(doc.motion, check_cone(*doc.start, f"steps[{k}].start"),
                        check_cone(*doc.end, f"steps[{k}].end"), doc.margin)
    if not isinstance(doc, dict) or not {"start", "end"} <= set(doc):
        raise InputError(f"steps[{k}]", doc, 'a palm motion {"motion", "start", "end"}')
    motion = doc.get("motion", "move")
    if motion not in _MOTIONS:
        raise InputError(f"steps[{k}].motion", motion, "one of " + ", ".join(_MOTIONS))
    margin = doc.get("margin")
    if margin is not None:
        margin = real_number(margin, f"steps[{k}].margin", "a tilt's opening margin (rad) or null")
    return PlanStep(str(motion), _cone(doc["start"], f"steps[{k}].start"),
                    _cone(doc["end"], f"steps[{k}].end"),
                    margin)


def _check_nodes(part: Part | None, seq: MotionSequence) -> MotionSequence:
    if part is None:
        return seq
    m = len(part.edges)
    for name, nodes in (("start", seq.starts), ("goal", seq.goals)):
        for n in nodes:
            if not 0 <= n.edge < m:
                raise InputError(name, str(n), f"an edge index in [0, {m - 1}] and a palm")
    return seq


def sequence_from_plan(p: Plan, part: Part | None = None) -> MotionSequence:
    """The sequence of a found :class:`~quasistatic.palms.plan.Plan` (start and goal: its path)."""
    if not p.found or not p.path:
        raise InputError("plan", p.reason, "a plan that was found")
    return _check_nodes(part, MotionSequence(tuple(p.steps), p.path[0], p.path[-1]))


def sequence_from_dict(doc: Any, part: Part | None = None, source: str = "plan") -> MotionSequence:
    """Parse the JSON of a plan or homing sequence (module docstring); ``part`` checks the edges."""
    if not isinstance(doc, dict):
        raise InputError(source, type(doc).__name__, 'a JSON object with "steps"')
    if doc.get("found") is False:
        raise InputError(f"{source}.found", False,
                         f"a plan that was found (reason: {doc.get('reason')})")
    steps = doc.get("steps")
    if not isinstance(steps, list):
        raise InputError(f"{source}.steps", steps, "a list of palm motions")
    path = _states(doc, "path", source)
    starts = _states(doc, "starts", source)
    final = _states(doc, "final", source)
    if "start" in doc:
        starts = (parse_node(doc["start"], f"{source}.start"),)
    elif path:
        starts = path[:1]
    if not starts:
        raise InputError(f"{source}.start", None, 'a start state ("start", "path" or "starts")')
    if "goal" in doc:
        goals: tuple[Node, ...] = (() if doc["goal"] is None else
                                   (parse_node(doc["goal"], f"{source}.goal"),))
    else:
        goals = path[-1:] if path else final
    seq = MotionSequence(tuple(_step(s, k) for k, s in enumerate(steps)), starts[0],
                         goals[0] if goals else None, goals, starts)
    return _check_nodes(part, seq)


def _states(doc: dict[str, Any], key: str, source: str) -> tuple[Node, ...]:
    value = doc.get(key) or []
    if not isinstance(value, list):
        raise InputError(f"{source}.{key}", value, "a list of states")
    return tuple(parse_node(v, f"{source}.{key}[{k}]") for k, v in enumerate(value))


def load_sequence(path: str, part: Part | None = None) -> MotionSequence:
    """Read a plan / homing sequence JSON file (``quasistatic plan ... --json`` output)."""
    try:
        with open(path, encoding="utf-8") as fh:
            doc = json.load(fh)
    except OSError as err:
        raise InputError("--plan-json", path, f"a readable JSON file ({err.strerror})") from err
    except json.JSONDecodeError as err:
        raise InputError("--plan-json", path, f"valid JSON ({err.msg} at line {err.lineno})"
                         ) from err
    return sequence_from_dict(doc, part, "--plan-json")


def controls_of(steps: Sequence[PlanStep]) -> list[tuple[float, float]]:
    """The control polyline of ``steps`` (the first start, then every end; gaps are joined)."""
    pts: list[tuple[float, float]] = []
    for s in steps:
        if not pts or pts[-1] != s.start:
            pts.append(s.start)
        pts.append(s.end)
    return pts

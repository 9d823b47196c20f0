r"""The largest palm speed for which a tilt step still ends as the quasistatic model predicts.

The question of Fig. 6.5 of the thesis (the maximum :math:`\omega` against the restitution e),
answered with the rotating-palm model of :mod:`quasistatic.dynamics.rotating_palm` and the
escape test of :mod:`quasistatic.dynamics.impact`.

The step
--------
A pure clockwise tilt from the left palm (the worked example of Sec. 6.2.2 by default): the mass
starts at rest ``distance`` from the hinge on the horizontal left palm, the palms turn at
:math:`\omega = -\text{speed}` until the right palm is horizontal, then stay still for ``wait``
seconds. The quasistatic prediction is "the part moves to the right palm and rests there". At a
palm speed the step **holds** when, in the model:

* the mass ends at rest on the right palm or in the hinge's corner (``"not-transferred"``,
  ``"not-at-rest"`` otherwise;
  ``"off-palm"`` if it passes ``palm_length``),
* the palm never has to pull on it (``"contact-lost"``: the no-flight assumption fails), and
* at every transfer onto the right palm the kinetic energy kept by the impact,
  :math:`\tfrac12 (\sin^2\alpha + e^2\cos^2\alpha) u^2` (eq. 6.5, per unit mass, :math:`u` the
  speed reaching the hinge), stays at or below the tumbling barrier ``barrier``, per unit mass
  :math:`g(|c - p| - h)` (:func:`quasistatic.dynamics.tumble_barrier` with ``mass=1``)
  (``"tumbles"``).

The search
----------
:func:`max_palm_speed` evaluates the step on a geometric grid of speeds from ``speed_min`` to
``speed_max`` and bisects between the last speed that holds and the first that fails, to
``tol`` rad/s: the result is the largest speed below which the step holds at every grid speed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from ..errors import InputError
from ..numbers import is_integer
from ..wrench import _real
from .rotating_palm import (
    WORKED_EXAMPLE,
    RotatingPalmResult,
    _model,
    _restitution,
    rotating_palm,
)

__all__ = [
    "SPEED_TOL",
    "StepCheck",
    "SpeedLimit",
    "tilt_step_holds",
    "max_palm_speed",
    "speed_limit_table",
]

#: Default bisection tolerance on the speed (rad/s): 1e-3 is far below the spread of the
#: thesis's own speeds (0.5-2 rad/s) and costs ~10 runs.
SPEED_TOL = 1e-3


@dataclass(frozen=True)
class StepCheck:
    """One tilt step at one palm speed: whether it holds, why not, the run itself."""

    speed: float
    holds: bool
    failure: str | None
    kept_energy: float
    run: RotatingPalmResult

    def to_dict(self) -> dict[str, Any]:
        return {
            "speed": self.speed,
            "holds": self.holds,
            "failure": self.failure,
            "kept_energy": self.kept_energy,
            "final_palm": self.run.final_palm,
            "final_distance": self.run.final_distance,
        }


@dataclass(frozen=True)
class SpeedLimit:
    """:func:`max_palm_speed`'s answer.

    ``max_speed``: the largest speed (rad/s) up to which the step holds (``None`` if it fails
    already at ``speed_min``); ``bounded``: a failing speed was found below ``speed_max`` (else
    ``max_speed`` is ``speed_max`` and the limit lies beyond the search); ``failure``: the reason
    at the first failing speed.
    """

    restitution: float
    barrier: float
    transfer: str
    max_speed: float | None
    bounded: bool
    failure: str | None
    speed_min: float
    speed_max: float
    runs: int

    def to_dict(self) -> dict[str, Any]:
        return {
            "restitution": self.restitution,
            "barrier": self.barrier,
            "transfer": self.transfer,
            "max_speed": self.max_speed,
            "bounded": self.bounded,
            "failure": self.failure,
            "speed_min": self.speed_min,
            "speed_max": self.speed_max,
            "runs": self.runs,
        }


def _barrier(value: Any) -> float:
    b = _real(value, "barrier", "a tumbling barrier per unit mass >= 0 (length^2/s^2)")
    if b < 0:
        raise InputError("barrier", value, "a tumbling barrier per unit mass >= 0 (length^2/s^2)")
    return b


def _speed(value: Any, field: str) -> float:
    x = _real(value, field, "a palm speed > 0 (rad/s)")
    if x <= 0:
        raise InputError(field, value, "a palm speed > 0 (rad/s)")
    return x


def tilt_step_holds(
    speed: float,
    restitution: float,
    *,
    barrier: float,
    transfer: str = "energy",
    wait: float = 10.0,
    palm_length: float | None = None,
    **example: Any,
) -> StepCheck:
    """Run the tilt step at palm speed ``speed`` (rad/s, > 0) and judge it (module docstring).

    ``example`` overrides the worked example's ``opening``, ``distance``, ``mu``, ``gravity``.
    """
    v = _speed(speed, "speed")
    e = _restitution(restitution)
    b = _barrier(barrier)
    params = {**WORKED_EXAMPLE, **example, "restitution": e, "wait": wait}
    run = rotating_palm(
        -v,
        transfer=_model(transfer),
        palm_length=math.inf if palm_length is None else palm_length,
        **params,
    )
    kept = max((t.kept_energy for t in run.transfers if t.to_palm == "right"), default=0.0)
    failure = None
    if run.off_palm:
        failure = "off-palm"
    elif run.contact_lost:
        failure = "contact-lost"
    elif kept > b:
        failure = "tumbles"
    elif run.final_palm != "right" and not run.at_hinge:
        failure = "not-transferred"
    elif not run.at_rest:
        failure = "not-at-rest"
    return StepCheck(v, failure is None, failure, kept, run)


def max_palm_speed(
    restitution: float,
    *,
    barrier: float,
    transfer: str = "energy",
    speed_min: float = 0.1,
    speed_max: float = 20.0,
    grid: int = 24,
    tol: float = SPEED_TOL,
    **step: Any,
) -> SpeedLimit:
    r"""The largest palm speed for which the tilt step holds (module docstring), in rad/s.

    ``step`` goes to :func:`tilt_step_holds` (``wait``, ``palm_length``, ``opening``,
    ``distance``, ``mu``, ``gravity``).
    """
    e = _restitution(restitution)
    b = _barrier(barrier)
    lo = _speed(speed_min, "speed_min")
    hi = _speed(speed_max, "speed_max")
    if hi <= lo:
        raise InputError("speed_max", speed_max, f"a speed > speed_min ({lo})")
    if not is_integer(grid) or grid < 2:
        raise InputError("grid", grid, "an integer >= 2")
    grid = int(grid)
    tol_ = _speed(tol, "tol")
    runs = 0

    def check(v: float) -> StepCheck:
        nonlocal runs
        runs += 1
        return tilt_step_holds(v, e, barrier=b, transfer=transfer, **step)

    speeds = [lo * (hi / lo) ** (i / (grid - 1)) for i in range(grid)]
    good: float | None = None
    bad: StepCheck | None = None
    for v in speeds:
        c = check(v)
        if not c.holds:
            bad = c
            break
        good = v
    if bad is None:
        return SpeedLimit(e, b, transfer, hi, False, None, lo, hi, runs)
    if good is None:
        return SpeedLimit(e, b, transfer, None, True, bad.failure, lo, hi, runs)
    a, z, reason = good, bad.speed, bad.failure
    while z - a > tol_:
        mid = 0.5 * (a + z)
        c = check(mid)
        if c.holds:
            a = mid
        else:
            z, reason = mid, c.failure
    return SpeedLimit(e, b, transfer, a, True, reason, lo, hi, runs)


def speed_limit_table(
    restitutions: Any = (0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0),
    *,
    barrier: float,
    **kw: Any,
) -> tuple[SpeedLimit, ...]:
    """:func:`max_palm_speed` for each restitution (Fig. 6.5 as a table)."""
    return tuple(max_palm_speed(e, barrier=barrier, **kw) for e in restitutions)

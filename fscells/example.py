r"""The jamming example of the FS-cell paper (Fig. 4, eq. (41)-(44)), built from the model.

A block of width :math:`\beta` and height :math:`\alpha` rests on a fixed palm (the line
:math:`y = 0`); a stick finger with its revolute joint at the origin (at the palm's height) touches
the block's upper-left corner :math:`(x, \alpha)` with its side and turns clockwise under position
control, pushing the block to the right::

        y
        ^     finger (angle theta = atan2(alpha, x), turning clockwise)
        |    /
        |   /  gamma = sqrt(x^2 + alpha^2)
        |  *-----------+    <- contact 3 ("finger"): the corner (x, alpha) on the finger's side
        | /|           |
        |/ |   block   |  alpha
   -----o--*-----------*--------> x     palm: y = 0 (fixed)
        0  x         x + beta
           ^ contact 1 ("palm-left")  ^ contact 2 ("palm-right")

All three contacts slide with the same :math:`\mu`; gravity :math:`mg` acts along -y at the
block's centre :math:`(x + \beta/2, \alpha/2)`; :math:`g_{man} = 0`. The finger's planned
velocity is :math:`\dot\theta = -1` (clockwise), and the sliding directions are computed from it
through eq. (4) (:func:`fscells.kinematics.sliding_directions`), not typed in. The finger length
(:math:`\gamma + \beta`) does not enter the mechanics.

>>> s = block_finger_system()
>>> s.contact_names
('palm-left', 'palm-right', 'finger')
>>> s.W_n[:, 2].round(6).tolist()        # (sin th, -cos th, -gamma) at x = 0.5
[0.894427, -0.447214, -1.118034]
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Any

from quasistatic.errors import InputError
from quasistatic.numbers import real_number
from quasistatic.part import Part

from .analysis import FSCellReport, analyze
from .planar import LinkEdgeContact, RevoluteChain, SurfaceContact, planar_system
from .system import MAGNITUDE_LIMIT, ContactSystem, Joint

__all__ = [
    "block_finger_system",
    "BLOCK_FINGER_DEFAULTS",
    "FINGER_SPEED",
    "SWEEP_MAX_POINTS",
    "ExampleResult",
    "SweepResult",
    "block_finger_report",
    "parse_sweep",
    "block_finger_sweep",
]

#: The example's parameters and their defaults (the paper's values, mg = 1).
BLOCK_FINGER_DEFAULTS = {"x": 0.5, "mu": 0.5, "alpha": 1.0, "beta": 2.0, "mg": 1.0}

#: Planned finger velocity (rad per unit time; negative = clockwise). Only its sign matters.
FINGER_SPEED = -1.0


def _finite(name: str, value: float) -> float:
    if isinstance(value, str):  # a number typed as text (the CLI's values are floats already)
        try:
            value = float(value)
        except ValueError:
            raise InputError(name, value, "a finite number") from None
    return real_number(value, name, "a finite number", MAGNITUDE_LIMIT)


def _number(name: str, value: float, positive: bool = True) -> float:
    """A finite number, > 0 (``positive``) or >= 0."""
    v = _finite(name, value)
    if v <= 0 if positive else v < 0:
        raise InputError(name, value, "a finite number > 0" if positive else "a number >= 0")
    return v


def block_finger_system(
    x: float = 0.5,
    mu: float = 0.5,
    alpha: float = 1.0,
    beta: float = 2.0,
    mg: float = 1.0,
) -> ContactSystem:
    r"""The block-finger system of Fig. 4 at the block position ``x`` (its left edge).

    Arguments: ``x`` the block's left edge (finite), ``mu >= 0`` at all three contacts, block
    height ``alpha > 0`` (the finger touches the corner at that height), width ``beta > 0``,
    weight ``mg > 0``. For :math:`x \le 0` the system is still built, but the configuration is
    outside the contact-formation cell (at :math:`x = 0` the finger lies along the block's left
    edge, for :math:`x < 0` it passes through the block): ``geometry_violations`` says so and
    :func:`fscells.analysis.analyze` reports it as not first-order stable.
    Contacts in order: palm under the left corner, palm under the right corner, finger.
    """
    x = _finite("x", x)
    mu = _number("mu", mu, positive=False)
    alpha = _number("alpha", alpha)
    beta = _number("beta", beta)
    mg = _number("mg", mg)
    try:
        block = Part.create(
            [(x, 0.0), (x + beta, 0.0), (x + beta, alpha), (x, alpha)],
            cg=(x + beta / 2.0, alpha / 2.0),
            name="block",
        )
    except InputError as err:  # e.g. x = 1e20: x + beta rounds to x, the block degenerates
        raise InputError("x, alpha, beta", f"{x:g}, {alpha:g}, {beta:g}",
                         f"a block the part model can represent ({err})") from None
    gamma = math.hypot(x, alpha)
    finger = RevoluteChain(("finger",), (0.0, 0.0), (math.atan2(alpha, x),), (gamma + beta,))
    palm = ((0.0, 0.0), (0.0, 1.0))
    contacts: list[SurfaceContact | LinkEdgeContact] = [
        SurfaceContact("palm-left", 0, palm[0], palm[1], mu),
        SurfaceContact("palm-right", 1, palm[0], palm[1], mu),
        LinkEdgeContact("finger", 0, 0, 3, mu),
    ]
    joints = [Joint("finger", "position", velocity=FINGER_SPEED)]
    system = planar_system(block, mg, [finger], contacts, joints)
    if x <= 0.0:
        why = ("x = 0: the finger lies along the block's left edge (an edge-edge contact, not "
               "this point-contact formation)" if x == 0.0 else
               f"x = {x:g} < 0: the finger passes through the block (h_geo < 0)")
        system = system._replace(geometry_violations=(why,))
    return system


#: Largest number of points of one sweep (a guard against a typo such as STEP = 1e-9): each
#: point is one full analysis (~10-70 ms), so 10,000 points take minutes, not hours.
SWEEP_MAX_POINTS = 10_000

#: Relative slack when counting sweep points, so that STOP is included despite round-off in
#: (STOP - START) / STEP (e.g. 0.3 / 0.1 = 2.9999999999999996).
SWEEP_COUNT_TOL = 1e-9


@dataclass(frozen=True)
class ExampleResult:
    """The block-finger report at one parameter set (``to_dict``: the report + ``parameters``)."""

    parameters: dict[str, float]
    report: FSCellReport
    system: ContactSystem

    def to_dict(self) -> dict[str, Any]:
        doc = self.report.to_dict()
        doc["parameters"] = dict(self.parameters)
        return doc


@dataclass(frozen=True)
class SweepResult:
    """A sweep over one parameter; ``to_dict`` is the JSON *list* of the reports."""

    parameter: str
    values: tuple[float, ...]
    results: tuple[ExampleResult, ...]

    def to_dict(self) -> list[dict[str, Any]]:  # type: ignore[override]
        return [r.to_dict() for r in self.results]


def block_finger_report(**params: float) -> ExampleResult:
    """:func:`block_finger_system` with ``params`` (defaults :data:`BLOCK_FINGER_DEFAULTS`)
    analysed by :func:`fscells.analysis.analyze`."""
    unknown = sorted(set(params) - set(BLOCK_FINGER_DEFAULTS))
    if unknown:
        raise InputError("parameter", unknown[0], f"one of {sorted(BLOCK_FINGER_DEFAULTS)}")
    full = {**BLOCK_FINGER_DEFAULTS, **{k: v for k, v in params.items() if v is not None}}
    system = block_finger_system(**full)
    return ExampleResult({k: float(v) for k, v in full.items()}, analyze(system), system)


_SWEEP_RE = re.compile(r"^\s*([A-Za-z_]+)\s*=\s*([^:]+):([^:]+):([^:]+)\s*$")


def parse_sweep(spec: str) -> tuple[str, tuple[float, ...]]:
    """Parse ``PARAM=START:STOP:STEP`` (STOP included) into ``(PARAM, values)``.

    >>> parse_sweep("x=0.25:1:0.25")
    ('x', (0.25, 0.5, 0.75, 1.0))
    """
    want = (f"PARAM=START:STOP:STEP with PARAM one of {', '.join(BLOCK_FINGER_DEFAULTS)}, "
            "numbers START <= STOP and STEP > 0")
    m = _SWEEP_RE.match(spec) if isinstance(spec, str) else None
    if m is None:
        raise InputError("--sweep", spec, want)
    name = m.group(1)
    if name not in BLOCK_FINGER_DEFAULTS:
        raise InputError("--sweep", spec, want)
    try:
        start, stop, step = (float(m.group(k)) for k in (2, 3, 4))
    except ValueError:
        raise InputError("--sweep", spec, want) from None
    if not all(math.isfinite(v) for v in (start, stop, step)) or step <= 0 or stop < start:
        raise InputError("--sweep", spec, want)
    span = (stop - start) / step  # inf when STOP - START overflows (-1e308:1e308)
    if not span < SWEEP_MAX_POINTS:
        raise InputError("--sweep", spec, f"at most {SWEEP_MAX_POINTS} points (SWEEP_MAX_POINTS)")
    count = int(math.floor(span * (1 + SWEEP_COUNT_TOL) + SWEEP_COUNT_TOL)) + 1
    if count > SWEEP_MAX_POINTS:
        raise InputError("--sweep", spec, f"at most {SWEEP_MAX_POINTS} points (SWEEP_MAX_POINTS)")
    values = tuple(round(start + k * step, 12) for k in range(count))
    return name, values


def block_finger_sweep(parameter: str, values: Any, **fixed: float) -> SweepResult:
    """Reports of the block-finger example at each value of ``parameter`` (others ``fixed``)."""
    if parameter not in BLOCK_FINGER_DEFAULTS:
        raise InputError("parameter", parameter, f"one of {sorted(BLOCK_FINGER_DEFAULTS)}")
    if isinstance(values, (str, bytes)) or not hasattr(values, "__iter__"):
        raise InputError("values", values, "a sequence of numbers")
    from quasistatic.progress import progress

    vals = tuple(real_number(v, f"values ({parameter})", "a finite number") for v in values)
    results = tuple(block_finger_report(**{**fixed, parameter: v})
                    for v in progress(vals, desc=f"block-finger sweep over {parameter}",
                                      unit="value"))
    return SweepResult(parameter, vals, results)

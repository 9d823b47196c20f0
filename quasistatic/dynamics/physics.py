r"""Plans and homing sequences executed in the MuJoCo physics engine (the ``[sim]`` extra).

The library's own executor (:func:`quasistatic.palms.simulate.execute`) is frictionless,
quasistatic and inertia-free. This module runs the same palm motions in a rigid-body simulation
with inertia, Coulomb friction :math:`\mu`, restitution :math:`e` and a finite palm speed
:math:`\omega`, and reports after every palm motion where the part is and whether that agrees
with the quasistatic prediction.

World built in code (MJCF)
--------------------------
The plane of the library (x right, y up, gravity :math:`-y`) is MuJoCo's x-z plane (gravity
:math:`-z`); the part is the prism of its convex hull, extruded along MuJoCo's y by
``DEPTH * size``, on three planar joints (slide x, slide z, hinge about :math:`-y`, so the
hinge angle is the library's orientation :math:`\theta`, counterclockwise positive). Its mass
sits at the part's CG with the polar moment :math:`m\rho^2` (the part's radius of gyration).
Lengths are scaled so that ``part.size`` is ``PART_SIZE_M`` metres under :math:`g = 9.81\,
m/s^2`. Each palm is a thin box of length ``PALM_LENGTH * size`` on a hinge at the origin whose
contact face is the palm's ray (world angle :math:`\psi_L = (\pi + \phi)/2 + \beta`,
:math:`\psi_R = (\pi - \phi)/2 + \beta`, :mod:`quasistatic.palms.manipulator`); the palm joints
have an armature ``PALM_ARMATURE`` (kg m^2) so large that the part cannot move them: they are
position-controlled, driven along each motion at constant palm angular speed (the faster palm
turns at :math:`\omega`) and held at their targets exactly. The two palm boxes meet at the
hinge with no gap, so a part can slide across the hinge (a device with sliding transfers).

Contacts: frictionless (``condim=1``) at :math:`\mu = 0`, else elliptic Coulomb cones with
:math:`\mu`; the restitution :math:`e` of a normal impact sets the contact's damping ratio
:math:`\zeta` through the damped-oscillator relation :math:`e = \exp(-\pi\zeta/\sqrt{1-\zeta^2})`
(``e = 0``: critically damped, :math:`\zeta = 1`).

Outcome of a motion
-------------------
After each motion the palms stop and the part is left to settle (at most ``SETTLE_TIME``
seconds, until it is at rest). It is then classified like the quasistatic model's
:func:`~quasistatic.palms.energy.resting_node`: an edge lying flat on a palm (orientation within
``FLAT_ANGLE_TOL`` of that edge's breakpoint, both its vertices on the palm) is that node (two
flat edges: the palm nearer the horizontal); a part in the cone on vertices only is
``"balanced"``; a part outside the cone, off the palms or beyond their ends is ``"lost"``.
The prediction of a motion is the library's executor run on that motion alone, from the state
the simulation was in when the motion began (so a step that diverged does not make later steps
mismatch).

>>> from quasistatic.part import builtin_part
>>> from quasistatic.palms.plan import plan
>>> from quasistatic.dynamics.sequence import sequence_from_plan
>>> square = builtin_part("square")
>>> r = simulate_sequence(square, sequence_from_plan(plan(square, "0:left", "1:any")))
>>> [str(s.simulated) for s in r.steps], [str(s.predicted) for s in r.steps], r.success
(['1:right'], ['1:right'], True)
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import InputError
from ..extras import require
from ..numbers import is_real
from ..palms.graph import Node, check_mu
from ..palms.manipulator import (
    check_cone,
    contact_pose,
    palm_angles,
    resting_orientation,
    wrap_angle,
)
from ..palms.plan import PlanStep
from ..palms.simulate import execute
from ..part import Part, require_part
from .sequence import MotionSequence

__all__ = [
    "DEFAULT_SPEED",
    "PART_SIZE_M",
    "GRAVITY",
    "TIMESTEP",
    "SETTLE_TIME",
    "FLAT_ANGLE_TOL",
    "CONTACT_DIST_TOL",
    "PALM_LENGTH",
    "PhysicsStep",
    "PhysicsResult",
    "build_mjcf",
    "damping_ratio",
    "simulate_sequence",
    "classify_pose",
]

#: Default palm speed (rad/s): an order of magnitude below the part's natural rate
#: sqrt(g / size) ~ 14 rad/s at ``PART_SIZE_M``, so inertia is small (quasistatic regime).
DEFAULT_SPEED = 1.0

#: The part's size (``part.size``) in metres in the simulated world (a part of a few cm, like the
#: thesis's plastic parts).
PART_SIZE_M = 0.05

#: Gravity (m/s^2) along the library's -y.
GRAVITY = 9.81

#: MuJoCo time step (s). The contact time constant is ``CONTACT_TIMECONST`` = 4 steps (MuJoCo
#: needs >= 2 for stability); the part falls ~g dt^2 / 2 ~ 1e-6 m per step.
TIMESTEP = 0.001
CONTACT_TIMECONST = 0.004

#: Longest settling (s) after each motion: a part sliding down a palm into the hinge from one
#: palm length away takes ~0.5 s; beyond this the part is classified as it lies.
SETTLE_TIME = 2.0

#: The part is at rest when its CG moves slower than this (m/s) and turns slower than
#: ``REST_OMEGA`` (rad/s) for ``REST_HOLD`` seconds.
REST_SPEED = 1e-3
REST_OMEGA = 1e-2
REST_HOLD = 0.05

#: ... or when, over ``REST_WINDOW`` seconds, its orientation stays within ``REST_DRIFT_ANGLE``
#: (rad) and its CG within ``REST_DRIFT`` (part sizes) of where they were at the window's start.
#: The soft contacts of a part resting on two palms can chatter: its speeds flicker around the
#: thresholds above (0.1 rad/s seen) while its pose moves by ~1e-4 rad and ~1e-4 sizes, with
#: no net motion. A part still creeping at REST_SPEED or turning at REST_OMEGA leaves these
#: bounds within the window (it moves 4e-3 sizes or 2e-3 rad), so it is not taken for resting.
REST_WINDOW = 0.2
REST_DRIFT_ANGLE = 1e-3
REST_DRIFT = 1e-3

#: An edge is flat on a palm when the part's orientation is within this (rad) of the edge's
#: breakpoint on that palm. Soft contacts penetrate ~1e-5 m (2e-4 of the part's size), which
#: tilts a resting edge by < 1e-3 rad; a part balanced on a vertex is never this close to flat.
FLAT_ANGLE_TOL = 0.01

#: ... and both its vertices lie within this fraction of the part's size of the palm's line.
CONTACT_DIST_TOL = 0.01

#: Palm length and prism depth in units of the part's size. Palms 20 sizes long are "infinite"
#: for every motion of the library's model (the part stays within a few sizes of the hinge).
PALM_LENGTH = 20.0
DEPTH = 0.2
PALM_THICKNESS = 0.2

#: Armature (kg m^2) of each palm joint: contact torques (~m g size ~ 0.05 N m on the 0.1 kg
#: part) turn it by < 1e-9 rad per motion, i.e. the palm is position-controlled.
PALM_ARMATURE = 1e6
PART_MASS = 0.1

#: Each palm box reaches this far (part sizes) behind the hinge, under the other palm: the hinge
#: is then an inner corner of the two boxes, and a vertex at the hinge touches their faces (a
#: box starting at the hinge offers its end face, whose normal points along the palm).
HINGE_OVERLAP = 0.4

#: Default damping rate (1/s) of the part's velocity: the dissipation the quasistatic model
#: takes for granted (friction, air, inelastic impacts). A part that slides off a steep palm at
#: ~0.4 m/s coasts ~v/rate = 4 cm (about one part size) on a frictionless horizontal palm;
#: without it, it would coast for ever. A part carried at palm speed omega feels a drag of
#: ~rate * omega * size / g = 5 % of its weight at the default speed (1 % at 0.2 rad/s).
DEFAULT_DAMPING = 10.0

#: Palm targets are re-imposed every this many time steps (the armature keeps the palm speed
#: between): 10 ms at 1 ms steps.
_HOLD_EVERY = 10

#: Smallest simulated opening (rad): the palm boxes must not overlap inside the cone.
_MIN_OPENING = 1e-3


def damping_ratio(restitution: float) -> float:
    r"""Contact damping ratio :math:`\zeta` for the restitution coefficient :math:`e \in [0, 1)`.

    .. math:: e = \exp\!\left(-\frac{\pi\zeta}{\sqrt{1-\zeta^2}}\right) \iff
              \zeta = \frac{-\ln e}{\sqrt{\pi^2 + \ln^2 e}}

    >>> damping_ratio(0.0), round(damping_ratio(math.exp(-math.pi)), 6)
    (1.0, 0.707107)
    """
    e = float(restitution)
    if e <= 0.0:
        return 1.0
    le = math.log(e)
    return -le / math.sqrt(math.pi ** 2 + le * le)


def _check_speed(speed: Any) -> float:
    if not is_real(speed):
        raise InputError("speed", speed, "a palm speed > 0 (rad/s)")
    w = float(speed)
    if not math.isfinite(w) or w <= 0.0 or w > 100.0:
        raise InputError("speed", speed, "a palm speed in (0, 100] rad/s")
    return w


def _check_restitution(e: Any) -> float:
    if not is_real(e):
        raise InputError("restitution", e, "a restitution coefficient in [0, 1)")
    x = float(e)
    if not math.isfinite(x) or not 0.0 <= x < 1.0:
        raise InputError("restitution", e, "a restitution coefficient in [0, 1)")
    return x


def _check_damping(rate: Any) -> float:
    if not is_real(rate):
        raise InputError("damping", rate, "a damping rate >= 0 (1/s)")
    x = float(rate)
    if not math.isfinite(x) or not 0.0 <= x <= 1e3:
        raise InputError("damping", rate, "a damping rate in [0, 1000] (1/s)")
    return x


def _scale(part: Part) -> float:
    return PART_SIZE_M / part.size


def build_mjcf(part: Part, *, mu: float = 0.0, restitution: float = 0.0,
               damping: float = DEFAULT_DAMPING) -> str:
    """The MJCF document of ``part`` between the two palms (module docstring)."""
    s = _scale(part)
    r = (part.hull_vertices - part.cg) * s
    depth = DEPTH * PART_SIZE_M
    verts = " ".join(f"{x:.12g} {y:.12g} {z:.12g}" for x, z in r for y in (-depth / 2, depth / 2))
    rho2 = (part.radius_of_gyration * s) ** 2
    inertia = PART_MASS * rho2
    length = PALM_LENGTH * PART_SIZE_M
    thick = PALM_THICKNESS * PART_SIZE_M
    ext = HINGE_OVERLAP * PART_SIZE_M
    zeta = damping_ratio(restitution)
    if mu > 0.0:
        contact = f'condim="3" friction="{mu:.12g} 0 0"'
    else:
        contact = 'condim="1" friction="0 0 0"'
    solref = f'solref="{CONTACT_TIMECONST:g} {zeta:.12g}"'

    def palm(name: str, side: float) -> str:
        # palm frame: x along the ray, z = x turned by +90 deg; the cone lies on -z (left palm)
        # or +z (right palm); the box sits on the other side with its face on the ray
        return (f'  <body name="{name}">\n'
                f'   <joint name="{name}" type="hinge" axis="0 -1 0" armature="{PALM_ARMATURE:g}"'
                f' damping="0"/>\n'
                f'   <inertial pos="0 0 0" mass="1e-3" diaginertia="1e-6 1e-6 1e-6"/>\n'
                f'   <geom name="{name}" type="box" size="{(length + ext) / 2:.12g} {depth:.12g} '
                f'{thick / 2:.12g}" pos="{(length - ext) / 2:.12g} 0 {side * thick / 2:.12g}" '
                f'contype="1" conaffinity="2" {contact} {solref}/>\n'
                f'  </body>\n')

    return (
        '<mujoco model="two-palm device">\n'
        f' <option timestep="{TIMESTEP:g}" gravity="0 0 {-GRAVITY:g}" cone="elliptic">\n'
        '  <flag multiccd="enable"/>\n'
        ' </option>\n'
        f' <asset><mesh name="part" vertex="{verts}"/></asset>\n'
        ' <worldbody>\n'
        + palm("left", +1.0) + palm("right", -1.0) +
        '  <body name="part">\n'
        f'   <joint name="x" type="slide" axis="1 0 0" damping="{PART_MASS * damping:.12g}"/>\n'
        f'   <joint name="z" type="slide" axis="0 0 1" damping="{PART_MASS * damping:.12g}"/>\n'
        f'   <joint name="theta" type="hinge" axis="0 -1 0" '
        f'damping="{inertia * damping:.12g}"/>\n'
        f'   <inertial pos="0 0 0" mass="{PART_MASS:g}" '
        f'diaginertia="{inertia:.12g} {inertia:.12g} {inertia:.12g}"/>\n'
        f'   <geom name="part" type="mesh" mesh="part" contype="2" conaffinity="1" {contact} '
        f'{solref}/>\n'
        '  </body>\n'
        ' </worldbody>\n'
        '</mujoco>\n'
    )


@dataclass(frozen=True)
class PhysicsStep:
    """One palm motion: the simulated state after it and the quasistatic prediction.

    ``predicted`` is the library executor's node for this motion from the simulated start state;
    ``simulated`` a node, ``"balanced"`` or ``"lost"``; ``theta`` (rad) and ``cg`` (the part's
    length unit, hinge at the origin) its pose after settling; ``settled`` whether it came to
    rest within ``SETTLE_TIME``.
    """

    motion: str
    start: tuple[float, float]
    end: tuple[float, float]
    predicted: Node | None
    simulated: Node | str
    theta: float
    cg: tuple[float, float]
    settled: bool

    @property
    def ok(self) -> bool:
        return isinstance(self.simulated, Node) and self.simulated == self.predicted

    def to_dict(self) -> dict[str, Any]:
        return {
            "motion": self.motion,
            "start": {"opening": self.start[0], "tilt": self.start[1]},
            "end": {"opening": self.end[0], "tilt": self.end[1]},
            "predicted": _node_json(self.predicted),
            "simulated": _node_json(self.simulated),
            "ok": self.ok,
        }


def _node_json(n: Node | str | None) -> Any:
    return n.to_dict() if isinstance(n, Node) else n


@dataclass(frozen=True)
class PhysicsResult:
    """A sequence executed in MuJoCo: every motion's outcome, the final state, success."""

    engine: str
    speed: float
    mu: float
    restitution: float
    start: Node
    goal: Node | None
    steps: tuple[PhysicsStep, ...]
    final: Node | str
    sim_time: float = field(default=0.0, compare=False)
    goals: tuple[Node, ...] = ()

    @property
    def success(self) -> bool:
        """Whether the part ended in the goal state (any state of a homing goal orbit)."""
        return isinstance(self.final, Node) and self.final in (self.goals or (self.goal,))

    def to_dict(self) -> dict[str, Any]:
        return {
            "engine": self.engine,
            "speed": self.speed,
            "mu": self.mu,
            "steps": [s.to_dict() for s in self.steps],
            "final": _node_json(self.final),
            "success": self.success,
        }


def classify_pose(part: Part, theta: float, cg: Sequence[float], phi: float, beta: float,
                  prefer: str | None = None) -> Node | str:
    """The state of ``part`` at orientation ``theta`` with its CG at ``cg`` in the cone.

    A node when an edge lies flat on a palm (module docstring), ``"lost"`` when the CG is not
    inside the cone or farther than the palms reach, else ``"balanced"``.
    """
    psi = dict(zip(("left", "right"), palm_angles(phi, beta), strict=True))
    c = np.asarray(cg, dtype=float)
    normal = {"left": np.array([math.sin(psi["left"]), -math.cos(psi["left"])]),
              "right": np.array([-math.sin(psi["right"]), math.cos(psi["right"])])}
    if any(float(normal[p] @ c) <= 0.0 for p in normal) or float(np.hypot(*c)) > \
            PALM_LENGTH * part.size:
        return "lost"
    rot = np.array([[math.cos(theta), -math.sin(theta)], [math.sin(theta), math.cos(theta)]])
    world = c + (part.hull_vertices - part.cg) @ rot.T
    tol = CONTACT_DIST_TOL * part.size
    flats: list[Node] = []
    m = len(part.edges)
    for p in ("left", "right"):
        dist = world @ normal[p]
        if float(dist.min()) > tol:
            continue
        for i in range(m):
            ti = resting_orientation(part, i, p, phi, beta)
            if abs(wrap_angle(theta - ti)) <= FLAT_ANGLE_TOL and \
                    abs(dist[i]) <= tol and abs(dist[(i + 1) % m]) <= tol:
                flats.append(Node(i, p))
    if not flats:
        touching = [p for p in normal if float((world @ normal[p]).min()) <= tol]
        return "balanced" if touching else "lost"
    if len(flats) == 1:
        return flats[0]
    slope = {"left": abs(math.pi - psi["left"]), "right": abs(psi["right"])}
    palms = {n.palm for n in flats}
    if len(palms) == 2:
        if abs(slope["left"] - slope["right"]) <= 1e-9:
            best = prefer if prefer in palms else "left"
        else:
            best = min(palms, key=lambda q: slope[q])
        return next(n for n in flats if n.palm == best)
    return flats[0]


class _World:
    """A compiled model and its data, with the part placed and the palms driven."""

    def __init__(self, part: Part, mu: float, restitution: float, damping: float) -> None:
        mujoco = require("mujoco", "sim", "the MuJoCo engine")
        self.mj = mujoco
        self.part = part
        self.s = _scale(part)
        self.model = mujoco.MjModel.from_xml_string(build_mjcf(
            part, mu=mu, restitution=restitution, damping=damping))
        self.data = mujoco.MjData(self.model)
        jid = {n: self.model.joint(n).id for n in ("left", "right", "x", "z", "theta")}
        self.qadr = {n: int(self.model.jnt_qposadr[j]) for n, j in jid.items()}
        self.vadr = {n: int(self.model.jnt_dofadr[j]) for n, j in jid.items()}
        self.time = 0.0

    def set_palms(self, psi_l: float, psi_r: float, w_l: float = 0.0, w_r: float = 0.0) -> None:
        q, v = self.data.qpos, self.data.qvel
        q[self.qadr["left"]], q[self.qadr["right"]] = psi_l, psi_r
        v[self.vadr["left"]], v[self.vadr["right"]] = w_l, w_r

    def place(self, theta: float, cg: Sequence[float]) -> None:
        q = self.data.qpos
        q[self.qadr["x"]], q[self.qadr["z"]] = cg[0] * self.s, cg[1] * self.s
        q[self.qadr["theta"]] = theta
        for n in ("x", "z", "theta"):
            self.data.qvel[self.vadr[n]] = 0.0
        self.mj.mj_forward(self.model, self.data)

    def step(self, n: int) -> None:
        self.mj.mj_step(self.model, self.data, nstep=n)
        self.time += n * TIMESTEP

    def pose(self) -> tuple[float, tuple[float, float]]:
        q = self.data.qpos
        return (float(q[self.qadr["theta"]]),
                (float(q[self.qadr["x"]]) / self.s, float(q[self.qadr["z"]]) / self.s))

    def speeds(self) -> tuple[float, float]:
        v = self.data.qvel
        return math.hypot(v[self.vadr["x"]], v[self.vadr["z"]]), abs(v[self.vadr["theta"]])

    def far(self) -> bool:
        _, c = self.pose()
        return math.hypot(*c) > PALM_LENGTH * self.part.size or c[1] < -self.part.size


def _actual(cone: tuple[float, float]) -> tuple[float, float]:
    return palm_angles(*cone)


def _drive(w: _World, a: tuple[float, float], b: tuple[float, float], speed: float) -> bool:
    """Turn the palms from cone ``a`` to cone ``b`` at ``speed``; False if the part got lost."""
    la, ra = _actual(a)
    lb, rb = _actual(b)
    span = max(abs(lb - la), abs(rb - ra))
    duration = span / speed
    n = max(1, math.ceil(duration / TIMESTEP))
    wl, wr = (lb - la) / (n * TIMESTEP), (rb - ra) / (n * TIMESTEP)
    k = 0
    while k < n:
        f = k / n
        w.set_palms(la + f * (lb - la), ra + f * (rb - ra), wl, wr)
        chunk = min(_HOLD_EVERY, n - k)
        w.step(chunk)
        k += chunk
        if w.far():
            w.set_palms(lb, rb)
            return False
    w.set_palms(lb, rb)
    return True


def _settle(w: _World, cone: tuple[float, float]) -> bool:
    """Hold the palms at ``cone`` until the part rests (True) or ``SETTLE_TIME`` passes: its
    speeds below REST_SPEED and REST_OMEGA for REST_HOLD, or its pose within REST_DRIFT_ANGLE
    and REST_DRIFT of the same place for REST_WINDOW."""
    psi_l, psi_r = _actual(cone)
    hold = max(1, round(REST_HOLD / TIMESTEP))
    window = max(1, round(REST_WINDOW / TIMESTEP))
    drift = REST_DRIFT * w.part.size
    still = 0
    t = 0.0
    anchor, since = w.pose(), 0
    while t < SETTLE_TIME:
        w.set_palms(psi_l, psi_r)
        w.step(_HOLD_EVERY)
        t += _HOLD_EVERY * TIMESTEP
        v, om = w.speeds()
        if v < REST_SPEED and om < REST_OMEGA:
            still += _HOLD_EVERY
            if still >= hold:
                return True
        else:
            still = 0
        th, cg = w.pose()
        if (abs(th - anchor[0]) <= REST_DRIFT_ANGLE
                and math.hypot(cg[0] - anchor[1][0], cg[1] - anchor[1][1]) <= drift):
            since += _HOLD_EVERY
            if since >= window:
                return True
        else:
            anchor, since = (th, cg), 0
        if w.far():
            return False
    return False


def _predict(part: Part, node: Node, step: PlanStep) -> Node | None:
    res = execute(part, node.edge, node.palm, [step.start, step.end])
    return None if res.final is None else Node(*res.final)


def _clamp(cone: tuple[float, float]) -> tuple[float, float]:
    phi, beta = cone
    return check_cone(max(phi, _MIN_OPENING), beta)


def simulate_sequence(part: Part, sequence: MotionSequence, *, speed: float = DEFAULT_SPEED,
                      mu: float = 0.0, restitution: float = 0.0,
                      damping: float = DEFAULT_DAMPING,
                      actual: Sequence[tuple[tuple[float, float], tuple[float, float]]] | None
                      = None) -> PhysicsResult:
    r"""Execute ``sequence`` in MuJoCo from ``sequence.start`` (module docstring).

    Parameters
    ----------
    part:
        The part.
    sequence:
        Palm motions, start and goal (:mod:`quasistatic.dynamics.sequence`); the part starts
        with its start edge flat on its start palm at the first motion's start cone.
    speed:
        :math:`\omega`, angular speed (rad/s) of the faster palm along each motion.
    mu, restitution:
        Coulomb friction :math:`\mu \ge 0` and restitution :math:`e \in [0, 1)` of every contact.
    damping:
        Rate (1/s) at which the part's velocity decays (viscous, relative to the world;
        ``DEFAULT_DAMPING``); 0 for a rigid-body run without dissipation besides contacts.
    actual:
        Optional ``(start, end)`` cones the device actually reaches for each motion (e.g. under
        calibration errors, :mod:`quasistatic.dynamics.robustness`); by default the commanded
        ones. Outcomes are classified in the actual cones and predicted from the commanded ones.

    Returns a :class:`PhysicsResult`; raises :class:`~quasistatic.errors.InputError` on bad
    input and a one-line error naming the ``[sim]`` extra when mujoco is missing.
    """
    require_part(part)
    w_speed = _check_speed(speed)
    mu_v = check_mu(mu)
    mu_f = 0.0 if mu_v is None else float(mu_v)
    e = _check_restitution(restitution)
    rate = _check_damping(damping)
    start = sequence.start
    if not 0 <= start.edge < len(part.edges):
        raise InputError("start", str(start), f"an edge index in [0, {len(part.edges) - 1}]")
    steps = sequence.steps
    cones = list(actual) if actual is not None else [(s.start, s.end) for s in steps]
    if len(cones) != len(steps):
        raise InputError("actual", len(cones), f"{len(steps)} (start, end) cones")
    cones = [(_clamp(a), _clamp(b)) for a, b in cones]
    world = _World(part, mu_f, e, rate)
    first = cones[0][0] if cones else (math.pi / 2, 0.0)
    theta0 = resting_orientation(part, start.edge, start.palm, *first)
    pose = contact_pose(part, theta0, *first)
    world.set_palms(*_actual(first))
    world.place(theta0, pose.cg)
    state: Node | str = start
    model_state: Node | None = start
    here = first
    out: list[PhysicsStep] = []
    for s, (a, b) in zip(steps, cones, strict=True):
        src = state if isinstance(state, Node) else model_state
        predicted = None if src is None else _predict(part, src, s)
        model_state = predicted
        if state == "lost":
            th, cg = world.pose()
            out.append(PhysicsStep(s.motion, s.start, s.end, predicted, "lost", th, cg, False))
            continue
        ok = True
        if a != here:
            ok = _drive(world, here, a, w_speed)
        ok = ok and _drive(world, a, b, w_speed)
        settled = ok and _settle(world, b)
        here = b
        th, cg = world.pose()
        prefer = state.palm if isinstance(state, Node) else None
        state = classify_pose(part, th, cg, *b, prefer=prefer) if ok else "lost"
        out.append(PhysicsStep(s.motion, s.start, s.end, predicted, state, wrap_angle(th), cg,
                               settled))
    return PhysicsResult("mujoco", w_speed, mu_f, e, start, sequence.goal, tuple(out), state,
                         world.time, sequence.goals)

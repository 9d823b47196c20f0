r"""A point mass on the two palms of a rotating cone, with Coulomb friction (Sec. 6.2).

The device
----------
Two palms hinged at the origin, opening :math:`\phi \in (0, \pi]`, turn together at a constant
rate :math:`\omega` (rad/s, counterclockwise positive) through the angle ``tilt``, stop, and stay
still for ``wait`` seconds. Gravity is :math:`-g\,\hat y`. A point mass slides on the palms and
never leaves them (the thesis's assumption: no flight phase, neither after the transfer impact nor
when the palms stop abruptly; :attr:`RotatingPalmResult.contact_lost` says when that assumption
fails).

Palm coordinates
----------------
On each palm the mass is at distance :math:`s \ge 0` from the hinge along the palm's outward unit
vector :math:`u = (\cos\psi, \sin\psi)`; :math:`\psi_L = \pi + \theta_0 + \Omega(t)` for the left
palm (:math:`\theta_0 = 0`: left palm horizontal), :math:`\psi_R = \psi_L - \phi` for the right
one, :math:`\Omega(t) = \omega \min(t, T)`, :math:`T = \text{tilt}/|\omega|`. The palm's normal
into the cone is :math:`\nu = \sigma (-\sin\psi, \cos\psi)`, :math:`\sigma_R = +1`,
:math:`\sigma_L = -1`.

Equations of motion (eq. 6.21-6.23 of the thesis)
-------------------------------------------------
In the palm's rotating frame, per unit mass, with :math:`q_y = \dot q_y = 0`:

.. math::

    \ddot s = s\,\omega^2 - g \sin\psi - \mu\,\lambda\,\operatorname{sgn}\dot s, \qquad
    \lambda = \sigma\,(2\,\omega\,\dot s + g\cos\psi),

:math:`\lambda` the palm's normal force (centrifugal :math:`s\omega^2`, Coriolis
:math:`2\omega\dot s`). This is eq. 6.21-6.23 with :math:`q_x = -s` on the left palm (the thesis's
frame: x axis along the palm towards the hinge when :math:`\theta_0 = 0`). The mass **sticks**
(:math:`\dot s = 0` stays) while :math:`|s\omega^2 - g\sin\psi| \le \mu\lambda`, and otherwise
**slips** in the direction of :math:`s\omega^2 - g\sin\psi`. A negative :math:`\lambda` means the
palm would have to pull: the contact is lost in reality; the model keeps the mass on the palm
with no friction (:math:`\lambda` clamped at 0) and records the event.

The transfer at the hinge (our reconstruction; ``notes/dynamics.md``)
---------------------------------------------------------------------
In the palms' frame both palms are still and the hinge point does not move, so the transfer is a
point-mass impact on a still palm. The mass reaches the hinge along the old palm at speed
:math:`u`; its velocity makes the angle :math:`\pi - \phi` with the new palm, so on the new palm
it has the tangential (outward) part :math:`v_t = -u\cos\phi` and the normal part
:math:`v_n = u\sin\phi` (into the palm). The angle of eq. (6.3) is
:math:`\alpha = \phi - \pi/2`. ``transfer`` chooses what leaves the hinge along the new palm:

* ``"tangential"``: a frictionless impact, the rebound :math:`e\,v_n` lost (no flight):
  :math:`v^+ = v_t`;
* ``"energy"``: the kinetic energy kept by the frictionless impact (eq. 6.5), all of it along the
  new palm: :math:`v^+ = u\sqrt{\sin^2\alpha + e^2\cos^2\alpha}`;
* ``"coulomb"``: Coulomb friction during the impact, tangential impulse
  :math:`\le \mu (1+e) v_n`: :math:`v^+ = \max(v_t - \mu(1+e)v_n, 0)`;
* ``"speed"``: the speed kept, redirected along the new palm (lossless bound): :math:`v^+ = u`.

With :math:`\phi \le \pi/2` (:math:`v_t \le 0`) or :math:`v^+ = 0` the mass rests in the hinge's
corner until gravity pulls it out along one palm.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from ..errors import InputError, SolverError
from ..numbers import is_real
from ..wrench import _real
from .impact import _restitution  # the one restitution check of the impact model

__all__ = [
    "TRANSFER_MODELS",
    "THESIS_GRAVITY",
    "PalmPhase",
    "HingeTransfer",
    "RotatingPalmResult",
    "hinge_transfer_speed",
    "rotating_palm",
    "worked_example",
]

#: The transfer models at the hinge (module docstring).
TRANSFER_MODELS = ("tangential", "energy", "coulomb", "speed")

#: cm/s^2: the air table's tenth of the usual gravity used by the thesis's worked example.
THESIS_GRAVITY = 98.0

#: Speeds below REST_SPEED * sqrt(g * s_scale) count as rest (leaving the hinge, bouncing in the
#: corner): 1e-9 of the speed gained by falling one start distance, far below the integrator's
#: resolution (RTOL), so no physical motion is cut off, and it stops the geometric series of
#: ever shorter hinge bounces after a few dozen terms.
REST_SPEED = 1e-9

#: solve_ivp tolerances: relative 1e-10, absolute 1e-12 * the length scale. The worked example's
#: stopping distances then agree with the closed-form sub-cases to ~1e-8 cm.
RTOL = 1e-10
ATOL = 1e-12

#: Safety cap on the number of phases (stick, slip, corner, transfers) of one run: a frictionless,
#: lossless ("speed") run bounces in the V forever; 20,000 phases is far more than any lossy run
#: needs (each transfer removes a fixed fraction of the speed).
MAX_PHASES = 20_000

_PALMS = ("left", "right")


@dataclass(frozen=True)
class PalmPhase:
    """One piece of the motion between two events.

    ``mode``: ``"stick"``, ``"slip"`` or ``"corner"`` (at rest in the hinge). ``end``: what ended
    it: ``"stick"`` (the sliding mass stopped and holds), ``"slip"`` (static friction gave way or
    the sliding reversed), ``"hinge"`` (reached the hinge), ``"palms-stop"`` (the tilt ended),
    ``"end"`` (the wait is over), ``"off-palm"`` (passed ``palm_length``), ``"leave-corner"``.
    Distances from the hinge along the palm, in the length unit of the inputs.
    """

    palm: str
    mode: str
    t_start: float
    t_end: float
    s_start: float
    s_end: float
    speed_start: float
    speed_end: float
    end: str

    def to_dict(self) -> dict[str, Any]:
        return {
            "palm": self.palm,
            "mode": self.mode,
            "t_start": self.t_start,
            "t_end": self.t_end,
            "s_start": self.s_start,
            "s_end": self.s_end,
            "speed_start": self.speed_start,
            "speed_end": self.speed_end,
            "end": self.end,
        }


@dataclass(frozen=True)
class HingeTransfer:
    """The mass crossing the hinge: speeds before and after (module docstring's transfer).

    ``energy_ratio`` is eq. (6.5)'s kinetic energy kept by the frictionless impact,
    :math:`\\sin^2\\alpha + e^2\\cos^2\\alpha` with :math:`\\alpha = \\phi - \\pi/2`, whatever
    ``model`` sends along the new palm; ``kept_energy`` = ``energy_ratio * speed_in**2 / 2``
    (per unit mass) is what the tumbling test of :func:`quasistatic.dynamics.escape_test` uses.
    """

    time: float
    from_palm: str
    to_palm: str
    speed_in: float
    tangential_in: float
    normal_in: float
    speed_out: float
    model: str
    energy_ratio: float

    @property
    def kept_energy(self) -> float:
        return 0.5 * self.energy_ratio * self.speed_in**2

    def to_dict(self) -> dict[str, Any]:
        return {
            "time": self.time,
            "from_palm": self.from_palm,
            "to_palm": self.to_palm,
            "speed_in": self.speed_in,
            "tangential_in": self.tangential_in,
            "normal_in": self.normal_in,
            "speed_out": self.speed_out,
            "model": self.model,
            "energy_ratio": self.energy_ratio,
            "kept_energy": self.kept_energy,
        }


@dataclass(frozen=True)
class RotatingPalmResult:
    """A run of :func:`rotating_palm`.

    ``final_palm``/``final_distance``/``final_speed``: the state at ``t = T + wait``;
    ``at_rest``: the mass is sticking (or in the hinge corner) then; ``at_hinge``: in the corner.
    ``contact_lost``: the normal force would have turned negative at some time (``contact_lost_at``,
    the first such time): the thesis's no-flight assumption fails there. ``off_palm``: the mass
    passed ``palm_length`` (the run stops there). ``min_normal_force``: the least
    :math:`\\lambda` (per unit mass) seen at the event points and phase ends.
    """

    omega: float
    opening: float
    tilt: float
    wait: float
    tilt_duration: float
    start_palm: str
    start_distance: float
    mu: float
    restitution: float
    gravity: float
    transfer: str
    palm_length: float
    final_palm: str
    final_distance: float
    final_speed: float
    at_rest: bool
    at_hinge: bool
    off_palm: bool
    contact_lost: bool
    contact_lost_at: float | None
    phases: tuple[PalmPhase, ...]
    transfers: tuple[HingeTransfer, ...]

    @property
    def ends_on_other_palm(self) -> bool:
        """The mass ends (not off the palm) on the palm it did not start on."""
        return not self.off_palm and self.final_palm != self.start_palm

    def to_dict(self) -> dict[str, Any]:
        return {
            "omega": self.omega,
            "opening": self.opening,
            "tilt": self.tilt,
            "wait": self.wait,
            "tilt_duration": self.tilt_duration,
            "start_palm": self.start_palm,
            "start_distance": self.start_distance,
            "mu": self.mu,
            "restitution": self.restitution,
            "gravity": self.gravity,
            "transfer": self.transfer,
            "palm_length": None if math.isinf(self.palm_length) else self.palm_length,
            "final_palm": self.final_palm,
            "final_distance": self.final_distance,
            "final_speed": self.final_speed,
            "at_rest": self.at_rest,
            "at_hinge": self.at_hinge,
            "off_palm": self.off_palm,
            "contact_lost": self.contact_lost,
            "contact_lost_at": self.contact_lost_at,
            "phases": [p.to_dict() for p in self.phases],
            "transfers": [t.to_dict() for t in self.transfers],
        }


def hinge_transfer_speed(
    speed_in: float, opening: float, restitution: float, mu: float, model: str
) -> tuple[float, float, float, float]:
    r"""``(v_out, v_t, v_n, energy_ratio)`` of a hinge transfer (module docstring).

    >>> v, vt, vn, ratio = hinge_transfer_speed(1.0, math.pi / 2 + math.atan(2 / 3), 0.1, 0.2,
    ...                                         "tangential")
    >>> round(v, 6), round(vt, 6), round(vn, 6), round(ratio, 6)
    (0.5547, 0.5547, 0.83205, 0.314615)
    """
    u = _nonneg(speed_in, "speed_in")
    phi = _opening(opening)
    e = _restitution(restitution)
    m = _mu(mu)
    model = _model(model)
    vt = -u * math.cos(phi)
    vn = u * math.sin(phi)
    ratio = math.cos(phi) ** 2 + e * e * math.sin(phi) ** 2
    if vt <= 0.0:
        return 0.0, vt, vn, ratio
    if model == "tangential":
        out = vt
    elif model == "energy":
        out = u * math.sqrt(ratio)
    elif model == "coulomb":
        out = max(vt - m * (1.0 + e) * vn, 0.0)
    else:
        out = u
    return out, vt, vn, ratio


# -- input checks -------------------------------------------------------------------------------


def _event(fun: Any, terminal: bool, direction: int) -> None:
    """Mark ``fun`` as an event of :func:`scipy.integrate.solve_ivp`, which reads these two
    attributes: ``terminal`` stops the integration at a root, ``direction`` is the sign of the
    crossings that count (0: both)."""
    fun.terminal = terminal
    fun.direction = direction


def _nonneg(value: Any, field: str) -> float:
    x = _real(value, field, "a finite number >= 0")
    if x < 0:
        raise InputError(field, value, "a finite number >= 0")
    return x


def _opening(value: Any) -> float:
    x = _real(value, "opening", "a cone opening in (0, pi] (rad)")
    if not 0.0 < x <= math.pi:
        raise InputError("opening", value, "a cone opening in (0, pi] (rad)")
    return x


def _mu(value: Any) -> float:
    x = _real(value, "mu", "a friction coefficient >= 0")
    if x < 0:
        raise InputError("mu", value, "a friction coefficient >= 0")
    return x


def _model(value: Any) -> str:
    if value not in TRANSFER_MODELS:
        raise InputError("transfer", value, "one of " + ", ".join(TRANSFER_MODELS))
    return str(value)


# -- the simulation -----------------------------------------------------------------------------


class _Cone:
    """Kinematics and forces of the rotating cone (per unit mass)."""

    def __init__(self, omega, opening, theta0, t_tilt, mu, g):
        self.omega, self.phi, self.theta0 = omega, opening, theta0
        self.t_tilt, self.mu, self.g = t_tilt, mu, g

    def rate(self, t: float, moving: bool) -> float:
        return self.omega if moving else 0.0

    def psi(self, palm: str, t: float) -> float:
        base = math.pi + self.theta0 + self.omega * min(max(t, 0.0), self.t_tilt)
        return base if palm == "left" else base - self.phi

    def sigma(self, palm: str) -> float:
        return -1.0 if palm == "left" else 1.0

    def drive(self, palm: str, t: float, s: float, w: float) -> float:
        """The applied tangential force s w^2 - g sin psi (outward positive)."""
        return s * w * w - self.g * math.sin(self.psi(palm, t))

    def normal(self, palm: str, t: float, sd: float, w: float) -> float:
        return self.sigma(palm) * (2.0 * w * sd + self.g * math.cos(self.psi(palm, t)))


def rotating_palm(
    omega: float,
    *,
    opening: float,
    distance: float,
    tilt: float | None = None,
    wait: float = 1.0,
    mu: float = 0.0,
    restitution: float = 0.0,
    gravity: float = THESIS_GRAVITY,
    transfer: str = "energy",
    start_palm: str = "left",
    theta0: float = 0.0,
    palm_length: float | None = math.inf,
) -> RotatingPalmResult:
    r"""Integrate eq. (6.21)-(6.23) with stick/slip and hinge-transfer events (solve_ivp).

    Arguments
    ---------
    omega:
        :math:`\omega \ne 0`, the palms' rate during the tilt (rad/s, ccw positive).
    opening:
        :math:`\phi \in (0, \pi]`.
    distance:
        The mass's start distance from the hinge on ``start_palm`` (> 0), at rest relative to
        the palm (the thesis's :math:`q_x = -\text{distance}` on the left palm).
    tilt:
        The angle the palms turn through (rad, >= 0); default :math:`\pi - \phi` (from the left
        palm horizontal until the right palm is horizontal, for :math:`\theta_0 = 0`).
    wait:
        Seconds the palms stay still after the tilt (>= 0).
    mu, restitution, gravity:
        :math:`\mu \ge 0`, :math:`e \in [0, 1]`, :math:`g > 0` (length unit/s^2).
    transfer:
        The hinge model, one of :data:`TRANSFER_MODELS`; default ``"energy"``, the reading of
        the thesis's worked example (e sets the speed lost at the hinge).
    theta0:
        The left palm's initial angle (rad; 0: horizontal, the right palm rising at
        :math:`\pi - \phi`).
    palm_length:
        The palms' length (the run stops with ``off_palm`` when the mass passes it).
    """
    from scipy.integrate import solve_ivp

    w0 = _real(omega, "omega", "a palm rate != 0 (rad/s)")
    if w0 == 0.0:
        raise InputError("omega", omega, "a palm rate != 0 (rad/s)")
    phi = _opening(opening)
    s0 = _real(distance, "distance", "a start distance from the hinge > 0")
    if s0 <= 0.0:
        raise InputError("distance", distance, "a start distance from the hinge > 0")
    tilt_ = math.pi - phi if tilt is None else _nonneg(tilt, "tilt")
    wait_ = _nonneg(wait, "wait")
    m = _mu(mu)
    e = _restitution(restitution)
    g = _real(gravity, "gravity", "a gravitational acceleration > 0")
    if g <= 0.0:
        raise InputError("gravity", gravity, "a gravitational acceleration > 0")
    model = _model(transfer)
    if start_palm not in _PALMS:
        raise InputError("start_palm", start_palm, '"left" or "right"')
    th0 = _real(theta0, "theta0", "an angle in radians")
    if palm_length is None or (is_real(palm_length) and palm_length == math.inf):
        length = math.inf
    else:
        length = _real(palm_length, "palm_length", "a palm length > distance")
    if length <= s0:
        raise InputError("palm_length", palm_length, f"a palm length > distance ({s0})")

    t_tilt = tilt_ / abs(w0)
    t_end = t_tilt + wait_
    cone = _Cone(w0, phi, th0, t_tilt, m, g)
    v_rest = REST_SPEED * math.sqrt(g * s0)
    atol = ATOL * s0

    phases: list[PalmPhase] = []
    transfers: list[HingeTransfer] = []
    lost_at: list[float] = []

    palm, s, sd, t = start_palm, s0, 0.0, 0.0
    mode = None  # decided at each phase start
    off = False

    def note_normal(t_: float, lam: float) -> None:
        if lam < 0.0 and not lost_at:
            lost_at.append(t_)

    def start_mode(palm_: str, t_: float, s_: float, moving: bool) -> tuple[str, float]:
        """Mode of a mass at rest at s_ (stick or slip with direction)."""
        w = cone.rate(t_, moving)
        f = cone.drive(palm_, t_, s_, w)
        lam = cone.normal(palm_, t_, 0.0, w)
        if lam > 0.0 and abs(f) <= m * lam:
            return "stick", 0.0
        if f == 0.0:
            return "stick", 0.0
        return "slip", math.copysign(1.0, f)

    n_phases = 0
    direction = 0.0
    if sd == 0.0:
        mode, direction = start_mode(palm, t, s, t < t_tilt)
    while t < t_end - 1e-15 * max(1.0, t_end):
        n_phases += 1
        if n_phases > MAX_PHASES:
            raise SolverError(
                "rotating_palm", "too-many-phases", f"more than {MAX_PHASES} stick/slip phases"
            )
        moving = t < t_tilt
        t_stop = t_tilt if moving else t_end
        w = cone.rate(t, moving)
        palm_now = palm

        if mode == "corner":
            # at rest in the hinge: leaves along a palm whose outward pull beats friction
            def leave(t_, y, p_):
                f = -g * math.sin(cone.psi(p_, t_))
                lam = cone.sigma(p_) * g * math.cos(cone.psi(p_, t_))
                return f - m * max(lam, 0.0)

            evs = []
            for p_ in _PALMS:

                def ev(t_, y, p_=p_):
                    return leave(t_, y, p_)

                _event(ev, True, 1)
                evs.append(ev)
            ready = [p_ for p_ in _PALMS if leave(t, None, p_) > 0.0]
            if ready:
                palm, mode, direction = ready[0], "slip", 1.0
                phases.append(
                    PalmPhase(palm_now, "corner", t, t, 0.0, 0.0, 0.0, 0.0, "leave-corner")
                )
                continue
            sol = solve_ivp(
                lambda t_, y: [0.0], (t, t_stop), [0.0], events=evs, rtol=RTOL, atol=atol
            )
            hit = [i for i, te in enumerate(sol.t_events) if len(te)]
            if hit:
                te = float(sol.t_events[hit[0]][0])
                phases.append(
                    PalmPhase(palm_now, "corner", t, te, 0.0, 0.0, 0.0, 0.0, "leave-corner")
                )
                palm, t, mode, direction = _PALMS[hit[0]], te, "slip", 1.0
                continue
            phases.append(
                PalmPhase(
                    palm_now,
                    "corner",
                    t,
                    t_stop,
                    0.0,
                    0.0,
                    0.0,
                    0.0,
                    "palms-stop" if moving else "end",
                )
            )
            t = t_stop
            continue

        if mode == "stick":
            s_fix = s

            def slip_start(t_, y, palm=palm, s_fix=s_fix, w=w):
                f = cone.drive(palm, t_, s_fix, w)
                lam = cone.normal(palm, t_, 0.0, w)
                return abs(f) - m * max(lam, 0.0)

            _event(slip_start, True, 1)
            sol = solve_ivp(
                lambda t_, y: [0.0], (t, t_stop), [0.0], events=[slip_start], rtol=RTOL, atol=atol
            )
            if len(sol.t_events[0]):
                te = float(sol.t_events[0][0])
                f = cone.drive(palm, te, s_fix, w)
                phases.append(PalmPhase(palm, "stick", t, te, s, s, 0.0, 0.0, "slip"))
                t, mode, direction = te, "slip", math.copysign(1.0, f)
                continue
            note_normal(t_stop, cone.normal(palm, t_stop, 0.0, w))
            phases.append(
                PalmPhase(
                    palm, "stick", t, t_stop, s, s, 0.0, 0.0, "palms-stop" if moving else "end"
                )
            )
            t = t_stop
            if moving:
                mode, direction = start_mode(palm, t, s, False)
            continue

        # slip in `direction`
        d = direction

        def rhs(t_, y, palm=palm, w=w, d=d):
            lam = cone.normal(palm, t_, y[1], w)
            return [y[1], cone.drive(palm, t_, y[0], w) - m * max(lam, 0.0) * d]

        def ev_hinge(t_, y):
            return y[0]

        _event(ev_hinge, True, -1)

        def ev_stop(t_, y, d=d):
            # d * sd falls through -v_rest: a root at the phase's own start (sd = 0) is not one
            return d * y[1] + v_rest

        _event(ev_stop, True, -1)

        def ev_lift(t_, y, palm=palm, w=w):
            return cone.normal(palm, t_, y[1], w)

        _event(ev_lift, False, -1)
        events = [ev_hinge, ev_stop, ev_lift]
        if math.isfinite(length):

            def ev_off(t_, y):
                return y[0] - length

            _event(ev_off, True, 1)
            events.append(ev_off)
        sol = solve_ivp(
            rhs, (t, t_stop), [s, sd], events=events, rtol=RTOL, atol=atol, method="DOP853"
        )
        if sol.status == -1:
            raise SolverError("solve_ivp", "failed", sol.message)
        if len(sol.t_events[2]):
            note_normal(float(sol.t_events[2][0]), -1.0)
        note_normal(t, cone.normal(palm, t, sd, w))
        fired = [i for i in (0, 1, 3) if i < len(sol.t_events) and len(sol.t_events[i])]
        if not fired:
            s_new, sd_new = float(sol.y[0, -1]), float(sol.y[1, -1])
            phases.append(
                PalmPhase(
                    palm, "slip", t, t_stop, s, s_new, sd, sd_new, "palms-stop" if moving else "end"
                )
            )
            t, s, sd = t_stop, s_new, sd_new
            if abs(sd) <= v_rest:
                sd = 0.0
                mode, direction = start_mode(palm, t, s, False)
            continue
        i = min(fired, key=lambda k: sol.t_events[k][0])
        te = float(sol.t_events[i][0])
        ye = sol.y_events[i][0]
        s_new, sd_new = float(ye[0]), float(ye[1])
        if i == 3:
            phases.append(PalmPhase(palm, "slip", t, te, s, s_new, sd, sd_new, "off-palm"))
            t, s, sd, off = te, length, sd_new, True
            break
        if i == 1:
            # stopped sliding: stick, or slip again (reversal) at once
            new_mode, new_dir = start_mode(palm, te, s_new, moving)
            phases.append(
                PalmPhase(
                    palm,
                    "slip",
                    t,
                    te,
                    s,
                    s_new,
                    sd,
                    0.0,
                    "stick" if new_mode == "stick" else "slip",
                )
            )
            t, s, sd, mode, direction = te, s_new, 0.0, new_mode, new_dir
            continue
        # the hinge
        u = abs(sd_new)
        other = "right" if palm == "left" else "left"
        out, vt, vn, ratio = hinge_transfer_speed(u, phi, e, m, model)
        phases.append(PalmPhase(palm, "slip", t, te, s, 0.0, sd, sd_new, "hinge"))
        transfers.append(HingeTransfer(te, palm, other, u, vt, vn, out, model, ratio))
        t, s = te, 0.0
        palm = other
        if out <= v_rest:
            sd, mode = 0.0, "corner"
        else:
            sd, mode, direction = out, "slip", 1.0

    at_hinge = mode == "corner" and not off
    final_speed = 0.0 if mode in ("stick", "corner") else sd
    at_rest = (not off) and mode in ("stick", "corner")
    if not off and mode == "slip" and sd == 0.0:
        at_rest = start_mode(palm, t, s, False)[0] == "stick"
    return RotatingPalmResult(
        omega=w0,
        opening=phi,
        tilt=tilt_,
        wait=wait_,
        tilt_duration=t_tilt,
        start_palm=start_palm,
        start_distance=s0,
        mu=m,
        restitution=e,
        gravity=g,
        transfer=model,
        palm_length=length,
        final_palm=palm,
        final_distance=0.0 if at_hinge else s,
        final_speed=final_speed,
        at_rest=at_rest,
        at_hinge=at_hinge,
        off_palm=off,
        contact_lost=bool(lost_at),
        contact_lost_at=lost_at[0] if lost_at else None,
        phases=tuple(phases),
        transfers=tuple(transfers),
    )


#: The worked example of Sec. 6.2.2: opening pi/2 + atan(2/3), q_x = -5 cm, e = 0.1, mu = 0.2,
#: g = 98 cm/s^2, tilt pi - phi (until the right palm is horizontal), then 1 s of waiting.
WORKED_EXAMPLE = {
    "opening": math.pi / 2 + math.atan(2.0 / 3.0),
    "distance": 5.0,
    "restitution": 0.1,
    "mu": 0.2,
    "gravity": THESIS_GRAVITY,
    "wait": 1.0,
}


def worked_example(
    omega: float, transfer: str = "energy", **overrides: Any
) -> RotatingPalmResult:
    """The run of Sec. 6.2.2 at palm rate ``omega`` (rad/s; the thesis's -2, -1, -0.5).

    ``overrides`` replace entries of :data:`WORKED_EXAMPLE` (e.g. ``restitution=0.5``).
    """
    params = {**WORKED_EXAMPLE, **overrides}
    return rotating_palm(omega, transfer=transfer, **params)

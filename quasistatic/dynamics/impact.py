r"""Rigid-body impact of a part's vertex on a palm, with restitution (Sec. 2.5 and 6.1).

Coordinates
-----------
The library's configuration space: the CG as origin, the radius of gyration :math:`\rho` as the
unit of length, so that the part's mass matrix is :math:`m I_3` and its kinetic energy is
:math:`\tfrac12 m \lVert v \rVert^2` for the cspace velocity

.. math::  v = (v_t,\; v_n,\; \rho\,\omega)

in the contact frame :math:`(t, n)`: :math:`n` the palm's unit inward normal (pointing into the
part), :math:`t = (n_y, -n_x)` (see :mod:`quasistatic.wrench`). The impacting vertex is at
:math:`r = p - c = l\,(\sin\gamma\, t - \cos\gamma\, n)` from the CG: :math:`l = |p - c|` is the
"rod" of the thesis and :math:`\gamma` the counterclockwise angle from :math:`-n` to the rod
(:math:`\gamma = 0`: the vertex straight below the CG). The contact point moves at (eq. 2.5)

.. math::  v_{tc} = v_t + l\omega\cos\gamma, \qquad v_{nc} = v_n + l\omega\sin\gamma ,

and the cspace contact normal is the unit normal wrench (eq. 2.10, 6.2):

.. math::  \hat n = \frac{\rho}{\sqrt{\rho^2 + l^2\sin^2\gamma}}\,
           \Bigl(0,\; 1,\; \frac{l}{\rho}\sin\gamma\Bigr), \qquad v_{nc} = c\,\hat n^T v,
           \quad c = \sqrt{1 + (l/\rho)^2 \sin^2\gamma}.

The impact (frictionless palm, Newton's restitution hypothesis)
---------------------------------------------------------------
The palm is much heavier than the part; the tangential impulse is zero and the normal impulse is
:math:`(1 + e)` times the compression impulse :math:`P_{n0}` that stops the contact point
(eq. 2.7). With eq. 2.4 and 2.6 this gives (eq. 2.8)

.. math::  P_n = -(1+e)\,\frac{m\rho^2}{\rho^2 + l^2\sin^2\gamma}\, v_{nc}^-, \qquad
           P_\omega = l \sin\gamma\; P_n ,

equivalently, in cspace (eq. 2.9), :math:`\Delta v = -(1 + e)\,(\hat n^T v^-)\,\hat n`: the
component of :math:`v^-` along :math:`\hat n` is reversed and scaled by e, the rest kept.
:func:`symbolic_impulse` derives eq. 2.8 from eq. 2.4-2.7 with sympy; the tests check it against
eq. 2.9 on seeded random inputs.

Kinetic energy kept (eq. 6.3-6.5)
---------------------------------
With :math:`\alpha` the angle between :math:`-v^-` and :math:`\hat n`
(:math:`\tan\alpha = \lVert v^- - (\hat n^T v^-)\hat n\rVert / (-\hat n^T v^-)`),

.. math::  \frac{\lVert v^+\rVert^2}{\lVert v^-\rVert^2} = \sin^2\alpha + e^2 \cos^2\alpha .

Escape over a vertex
--------------------
A part resting on an edge with its CG at height :math:`h` tumbles over an endpoint :math:`p` of
that edge only if its energy lifts the CG to :math:`|c - p|` above the palm: the barrier is
:math:`m g (|c - p| - h)` (Sec. 6.1, Fig. 6.2; the bound is conservative: it treats all the
kinetic energy as available for the rotation about :math:`p`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import InputError
from ..numbers import is_integer
from ..part import Part, require_part
from ..wrench import _real, as_vec2, tangent_of

__all__ = [
    "ImpactResult",
    "EscapeResult",
    "cspace_normal",
    "vertex_impact",
    "part_impact",
    "impact_angle",
    "kinetic_energy_ratio",
    "tumble_barrier",
    "escape_test",
    "symbolic_impulse",
]

#: |n^T v-| below this (in the velocity's own units, relative to |v-|) is a grazing contact: no
#: approach, no impulse. 1e-12 is a few thousand ulps of a unit velocity, far below any physical
#: approach speed and above the rounding of the frame change.
GRAZING_TOL = 1e-12


def _nonneg(value: Any, field: str, expected: str) -> float:
    x = _real(value, field, expected)
    if x < 0:
        raise InputError(field, value, expected)
    return x


def _positive(value: Any, field: str, expected: str) -> float:
    x = _real(value, field, expected)
    if x <= 0:
        raise InputError(field, value, expected)
    return x


def _restitution(value: Any) -> float:
    e = _real(value, "restitution", "a coefficient of restitution in [0, 1]")
    if not 0.0 <= e <= 1.0:
        raise InputError("restitution", value, "a coefficient of restitution in [0, 1]")
    return e


def _velocity3(value: Any, field: str) -> np.ndarray:
    try:
        v = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as err:
        raise InputError(field, value, "a finite 3-vector") from err
    if v.shape != (3,) or not np.all(np.isfinite(v)):
        raise InputError(field, value, "a finite 3-vector")
    return v


def _triple(v: Any) -> tuple[float, float, float]:
    """A 3-vector as a tuple of Python floats."""
    return float(v[0]), float(v[1]), float(v[2])


def cspace_normal(lever: float, gamma: float, rho: float) -> np.ndarray:
    r"""The unit cspace contact normal :math:`\hat n` of eq. (2.10)/(6.2), contact frame.

    >>> cspace_normal(1.0, 0.0, 1.0).tolist()
    [0.0, 1.0, 0.0]
    >>> cspace_normal(1.0, math.pi / 2, 1.0).round(6).tolist()
    [0.0, 0.707107, 0.707107]
    """
    l_ = _nonneg(lever, "lever", "a distance |vertex - CG| >= 0")
    g = _real(gamma, "gamma", "an angle in radians")
    r = _positive(rho, "rho", "a radius of gyration > 0")
    w = np.array([0.0, 1.0, l_ * math.sin(g) / r])
    return w / np.linalg.norm(w)


def kinetic_energy_ratio(alpha: float, restitution: float) -> float:
    r"""Eq. (6.5): :math:`\lVert v^+\rVert^2 / \lVert v^-\rVert^2 = \sin^2\alpha + e^2\cos^2\alpha`.

    >>> kinetic_energy_ratio(0.0, 0.5)
    0.25
    >>> kinetic_energy_ratio(math.pi / 2, 0.0)
    1.0
    """
    a = _real(alpha, "alpha", "an angle in [0, pi/2] (rad)")
    if not -1e-12 <= a <= math.pi / 2 + 1e-12:
        raise InputError("alpha", alpha, "an angle in [0, pi/2] (rad)")
    e = _restitution(restitution)
    return math.sin(a) ** 2 + e * e * math.cos(a) ** 2


def impact_angle(velocity: Any, normal: Any) -> float:
    r"""Eq. (6.3): the angle :math:`\alpha \in [0, \pi/2]` between :math:`-v^-` and :math:`\hat n`.

    Raises :class:`InputError` if the velocity does not approach the contact
    (:math:`\hat n^T v^- \ge 0`).

    >>> round(impact_angle([1.0, -1.0, 0.0], [0.0, 1.0, 0.0]), 6)
    0.785398
    """
    v = _velocity3(velocity, "velocity")
    n = _velocity3(normal, "normal")
    nn = float(np.linalg.norm(n))
    if nn == 0.0:
        raise InputError("normal", normal, "a non-zero 3-vector")
    n = n / nn
    vn = float(n @ v)
    if vn >= -GRAZING_TOL * max(1.0, float(np.linalg.norm(v))):
        raise InputError("velocity", velocity, "a velocity approaching the contact (n^T v < 0)")
    vt = float(np.linalg.norm(v - vn * n))
    return math.atan2(vt, -vn)


@dataclass(frozen=True)
class ImpactResult:
    r"""One frictionless vertex impact with restitution (eq. 2.4-2.9).

    Attributes
    ----------
    velocity_before, velocity_after:
        The cspace velocities :math:`v^\mp = (v_t, v_n, \rho\omega)` in the contact frame.
    normal:
        The unit cspace normal :math:`\hat n` (eq. 2.10).
    impulse:
        :math:`(P_t, P_n, P_\omega)`: tangential and normal impulse and the angular impulse about
        the CG (eq. 2.4; :math:`P_t = 0`, frictionless palm).
    restitution, mass, lever, gamma, rho:
        The inputs (e, m, l, :math:`\gamma`, :math:`\rho`).
    approaching:
        False when the contact point does not move into the palm (:math:`\hat n^T v^- \ge 0`):
        then there is no impact and ``velocity_after`` equals ``velocity_before``.
    alpha:
        Eq. (6.3), the angle between :math:`-v^-` and :math:`\hat n`; None without an impact.
    energy_ratio:
        :math:`\lVert v^+\rVert^2/\lVert v^-\rVert^2` (eq. 6.5); 1 without an impact (and for a
        part at rest).
    """

    velocity_before: tuple[float, float, float]
    velocity_after: tuple[float, float, float]
    normal: tuple[float, float, float]
    impulse: tuple[float, float, float]
    restitution: float
    mass: float
    lever: float
    gamma: float
    rho: float
    approaching: bool
    alpha: float | None
    energy_ratio: float

    @property
    def kinetic_energy_before(self) -> float:
        """:math:`\\tfrac12 m \\lVert v^-\\rVert^2`."""
        return 0.5 * self.mass * float(np.dot(self.velocity_before, self.velocity_before))

    @property
    def kinetic_energy_after(self) -> float:
        """:math:`\\tfrac12 m \\lVert v^+\\rVert^2`."""
        return 0.5 * self.mass * float(np.dot(self.velocity_after, self.velocity_after))

    @property
    def contact_normal_speed_after(self) -> float:
        """:math:`v_{nc}^+` (eq. 2.5): :math:`-e\\,v_{nc}^-` after an impact."""
        v = self.velocity_after
        return v[1] + self.lever * (v[2] / self.rho) * math.sin(self.gamma)

    def to_dict(self) -> dict[str, Any]:
        return {
            "velocity_before": list(self.velocity_before),
            "velocity_after": list(self.velocity_after),
            "normal": list(self.normal),
            "impulse": list(self.impulse),
            "restitution": self.restitution,
            "mass": self.mass,
            "lever": self.lever,
            "gamma": self.gamma,
            "rho": self.rho,
            "approaching": self.approaching,
            "alpha": self.alpha,
            "energy_ratio": self.energy_ratio,
            "kinetic_energy_before": self.kinetic_energy_before,
            "kinetic_energy_after": self.kinetic_energy_after,
        }


def vertex_impact(
    velocity: Any,
    lever: float,
    gamma: float,
    rho: float,
    restitution: float,
    mass: float = 1.0,
) -> ImpactResult:
    r"""The frictionless impact of a vertex on a palm, eq. (2.9) in the contact frame.

    .. math::  v^+ = v^- - (1 + e)\,(\hat n^T v^-)\,\hat n \quad (\hat n^T v^- < 0)

    Arguments
    ---------
    velocity:
        :math:`v^- = (v_t, v_n, \rho\omega)` before the impact, contact frame (length/s).
    lever, gamma:
        :math:`l = |p - c|` and the ccw angle :math:`\gamma` from :math:`-n` to :math:`p - c`.
    rho:
        Radius of gyration :math:`\rho > 0` (same length unit as ``lever``).
    restitution:
        :math:`e \in [0, 1]`.
    mass:
        :math:`m > 0` (scales the impulse only).

    A part dropped flat (:math:`\gamma = 0`, :math:`v^- = (0, -1, 0)`) keeps :math:`e^2` of its
    energy:

    >>> r = vertex_impact([0.0, -1.0, 0.0], 1.0, 0.0, 1.0, 0.5)
    >>> r.velocity_after, r.energy_ratio
    ((0.0, 0.5, 0.0), 0.25)
    """
    v = _velocity3(velocity, "velocity")
    e = _restitution(restitution)
    m = _positive(mass, "mass", "a mass > 0")
    n = cspace_normal(lever, gamma, rho)
    l_, g, r = float(lever), float(gamma), float(rho)
    vn = float(n @ v)
    speed = float(np.linalg.norm(v))
    if vn >= -GRAZING_TOL * max(1.0, speed):
        zero = (0.0, 0.0, 0.0)
        vt = _triple(v)
        return ImpactResult(vt, vt, _triple(n), zero, e, m, l_, g, r, False, None, 1.0)
    dv = -(1.0 + e) * vn * n
    after = v + dv
    # eq. 2.4: m dv_t = P_t, m dv_n = P_n, m rho^2 d(omega) = P_omega (dv[2] = rho d(omega)).
    impulse = (m * dv[0], m * dv[1], m * r * dv[2])
    ratio = float(after @ after) / float(v @ v)
    alpha = math.atan2(float(np.linalg.norm(v - vn * n)), -vn)
    return ImpactResult(
        _triple(v),
        _triple(after),
        _triple(n),
        _triple(impulse),
        e,
        m,
        l_,
        g,
        r,
        True,
        alpha,
        ratio,
    )


def part_impact(
    part: Part,
    point: Any,
    normal: Any,
    velocity: Any,
    restitution: float,
    mass: float = 1.0,
) -> ImpactResult:
    r"""The impact of ``part``'s point ``point`` on a palm with inward normal ``normal``.

    ``point`` and ``normal`` are in the part's frame (the frame of its vertices and CG);
    ``velocity`` is :math:`(\dot x_c, \dot y_c, \omega)` of the CG in that frame (length/s,
    rad/s). The result is in the contact frame :math:`(t, n)`, :math:`t = (n_y, -n_x)`.

    >>> from quasistatic import builtin_part
    >>> sq = builtin_part("square")
    >>> r = part_impact(sq, sq.vertices[0], [0, 1], [0.0, -1.0, 0.0], 1.0)
    >>> round(r.energy_ratio, 12)
    1.0
    """
    require_part(part)
    p = as_vec2(point, "point")
    n = as_vec2(normal, "normal")
    norm = float(np.hypot(*n))
    if norm == 0.0:
        raise InputError("normal", normal, "a non-zero direction")
    n = n / norm
    t = tangent_of(n)
    vel = _velocity3(velocity, "velocity")
    rvec = p - part.cg
    lever = float(np.hypot(*rvec))
    gamma = math.atan2(float(rvec @ t), -float(rvec @ n))
    rho = part.radius_of_gyration
    v_c = (float(vel[:2] @ t), float(vel[:2] @ n), rho * float(vel[2]))
    return vertex_impact(v_c, lever, gamma, rho, restitution, mass)


@dataclass(frozen=True)
class EscapeResult:
    """Whether a part's energy carries it over a vertex of its resting edge (Sec. 6.1).

    Attributes
    ----------
    edge, vertex:
        The resting edge and the input index of the pivot vertex (one of the edge's endpoints).
    kinetic_energy:
        The energy available (e.g. the energy kept after the impact).
    barrier:
        :math:`m g (|c - p| - h)`.
    escapes:
        ``kinetic_energy > barrier``: the part may tumble over the vertex.
    """

    edge: int
    vertex: int
    kinetic_energy: float
    barrier: float
    distance: float
    height: float
    mass: float
    gravity: float

    @property
    def escapes(self) -> bool:
        return self.kinetic_energy > self.barrier

    @property
    def margin(self) -> float:
        """``barrier - kinetic_energy`` (> 0: the part stays)."""
        return self.barrier - self.kinetic_energy

    def to_dict(self) -> dict[str, Any]:
        return {
            "edge": self.edge,
            "vertex": self.vertex,
            "kinetic_energy": self.kinetic_energy,
            "barrier": self.barrier,
            "distance": self.distance,
            "height": self.height,
            "mass": self.mass,
            "gravity": self.gravity,
            "escapes": self.escapes,
            "margin": self.margin,
        }


def _edge_and_vertex(part: Part, edge: Any, vertex: Any) -> tuple[int, int, float, float]:
    require_part(part)
    ed = part.edge(edge)
    if not is_integer(vertex):
        raise InputError(
            "vertex",
            vertex,
            f"an input vertex index of edge {ed.index}: {ed.vertices[0]} or {ed.vertices[1]}",
        )
    if int(vertex) not in ed.vertices:
        raise InputError(
            "vertex",
            vertex,
            f"an input vertex index of edge {ed.index}: {ed.vertices[0]} or {ed.vertices[1]}",
        )
    p = part.vertices[int(vertex)]
    return ed.index, int(vertex), float(np.hypot(*(p - part.cg))), float(ed.height)


def tumble_barrier(
    part: Part, edge: Any, vertex: Any, *, mass: float = 1.0, gravity: float = 9.81
) -> float:
    r""":math:`m g (|c - p| - h)`: the energy that lifts the CG over vertex ``vertex`` of ``edge``.

    ``vertex`` is an input vertex index, one of the edge's two endpoints; ``gravity`` in the
    part's length unit per s^2 (9.81 for metres, 981 for centimetres).

    >>> from quasistatic import builtin_part
    >>> round(tumble_barrier(builtin_part("rectangle-3x2"), 0, 1, gravity=1.0), 6)  # sqrt(3.25)-1
    0.802776
    """
    _, _, dist, h = _edge_and_vertex(part, edge, vertex)
    m = _positive(mass, "mass", "a mass > 0")
    g = _positive(gravity, "gravity", "a gravitational acceleration > 0")
    return m * g * (dist - h)


def escape_test(
    part: Part,
    edge: Any,
    vertex: Any,
    kinetic_energy: float,
    *,
    mass: float = 1.0,
    gravity: float = 9.81,
) -> EscapeResult:
    """Does ``kinetic_energy`` carry ``part``, resting on ``edge``, over ``vertex``?

    >>> from quasistatic import builtin_part
    >>> rect = builtin_part("rectangle-3x2")
    >>> escape_test(rect, 0, 1, 0.5, gravity=1.0).escapes, escape_test(rect, 0, 1, 1.0,
    ...     gravity=1.0).escapes
    (False, True)
    """
    idx, v, dist, h = _edge_and_vertex(part, edge, vertex)
    m = _positive(mass, "mass", "a mass > 0")
    g = _positive(gravity, "gravity", "a gravitational acceleration > 0")
    ke = _nonneg(kinetic_energy, "kinetic_energy", "an energy >= 0")
    return EscapeResult(idx, v, ke, m * g * (dist - h), dist, h, m, g)


def symbolic_impulse() -> dict[str, Any]:
    r"""Eq. (2.8) derived with sympy from eq. (2.4)-(2.7); returns expressions and lambdas.

    Unknowns :math:`P_{n0}` with :math:`P_t = 0`: eq. (2.6) with :math:`v_{nc}^+ = 0` gives the
    compression impulse, eq. (2.7) scales it by :math:`1 + e`, the last line of eq. (2.4) gives
    :math:`P_\omega`, and eq. (2.4) the velocity change. Keys: ``"P_n"``, ``"P_omega"`` (sympy
    expressions in ``m, rho, l, gamma, e, v_t, v_n, w`` with ``w`` = :math:`\rho\omega`),
    ``"dv"`` (the 3-vector :math:`\Delta v`), ``"symbols"`` and ``"dv_func"``, a lambdified
    ``dv_func(m, rho, l, gamma, e, v_t, v_n, w) -> [dv_t, dv_n, dw]``.
    """
    import sympy as sp

    m, rho, l_, e = sp.symbols("m rho l e", positive=True)
    gamma, v_t, v_n, w = sp.symbols("gamma v_t v_n w", real=True)
    p_n0 = sp.Symbol("P_n0")
    omega = w / rho
    v_nc = v_n + l_ * omega * sp.sin(gamma)  # eq. 2.5
    # eq. 2.6 (P_t = 0): v_nc+ = v_nc- + (rho^2 + l^2 sin^2 gamma)/(m rho^2) P_n
    v_nc_plus = v_nc + (rho**2 + l_**2 * sp.sin(gamma) ** 2) / (m * rho**2) * p_n0
    p_n0_sol = sp.solve(sp.Eq(v_nc_plus, 0), p_n0)[0]
    p_n = sp.simplify((1 + e) * p_n0_sol)  # eq. 2.7
    p_omega = sp.simplify(l_ * sp.sin(gamma) * p_n)  # eq. 2.4, last line, P_t = 0
    # eq. 2.4: dv_t = 0, dv_n = P_n/m, rho d(omega) = P_omega/(m rho)
    dv = sp.Matrix([0, p_n / m, p_omega / (m * rho)])
    syms = (m, rho, l_, gamma, e, v_t, v_n, w)
    return {
        "P_n": p_n,
        "P_omega": p_omega,
        "dv": dv,
        "symbols": syms,
        "dv_func": sp.lambdify(syms, list(dv), "math"),
    }

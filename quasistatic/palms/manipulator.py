r"""The two-palm "cone" manipulator of Ch. 3 of the thesis: frames, palms, two-palm contact poses.

Frames and symbols
------------------
Two infinite, frictionless palms are rays from a common vertex (the hinge, the origin of both
frames). The *cone frame* has its y axis along the bisector, pointing into the cone; the cone frame
is rotated by the tilt :math:`\beta` (counterclockwise) from the *world frame*, whose gravity is
:math:`-y`. The opening :math:`\phi \in (0, \pi]` is the angle between the palms::

          world y (up)                      cone frame, beta = 0
             ^
             |        left palm  \    phi    /  right palm
             |                    \ <----->/
             |                     \   ^  /        psi_L = (pi + phi)/2 + beta
             +------> x             \  | /  y_c    psi_R = (pi - phi)/2 + beta
                                     \ |/          (world angles of the palm rays)
                                      * hinge

* ``left`` palm: the ray at world angle :math:`\psi_L = (\pi + \phi)/2 + \beta`; it is horizontal
  (pointing to -x) at :math:`\beta = +(\pi - \phi)/2`.
* ``right`` palm: the ray at :math:`\psi_R = (\pi - \phi)/2 + \beta`; horizontal (pointing to +x)
  at :math:`\beta = -(\pi - \phi)/2`.
* Valid cones: :math:`|\beta| \le \beta_{max}(\phi) = (\pi - \phi)/2` (eq. (3.4) of the thesis):
  beyond it the mouth of the cone dips below the horizontal and the part spills out.
* :math:`\epsilon = -1` for the left palm, :math:`+1` for the right palm.
* Inward palm normals (into the cone): :math:`n_L = (\sin\psi_L, -\cos\psi_L)` (right of the left
  ray's direction), :math:`n_R = (-\sin\psi_R, \cos\psi_R)` (left of the right ray's direction).

Part orientation
----------------
:math:`\theta` is the rotation of the part from its *input frame* into the world frame: a point
:math:`p` of the part is at :math:`c + R(\theta)(p - g)` in the world, with :math:`g` the CG in the
input frame and :math:`c` its world position. An edge of direction angle :math:`\alpha_i` (input
frame, first to second vertex) lies flat

* on the left palm at :math:`\theta = \psi_L + \pi - \alpha_i` (the edge then points *toward*
  the hinge, its second vertex nearer the hinge);
* on the right palm at :math:`\theta = \psi_R - \alpha_i` (the edge points away from the hinge).

So edge 0 of ``rectangle-3x2`` on a horizontal palm has :math:`\theta = 0` (mod :math:`2\pi`).

Two-palm contact
----------------
For fixed :math:`(\theta, \phi, \beta)` the lowest pose of a convex part in the cone touches both
palms (eq. (3.4): the cone opens upward). With the support distances
:math:`s_P(\theta) = \max_k -n_P \cdot R(\theta)(p_k - g)` (distance of the CG from palm P's line
when touching it) the CG is the solution of :math:`n_L \cdot c = s_L`, :math:`n_R \cdot c = s_R`;
the hull vertices attaining the maxima are the *contact vertices*, the triangle (CG, left contact,
right contact) is the *contact triangle* of Fig. 3.1.

>>> cone = ConeManipulator.create(math.pi / 2, math.pi / 4)   # left palm horizontal
>>> [round(float(v), 12) for v in cone.left_direction]
[-1.0, 0.0]
>>> from quasistatic.part import builtin_part
>>> round(resting_orientation(builtin_part("square"), 0, "left", math.pi / 2, math.pi / 4), 12)
0.0
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import InputError
from ..numbers import is_real, real_number
from ..part import Part

__all__ = [
    "PALMS",
    "BETA_TOL",
    "FLAT_TOL",
    "CONTACT_TOL",
    "PI_INPUT_TOL",
    "ConeManipulator",
    "ContactPose",
    "ContactTriangle",
    "check_palm",
    "check_opening",
    "check_cone",
    "palm_sign",
    "other_palm",
    "tilt_sense",
    "beta_max",
    "baseline_tilt",
    "palm_angles",
    "edge_angle",
    "resting_orientation",
    "contact_pose",
    "wrap_angle",
]

PALMS = ("left", "right")

#: A tilt within this of :math:`\pm\beta_{max}` is accepted and clamped: control points are
#: computed as ``(pi - phi) / 2`` in floating point, so a few ulps of overshoot are round-off.
BETA_TOL = 1e-9

#: An opening within this of :math:`\pi` is the flat floor (both palms on one line). Below it the
#: two-palm contact system ``n_L . c = s_L, n_R . c = s_R`` has determinant
#: :math:`\sin\phi \ge 10^{-12}`, still well conditioned for the closed forms used here.
FLAT_TOL = 1e-12

#: An opening typed as a decimal pi (3.1415926536) may exceed pi by ~1e-11; up to this much above
#: pi it is read as pi.
PI_INPUT_TOL = 1e-9

#: Relative distance (times the part's size) under which a hull vertex counts as touching a palm;
#: positions come from a 2x2 solve of O(1) numbers, so 1e-9 is far above round-off.
CONTACT_TOL = 1e-9


def wrap_angle(x: float) -> float:
    """The angle ``x`` mapped to :math:`(-\\pi, \\pi]`."""
    y = math.fmod(float(x) + math.pi, 2.0 * math.pi)
    if y <= 0.0:
        y += 2.0 * math.pi
    return y - math.pi


def check_palm(palm: Any, field: str = "palm") -> str:
    """``palm`` if it is ``"left"`` or ``"right"``; otherwise :class:`InputError`."""
    if palm not in PALMS:
        raise InputError(field, palm, 'a palm, "left" or "right"')
    return str(palm)


def palm_sign(palm: str) -> int:
    """:math:`\\epsilon`: -1 for the left palm, +1 for the right palm (eq. (3.3) of the thesis)."""
    return -1 if check_palm(palm) == "left" else 1


def other_palm(palm: str) -> str:
    return "right" if check_palm(palm) == "left" else "left"


def tilt_sense(palm: str) -> str:
    """The sense of the tilt that starts with ``palm`` horizontal: "cw" (left), "ccw" (right)."""
    return "cw" if check_palm(palm) == "left" else "ccw"


def check_opening(phi: Any, field: str = "opening") -> float:
    r"""A cone opening :math:`\phi \in (0, \pi]` as a float (up to PI_INPUT_TOL above pi -> pi)."""
    x = real_number(phi, field, "a cone opening in (0, pi] (radians)")
    if x <= 0.0 or x > math.pi + PI_INPUT_TOL:
        raise InputError(field, phi, "a cone opening in (0, pi] (radians)")
    return min(x, math.pi)


def beta_max(phi: float) -> float:
    r""":math:`\beta_{max}(\phi) = (\pi - \phi)/2`: the tilt with the left palm horizontal."""
    return 0.5 * (math.pi - float(phi))


def baseline_tilt(palm: str, phi: float) -> float:
    r"""The tilt with ``palm`` horizontal: :math:`-\epsilon (\pi - \phi)/2` (the baseline)."""
    return -palm_sign(palm) * beta_max(phi)


def check_cone(phi: Any, beta: Any, field: str = "cone") -> tuple[float, float]:
    r"""Validated ``(phi, beta)``: :math:`0 < \phi \le \pi`, :math:`|\beta| \le (\pi-\phi)/2`."""
    p = check_opening(phi, f"{field}.opening")
    if not is_real(beta):
        raise InputError(f"{field}.tilt", beta, "a cone tilt (radians)")
    b = float(beta)
    bm = beta_max(p)
    if not math.isfinite(b) or abs(b) > bm + BETA_TOL:
        raise InputError(
            f"{field}.tilt", beta,
            f"|tilt| <= (pi - opening)/2 = {bm:.6g} (cone mouth above horizontal)"
        )
    return p, max(-bm, min(bm, b))


def palm_angles(phi: float, beta: float) -> tuple[float, float]:
    r"""World angles :math:`(\psi_L, \psi_R)` of the left and right palm rays."""
    return 0.5 * (math.pi + phi) + beta, 0.5 * (math.pi - phi) + beta


@dataclass(frozen=True)
class ConeManipulator:
    """A cone: opening ``phi`` (rad) and tilt ``beta`` (rad, ccw). Build with :meth:`create`."""

    opening: float
    tilt: float

    @classmethod
    def create(cls, phi: Any, beta: Any = 0.0) -> ConeManipulator:
        p, b = check_cone(phi, beta)
        return cls(p, b)

    @property
    def beta_max(self) -> float:
        return beta_max(self.opening)

    @property
    def left_angle(self) -> float:
        return palm_angles(self.opening, self.tilt)[0]

    @property
    def right_angle(self) -> float:
        return palm_angles(self.opening, self.tilt)[1]

    def palm_angle(self, palm: str) -> float:
        return self.left_angle if check_palm(palm) == "left" else self.right_angle

    def palm_direction(self, palm: str) -> np.ndarray:
        """Unit vector along the palm ray, away from the hinge (world frame)."""
        a = self.palm_angle(palm)
        return np.array([math.cos(a), math.sin(a)])

    def palm_normal(self, palm: str) -> np.ndarray:
        """Unit normal of the palm pointing into the cone (world frame)."""
        a = self.palm_angle(palm)
        if palm == "left":
            return np.array([math.sin(a), -math.cos(a)])
        return np.array([-math.sin(a), math.cos(a)])

    @property
    def left_direction(self) -> np.ndarray:
        return self.palm_direction("left")

    @property
    def right_direction(self) -> np.ndarray:
        return self.palm_direction("right")

    @property
    def left_normal(self) -> np.ndarray:
        return self.palm_normal("left")

    @property
    def right_normal(self) -> np.ndarray:
        return self.palm_normal("right")

    def palm_slope(self, palm: str) -> float:
        """Angle between the palm and the horizontal, in [0, pi/2]."""
        a = self.palm_angle(palm)
        return abs(math.pi - a) if palm == "left" else abs(a)

    def to_world(self, p_cone: Any) -> np.ndarray:
        """Cone-frame point(s) to the world frame (rotation by beta about the hinge)."""
        c, s = math.cos(self.tilt), math.sin(self.tilt)
        return np.asarray(p_cone, dtype=float) @ np.array([[c, s], [-s, c]])

    def to_cone(self, p_world: Any) -> np.ndarray:
        c, s = math.cos(self.tilt), math.sin(self.tilt)
        return np.asarray(p_world, dtype=float) @ np.array([[c, -s], [s, c]])

    def to_dict(self) -> dict[str, Any]:
        return {"opening": self.opening, "tilt": self.tilt}


def edge_angle(part: Part, edge: int) -> float:
    """:math:`\\alpha_i`: direction angle of edge ``i`` (first to second vertex), input frame."""
    d = part.edge(edge).direction
    return math.atan2(float(d[1]), float(d[0]))


def resting_orientation(part: Part, edge: int, palm: str, phi: float, beta: float) -> float:
    r""":math:`\theta` with edge ``edge`` flat on ``palm``, wrapped to :math:`(-\pi, \pi]`.

    .. math:: \theta_L(i) = \psi_L + \pi - \alpha_i, \qquad \theta_R(i) = \psi_R - \alpha_i
    """
    p, b = check_cone(phi, beta)
    psi_l, psi_r = palm_angles(p, b)
    a = edge_angle(part, edge)
    return wrap_angle(psi_l + math.pi - a if check_palm(palm) == "left" else psi_r - a)


@dataclass(frozen=True)
class ContactTriangle:
    """CG and the two contact points (world frame) of a two-palm pose (Fig. 3.1)."""

    cg: tuple[float, float]
    left: tuple[float, float]
    right: tuple[float, float]

    def to_dict(self) -> dict[str, Any]:
        return {"cg": list(self.cg), "left": list(self.left), "right": list(self.right)}


@dataclass(frozen=True)
class ContactPose:
    """The part in two-palm contact at orientation ``theta`` in the cone ``(opening, tilt)``.

    ``left_vertices``/``right_vertices`` are the hull vertex indices touching each palm (two of them
    when an edge lies flat: ``left_edge``/``right_edge``). ``vertices`` are the hull vertices in
    the world frame; ``height`` is the CG's height (the potential energy per unit weight). At
    :math:`\\phi = \\pi` the position along the floor is not determined by the model; the pose then
    puts the lowest vertex at the hinge.
    """

    theta: float
    opening: float
    tilt: float
    cg: tuple[float, float]
    vertices: np.ndarray
    left_vertices: tuple[int, ...]
    right_vertices: tuple[int, ...]
    left_edge: int | None
    right_edge: int | None

    @property
    def height(self) -> float:
        return self.cg[1]

    @property
    def triangle(self) -> ContactTriangle:
        return ContactTriangle(
            self.cg,
            tuple(float(x) for x in self.vertices[self.left_vertices[0]]),  # type: ignore[arg-type]
            tuple(float(x) for x in self.vertices[self.right_vertices[0]]),  # type: ignore[arg-type]
        )

    def to_dict(self) -> dict[str, Any]:
        return {
            "theta": self.theta,
            "opening": self.opening,
            "tilt": self.tilt,
            "cg": list(self.cg),
            "vertices": self.vertices.tolist(),
            "left_vertices": list(self.left_vertices),
            "right_vertices": list(self.right_vertices),
            "left_edge": self.left_edge,
            "right_edge": self.right_edge,
        }


def _rot(theta: float) -> np.ndarray:
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, -s], [s, c]])


def _edge_between(m: int, ks: tuple[int, ...]) -> int | None:
    """The hull edge joining two touching vertices (consecutive indices), else None."""
    if len(ks) < 2:
        return None
    s = set(ks)
    for i in range(m):
        if i in s and (i + 1) % m in s:
            return i
    return None


def contact_pose(part: Part, theta: float, phi: float, beta: float) -> ContactPose:
    r"""The pose of ``part`` at orientation ``theta`` touching both palms of the cone (phi, beta).

    .. math::

        \begin{pmatrix} n_L^T \\ n_R^T \end{pmatrix} c = \begin{pmatrix} s_L \\ s_R \end{pmatrix},
        \qquad s_P = \max_k \, -n_P \cdot R(\theta)(p_k - g)

    >>> from quasistatic.part import builtin_part
    >>> pose = contact_pose(builtin_part("square"), 0.0, math.pi / 2, math.pi / 4)
    >>> pose.left_edge, pose.right_edge, [round(x, 12) for x in pose.cg]
    (0, 1, [-0.5, 0.5])
    """
    p, b = check_cone(phi, beta)
    cone = ConeManipulator(p, b)
    r = (part.hull_vertices - part.cg) @ _rot(float(theta)).T
    n_l, n_r = cone.left_normal, cone.right_normal
    g_l, g_r = -(r @ n_l), -(r @ n_r)
    s_l, s_r = float(np.max(g_l)), float(np.max(g_r))
    if math.pi - p <= FLAT_TOL:
        low = int(np.argmax(g_l))
        c = -r[low]
    else:
        c = np.linalg.solve(np.array([n_l, n_r]), np.array([s_l, s_r]))
    tol = CONTACT_TOL * part.size
    m = len(r)
    left = tuple(int(k) for k in np.flatnonzero(g_l >= s_l - tol))
    right = tuple(int(k) for k in np.flatnonzero(g_r >= s_r - tol))
    return ContactPose(
        float(theta), p, b, (float(c[0]), float(c[1])), r + c, left, right,
        _edge_between(m, left), _edge_between(m, right),
    )

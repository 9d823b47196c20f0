r"""The paper's example: a three-fingered hand enveloping an axisymmetric object (Figs. 7 and 9).

The legible parameters of the enveloping-grasp paper (``001_aeebfb616ae6600d.txt``, Sec. 6) are
``l = 1.0 m``, ``d = 0.05 m``, ``R = 0.2 m``, ``Mg = -1 N``, friction angle
``alpha = pi/18`` and, for the tsuzumi, ``N = 40`` and ``r`` in {0.3, 0.2, 0.1} m. Everything
else (the layout of the fingers, the profile of the tsuzumi, the torque command) is illegible
and is reconstructed here; ``notes/forceflow.md`` gives each choice and why.

Frame (hand frame, metres)::

            palm (z = z_p = l/2)
     ===B0=================B1,B2===          z toward the palm
        |\                  /|                ^
        | \  link 1        / |                |
        |  (   object  )     |                +--> x     y: out of the page
         \  \___CG___/  /                     (the hand's axis is the z axis,
          `-- link 2 --'                       the origin the nominal CG)

* The object's axis of symmetry is the y axis through its centre of gravity ``cg`` (the CG is
  the centre of the symmetric object); rotations about that axis do not change any contact, so
  the min/max over the object's orientation (Theorem 1) is over that single configuration.
* Finger 0 (the thumb) moves in the plane y = 0 with its base B0 at (-b, 0, z_p); fingers 1 and
  2 move in the planes y = +d and y = -d with bases at (+b, +-d, z_p) (no swing degree of
  freedom, Sec. 4). ``b`` is the object's largest radius (the hand is pre-shaped to the object).
* Each finger has ``links`` straight links of length ``l`` (zero thickness), joint k at the
  proximal end of link k, closing torques positive. Assumption 6 (every link touches the
  object) fixes the configuration: link k is the tangent from its joint to the object's
  cross-section in the finger's plane (a circle of radius :math:`\rho(\eta)`,
  :math:`\eta = y_i - y_G`), with the object on the inner side; the configuration is outside
  :math:`U_G` when a tangent point falls beyond the link or a plane misses the object.
* A contact's outward normal is that of the surface of revolution,
  :math:`n \propto (\text{radial unit}, -\rho'(\eta))`; its polyhedral friction cone has
  ``edges`` edges on the circular cone of half-angle ``alpha`` about :math:`-n`.

>>> g = EnvelopingGrasp(sphere())
>>> hand = g.configure([0.0, 0.0, 0.0])
>>> hand.joints, len(hand.contacts)
((2, 2, 2), 6)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from quasistatic.errors import InputError
from quasistatic.numbers import real_array, real_number, whole_number
from quasistatic.part import COORDINATE_LIMIT

from .grasp import Contact, Hand, _cone3, _cross3, friction_cone

__all__ = [
    "PAPER",
    "TANGENT_TOL",
    "AxisymmetricObject",
    "EnvelopingGrasp",
    "sphere",
    "symbolic_normal",
    "tsuzumi",
]

#: The legible parameters of Sec. 6 of the paper (SI units).
PAPER = {
    "l": 1.0,
    "d": 0.05,
    "R": 0.2,
    "Mg": -1.0,
    "alpha": np.pi / 18,
    "N": 40,
}

#: A joint closer than TANGENT_TOL (relative to the cross-section radius) to the object's
#: cross-section has no well-defined tangent (the link would start inside the object).
TANGENT_TOL = 1e-9

#: Planes closer than this (relative to R) to the sphere's poles cut a vanishing circle; the
#: contact normal there is undefined, so those configurations are outside U_G.
POLE_TOL = 1e-6


def _positive(value: Any, name: str) -> float:
    """A length (m): finite, positive, within the project's coordinate range
    (``quasistatic.part.COORDINATE_LIMIT``), so that squares and products of lengths neither
    overflow nor underflow."""
    v = real_number(value, name, "a positive number (m)")
    if v <= 0:
        raise InputError(name, value, "a positive number (m)")
    if not 1.0 / COORDINATE_LIMIT <= v <= COORDINATE_LIMIT:
        raise InputError(name, value, f"a length between {1.0 / COORDINATE_LIMIT:g} and "
                                      f"{COORDINATE_LIMIT:g} m")
    return v


@dataclass(frozen=True)
class AxisymmetricObject:
    r"""A solid of revolution about the y axis through its CG: radius :math:`\rho(\eta)`.

    ``kind="sphere"``: :math:`\rho = \sqrt{R^2 - \eta^2}`, :math:`|\eta| < R`.
    ``kind="tsuzumi"``: :math:`\rho = r + (R - r)(\eta / h)^2`, :math:`|\eta| \le h` -- end
    radius ``R``, waist radius ``r`` (``r = R`` cylinder, ``r < R`` concave hourglass,
    ``r > R`` convex barrel), half-length ``h``.
    """

    kind: str
    R: float
    r: float
    half_length: float

    def __post_init__(self) -> None:
        if self.kind not in ("sphere", "tsuzumi"):
            raise InputError("object", self.kind, '"sphere" or "tsuzumi"')
        object.__setattr__(self, "R", _positive(self.R, "R"))
        object.__setattr__(self, "r", _positive(self.r, "r"))
        object.__setattr__(self, "half_length", _positive(self.half_length, "half_length"))

    @property
    def name(self) -> str:
        return self.kind

    @property
    def max_radius(self) -> float:
        return self.R if self.kind == "sphere" else max(self.R, self.r)

    @property
    def shape(self) -> str:
        if self.kind == "sphere":
            return "sphere"
        if np.isclose(self.r, self.R):
            return "cylinder"
        return "concave" if self.r < self.R else "convex"

    def profile(self, eta: float) -> tuple[float, float] | None:
        r""":math:`(\rho(\eta), \rho'(\eta))`, or ``None`` when the plane misses the object."""
        if self.kind == "sphere":
            if abs(eta) >= self.R * (1.0 - POLE_TOL):
                return None
            rho = float(np.sqrt(self.R**2 - eta**2))
            return rho, -eta / rho
        h = self.half_length
        if abs(eta) > h:
            return None
        k = (self.R - self.r) / h**2
        return self.r + k * eta**2, 2.0 * k * eta

    def to_dict(self) -> dict[str, Any]:
        return {"kind": self.kind, "R": self.R, "r": self.r, "half_length": self.half_length}


def sphere(R: float = PAPER["R"]) -> AxisymmetricObject:
    """The sphere of Fig. 7 (radius ``R``)."""
    return AxisymmetricObject("sphere", R, R, R)


def tsuzumi(R: float = PAPER["R"], r: float | None = None, half_length: float | None = None):
    """The tsuzumi of Fig. 9: end radius ``R``, waist ``r`` (default R), half-length (default R)."""
    R = _positive(R, "R")
    h = R if half_length is None else half_length
    return AxisymmetricObject("tsuzumi", R, R if r is None else r, h)


def symbolic_normal(obj: AxisymmetricObject):
    r"""The outward unit normal of ``obj``'s surface derived with sympy, lambdified.

    The surface is :math:`F(x, y, z) = \sqrt{(x - x_G)^2 + (z - z_G)^2} - \rho(y - y_G) = 0`,
    its outward normal :math:`\nabla F / \|\nabla F\|`. Returns ``f(p, cg) -> (3,)``; the
    contact normals of :meth:`EnvelopingGrasp.configure` use the closed form
    ``(radial, -rho')`` instead, and a test compares the two.
    """
    import sympy as sp

    x, y, z, xg, yg, zg = sp.symbols("x y z x_G y_G z_G", real=True)
    eta = y - yg
    if obj.kind == "sphere":
        rho = sp.sqrt(obj.R**2 - eta**2)
    else:
        rho = obj.r + (obj.R - obj.r) * (eta / obj.half_length) ** 2
    F = sp.sqrt((x - xg) ** 2 + (z - zg) ** 2) - rho
    grad = sp.Matrix([F.diff(v) for v in (x, y, z)])
    unit = grad / sp.sqrt(grad.dot(grad))
    f = sp.lambdify((x, y, z, xg, yg, zg), list(unit), "numpy")
    return lambda p, cg: np.array(f(*p, *cg), dtype=float)


def _tangent(P: np.ndarray, C: np.ndarray, rho: float) -> tuple[np.ndarray, float] | None:
    """Unit direction t and distance s of the tangent from P to circle (C, rho), circle on the
    left of t (the finger curls counterclockwise in its (u, v) plane)."""
    D = C - P
    delta = float(np.hypot(D[0], D[1]))
    if delta <= rho * (1.0 + TANGENT_TOL):
        return None
    beta = np.arcsin(rho / delta)
    phi = np.arctan2(D[1], D[0]) - beta
    return np.array([np.cos(phi), np.sin(phi)]), float(np.sqrt(delta**2 - rho**2))


@dataclass(frozen=True)
class FingerGeometry:
    """The planar chain of one finger at one CG: joints, link directions, contacts (u, v)."""

    joints: np.ndarray
    directions: np.ndarray
    contacts: np.ndarray
    distances: np.ndarray


@dataclass(frozen=True)
class EnvelopingGrasp:
    r"""The three-fingered hand of Sec. 6 enveloping ``obj`` under a constant torque command.

    Parameters
    ----------
    obj:
        The enveloped :class:`AxisymmetricObject`.
    link_length:
        ``l`` (m), every link.
    links:
        Links (= joints) per finger, ``n_i``.
    spacing:
        ``d`` (m): fingers 1 and 2 move in the planes ``y = +d`` and ``y = -d``.
    palm_height:
        ``z_p`` (m) of the palm above the origin (default ``l / 2``).
    base_offset:
        ``b`` (m): distance of the finger bases from the hand's axis (default: the object's
        largest radius).
    alpha:
        Friction angle (rad), :math:`\mu = \tan\alpha`.
    edges:
        ``L``, edges of each polyhedral friction cone.
    torques:
        The command, ``(3, links)`` (finger by finger, joint by joint) or flat; default
        ``1 N m`` per joint of fingers 1, 2 and ``2 N m`` per joint of the thumb, which opposes
        them both.
    weight:
        ``Mg`` (N) along z (negative: away from the palm).
    """

    obj: AxisymmetricObject
    link_length: float = PAPER["l"]
    links: int = 2
    spacing: float = PAPER["d"]
    palm_height: float | None = None
    base_offset: float | None = None
    alpha: float = PAPER["alpha"]
    edges: int = 8
    torques: Any = None
    weight: float = PAPER["Mg"]

    def __post_init__(self) -> None:
        if not isinstance(self.obj, AxisymmetricObject):
            raise InputError("object", self.obj, "an AxisymmetricObject (sphere or tsuzumi)")
        object.__setattr__(self, "link_length", _positive(self.link_length, "link_length"))
        object.__setattr__(self, "spacing", _positive(self.spacing, "spacing"))
        object.__setattr__(self, "links", whole_number(self.links, "links", 1))
        zp = self.link_length / 2 if self.palm_height is None else self.palm_height
        object.__setattr__(self, "palm_height", _positive(zp, "palm_height"))
        b = self.obj.max_radius if self.base_offset is None else self.base_offset
        object.__setattr__(self, "base_offset", _positive(b, "base_offset"))
        if not np.isfinite(self.weight):
            raise InputError("weight", self.weight, "a finite Mg (N)")
        # validate the cone parameters once
        friction_cone([0.0, 0.0, 1.0], alpha=self.alpha, edges=self.edges)
        n = self.links
        if self.torques is None:
            tau = np.array([[2.0] * n, [1.0] * n, [1.0] * n])
        else:
            tau = real_array(self.torques, "torques", f"{3 * n} joint torques",
                             COORDINATE_LIMIT)
        if tau.size != 3 * n or not np.all(np.isfinite(tau)):
            raise InputError("torques", self.torques, f"{3 * n} finite joint torques (3 x {n})")
        object.__setattr__(self, "torques", tau.reshape(-1))

    # ------------------------------------------------------------------ layout
    @property
    def _base(self) -> float:
        """``b`` as resolved in ``__post_init__`` (never None there after)."""
        return float(self.base_offset)  # type: ignore[arg-type]

    @property
    def fingers(self) -> tuple[tuple[float, int], ...]:
        """``(y_i, sigma_i)`` per finger: its plane and closing sense (+1: toward +x)."""
        return ((0.0, 1), (self.spacing, -1), (-self.spacing, -1))

    def finger_geometry(self, finger: int, cg: Any) -> FingerGeometry | None:
        """The finger's chain in its (u, v) = (sigma x, z) plane, or None outside U_G."""
        y_i, sigma = self.fingers[finger]
        c = np.asarray(cg, dtype=float)
        prof = self.obj.profile(y_i - c[1])
        if prof is None:
            return None
        rho = prof[0]
        C = np.array([sigma * c[0], c[2]])
        P = np.array([-self._base, self.palm_height])
        joints, dirs, pts, dist = [], [], [], []
        for _ in range(self.links):
            tan = _tangent(P, C, rho)
            if tan is None or tan[1] > self.link_length:
                return None
            t, s = tan
            joints.append(P)
            dirs.append(t)
            pts.append(P + s * t)
            dist.append(s)
            P = P + self.link_length * t
        return FingerGeometry(np.array(joints), np.array(dirs), np.array(pts), np.array(dist))

    def configure(self, cg: Any) -> Hand | None:
        """The hand (contacts, cones, Jacobians) with every link touching, or None outside U_G."""
        c = np.asarray(cg, dtype=float).reshape(-1)
        if c.shape != (3,) or not np.all(np.isfinite(c)):
            raise InputError("cg", cg, "a finite point (x, y, z)")
        contacts = []
        for i, (y_i, sigma) in enumerate(self.fingers):
            geo = self.finger_geometry(i, c)
            if geo is None:
                return None
            prof = self.obj.profile(y_i - c[1])
            assert prof is not None  # finger_geometry returned a chain, so the plane cuts it
            rho, drho = prof
            def to3(uv: np.ndarray, sigma: int = sigma, y_i: float = y_i) -> np.ndarray:
                return np.array([sigma * uv[0], y_i, uv[1]])

            q3 = np.array([to3(q) for q in geo.joints])
            axes = np.tile([0.0, -float(sigma), 0.0], (self.links, 1))
            C3 = np.array([c[0], y_i, c[2]])
            for k in range(self.links):
                p3 = to3(geo.contacts[k])
                radial = (p3 - C3) / rho
                n_out = radial - drho * np.array([0.0, 1.0, 0.0])
                n_out /= np.linalg.norm(n_out)
                t3 = np.array([sigma * geo.directions[k][0], 0.0, geo.directions[k][1]])
                # t3 is a unit tangent of the surface (the link is tangent to the section)
                V = _cone3(-n_out, t3, self.alpha, self.edges)
                J = np.zeros((3, self.links))
                for q in range(k + 1):
                    J[:, q] = _cross3(axes[q], p3 - q3[q])
                contacts.append(Contact.trusted(i, p3, V, J, f"finger {i} link {k}"))
        return Hand((self.links,) * 3, tuple(contacts))

    def _profile_batch(self, eta: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Vectorized :meth:`AxisymmetricObject.profile`: (valid, rho, rho')."""
        o = self.obj
        if o.kind == "sphere":
            valid = np.abs(eta) < o.R * (1.0 - POLE_TOL)
            rho = np.sqrt(np.where(valid, o.R**2 - eta**2, 1.0))
            return valid, rho, -eta / rho
        k = (o.R - o.r) / o.half_length**2
        return np.abs(eta) <= o.half_length, o.r + k * eta**2, 2.0 * k * eta

    def configure_batch(self, cgs: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        r""":meth:`configure` for many CGs at once, as stacked matrices.

        Returns ``(ok, A, W)``: ``ok`` (P,) whether the CG is in :math:`U_G`; ``A`` (P, 3n, N)
        the torque maps :math:`J^\top V` and ``W`` (P, 6, N) the wrench maps about each CG,
        with the row and column order of :meth:`configure` (garbage where not ``ok``).
        """
        c = np.asarray(cgs, dtype=float).reshape(-1, 3)
        if not np.all(np.isfinite(c)):
            raise InputError("cg", "non-finite", "finite points (x, y, z)")
        P, n, L = len(c), self.links, self.edges
        N = 3 * n * L
        A = np.zeros((P, 3 * n, N))
        W = np.zeros((P, 6, N))
        ok = np.ones(P, dtype=bool)
        th = 2.0 * np.pi * np.arange(L) / L
        ca, sa = np.cos(self.alpha), np.sin(self.alpha)
        col = 0
        for i, (y_i, sigma) in enumerate(self.fingers):
            valid, rho, drho = self._profile_batch(y_i - c[:, 1])
            C = np.stack([sigma * c[:, 0], c[:, 2]], axis=1)
            Pj = np.tile([-self._base, self.palm_height], (P, 1))
            joints3, contacts3, dirs = [], [], []
            for _ in range(n):
                D = C - Pj
                delta = np.hypot(D[:, 0], D[:, 1])
                valid &= delta > rho * (1.0 + TANGENT_TOL)
                ratio = np.clip(rho / np.where(delta > 0, delta, 1.0), -1.0, 1.0)
                phi = np.arctan2(D[:, 1], D[:, 0]) - np.arcsin(ratio)
                t = np.stack([np.cos(phi), np.sin(phi)], axis=1)
                dist = np.sqrt(np.maximum(delta**2 - rho**2, 0.0))
                valid &= dist <= self.link_length
                pt = Pj + dist[:, None] * t
                joints3.append(np.stack([sigma * Pj[:, 0], np.full(P, y_i), Pj[:, 1]], axis=1))
                contacts3.append(np.stack([sigma * pt[:, 0], np.full(P, y_i), pt[:, 1]], axis=1))
                dirs.append(np.stack([sigma * t[:, 0], np.zeros(P), t[:, 1]], axis=1))
                Pj = Pj + self.link_length * t
            ok &= valid
            axis = np.array([0.0, -float(sigma), 0.0])
            C3 = np.stack([c[:, 0], np.full(P, y_i), c[:, 2]], axis=1)
            for k in range(n):
                p3 = contacts3[k]
                n_out = (p3 - C3) / rho[:, None]
                n_out[:, 1] -= drho
                with np.errstate(invalid="ignore", divide="ignore"):  # rows outside U_G (masked)
                    n_out /= np.linalg.norm(n_out, axis=1, keepdims=True)
                n_in, t1 = -n_out, dirs[k]
                t2 = np.cross(n_in, t1)
                V = ca * n_in[:, :, None] + sa * (
                    np.cos(th) * t1[:, :, None] + np.sin(th) * t2[:, :, None]
                )  # P x 3 x L
                cols = slice(col, col + L)
                for q in range(k + 1):
                    Jq = np.cross(axis[None, :], p3 - joints3[q])  # P x 3
                    A[:, i * n + q, cols] = np.einsum("pd,pdl->pl", Jq, V)
                W[:, :3, cols] = V
                W[:, 3:, cols] = np.cross((p3 - c)[:, :, None], V, axis=1)
                col += L
        return ok, A, W

    def configurations(self, cg: Any) -> list[Hand]:
        """The configurations at ``cg`` over the object's orientations (one: axisymmetric)."""
        h = self.configure(cg)
        return [] if h is None else [h]

    @property
    def gravity(self) -> np.ndarray:
        return np.array([0.0, 0.0, float(self.weight)])

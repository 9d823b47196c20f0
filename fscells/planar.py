r"""Planar contact systems built from geometry: fixed surfaces, revolute links, a polygonal object.

The object is a :class:`quasistatic.part.Part` whose vertices are given **in world coordinates
at the current configuration**, with its weight ``weight`` acting at ``part.cg`` along -y. The
manipulator is a set of serial :class:`RevoluteChain` s; chain joint :math:`k` sits at
:math:`p_k` and link :math:`k` points along the absolute angle
:math:`\phi_k = \theta_1 + \dots + \theta_k` (counterclockwise from +x)::

        p_1 = base --(link 1, L_1)--> p_2 --(link 2, L_2)--> ... --> tip of link k

Three kinds of contact (a point contact each, frame from the geometry):

* :class:`SurfaceContact` -- an object vertex on a fixed straight surface (a palm or a floor);
  ``n`` = the surface normal (into the object), :math:`j = 0`;
* :class:`TipContact` -- the tip of a link on an object edge; ``n`` = the edge's inward normal;
* :class:`LinkEdgeContact` -- an object vertex on the side of a link; ``n`` = the link's normal on
  the object's side (the side of the object's CG).

Every contact uses the project's tangent :math:`t = (n_y, -n_x)` (``quasistatic.wrench``): for a
palm under the object, :math:`n = +y`, :math:`t = +x`. (The FS-cell paper's eq. (41) uses the
opposite tangent :math:`(-n_y, n_x)`; only the sign of :math:`c_t` and of the sliding direction's
component differ, not :math:`W_{A\mu}`.)

Wrenches take their moment about the world origin (:mod:`fscells.system`); the Jacobian row of a
manipulator point :math:`p` on link :math:`k` is, for each joint :math:`j \le k` of its chain,

.. math::  j_{n}[j] = n \cdot \big(\hat z \times (p - p_j)\big), \qquad
           \hat z \times r = (-r_y, r_x),

and zero for joints of other chains or beyond link :math:`k`. With link weights :math:`w_k`
(at the link midpoints :math:`m_k`), :math:`g_{man}[j] = \sum_{k \ge j} w_k (m_k - p_j)_x`, the
effort joint :math:`j` needs to hold the chain up (eq. (7): :math:`J^T c = \tau - g_{man}`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from quasistatic.errors import InputError
from quasistatic.numbers import is_integer
from quasistatic.part import GEOMETRY_TOL, Part
from quasistatic.wrench import tangent_of

from .system import Contact, ContactSystem, Joint

__all__ = [
    "RevoluteChain",
    "SurfaceContact",
    "TipContact",
    "LinkEdgeContact",
    "planar_system",
    "CONTACT_GEOMETRY_TOL",
]

#: Relative tolerance (times the scene's size) for "this point lies on that line/segment" when
#: checking that a configuration is in the contact-formation cell. Geometry typed with ~12
#: significant digits or computed by trigonometry meets 1e-9; a real gap is far larger.
CONTACT_GEOMETRY_TOL = GEOMETRY_TOL


def _perp(r: np.ndarray) -> np.ndarray:
    """:math:`\\hat z \\times r = (-r_y, r_x)`."""
    return np.array([-r[1], r[0]])


def _tangent(n: np.ndarray) -> np.ndarray:
    """The project's tangent ``t = (n_y, -n_x)`` (:func:`quasistatic.wrench.tangent_of`)."""
    return tangent_of(n) + 0.0  # + 0.0: no negative zeros in reports


@dataclass(frozen=True)
class RevoluteChain:
    """A serial chain of revolute links.

    Parameters
    ----------
    joints:
        Joint names, one per link (joint k drives link k and everything after it).
    base:
        World position of joint 1.
    angles:
        Joint angles :math:`\\theta_k` (rad); :math:`\\theta_1` from +x, the others relative.
    lengths:
        Link lengths :math:`L_k > 0`.
    weights:
        Link weights (at the link midpoints), default 0 (g_man = 0).
    """

    joints: tuple[str, ...]
    base: tuple[float, float]
    angles: tuple[float, ...]
    lengths: tuple[float, ...]
    weights: tuple[float, ...] | None = None

    def __post_init__(self) -> None:
        k = len(self.joints)
        if k == 0:
            raise InputError("chain.joints", self.joints, "at least one joint name")
        b = np.asarray(self.base, dtype=float)
        if b.shape != (2,) or not np.all(np.isfinite(b)):
            raise InputError("chain.base", self.base, "a finite point [x, y]")
        for key in ("angles", "lengths", "weights"):
            v = getattr(self, key)
            if v is None:
                continue
            a = np.asarray(v, dtype=float).reshape(-1)
            if a.shape != (k,) or not np.all(np.isfinite(a)):
                raise InputError(f"chain.{key}", v, f"{k} finite numbers (one per joint)")
            if key == "lengths" and np.any(a <= 0):
                raise InputError("chain.lengths", v, "link lengths > 0")
            object.__setattr__(self, key, tuple(a.tolist()))
        object.__setattr__(self, "joints", tuple(self.joints))
        object.__setattr__(self, "base", tuple(b.tolist()))

    def joint_positions(self) -> np.ndarray:
        """``(k+1, 2)``: joint 1 .. k positions, then the tip of the last link."""
        pts = [np.asarray(self.base, dtype=float)]
        phi = 0.0
        for th, L in zip(self.angles, self.lengths, strict=True):
            phi += th
            pts.append(pts[-1] + L * np.array([np.cos(phi), np.sin(phi)]))
        return np.array(pts)

    def link_angle(self, link: int) -> float:
        """Absolute angle :math:`\\phi_k` of link ``link`` (0-based)."""
        return float(np.sum(self.angles[: link + 1]))

    def point_jacobian(self, link: int, point: np.ndarray, direction: np.ndarray) -> np.ndarray:
        """Row :math:`d \\cdot (\\hat z \\times (p - p_j))` for the chain's joints (0 past link)."""
        pos = self.joint_positions()
        row = np.zeros(len(self.joints))
        for j in range(link + 1):
            row[j] = float(direction @ _perp(point - pos[j]))
        return row

    def gravity_efforts(self) -> np.ndarray:
        """:math:`g_{man}` of this chain (weights along -y at the link midpoints)."""
        if self.weights is None:
            return np.zeros(len(self.joints))
        pos = self.joint_positions()
        mids = 0.5 * (pos[:-1] + pos[1:])
        out = np.zeros(len(self.joints))
        for j in range(len(self.joints)):
            for k in range(j, len(self.joints)):
                out[j] += self.weights[k] * (mids[k] - pos[j])[0]
        return out


@dataclass(frozen=True)
class SurfaceContact:
    """Object vertex ``vertex`` (input index) on the fixed line through ``point`` with unit
    ``normal`` pointing into the object."""

    name: str
    vertex: int
    point: tuple[float, float]
    normal: tuple[float, float]
    mu: float
    interaction: str = "sliding"
    sliding: tuple[float, ...] | None = None


@dataclass(frozen=True)
class TipContact:
    """The tip of link ``link`` (0-based) of chain ``chain`` on object edge ``edge``."""

    name: str
    chain: int
    link: int
    edge: int
    mu: float
    interaction: str = "sliding"
    sliding: tuple[float, ...] | None = None


@dataclass(frozen=True)
class LinkEdgeContact:
    """Object vertex ``vertex`` on the side of link ``link`` (0-based) of chain ``chain``."""

    name: str
    chain: int
    link: int
    vertex: int
    mu: float
    interaction: str = "sliding"
    sliding: tuple[float, ...] | None = None


PlanarContact = SurfaceContact | TipContact | LinkEdgeContact


def _unit2(v: Any, field_name: str) -> np.ndarray:
    a = np.asarray(v, dtype=float)
    if a.shape != (2,) or not np.all(np.isfinite(a)) or np.hypot(*a) == 0:
        raise InputError(field_name, v, "a finite non-zero 2-vector")
    return a / np.hypot(*a)


def _vertex(part: Part, k: Any, field_name: str) -> np.ndarray:
    if (not is_integer(k)
            or not 0 <= k < len(part.vertices)):
        raise InputError(field_name, k, f"a vertex index 0..{len(part.vertices) - 1}")
    return np.asarray(part.vertices[int(k)], dtype=float)


def _chain(chains: Sequence[RevoluteChain], k: Any, link: Any, where: str) -> RevoluteChain:
    if not is_integer(k) or not 0 <= k < len(chains):
        raise InputError(f"{where}.chain", k, f"a chain index 0..{len(chains) - 1}")
    ch = chains[int(k)]
    if (not is_integer(link)
            or not 0 <= link < len(ch.joints)):
        raise InputError(f"{where}.link", link, f"a link index 0..{len(ch.joints) - 1}")
    return ch


def planar_system(
    part: Part,
    weight: float,
    chains: Sequence[RevoluteChain],
    contacts: Sequence[PlanarContact],
    joints: Sequence[Joint],
) -> ContactSystem:
    r"""Build the planar :class:`~fscells.system.ContactSystem` of a geometric configuration.

    Arguments
    ---------
    part:
        The object, vertices in world coordinates at the current configuration.
    weight:
        :math:`mg \ge 0` along -y at ``part.cg``: :math:`g_{obj} = (0, -mg, -mg\,c_x)`.
    chains, contacts:
        The manipulator and the contacts (see the module docstring), in report order.
    joints:
        One :class:`~fscells.system.Joint` per chain joint, by name (control mode and planned
        velocity or effort); the system's joint order is the chains' joint order.

    Raises InputError when a contact point is not on its feature (the configuration is not in
    the contact-formation cell), for unknown joint names, and for bad indices.
    """
    w = float(weight)
    if not np.isfinite(w) or w < 0:
        raise InputError("weight", weight, "a weight mg >= 0")
    names = [n for ch in chains for n in ch.joints]
    if len(set(names)) != len(names):
        raise InputError("chains.joints", names, "unique joint names")
    by_name = {}
    for j in joints:
        if j.name not in names:
            raise InputError("joints", j.name, f"a chain joint name, one of {names}")
        by_name[j.name] = j
    missing = [n for n in names if n not in by_name]
    if missing:
        raise InputError("joints", missing, "a Joint (mode, velocity/effort) for every chain joint")
    offsets = np.cumsum([0] + [len(ch.joints) for ch in chains])
    scale = max(float(np.max(np.ptp(part.vertices, axis=0))), 1.0)
    for ch in chains:
        scale = max(scale, float(np.max(np.abs(ch.joint_positions()))))
    tol = CONTACT_GEOMETRY_TOL * scale
    nj = len(names)
    built, Jn, Jt = [], [], []
    cg = np.asarray(part.cg, dtype=float)
    for spec in contacts:
        where = f"contacts[{spec.name}]"
        row = np.zeros(nj)
        if isinstance(spec, SurfaceContact):
            p = _vertex(part, spec.vertex, f"{where}.vertex")
            n = _unit2(spec.normal, f"{where}.normal")
            s0 = np.asarray(spec.point, dtype=float)
            if abs(float(n @ (p - s0))) > tol:
                raise InputError(f"{where}.vertex", p.tolist(), "a vertex on the surface line")
            jn, jt = row, row.copy()
        elif isinstance(spec, TipContact):
            ch = _chain(chains, spec.chain, spec.link, where)
            p = ch.joint_positions()[spec.link + 1]
            try:
                e = part.edge(spec.edge)
            except (InputError, IndexError, TypeError):
                raise InputError(f"{where}.edge", spec.edge,
                                 f"an edge index 0..{len(part.edges) - 1}") from None
            n = np.asarray(e.inward_normal, dtype=float)
            a, b = np.asarray(e.start, dtype=float), np.asarray(e.end, dtype=float)
            s = float((p - a) @ (b - a)) / float((b - a) @ (b - a))
            if abs(float(n @ (p - a))) > tol or not -tol <= s * e.length <= e.length + tol:
                raise InputError(f"{where}.tip", p.tolist(), f"a point on edge {spec.edge}")
            off = offsets[spec.chain]
            jn, jt = row, row.copy()
            k = len(ch.joints)
            jn[off:off + k] = ch.point_jacobian(spec.link, p, n)
            jt[off:off + k] = ch.point_jacobian(spec.link, p, _tangent(n))
        elif isinstance(spec, LinkEdgeContact):
            ch = _chain(chains, spec.chain, spec.link, where)
            p = _vertex(part, spec.vertex, f"{where}.vertex")
            pos = ch.joint_positions()
            a, b = pos[spec.link], pos[spec.link + 1]
            u = (b - a) / np.linalg.norm(b - a)
            nrm = _perp(u)
            if abs(float(nrm @ (p - a))) > tol or not -tol <= float(u @ (p - a)) <= (
                    float(np.linalg.norm(b - a)) + tol):
                raise InputError(f"{where}.vertex", p.tolist(), f"a vertex on link {spec.link}")
            side = float(nrm @ (cg - p))
            if abs(side) <= tol:
                raise InputError(f"{where}.vertex", p.tolist(),
                                 "the object's CG off the link's line (side of the object)")
            n = nrm if side > 0 else -nrm
            off = offsets[spec.chain]
            jn, jt = row, row.copy()
            k = len(ch.joints)
            jn[off:off + k] = ch.point_jacobian(spec.link, p, n)
            jt[off:off + k] = ch.point_jacobian(spec.link, p, _tangent(n))
        else:
            raise InputError("contacts", type(spec).__name__,
                             "SurfaceContact, TipContact or LinkEdgeContact")
        t = _tangent(n)
        built.append(Contact(spec.name, spec.mu, spec.interaction, tuple(p.tolist()),
                             tuple(n.tolist()), tuple(t.tolist()), None, spec.sliding))
        Jn.append(jn)
        Jt.append(jt)
    if not built:
        raise InputError("contacts", [], "at least one contact")
    g_man = np.concatenate([ch.gravity_efforts() for ch in chains]) if chains else np.zeros(0)
    g_obj = np.array([0.0, -w, -w * cg[0]])
    return ContactSystem(
        2,
        tuple(built),
        tuple(by_name[n] for n in names),
        J_n=np.array(Jn).reshape(len(built), nj),
        J_t=np.array(Jt).reshape(len(built), nj),
        g_obj=g_obj,
        g_man=g_man,
    )

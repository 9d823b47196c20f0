r"""Reuleaux center-of-rotation enumeration (Sec. 2.3.1, Figs. 2.7-2.8 of the thesis).

A planar rigid motion is a *center of rotation* :math:`r` with a *sense* :math:`s = \pm 1`
(+1 counterclockwise), or a translation (a center at infinity). A point :math:`p` of the part
then moves with velocity

.. math::

    v(p) = s\,\hat z \times (p - r) = s\,\bigl(-(p - r)_y,\; (p - r)_x\bigr)
    \qquad\text{(rotation)},\qquad v(p) = u \quad\text{(translation along } u).

Contact i (point :math:`p_i`, unit *inward* normal :math:`n_i`, pointing into the part, away from
the obstacle; tangent :math:`t_i = (n_{i,y}, -n_{i,x})`, so that :math:`(t_i, n_i)` is
right-handed) is kinematically admissible iff :math:`v(p_i)\cdot n_i \ge 0` (no penetration); its
*mode* is

==========  =============================================================================
``b``       break: :math:`v\cdot n_i > 0`
``l``       slide left: :math:`v\cdot n_i = 0,\; v\cdot t_i < 0` (the part's contact point moves
            along :math:`-t_i`)
``r``       slide right: :math:`v\cdot n_i = 0,\; v\cdot t_i > 0` (moves along :math:`+t_i`)
``f``       fixed: :math:`v(p_i) = 0`
==========  =============================================================================

**Left and right.** For a part resting on a palm below it (:math:`n = +y`) the tangent is
:math:`t = +x`: "left" and "right" are as seen in the usual drawing, the palm horizontal below the
part. For an edge ``a -> b`` of a counterclockwise part resting on a palm, :math:`t` is the edge's
direction from its first vertex to its second, so ``l`` = towards the first vertex::

        a (first) ----- edge ----> b (second)      t = edge direction
      l <==                           ==> r
    ===================================== palm

For a rotation, :math:`v(p_i)\cdot n_i = s\,(p_i - r)\times n_i`: a center left of the normal line
(seen along :math:`n_i`) admits only :math:`s = +1`, one right of it only :math:`s = -1`, a
center on the line makes the contact slide (or stay fixed at :math:`p_i`), exactly Fig. 2.7.

The classes
-----------
The *motion classes* are the faces of the arrangement of the contact-normal lines (the contact
points split their lines), each with every admissible sense, plus the translations (the
directions :math:`u` on the circle split at :math:`\pm t_i`) and "no motion" (all ``f``).
Inside one face every contact's mode is constant, so a class is identified by its motion string and
its sense; conversely the string and the sense determine the face (a convex set). Two contacts on
one edge give 12 classes with the 10 distinct strings
``bb fb bf lb bl rb br ff ll rr`` (``bb`` occurs three times: centers left of both contacts with
ccw sense, right of both with cw sense, and translations away from the edge).

Contact-force cone (end of Sec. 2.3.1)
--------------------------------------
For a class, the friction force opposes the sliding: ``l`` contributes the cone edge
:math:`n + \mu t`, ``r`` contributes :math:`n - \mu t`, ``f`` both edges, ``b`` nothing
(:func:`contact_force_cone`). Configuration-space wrenches are those of :mod:`quasistatic.wrench`
(CG origin, rho unit of length). Feasibility under an applied force: :mod:`quasistatic.motions`.

>>> contacts = [PointContact.create([0, 0], [0, 1]), PointContact.create([1, 0], [0, 1])]
>>> sorted({c.modes for c in enumerate_motion_classes(contacts)})
['bb', 'bf', 'bl', 'br', 'fb', 'ff', 'lb', 'll', 'rb', 'rr']
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .errors import InputError
from .wrench import friction_cone_edges, normal_wrench, tangent_wrench

__all__ = [
    "KIN_TOL",
    "PointContact",
    "MotionClass",
    "enumerate_motion_classes",
    "contact_modes",
    "contact_force_cone",
    "class_twist_constraints",
]

#: Relative tolerance of the kinematic sign tests (a contact's normal or tangential speed counts
#: as zero below KIN_TOL times the problem's length scale). Representative centers are built from
#: a few arithmetic operations on the contact data, so their round-off is ~1e-15 of the scale;
#: 1e-9 matches the part model's GEOMETRY_TOL.
KIN_TOL = 1e-9

#: Two contact normals with |n_i x n_j| below this are parallel (their lines meet at infinity).
#: The normals are unit vectors, so |n_i x n_j| is the sine of their angle; 1e-12 is ~1e4 ulp,
#: below which the intersection point is round-off (same reasoning as cone.PARALLEL_TOL).
PARALLEL_NORMALS_TOL = 1e-12

_MODES = "blrf"


@dataclass(frozen=True)
class PointContact:
    """A point contact: ``point`` (input frame) and unit ``normal`` pointing into the part."""

    point: np.ndarray
    normal: np.ndarray

    @classmethod
    def create(cls, point: Any, normal: Any) -> PointContact:
        try:
            p = np.asarray(point, dtype=float)
        except (TypeError, ValueError) as err:
            raise InputError("contact.point", point, "a finite point [x, y]") from err
        try:
            n = np.asarray(normal, dtype=float)
        except (TypeError, ValueError) as err:
            raise InputError("contact.normal", normal,
                             "a finite non-zero direction [x, y]") from err
        if p.shape != (2,) or not np.all(np.isfinite(p)):
            raise InputError("contact.point", point, "a finite point [x, y]")
        if n.shape != (2,) or not np.all(np.isfinite(n)) or float(np.hypot(*n)) == 0.0:
            raise InputError("contact.normal", normal, "a finite non-zero direction [x, y]")
        n = n / float(np.hypot(*n))
        p.setflags(write=False)
        n.setflags(write=False)
        return cls(p, n)

    @property
    def tangent(self) -> np.ndarray:
        """:math:`t = (n_y, -n_x)`; sliding along +t is ``r``, along -t is ``l``."""
        return np.array([self.normal[1], -self.normal[0]])


@dataclass(frozen=True)
class MotionClass:
    """One kinematically admissible motion class.

    Attributes
    ----------
    modes:
        One letter per contact (``b``, ``l``, ``r``, ``f``).
    sense:
        +1 counterclockwise, -1 clockwise, 0 for a translation or no motion.
    kind:
        ``"stick"`` (no motion), ``"translation"`` (centers at infinity), or the dimension of the
        face of centers: ``"point"`` (an intersection point or a contact point), ``"line"`` (a
        segment or ray of a contact-normal line), ``"cell"`` (a 2-D region).
    center:
        A representative center of rotation (input frame); ``None`` for translations and sticking.
    direction:
        A representative unit translation direction; ``None`` otherwise.
    """

    modes: str
    sense: int
    kind: str
    center: np.ndarray | None
    direction: np.ndarray | None

    @property
    def key(self) -> tuple[str, int]:
        return (self.modes, self.sense)

    @property
    def is_rotation(self) -> bool:
        return self.kind in ("point", "line", "cell")

    def to_dict(self) -> dict[str, Any]:
        return {
            "modes": self.modes,
            "sense": {1: "ccw", -1: "cw", 0: None}[self.sense],
            "kind": self.kind,
            "center": None if self.center is None else self.center.tolist(),
            "direction": None if self.direction is None else self.direction.tolist(),
        }


def _as_contacts(contacts: Sequence[Any]) -> list[PointContact]:
    if contacts is None or isinstance(contacts, (str, bytes)):
        raise InputError("contacts", contacts, "a sequence of point contacts")
    out = []
    for c in contacts:
        if isinstance(c, PointContact):
            out.append(c)
        else:
            try:
                p, n = c
            except (TypeError, ValueError) as err:
                raise InputError("contacts", c, "PointContact or a (point, normal) pair") from err
            out.append(PointContact.create(p, n))
    if not out:
        raise InputError("contacts", [], "at least one point contact")
    return out


def _scale(contacts: Sequence[PointContact]) -> float:
    """A length scale of the contacts: their spread, or the distance from the origin for one."""
    pts = np.array([c.point for c in contacts])
    span = float(np.max(np.ptp(pts, axis=0)))
    return span if span > 0.0 else max(1.0, float(np.max(np.abs(pts))))


def _velocity(p: np.ndarray, center: np.ndarray | None, sense: int, direction: np.ndarray | None):
    if center is None:
        return np.asarray(direction, dtype=float)
    d = p - center
    return sense * np.array([-d[1], d[0]])


def contact_modes(
    contacts: Sequence[Any],
    center: Any = None,
    sense: int = 1,
    direction: Any = None,
) -> str | None:
    r"""Motion string of a rotation (``center``, ``sense``) or translation (``direction``).

    Returns ``None`` when some contact would penetrate (the motion is kinematically inadmissible).

    >>> cs = [([0, 0], [0, 1]), ([2, 0], [0, 1])]
    >>> contact_modes(cs, center=[0, 0], sense=1), contact_modes(cs, center=[2, 5], sense=-1)
    ('fb', 'bl')
    >>> contact_modes(cs, direction=[-1, 0]), contact_modes(cs, center=[1, 0], sense=1) is None
    ('ll', True)
    """
    cs = _as_contacts(contacts)
    if center is None and direction is None:
        return "f" * len(cs)
    c = None if center is None else np.asarray(center, dtype=float)
    u = None if direction is None else np.asarray(direction, dtype=float)
    if u is not None:
        u = u / float(np.hypot(*u))
    scale = _scale(cs)
    letters = []
    for k in cs:
        v = _velocity(k.point, c, int(sense), u)
        # speeds scale with the lever arm |p - r| of a rotation (omega = 1), with |u| = 1 otherwise
        tol = KIN_TOL if c is None else KIN_TOL * (scale + float(np.hypot(*(k.point - c))))
        vn = float(v @ k.normal)
        vt = float(v @ k.tangent)
        if vn < -tol:
            return None
        if vn > tol:
            letters.append("b")
        elif vt < -tol:
            letters.append("l")
        elif vt > tol:
            letters.append("r")
        else:
            letters.append("f")
    return "".join(letters)


def _line_groups(cs: list[PointContact], tol: float) -> list[tuple[np.ndarray, np.ndarray]]:
    """Distinct contact-normal lines as (point, unit direction); coincident lines merged."""
    lines: list[tuple[np.ndarray, np.ndarray]] = []
    for c in cs:
        dup = False
        for p0, d0 in lines:
            cross = abs(float(d0[0] * c.normal[1] - d0[1] * c.normal[0]))
            off = abs(float((c.point - p0)[0] * d0[1] - (c.point - p0)[1] * d0[0]))
            if cross < PARALLEL_NORMALS_TOL and off <= tol:
                dup = True
                break
        if not dup:
            lines.append((c.point.copy(), c.normal.copy()))
    return lines


def _dist_to_line(q: np.ndarray, p0: np.ndarray, d0: np.ndarray) -> float:
    w = q - p0
    return abs(float(w[0] * d0[1] - w[1] * d0[0]))


def enumerate_motion_classes(contacts: Sequence[Any]) -> tuple[MotionClass, ...]:
    """Every kinematically admissible motion class of the contacts (see the module docstring).

    Order: no motion first, then rotation classes (points, lines, cells), then translations.
    Each ``(modes, sense)`` appears once.

    Parameters
    ----------
    contacts:
        :class:`PointContact` objects or ``(point, inward normal)`` pairs, input frame.
    """
    cs = _as_contacts(contacts)
    k = len(cs)
    scale = _scale(cs)
    tol = KIN_TOL * scale
    found: dict[tuple[str, int], MotionClass] = {}
    found[("f" * k, 0)] = MotionClass("f" * k, 0, "stick", None, None)

    lines = _line_groups(cs, tol)
    # ---- vertices: contact points and intersections of non-parallel lines
    verts: list[np.ndarray] = [c.point.copy() for c in cs]
    for i in range(len(lines)):
        for j in range(i + 1, len(lines)):
            (pi, di), (pj, dj) = lines[i], lines[j]
            den = float(di[0] * dj[1] - di[1] * dj[0])
            if abs(den) < PARALLEL_NORMALS_TOL:
                continue
            w = pj - pi
            lam = float(w[0] * dj[1] - w[1] * dj[0]) / den
            verts.append(pi + lam * di)
    uniq: list[np.ndarray] = []
    for v in verts:
        if not any(float(np.hypot(*(v - u))) <= tol for u in uniq):
            uniq.append(v)
    reps: list[tuple[np.ndarray, str]] = [(v, "point") for v in uniq]

    # ---- edges of the arrangement (segments and rays), and points just off them (cells)
    extent = scale + max(float(np.hypot(*(v - uniq[0]))) for v in uniq)
    for idx, (p0, d0) in enumerate(lines):
        lams = sorted({round(float((v - p0) @ d0) / tol) * tol
                       for v in uniq if _dist_to_line(v, p0, d0) <= tol})
        params = [lams[0] - extent]
        params += [0.5 * (a + b) for a, b in zip(lams[:-1], lams[1:], strict=True)]
        params.append(lams[-1] + extent)
        others = [ln for j, ln in enumerate(lines) if j != idx]
        normal_dir = np.array([-d0[1], d0[0]])
        for lam in params:
            q = p0 + lam * d0
            reps.append((q, "line"))
            gaps = [_dist_to_line(q, pj, dj) for pj, dj in others]
            gaps = [g for g in gaps if g > tol]
            eps = 0.5 * min(gaps) if gaps else extent
            reps.append((q + eps * normal_dir, "cell"))
            reps.append((q - eps * normal_dir, "cell"))

    for q, kind in reps:
        for s in (1, -1):
            m = contact_modes(cs, center=q, sense=s)
            if m is None or (m, s) in found:
                continue
            if kind != "point" and m.count("f") > 0:
                continue  # a line point that happens to be a vertex is classified as the vertex
            found[(m, s)] = MotionClass(m, s, kind, q.copy(), None)

    # ---- translations: directions split at the contact tangents
    angles = sorted({math.atan2(sg * c.tangent[1], sg * c.tangent[0]) % (2 * math.pi)
                     for c in cs for sg in (1, -1)})
    dirs = list(angles)
    for a, b in zip(angles, angles[1:] + [angles[0] + 2 * math.pi], strict=True):
        dirs.append(0.5 * (a + b))
    for ang in dirs:
        u = np.array([math.cos(ang), math.sin(ang)])
        m = contact_modes(cs, direction=u)
        if m is None or (m, 0) in found:
            continue
        found[(m, 0)] = MotionClass(m, 0, "translation", None, u)

    order = {"stick": 0, "point": 1, "line": 2, "cell": 3, "translation": 4}
    return tuple(sorted(found.values(), key=lambda c: (order[c.kind], c.modes, -c.sense)))


def contact_force_cone(
    contacts: Sequence[Any], modes: str, mu: float, cg: Any, rho: float
) -> np.ndarray:
    r"""Generators (3 x N) of the contact-force cone CF of a motion string (end of Sec. 2.3.1).

    ``l`` -> :math:`n + \mu t`, ``r`` -> :math:`n - \mu t`, ``f`` -> both, ``b`` -> none; as
    configuration-space wrenches about ``cg`` in units of ``rho``. An all-``b`` string gives a
    ``(3, 0)`` array.

    >>> contact_force_cone([([0, 0], [0, 1])], "l", 0.5, [0, 1], 1.0).round(3).tolist()
    [[0.5], [1.0], [0.5]]
    """
    cs = _as_contacts(contacts)
    if len(modes) != len(cs) or any(ch not in _MODES for ch in modes):
        raise InputError("modes", modes, f"{len(cs)} letters from 'b', 'l', 'r', 'f'")
    cols = []
    for c, ch in zip(cs, modes, strict=True):
        if ch == "b":
            continue
        edges = friction_cone_edges(c.point, c.normal, mu, cg, rho)
        if ch in "lf":
            cols.append(edges[:, 0])
        if ch in "rf":
            cols.append(edges[:, 1])
    return np.array(cols, dtype=float).T.reshape(3, len(cols))


def class_twist_constraints(
    contacts: Sequence[Any], mclass: MotionClass, cg: Any, rho: float
) -> tuple[np.ndarray, np.ndarray]:
    r"""The class as a cone of configuration-space twists :math:`a = (v_x, v_y, \rho\,\omega)`.

    :math:`v` is the CG's velocity. The normal speed of contact i is :math:`N_i \cdot a` and its
    tangential speed :math:`T_i \cdot a`, with :math:`N_i, T_i` the normal and tangent wrenches
    (eq. (2.1), (2.2)). Returns ``(E, G)``: the class is :math:`\{a : E a = 0,\; G a > 0\}`.
    """
    cs = _as_contacts(contacts)
    eq: list[np.ndarray] = []
    strict: list[np.ndarray] = []
    if mclass.kind == "stick":
        return np.eye(3), np.zeros((0, 3))
    for c, ch in zip(cs, mclass.modes, strict=True):
        N = normal_wrench(c.point, c.normal, cg, rho)
        T = tangent_wrench(c.point, c.normal, cg, rho)
        if ch == "b":
            strict.append(N)
            continue
        eq.append(N)
        if ch == "f":
            eq.append(T)
        elif ch == "l":
            strict.append(-T)
        else:
            strict.append(T)
    e3 = np.array([0.0, 0.0, 1.0])
    if mclass.sense == 0:
        eq.append(e3)
    else:
        strict.append(mclass.sense * e3)
    return np.array(eq).reshape(-1, 3), np.array(strict).reshape(-1, 3)

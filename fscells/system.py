r"""The contact-system model of the FS-cell paper (Sec. 2.3-2.4): contacts, joints, matrices.

A :class:`ContactSystem` is one object (the passive body) touched at ``n_c`` point contacts by a
manipulator with ``n_theta`` joints or by fixed bodies. All quantities are expressed in one world
frame; the object's velocity is the twist

.. math::  \dot q = (v, \omega) \in \mathbb{R}^{3}\ (\text{planar: } (v_x, v_y, \omega))
           \quad\text{or}\quad \mathbb{R}^{6}\ (\text{spatial: } (v_x, v_y, v_z,
           \omega_x, \omega_y, \omega_z)),

with :math:`v` the velocity of the object's material point that currently sits at the world
origin, so wrenches take their moment about the world origin (as in eq. (41)-(42) of the FS-cell
paper, whose origin is the finger's joint axis). A unit force :math:`f` at :math:`p` is the wrench

.. math::  w(p, f) = (f,\; p \times f)  \qquad (\text{planar: } (f_x, f_y, p_x f_y - p_y f_x)).

Contact frames (per contact :math:`i`)::

          object
            ^ n_i  (inward to the object: the direction the manipulator/fixture pushes it)
            |
     -------p_i------>  t_i      (o_i = n_i x t_i in 3D; no o in the plane)
       manipulator / fixture

Matrices (columns / rows per contact, in contact order):

* ``W_n, W_t, W_o`` -- ``(dof, n_c)``: columns :math:`w_{in}, w_{it}, w_{io}`, the wrenches of
  unit forces along :math:`n_i, t_i, o_i` at :math:`p_i` acting on the object;
* ``J_n, J_t, J_o`` -- ``(n_c, n_theta)``: rows :math:`j_{in}` etc., with
  :math:`j_{in}\dot\theta` the velocity of the manipulator's material point at :math:`p_i` along
  :math:`n_i` (a fixed body gives zero rows);
* ``g_obj`` -- the external wrench on the object (gravity: :math:`(0, -mg, -c_x mg)` planar);
* ``g_man`` -- the joint efforts that hold the manipulator against its own external loads with no
  contact, so that eq. (7) reads :math:`J^T c = \tau - g_{man}` (minus the generalized gravity).

so that the contact constraints are (4) :math:`W_A^T\dot q - J_A\dot\theta = 0` and the
equilibrium equations (6)-(7) are :math:`W c = -g_{obj}`, :math:`J^T c = \tau - g_{man}`.

Each joint is ``"position"``-controlled (carrying its planned velocity :math:`\dot\theta_j`) or
``"effort"``-controlled (carrying its effort :math:`\tau_j`). Each contact has a friction
coefficient ``mu`` and an interaction ``"rolling"``, ``"sliding"`` or ``"breaking"``; a sliding
contact may carry its sliding direction: the direction of the object's velocity relative to the
manipulator at the contact, as components along ``(t,)`` (planar, a sign) or ``(t, o)`` (spatial).
Without it, the direction is computed from the planned joint velocities through eq. (4)
(:mod:`fscells.kinematics`).

The JSON system file (:meth:`ContactSystem.to_dict` / :meth:`ContactSystem.from_dict`) stores one
record per contact with its own columns/rows; joint-indexed rows are keyed by joint name (a missing
joint is a zero entry)::

    {"format": "fscells-system", "version": 1, "dimension": 2,
     "joints": [{"name": "finger", "mode": "position", "velocity": -1.0}],
     "contacts": [{"name": "palm-left", "interaction": "sliding", "mu": 0.5,
                   "point": [0.5, 0.0], "n": [0.0, 1.0], "t": [1.0, -0.0], "sliding": [1.0],
                   "w_n": [0, 1, 0.5], "w_t": [1, 0, 0], "j_n": {"finger": 0.0},
                   "j_t": {"finger": 0.0}}, ...],
     "g_obj": [0.0, -1.0, -1.5], "g_man": {"finger": 0.0}}

Required keys (:data:`REQUIRED_KEYS`): ``format``, ``version``, ``dimension``, ``joints``,
``contacts``, ``g_obj``; per contact ``name``, ``interaction``, ``mu``; per joint ``name``,
``mode`` (and its ``velocity`` or ``effort``). Numbers are JSON numbers (never strings or
booleans) of magnitude at most :data:`MAGNITUDE_LIMIT`; a 3D frame is right-handed
(``o = n x t``). ``w_*`` may be omitted when ``point`` and the frame are given (they are then
computed as above).
An optional ``"geometry_violations": ["..."]`` lists failed geometric C-functions (the
configuration is then outside the contact-formation cell, eq. (1)).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from quasistatic.errors import InputError
from quasistatic.numbers import is_integer, real_array, real_number
from quasistatic.wrench import contact_wrench

__all__ = [
    "Contact",
    "Joint",
    "ContactSystem",
    "INTERACTIONS",
    "JOINT_MODES",
    "FRAME_TOL",
    "unit_wrench",
    "SYSTEM_FORMAT",
    "MAGNITUDE_LIMIT",
    "MAX_CONTACTS",
    "MAX_JOINTS",
    "REQUIRED_KEYS",
]

INTERACTIONS = ("rolling", "sliding", "breaking")
JOINT_MODES = ("position", "effort")
SYSTEM_FORMAT = "fscells-system"

#: Tolerance on the orthonormality of a contact frame (|n| = 1, n.t = 0, ...). Frames typed into a
#: JSON file with ~10 significant digits are orthonormal to ~1e-10; 1e-6 accepts those and rejects
#: frames that are wrong rather than rounded.
FRAME_TOL = 1e-6

#: Largest magnitude of any number in a system (wrench columns, Jacobian rows, points, loads,
#: velocities, efforts). The analysis takes determinants and adjugates of up to 6 x 6 matrices,
#: products of six entries: 1e50 keeps those below the largest double (1.8e308).
MAGNITUDE_LIMIT = 1e50

#: Most contacts and joints of a system. The analysis tries every selection of m - dof effort
#: joints (eq. (24)), C(n_theta, m - dof) of them: 16 joints give at most C(16, 8) = 12,870.
MAX_CONTACTS = 64
MAX_JOINTS = 16

#: Keys a system file must have (top level, per contact, per joint); the others are optional.
REQUIRED_KEYS = {
    "system": ("format", "version", "dimension", "joints", "contacts", "g_obj"),
    "contact": ("name", "interaction", "mu"),
    "joint": ("name", "mode"),
}


def _finite_vector(value: Any, field_name: str, length: int | None = None) -> np.ndarray:
    a = real_array(value, field_name, "a list of numbers", MAGNITUDE_LIMIT)
    if a.ndim == 0:
        a = a.reshape(1)
    if a.ndim != 1 or (length is not None and a.shape[0] != length):
        want = f"a vector of length {length}" if length is not None else "a vector"
        raise InputError(field_name, value, want)
    return a


def _finite_matrix(value: Any, field_name: str, shape: tuple[int, int]) -> np.ndarray:
    a = real_array(value, field_name, f"a {shape[0]} x {shape[1]} matrix of numbers",
                   MAGNITUDE_LIMIT)
    if a.size == 0 and shape[0] * shape[1] == 0:
        a = np.zeros(shape)
    if a.shape != shape:
        raise InputError(field_name, f"shape {a.shape}", f"shape {shape}")
    out = a.copy()
    out.setflags(write=False)
    return out


def _readonly(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=float)
    a.setflags(write=False)
    return a


def unit_wrench(point: Any, direction: Any) -> np.ndarray:
    r"""Wrench :math:`(f, p \times f)` of the force ``direction`` at ``point`` (moment about 0).

    Planar points give :math:`(f_x, f_y, p_x f_y - p_y f_x)`: ``quasistatic.wrench.contact_wrench``
    with the world origin as reference and unit length (``cg = 0``, ``rho = 1``).

    >>> unit_wrench([2.0, 0.0], [0.0, 1.0]).tolist()
    [0.0, 1.0, 2.0]
    >>> unit_wrench([0.0, 0.0, 1.0], [1.0, 0.0, 0.0]).tolist()
    [1.0, 0.0, 0.0, 0.0, 1.0, 0.0]
    """
    p = np.asarray(point, dtype=float)
    f = np.asarray(direction, dtype=float)
    if p.shape == (2,) and f.shape == (2,):
        return contact_wrench(p, f, (0.0, 0.0), 1.0) + 0.0  # + 0.0: no -0.0
    if p.shape == (3,) and f.shape == (3,):
        return np.concatenate([f, np.cross(p, f)]) + 0.0
    raise InputError("point/direction", (p.shape, f.shape), "two 2-vectors or two 3-vectors")


@dataclass(frozen=True)
class Contact:
    """One point contact.

    Parameters
    ----------
    name:
        Unique label.
    mu:
        Coulomb friction coefficient, ``>= 0``.
    interaction:
        ``"rolling"``, ``"sliding"`` or ``"breaking"``.
    point, n, t, o:
        Contact point and frame in world coordinates (``n`` inward to the object, ``t`` in the
        tangent plane; ``o = n x t`` in 3D, absent in 2D). Optional when the system's matrices
        are given explicitly; then they are informational.
    sliding:
        Sliding contacts only: the direction of the object's velocity relative to the
        manipulator, as components along ``(t,)`` (planar) or ``(t, o)`` (spatial); ``None``:
        computed from the planned joint velocities.
    """

    name: str
    mu: float
    interaction: str = "sliding"
    point: tuple[float, ...] | None = None
    n: tuple[float, ...] | None = None
    t: tuple[float, ...] | None = None
    o: tuple[float, ...] | None = None
    sliding: tuple[float, ...] | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise InputError("contact.name", self.name, "a non-empty string")
        where = f"contacts[{self.name}]"
        mu = real_number(self.mu, f"{where}.mu", "a friction coefficient >= 0", MAGNITUDE_LIMIT)
        if mu < 0:
            raise InputError(f"{where}.mu", self.mu, "a friction coefficient >= 0")
        object.__setattr__(self, "mu", mu)
        if self.interaction not in INTERACTIONS:
            raise InputError(f"{where}.interaction", self.interaction, " | ".join(INTERACTIONS))
        if self.interaction == "rolling" and self.mu == 0.0:
            raise InputError(
                f"{where}.interaction", "rolling",
                "sliding or breaking at a frictionless contact (mu = 0 cannot roll)",
            )
        for key in ("point", "n", "t", "o"):
            value = getattr(self, key)
            if value is not None:
                vec = _finite_vector(value, f"{where}.{key}")
                object.__setattr__(self, key, tuple(vec.tolist()))
        if self.sliding is not None:
            if self.interaction != "sliding":
                raise InputError(f"{where}.sliding", self.sliding, "null for a non-sliding contact")
            s = _finite_vector(self.sliding, f"{where}.sliding")
            if s.shape[0] not in (1, 2) or not np.any(s != 0.0):
                raise InputError(
                    f"{where}.sliding", self.sliding,
                    "a non-zero direction [v_t] (planar) or [v_t, v_o] (spatial)",
                )
            object.__setattr__(self, "sliding", tuple(s.tolist()))

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {"name": self.name, "interaction": self.interaction, "mu": self.mu}
        for key in ("point", "n", "t", "o", "sliding"):
            value = getattr(self, key)
            if value is not None:
                out[key] = list(value)
        return out


@dataclass(frozen=True)
class Joint:
    """One manipulator joint: ``mode="position"`` with its planned ``velocity`` (rad/s or m/s),
    or ``mode="effort"`` with its ``effort`` (torque or force)."""

    name: str
    mode: str = "position"
    velocity: float | None = None
    effort: float | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise InputError("joint.name", self.name, "a non-empty string")
        where = f"joints[{self.name}]"
        if self.mode not in JOINT_MODES:
            raise InputError(f"{where}.mode", self.mode, " | ".join(JOINT_MODES))
        key = "velocity" if self.mode == "position" else "effort"
        value = getattr(self, key)
        what = "planned velocity" if key == "velocity" else "effort"
        number = real_number(value, f"{where}.{key}", f"a finite {what} for a {self.mode} joint",
                             MAGNITUDE_LIMIT)
        object.__setattr__(self, key, number)
        other = "effort" if key == "velocity" else "velocity"
        if getattr(self, other) is not None:
            raise InputError(f"{where}.{other}", getattr(self, other),
                             f"null for a {self.mode} joint")

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {"name": self.name, "mode": self.mode}
        if self.mode == "position":
            out["velocity"] = self.velocity
        else:
            out["effort"] = self.effort
        return out


@dataclass(frozen=True, eq=False)
class ContactSystem:
    r"""A validated whole-arm contact system (see the module docstring for all conventions).

    ``geometry_violations`` lists the geometric C-functions :math:`h_{geo} \ge 0` of eq. (1) that
    fail (e.g. overlapping bodies): a non-empty list puts the configuration outside the
    contact-formation cell, so it cannot be in an FS-cell (the mechanics is still evaluated).

    ``W_n, W_t`` (and ``W_o`` in 3D) may be ``None``: they are then computed from each contact's
    point and frame. ``J_*`` may be ``None`` only for a system without joints or when every contact
    is with a fixed body (zero rows). ``W_o``/``J_o`` are ``None`` in 2D. ``g_man`` defaults to 0.
    """

    dimension: int
    contacts: tuple[Contact, ...]
    joints: tuple[Joint, ...] = ()
    W_n: np.ndarray | None = field(default=None, repr=False)
    W_t: np.ndarray | None = field(default=None, repr=False)
    W_o: np.ndarray | None = field(default=None, repr=False)
    J_n: np.ndarray | None = field(default=None, repr=False)
    J_t: np.ndarray | None = field(default=None, repr=False)
    J_o: np.ndarray | None = field(default=None, repr=False)
    g_obj: np.ndarray | None = field(default=None, repr=False)
    g_man: np.ndarray | None = field(default=None, repr=False)
    geometry_violations: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if not is_integer(self.dimension) or self.dimension not in (2, 3):
            raise InputError("dimension", self.dimension, "2 (planar) or 3 (spatial)")
        object.__setattr__(self, "dimension", int(self.dimension))
        contacts = tuple(self.contacts)
        joints = tuple(self.joints)
        if len(contacts) > MAX_CONTACTS:
            raise InputError("contacts", f"{len(contacts)} contacts",
                             f"at most {MAX_CONTACTS} contacts (MAX_CONTACTS)")
        if len(joints) > MAX_JOINTS:
            raise InputError("joints", f"{len(joints)} joints",
                             f"at most {MAX_JOINTS} joints (MAX_JOINTS)")
        if not contacts:
            raise InputError("contacts", [], "at least one contact")
        for c in contacts:
            if not isinstance(c, Contact):
                raise InputError("contacts", c, "Contact instances")
        for j in joints:
            if not isinstance(j, Joint):
                raise InputError("joints", j, "Joint instances")
        _unique([c.name for c in contacts], "contacts")
        _unique([j.name for j in joints], "joints")
        object.__setattr__(self, "contacts", contacts)
        object.__setattr__(self, "joints", joints)
        d, nc, nj = self.dof, len(contacts), len(joints)
        spatial = self.dimension == 3
        for c in contacts:
            self._check_contact_geometry(c)
        comps = ("n", "t", "o") if spatial else ("n", "t")
        for comp in comps:
            key = f"W_{comp}"
            value = getattr(self, key)
            if value is None:
                value = self._wrenches_from_frames(comp)
            object.__setattr__(self, key, _finite_matrix(value, key, (d, nc)))
            jkey = f"J_{comp}"
            jval = getattr(self, jkey)
            if jval is None:
                if nj:
                    raise InputError(jkey, None, f"a {nc} x {nj} matrix (the system has joints)")
                jval = np.zeros((nc, 0))
            object.__setattr__(self, jkey, _finite_matrix(jval, jkey, (nc, nj)))
        if not spatial:
            for key in ("W_o", "J_o"):
                if getattr(self, key) is not None:
                    raise InputError(key, "a matrix", "null in a planar system (no o direction)")
        if self.g_obj is None:
            raise InputError("g_obj", None, f"the external wrench on the object ({d} numbers)")
        object.__setattr__(self, "g_obj", _readonly(_finite_vector(self.g_obj, "g_obj", d)))
        gm = np.zeros(nj) if self.g_man is None else _finite_vector(self.g_man, "g_man", nj)
        object.__setattr__(self, "g_man", _readonly(gm))
        gv = self.geometry_violations
        if isinstance(gv, str) or not all(isinstance(v, str) and v for v in gv):
            raise InputError("geometry_violations", gv, "a list of non-empty strings")
        object.__setattr__(self, "geometry_violations", tuple(gv))
        ncomp = 2 if spatial else 1
        for c in contacts:
            if c.sliding is not None and len(c.sliding) != ncomp:
                raise InputError(
                    f"contacts[{c.name}].sliding", list(c.sliding),
                    f"{ncomp} component(s) along {'(t, o)' if spatial else '(t,)'}",
                )

    # ------------------------------------------------------------------ validation helpers
    def _check_contact_geometry(self, c: Contact) -> None:
        d = self.dimension
        where = f"contacts[{c.name}]"
        for key in ("point", "n", "t"):
            v = getattr(c, key)
            if v is not None and len(v) != d:
                raise InputError(f"{where}.{key}", list(v), f"a {d}-vector")
        if c.o is not None and d == 2:
            raise InputError(f"{where}.o", list(c.o), "null in a planar system")
        if c.o is not None and len(c.o) != 3:
            raise InputError(f"{where}.o", list(c.o), "a 3-vector")
        frame = [np.asarray(v) for v in (c.n, c.t, c.o) if v is not None]
        for k, v in enumerate(frame):
            if abs(float(np.linalg.norm(v)) - 1.0) > FRAME_TOL:
                raise InputError(f"{where}.{('n', 't', 'o')[k]}", v.tolist(), "a unit vector")
        for a in range(len(frame)):
            for b in range(a + 1, len(frame)):
                if abs(float(frame[a] @ frame[b])) > FRAME_TOL:
                    raise InputError(f"{where}.frame", [f.tolist() for f in frame],
                                     "orthonormal n, t (, o)")
        if c.o is not None and c.n is not None and c.t is not None:
            n_x_t = np.cross(np.asarray(c.n), np.asarray(c.t))
            if float(np.max(np.abs(n_x_t - np.asarray(c.o)))) > FRAME_TOL:
                raise InputError(f"{where}.o", list(c.o),
                                 f"n x t = {n_x_t.round(6).tolist()} (a right-handed frame)")

    def _wrenches_from_frames(self, comp: str) -> np.ndarray:
        cols = []
        for c in self.contacts:
            axis = getattr(c, comp)
            if c.point is None or axis is None:
                raise InputError(f"W_{comp}", None,
                                 f"the matrix, or point and {comp} of contact {c.name!r}")
            cols.append(unit_wrench(c.point, axis))
        return np.column_stack(cols)

    # ------------------------------------------------------------------ queries
    @property
    def dof(self) -> int:
        """Object degrees of freedom: 3 (planar) or 6 (spatial)."""
        return 3 if self.dimension == 2 else 6

    @property
    def components(self) -> tuple[str, ...]:
        """Force components of a contact: ``("n", "t")`` planar, ``("n", "t", "o")`` spatial."""
        return ("n", "t") if self.dimension == 2 else ("n", "t", "o")

    @property
    def contact_names(self) -> tuple[str, ...]:
        return tuple(c.name for c in self.contacts)

    @property
    def joint_names(self) -> tuple[str, ...]:
        return tuple(j.name for j in self.joints)

    @property
    def effort_joints(self) -> tuple[str, ...]:
        """Names of the effort-controlled joints (the paper's tau_I), in joint order."""
        return tuple(j.name for j in self.joints if j.mode == "effort")

    @property
    def efforts(self) -> np.ndarray:
        """Efforts tau_I of the effort-controlled joints, in joint order."""
        return np.array([j.effort for j in self.joints if j.mode == "effort"], dtype=float)

    @property
    def planned_velocities(self) -> np.ndarray:
        """Planned velocities theta_dot_II of the position-controlled joints, in joint order."""
        return np.array([j.velocity for j in self.joints if j.mode == "position"], dtype=float)

    @property
    def frictionless(self) -> bool:
        """True when every contact has mu = 0 (Sec. 4 of the FS-cell paper applies)."""
        return all(c.mu == 0.0 for c in self.contacts)

    def contact_index(self, name: str) -> int:
        """Index of the contact called ``name`` (InputError if unknown)."""
        names = self.contact_names
        if name not in names:
            raise InputError("contact", name, f"one of {list(names)}")
        return names.index(name)

    def joint_index(self, name: str) -> int:
        """Index of the joint called ``name`` (InputError if unknown)."""
        names = self.joint_names
        if name not in names:
            raise InputError("joint", name, f"one of {list(names)}")
        return names.index(name)

    def W(self, comp: str) -> np.ndarray:
        """``W_n``, ``W_t`` or ``W_o`` by component letter."""
        return {"n": self.W_n, "t": self.W_t, "o": self.W_o}[comp]  # type: ignore[return-value]

    def J(self, comp: str) -> np.ndarray:
        """``J_n``, ``J_t`` or ``J_o`` by component letter."""
        return {"n": self.J_n, "t": self.J_t, "o": self.J_o}[comp]  # type: ignore[return-value]

    # ------------------------------------------------------------------ variants
    def with_interactions(self, interactions: Mapping[str, str]) -> ContactSystem:
        """A copy with some contacts' interactions changed (``{name: interaction}``).

        Changing a contact away from sliding drops its sliding direction.
        """
        for name in interactions:
            self.contact_index(name)
        new = []
        for c in self.contacts:
            if c.name in interactions:
                inter = interactions[c.name]
                sliding = c.sliding if inter == "sliding" else None
                new.append(Contact(c.name, c.mu, inter, c.point, c.n, c.t, c.o, sliding))
            else:
                new.append(c)
        return self._replace(contacts=tuple(new))

    def with_joints(self, joints: Mapping[str, Joint | Mapping[str, Any]]) -> ContactSystem:
        """A copy with some joints replaced (``{name: Joint or {"mode":..., ...}}``)."""
        for name in joints:
            self.joint_index(name)
        new = []
        for j in self.joints:
            if j.name in joints:
                spec = joints[j.name]
                new.append(spec if isinstance(spec, Joint) else Joint(name=j.name, **dict(spec)))
            else:
                new.append(j)
        return self._replace(joints=tuple(new))

    def _replace(self, **changes: Any) -> ContactSystem:
        kw = {k: getattr(self, k) for k in ("dimension", "contacts", "joints", "W_n", "W_t",
                                             "W_o", "J_n", "J_t", "J_o", "g_obj", "g_man",
                                             "geometry_violations")}
        kw.update(changes)
        return ContactSystem(**kw)

    # ------------------------------------------------------------------ JSON
    def to_dict(self) -> dict[str, Any]:
        """The JSON system-file document (see the module docstring)."""
        names = self.joint_names
        contacts = []
        for i, c in enumerate(self.contacts):
            doc = c.to_dict()
            for comp in self.components:
                doc[f"w_{comp}"] = self.W(comp)[:, i].tolist()
            for comp in self.components:
                doc[f"j_{comp}"] = {n: float(self.J(comp)[i, k]) for k, n in enumerate(names)}
            contacts.append(doc)
        return {
            "format": SYSTEM_FORMAT,
            "version": 1,
            "dimension": self.dimension,
            "joints": [j.to_dict() for j in self.joints],
            "contacts": contacts,
            "g_obj": self.g_obj.tolist(),  # type: ignore[union-attr]
            "g_man": {n: float(self.g_man[k]) for k, n in enumerate(names)},  # type: ignore[index]
        } | ({"geometry_violations": list(self.geometry_violations)}
             if self.geometry_violations else {})

    @classmethod
    def from_dict(cls, doc: Any) -> ContactSystem:
        """Parse and validate a system-file document (InputError names the bad field)."""
        if not isinstance(doc, Mapping):
            raise InputError("system", type(doc).__name__, "a JSON object")
        known = {"format", "version", "dimension", "joints", "contacts", "g_obj", "g_man",
                 "geometry_violations"}
        extra = sorted(set(doc) - known)
        if extra:
            raise InputError("system", extra, f"only the keys {sorted(known)}")
        _require(doc, "system", "system")
        if doc["format"] != SYSTEM_FORMAT:
            raise InputError("format", doc["format"], repr(SYSTEM_FORMAT))
        version = doc["version"]
        if type(version) is not int or version != 1:
            raise InputError("version", version, "1")
        dim = doc.get("dimension")
        if type(dim) is not int or dim not in (2, 3):
            raise InputError("dimension", dim, "2 (planar) or 3 (spatial)")
        jdocs = doc.get("joints", [])
        if not isinstance(jdocs, list):
            raise InputError("joints", jdocs, "a list of joint objects")
        if len(jdocs) > MAX_JOINTS:
            raise InputError("joints", f"{len(jdocs)} joints",
                             f"at most {MAX_JOINTS} joints (MAX_JOINTS)")
        joints = []
        for k, jd in enumerate(jdocs):
            if not isinstance(jd, Mapping):
                raise InputError(f"joints[{k}]", jd, "an object with name, mode, velocity|effort")
            bad = sorted(set(jd) - {"name", "mode", "velocity", "effort"})
            if bad:
                raise InputError(f"joints[{k}]", bad, "only name, mode, velocity, effort")
            _require(jd, "joint", f"joints[{k}]")
            jname: Any = jd.get("name")  # validated by Joint
            joints.append(Joint(jname, jd.get("mode", "position"), jd.get("velocity"),
                                jd.get("effort")))
        names = [j.name for j in joints]
        _unique(names, "joints")
        cdocs = doc.get("contacts")
        if not isinstance(cdocs, list) or not cdocs:
            raise InputError("contacts", cdocs, "a non-empty list of contact objects")
        if len(cdocs) > MAX_CONTACTS:
            raise InputError("contacts", f"{len(cdocs)} contacts",
                             f"at most {MAX_CONTACTS} contacts (MAX_CONTACTS)")
        comps = ("n", "t") if dim == 2 else ("n", "t", "o")
        contacts = []
        wcols: dict[str, list[Any]] = {c: [] for c in comps}
        jrows: dict[str, list[list[float]]] = {c: [] for c in comps}
        allowed = {"name", "interaction", "mu", "point", "n", "t", "o", "sliding"}
        allowed |= {f"w_{c}" for c in comps} | {f"j_{c}" for c in comps}
        for k, cd in enumerate(cdocs):
            if not isinstance(cd, Mapping):
                raise InputError(f"contacts[{k}]", cd, "a contact object")
            bad = sorted(set(cd) - allowed)
            if bad:
                raise InputError(f"contacts[{k}]", bad, f"only the keys {sorted(allowed)}")
            if "mu" not in cd:
                raise InputError(f"contacts[{k}].mu", None, "a friction coefficient >= 0")
            _require(cd, "contact", f"contacts[{k}]")
            cname: Any = cd.get("name")  # validated by Contact
            c = Contact(cname, cd["mu"], cd.get("interaction", "sliding"),
                        cd.get("point"), cd.get("n"), cd.get("t"), cd.get("o"), cd.get("sliding"))
            contacts.append(c)
            for comp in comps:
                w = cd.get(f"w_{comp}")
                if w is not None:
                    w = _finite_vector(w, f"contacts[{c.name}].w_{comp}", 3 if dim == 2 else 6)
                wcols[comp].append(w)
                jrows[comp].append(_joint_row(cd.get(f"j_{comp}"), names,
                                              f"contacts[{c.name}].j_{comp}"))
        kw: dict[str, Any] = {}
        for comp in comps:
            cols = wcols[comp]
            if all(w is None for w in cols):
                kw[f"W_{comp}"] = None
            elif any(w is None for w in cols):
                missing = [contacts[i].name for i, w in enumerate(cols) if w is None]
                raise InputError(f"w_{comp}", missing, "given for every contact or for none")
            else:
                kw[f"W_{comp}"] = np.column_stack(cols)
            kw[f"J_{comp}"] = np.array(jrows[comp], dtype=float).reshape(len(contacts), len(names))
        g_man = doc.get("g_man")
        gm: Any = _joint_row(g_man, names, "g_man") if not isinstance(g_man, list) else g_man
        if "g_obj" not in doc:
            raise InputError("g_obj", None, "the external wrench on the object")
        gv = doc.get("geometry_violations", [])
        if not isinstance(gv, list):
            raise InputError("geometry_violations", gv, "a list of non-empty strings")
        return cls(dim, tuple(contacts), tuple(joints), g_obj=doc["g_obj"], g_man=gm,
                   geometry_violations=tuple(gv), **kw)


def _require(doc: Mapping[str, Any], kind: str, where: str) -> None:
    """Every key of :data:`REQUIRED_KEYS` ``[kind]`` is present in ``doc``."""
    for key in REQUIRED_KEYS[kind]:
        if key not in doc:
            raise InputError(f"{where}.{key}" if kind != "system" else key, None,
                             f"the key {key!r} (required by the {SYSTEM_FORMAT!r} format)")


def _joint_row(value: Any, names: Sequence[str], field_name: str) -> list[float]:
    """A joint-indexed row from ``{joint: value}`` (missing = 0) or a list in joint order."""
    if value is None:
        return [0.0] * len(names)
    if isinstance(value, Mapping):
        for key in value:
            if key not in names:
                raise InputError(field_name, key, f"a joint name, one of {list(names)}")
        return [_joint_value(value.get(n, 0.0), f"{field_name}.{n}") for n in names]
    return _finite_vector(value, field_name, len(names)).tolist()


def _joint_value(value: Any, field_name: str) -> float:
    """One entry of a ``{joint: value}`` row: a finite number (InputError says so)."""
    try:
        return float(_finite_vector(value, field_name, 1)[0])
    except InputError:
        raise InputError(field_name, value, "a finite number") from None


def _unique(names: Sequence[str], field_name: str) -> None:
    seen = set()
    for n in names:
        if n in seen:
            raise InputError(field_name, n, "unique names")
        seen.add(n)

r"""Enveloping grasps: contacts with polyhedral friction cones and the map tau = J^T V lambda.

The model of Sec. 3.2 of the enveloping-grasp paper (``001_aeebfb616ae6600d.txt``; eq. numbers
below are that paper's, re-derived in ``notes/forceflow.md``).

A hand has ``m`` fingers; finger ``i`` has ``n_i`` joints. Contact ``j`` of finger ``i`` sits at
:math:`p_{ij}` on any link, the finger pushes the object with the force :math:`f_{ij}`
(``d = 3`` spatial, ``d = 2`` planar) and :math:`J_{ij} \in \mathbb{R}^{d \times n_i}` maps the
finger's joint velocities to the velocity of the contact point on the link. Virtual work of the
massless finger (Assumption 2) gives the joint torques needed to exert :math:`f_{ij}`:

.. math::

    \tau_i = \sum_j J_{ij}^\top f_{ij} \quad \text{(eq. 1-4)}, \qquad
    f_{ij} = V_{ij} \lambda_{ij}, \; \lambda_{ij} \ge 0 \quad \text{(eq. 7-10)},

where the ``L`` columns of :math:`V_{ij}` are the edges :math:`v_{ij}^l` of the polyhedral
friction cone (Fig. 3). Stacking every finger (eq. 11-20):

.. math::

    \tau = J^\top V \lambda, \qquad \lambda \ge 0 \qquad \text{(eq. 21)}

with block-diagonal :math:`J^\top` (fingers) and :math:`V` (contacts). The wrench the contacts
exert on the object, about its centre of gravity :math:`r_G`, is (eq. 22 without gravity)

.. math::

    \psi_c = \sum_{ij} \begin{bmatrix} f_{ij} \\ (p_{ij} - r_G) \times f_{ij} \end{bmatrix}
           = W \lambda .

Sign conventions: forces are those *applied to the object*; a joint torque is positive about
the joint's own axis (the direction of the Jacobian's columns); the moment of a planar force
is the scalar :math:`(p - r_G)_x f_y - (p - r_G)_y f_x` (counterclockwise positive).

>>> c = Contact(finger=0, position=[0.0, 1.0], edges=friction_cone([1.0, 0.0], alpha=0.1, edges=3),
...             jacobian=[[-1.0], [0.0]])
>>> hand = Hand(joints=[1], contacts=[c])
>>> hand.dimension, hand.torque_map().shape, hand.wrench_map([0.0, 0.0]).shape
(2, (1, 3), (3, 3))
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from quasistatic.errors import InputError
from quasistatic.numbers import is_integer, real_number
from quasistatic.wrench import tangent_of

__all__ = [
    "EDGE_TOL",
    "MIN_CONE_EDGES",
    "Contact",
    "Hand",
    "friction_cone",
    "revolute_jacobian",
    "wrench_dimension",
]

#: A cone edge shorter than this is treated as zero (cone edges are directions of order 1; the
#: threshold is far below any meaningful direction and far above round-off of normalization).
EDGE_TOL = 1e-12

#: The smallest number of edges of a polyhedral friction cone (the issue's contract: a cone with
#: fewer than 3 edges is bad input, in the plane as in space).
MIN_CONE_EDGES = 3


def wrench_dimension(d: int) -> int:
    """Dimension of the object wrench: 3 (fx, fy, m) in the plane, 6 (f, m) in space."""
    return 3 if d == 2 else 6


def _cross(r: np.ndarray, F: np.ndarray) -> np.ndarray:
    """Moment of the columns of ``F`` (d x L) applied at offset ``r`` (d,)."""
    if r.shape[0] == 2:
        return (r[0] * F[1] - r[1] * F[0])[None, :]
    return np.array(
        [r[1] * F[2] - r[2] * F[1], r[2] * F[0] - r[0] * F[2], r[0] * F[1] - r[1] * F[0]]
    )


def _cross3(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``a x b`` for two 3-vectors (np.cross is slow on tiny arrays)."""
    return np.array(
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    )


def _finite_array(value: Any, field_name: str, expected: str) -> np.ndarray:
    try:
        arr = np.array(value, dtype=float)
    except (TypeError, ValueError) as err:
        raise InputError(field_name, value, expected) from err
    if not np.all(np.isfinite(arr)):
        raise InputError(field_name, value, expected + " (finite)")
    return arr


@dataclass(frozen=True)
class Contact:
    r"""One contact: position, polyhedral friction-cone edges and the link Jacobian.

    Parameters
    ----------
    finger:
        Index ``i`` of the finger whose link carries the contact.
    position:
        :math:`p_{ij}` (d,), in the hand frame.
    edges:
        :math:`V_{ij}` as a ``(d, L)`` array, one cone edge :math:`v_{ij}^l` per column,
        ``L >= 3`` (:data:`MIN_CONE_EDGES`). Columns are normalized to unit length.
    jacobian:
        :math:`J_{ij}` as a ``(d, n_i)`` array (contact-point velocity per joint velocity of
        finger ``i``; zero columns for joints distal to the contact's link).
    name:
        Optional label.
    """

    finger: int
    position: np.ndarray
    edges: np.ndarray
    jacobian: np.ndarray
    name: str = ""

    def __post_init__(self) -> None:
        if not is_integer(self.finger):
            raise InputError("contact.finger", self.finger, "a non-negative integer")
        if self.finger < 0:
            raise InputError("contact.finger", self.finger, "a non-negative integer")
        p = _finite_array(self.position, "contact.position", "a vector of length 2 or 3")
        if p.ndim != 1 or p.shape[0] not in (2, 3):
            raise InputError("contact.position", self.position, "a vector of length 2 or 3")
        d = p.shape[0]
        V = _finite_array(self.edges, "contact.edges", f"a ({d}, L) array of cone edges")
        if V.ndim != 2 or V.shape[0] != d:
            raise InputError("contact.edges", V.shape, f"a ({d}, L) array (edges as columns)")
        if V.shape[1] < MIN_CONE_EDGES:
            raise InputError(
                "contact.edges", f"{V.shape[1]} edges", f"at least {MIN_CONE_EDGES} cone edges"
            )
        norms = np.linalg.norm(V, axis=0)
        if np.any(norms <= EDGE_TOL):
            raise InputError("contact.edges", V.T.tolist(), "non-zero edge directions")
        J = _finite_array(self.jacobian, "contact.jacobian", f"a ({d}, n_i) array")
        if J.ndim == 1 and d == J.shape[0]:
            J = J[:, None]
        if J.ndim != 2 or J.shape[0] != d or J.shape[1] < 1:
            raise InputError("contact.jacobian", J.shape, f"a ({d}, n_i) array with n_i >= 1")
        object.__setattr__(self, "finger", int(self.finger))
        object.__setattr__(self, "position", p)
        object.__setattr__(self, "edges", V / norms)
        object.__setattr__(self, "jacobian", J)

    @classmethod
    def trusted(
        cls, finger: int, position: np.ndarray, edges: np.ndarray, jacobian: np.ndarray, name=""
    ) -> Contact:
        """Build without validation (unit edges, shapes already right): for generated models."""
        self = object.__new__(cls)
        for k, v in (("finger", finger), ("position", position), ("edges", edges),
                     ("jacobian", jacobian), ("name", name)):
            object.__setattr__(self, k, v)
        return self

    @property
    def dimension(self) -> int:
        return int(self.position.shape[0])

    @property
    def n_edges(self) -> int:
        return int(self.edges.shape[1])

    def to_dict(self) -> dict[str, Any]:
        return {
            "finger": self.finger,
            "position": self.position.tolist(),
            "edges": self.edges.T.tolist(),
            "jacobian": self.jacobian.tolist(),
            "name": self.name,
        }


@dataclass(frozen=True)
class Hand:
    r"""A hand of ``m`` fingers (``joints[i] = n_i``) and its contacts with the object.

    Builds the matrices of eq. (11)-(21): :meth:`torque_map` is :math:`J^\top V`
    (:math:`\sum n_i \times \sum L_{ij}`), :meth:`wrench_map` is :math:`W` (wrench on the
    object about ``cg`` per unit :math:`\lambda`). Columns of both are ordered contact by
    contact (in the order given), edge by edge; rows of :math:`J^\top V` finger by finger,
    joint by joint.
    """

    joints: tuple[int, ...]
    contacts: tuple[Contact, ...]
    _offsets: tuple[int, ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        try:
            joints = tuple(int(n) for n in self.joints)
        except (TypeError, ValueError) as err:
            raise InputError("hand.joints", self.joints, "a list of joint counts n_i") from err
        if len(joints) == 0 or any(n < 1 for n in joints):
            raise InputError("hand.joints", self.joints, "at least one finger, each n_i >= 1")
        contacts = tuple(self.contacts)
        if len(contacts) == 0:
            raise InputError("hand.contacts", contacts, "at least one contact")
        for k, c in enumerate(contacts):
            if not isinstance(c, Contact):
                raise InputError(f"hand.contacts[{k}]", c, "a Contact")
            if c.finger >= len(joints):
                raise InputError(
                    f"hand.contacts[{k}].finger", c.finger, f"a finger index < {len(joints)}"
                )
            if c.jacobian.shape[1] != joints[c.finger]:
                raise InputError(
                    f"hand.contacts[{k}].jacobian",
                    c.jacobian.shape,
                    f"{joints[c.finger]} columns (the joints of finger {c.finger})",
                )
        dims = {c.dimension for c in contacts}
        if len(dims) != 1:
            raise InputError("hand.contacts", sorted(dims), "all contacts planar or all spatial")
        object.__setattr__(self, "joints", joints)
        object.__setattr__(self, "contacts", contacts)
        object.__setattr__(self, "_offsets", tuple(np.concatenate([[0], np.cumsum(joints)])))

    @property
    def dimension(self) -> int:
        return self.contacts[0].dimension

    @property
    def n_joints(self) -> int:
        return int(sum(self.joints))

    @property
    def n_lambda(self) -> int:
        return int(sum(c.n_edges for c in self.contacts))

    def check_torques(self, torques: Any) -> np.ndarray:
        """The torque command as a vector of length :math:`\\sum n_i` (InputError otherwise)."""
        tau = _finite_array(torques, "torques", f"{self.n_joints} joint torques")
        tau = tau.reshape(-1)
        if tau.shape[0] != self.n_joints:
            raise InputError(
                "torques", f"{tau.shape[0]} values", f"{self.n_joints} joint torques (sum of n_i)"
            )
        return tau

    def torque_map(self) -> np.ndarray:
        r""":math:`J^\top V` of eq. (21): joint torques per unit :math:`\lambda`."""
        out = np.zeros((self.n_joints, self.n_lambda))
        col = 0
        for c in self.contacts:
            r0 = self._offsets[c.finger]
            block = c.jacobian.T @ c.edges  # n_i x L  (J_ij^T V_ij)
            out[r0 : r0 + block.shape[0], col : col + c.n_edges] = block
            col += c.n_edges
        return out

    def wrench_map(self, cg: Any) -> np.ndarray:
        r""":math:`W`: the contacts' wrench on the object about ``cg`` per unit :math:`\lambda`."""
        d = self.dimension
        g = _finite_array(cg, "cg", f"a vector of length {d}").reshape(-1)
        if g.shape[0] != d:
            raise InputError("cg", cg, f"a vector of length {d}")
        w = wrench_dimension(d)
        out = np.zeros((w, self.n_lambda))
        col = 0
        for c in self.contacts:
            L = c.n_edges
            out[:d, col : col + L] = c.edges
            out[d:, col : col + L] = _cross(c.position - g, c.edges)
            col += L
        return out

    def contact_forces(self, lam: Any) -> list[np.ndarray]:
        """Split :math:`\\lambda` into the contact forces :math:`f_{ij} = V_{ij}\\lambda_{ij}`."""
        lam = _finite_array(lam, "lambda", f"{self.n_lambda} multipliers").reshape(-1)
        if lam.shape[0] != self.n_lambda:
            raise InputError("lambda", lam.shape, f"{self.n_lambda} multipliers")
        out, col = [], 0
        for c in self.contacts:
            out.append(c.edges @ lam[col : col + c.n_edges])
            col += c.n_edges
        return out

    def to_dict(self) -> dict[str, Any]:
        return {"joints": list(self.joints), "contacts": [c.to_dict() for c in self.contacts]}


def friction_cone(
    inward_normal: Any,
    alpha: float | None = None,
    *,
    mu: float | None = None,
    edges: int = 8,
    tangent: Any = None,
) -> np.ndarray:
    r"""Edges of a polyhedral friction cone (Fig. 3 (b)), as a ``(d, L)`` array of columns.

    .. math::

        v^l = \cos\alpha\,\hat n + \sin\alpha\,(\cos\theta_l\, t_1 + \sin\theta_l\, t_2),
        \qquad \theta_l = 2\pi l / L \quad (d = 3),

    the cone inscribed in the circular cone of half-angle :math:`\alpha = \tan^{-1}\mu` about
    the inward normal :math:`\hat n` (the direction the finger pushes). ``t_1`` is ``tangent``
    projected onto the tangent plane (default: any), ``t_2 = n x t_1``. In the plane
    (``d = 2``) the ``L`` edges fan evenly from :math:`\hat n + \mu t` to :math:`\hat n - \mu t`
    with the project's tangent :math:`t = (n_y, -n_x)` (``L = 3`` adds the normal itself; the
    cone is the same for every ``L``, and ``L >= 3`` is required in the plane as in space).

    Parameters
    ----------
    inward_normal:
        :math:`\hat n` (2 or 3 components, normalized here).
    alpha, mu:
        Friction angle, or coefficient :math:`\mu = \tan\alpha` (exactly one of them).
    edges:
        ``L >= 3``.
    """
    n = _finite_array(inward_normal, "inward_normal", "a vector of length 2 or 3").reshape(-1)
    if n.shape[0] not in (2, 3) or np.linalg.norm(n) <= EDGE_TOL:
        raise InputError("inward_normal", inward_normal, "a non-zero vector of length 2 or 3")
    n = n / np.linalg.norm(n)
    if (alpha is None) == (mu is None):
        raise InputError("alpha/mu", (alpha, mu), "exactly one of the friction angle or mu")
    if alpha is None:
        mu_v = real_number(mu, "mu", "a finite coefficient of friction >= 0")
        if mu_v < 0:
            raise InputError("mu", mu, "a finite coefficient of friction >= 0")
        alpha = float(np.arctan(mu_v))
    alpha = real_number(alpha, "alpha", "a friction angle in [0, pi/2)")
    if not 0 <= alpha < np.pi / 2:
        raise InputError("alpha", alpha, "a friction angle in [0, pi/2)")
    if (not is_integer(edges)
            or edges < MIN_CONE_EDGES):
        raise InputError("edges", edges, f"an integer >= {MIN_CONE_EDGES}")
    L = int(edges)
    if n.shape[0] == 2:
        t = tangent_of(n)
        angles = np.linspace(alpha, -alpha, L)
        return np.cos(angles) * n[:, None] + np.sin(angles) * t[:, None]
    if tangent is None:
        helper = np.eye(3)[int(np.argmin(np.abs(n)))]
    else:
        helper = _finite_array(tangent, "tangent", "a vector of length 3").reshape(3)
    t1 = helper - (helper @ n) * n
    if np.linalg.norm(t1) <= EDGE_TOL:
        raise InputError("tangent", tangent, "a direction not parallel to the normal")
    return _cone3(n, t1 / np.linalg.norm(t1), float(alpha), L)


def _cone3(n: np.ndarray, t1: np.ndarray, alpha: float, L: int) -> np.ndarray:
    """Edges of the spatial cone about unit ``n`` with unit tangent ``t1`` (no checks)."""
    t2 = _cross3(n, t1)
    th = 2.0 * np.pi * np.arange(L) / L
    return (
        np.cos(alpha) * n[:, None]
        + np.sin(alpha) * (np.cos(th) * t1[:, None] + np.sin(th) * t2[:, None])
    )


def revolute_jacobian(
    joint_positions: Sequence[Any], joint_axes: Sequence[Any] | None, point: Any, link: int
) -> np.ndarray:
    r"""Jacobian of a point on link ``link`` of a serial chain of revolute joints.

    Column ``k`` is :math:`a_k \times (p - q_k)` for ``k <= link`` (space) or
    :math:`\perp(p - q_k) = (-(p-q_k)_y, (p-q_k)_x)` (plane, counterclockwise joints), and zero
    for joints distal to the link. Link ``k`` is moved by joints ``0..k``.

    Parameters
    ----------
    joint_positions:
        :math:`q_k`, one point per joint (d,).
    joint_axes:
        Unit axes :math:`a_k` (space only; ``None`` in the plane).
    point:
        :math:`p` on the link.
    link:
        Index of the link carrying the point (0 = the proximal link).
    """
    Q = _finite_array(joint_positions, "joint_positions", "a list of joint positions")
    p = _finite_array(point, "point", "a point").reshape(-1)
    if Q.ndim != 2 or Q.shape[1] != p.shape[0] or p.shape[0] not in (2, 3):
        raise InputError("joint_positions", Q.shape, f"(n, {p.shape[0]}) joint positions")
    n = Q.shape[0]
    if not 0 <= int(link) < n:
        raise InputError("link", link, f"a link index in [0, {n})")
    J = np.zeros((p.shape[0], n))
    if p.shape[0] == 2:
        for k in range(int(link) + 1):
            r = p - Q[k]
            J[:, k] = (-r[1], r[0])
        return J
    if joint_axes is None:
        raise InputError("joint_axes", None, "one axis per joint for a spatial chain")
    A = _finite_array(joint_axes, "joint_axes", "(n, 3) joint axes")
    if A.shape != (n, 3):
        raise InputError("joint_axes", A.shape, f"({n}, 3) joint axes")
    for k in range(int(link) + 1):
        a = A[k] / np.linalg.norm(A[k])
        J[:, k] = _cross3(a, p - Q[k])
    return J

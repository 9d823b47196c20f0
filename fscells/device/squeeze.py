r"""A squeeze of the two-palm device as an FS-cell contact system (``notes/squeeze-jamming.md``).

The part rests on edge ``I`` of palm ``P``, ``P`` horizontal (the baseline of the node's region,
tilt :math:`\beta = -\epsilon_P(\pi - \phi)/2`), and touches the other palm ``Q`` at one vertex,
in the two-palm contact pose of :func:`quasistatic.palms.manipulator.contact_pose`. Coordinates
are those of that pose: hinge at the origin, gravity along -y, ``P`` along the x axis (the
library's tilt convention at the baseline). A *closing* squeeze keeps :math:`\theta` and ``P``
fixed and turns ``Q`` about the hinge so that :math:`\phi` decreases (Thm. 6's slope
:math:`d\beta/d\phi = \epsilon/2`)::

        P = right (P horizontal along +x)           P = left (the mirror image)

          Q = left palm, at angle phi                   Q = right palm, at angle pi - phi
           \  closing: clockwise                                closing: ccw  /
            \      *  <- touching vertex                 touching vertex -> *  /
             \   /   \                                                   /   \/
              \ /part \                                                 /part /
        -------o=======*=====> x                           <====*=======o-------
             hinge   edge I on P                         edge I on P   hinge

As a contact system (:mod:`fscells.system`): the part is the object (weight 1 at its CG); ``P``
and ``Q`` are revolute joints at the hinge, both position-controlled, ``P`` at rest and ``Q`` at
the closing velocity (``Q`` = left turns clockwise, ``-1``; ``Q`` = right counterclockwise,
``+1``); three sliding contacts with the palms' friction :math:`\mu`: the vertices of edge ``I``
on ``P`` (the one nearer the hinge first) and the touching vertex on ``Q``. The sliding
directions come from the planned motion through eq. (4) (:mod:`fscells.kinematics`).

Degenerate configurations are reported with a reason, not analysed as a squeeze: a vertex at the
hinge (vertex-vertex: the part's vertex against the palms' common vertex), an edge flat on ``Q``
(two vertices touch it) and the flat floor :math:`\phi = \pi`. An *opening* squeeze breaks the
contact with ``Q``: it cannot jam (its ``Q`` contact is ``breaking``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from quasistatic.errors import InputError
from quasistatic.numbers import is_real
from quasistatic.palms.manipulator import (
    CONTACT_TOL,
    FLAT_TOL,
    baseline_tilt,
    check_opening,
    check_palm,
    contact_pose,
    other_palm,
    resting_orientation,
)
from quasistatic.part import Part, require_part

from ..analysis import FSCellReport, analyze
from ..planar import LinkEdgeContact, RevoluteChain, planar_system
from ..system import ContactSystem, Joint

__all__ = [
    "MU_JAM_MAX",
    "CLOSING_SPEED",
    "HINGE_ROUNDOFF",
    "HINGE_BEHIND_TOL",
    "SqueezeContact",
    "SqueezeConfiguration",
    "SqueezeResult",
    "squeeze_configuration",
    "squeeze_system",
    "squeeze",
    "check_mu",
]

#: mu_jam is searched on (0, MU_JAM_MAX]: a closing squeeze that is first-order stable for every
#: mu up to this value has ``mu_jam = None``. Ten is far beyond the friction of any palm.
MU_JAM_MAX = 10.0

#: The closing speed of Q (rad per unit time). Only its sign enters the analysis.
CLOSING_SPEED = 1.0

#: Round-off of the contact pose, relative to the part's size and divided by sin(phi): the pose
#: comes from a 2 x 2 solve of determinant sin(phi), so near phi = pi its vertices carry an
#: error of ~eps * size / sin(phi) (7e-5 of the size at pi - 1e-12). A vertex within that (or
#: CONTACT_TOL * size, the larger) of the hinge is at the hinge. 16 ulps: above the
#: ~0.3 ulp * size / sin(phi) observed.
HINGE_ROUNDOFF = 16.0 * np.finfo(float).eps

#: A vertex that touches a palm's line behind the hinge by at most this (times the part's size)
#: is at the hinge: the palm is a ray from the hinge, so only round-off of the pose puts a
#: touching vertex there (seen: 3e-9 of the size at an opening where an edge lies flat on Q
#: from the hinge). Far below any vertex spacing of a valid part.
HINGE_BEHIND_TOL = 1e-7


def check_mu(mu: Any, field: str = "mu") -> float:
    """A friction coefficient: a finite number >= 0."""
    if not is_real(mu):
        raise InputError(field, mu, "a friction coefficient >= 0")
    v = float(mu)
    if not math.isfinite(v) or v < 0.0:
        raise InputError(field, mu, "a finite friction coefficient >= 0")
    return v


@dataclass(frozen=True)
class SqueezeContact:
    """One contact of the squeeze: ``vertex`` is the part's input vertex index, ``hull`` its
    hull index, ``point`` its position in the baseline pose (hinge at the origin)."""

    name: str
    palm: str
    vertex: int
    hull: int
    point: tuple[float, float]

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.name, "palm": self.palm, "vertex": self.vertex,
                "point": list(self.point)}


@dataclass(frozen=True)
class SqueezeConfiguration:
    r"""The part on edge ``edge`` of ``palm`` (horizontal) touching the other palm at ``opening``.

    ``contacts``: edge I's vertex nearer the hinge, the other one, then the vertices touching
    ``Q`` (one, unless degenerate). ``vertices`` and ``cg`` are the baseline pose (hull order).
    ``canonical`` is :math:`(a, b, r, g)` of the derivation (``notes/squeeze-jamming.md``): with
    ``P`` mirrored onto the right palm if it is the left one, the x of the near and far contact,
    the distance of the touching vertex from the hinge and the CG's x; None when degenerate.
    """

    part: Part
    edge: int
    palm: str
    opening: float
    tilt: float
    theta: float
    vertices: np.ndarray
    cg: tuple[float, float]
    contacts: tuple[SqueezeContact, ...]
    degenerate: str | None
    canonical: tuple[float, float, float, float] | None

    @property
    def other(self) -> str:
        return other_palm(self.palm)

    @property
    def touching(self) -> tuple[int, ...]:
        """Hull indices of the vertices touching the other palm."""
        return tuple(c.hull for c in self.contacts[2:])


def _edge_index(part: Part, edge: Any) -> int:
    e = part.edge(edge).index
    if not part.edges[e].stable:
        raise InputError("edge", edge, "a stable edge (stable edges: "
                         + ", ".join(str(i) for i in part.stable_edges) + ")")
    return e


def squeeze_configuration(part: Part, edge: Any, palm: Any, opening: Any) -> SqueezeConfiguration:
    """The squeeze configuration of ``part`` on stable ``edge`` of ``palm`` at ``opening``.

    Bad input raises InputError: not a Part, an edge index out of range or an unstable edge, a
    palm other than "left"/"right", an opening outside (0, pi].
    """
    require_part(part)
    e = _edge_index(part, edge)
    pm = check_palm(palm)
    phi = check_opening(opening)
    beta = baseline_tilt(pm, phi)
    theta = resting_orientation(part, e, pm, phi, beta)
    pose = contact_pose(part, theta, phi, beta)
    m = len(part.hull_indices)
    first, second = e, (e + 1) % m
    near, far = (first, second) if pm == "right" else (second, first)
    v = pose.vertices
    cg = (float(pose.cg[0]), float(pose.cg[1]))
    flat_floor = math.pi - phi <= FLAT_TOL
    if flat_floor:  # the position along the floor is free: edge I's near vertex at the hinge
        shift = v[near].copy()
        v = v - shift
        cg = (cg[0] - float(shift[0]), cg[1] - float(shift[1]))
    q = other_palm(pm)

    def contact(k: int, on: str, tag: str) -> SqueezeContact:
        p = (float(v[k][0]) + 0.0, float(v[k][1]) + 0.0)
        return SqueezeContact(f"{on}-{tag}", on, int(part.hull_indices[k]), k, p)

    degenerate = None
    touch: list[int] = []
    if flat_floor:
        degenerate = ("opening pi: the palms form one floor, the other palm does not press the "
                      "part")
    else:
        tol = max(CONTACT_TOL, HINGE_ROUNDOFF / math.sin(phi)) * part.size
        touch = list(pose.left_vertices if q == "left" else pose.right_vertices)
        # a vertex at the hinge, or one touching a palm at most HINGE_BEHIND_TOL behind it
        # (round-off of the pose), is at the hinge: it is put there, where both palms' links
        # start; a vertex on Q's line farther behind the hinge does not touch the palm (near
        # pi the two palms' lines nearly coincide)
        behind = max(tol, HINGE_BEHIND_TOL * part.size)
        along = [(k, pm) for k in (near, far)] + [(k, q) for k in touch]
        at_hinge = sorted({k for k in range(m) if float(np.hypot(*v[k])) <= tol}
                          | {k for k, on in along
                             if -behind <= _along_palm(v[k], on, pm, phi) <= tol})
        touch = [k for k in touch if _along_palm(v[k], q, pm, phi) >= -behind]
        if not touch and at_hinge:
            touch = at_hinge[:1]
        if at_hinge:
            v = v.copy()
            v[at_hinge] = 0.0
        if len(touch) > 1:
            flat = pose.left_edge if q == "left" else pose.right_edge
            degenerate = (f"edge-edge: edge {flat} lies flat on the {q} palm (two vertices "
                          "touch it, not one)" + (", from the hinge" if at_hinge else ""))
        elif at_hinge:
            k = at_hinge[0]
            degenerate = (f"vertex-vertex at the hinge: vertex {part.hull_indices[k]} touches "
                          "both palms at their common vertex (the part is at the hinge)")
    contacts = [contact(near, pm, "near"), contact(far, pm, "far")]
    contacts += [contact(k, q, "touch" if len(touch) == 1 else f"touch{n + 1}")
                 for n, k in enumerate(touch)]
    canonical = None
    if degenerate is None:
        sx = 1.0 if pm == "right" else -1.0
        k = contacts[2].hull
        canonical = (sx * float(v[near][0]), sx * float(v[far][0]),
                     float(np.hypot(*v[k])), sx * cg[0])
    return SqueezeConfiguration(part, e, pm, phi, beta, float(theta), v, cg, tuple(contacts),
                                degenerate, canonical)


def _along_palm(point: np.ndarray, palm: str, rest: str, phi: float) -> float:
    """Coordinate of ``point`` along ``palm``'s ray from the hinge, in the baseline pose of
    ``rest`` (negative: behind the hinge)."""
    a = _palm_angle(palm, rest, phi)
    return float(point[0]) * math.cos(a) + float(point[1]) * math.sin(a)


def _palm_angle(palm: str, rest: str, phi: float) -> float:
    """World angle of ``palm``'s ray in the baseline pose of ``rest``."""
    if palm == rest:
        return 0.0 if rest == "right" else math.pi
    return phi if rest == "right" else math.pi - phi


def squeeze_system(config: SqueezeConfiguration, mu: Any, closing: bool = True) -> ContactSystem:
    """The contact system of ``config`` at friction ``mu`` (module docstring); an opening squeeze
    (``closing=False``) has its contacts with ``Q`` breaking."""
    f = check_mu(mu)
    pm, q = config.palm, config.other
    world = Part.create(config.vertices, cg=config.cg, name=config.part.name)
    reach = float(np.max(np.hypot(config.vertices[:, 0], config.vertices[:, 1])))
    length = 2.0 * reach + config.part.size
    chains = [RevoluteChain((pm,), (0.0, 0.0), (_palm_angle(pm, pm, config.opening),), (length,)),
              RevoluteChain((q,), (0.0, 0.0), (_palm_angle(q, pm, config.opening),), (length,))]
    speed = (-CLOSING_SPEED if q == "left" else CLOSING_SPEED) * (1.0 if closing else -1.0)
    joints = [Joint(pm, "position", velocity=0.0), Joint(q, "position", velocity=speed)]
    specs = []
    for c in config.contacts:
        on_q = c.palm == q
        mode = "breaking" if on_q and not closing else "sliding"
        specs.append(LinkEdgeContact(c.name, 1 if on_q else 0, 0, c.hull, f, interaction=mode))
    system = planar_system(world, 1.0, chains, specs, joints)
    if config.degenerate is not None:
        system = system._replace(geometry_violations=(config.degenerate,))
    return system


@dataclass(frozen=True)
class SqueezeResult:
    """A squeeze's verdict (``to_dict``: the ``fscells squeeze`` JSON).

    ``first_order_stable`` and ``jamming_possible`` are the report's (Thm. 3, Thm. 2); for an
    opening squeeze ``first_order_stable`` is None and ``jamming_possible`` False (the contact
    with Q breaks); a degenerate closing squeeze is not stable and its jamming is undefined
    (None). ``mu_jam`` comes from the symbolic route (:func:`fscells.device.mu_jam`):
    None for an opening or degenerate squeeze, or when stable for every mu up to MU_JAM_MAX.
    """

    config: SqueezeConfiguration
    mu: float
    closing: bool
    system: ContactSystem
    report: FSCellReport
    first_order_stable: bool | None
    jamming_possible: bool | None
    mu_jam: float | None

    @property
    def degenerate(self) -> str | None:
        return self.config.degenerate

    def to_dict(self) -> dict[str, Any]:
        c = self.config
        return {"part": c.part.name, "edge": c.edge, "palm": c.palm, "opening": c.opening,
                "mu": self.mu, "closing": self.closing,
                "contacts": [k.to_dict() for k in c.contacts],
                "first_order_stable": self.first_order_stable,
                "jamming_possible": self.jamming_possible, "mu_jam": self.mu_jam,
                "degenerate": c.degenerate, "report": self.report.to_dict()}


def squeeze(part: Part, edge: Any, palm: Any, opening: Any, mu: Any,
            closing: bool = True) -> SqueezeResult:
    """Analyse the closing (or opening) squeeze of ``part`` on ``edge`` of ``palm`` at ``opening``.

    >>> from quasistatic import builtin_part
    >>> r = squeeze(builtin_part("rectangle-3x2"), 0, "right", 1.2, 0.5)
    >>> r.first_order_stable, r.jamming_possible, round(r.mu_jam, 6) == round(math.tan(0.6), 6)
    (True, False, True)
    """
    config = squeeze_configuration(part, edge, palm, opening)
    f = check_mu(mu)
    system = squeeze_system(config, f, closing)
    report = analyze(system)
    if not closing:
        return SqueezeResult(config, f, False, system, report, None, False, None)
    if config.degenerate is not None:  # never stable (geometry_violations); jamming undefined
        return SqueezeResult(config, f, True, system, report, False, None, None)
    from .mu_jam import mu_jam

    return SqueezeResult(config, f, True, system, report, report.first_order_stable,
                         report.jamming_possible, mu_jam(config))

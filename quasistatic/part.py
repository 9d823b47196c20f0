r"""Planar rigid parts: polygon, center of gravity, radius of gyration, hull edges.

Conventions (binding for the whole project)
-------------------------------------------
* Vertices are given counterclockwise, in the part's *input frame*.
* Only the convex hull touches a palm. The hull keeps the input order of its vertices;
  **edge i joins hull vertex i to hull vertex i+1 (mod m)**.
* An edge resting on a palm, part above it, has its first vertex on the left::

        part above the palm
      ___________________
     |                   |
     |        CG         |
     |___________________|
     a = first vertex     b = second vertex      (edge a -> b, counterclockwise)
    ======================================= palm

* An edge is *stable* when the foot of the CG on the edge's line lies strictly inside the edge.

Example
-------
>>> part = builtin_part("rectangle-3x2")
>>> [e.stable for e in part.edges]
[True, True, True, True]
>>> part.cg.tolist(), round(part.radius_of_gyration**2, 6)   # (3^2 + 2^2) / 12
([1.5, 1.0], 1.083333)
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .errors import InputError
from .files import read_json_file
from .numbers import is_integer, real_array, real_number

__all__ = [
    "Edge",
    "Part",
    "BUILTIN_PARTS",
    "builtin_part",
    "load_part",
    "part_from_dict",
    "require_part",
    "GEOMETRY_TOL",
    "COORDINATE_LIMIT",
    "MAX_VERTICES",
    "MIN_RADIUS_RATIO",
]

#: Relative tolerance for geometric predicates (zero area, duplicate vertices, collinear hull
#: vertices, the CG's foot at an edge's end). Coordinates are O(1)-O(100) doubles built from a few
#: arithmetic operations, so anything within 1e-9 of the part's size is round-off, not geometry.
GEOMETRY_TOL = 1e-9

#: Largest |coordinate| and smallest size (largest coordinate extent) of a part. The second moments
#: and the self-intersection test multiply four coordinate differences, which overflow a double
#: (1.8e308) or underflow it (2.2e-308) beyond about 1e+-77; 1e70 keeps a margin on both sides.
COORDINATE_LIMIT = 1e70

#: Most vertices of a part. Validation compares every pair of vertices and edges (quadratic), and
#: the analyses grow with the hull's size; at GEOMETRY_TOL the convex hull of a regular n-gon of
#: size 2 keeps every vertex up to n ~ 2000 (the turn at a vertex, ~(2 pi / n)^3, must exceed
#: GEOMETRY_TOL times the size squared), so 1,000 leaves a margin of 8 in that turn.
MAX_VERTICES = 1000

#: Smallest radius of gyration, relative to the part's size. The motion LPs divide moments by
#: rho: below ~1e-7 of the size their constraints span more than 14 orders of magnitude and the
#: solvers certify no motion at all; 1e-4 keeps a margin (a lamina's rho is at least ~0.2 of its
#: size).
MIN_RADIUS_RATIO = 1e-4


@dataclass(frozen=True)
class Edge:
    """One edge of a part's convex hull.

    Attributes
    ----------
    index:
        Edge number i (joins hull vertex i to hull vertex i+1 mod m).
    vertices:
        Indices ``(a, b)`` of its two endpoints in the part's *input* vertex list.
    start, end:
        The endpoints' coordinates in the input frame (first and second vertex).
    stable:
        Whether the CG's foot on the edge's line lies strictly inside the edge.
    foot:
        Arc-length position of the CG's foot along the edge, measured from ``start``.
    height:
        Distance from the edge's line to the CG (> 0 for a CG inside the hull).
    """

    index: int
    vertices: tuple[int, int]
    start: np.ndarray
    end: np.ndarray
    stable: bool
    foot: float
    height: float

    @property
    def length(self) -> float:
        return float(np.linalg.norm(self.end - self.start))

    @property
    def direction(self) -> np.ndarray:
        """Unit vector from the first to the second vertex."""
        d = self.end - self.start
        return d / np.linalg.norm(d)

    @property
    def inward_normal(self) -> np.ndarray:
        """Unit normal pointing into the part (left of the counterclockwise edge)."""
        d = self.direction
        return np.array([-d[1], d[0]])

    def to_dict(self) -> dict[str, Any]:
        return {
            "edge": self.index,
            "vertices": list(self.vertices),
            "stable": self.stable,
            "length": self.length,
            "foot": self.foot,
            "height": self.height,
        }


@dataclass(frozen=True)
class Part:
    """A planar polygonal part.

    Parameters
    ----------
    vertices:
        ``(n, 2)`` array, counterclockwise, input frame.
    cg:
        Center of gravity; default: the area centroid.
    radius_of_gyration:
        rho, with polar moment of inertia ``I = m rho^2`` about the CG; default: a uniform lamina.
    name:
        A label used in reports.

    Build with :func:`Part.create` (validating) rather than the raw constructor.
    """

    name: str
    vertices: np.ndarray
    cg: np.ndarray
    radius_of_gyration: float
    hull_indices: tuple[int, ...]
    edges: tuple[Edge, ...] = field(repr=False)

    # ------------------------------------------------------------------ construction
    @classmethod
    def create(
        cls,
        vertices: Any,
        cg: Any = None,
        radius_of_gyration: float | None = None,
        name: str = "part",
    ) -> Part:
        """Validate the input and build a part (see the class docstring for the arguments)."""
        v = _as_vertices(vertices)
        scale = float(np.max(np.ptp(v, axis=0)))
        if scale <= 0.0:
            raise InputError("part.vertices", v.tolist(), "a polygon of non-zero area")
        if scale < 1.0 / COORDINATE_LIMIT or float(np.max(np.abs(v))) > COORDINATE_LIMIT:
            raise InputError("part.vertices", v.tolist(),
                             f"coordinates within +-{COORDINATE_LIMIT:g} and a size of at least "
                             f"{1.0 / COORDINATE_LIMIT:g}")
        _check_duplicates(v, scale)
        _check_simple(v, scale)
        area, centroid, polar = _area_moments(v)
        if abs(area) <= GEOMETRY_TOL * scale * scale:
            raise InputError("part.vertices", v.tolist(), "a polygon of non-zero area")
        if area < 0:
            raise InputError(
                "part.vertices", v.tolist(), "vertices in counterclockwise order (signed area > 0)"
            )
        hull = _hull_in_input_order(v, scale)
        if cg is None:
            g = centroid
        else:
            g = real_array(cg, "part.cg", "a finite point [x, y]", COORDINATE_LIMIT)
            if g.shape != (2,):
                raise InputError("part.cg", cg, "a finite point [x, y]")
        if radius_of_gyration is None:
            # Uniform lamina: polar moment about the CG by the parallel-axis theorem.
            rho2 = polar / area + float(np.dot(g - centroid, g - centroid))
            rho = math.sqrt(rho2)
        else:
            rho = real_number(radius_of_gyration, "part.radius_of_gyration",
                              "a finite number > 0")
            if rho <= 0:
                raise InputError("part.radius_of_gyration", radius_of_gyration,
                                 "a finite number > 0")
            if rho < MIN_RADIUS_RATIO * scale:
                raise InputError("part.radius_of_gyration", radius_of_gyration,
                                 f"at least {MIN_RADIUS_RATIO:g} times the part's size {scale:g} "
                                 "(MIN_RADIUS_RATIO)")
        hv = v[list(hull)]
        if not _strictly_inside_convex(hv, g, scale):
            raise InputError(
                "part.cg", g.tolist(), "a point strictly inside the part's convex hull"
            )
        edges = []
        m = len(hull)
        for i in range(m):
            a, b = hull[i], hull[(i + 1) % m]
            pa, pb = v[a], v[b]
            d = pb - pa
            length = math.hypot(float(d[0]), float(d[1]))
            u = d / length
            gp = g - pa
            s = float(u[0] * gp[0] + u[1] * gp[1])
            h = float(u[0] * gp[1] - u[1] * gp[0])
            tol = GEOMETRY_TOL * scale
            stable = tol < s < length - tol
            edges.append(Edge(i, (a, b), pa.copy(), pb.copy(), stable, s, h))
        v.setflags(write=False)
        g = g.copy()
        g.setflags(write=False)
        return cls(str(name), v, g, rho, tuple(hull), tuple(edges))

    # ------------------------------------------------------------------ queries
    @property
    def hull_vertices(self) -> np.ndarray:
        """``(m, 2)`` hull vertices in input order (hull vertex i starts edge i)."""
        return self.vertices[list(self.hull_indices)]

    @property
    def stable_edges(self) -> tuple[int, ...]:
        return tuple(e.index for e in self.edges if e.stable)

    @property
    def size(self) -> float:
        """A length scale: the larger side of the bounding box."""
        return float(np.max(np.ptp(self.vertices, axis=0)))

    def edge(self, i: Any) -> Edge:
        """Edge ``i``, with a precise error for an index out of range."""
        m = len(self.edges)
        if not is_integer(i) or not 0 <= int(i) < m:
            raise InputError("edge", i, f"an integer edge index in [0, {m - 1}]")
        return self.edges[int(i)]

    def transformed(self, angle: float = 0.0, offset: Any = (0.0, 0.0), scale: float = 1.0) -> Part:
        """The same part rotated by ``angle`` (rad, ccw), scaled, then translated.

        The CG moves with the part and rho scales with it, so every frame-free quantity
        (mu_crit, stability, the transition graph) is unchanged.
        """
        c, s = math.cos(angle), math.sin(angle)
        rot = np.array([[c, -s], [s, c]]) * float(scale)
        off = np.asarray(offset, dtype=float)
        return Part.create(
            self.vertices @ rot.T + off,
            cg=rot @ self.cg + off,
            radius_of_gyration=self.radius_of_gyration * abs(float(scale)),
            name=self.name,
        )

    def mirrored(self) -> Part:
        """The mirror image in the y axis, vertices re-ordered to stay counterclockwise.

        Input vertex k of the mirror is input vertex (n-1-k) of the original reflected, so the
        mirror's edge sequence is the original's reversed: a left-palm problem becomes a
        right-palm one.
        """
        flip = np.array([-1.0, 1.0])
        v = (self.vertices * flip)[::-1]
        return Part.create(
            v, cg=self.cg * flip, radius_of_gyration=self.radius_of_gyration, name=self.name
        )

    def to_dict(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "vertices": self.vertices.tolist(),
            "cg": self.cg.tolist(),
            "radius_of_gyration": self.radius_of_gyration,
            "hull": list(self.hull_indices),
            "edges": [e.to_dict() for e in self.edges],
        }


# ---------------------------------------------------------------------- built-in parts
def _regular(n: int, start_deg: float) -> list[list[float]]:
    return [
        [
            math.cos(math.radians(start_deg + 360.0 * k / n)),
            math.sin(math.radians(start_deg + 360.0 * k / n)),
        ]
        for k in range(n)
    ]


BUILTIN_PARTS: dict[str, dict[str, Any]] = {
    # width 3 (edges 0 and 2, "side a"), height 2 (edges 1 and 3, "side b"), as in Table 4.3
    "rectangle-3x2": {"vertices": [[0, 0], [3, 0], [3, 2], [0, 2]]},
    "square": {"vertices": [[0, 0], [1, 0], [1, 1], [0, 1]]},
    # equilateral, side 1, edge 0 along the x axis
    "triangle": {"vertices": [[0, 0], [1, 0], [0.5, math.sqrt(3) / 2]]},
    # regular, circumradius 1, edge 0 horizontal at the bottom
    "hexagon": {"vertices": _regular(6, -120.0)},
}


def require_part(part: Any, field: str = "part") -> Part:
    """``part`` itself if it is a :class:`Part`; else an :class:`~quasistatic.errors.InputError`
    naming ``field`` and the type given.

    >>> require_part(builtin_part("triangle")).name
    'triangle'
    >>> require_part([[0, 0], [1, 0], [0, 1]])
    Traceback (most recent call last):
    ...
    quasistatic.errors.InputError: part: got 'list', expected a quasistatic.Part
    """
    if not isinstance(part, Part):
        raise InputError(field, type(part).__name__, "a quasistatic.Part")
    return part


def builtin_part(name: str) -> Part:
    """A built-in part by name: one of :data:`BUILTIN_PARTS`."""
    if name not in BUILTIN_PARTS:
        raise InputError("part", name, "a built-in part name (" + ", ".join(BUILTIN_PARTS) + ")")
    return part_from_dict({"name": name, **BUILTIN_PARTS[name]})


def part_from_dict(doc: Any, source: str = "part") -> Part:
    """Build a part from ``{"name", "vertices", "cg"?, "radius_of_gyration"?}`` (a JSON doc)."""
    if not isinstance(doc, dict):
        raise InputError(source, type(doc).__name__, 'a JSON object {"name": ..., "vertices": ...}')
    if "vertices" not in doc:
        raise InputError(f"{source}.vertices", None, "a list of [x, y] pairs")
    unknown = set(doc) - {"name", "vertices", "cg", "radius_of_gyration"}
    if unknown:
        raise InputError(
            source, sorted(unknown), 'only the keys "name", "vertices", "cg", "radius_of_gyration"'
        )
    rho = doc.get("radius_of_gyration")
    if rho is not None:
        rho = real_number(rho, "part.radius_of_gyration", "a finite number > 0")
    name = doc.get("name", "part")
    if not isinstance(name, str):
        raise InputError("part.name", name, "a string")
    return Part.create(doc["vertices"], doc.get("cg"), rho, name)


def load_part(spec: str) -> Part:
    """A built-in part by name, or a part read from a JSON file path.

    The file holds one JSON object: ``"vertices"`` (required: ``[[x, y], ...]``,
    counterclockwise), ``"name"`` (default ``"part"``), ``"cg"`` (default: the area centroid) and
    ``"radius_of_gyration"`` (default: that of a uniform lamina about the CG), as in
    :func:`part_from_dict`. A missing file is an :class:`InputError` saying "no such file".
    """
    if not isinstance(spec, str):
        raise InputError("part", spec, "a built-in part name or a JSON file path (a string)")
    if spec in BUILTIN_PARTS:
        return builtin_part(spec)
    if not os.path.isfile(spec):
        why = "not a file" if os.path.exists(spec) else "no such file"
        raise InputError(
            "part",
            spec,
            f"a part file ({why}: {spec!r}) or a built-in part name ("
            + ", ".join(BUILTIN_PARTS) + "; `quasistatic parts` lists them)",
        )
    return part_from_dict(read_json_file(spec, "part file"))


# ---------------------------------------------------------------------- geometry helpers
def _as_vertices(vertices: Any) -> np.ndarray:
    if isinstance(vertices, (list, tuple, np.ndarray)) and len(vertices) > MAX_VERTICES:
        raise InputError("part.vertices", f"{len(vertices)} vertices",
                         f"at most {MAX_VERTICES} vertices (MAX_VERTICES)")
    v = real_array(vertices, "part.vertices", "a list of [x, y] number pairs")
    if v.ndim != 2 or v.shape[1] != 2:
        raise InputError("part.vertices", vertices, "a list of [x, y] number pairs")
    if v.shape[0] < 3:
        raise InputError("part.vertices", f"{v.shape[0]} vertices", "at least 3 vertices")
    return v


def _check_duplicates(v: np.ndarray, scale: float) -> None:
    diff = v[:, None, :] - v[None, :, :]
    close = np.triu(np.einsum("ijk,ijk->ij", diff, diff) <= (GEOMETRY_TOL * scale) ** 2, 1)
    if np.any(close):
        i, j = (int(k) for k in np.argwhere(close)[0])
        raise InputError(
            "part.vertices", f"vertex {j} {v[j].tolist()} repeats vertex {i}", "distinct vertices"
        )


def _check_simple(v: np.ndarray, scale: float) -> None:
    """Reject a self-intersecting polygon: two non-adjacent edges that properly cross.

    Its "hull in input order" would not be the counterclockwise hull, and its signed area and
    centroid would not be the lamina's. Vectorized orientation test over all edge pairs.
    """
    n = len(v)
    if n < 4:
        return
    a, b = v, v[np.r_[1:n, 0]]
    i, j = np.triu_indices(n, 2)
    keep = ~((i == 0) & (j == n - 1))  # edges n-1 and 0 are adjacent
    i, j = i[keep], j[keep]
    tol = GEOMETRY_TOL * scale * scale

    def orient(p, q, r):
        return (q[:, 0] - p[:, 0]) * (r[:, 1] - p[:, 1]) - (q[:, 1] - p[:, 1]) * (r[:, 0] - p[:, 0])

    d1 = orient(a[i], b[i], a[j])
    d2 = orient(a[i], b[i], b[j])
    d3 = orient(a[j], b[j], a[i])
    d4 = orient(a[j], b[j], b[i])
    cross = (d1 * d2 < -tol * tol) & (d3 * d4 < -tol * tol)
    if np.any(cross):
        k = int(np.flatnonzero(cross)[0])
        raise InputError(
            "part.vertices",
            f"edge {int(i[k])} crosses edge {int(j[k])}",
            "a simple polygon (no self-intersections)",
        )


def _area_moments(v: np.ndarray) -> tuple[float, np.ndarray, float]:
    """Signed area A, area centroid c and polar second moment J_c about c (shoelace formulas).

    The sums are taken about the vertex mean o (then J_c = J_o - A |c - o|^2): about the world
    origin they cancel catastrophically for a small part far from it (size 1e-3 at 1e3 lost the
    centroid, size 1 at 1e8 gave a negative rho^2).
    """
    o = v.mean(axis=0)
    x, y = v[:, 0] - o[0], v[:, 1] - o[1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cross = x * yn - xn * y
    area = 0.5 * float(np.sum(cross))
    if area == 0.0:
        return 0.0, o.copy(), 0.0
    cx = float(np.sum((x + xn) * cross)) / (6.0 * area)
    cy = float(np.sum((y + yn) * cross)) / (6.0 * area)
    ixx = float(np.sum((y * y + y * yn + yn * yn) * cross)) / 12.0
    iyy = float(np.sum((x * x + x * xn + xn * xn) * cross)) / 12.0
    return area, np.array([cx, cy]) + o, ixx + iyy - area * (cx * cx + cy * cy)


def _hull_in_input_order(v: np.ndarray, scale: float) -> list[int]:
    """Indices of the strictly convex hull vertices, in input order (Andrew's monotone chain)."""
    order = sorted(range(len(v)), key=lambda k: (v[k, 0], v[k, 1]))
    tol = GEOMETRY_TOL * scale * scale

    def turn(o: int, a: int, b: int) -> float:
        return float(
            (v[a, 0] - v[o, 0]) * (v[b, 1] - v[o, 1]) - (v[a, 1] - v[o, 1]) * (v[b, 0] - v[o, 0])
        )

    lower: list[int] = []
    for k in order:
        while len(lower) >= 2 and turn(lower[-2], lower[-1], k) <= tol:
            lower.pop()
        lower.append(k)
    upper: list[int] = []
    for k in reversed(order):
        while len(upper) >= 2 and turn(upper[-2], upper[-1], k) <= tol:
            upper.pop()
        upper.append(k)
    on_hull = set(lower[:-1] + upper[:-1])
    return [k for k in range(len(v)) if k in on_hull]


def _strictly_inside_convex(hv: np.ndarray, p: np.ndarray, scale: float) -> bool:
    d = hv[np.r_[1 : len(hv), 0]] - hv
    w = p - hv
    cross = d[:, 0] * w[:, 1] - d[:, 1] * w[:, 0]
    return bool(np.all(cross > GEOMETRY_TOL * scale * np.hypot(d[:, 0], d[:, 1])))

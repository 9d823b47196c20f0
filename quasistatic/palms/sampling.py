"""Seeded random parts and palm control points, for tests, benchmarks and robustness studies.

Both draw from a caller-owned ``numpy.random.Generator`` in a fixed order, so a given seed gives
the same parts wherever they are used (the seeds in the tests pin the cases).

* :func:`random_part`: ``n`` sorted random angles, radii in [0.5, 1.5]; unless ``uniform``, the
  CG is moved 40 % of the way toward a random point of the hull (Dirichlet weights on the hull
  vertices), which creates unstable edges. Retries on outlines :class:`Part` rejects.
* :func:`random_polygon`: ``n`` angles jittered by up to 0.35 of a sector around a regular
  n-gon, radii in [0.6, 1.4], uniform density (always star-shaped, never retried).
* :func:`random_controls`: ``k`` cone control points ``(phi, beta)``, phi in [0.1, 3.0] and
  beta uniform in the admissible ``[-beta_max(phi), beta_max(phi)]`` (tilts and squeezes mixed).

Example
-------
>>> part = random_polygon(np.random.default_rng(0), 5)
>>> len(part.vertices), part.name
(5, 'random')
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InputError
from ..part import Part
from .manipulator import beta_max

__all__ = ["random_part", "random_polygon", "random_controls"]


def random_part(rng: np.random.Generator, n: int, uniform: bool = False) -> Part:
    """A random star-shaped n-gon; the CG is displaced toward the hull unless ``uniform``."""
    while True:
        a = np.sort(rng.uniform(0.0, 2.0 * math.pi, n))
        v = np.c_[rng.uniform(0.5, 1.5, n) * np.cos(a), rng.uniform(0.5, 1.5, n) * np.sin(a)]
        try:
            p = Part.create(v)
            if uniform:
                return p
            w = rng.dirichlet(np.ones(len(p.hull_vertices)))
            return Part.create(v, cg=0.6 * p.cg + 0.4 * (w @ p.hull_vertices))
        except InputError:
            continue


def random_polygon(rng: np.random.Generator, n: int = 7) -> Part:
    """A random n-gon near a regular one (angles jittered within their sectors), uniform CG."""
    ang = 2 * math.pi * (np.arange(n) + rng.uniform(-0.35, 0.35, n)) / n
    rad = rng.uniform(0.6, 1.4, n)
    return Part.create(np.column_stack([rad * np.cos(ang), rad * np.sin(ang)]), name="random")


def random_controls(rng: np.random.Generator, k: int = 4) -> list[tuple[float, float]]:
    """``k`` random admissible control points ``(phi, beta)`` of the cone manipulator."""
    pts = []
    for _ in range(k):
        phi = float(rng.uniform(0.1, 3.0))
        pts.append((phi, float(rng.uniform(-1.0, 1.0)) * beta_max(phi)))
    return pts

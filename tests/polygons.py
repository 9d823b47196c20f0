"""Seeded random parts shared by the tests and the example scripts (one generator each).

Both draw from a caller-owned ``numpy.random.Generator`` in a fixed order, so a given seed gives
the same parts wherever they are used (the seeds in the tests pin the cases).

* :func:`random_part`: ``n`` sorted random angles, radii in [0.5, 1.5]; unless ``uniform``, the
  CG is moved 40 % of the way toward a random point of the hull (Dirichlet weights on the hull
  vertices), which creates unstable edges. Retries on outlines :class:`Part` rejects.
* :func:`random_polygon`: ``n`` angles jittered by up to 0.35 of a sector around a regular
  n-gon, radii in [0.6, 1.4], uniform density (always star-shaped, never retried).
"""

from __future__ import annotations

import math

import numpy as np

from quasistatic import InputError, Part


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

"""Reproduce the numeric side of the FS-cell paper's jamming example (Fig. 4, eq. (41)-(44)).

Run from the repository root::

    .venv/bin/python examples/fscells_block_finger_claims.py

Prints (numeric route only: fscells.analyze on systems built by fscells.block_finger_system)
c_A and the jamming matrix at several x next to eq. (43)-(44), the singular x of W_Amu found by
bisection on its smallest singular value, the FS-cell found by a sweep, the angle between the
active cone edges at x = 3/4, and the x where the finger's cone first sees the left palm cone
and Omata's equivalent cone (bisection on fscells.closure.cones_see_each_other). The numbers are
quoted in notes/fscells-model.md.
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from fscells.analysis import analyze
from fscells.closure import cones_see_each_other, omata_apex
from fscells.example import block_finger_system
from fscells.fscell import friction_matrices
from fscells.kinematics import sliding_directions
from quasistatic.progress import progress


def paper_43_44(x: float) -> tuple[list[float], list[float]]:
    d = 2 * x - 1.5
    g = math.sqrt(x * x + 1)
    c = [-(3 + x) / 4 / d, -5 * (1 - x) / 4 / d, -g / d]
    m = [2 * (x * x + 1) / d, 2 * (x * x + 1) / d, g - (2 * x - 2.5) * g / d]
    return c, m


def sigma_ratio(x: float) -> float:
    s = block_finger_system(x=x)
    fm = friction_matrices(s, sliding_directions(s))
    sv = np.linalg.svd(fm.W_Amu, compute_uv=False)
    det = float(np.linalg.det(fm.W_Amu))
    return math.copysign(sv[-1] / sv[0], det)


def bisect(f, lo: float, hi: float, iters: int = 60) -> float:
    flo = f(lo)
    for _ in range(iters):
        mid = 0.5 * (lo + hi)
        if (f(mid) > 0) == (flo > 0):
            lo, flo = mid, f(mid)
        else:
            hi = mid
    return 0.5 * (lo + hi)


def sees(x: float, which: str) -> bool:
    c = block_finger_system(x=x).contacts
    if which == "left":
        p, n = c[0].point, c[0].n
    elif which == "right":
        p, n = c[1].point, c[1].n
    else:
        p, n = omata_apex(c[0].point, c[1].point, c[0].n, 0.5), c[0].n
    return cones_see_each_other(p, n, 0.5, c[2].point, c[2].n, 0.5)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true",
                    help="the FS-cell grid at step 0.01 instead of 0.001 (for CI)")
    step = 0.01 if ap.parse_args().quick else 0.001
    print("x      c_A (numeric)                 c_A (43)                      "
          "M (numeric)                   M (44)")
    for x in (0.1, 0.25, 0.5, 0.7, 1.0, 1.5, 2.5):
        r = analyze(block_finger_system(x=x))
        c, m = paper_43_44(x)
        fmt = lambda v: "[" + ", ".join(f"{a:7.4f}" for a in v) + "]"  # noqa: E731
        print(f"{x:<5}  {fmt(r.contact_forces)}  {fmt(c)}  {fmt(r.jamming_matrix[0])}  {fmt(m)}"
              f"  stable={r.first_order_stable}")
    xs = bisect(sigma_ratio, 0.5, 1.0)
    print(f"\nW_Amu singular (sign change of det, bisection): x = {xs:.15f}")
    grid = np.round(np.arange(step, 3.0, step), 6)
    stable = [float(x) for x in progress(grid, desc="FS-cell grid", unit="x")
              if analyze(block_finger_system(x=float(x))).first_order_stable]
    print(f"FS-cell on the grid {step:g}:3:{step:g}: {len(stable)} stable points, "
          f"from {stable[0]} to {stable[-1]} (contiguous: "
          f"{len(stable) == round((stable[-1] - stable[0]) / step) + 1})")
    s = block_finger_system(x=0.75)
    fm = friction_matrices(s, sliding_directions(s))
    E = fm.W_Amu[:2]
    cross = [E[0, a] * E[1, b] - E[1, a] * E[0, b] for a, b in ((0, 1), (0, 2), (1, 2))]
    print(f"active edges at x = 3/4 (force parts): {E.T.round(6).tolist()}; "
          f"pairwise cross products {np.round(cross, 15).tolist()}")
    for which in ("left", "omata"):
        x0 = bisect(lambda x, w=which: 1.0 if sees(x, w) else -1.0, 0.01, 5.0)
        print(f"finger cone first sees the {which} cone at x = {x0:.12f}")
    print("finger cone sees the right palm cone at some x in (0, 10]:",
          any(sees(float(x), "right") for x in np.linspace(0.01, 10, 1000)))


if __name__ == "__main__":
    main()

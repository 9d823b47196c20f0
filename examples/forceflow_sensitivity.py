"""Robustness of the paper's findings to the reconstructed choices (notes/forceflow.md, Sec. 6).

For each variant of the cone size, friction angle and torque command, and each object, prints
the y flow on the top row of the top view (y = +extent), the number of all-"o" rows, and
whether a stable virtual pipe exists. The findings hold for a variant if the sphere and the
convex tsuzumi push away (+1), the cylinder is "o" everywhere, and the concave tsuzumi pulls
back (-1) and is stable. Run from the project root:

    .venv/bin/python examples/forceflow_sensitivity.py
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # run from a checkout

from fscells import force_flow  # noqa: E402
from quasistatic.progress import progress  # noqa: E402

OBJECTS = [("sphere", None, "sphere"), ("tsuzumi", 0.3, "convex r=0.3"),
           ("tsuzumi", 0.2, "cylinder r=0.2"), ("tsuzumi", 0.1, "concave r=0.1")]
VARIANTS = {
    "default (L=8; 2, 1, 1 N m)": {},
    "L = 4": {"edges": 4},
    "L = 16": {"edges": 16},
    "alpha = pi/9": {"alpha": np.pi / 9},
    "all joints 1 N m": {"torques": [1.0] * 6},
    "command x 0.5": {"torques": [1.0, 1.0, 0.5, 0.5, 0.5, 0.5]},
    "command x 3": {"torques": [6.0, 6.0, 3.0, 3.0, 3.0, 3.0]},
}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true",
                    help="the first variant only (for CI)")
    args = ap.parse_args()
    variants = list(VARIANTS.items())[:1] if args.quick else list(VARIANTS.items())
    print("| variant | " + " | ".join(o[2] for o in OBJECTS) + " |")
    print("| --- |" + " --- |" * len(OBJECTS))
    for name, hand in progress(variants, desc="hand variants", unit="variant"):
        cells = []
        for obj, r, _ in OBJECTS:
            ff = force_flow(obj, r=r, grid=9, view="top", hand=hand)
            F = ff.flows("y")
            top = "/".join(str(v) for v in sorted(set(F[-1].tolist())))
            o_rows = int(np.sum(np.all(F == 0, axis=1)))
            stable = "stable" if ff.transition_stable else "not stable"
            cells.append(f"{top}; {o_rows}/9 o-rows; {stable}")
        print(f"| {name} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()

"""Regenerate the class lists of notes/reuleaux.md.

Run:  .venv/bin/python examples/reuleaux_classes.py
"""

from __future__ import annotations

import argparse

from quasistatic import enumerate_motion_classes

SETS = {
    "two contacts on one edge (palm below, n = +y)": [([0, 0], [0, 1]), ([1, 0], [0, 1])],
    "edge + a wall on the right (n = -x)": [([0, 0], [0, 1]), ([1, 0], [0, 1]), ([2, 1], [-1, 0])],
    "coincident normal lines (squeezed on one line)": [([0, 0], [0, 1]), ([0, 2], [0, -1])],
}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true",
                    help="accepted for CI; the full run already takes a few seconds")
    ap.parse_args()
    for title, contacts in SETS.items():
        classes = enumerate_motion_classes(contacts)
        strings = sorted({c.modes for c in classes})
        print(f"{title}: {len(classes)} classes, {len(strings)} distinct strings")
        for c in classes:
            sense = {1: "ccw", -1: "cw", 0: "-"}[c.sense]
            rep = c.center if c.center is not None else c.direction
            rep_s = "-" if rep is None else f"({rep[0]:+.3g}, {rep[1]:+.3g})"
            print(f"   {c.modes:<4} {sense:<4} {c.kind:<12} representative {rep_s}")
        print(f"   strings: {' '.join(strings)}")


if __name__ == "__main__":
    main()

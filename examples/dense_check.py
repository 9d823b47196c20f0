"""Dense check of the exact partition against the model tilt.

Run:  .venv/bin/python examples/dense_check.py [--seed 11] [--parts 12] [--openings 4096]
      [--min-opening 0] [--family ellipse|star|near-regular|round|regular]
      [--bench-sizes | --size N] [--quick]

For ``--parts`` random N-gons (N drawn in 5..30, or with ``--bench-sizes`` N = 5, 8, 12, 16,
20, 20, 25, 30 in turn, the parts of ``examples/grid_check.py``, or all ``--size``; ``--family``:
``ellipse``, the ``random_ngon`` of ``examples/bench_graph.py``; ``star``, the star-shaped,
mostly non-convex ``random_part`` of ``quasistatic.palms.sampling`` with its CG moved toward the
hull; ``near-regular``, its ``random_polygon``; ``round``, the near-round ``round_ngon`` of
``examples/bench_graph.py``; ``regular``, the exact regular N-gon), every stable node and both
device modes: the batched model tilt (``partition.batched_tilt``'s decisions, equal to the
scalar model tilt) at ``--openings`` evenly spaced openings in (``--min-opening``, pi), compared
with the exact partition's outcome there. Openings within 1e-6 rad of a partition end (the
model's flicker at a critical opening) are skipped. Prints each disagreement and the totals;
exit status 1 if there is any.
"""

from __future__ import annotations

import argparse
import math
import sys

import numpy as np
from bench_graph import polygon_families, polygon_size

from quasistatic.palms import partition as P

#: The benchmark's polygon sizes (``--bench-sizes``), in turn.
SIZES = (5, 8, 12, 16, 20, 20, 25, 30)

#: Openings this close (rad) to a partition end are not compared (the model's own tolerances
#: decide within ~1e-7 of a critical opening; below any run a device can hold).
END_GAP = 1e-6


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=11)
    ap.add_argument("--parts", type=int, default=12)
    ap.add_argument("--openings", type=int, default=4096)
    ap.add_argument("--min-opening", type=float, default=0.0, help="device limit (rad)")
    ap.add_argument("--family", choices=tuple(polygon_families()),
                    default="ellipse", help="the random polygons (module docstring)")
    ap.add_argument("--size", type=polygon_size, default=0, metavar="N",
                    help="every part an N-gon, 3 to 64")
    ap.add_argument("--bench-sizes", action="store_true",
                    help="N = 5, 8, 12, 16, 20, 20, 25, 30 in turn instead of drawn")
    ap.add_argument("--quick", action="store_true", help="3 parts, 512 openings")
    args = ap.parse_args()
    parts, k = (3, 512) if args.quick else (args.parts, args.openings)
    rng = np.random.default_rng(args.seed)
    lo = args.min_opening
    xs = lo + (np.arange(k) + 0.5) * ((math.pi - lo) / k)
    total = bad = 0
    make = polygon_families()
    for i in range(parts):
        n = (args.size or (SIZES[i % len(SIZES)] if args.bench_sizes
                           else int(rng.integers(5, 31))))
        part = make[args.family](rng, n)
        for sliding in (True, False):
            nodes = [(e, p) for e in part.stable_edges for p in ("left", "right")]
            parts_of = P.tilt_partitions(part, nodes, sliding_transfer=sliding, min_opening=lo)
            b = P._batch_of(part)
            for (e, p), runs in parts_of.items():
                code = np.full(k, e + (0 if p == "left" else b.m))
                keys = P._keys(b, code, *P._batched(b, code, xs, not sliding))
                ends = np.array([iv.hi for iv in runs])
                for x, key, i in zip(xs, keys, np.searchsorted(ends, xs), strict=True):
                    iv = runs[min(int(i), len(runs) - 1)]
                    if min(x - iv.lo, iv.hi - x) < END_GAP:
                        continue
                    total += 1
                    if (iv.to_edge, iv.to_palm, iv.kind) != key:
                        bad += 1
                        print(f"{part.name} sliding={sliding} from {e}:{p} at {x:.6f}: partition "
                              f"{iv.to_edge}:{iv.to_palm} ({iv.kind}) on ({iv.lo:.6f}, "
                              f"{iv.hi:.6f}), model {key[0]}:{key[1]} ({key[2]})")
    print(f"{parts} parts, {k} openings per node: {total} compared, {bad} disagree")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())

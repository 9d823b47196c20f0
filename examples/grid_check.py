"""Grid check of the exact partition: the same partitions whatever the hop grid.

Run:  .venv/bin/python examples/grid_check.py [--seed 7] [--parts 24] [--grids 64,96,128,192]
      [--family ellipse|star|near-regular|round|regular] [--size N] [--quick]

The hop grid (``quasistatic.palms.hops.HOP_GRID`` openings per palm) only decides where the
exact partition looks for the critical openings: the cells it examines, where the dip test
reads the conditions. The partitions must not depend on it. For ``--parts`` random N-gons
(``--family``: ``ellipse``, the ``random_ngon`` of ``examples/bench_graph.py``; ``star``, the
star-shaped, mostly non-convex ``random_part`` of ``quasistatic.palms.sampling`` with its CG
moved toward the hull; ``near-regular``, its ``random_polygon``; ``round``, the near-round
``round_ngon`` of ``examples/bench_graph.py``, every edge stable or nearly; ``regular``, the
exact regular N-gon; N = 5, 8, 12, 16,
20, 20, 25, 30 in turn, or ``--size``), every stable node, both device modes and minimum
openings 0 and 0.5, the partitions are computed at every grid of ``--grids`` and compared with
the first: an opening where two grids give different outcomes (outside 1e-6 rad of an end, the
model's flicker at a critical opening) means that one of them missed a run. Prints each
difference and the totals; exit status 1 if there is any. ``--quick``: 4 parts, grids 64 and
128.
"""

from __future__ import annotations

import argparse
import sys

import numpy as np
from bench_graph import polygon_families, polygon_size

from quasistatic.palms import hops
from quasistatic.palms.partition import _Batch
from quasistatic.palms.tilt import TiltInterval, _overlay

#: The benchmark's polygon sizes, in turn.
SIZES = (5, 8, 12, 16, 20, 20, 25, 30)

#: Pieces narrower than this (rad) between the ends of two partitions are not compared: they
#: lie within the model's flicker at a critical opening (below any run a device can hold).
END_GAP = 1e-6


def _differences(a: tuple[TiltInterval, ...], c: tuple[TiltInterval, ...]) -> list[tuple]:
    """The pieces between the ends of both partitions where their outcomes differ."""
    return [(lo, hi, (ra.to_edge, ra.to_palm, ra.kind), (rc.to_edge, rc.to_palm, rc.kind))
            for lo, hi, ra, rc in _overlay(a, c, END_GAP)
            if (ra.to_edge, ra.to_palm, ra.kind) != (rc.to_edge, rc.to_palm, rc.kind)]


def _grids(text: str) -> list[int]:
    """``--grids``: comma-separated grid sizes, each at least 8 openings per palm."""
    try:
        grids = [int(g) for g in text.split(",")]
    except ValueError as err:
        raise argparse.ArgumentTypeError(
            f"expected comma-separated integers, got {text!r}") from err
    if len(grids) < 2 or min(grids) < 8:
        raise argparse.ArgumentTypeError(f"expected two or more grids of at least 8, got {text!r}")
    return grids


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--parts", type=int, default=24)
    ap.add_argument("--grids", type=_grids, default=[64, 96, 128, 192],
                    help="comma-separated grid sizes (default 64,96,128,192)")
    ap.add_argument("--family", choices=tuple(polygon_families()),
                    default="ellipse", help="the random polygons (module docstring)")
    ap.add_argument("--size", type=polygon_size, default=0, metavar="N",
                    help="every part an N-gon, 3 to 64 (default: SIZES in turn)")
    ap.add_argument("--quick", action="store_true", help="4 parts, grids 64 and 128")
    args = ap.parse_args()
    n_parts = 4 if args.quick else args.parts
    grids = [64, 128] if args.quick else args.grids
    rng = np.random.default_rng(args.seed)
    make = polygon_families()
    parts = [make[args.family](rng, args.size or SIZES[i % len(SIZES)]) for i in range(n_parts)]
    default = hops.HOP_GRID
    results: dict[int, dict] = {}
    try:
        for g in grids:
            hops.HOP_GRID = g
            got = results[g] = {}
            for k, part in enumerate(parts):
                b = _Batch(part)  # a fresh batch: no tables kept from another grid
                nodes = [(e, p) for e in part.stable_edges for p in ("left", "right")]
                for sliding in (True, False):
                    for lo in (0.0, 0.5):
                        got[(k, sliding, lo)] = hops._hop_partitions(part, b, nodes, sliding, lo)
    finally:
        hops.HOP_GRID = default
    ref, compared, bad = results[grids[0]], 0, 0
    for g in grids[1:]:
        for key, by_node in ref.items():
            for node, runs in by_node.items():
                compared += 1
                for lo, hi, want, got in _differences(runs, results[g][key][node]):
                    bad += 1
                    k, sliding, lo_lim = key
                    print(f"{parts[k].name} #{k} sliding={sliding} min_opening={lo_lim} from "
                          f"{node[0]}:{node[1]} on ({lo:.6f}, {hi:.6f}): grid {grids[0]} "
                          f"{want}, grid {g} {got}")
    print(f"{n_parts} parts, grids {grids}: {compared} partitions compared, {bad} differences")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())

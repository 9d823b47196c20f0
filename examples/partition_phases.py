"""Where the exact tilt-outcome partitions spend their time: wall-clock share of each phase.

Run:  PYTHONPATH=. .venv/bin/python examples/partition_phases.py [--size 20] [--parts 20]
      [--seed 5] [--family ellipse|star|near-regular|round|regular] [--no-sliding-transfer]
      [--grid CELLS] [--clearance RAD] [--quick]

For ``--parts`` random N-gons of ``--family`` (those of ``examples/bench_graph.py``: ``ellipse``,
the default, convex N-gons with the CG displaced; ``round``, near-regular N-gons with every edge
stable, the benchmark's "round 40-gon"; ``star``, ``near-regular``, and ``regular``, the exact
regular N-gon, one shape per N), each partitioned
once (every stable state, both palms; :func:`quasistatic.palms.partition.tilt_partitions`), the
time of each phase of the exact route (``quasistatic/palms/hops.py``) summed over the parts:

* ``hop tables``: the per-opening breakpoint tables and every node's hop at the grid openings;
* ``compose``: the chains of hops from each start at the grid openings;
* ``moving``: which hops may change inside each grid cell (their conditions across the cell);
* ``locate``: the openings where those hops change (roots of their conditions, one pass per
  round, and the multisection of the changes no root marks); the passes per part and the jobs
  of each part's first pass are printed last;
* ``cells``: the chains through each cell cut at the located changes;
* ``model cells``: the cells whose chain the hops cannot follow, examined with the model;
* ``rest``: the rest (one model tilt per elementary interval, snapping, runs, and the nodes
  whose runs fail that check, partitioned again by the batched model route: counted on the
  last line).

The phases are timed by wrapping the module's functions, which adds a little to each call.
``--grid``: the hop grid's cells per palm (``hops.HOP_GRID``; the partitions do not depend on
it, ``examples/grid_check.py``), to compare the work of different grids. ``--clearance``: the
distance the grid's centres keep from the closed-form critical openings
(``hops.GRID_CLEARANCE``; 0 for the plain grid). ``--quick``: three 10-gons.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections import Counter
from typing import Any

import numpy as np
from bench_graph import polygon_families

import quasistatic.palms.hops as hops
from quasistatic.palms.partition import tilt_partitions

#: Phase name of each timed function of ``quasistatic.palms.hops`` (none of them calls another).
PHASES = {
    "_walk_tables": "hop tables",
    "_compose": "compose",
    "_moving": "moving",
    "_subcells": "cells",
    "_bad_cells": "model cells",
}


def _timed(acc: Counter, phase: str, f: Any) -> Any:
    def g(*args: Any, **kwargs: Any) -> Any:
        t = time.perf_counter()
        try:
            return f(*args, **kwargs)
        finally:
            acc[phase] += time.perf_counter() - t
    return g


def _counted(count: list[int], f: Any) -> Any:
    """``f``, adding the length of its third positional argument (a list) to ``count[0]``."""
    def g(*args: Any) -> Any:
        count[0] += len(args[2])
        return f(*args)
    return g


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", type=int, default=20, help="N of the random N-gons")
    ap.add_argument("--parts", type=int, default=20)
    ap.add_argument("--seed", type=int, default=5)
    ap.add_argument("--family", choices=sorted(polygon_families()), default="ellipse")
    ap.add_argument("--no-sliding-transfer", action="store_true")
    ap.add_argument("--grid", type=int, default=hops.HOP_GRID, metavar="CELLS",
                    help=f"hop grid cells per palm (default {hops.HOP_GRID})")
    ap.add_argument("--clearance", type=float, default=hops.GRID_CLEARANCE, metavar="RAD",
                    help="distance of the grid's centres from the closed-form critical openings "
                         f"(default {hops.GRID_CLEARANCE:g}; 0: the plain grid)")
    ap.add_argument("--quick", action="store_true", help="three 10-gons")
    args = ap.parse_args()
    size, count = (10, 3) if args.quick else (args.size, args.parts)
    if size < 3 or count < 1:
        ap.error("--size must be at least 3 and --parts at least 1")
    if args.grid < 8:
        ap.error(f"--grid: got {args.grid}, expected at least 8 cells")
    if not args.clearance >= 0.0:
        ap.error(f"--clearance: got {args.clearance}, expected a distance >= 0 (rad)")
    hops.HOP_GRID = args.grid
    hops.GRID_CLEARANCE = args.clearance
    acc: Counter = Counter()
    for name, phase in PHASES.items():
        setattr(hops, name, _timed(acc, phase, getattr(hops, name)))
    table_init = hops._HopTable.__init__
    hops._HopTable.__init__ = _timed(acc, "hop tables", table_init)  # type: ignore[method-assign]
    passes: list[int] = []  # the jobs of each locate pass of the current part
    step = _timed(acc, "locate", hops._Locator.step)

    def counted_step(self: Any) -> Any:
        passes.append(len(self.pending))
        return step(self)

    hops._Locator.step = counted_step  # type: ignore[method-assign]
    # (start, cell) pairs examined with the model, nodes partitioned again by the batched model
    # route, nodes partitioned (one per orbit of the part's rotation group): the length of each
    # function's third argument
    examined, fallback, partitioned = [0], [0], [0]
    hops._bad_cells = _counted(examined, hops._bad_cells)
    hops._partitions = _counted(fallback, hops._partitions)
    hops._hop_partitions = _counted(partitioned, hops._hop_partitions)
    rng = np.random.default_rng(args.seed)
    make = polygon_families()[args.family]
    parts = [make(rng, size) for _ in range(count)]
    total = 0.0
    pairs = 0
    per_part: list[list[int]] = []
    for k, part in enumerate(parts):
        print(f"part {k + 1}/{count}", file=sys.stderr, flush=True)
        nodes = [(e, p) for p in ("left", "right") for e in part.stable_edges]
        passes.clear()
        t = time.perf_counter()
        tilt_partitions(part, nodes, sliding_transfer=not args.no_sliding_transfer)
        total += time.perf_counter() - t
        per_part.append([n for n in passes if n])
        pairs += len(nodes) * (hops.HOP_GRID + 1)  # the grid's cells, its two ends included
    acc["rest"] = total - sum(acc.values())
    print(f"{count} random {size}-gons ({args.family}), "
          f"{'no ' if args.no_sliding_transfer else ''}sliding transfers: "
          f"{1e3 * total / count:.1f} ms per part")
    for phase in ("hop tables", "compose", "moving", "locate", "cells", "model cells", "rest"):
        share = 100 * acc[phase] / total
        print(f"  {phase:12s} {1e3 * acc[phase] / count:8.1f} ms  {share:5.1f} %")
    print(f"(start, cell) pairs examined with the model: {examined[0]} of {pairs}; nodes "
          f"partitioned by the batched model route (a run failed the model check): "
          f"{fallback[0]} of {partitioned[0]}")
    print("locate passes per part: " + ", ".join(str(len(n)) for n in per_part)
          + "; jobs of the first pass: " + ", ".join(str(n[0]) for n in per_part if n))


if __name__ == "__main__":
    main()

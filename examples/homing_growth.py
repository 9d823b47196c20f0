"""How the homing search grows on near-regular parts, and where its set limit stops it.

Run:  .venv/bin/python examples/homing_growth.py [--sizes 8 10 12 14 16] [--quick]

For near-regular N-gons (``round_ngon`` of ``examples/bench_graph.py``, seed N: all edges stable,
trivial rotation group) with sliding transfers: the tilts of the homing sequence, the state sets
the search expanded and created (``max_sets`` limits the created ones) and the search's time
(the outcome tables excluded). Then the near-regular 12-gon ``examples/parts/near-regular-12.json``
(the tests' one) without sliding transfers, whose reachable sets grow 5-10x per tilt, at
``max_sets`` = 10,000 and the
default: where the search stops and why. Figures: ``notes/homing.md`` section 4.
``--quick``: N = 8 and 10, and the 12-gon at 2,000 sets only (seconds).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
from bench_graph import polygon_size, round_ngon

from quasistatic.palms.homing import MAX_SETS, home, outcome_tables
from quasistatic.part import Part, load_part

#: The near-regular 12-gon of the tests (a part file beside this script).
NEAR_REGULAR_12 = Path(__file__).resolve().parent / "parts" / "near-regular-12.json"


def timed_home(part: Part, sliding: bool, max_sets: int):
    tables = outcome_tables(part, sliding_transfer=sliding)
    t0 = time.perf_counter()
    h = home(part, sliding_transfer=sliding, tables=tables, max_sets=max_sets)
    return h, time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=polygon_size, nargs="+", default=[8, 10, 12, 14, 16],
                    help="polygon sizes N, 3 to 64 (even sizes of 4 to 20 are sensible)")
    ap.add_argument("--quick", action="store_true", help="N = 8, 10; the 12-gon at 2,000 sets")
    a = ap.parse_args()
    if 0 in a.sizes:
        ap.error("--sizes: expected sizes from 3 to 64, got 0")
    sizes = [8, 10] if a.quick else a.sizes
    print("near-regular N-gons with sliding transfers (max_sets = 200,000):")
    print(f"{'N':>3} {'found':>5} {'tilts':>5} {'expanded':>9} {'created':>9} {'search s':>9}")
    for n in sizes:
        part = round_ngon(np.random.default_rng(n), n)
        h, dt = timed_home(part, True, 200_000)
        print(f"{n:>3} {str(h.found):>5} {len(h.motions):>5} {h.expanded:>9} {h.created:>9} "
              f"{dt:>9.2f}", flush=True)
    part = load_part(str(NEAR_REGULAR_12))
    print("\nthe near-regular 12-gon without sliding transfers:")
    for limit in ([2_000] if a.quick else [10_000, MAX_SETS]):
        h, dt = timed_home(part, False, limit)
        print(f"max_sets {limit}: found {h.found}, {h.expanded} expanded, {h.created} created, "
              f"{dt:.2f} s\n  {h.reason}", flush=True)


if __name__ == "__main__":
    main()

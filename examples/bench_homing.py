"""Benchmark: sensorless homing sequences for random N-gons (thesis Ch. 5, Thm. 16).

Run:  PYTHONPATH=. .venv/bin/python examples/bench_homing.py [--seed 0] [--parts 3] [--quick]

For N = 5, 10, ..., 40 (the random convex N-gons of ``examples/bench_graph.py``: points on an
ellipse, CG displaced, so some edges are unstable) and each device mode (sliding transfers
allowed / forbidden):

* the motion set of Thm. 16 (one tilt per elementary interval of the pooled per-palm outcome
  partitions) and the time to build it with its outcome table (``outcome_tables``: one outcome
  partition per stable state, :func:`quasistatic.palms.homing.partition`);
* ``home``: the breadth-first search over reachable state sets and the validation of the
  sequence in the model from every start state; ``expanded`` state sets against the
  2^(M+1) - 1 nodes of the full power-set construction for M stable edges (the baseline the
  search avoids building; ratio = full / expanded);
* the total (tables + search + validation), against the target: a validated 20-gon homing
  sequence in under 200 ms.

Progress goes to stderr; the table to stdout. ``--quick``: N = 5 and 10, one part (a few seconds).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time

import numpy as np
from bench_graph import random_ngon

from quasistatic.palms.homing import home, outcome_tables

TARGET_MS = 200.0


def run_one(part, sliding: bool) -> dict:
    t0 = time.perf_counter()
    tables = outcome_tables(part, sliding_transfer=sliding)
    t1 = time.perf_counter()
    h = home(part, sliding_transfer=sliding, tables=tables)
    t2 = time.perf_counter()
    m = len(part.stable_edges)
    return {"stable": m, "motions": len(tables.motions), "expanded": h.expanded,
            "full": 2 ** (m + 1) - 1, "found": h.found, "length": len(h.motions),
            "tables_ms": 1e3 * (t1 - t0), "search_ms": 1e3 * (t2 - t1),
            "total_ms": 1e3 * (t2 - t0)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--parts", type=int, default=3, help="random parts per N")
    ap.add_argument("--quick", action="store_true", help="N = 5, 10 and one part")
    args = ap.parse_args()
    sizes = [5, 10] if args.quick else list(range(5, 45, 5))
    parts = 1 if args.quick else args.parts
    rng = np.random.default_rng(args.seed)
    print(f"{'N':>3} {'device':>9} {'stable':>6} {'motions':>7} {'expanded':>8} "
          f"{'full':>12} {'ratio':>9} {'found':>5} {'len':>4} {'tables ms':>10} "
          f"{'search ms':>10} {'total ms':>9}")
    largest = (0, None)
    twenty: list[float] = []
    for n in sizes:
        polys = [random_ngon(rng, n) for _ in range(parts)]
        for sliding in (True, False):
            rows = []
            for k, part in enumerate(polys):
                print(f"N={n} {'sliding' if sliding else 'no-slide'} part {k + 1}/{parts}",
                      file=sys.stderr, flush=True)
                r = run_one(part, sliding)
                rows.append(r)
                if r["expanded"] > largest[0]:
                    largest = (r["expanded"], (n, sliding, k))
                if n == 20:
                    twenty.append(r["total_ms"])

            def med(key: str, rows: list = rows) -> float:
                return statistics.median(r[key] for r in rows)

            found = sum(r["found"] for r in rows)
            ratio = statistics.median(r["full"] / r["expanded"] for r in rows)
            print(f"{n:>3} {'sliding' if sliding else 'no-slide':>9} {med('stable'):>6.0f} "
                  f"{med('motions'):>7.0f} {med('expanded'):>8.0f} {med('full'):>12.0f} "
                  f"{ratio:>9.1f} {found:>2}/{len(rows):<2} {med('length'):>4.0f} "
                  f"{med('tables_ms'):>10.1f} {med('search_ms'):>10.1f} "
                  f"{med('total_ms'):>9.1f}", flush=True)
    print(f"largest expansion: {largest[0]} state sets (N, sliding, part) = {largest[1]}")
    if twenty:
        med20 = statistics.median(twenty)
        print(f"20-gon validated homing sequence: median {med20:.1f} ms (target < {TARGET_MS:.0f}"
              f" ms: {'met' if med20 < TARGET_MS else 'missed'}, {TARGET_MS / med20:.2f}x)")


if __name__ == "__main__":
    main()

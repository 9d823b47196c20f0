"""Benchmark: a 41 x 41 top-view force-flow diagram (3 axes, 2 LPs each) by three LP routes.

* baseline -- one cvxpy Problem (Clarabel) per LP, the LP exactly as written (eq. 21-22);
* clarabel -- per-finger LPs on persistent Clarabel solvers (PersistentLP);
* exact    -- per-finger LPs, all grid points at once, by the vectorized basis enumeration
              quasistatic.cone.solve_lp_batch (the project's fast route for sweeps).

All three run in one invocation on the same grid; the script checks that they give the same
flows and prints times and ratios. Run from the project root:

    .venv/bin/python examples/bench_forceflow.py [--grid 41] [--object sphere]
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # run from a checkout

from fscells.grasp.forceflow import force_flow  # noqa: E402


def _timed(method: str, args: argparse.Namespace, repeat: int = 1):
    """Best of ``repeat`` wall-clock runs (the machine may be shared)."""
    best, ff = np.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        ff = force_flow(args.object, R=args.R, r=args.r, grid=args.grid, view="top",
                        method=method, transition=False)
        best = min(best, time.perf_counter() - t0)
    return ff, best


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--grid", type=int, default=41)
    ap.add_argument("--object", default="sphere", choices=("sphere", "tsuzumi"))
    ap.add_argument("--R", type=float, default=0.2)
    ap.add_argument("--r", type=float, default=None)
    ap.add_argument("--skip-baseline", action="store_true", help="time the fast routes only")
    ap.add_argument("--quick", action="store_true",
                    help="a short run (a 3 x 3 grid; for CI)")
    args = ap.parse_args()
    if args.quick:
        args.grid = 3
    n_lp = args.grid**2 * 3 * 2
    print(f"{args.grid} x {args.grid} top-view diagram of a {args.object}: {n_lp} LPs")
    print("load average before: " + " ".join(f"{v:.2f}" for v in os.getloadavg()))
    results = {}
    for method in ("exact", "clarabel") + (() if args.skip_baseline else ("cvxpy",)):
        ff, dt = _timed(method, args, repeat=3 if method == "exact" else 1)
        results[method] = (ff, dt)
        print(f"  {method:9s} {dt:9.3f} s   ({1e3 * dt / n_lp:.3f} ms per LP)")
    ref = results["exact"][0]
    for method, (ff, _) in results.items():
        same = all(p.flow == q.flow for p, q in zip(ref.points, ff.points, strict=True))
        worst = max(
            abs(p.minimum[a] - q.minimum[a]) + abs(p.maximum[a] - q.maximum[a])
            for p, q in zip(ref.points, ff.points, strict=True)
            for a in "xyz"
            if np.isfinite(p.minimum[a]) and np.isfinite(p.maximum[a])
        )
        print(f"  {method:9s} same flows as exact: {same}; largest bound difference {worst:.2e} N")
    t_exact = results["exact"][1]
    if "cvxpy" in results:
        print(f"ratio cvxpy / exact    = {results['cvxpy'][1] / t_exact:8.1f}x  (target >= 50x)")
        print(f"ratio cvxpy / clarabel = {results['cvxpy'][1] / results['clarabel'][1]:8.1f}x")
    print(f"ratio clarabel / exact = {results['clarabel'][1] / t_exact:8.1f}x")
    print(f"whole diagram by the fast route: {t_exact:.2f} s (target < 10 s; best of 3)")
    print("load average after: " + " ".join(f"{v:.2f}" for v in os.getloadavg()))


if __name__ == "__main__":
    main()

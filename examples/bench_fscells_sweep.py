"""Benchmark: classify the block-finger family (Fig. 4) over a sweep of x, two routes.

* symbolic: c_A, det Q_I, det P_I and the jamming matrix derived once with sympy
  (:func:`fscells.block_finger_symbolic.block_finger_lambdified`), then one vectorized numpy
  call on all points (:meth:`fscells.symbolic.LambdifiedFSCell.classify`);
* numeric: ``analyze(block_finger_system(x))`` per point (geometry, rank tests, a linear solve
  and the jamming test for each x).

Run from the repository root::

    .venv/bin/python examples/bench_fscells_sweep.py [--points 10000] [--numeric-points N]

The numeric route is timed on ``--numeric-points`` of the points (all of them by default) and
its rate extrapolated; both verdict arrays are compared on the points both routes classified.
The derivation + lambdify time (paid once) is reported separately.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # run from a checkout


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=10_000)
    ap.add_argument("--numeric-points", type=int, default=None)
    ap.add_argument("--start", type=float, default=0.01)
    ap.add_argument("--stop", type=float, default=3.0)
    ap.add_argument("--quick", action="store_true",
                    help="200 points, 20 of them by analyze (for CI; the sympy derivation still "
                         "takes its ~10 s)")
    args = ap.parse_args()
    if args.quick:
        args.points, args.numeric_points = 200, 20

    from fscells.analysis import analyze
    from fscells.block_finger_symbolic import block_finger_lambdified
    from fscells.example import block_finger_system
    from quasistatic.progress import progress

    mu, alpha, beta, mg = 0.5, 1.0, 2.0, 1.0
    xs = np.linspace(args.start, args.stop, args.points)

    t0 = time.perf_counter()
    lf = block_finger_lambdified()
    lf.classify(xs[:2], alpha, beta, mu, mg)  # compile the lambdified functions
    t_derive = time.perf_counter() - t0

    t0 = time.perf_counter()
    v = lf.classify(xs, alpha, beta, mu, mg)
    t_sym = time.perf_counter() - t0

    n_num = args.points if args.numeric_points is None else min(args.numeric_points, args.points)
    idx = np.linspace(0, args.points - 1, n_num).round().astype(int)
    stable_num = np.zeros(n_num, dtype=bool)
    t0 = time.perf_counter()
    for k, i in progress(enumerate(idx), total=n_num, desc="analyze per point", unit="point"):
        rep = analyze(block_finger_system(x=float(xs[i]), mu=mu, alpha=alpha, beta=beta, mg=mg))
        stable_num[k] = rep.first_order_stable
    t_num = time.perf_counter() - t0

    rate_sym = args.points / t_sym
    rate_num = n_num / t_num
    agree = int(np.sum(stable_num == v.first_order_stable[idx]))
    stable_x = xs[v.first_order_stable]
    print(f"block-finger sweep: x in [{args.start}, {args.stop}], {args.points} points "
          f"(mu={mu}, alpha={alpha}, beta={beta}, mg={mg})")
    print(f"symbolic derivation + lambdify (once): {t_derive:.2f} s")
    print(f"symbolic (lambdified, vectorized): {t_sym * 1e3:.2f} ms  -> {rate_sym:,.0f} points/s")
    print(f"numeric (analyze per point, {n_num} points): {t_num:.2f} s  -> "
          f"{rate_num:,.0f} points/s")
    print(f"ratio symbolic/numeric rate: {rate_sym / rate_num:,.0f}x")
    print(f"verdicts agree on {agree}/{n_num} points; first-order stable for "
          f"x in [{stable_x.min():.4f}, {stable_x.max():.4f}] ({stable_x.size} points)")
    return 0 if agree == n_num else 1


if __name__ == "__main__":
    raise SystemExit(main())

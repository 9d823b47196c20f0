"""Benchmark of the cone-containment routes and of the mu_crit table (issue 2).

Run:  .venv/bin/python examples/bench_cone.py [--seed 0] [--queries 300]

(a) a fresh cvxpy Problem per query (the baseline, ``contains_lp``);
(b) the project's LP route: ``ConeLP`` (Clarabel's own API, persistent solver, ``update()``);
(c) the fast decision route per query: ``contains(M, x, method="facets")`` (facets of each cone
    computed for that query);
(d) batched decisions over 10,000 different cones (``contains_batch``), per cone;
(e) one cone against 10,000 vectors (``Cone(M).contains``, facets computed once), per vector;
plus the mu_crit table of 1,000 random 8-gons (``mu_crit_table``; part construction timed apart).
Prints per-query times (best of 3-5 repeats, so that other load on the machine inflates them
least) and the speed-up ratios to (a); all routes' verdicts are cross-checked, and the load
average is printed with the figures.
"""

from __future__ import annotations

import argparse
import math
import os
import time

import numpy as np

from quasistatic import Cone, ConeLP, Part, contains, contains_batch, contains_lp, mu_crit_table
from quasistatic.mu_crit import derive


def _timed(fn, repeat: int = 1) -> float:
    best = math.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def random_polygon(rng: np.random.Generator, n: int = 8) -> np.ndarray:
    """A random simple counterclockwise n-gon, star-shaped about the origin.

    Angles are jittered about the regular ones (every gap < pi, so the polygon is simple),
    radii in [0.5, 1.5].
    """
    ang = 2 * math.pi * (np.arange(n) + rng.uniform(-0.4, 0.4, n)) / n
    rad = rng.uniform(0.5, 1.5, n)
    return np.column_stack([rad * np.cos(ang), rad * np.sin(ang)])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--queries", type=int, default=150, help="queries for (a); (b), (c) use 10x")
    ap.add_argument("--quick", action="store_true",
                    help="a run of a few seconds (5 queries, 500 cones, 50 parts; for CI): the "
                         "figures are not meaningful")
    args = ap.parse_args()
    if args.quick:
        args.queries = 5
    rng = np.random.default_rng(args.seed)
    d, n = 3, 6
    K = 500 if args.quick else 10_000
    Ms = rng.normal(size=(K, d, n))
    X = rng.normal(size=(K, d))
    qa = args.queries
    qb = 10 * qa

    contains_lp(Ms[0], X[0])  # warm-up (imports cvxpy)
    ta = _timed(lambda: [contains_lp(Ms[i], X[i]) for i in range(qa)], 3) / qa
    lp = ConeLP(d, n)
    lp.contains(Ms[0], X[0])
    tb = _timed(lambda: [lp.contains(Ms[i], X[i]) for i in range(qb)], 3) / qb
    tc = _timed(lambda: [contains(Ms[i], X[i], method="facets") for i in range(qb)], 3) / qb
    td = _timed(lambda: contains_batch(Ms, X), 3) / K
    cone = Cone(Ms[0])
    te = _timed(lambda: cone.contains(X), 5) / K

    # cross-check the verdicts away from the boundary
    va = np.array([contains_lp(Ms[i], X[i]).contained for i in range(qa)])
    vb = np.array([lp.contains(Ms[i], X[i]).contained for i in range(qb)])
    vc = np.array([contains(Ms[i], X[i], method="facets").contained for i in range(qb)])
    vd = contains_batch(Ms, X)
    margins = np.array([Cone(Ms[i]).margin(X[i]) for i in range(qb)])
    away = np.abs(margins) > 1e-6
    agree_ab = np.all((va == vb[:qa])[away[:qa]])
    agree_bc = np.all((vb == vc)[away])
    agree_cd = np.all((vc == vd[:qb])[away])

    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"cone containment, {d} x {n} cones (seed {args.seed}; 1-min load average {load:.2f}, "
          f"{os.cpu_count()} cpus)")
    rows = [
        ("(a) cvxpy Problem per query (baseline)", ta, qa),
        ("(b) ConeLP: Clarabel API, persistent solver", tb, qb),
        ("(c) facet test per query (facets per cone)", tc, qb),
        ("(d) contains_batch, per cone (10,000 cones)", td, K),
        ("(e) one Cone vs 10,000 vectors, per vector", te, K),
    ]
    for label, t, count in rows:
        print(f"  {label:<46} {t * 1e6:12.3f} us/query  x{ta / t:12.1f}   ({count} queries)")
    print(f"  verdicts agree away from the boundary: a=b {agree_ab}, b=c {agree_bc}, "
          f"c=d {agree_cd}")
    print("  targets: (b) >= 50x, (d) >= 500x, (e) >= 1e5x")

    # ---- mu_crit table of 1,000 random 8-gons
    t0 = time.perf_counter()
    derive()
    t_derive = time.perf_counter() - t0
    mu_crit_table(Part.create([[0, 0], [1, 0], [0, 1]]))  # lambdify once
    polys = [random_polygon(rng) for _ in range(50 if args.quick else 1000)]
    t0, c0 = time.perf_counter(), time.process_time()
    parts = [Part.create(v, name=f"poly{k}") for k, v in enumerate(polys)]
    t_parts, c_parts = time.perf_counter() - t0, time.process_time() - c0
    t_table = _timed(lambda: [mu_crit_table(p, mus=("0.2", "0.9")) for p in parts], 3)
    c0 = time.process_time()
    for p in parts:
        mu_crit_table(p, mus=("0.2", "0.9"))
    c_table = time.process_time() - c0
    stable = sum(len(p.stable_edges) for p in parts)
    print(f"mu_crit table of 1,000 random 8-gons ({stable} stable edges, mus 0.2 and 0.9): "
          f"{t_table:.3f} s wall, {c_table:.3f} s CPU (target < 1 s)")
    print(f"  building the 1,000 parts: {t_parts:.3f} s wall, {c_parts:.3f} s CPU; "
          f"parts + table {c_parts + c_table:.3f} s CPU; one-off sympy derivation {t_derive:.2f} s")


if __name__ == "__main__":
    main()

"""Lemma 9 (the thesis's closed form) against the frictionless energy model, and timings.

Run: ``.venv/bin/python examples/lemma9_vs_model.py [--polygons N] [--seed S]``

For seeded random convex polygons (uniform density, and with the CG moved toward a random hull
point, which creates unstable edges) and random openings, it compares three routes to the outcome
of a pure tilt from every stable (edge, palm):

* ``lemma9``: :func:`quasistatic.palms.tilt.lemma9_outcome` (ray test on C_P, Sec. 7.4);
* ``model``: :func:`quasistatic.palms.tilt.tilt_outcome` (event-driven tilt in the energy model);
* ``execute``: :func:`quasistatic.palms.simulate.execute` (fine steps of 0.01 rad, energy descent).

It prints the disagreement rates and the time per call of each route (baseline = execute), the
time of the two opening partitions of one node, and whether the executor's visited nodes depend on
its increment (random control polylines mixing tilts and squeezes).
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from quasistatic import Part
from quasistatic.palms.manipulator import beta_max
from quasistatic.palms.sampling import random_controls, random_part
from quasistatic.palms.simulate import execute
from quasistatic.palms.tilt import lemma9_outcome, tilt_intervals, tilt_outcome
from quasistatic.progress import progress


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--polygons", type=int, default=30)
    ap.add_argument("--seed", type=int, default=2026)
    ap.add_argument("--quick", action="store_true", help="2 polygons per case (for CI)")
    args = ap.parse_args()
    if args.quick:
        args.polygons = 2
    rng = np.random.default_rng(args.seed)
    times = {"lemma9": 0.0, "model": 0.0, "execute": 0.0}
    for uniform in (True, False):
        for sliding in (True, False):
            n = lem_vs_model = model_vs_exec = lem_vs_exec = 0
            for _ in progress(range(args.polygons), unit="polygon",
                              desc=f"uniform={uniform}, sliding={sliding}"):
                part = random_part(rng, int(rng.integers(3, 9)), uniform)
                for e in part.stable_edges:
                    for palm in ("left", "right"):
                        phi = float(rng.uniform(0.05, 3.1))
                        t0 = time.perf_counter()
                        lem = lemma9_outcome(part, e, palm, phi, sliding)
                        t1 = time.perf_counter()
                        mod = tilt_outcome(part, e, palm, phi, sliding)
                        t2 = time.perf_counter()
                        s = 1.0 if palm == "left" else -1.0
                        b = beta_max(phi)
                        ex = execute(part, e, palm, [(phi, s * b), (phi, -s * b)],
                                     sliding_transfer=sliding)
                        t3 = time.perf_counter()
                        times["lemma9"] += t1 - t0
                        times["model"] += t2 - t1
                        times["execute"] += t3 - t2
                        if mod.kind == "balanced" or lem.kind == "balanced":
                            continue
                        n += 1
                        lem_vs_model += lem.to != mod.to
                        model_vs_exec += mod.to != ex.final
                        lem_vs_exec += lem.to != ex.final
            label = ("uniform density" if uniform else "CG moved (unstable edges)") + (
                ", sliding transfers" if sliding else ", no sliding transfer")
            print(f"{label:55s} tilts {n:5d}  lemma9 != model {lem_vs_model / n:6.1%}  "
                  f"model != execute {model_vs_exec / n:6.1%}  lemma9 != execute "
                  f"{lem_vs_exec / n:6.1%}")
    base = times["execute"]
    print("time per route (baseline execute = 1): " + ", ".join(
        f"{k} {v / base:.3f}" for k, v in times.items()))
    # opening partitions of one node: the model's (default) against Lemma 9's closed form
    for n in (5, 10, 20):
        a = np.linspace(0.0, 2.0 * math.pi, n, endpoint=False) + rng.uniform(0.0, 0.2, n)
        part = Part.create(np.c_[np.cos(a), np.sin(a)] * rng.uniform(0.8, 1.2, (n, 1)))
        e = part.stable_edges[0]
        t0 = time.perf_counter()
        tilt_intervals(part, e, "left", method="model")
        t1 = time.perf_counter()
        tilt_intervals(part, e, "left", method="lemma9")
        t2 = time.perf_counter()
        print(f"tilt_intervals of one node, {n:2d}-gon: model {1e3 * (t1 - t0):7.1f} ms, "
              f"lemma9 {1e3 * (t2 - t1):6.2f} ms, ratio {(t1 - t0) / (t2 - t1):6.1f}")
    # the executor's increment: random 4-point control polylines, 0.01 vs 0.002 rad
    same = total = 0
    for _ in range(args.polygons * 2):
        part = random_part(rng, int(rng.integers(3, 8)), True)
        e = int(rng.choice(part.stable_edges))
        palm = str(rng.choice(["left", "right"]))
        pts = random_controls(rng)
        for sliding in (True, False):
            a = execute(part, e, palm, pts, sliding_transfer=sliding, step=0.01)
            b = execute(part, e, palm, pts, sliding_transfer=sliding, step=0.002)
            same += a.visited == b.visited
            total += 1
    print(f"executor, 0.01 vs 0.002 rad increments: same visited nodes in {same}/{total} runs")


if __name__ == "__main__":
    main()

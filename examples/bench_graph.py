"""Benchmark: transition graph construction and reorientation planning for random N-gons.

Run:  PYTHONPATH=. .venv/bin/python examples/bench_graph.py [--seed 0] [--parts 5] [--plans 20]
      PYTHONPATH=. .venv/bin/python examples/bench_graph.py --theorems 40 [--method model]

For N = 5, 10, ..., 40 (N random points on an ellipse, CG displaced, so every polygon has N edges,
some of them unstable):

(a) baseline graph: the arcs found by *sampling* openings -- one Lemma 9 outcome
    (``lemma9_outcome``) per node and per sampled opening (``--samples`` openings uniformly in
    (0, pi]), the brute-force reading of Thm. 16; it can miss narrow intervals and gives no
    interval ends;
(b) ours: ``transition_graph`` (Lemma 9's exact opening partition, merged per target, SCCs by
    networkx), mu_crit annotations included;
(b') ``transition_graph(method="model")``: the energy model's own partition (for N <=
    ``--model-max-n``);
(c) ``plan`` on the prebuilt graph, random start/goal states with a path: BFS, instantiation
    (openings with margins, Thm. 8 squeezes) and the execution of the whole plan in the
    frictionless model (``simulate.execute``) that validates it; (c') the same without the
    validation (search + instantiation only), to show where the time goes.

Prints per-N medians, the ratio (a)/(b), and the targets of issue 4 (a 20-gon's graph < 50 ms, a
plan < 5 ms); the thesis reports ~1 min for the graph and 1-2 s per plan for a pentagon on a
DECstation 5000/20 (Sec. 3.4).
"""

from __future__ import annotations

import argparse
import importlib
import math
import statistics
import time

import networkx as nx
import numpy as np
from scipy.spatial import ConvexHull

from quasistatic.palms.graph import PALMS, Node, transition_graph
from quasistatic.palms.plan import plan
from quasistatic.palms.tilt import lemma9_outcome
from quasistatic.part import Part

GRAPH_TARGET_MS = 50.0
PLAN_TARGET_MS = 5.0


def random_ngon(rng: np.random.Generator, n: int) -> Part:
    """A convex n-gon: n random points on an ellipse (axes 1 and 1..2, so always convex) with the
    CG displaced from the centroid (so that some edges are unstable)."""
    while True:
        ang = np.sort(rng.uniform(0.0, 2 * math.pi, n))
        if np.min(np.diff(np.r_[ang, ang[0] + 2 * math.pi])) < 0.2 / n:
            continue  # avoid nearly coincident vertices
        pts = np.c_[rng.uniform(1.0, 2.0) * np.cos(ang), np.sin(ang)]
        try:
            return Part.create(pts, cg=rng.uniform(-0.3, 0.3, 2), name=f"random-{n}-gon")
        except ValueError:
            continue


def sampled_arcs(part: Part, samples: int) -> set[tuple[Node, Node]]:
    """Baseline: arcs seen when tilting at ``samples`` sampled openings from every state."""
    arcs = set()
    phis = np.linspace(math.pi / samples, math.pi, samples)
    for i in part.stable_edges:
        for palm in PALMS:
            for phi in phis:
                out = lemma9_outcome(part, i, palm, float(phi))
                if out.to_edge is not None and out.kind != "blocked":
                    arcs.add((Node(i, palm), Node(int(out.to_edge), str(out.to_palm))))
    return arcs


def theorem_check(count: int, method: str, seed: int) -> None:
    """Premises of Thm. 12, 14, 15, Cor. 13 vs strong connectivity on ``count`` seeded polygons
    (convex hulls of 3-9 random points near a circle, every other one with its CG displaced),
    both device modes.
    """
    from quasistatic.errors import InputError
    from quasistatic.palms.graph import (
        corollary13_premise,
        theorem12_premise,
        theorem14_premise,
        theorem15_premise,
    )

    rng = np.random.default_rng(seed)
    held = {"12": 0, "13": 0, "14": 0, "15": 0}
    violated = {k: 0 for k in held}
    orientable = [0, 0]
    for k in range(count):
        n = int(rng.integers(3, 10))
        ang = np.sort(rng.uniform(0.0, 2 * np.pi, n))
        r = rng.uniform(0.6, 1.4, n)
        pts = np.c_[r * np.cos(ang), r * np.sin(ang)]
        pts = pts[ConvexHull(pts).vertices]
        part = Part.create(pts)
        if k % 2:
            try:
                part = Part.create(pts, cg=part.cg + rng.normal(scale=0.25, size=2))
            except InputError:
                pass
        for sliding in (True, False):
            g = transition_graph(part, sliding_transfer=sliding, method=method, annotate=False)
            orientable[sliding] += g.orientable
            for name, f in (("12", theorem12_premise), ("13", corollary13_premise),
                            ("14", theorem14_premise), ("15", theorem15_premise)):
                if f(part, sliding_transfer=sliding):
                    held[name] += 1
                    violated[name] += not g.orientable
    print(f"{count} polygons, outcomes {method!r}: premise held {held}, "
          f"held but not strongly connected {violated}; orientable with sliding transfers "
          f"{orientable[1]}/{count}, without {orientable[0]}/{count}")


def _ms(fn) -> tuple[float, object]:
    t0 = time.perf_counter()
    res = fn()
    return 1e3 * (time.perf_counter() - t0), res


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--parts", type=int, default=5, help="random parts per N")
    ap.add_argument("--plans", type=int, default=20, help="plans per part")
    ap.add_argument("--samples", type=int, default=32, help="openings sampled by the baseline")
    ap.add_argument("--baseline-max-n", type=int, default=40,
                    help="largest N for the sampled baseline")
    ap.add_argument("--model-max-n", type=int, default=10,
                    help="largest N for the (slow) model-route graph")
    ap.add_argument("--theorems", type=int, default=0, metavar="COUNT",
                    help="instead of timing: check the orientability theorems on COUNT polygons")
    ap.add_argument("--method", choices=("lemma9", "model"), default="lemma9",
                    help="tilt outcomes for --theorems")
    a = ap.parse_args()
    if a.theorems:
        theorem_check(a.theorems, a.method, a.seed)
        return
    rng = np.random.default_rng(a.seed)
    plan_mod = importlib.import_module("quasistatic.palms.plan")

    def search_only(part, s, t, g):
        """plan() with the model execution replaced by 'the path was followed' (timing only)."""
        real = plan_mod._execute
        plan_mod._execute = lambda part_, node, controls, sliding=True: (t, tuple(path_of[0]))
        try:
            import networkx as nx_

            path_of[0] = nx_.shortest_path(g.digraph, s, t)
            return plan(part, s, t, graph=g)
        finally:
            plan_mod._execute = real

    path_of: list = [None]
    print(f"{'N':>3} {'states':>6} {'arcs':>5} {'graph ms':>9} {'sampled ms':>10} {'ratio':>6} "
          f"{'missed':>6} {'model ms':>9} {'plan ms':>8} {'max':>7} {'search ms':>9} "
          f"{'failed':>6}")
    summary = {}
    for n in range(5, 41, 5):
        g_ms, s_ms, m_ms, p_ms, q_ms = [], [], [], [], []
        missed, failed, n_states, n_arcs = 0, 0, [], []
        for _ in range(a.parts):
            part = random_ngon(rng, n)
            transition_graph(part)  # warm-up (imports, the mu_crit derivation once)
            t, g = _ms(lambda part=part: transition_graph(part))
            g_ms.append(t)
            n_states.append(len(g.nodes))
            n_arcs.append(len(g.arcs))
            if n <= a.baseline_max_n:
                t, arcs = _ms(lambda part=part: sampled_arcs(part, a.samples))
                s_ms.append(t)
                missed += len({(x.source, x.target) for x in g.arcs} - arcs)
            if n <= a.model_max_n:
                m_ms.append(_ms(lambda part=part: transition_graph(part, method="model"))[0])
            states = g.states
            pairs = [(s, t) for s in states for t in states
                     if s != t and nx.has_path(g.digraph, s, t)]
            for k in rng.permutation(len(pairs))[: a.plans]:
                s, t = pairs[int(k)]
                dt, p = _ms(lambda s=s, t=t, part=part, g=g: plan(part, s, t, graph=g))
                p_ms.append(dt)
                failed += not p.found
                q_ms.append(_ms(lambda s=s, t=t, part=part, g=g: search_only(part, s, t, g))[0])
        med = statistics.median
        gm = med(g_ms)
        sm = med(s_ms) if s_ms else float("nan")
        mm = med(m_ms) if m_ms else float("nan")
        pm = med(p_ms) if p_ms else float("nan")
        qm = med(q_ms) if q_ms else float("nan")
        px = max(p_ms) if p_ms else float("nan")
        summary[n] = (gm, pm, qm, mm)
        print(f"{n:>3} {med(n_states):>6.0f} {med(n_arcs):>5.0f} {gm:>9.2f} {sm:>10.1f} "
              f"{sm / gm:>6.1f} {missed:>6} {mm:>9.1f} {pm:>8.2f} {px:>7.1f} {qm:>9.3f} "
              f"{failed:>6}")
    g20, p20, q20, _ = summary[20]
    print(f"\n20-gon: graph {g20:.2f} ms (target < {GRAPH_TARGET_MS:.0f} ms: "
          f"{GRAPH_TARGET_MS / g20:.1f}x under); plan {p20:.2f} ms median with its validation in "
          f"the model, {q20:.3f} ms for search + instantiation (target < {PLAN_TARGET_MS:.0f} ms: "
          f"{PLAN_TARGET_MS / p20:.2f}x / {PLAN_TARGET_MS / q20:.0f}x)")
    g5, p5, _, m5 = summary[5]
    print(f"pentagon vs the thesis (DECstation, Sec. 3.4): graph {g5:.2f} ms vs ~60 s "
          f"({60e3 / g5:.0f}x), model-route graph {m5:.0f} ms; plan {p5:.2f} ms vs 1-2 s "
          f"({1e3 / p5:.0f}x or more)")
    print("'missed' = arcs of the exact graph that the sampled baseline did not see; "
          "'failed' = plans not found although the graph has a path (the model refused every "
          "candidate opening of some arc on the tried paths).")


if __name__ == "__main__":
    main()

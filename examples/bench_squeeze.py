"""Benchmark: symbolic mu_jam of two-palm squeezes vs the numeric route, graph annotations, plans.

1. mu_jam over N (part, edge, palm, phi) closing squeezes of seeded random polygons: the
   lambdified derivation (:func:`fscells.device.mu_jam_batch`, one vectorized call) against the
   numeric route, ``fscells.analyze`` of the contact system plus bisection on mu (to 1e-6, on a
   subset: it costs ~25 analyses per squeeze), per squeeze; agreement on the subset.
2. ``fscells graph --mu 0.5`` of a regular and a seeded random 20-gon: in process and as a CLI
   process (start-up included).
3. Homing sequences of random N-gons: plain (and how many of its squeezes may jam) against
   jam-aware.
4. Plans on the benchmark polygons: how often the plain plan has a closing squeeze that may jam
   at mu, and how often the jam-aware plan then differs (or none exists).

Times are process CPU times (``time.process_time``), which a shared machine inflates less than
wall-clock times. Run: ``.venv/bin/python examples/bench_squeeze.py`` (``--quick``: a few
seconds).
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from fscells.device import (
    MU_JAM_MAX,
    annotate_plan,
    jam_aware_plan,
    mu_jam_batch,
    squeeze,
    squeeze_configuration,
    squeeze_derivation,
    squeeze_graph,
)
from fscells.device.mu_jam import canonical_arrays
from quasistatic.palms.graph import transition_graph
from quasistatic.palms.plan import plan
from quasistatic.palms.sampling import random_polygon

#: Tilt outcomes of the graphs the plans are searched in (plans are validated in the model).
PLAN_METHOD = "lemma9"

#: Bisection of the numeric baseline stops at this width of the mu bracket.
BISECTION_TOL = 1e-6


def cases(rng: np.random.Generator, count: int) -> list:
    out: list = []
    while len(out) < count:
        part = random_polygon(rng, int(rng.integers(4, 10)))
        for e in part.stable_edges:
            for palm in ("left", "right"):
                cfg = squeeze_configuration(part, e, palm, float(rng.uniform(0.1, 3.0)))
                if cfg.degenerate is None:
                    out.append((part, cfg))
    return out[:count]


def numeric_mu_jam(part, cfg) -> float | None:
    """The baseline: analyze + bisection on mu between a stable and an unstable value."""
    def stable(mu: float) -> bool:
        return bool(squeeze(part, cfg.edge, cfg.palm, cfg.opening, mu).report.first_order_stable)

    lo, hi = BISECTION_TOL, MU_JAM_MAX
    if not stable(lo):
        return 0.0
    if stable(hi):
        return None
    while hi - lo > BISECTION_TOL:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if stable(mid) else (lo, mid)
    return 0.5 * (lo + hi)


def bench_mu_jam(n: int, n_numeric: int) -> None:
    rng = np.random.default_rng(2026)
    t0 = time.process_time()
    squeeze_derivation()
    t_derive = time.process_time() - t0
    cs = cases(rng, n)
    arrs = canonical_arrays([c for _, c in cs])
    mu_jam_batch(*(a[:10] for a in arrs))  # warm-up (first numpy calls)
    t0 = time.process_time()
    sym = mu_jam_batch(*arrs)
    t_sym = time.process_time() - t0
    t0 = time.process_time()
    num = [numeric_mu_jam(p, c) for p, c in cs[:n_numeric]]
    t_num = time.process_time() - t0
    agree = sum((v is None and math.isnan(s)) or (v is not None and abs(v - s) <= 1e-5)
                for v, s in zip(num, sym[:n_numeric], strict=True))
    per_sym, per_num = t_sym / n, t_num / n_numeric
    print(f"mu_jam over {n} squeezes (derivation + lambdify once: {t_derive:.2f} s)")
    print(f"  symbolic, one vectorized call: {t_sym * 1e3:.1f} ms ({per_sym * 1e6:.2f} us per "
          "squeeze)")
    print(f"  numeric analyze + bisection:   {per_num * 1e3:.1f} ms per squeeze "
          f"(on {n_numeric} squeezes, {t_num:.1f} s)")
    print(f"  ratio: {per_num / per_sym:,.0f}x; agreement on the subset: {agree}/{n_numeric} "
          f"(|difference| <= 1e-5); stable up to MU_JAM_MAX: {int(np.isnan(sym).sum())}, "
          f"mu_jam = 0: {int((sym == 0).sum())}")


def _graph_parts() -> list:
    from bench_graph import random_ngon

    from quasistatic import Part

    k = 20
    ang = 2 * math.pi * np.arange(k) / k
    return [Part.create(np.c_[np.cos(ang), np.sin(ang)], name="regular 20-gon"),
            random_ngon(np.random.default_rng(GRAPH_SEED), k)]


#: Seed of the random 20-gon (``examples/bench_graph.py``'s ``random_ngon``).
GRAPH_SEED = 0


def bench_graph(repeats: int, quick: bool = False) -> None:
    """``fscells graph --mu 0.5`` of a regular and a random 20-gon: in process (CPU time, a new
    part object each time, imports warmed up) and as a CLI process (wall-clock and the child's
    CPU time, interpreter start-up included). ``quick``: the random 20-gon only."""
    import json
    import os
    import resource
    import subprocess
    import sys
    import tempfile

    from quasistatic import Part

    exe = os.path.join(os.path.dirname(sys.executable), "fscells")
    for part in _graph_parts()[1:] if quick else _graph_parts():
        def fresh(part: Part = part) -> Part:
            # a new Part object: the outcome partitions are cached per part object
            return Part.create(part.vertices, cg=part.cg, name=part.name)

        squeeze_graph(fresh(), 0.5)  # warm-up of the lazy imports
        t_g, t_sg = [], []
        for _ in range(repeats):
            q = fresh()
            t0 = time.process_time()
            transition_graph(q, mu=0.5)
            t_g.append(time.process_time() - t0)
            q = fresh()
            t0 = time.process_time()
            sg = squeeze_graph(q, 0.5)
            t_sg.append(time.process_time() - t0)
        walls, cpus = [], []
        with tempfile.TemporaryDirectory() as tmp:
            f = os.path.join(tmp, "part.json")
            with open(f, "w", encoding="utf-8") as fh:
                json.dump({"name": part.name, "vertices": part.vertices.tolist(),
                           "cg": list(map(float, part.cg))}, fh)
            for _ in range(repeats):
                before = resource.getrusage(resource.RUSAGE_CHILDREN)
                t0 = time.perf_counter()
                subprocess.run([exe, "graph", f, "--mu", "0.5", "--json"], check=True,
                               stdout=subprocess.DEVNULL)
                walls.append(time.perf_counter() - t0)
                after = resource.getrusage(resource.RUSAGE_CHILDREN)
                cpus.append(after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime)
        print(f"fscells graph of the {part.name} ({len(sg.squeeze)} nodes), mu = 0.5, median of "
              f"{repeats}:")
        print(f"  in process: transition graph alone {np.median(t_g) * 1e3:.0f} ms, with squeeze "
              f"annotations {np.median(t_sg) * 1e3:.0f} ms (CPU)")
        print(f"  CLI process: {np.median(walls) * 1e3:.0f} ms wall-clock, "
              f"{np.median(cpus) * 1e3:.0f} ms CPU (target < 1000 ms)")


def bench_homing(ns: tuple[int, ...], slidings: tuple[bool, ...], mu: float = 0.5) -> None:
    """Homing sequences of ``random_ngon`` parts (one per N, seed GRAPH_SEED): the plain search
    (``quasistatic home --mu``) and its annotation against the jam-aware one (``fscells
    home``), process CPU times; the outcome tables are built once and shared."""
    from bench_graph import random_ngon

    from fscells.device import annotate_homing, jam_aware_home
    from quasistatic.palms.homing import home, outcome_tables

    rng = np.random.default_rng(GRAPH_SEED)
    print(f"homing at mu = {mu} (random_ngon, seed {GRAPH_SEED}, one part per N):")
    print("   N  sliding  stable  plain: tilts jamming  jam-aware: found tilts  "
          "tables s  plain s  annotate s  jam-aware s")
    for n in ns:
        part = random_ngon(rng, n)
        for sliding in slidings:
            t0 = time.process_time()
            tb = outcome_tables(part, sliding_transfer=sliding)
            t1 = time.process_time()
            h = home(part, mu=mu, sliding_transfer=sliding, tables=tb)
            t2 = time.process_time()
            walks = annotate_homing(part, h, mu)
            t3 = time.process_time()
            j = jam_aware_home(part, mu=mu, sliding_transfer=sliding, tables=tb)
            t4 = time.process_time()
            assert all(w.jamming_possible is not True for w in j.jamming)
            jams = sum(w.jamming_possible is True for w in walks)
            print(f"  {n:>2}  {str(sliding):<7}  {len(part.stable_edges):>6}  "
                  f"{len(h.motions):>12} {jams:>8}  {str(j.found):>16} {len(j.homing.motions):>5}  "
                  f"{t1 - t0:>8.2f}  {t2 - t1:>7.2f}  {t3 - t2:>10.2f}  {t4 - t3:>11.2f}")


def bench_plans(n_parts: int, mus: tuple[float, ...]) -> None:
    rng = np.random.default_rng(7)
    parts = [random_polygon(rng, int(rng.integers(5, 9))) for _ in range(n_parts)]
    print(f"plans on {n_parts} random polygons (first stable state on the left palm to every "
          f"other stable edge, either palm; {PLAN_METHOD} graph):")
    print("  mu    plans  with a jamming squeeze  jam-aware changed  jam-aware not found")
    for mu in mus:
        total = jamming = changed = lost = 0
        for part in parts:
            st = part.stable_edges
            for g in st[1:]:
                p = plan(part, f"{st[0]}:left", f"{g}:any", method=PLAN_METHOD)
                if not p.found or not p.steps:
                    continue
                total += 1
                if not any(w.jamming_possible is True for w in annotate_plan(part, p, mu)):
                    continue
                jamming += 1
                ja = jam_aware_plan(part, f"{st[0]}:left", f"{g}:any", mu, method=PLAN_METHOD)
                if ja.found:
                    changed += 1
                    assert all(w.jamming_possible is not True for w in ja.jamming)
                else:
                    lost += 1
        print(f"  {mu:<5} {total:>5}  {jamming:>22}  {changed:>17}  {lost:>19}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="a few seconds (for CI)")
    a = ap.parse_args()
    if a.quick:
        bench_mu_jam(1000, 2)
        bench_graph(1, quick=True)
        bench_homing((5, 8), (True,))
        bench_plans(1, (1.0,))
    else:
        bench_mu_jam(10_000, 30)
        bench_graph(5)
        bench_homing((5, 8, 12, 20), (True, False))
        bench_plans(12, (0.3, 0.6, 1.0))


if __name__ == "__main__":
    main()

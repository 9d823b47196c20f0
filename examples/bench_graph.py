"""Benchmark: the exact transition graph, the Lemma 9 and model routes, and validated plans.

Run:  .venv/bin/python examples/bench_graph.py [--seed 0] [--parts 3] [--plans 10] [--quick]
                                                [--baseline REV]
      .venv/bin/python examples/bench_graph.py --theorems 40 [--method exact|lemma9|model]

For N = 5, 10, ..., 60 (N random points on an ellipse with axes 1 and 1..2, the CG displaced, so
every polygon has N edges, some of them unstable; the 40-gons are the "near-round" parts):

* ``exact ms``: ``transition_graph(part)`` (the default: the model's partition with ends at the
  critical openings), mu_crit annotations included;
* ``lemma9 ms``: ``transition_graph(part, method="lemma9")`` (the thesis's closed form);
* ``model ms``: ``transition_graph(part, method="model")`` -- the model's outcomes by probing and
  bisection, the model route the exact one replaces (for N <= ``--model-max-n``), and the ratio;
* ``base ms`` (only with ``--baseline REV``): the model route of git revision ``REV`` of this
  repository on the very same parts (for N <= ``--model-max-n``), and its ratio to the exact
  route. The revision is extracted with ``git archive`` into a temporary directory and timed in
  one subprocess per N (``PYTHONPATH`` set to that directory, a warm-up call first), so the
  exact route is compared with the model route as it was then, not with today's model route,
  which shares the exact route's executor;
* ``l9 diff``: Lemma 9's disagreement with the exact route, the fraction of all (node, opening)
  pairs where the arcs differ (``lemma9_differences``, measure of openings over nodes x pi);
* ``plan ms`` / ``max``: median / worst validated plan on the prebuilt exact graph, random start
  and goal with a path whose arcs have an interval twice the plan margin wide; ``failed``: such
  plans not found.

Then: a round 40-gon with >= 30 stable states (exact graph), the growth of the medians with N
(least-squares exponent of time ~ N^k), the Lemma 9 route's growth on round all-stable
N-gons against their number of arcs, and the exact graph of regular 20-, 40- and 64-gons.
Progress goes to stderr (tqdm if installed). ``--quick``: N = 5, 10, one part, a few plans, a
round 12-gon and a regular 12-gon (seconds on an idle machine).
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any, NoReturn

import networkx as nx
import numpy as np
from scipy.spatial import ConvexHull

from quasistatic.palms.graph import transition_graph
from quasistatic.palms.plan import plan
from quasistatic.palms.sampling import random_part, random_polygon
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


def round_ngon(rng: np.random.Generator, n: int, jitter: float = 0.15) -> Part:
    """A near-regular n-gon (angles jittered by ``jitter`` of a sector), uniform density: most
    or all edges stable."""
    k = np.arange(n)
    ang = 2 * math.pi * (k + rng.uniform(-jitter, jitter, n)) / n
    return Part.create(np.c_[np.cos(ang), np.sin(ang)], name=f"round-{n}-gon")


def regular_ngon(rng: np.random.Generator, n: int) -> Part:
    """The regular n-gon on the unit circle, uniform density (``rng`` unused: one shape per n),
    every edge stable and its critical openings at simple fractions of pi."""
    ang = 2 * math.pi * np.arange(n) / n
    return Part.create(np.c_[np.cos(ang), np.sin(ang)], name=f"regular-{n}-gon")


def polygon_families() -> dict[str, Any]:
    """The polygon families of the grid and dense checks, by name: ``ellipse``
    (:func:`random_ngon`), ``star`` (``quasistatic.palms.sampling.random_part``, star-shaped,
    mostly non-convex, the CG moved toward the hull), ``near-regular`` (its
    ``random_polygon``), ``round`` (:func:`round_ngon`) and ``regular`` (:func:`regular_ngon`,
    not random); each is called as ``f(rng, n)``."""
    return {"ellipse": random_ngon, "star": random_part, "near-regular": random_polygon,
            "round": round_ngon, "regular": regular_ngon}


def polygon_size(text: str) -> int:
    """An argparse type: a polygon size N, 3 to 64 (the graph's limit), or 0 for the default."""
    try:
        n = int(text)
    except ValueError as err:
        raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from err
    if n != 0 and not 3 <= n <= 64:
        raise argparse.ArgumentTypeError(f"expected 3 to 64 (or 0: the default), got {n}")
    return n


def growth(ns: list[float], ts: list[float]) -> float:
    """Least-squares exponent k of t ~ N^k."""
    x, y = np.log(np.asarray(ns, float)), np.log(np.asarray(ts, float))
    return float(np.polyfit(x, y, 1)[0]) if len(ns) > 1 else float("nan")


def _progress(total: int):
    try:
        from tqdm import tqdm
    except ImportError:  # pragma: no cover - tqdm is optional
        return None
    return tqdm(total=total, file=sys.stderr, leave=False)


def _usable_path(g, s, t, margin):
    view = nx.subgraph_view(g.digraph, filter_edge=lambda u, v: any(
        hi - lo >= 2 * margin for lo, hi in g.digraph[u][v]["arc"].openings))
    return nx.has_path(view, s, t)


def disagreement(part, g) -> float:
    from quasistatic.palms.graph import lemma9_differences

    d = lemma9_differences(part, sliding_transfer=g.sliding_transfer)
    return sum(x.hi - x.lo for x in d) / (len(g.nodes) * math.pi) if g.nodes else 0.0


#: The runner of ``--baseline``: reads ``{"parts": [{"vertices", "cg", "radius_of_gyration"}]}``
#: as JSON on stdin, builds the parts with the revision's ``Part.create``, times its model route
#: per part after one warm-up call and writes the milliseconds as a JSON list on stdout.
BASELINE_RUNNER = """\
import inspect, json, os, sys, time

root = os.path.realpath(os.environ["PYTHONPATH"])
# An editable install's finder would fill in modules the revision lacks from another checkout.
sys.meta_path[:] = [f for f in sys.meta_path if "__editable__" not in f.__module__]
from quasistatic.part import Part

if os.path.exists(os.path.join(root, "quasistatic", "palms", "graph.py")):
    from quasistatic.palms.graph import transition_graph
else:
    from quasistatic.graph import transition_graph

def check_origin():
    for name, mod in list(sys.modules.items()):
        where = getattr(mod, "__file__", None) or root + os.sep
        inside = os.path.realpath(where).startswith(root + os.sep)
        if name.split(".")[0] in ("quasistatic", "fscells") and not inside:
            raise SystemExit(f"{name} imported from {where}, not from {root}")

check_origin()
with_rho = "radius_of_gyration" in inspect.signature(Part.create).parameters
parts = []
for p in json.load(sys.stdin)["parts"]:
    kw = {"radius_of_gyration": p["radius_of_gyration"]} if with_rho else {}
    parts.append(Part.create(p["vertices"], cg=p["cg"], **kw))
transition_graph(parts[0], method="model")  # warm-up
ms = []
for part in parts:
    t0 = time.perf_counter()
    transition_graph(part, method="model")
    ms.append(1e3 * (time.perf_counter() - t0))
check_origin()
json.dump(ms, sys.stdout)
"""


def _fail(message: str) -> NoReturn:
    print(f"{Path(sys.argv[0]).name}: error: {message}", file=sys.stderr)
    sys.exit(2)


def extract_revision(rev: str, dest: str) -> None:
    """Extract revision ``rev`` of the repository holding this script into ``dest``
    (``git archive | tar -x``); one line on stderr and exit status 2 if that is impossible."""
    root = Path(__file__).resolve().parent.parent
    if shutil.which("git") is None:
        _fail(f"--baseline {rev}: git not found")
    if shutil.which("tar") is None:
        _fail(f"--baseline {rev}: tar not found")
    git = ["git", "-C", str(root)]
    if subprocess.run([*git, "rev-parse", "--git-dir"], capture_output=True).returncode:
        _fail(f"--baseline {rev}: {root} is not a git checkout")
    found = subprocess.run([*git, "rev-parse", "--verify", "--quiet", "--end-of-options",
                            f"{rev}^{{commit}}"], capture_output=True, text=True)
    if found.returncode or rev.startswith("-"):
        _fail(f"--baseline {rev}: no such revision in {root}")
    archive = subprocess.Popen([*git, "archive", found.stdout.strip()], stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE)
    untar = subprocess.run(["tar", "-x", "-C", dest], stdin=archive.stdout, capture_output=True)
    archive.stdout.close()
    err = archive.stderr.read().decode(errors="replace")
    archive.stderr.close()
    if archive.wait() or untar.returncode:
        lines = (err + untar.stderr.decode(errors="replace")).strip().splitlines()
        _fail(f"--baseline {rev}: extraction failed: {lines[-1] if lines else '?'}")


def time_baseline(rev: str, root: str, parts: list[Part]) -> list[float]:
    """The model route's milliseconds per part at revision ``rev`` (extracted in ``root``), in
    one subprocess; one line on stderr and exit status 2 if it fails."""
    runner = os.path.join(root, "_bench_graph_baseline.py")
    if not os.path.exists(runner):
        with open(runner, "w") as f:
            f.write(BASELINE_RUNNER)
    data = {"parts": [{"vertices": p.vertices.tolist(), "cg": [float(c) for c in p.cg],
                       "radius_of_gyration": float(p.radius_of_gyration)} for p in parts]}
    env = {**os.environ, "PYTHONPATH": root}
    res = subprocess.run([sys.executable, runner], input=json.dumps(data), text=True,
                         capture_output=True, env=env, cwd=root)
    if res.returncode:
        lines = res.stderr.strip().splitlines()
        _fail(f"--baseline {rev}: the runner failed: {lines[-1] if lines else '?'}")
    try:
        ms = json.loads(res.stdout)
    except json.JSONDecodeError:
        _fail(f"--baseline {rev}: the runner wrote no timings: {res.stdout.strip()[-200:]!r}")
    if len(ms) != len(parts):
        _fail(f"--baseline {rev}: the runner timed {len(ms)} of {len(parts)} parts")
    return [float(t) for t in ms]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--parts", type=int, default=3, help="random parts per N")
    ap.add_argument("--plans", type=int, default=10, help="plans per part")
    ap.add_argument("--max-n", type=int, default=60, help="largest N")
    ap.add_argument("--model-max-n", type=int, default=20,
                    help="largest N for the (slow) model-route graph")
    ap.add_argument("--quick", action="store_true", help="a few seconds: N = 5, 10")
    ap.add_argument("--theorems", type=int, default=0, metavar="COUNT",
                    help="instead of timing: check the orientability theorems on COUNT polygons")
    ap.add_argument("--method", choices=("exact", "lemma9", "model"), default="exact",
                    help="tilt outcomes for --theorems")
    ap.add_argument("--baseline", metavar="REV", default=None,
                    help="also time the model route of git revision REV on the same parts")
    a = ap.parse_args()
    if a.theorems:
        theorem_check(a.theorems, a.method, a.seed)
        return
    with contextlib.ExitStack() as stack:
        base_root = None
        if a.baseline is not None:
            base_root = stack.enter_context(tempfile.TemporaryDirectory(prefix="bench-graph-"))
            extract_revision(a.baseline, base_root)
        run(a, base_root)


def run(a: argparse.Namespace, base_root: str | None) -> None:
    """The timings of the module docstring; with ``base_root`` (``--baseline``) also the model
    route of the revision extracted there."""
    from quasistatic.palms.plan import OPENING_MARGIN

    ns = [5, 10] if a.quick else list(range(5, a.max_n + 1, 5))
    parts_per_n, plans_per_part = (1, 3) if a.quick else (a.parts, a.plans)
    model_max = 10 if a.quick else a.model_max_n
    rng = np.random.default_rng(a.seed)
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"machine: {os.cpu_count()} cores, load average {load:.1f} at the start (other jobs "
          "running: absolute times are pessimistic, ratios are from the same run)")
    bar = _progress(len(ns) * parts_per_n)
    base_head = f" {'base ms':>9} {'ratio':>6}" if base_root else ""
    print(f"{'N':>3} {'states':>6} {'arcs':>5} {'exact ms':>9} {'lemma9 ms':>9} "
          f"{'model ms':>9} {'ratio':>6}{base_head} {'l9 diff':>7} {'plan ms':>8} {'max':>7} "
          f"{'failed':>6}")
    rows, base_rows = {}, {}
    transition_graph(random_ngon(np.random.default_rng(99), 5))  # warm-up: imports, mu_crit
    for n in ns:
        e_ms, l_ms, m_ms, p_ms, dis = [], [], [], [], []
        failed, n_states, n_arcs, parts = 0, [], [], []
        for _ in range(parts_per_n):
            part = random_ngon(rng, n)
            parts.append(part)
            t, g = _ms(lambda part=part: transition_graph(part))
            e_ms.append(t)
            n_states.append(len(g.nodes))
            n_arcs.append(len(g.arcs))
            l_ms.append(_ms(lambda part=part: transition_graph(part, method="lemma9"))[0])
            if n <= model_max:
                m_ms.append(_ms(lambda part=part: transition_graph(part, method="model"))[0])
            dis.append(disagreement(part, g))
            states = g.states
            pairs = [(s, t) for s in states for t in states
                     if s != t and _usable_path(g, s, t, OPENING_MARGIN)]
            for k in rng.permutation(len(pairs))[:plans_per_part]:
                s, t = pairs[int(k)]
                dt, p = _ms(lambda s=s, t=t, part=part, g=g: plan(part, s, t, graph=g))
                p_ms.append(dt)
                failed += not p.found
            if bar is not None:
                bar.update(1)
        med = statistics.median
        em, lm = med(e_ms), med(l_ms)
        mm = med(m_ms) if m_ms else float("nan")
        pm = med(p_ms) if p_ms else float("nan")
        px = max(p_ms) if p_ms else float("nan")
        rows[n] = (em, lm, mm, pm, px, failed)
        base_col = ""
        if base_root:
            bm = float("nan")
            if n <= model_max:
                bm = base_rows[n] = med(time_baseline(a.baseline, base_root, parts))
            base_col = f" {bm:>9.1f} {bm / em:>6.1f}"
        print(f"{n:>3} {med(n_states):>6.0f} {med(n_arcs):>5.0f} {em:>9.1f} {lm:>9.1f} "
              f"{mm:>9.1f} {mm / em:>6.1f}{base_col} {100 * med(dis):>6.2f}% {pm:>8.2f} "
              f"{px:>7.1f} {failed:>6}", flush=True)
    if bar is not None:
        bar.close()
    # a round 40-gon with >= 30 stable states
    rr = np.random.default_rng(a.seed + 1)
    n_big = 12 if a.quick else 40
    big = round_ngon(rr, n_big)
    while 2 * len(big.stable_edges) < min(30, n_big):
        big = round_ngon(rr, n_big)
    t_big, g_big = _ms(lambda: transition_graph(big))
    t_big_l9 = _ms(lambda: transition_graph(big, method="lemma9"))[0]
    ks = sorted(rows)
    g20 = rows[20] if 20 in rows else rows[ks[-1]]
    ratios = [rows[n][2] / rows[n][0] for n in ks if not math.isnan(rows[n][2])]
    print(f"\ngrowth of the medians (t ~ N^k over N = {ks[0]}..{ks[-1]}): exact graph "
          f"k = {growth(ks, [rows[n][0] for n in ks]):.2f}, Lemma 9 graph "
          f"k = {growth(ks, [rows[n][1] for n in ks]):.2f}, validated plan "
          f"k = {growth(ks, [rows[n][3] for n in ks]):.2f}")
    n20 = 20 if 20 in rows else ks[-1]
    print(f"{n20}-gon: exact graph {g20[0]:.1f} ms (target < {GRAPH_TARGET_MS:.0f} ms), validated "
          f"plan {g20[3]:.2f} ms median (target < {PLAN_TARGET_MS:.0f} ms)")
    print(f"round {n_big}-gon with {len(g_big.nodes)} stable states: exact graph {t_big:.1f} ms "
          f"(target < 300 ms), Lemma 9 graph {t_big_l9:.1f} ms")
    if ratios:
        print(f"model route / exact route (same parts, same run): {min(ratios):.1f}x to "
              f"{max(ratios):.1f}x (target >= 60x)")
    base_ratios = [base_rows[n] / rows[n][0] for n in sorted(base_rows)]
    if base_ratios:
        print(f"model route at {a.baseline} / exact route (same parts, same run): "
              f"{min(base_ratios):.1f}x to {max(base_ratios):.1f}x (target >= 60x)")
    print(f"plans not found although the exact graph has a path with margins >= "
          f"{OPENING_MARGIN} rad: {sum(r[5] for r in rows.values())}")
    # the Lemma 9 route's growth with the number of arcs (round all-stable N-gons)
    sizes = [8, 12] if a.quick else [16, 32, 48, 64]
    arcs, times = [], []
    for n in sizes:
        part = round_ngon(rr, n, jitter=0.05)
        t, g = _ms(lambda part=part: transition_graph(part, method="lemma9", annotate=False))
        arcs.append(len(g.arcs))
        times.append(t)
    print("Lemma 9 route on round N-gons: " + ", ".join(
        f"N={n}: {c} arcs {t:.1f} ms"
        for n, c, t in zip(sizes, arcs, times, strict=True))
        + f"; t ~ arcs^{growth(arcs, times):.2f}")
    # regular N-gons: every node partitioned once per orbit of the rotation group
    regular = []
    for n in ([12] if a.quick else [20, 40, 64]):
        runs = [_ms(lambda n=n: transition_graph(regular_ngon(rr, n)))[0] for _ in range(3)]
        regular.append(f"N={n}: {statistics.median(runs):.1f} ms")
    print("exact graph of regular N-gons (median of 3 fresh parts): " + ", ".join(regular))


if __name__ == "__main__":
    main()

"""The homing search with and without skipping dominated state sets: same answers, fewer sets.

Run:  .venv/bin/python examples/homing_dominance.py [--quick]

144 searches: two random N-gons (``random_ngon`` of ``examples/bench_graph.py``, seed 0) for each
N of 5, 6, 8, 10, 12, 15 and 20, and the four built-in parts; both device modes; frictionless
and with mu = 0.5, to any state and to a goal. Each is run by ``home`` (dominated sets skipped)
and by the plain search over every reachable set (the same search with the dominance filter
replaced by the identity). Prints how many answers differ, how many of those are ties (same
length, same smallest slack) and the sets expanded by each route; exit status 1 if an answer
differs in length or smallest slack. Figures: ``notes/homing.md`` section 4. ``--quick``: the
built-ins only.
"""

from __future__ import annotations

import argparse
import sys

import numpy as np
from bench_graph import random_ngon

from quasistatic.palms import homing
from quasistatic.part import builtin_part

#: Smallest slacks of two routes that agree to this (rad) are a tie (the same motions' slacks).
SLACK_TIE = 1e-12


def cases(quick: bool) -> list:
    rng = np.random.default_rng(0)
    parts = [] if quick else [random_ngon(rng, n) for n in (5, 6, 8, 10, 12, 15, 20)
                              for _ in range(2)]
    parts += [builtin_part(nm) for nm in ("rectangle-3x2", "square", "triangle", "hexagon")]
    out = []
    for p in parts:
        for sliding in (True, False):
            for kw in ({}, {"mu": 0.5}, {"goal": (p.stable_edges[0], None)},
                       {"mu": 0.3, "goal": (p.stable_edges[-1], "left")}):
                out.append((p, sliding, kw))
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="the built-in parts only")
    a = ap.parse_args()
    todo = cases(a.quick)
    pruned = [homing.home(p, sliding_transfer=sl, **kw) for p, sl, kw in todo]
    keep = homing._undominated
    homing._undominated = lambda level, info, earlier: level
    try:
        plain = [homing.home(p, sliding_transfer=sl, **kw) for p, sl, kw in todo]
    finally:
        homing._undominated = keep
    differ = ties = worse = 0
    for x, y in zip(pruned, plain, strict=True):
        dx, dy = x.to_dict(), y.to_dict()
        for key in ("expanded", "reason"):  # a not-found reason quotes the sets expanded
            dx.pop(key)
            dy.pop(key)
        if dx == dy:
            continue
        differ += 1
        same = (x.found == y.found and len(x.motions) == len(y.motions)
                and (not x.found or abs(min(m.slack for m in x.motions)
                                        - min(m.slack for m in y.motions)) <= SLACK_TIE))
        ties += same
        worse += not same
    ex_p = [h.expanded for h in pruned]
    ex_q = [h.expanded for h in plain]
    print(f"{len(todo)} searches: {differ} answers differ, {ties} of them ties (same length, same "
          f"smallest slack), {worse} otherwise")
    print(f"sets expanded: plain search {sum(ex_q)} (largest {max(ex_q)}), skipping dominated "
          f"sets {sum(ex_p)} (largest {max(ex_p)})")
    return 1 if worse else 0


if __name__ == "__main__":
    sys.exit(main())

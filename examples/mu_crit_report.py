"""Regenerate the numbers of notes/mu-crit.md and notes/tables-4.md.

Run:  .venv/bin/python examples/mu_crit_report.py

1. the sympy derivation (roll and slide conditions, mu_crit);
2. Table 4.3 (rectangle 3:2) reproduced by mu_crit_table;
3. Tables 4.1-4.2: the printed outcomes against "roll iff mu > mu_crit";
4. the numeric check: onset tilts of sliding and rolling found by bisection on the palm tilt
   with feasible_motions (Reuleaux enumeration + LP), against arctan(mu) and arctan(w/h).
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

from quasistatic import Part, SolverError, builtin_part, feasible_motions, mu_crit, mu_crit_table
from quasistatic.mu_crit import behavior, derive
from quasistatic.palms.sampling import random_polygon
from quasistatic.progress import progress

# The thesis's printed Tables 4.1-4.2 are the tests' known answers: read them from the checkout.
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from tests.thesis_tables import TABLE_4_1, TABLE_4_2  # noqa: E402


def onset(part: Part, e: int, sign: float, mu: float, test, hi: float = 1.5) -> float | None:
    """Smallest |tilt| in (0, hi) where ``test(result)`` holds, by bisection (1e-6 rad)."""
    if not test(feasible_motions(part, e, sign * hi, mu)):
        return None
    lo = 0.0
    while hi - lo > 1e-6:
        mid = 0.5 * (lo + hi)
        try:
            holds = test(feasible_motions(part, e, sign * mid, mu))
        except SolverError:
            # no class certified: mid is within round-off of a boundary between motions, which
            # is the onset this bisection looks for (to its 1e-6 rad resolution)
            holds = True
        if holds:
            hi = mid
        else:
            lo = mid
    return hi


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true",
                    help="one random polygon in the numeric check instead of three (for CI)")
    polygons = 1 if ap.parse_args().quick else 3
    d = derive()
    print("1. symbolic derivation (palm frame, CG origin, downhill vertex D = (-w, -h))")
    for name in ("roll_rate", "roll_force", "roll_onset_tan", "roll_onset_friction",
                 "roll_max_tan", "slide_speed", "slide_loads", "slide_onset_tan",
                 "slide_limit_mu", "mu_crit"):
        print(f"   {name:<20} = {getattr(d, name)}")

    print("\n2. Table 4.3, rectangle 3:2 (right palm)")
    t = mu_crit_table(builtin_part("rectangle-3x2"), mus=("0.2", "0.9"))
    print("   side  mu_crit(ours)  paper  mu=0.2 (ours/paper)  mu=0.9 (ours/paper)")
    paper = {"a": (1.5, "slide", "slide"), "b": (0.67, "slide", "roll")}
    for side, e in zip("ab", t.edges[:2], strict=True):
        p = paper[side]
        print(f"   {side}     {e.mu_crit_right:<13.4f}  {p[0]:<5}  "
              f"{e.behavior['0.2']['right']}/{p[1]:<14} {e.behavior['0.9']['right']}/{p[2]}")

    print("\n3. Tables 4.1-4.2: printed mu_crit -> predicted outcome vs observed")
    bad = 0
    for label, rows in (("4.1 House, right", {k: (v,) for k, v in TABLE_4_1.items()}),
                        ("4.2 Pseudotriangle, left/right", TABLE_4_2)):
        for side, entries in rows.items():
            for mc, at02, at09 in entries:
                pred = (behavior(mc, 0.2), behavior(mc, 0.9))
                ok = pred == (at02, at09)
                bad += not ok
                print(f"   Table {label:<30} side {side}: mu_crit {mc:<5} predicted "
                      f"{pred[0]}/{pred[1]}, observed {at02}/{at09} {'ok' if ok else 'MISMATCH'}")
    print(f"   mismatches: {bad}")

    print("\n4. numeric onsets (bisection with feasible_motions) vs arctan(mu), arctan(w/h)")
    rng = np.random.default_rng(2026)
    worst = 0.0
    count = 0
    for _ in progress(range(polygons), desc="onset bisections", unit="polygon"):
        part = random_polygon(rng)
        for e in part.stable_edges:
            edge = part.edge(e)
            for palm, sign in (("right", 1.0), ("left", -1.0)):
                mc = mu_crit(part, e, palm)
                w = edge.foot if palm == "right" else edge.length - edge.foot
                slide = "ll" if palm == "right" else "rr"
                roll = "fb" if palm == "right" else "bf"
                for mu in (0.6 * mc, 1.4 * mc):
                    moving = onset(part, e, sign, mu, lambda r: not r.has("stick"))
                    if moving is None:
                        continue
                    first = feasible_motions(part, e, sign * (moving + 1e-4), mu)
                    kind = "roll" if first.has("roll", roll) else (
                        "slide" if first.has("slide", slide) else "other")
                    expect_kind = "slide" if mu < mc else "roll"
                    expect = math.atan(mu) if mu < mc else math.atan(w / edge.height)
                    worst = max(worst, abs(moving - expect))
                    count += 1
                    print(f"   palm {palm:<5} edge {e} mu/mu_crit {mu / mc:.1f}: first motion "
                          f"{kind:<5} (expected {expect_kind}) at {moving:.6f} rad "
                          f"(predicted {expect:.6f})")
    print(f"   {count} cases, largest |onset - prediction| = {worst:.2e} rad")


if __name__ == "__main__":
    main()

"""Physics (MuJoCo) vs the library's quasistatic model on every pure-tilt arc of the graph.

For seeded random polygons (``tests/polygons.py``: near-regular polygons of uniform density and
random star-shaped parts with a displaced CG), every arc of the model's transition graph
(``transition_graph(method="model")``) is instantiated as the planner does (the midpoint of its
widest opening interval, from the start palm's baseline to the other palm's) and executed both by
the library's executor and in MuJoCo, slow and frictionless. Prints the agreement rate and every
miss with what the simulation saw.

    .venv/bin/python examples/physics_vs_model.py   # notes/physics.md
    .venv/bin/python examples/physics_vs_model.py --quick
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from quasistatic.dynamics.physics import DEFAULT_DAMPING, PALM_LENGTH, simulate_sequence
from quasistatic.dynamics.sequence import MotionSequence
from quasistatic.palms.graph import Node, transition_graph
from quasistatic.palms.manipulator import baseline_tilt, contact_pose
from quasistatic.palms.plan import PlanStep, candidate_openings
from quasistatic.palms.sampling import random_part, random_polygon
from quasistatic.palms.simulate import execute


def arcs_of(part):
    g = transition_graph(part, method="model", annotate=False)
    yield from g.arcs


def tilt_sequence(arc) -> tuple[MotionSequence, float]:
    phi = candidate_openings(arc, margin=0.0)[0]  # the widest interval's midpoint, narrow or not
    src, dst = arc.source, arc.target
    step = PlanStep("tilt", (phi, baseline_tilt(src.palm, phi)),
                    (phi, baseline_tilt(dst.palm, phi)))
    return MotionSequence((step,), Node(src.edge, src.palm), Node(dst.edge, dst.palm)), phi


def model_reach(part, seq) -> float:
    """Farthest CG distance from the hinge (part sizes) along the model's execution."""
    s = seq.steps[0]
    res = execute(part, seq.start.edge, seq.start.palm, [s.start, s.end])
    return max(math.hypot(*contact_pose(part, th, phi, beta).cg)
               for phi, beta, th in res.trajectory) / part.size


def interval_of(arc, phi):
    lo, hi = next(iv for iv in arc.openings if iv[0] <= phi <= iv[1])
    return hi - lo, min(phi - lo, hi - phi)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--parts", type=int, default=6, help="parts per family")
    ap.add_argument("--sides", type=int, nargs="+", default=[5, 6, 7])
    ap.add_argument("--speed", type=float, default=0.25)
    ap.add_argument("--mu", type=float, default=0.0)
    ap.add_argument("--damping", type=float, default=DEFAULT_DAMPING)
    ap.add_argument("--seed", type=int, default=2026)
    ap.add_argument("--quick", action="store_true", help="the first 4 arcs of one pentagon")
    args = ap.parse_args()
    max_arcs = 4 if args.quick else None
    if args.quick:
        args.parts, args.sides = 1, [5]
    rng = np.random.default_rng(args.seed)
    total = agree = 0
    misses = []
    t0 = time.process_time()
    for family in ("uniform",) if args.quick else ("uniform", "cg-moved"):
        for n in args.sides:
            for k in range(args.parts):
                part = random_polygon(rng, n) if family == "uniform" else random_part(rng, n)
                for arc in list(arcs_of(part))[:max_arcs]:
                    seq, phi = tilt_sequence(arc)
                    r = simulate_sequence(part, seq, speed=args.speed, mu=args.mu,
                                          damping=args.damping)
                    s = r.steps[0]
                    total += 1
                    if s.ok:
                        agree += 1
                    else:
                        width, margin = interval_of(arc, phi)
                        misses.append((family, n, k, str(seq.start), str(seq.goal), phi,
                                       str(s.predicted), str(s.simulated), s.theta, s.settled,
                                       width, margin, model_reach(part, seq)))
    cpu = time.process_time() - t0
    print(f"speed {args.speed} rad/s, mu {args.mu}, damping {args.damping}/s, seed {args.seed}: "
          f"{agree}/{total} tilts agree "
          f"({100.0 * agree / max(total, 1):.1f} %), {cpu:.1f} s CPU")
    beyond = sum(1 for m in misses if m[12] > PALM_LENGTH)
    print(f"misses with the model's part beyond the {PALM_LENGTH:g}-size palms: {beyond}")
    for m in misses:
        fam, n, k, a, b, phi, pred, sim, th, settled, width, margin, reach = m
        print(f"  miss: {fam} {n}-gon #{k}: arc {a} -> {b} at phi {phi:.4f} (interval width "
              f"{width:.4f}, {margin:.4f} from its ends): model {pred}, physics {sim} "
              f"(theta {th:+.4f}, settled {settled}); model reach {reach:.1f} sizes")


if __name__ == "__main__":
    main()

"""Benchmark: a 3-step plan executed in MuJoCo at the default palm speed vs the library's executor.

    .venv/bin/python examples/bench_physics.py           # 5 repetitions
    .venv/bin/python examples/bench_physics.py --quick   # 1 repetition

The plan is the README's: rectangle-3x2 from 0:left to 3:any (a sliding transfer, a squeeze, a
tilt). Times are CPU seconds of this process (time.process_time), best of the repetitions;
the target is < 5 s for the MuJoCo execution.
"""

from __future__ import annotations

import argparse
import time

from quasistatic.dynamics.physics import DEFAULT_SPEED, simulate_sequence
from quasistatic.dynamics.sequence import controls_of, sequence_from_plan
from quasistatic.palms.plan import plan
from quasistatic.palms.simulate import execute
from quasistatic.part import builtin_part

TARGET_S = 5.0


def best_cpu(fn, reps):
    best = float("inf")
    out = None
    for _ in range(reps):
        t0 = time.process_time()
        out = fn()
        best = min(best, time.process_time() - t0)
    return best, out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--reps", type=int, default=5)
    args = ap.parse_args()
    reps = 1 if args.quick else args.reps
    part = builtin_part("rectangle-3x2")
    seq = sequence_from_plan(plan(part, "0:left", "3:any"), part)
    ctrl = controls_of(seq.steps)
    t_model, res = best_cpu(lambda: execute(part, 0, "left", ctrl), reps)
    t_mj, r = best_cpu(lambda: simulate_sequence(part, seq), reps)
    print(f"plan {seq.start} -> {seq.goal}: {len(seq.steps)} steps, speed {DEFAULT_SPEED:g} "
          f"rad/s, {r.sim_time:.2f} s simulated")
    print(f"library executor: {t_model * 1e3:.2f} ms CPU (final {res.final})")
    print(f"MuJoCo execution: {t_mj:.3f} s CPU (final {r.final}, success {r.success}, steps ok "
          f"{[s.ok for s in r.steps]}); target < {TARGET_S:g} s: "
          f"{'met' if t_mj < TARGET_S else 'MISSED'} ({TARGET_S / t_mj:.0f}x under)")
    print(f"ratio MuJoCo / executor: {t_mj / t_model:.0f}x; real time factor "
          f"{r.sim_time / t_mj:.1f}x")


if __name__ == "__main__":
    main()

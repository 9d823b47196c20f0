"""Benchmark: robustness studies on Dask, 1 vs 2 local workers, and a 1,000-trial 20-gon study.

    .venv/bin/python examples/bench_robustness.py           # the notes' figures
    .venv/bin/python examples/bench_robustness.py --quick   # a few seconds of trials

1. Scaling: the same model-engine study (rectangle-3x2, 0:left -> 3:any, levels 0, 4, 8 deg)
   in this process (no Dask, the baseline), then on local clusters of 1 and 2 worker processes.
   The clusters are started before the clock starts (their start-up is reported apart), so the
   figure is trials/s of the study itself; the numbers of every run must be identical.
2. A 1,000-trial model-engine study of a plan of a random 20-gon (tests/polygons.py, seed 20) on
   the default local cluster, start-up included (target < 60 s).
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

from quasistatic.dynamics.robustness import robustness_study
from quasistatic.dynamics.sequence import sequence_from_plan
from quasistatic.palms.plan import plan
from quasistatic.palms.sampling import random_polygon
from quasistatic.part import builtin_part

SCALING_TARGET = 1.7
STUDY_TARGET_S = 60.0


def timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return time.perf_counter() - t0, out


def twenty_gon_plan():
    rng = np.random.default_rng(20)
    while True:
        part = random_polygon(rng, 20)
        stable = part.stable_edges
        for goal in stable[len(stable) // 2:]:
            p = plan(part, f"{stable[0]}:left", f"{goal}:any")
            if p.found and len(p.path) >= 3:
                return part, sequence_from_plan(p, part)


def main() -> None:
    import distributed

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--trials", type=int, default=400, help="trials per level (scaling)")
    args = ap.parse_args()
    trials = 20 if args.quick else args.trials
    levels = [0.0, 4.0, 8.0]
    part = builtin_part("rectangle-3x2")
    seq = sequence_from_plan(plan(part, "0:left", "3:any"), part)
    n = trials * len(levels)
    print(f"cores: {os.cpu_count()}, load average {os.getloadavg()[0]:.1f} (shared machine)")
    t_serial, base = timed(lambda: robustness_study(part, seq, trials, levels, workers=0))
    print(f"in process (no Dask): {n} trials in {t_serial:.2f} s = {n / t_serial:.0f} trials/s")
    rates = {}
    for k in (1, 2):
        t_up, cluster = timed(lambda k=k: distributed.LocalCluster(
            n_workers=k, threads_per_worker=1, processes=True, dashboard_address=None,
            silence_logs=40))
        with cluster:
            t, res = timed(lambda cluster=cluster: robustness_study(
                part, seq, trials, levels, scheduler=cluster.scheduler_address))
        assert res.to_dict() == base.to_dict(), "same seed, different numbers"
        rates[k] = n / t
        print(f"{k} worker(s): {n} trials in {t:.2f} s = {rates[k]:.0f} trials/s "
              f"(cluster start-up {t_up:.1f} s, not timed)")
    ratio = rates[2] / rates[1]
    print(f"2 vs 1 workers: {ratio:.2f}x (target >= {SCALING_TARGET}: "
          f"{'met' if ratio >= SCALING_TARGET else 'missed'}); identical numbers: yes")
    if args.quick:
        return
    part20, seq20 = twenty_gon_plan()
    t20, r20 = timed(lambda: robustness_study(part20, seq20, 1000, [2.0], seed=1))
    lv = r20.levels[0]
    print(f"20-gon plan {seq20.start} -> {seq20.goal} ({len(seq20.steps)} motions): 1000 trials "
          f"at 2 deg in {t20:.1f} s wall, default local cluster, start-up included (target < "
          f"{STUDY_TARGET_S:g} s: {'met' if t20 < STUDY_TARGET_S else 'MISSED'}); success "
          f"{lv.successes}/1000, 95% [{lv.ci95[0]:.3f}, {lv.ci95[1]:.3f}]")


if __name__ == "__main__":
    main()

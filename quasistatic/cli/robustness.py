"""``quasistatic robustness PART (--plan-json FILE | --start I:palm --goal J:palm) --trials N
--calibration-rms DEG [DEG ...]``: success rate under random device errors (Sec. 3.4.1).

Python equivalent: ``quasistatic.dynamics.robustness_study(part, sequence, N, [DEG, ...],
engine=..., seed=..., mu=..., speed=...)``. Trials run on Dask (``dask.distributed``: a local
cluster of ``--workers`` processes, or ``--scheduler ADDRESS``); ``--workers 0`` runs them in
this process. A progress bar is drawn on stderr when it is a terminal. ``--plot FILE`` draws the
success rate against the RMS calibration error (the ``[plot]`` extra).
"""

from __future__ import annotations

import argparse

from ..dynamics.physics import DEFAULT_SPEED
from ..dynamics.robustness import DEFAULT_MU, ENGINES, RobustnessResult, robustness_study
from ..files import check_figure_path
from ..part import load_part
from .simulate import add_sequence_arguments, sequence_from_args

NAME = "robustness"
HELP = "success rate of a plan or homing sequence under random calibration and device errors"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_sequence_arguments(parser)
    parser.add_argument("--trials", type=int, required=True, metavar="N",
                        help="trials per calibration error level")
    parser.add_argument("--calibration-rms", type=float, nargs="+", required=True, metavar="DEG",
                        help="RMS calibration error of each palm, degrees (one level each)")
    parser.add_argument("--mu", type=float, default=DEFAULT_MU, metavar="MU",
                        help=f"friction coefficient of the palms (default {DEFAULT_MU:g})")
    parser.add_argument("--speed", type=float, default=DEFAULT_SPEED, metavar="OMEGA",
                        help=f"palm speed in rad/s, mujoco engine (default {DEFAULT_SPEED:g})")
    parser.add_argument("--engine", choices=ENGINES, default="model",
                        help="the library's model (default) or MuJoCo (the [sim] extra)")
    parser.add_argument("--seed", type=int, default=0, metavar="S",
                        help="seed of the study (default 0): same seed, same numbers")
    parser.add_argument("--scheduler", default=None, metavar="ADDR",
                        help="address of a running Dask scheduler (default: a local cluster)")
    parser.add_argument("--workers", type=int, default=None, metavar="K",
                        help="processes of the local cluster (default: the cores; 0: no Dask)")
    parser.add_argument("--cg-error", type=float, default=0.0, metavar="F",
                        help="RMS error of the CG position, fraction of the part's size")
    parser.add_argument("--mu-error", type=float, default=0.0, metavar="F",
                        help="relative spread of mu (default 0)")
    parser.add_argument("--speed-error", type=float, default=0.0, metavar="F",
                        help="relative spread of the palm speed (default 0)")
    parser.add_argument("--plot", default=None, metavar="FILE",
                        help="plot success rate vs RMS calibration error (needs matplotlib)")


def run(args: argparse.Namespace) -> RobustnessResult:
    if args.plot is not None:
        check_figure_path(args.plot)  # fail before the sequence and the study, not after them
    part = load_part(args.part)
    seq = sequence_from_args(part, args)
    result = robustness_study(part, seq, args.trials, args.calibration_rms, engine=args.engine,
                              seed=args.seed, mu=args.mu, speed=args.speed,
                              cg_error=args.cg_error, mu_error=args.mu_error,
                              speed_error=args.speed_error, workers=args.workers,
                              scheduler=args.scheduler)
    if args.plot:
        from ..dynamics.robustness import plot_study

        plot_study(result, args.plot, title=f"{part.name}: {seq.start} -> {seq.goal}, "
                   f"mu {result.mu:g}, {result.engine} engine, seed {result.seed}")
    return result


def format_text(r: RobustnessResult) -> str:
    lines = [f"robustness of {r.start} -> {r.goal} ({r.engine} engine, seed {r.seed}, "
             f"mu {r.mu:g}, CG error {r.cg_error:g} size):",
             "  RMS error (deg)  trials  successes  rate    95% interval (Wilson)"]
    for lv in r.levels:
        lo, hi = lv.ci95
        lines.append(f"  {lv.calibration_rms:>15.2f}  {lv.trials:>6}  {lv.successes:>9}  "
                     f"{lv.rate:6.3f}  [{lo:.3f}, {hi:.3f}]")
    return "\n".join(lines)

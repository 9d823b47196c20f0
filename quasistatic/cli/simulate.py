"""``quasistatic simulate PART (--plan-json FILE | --start I:palm --goal J:palm)``: MuJoCo run.

Python equivalent: ``quasistatic.dynamics.simulate_sequence(part, sequence, speed=...,
mu=..., restitution=...)`` with the sequence from ``load_sequence(FILE)`` or from
``quasistatic.palms.plan(part, start, goal)``. Needs the ``[sim]`` extra (mujoco); without it
the command prints one line naming the extra and exits with status 2.
"""

from __future__ import annotations

import argparse

from ..dynamics.physics import DEFAULT_DAMPING, DEFAULT_SPEED, PhysicsResult, simulate_sequence
from ..dynamics.sequence import MotionSequence, load_sequence, parse_node, sequence_from_plan
from ..errors import InputError
from ..palms.plan import plan
from ..part import Part, load_part
from .framework import add_part_argument

NAME = "simulate"
HELP = "execute a plan or homing sequence in the MuJoCo physics engine (needs the [sim] extra)"


def add_sequence_arguments(parser: argparse.ArgumentParser) -> None:
    """``--plan-json FILE`` or ``--start I:palm --goal J:palm`` (shared with ``robustness``)."""
    add_part_argument(parser)
    parser.add_argument("--plan-json", default=None, metavar="FILE",
                        help="a plan or homing sequence as JSON (`quasistatic plan ... --json`)")
    parser.add_argument("--start", default=None, metavar="I:left|I:right",
                        help="start state; with --plan-json it overrides the file's start")
    parser.add_argument("--goal", default=None, metavar="J:left|J:right|J:any",
                        help="goal state: the command plans from --start to it first")


def sequence_from_args(part: Part, args: argparse.Namespace) -> MotionSequence:
    """The motion sequence the arguments name (a plan file, or a plan computed here)."""
    if args.plan_json is not None:
        if args.goal is not None:
            raise InputError("--goal", args.goal, "no --goal with --plan-json (the file has one)")
        seq = load_sequence(args.plan_json, part)
        if args.start is not None:
            seq = seq.with_start(parse_node(args.start, "--start"))
        return seq
    if args.start is None or args.goal is None:
        raise InputError("arguments", "missing", "--plan-json FILE, or --start I:palm and "
                         "--goal J:palm")
    p = plan(part, args.start, args.goal)
    if not p.found:
        raise InputError("--goal", args.goal, f"a goal a plan reaches from {args.start} "
                         f"({p.reason})")
    return sequence_from_plan(p, part)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_sequence_arguments(parser)
    parser.add_argument("--speed", type=float, default=DEFAULT_SPEED, metavar="OMEGA",
                        help=f"palm speed in rad/s (default {DEFAULT_SPEED:g})")
    parser.add_argument("--mu", type=float, default=0.0, metavar="MU",
                        help="friction coefficient of the palms (default 0: frictionless)")
    parser.add_argument("--restitution", type=float, default=0.0, metavar="E",
                        help="restitution coefficient in [0, 1) (default 0)")
    parser.add_argument("--damping", type=float, default=DEFAULT_DAMPING, metavar="RATE",
                        help=f"decay rate of the part's velocity, 1/s (default "
                             f"{DEFAULT_DAMPING:g}; 0: none)")


def run(args: argparse.Namespace) -> PhysicsResult:
    part = load_part(args.part)
    seq = sequence_from_args(part, args)
    return simulate_sequence(part, seq, speed=args.speed, mu=args.mu,
                             restitution=args.restitution, damping=args.damping)


def _node(n: object) -> str:
    return str(n)


def format_text(r: PhysicsResult) -> str:
    goal = " | ".join(str(g) for g in r.goals) or "none"
    lines = [f"MuJoCo execution from {r.start} (goal {goal}): speed {r.speed:g} rad/s, "
             f"mu {r.mu:g}, restitution {r.restitution:g}",
             "steps (opening phi, tilt beta in rad; predicted by the quasistatic model):"]
    for k, s in enumerate(r.steps, 1):
        lines.append(f"  {k:>2}. {s.motion:<8} ({s.start[0]:.4f}, {s.start[1]:+.4f}) -> "
                     f"({s.end[0]:.4f}, {s.end[1]:+.4f})  predicted {_node(s.predicted):<8} "
                     f"simulated {_node(s.simulated):<8} {'ok' if s.ok else 'MISMATCH'}")
    lines.append(f"final: {r.final}  success: {'yes' if r.success else 'no'}")
    return "\n".join(lines)

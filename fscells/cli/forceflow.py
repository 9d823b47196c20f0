"""``fscells forceflow``: the force-flow diagram of the enveloping-grasp example (Def. 3).

Python equivalent: ``fscells.force_flow(object=..., R=..., r=..., grid=..., view=...)``.
"""

from __future__ import annotations

import argparse

from ..grasp.forceflow import AXES, ForceFlowDiagram, force_flow

NAME = "forceflow"
HELP = "force-flow diagram of a sphere or tsuzumi enveloped by a three-fingered hand"

_SYMBOL = {1: "+", -1: "-", 0: "o"}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--object", required=True, choices=("sphere", "tsuzumi"))
    parser.add_argument("--R", type=float, default=0.2, help="(end) radius in m (default 0.2)")
    parser.add_argument("--r", type=float, default=None, help="tsuzumi waist radius (default R)")
    parser.add_argument("--grid", type=int, default=21, help="odd points per side (default 21)")
    parser.add_argument("--view", choices=("top", "side"), default="top")
    parser.add_argument("--extent", type=float, default=None, help="grid half-width (default R/2)")
    parser.add_argument("--method", choices=("exact", "clarabel", "cvxpy"), default="exact")
    parser.add_argument("--edges", type=int, default=8, help="edges L of each friction cone (>= 3)")
    parser.add_argument("--alpha", type=float, default=None, help="friction angle (rad; pi/18)")
    parser.add_argument(
        "--torques", type=float, nargs="+", default=None, metavar="TAU",
        help="joint torques, finger by finger (thumb first; default 2 2 1 1 1 1 N m)",
    )
    parser.add_argument("--plot", metavar="FILE", default=None, help="draw it (PNG/SVG/PDF)")


def run(args: argparse.Namespace) -> ForceFlowDiagram:
    hand: dict = {"edges": args.edges}
    if args.alpha is not None:
        hand["alpha"] = args.alpha
    if args.torques is not None:
        hand["torques"] = args.torques
    ff = force_flow(
        object=args.object,
        R=args.R,
        r=args.r,
        grid=args.grid,
        view=args.view,
        extent=args.extent,
        method=args.method,
        hand=hand,
    )
    if args.plot:
        from ..grasp.plot import plot_force_flow

        plot_force_flow(ff, args.plot)
    return ff


def format_text(ff: ForceFlowDiagram) -> str:
    h, v = ("x", "y") if ff.view == "top" else ("x", "z")
    lines = [
        f"force flow: {ff.object} ({ff.parameters.get('shape')}), {ff.view} view, "
        f"{ff.grid} x {ff.grid} points over |{h}|, |{v}| <= {ff.extent:g} m",
        "frame: z toward the palm, the hand's axis through the origin; rows from +"
        f"{v} (top) to -{v}; '+'/'-' guaranteed sliding sign, 'o' may stop",
    ]
    for a in AXES:
        grid = ff.flows(a)[::-1]
        lines.append(f"{a}:")
        lines.extend("  " + " ".join(_SYMBOL[int(s)] for s in row) for row in grid)
    lines.append(f"transition stable: {'yes' if ff.transition_stable else 'no'}")
    if ff.transition is not None:
        lines.append(f"  (virtual pipe of radius {ff.transition.pipe.radius:g} m)")
    return "\n".join(lines)

"""``fscells forceflow``: the force-flow diagram of the enveloping-grasp example (Def. 3).

Python equivalent: ``fscells.force_flow(object=..., R=..., r=..., grid=..., view=...)``.
"""

from __future__ import annotations

import argparse

from quasistatic.cli.framework import csv_text, warn_angle
from quasistatic.files import check_figure_path

from ..grasp.forceflow import AXES, ForceFlowDiagram, force_flow

NAME = "forceflow"
HELP = "force-flow diagram of a sphere or tsuzumi enveloped by a three-fingered hand"

_SYMBOL = {1: "+", -1: "-", 0: "o"}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--object", required=True, choices=("sphere", "tsuzumi"),
                        help="the enveloped object: a sphere of radius R, or a tsuzumi (an "
                             "hourglass-shaped drum) of end radius R and waist radius r")
    parser.add_argument("--radius", "--R", dest="R", type=float, default=0.2, metavar="R",
                        help="sphere radius / tsuzumi end radius in m (default 0.2; --R is an "
                             "alias)")
    parser.add_argument("--waist-radius", "--r", dest="r", type=float, default=None, metavar="r",
                        help="tsuzumi waist radius in m (default R; --r is an alias)")
    parser.add_argument("--grid", type=int, default=21, metavar="N",
                        help="odd number of grid points per side (default 21)")
    parser.add_argument("--view", choices=("top", "side"), default="top",
                        help="top: the plane z = 0, grid over x and y (default); side: the plane "
                             "y = 0, grid over x and z (z along the hand's axis toward the palm)")
    parser.add_argument("--extent", type=float, default=None, metavar="E",
                        help="grid half-width in m: points in [-E, E] (default R/2)")
    parser.add_argument("--method", choices=("exact", "clarabel", "cvxpy"), default="exact",
                        help="LP route for Theorem 1's bounds, all with the same answers: exact "
                             "(vectorized vertex enumeration, fastest; default), clarabel "
                             "(one persistent solver), cvxpy (one problem per LP, slowest)")
    parser.add_argument("--edges", type=int, default=8, help="edges L of each friction cone (>= 3)")
    parser.add_argument("--alpha", type=float, default=None, help="friction angle (rad; pi/18)")
    parser.add_argument(
        "--torques", type=float, nargs="+", default=None, metavar="TAU",
        help="joint torques, finger by finger (thumb first; default 2 2 1 1 1 1 N m)",
    )
    parser.add_argument("--plot", metavar="FILE", default=None,
                        help="draw the diagram into FILE (PNG/SVG/PDF by extension; needs the "
                             "[plot] extra)")


def run(args: argparse.Namespace) -> ForceFlowDiagram:
    if args.plot is not None:  # checked before the work: '' or a directory fails at once
        check_figure_path(args.plot)
    if args.alpha is not None:
        warn_angle("--alpha", args.alpha)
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
    if args.plot is not None:
        from ..grasp.plot import plot_force_flow

        plot_force_flow(ff, args.plot)
    return ff


def format_csv(ff: ForceFlowDiagram) -> str:
    """One row per grid point: its position (m), the flow per axis (-1, 0, +1) and Theorem 1's
    min/max bounds per axis in N (empty when unbounded or outside the reachable region)."""
    header = ["x", "y", "z"] + [f"flow_{a}" for a in AXES] + [f"min_{a}" for a in AXES]
    header += [f"max_{a}" for a in AXES]
    rows = []
    for p in ff.points:
        d = p.to_dict()
        rows.append(list(d["position"]) + [d["flow"][a] for a in AXES]
                    + [d["min"][a] for a in AXES] + [d["max"][a] for a in AXES])
    return csv_text(header, rows)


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

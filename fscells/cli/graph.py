"""``fscells graph PART --mu MU [--json] [--plot FILE]``: the transition graph with squeeze
annotations.

Python: ``fscells.squeeze_graph(load_part(PART), MU)`` (:mod:`fscells.device.annotate`): the JSON
of ``quasistatic graph``, each node with ``"squeeze": {"fs_openings": [[lo, hi], ...], "mu_jam":
[[phi, mu_jam|null], ...]}``. ``--plot FILE`` draws mu_jam against phi per node with the FS-cell
shaded (:func:`fscells.device.plot.plot_squeeze_graph`, needs the ``plot`` extra).
"""

from __future__ import annotations

import argparse

from quasistatic.cli.framework import add_part_argument, warn_angle
from quasistatic.cli.graph import _min_opening
from quasistatic.cli.graph import format_text as graph_text
from quasistatic.files import check_figure_path
from quasistatic.part import load_part

from ..device.annotate import SqueezeGraph, squeeze_graph

NAME = "graph"
HELP = "transition graph of the two-palm device with the FS openings and mu_jam of its squeezes"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_part_argument(parser)
    parser.add_argument("--mu", type=float, required=True, metavar="MU",
                        help="friction coefficient of the palms (>= 0)")
    parser.add_argument("--no-sliding-transfer", dest="sliding_transfer", action="store_false",
                        help="the device cannot slide the part over the hinge")
    parser.add_argument("--min-opening", type=float, default=None, metavar="PHI",
                        help="smallest cone opening the device reaches, in (0, pi] rad")
    parser.add_argument("--method", choices=("exact", "lemma9", "model"), default="exact",
                        help="tilt outcomes, as for `quasistatic graph` (default: exact)")
    parser.add_argument("--plot", default=None, metavar="FILE",
                        help="draw mu_jam against the opening per node into FILE (matplotlib)")


def run(args: argparse.Namespace) -> SqueezeGraph:
    if args.plot is not None:  # checked before the work
        check_figure_path(args.plot)
    warn_angle("--min-opening", args.min_opening)
    g = squeeze_graph(load_part(args.part), args.mu, sliding_transfer=args.sliding_transfer,
                      min_opening=_min_opening(args.min_opening), method=args.method)
    if args.plot:
        from ..device.plot import plot_squeeze_graph

        plot_squeeze_graph(g, args.plot)
    return g


def format_text(g: SqueezeGraph) -> str:
    lines = [graph_text(g.graph), f"closing squeezes first-order stable at mu = {g.mu:g} "
             "(openings in rad):"]
    for sq in g.squeeze:
        ivs = ", ".join(f"({lo:.4f}, {hi:.4f})" for lo, hi in sq.fs_openings) or "none"
        lines.append(f"  {str(sq.node):<10} {ivs}")
    return "\n".join(lines)

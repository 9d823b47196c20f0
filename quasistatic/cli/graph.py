"""``quasistatic graph PART``: the transition graph of a part in the two-palm cone (Sec. 3.3).

Python equivalent: ``quasistatic.transition_graph(load_part(PART), sliding_transfer=...,
min_opening=..., mu=..., method=..., compare=...)`` (``--compare``:
:func:`quasistatic.palms.graph.lemma9_differences`); ``--plot FILE`` draws it with
:func:`quasistatic.palms.plot.plot_graph`.
"""

from __future__ import annotations

import argparse
import math

from ..files import check_figure_path
from ..palms.graph import TransitionGraph, check_opening, transition_graph
from ..part import load_part
from .framework import add_part_argument, resolved_parameters, warn_angle

NAME = "graph"
HELP = "transition graph of a part: states (edge, palm), tilt arcs with opening intervals"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_part_argument(parser)
    parser.add_argument("--no-sliding-transfer", dest="sliding_transfer", action="store_false",
                        help="the device cannot slide the part across the hinge")
    parser.add_argument("--min-opening", type=float, default=None, metavar="PHI",
                        help="smallest cone opening the device reaches, in (0, pi] rad "
                             "(default: no limit)")
    parser.add_argument("--mu", type=float, default=None, metavar="MU",
                        help="friction coefficient: flag frictionally unstable states")
    parser.add_argument("--method", choices=("exact", "lemma9", "model"), default="exact",
                        help="tilt outcomes: the energy model's, ends at the critical openings "
                             "(exact, default); the thesis's Lemma 9 (lemma9); the model's by "
                             "probing (model, slow reference)")
    parser.add_argument("--compare", action="store_true",
                        help="also list where Lemma 9's arcs differ from the model's "
                             "(JSON key lemma9_differences)")
    parser.add_argument("--plot", default=None, metavar="FILE",
                        help="draw the graph into FILE (PNG/SVG/PDF by extension; needs the "
                             "[plot] extra)")


def _min_opening(value: float | None) -> float:
    """``--min-opening PHI`` must be an opening in (0, pi]; omitted means no limit (0)."""
    return 0.0 if value is None else check_opening(value, "--min-opening", allow_zero=False)


def run(args: argparse.Namespace) -> TransitionGraph:
    if args.plot is not None:  # checked before the work: '' or a directory fails at once
        check_figure_path(args.plot)
    warn_angle("--min-opening", args.min_opening)
    part = load_part(args.part)
    g = transition_graph(part, sliding_transfer=args.sliding_transfer,
                         min_opening=_min_opening(args.min_opening), mu=args.mu, method=args.method,
                         compare=args.compare)
    if args.plot is not None:
        from ..palms.plot import plot_graph

        plot_graph(g, args.plot)
    return g


def _fmt_mu(x: float | None) -> str:
    return "-" if x is None else ("inf" if math.isinf(x) else f"{x:.4g}")


def parameters(args: argparse.Namespace, result: object) -> dict:
    """The command line's options, ``--min-opening`` resolved (no limit: 0)."""
    return {**resolved_parameters(args), "min_opening": _min_opening(args.min_opening)}


def format_text(g: TransitionGraph) -> str:
    opts = [("sliding transfers" if g.sliding_transfer else "no sliding transfers"),
            f"tilt outcomes: {g.method}"]
    if g.min_opening > 0:
        opts.append(f"min opening {g.min_opening:.4g} rad")
    if g.mu is not None:
        opts.append(f"mu = {g.mu:g}")
    lines = [f"transition graph of {g.part_name} ({', '.join(opts)}): {len(g.nodes)} states, "
             f"{len(g.arcs)} arcs, {'orientable' if g.orientable else 'NOT orientable'}",
             "states (edge:palm  mu_crit  frictionally unstable):"]
    for n in g.nodes:
        flag = "-" if n.frictionally_unstable is None else ("yes" if n.frictionally_unstable
                                                            else "no")
        lines.append(f"  {str(n.node):<10} {_fmt_mu(n.mu_crit):>8}  {flag}")
    lines.append("arcs (from -> to, tilt, openings in rad):")
    for a in g.arcs:
        ivs = ", ".join(f"({lo:.4f}, {hi:.4f})" for lo, hi in a.openings)
        extra = "  (sliding transfer)" if a.sliding_transfer else ""
        lines.append(f"  {str(a.source):<8} -> {str(a.target):<8} {a.tilt:<4} {ivs}{extra}")
    lines.append("strongly connected components:")
    for c in g.components:
        lines.append("  {" + ", ".join(str(n) for n in c) + "}")
    if g.lemma9_differences is not None:
        lines.append(f"Lemma 9 vs the model: {len(g.lemma9_differences)} difference(s) "
                     "(from, openings, Lemma 9 -> model; '-' = no arc):")
        for d in g.lemma9_differences:
            lines.append(f"  {str(d.source):<8} ({d.lo:.4f}, {d.hi:.4f})  "
                         f"{str(d.lemma9) if d.lemma9 else '-'} -> "
                         f"{str(d.model) if d.model else '-'}")
    return "\n".join(lines)

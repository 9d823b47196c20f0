"""``fscells squeeze PART --edge I --palm left|right --opening PHI --mu MU [--json]``: the FS-cell
verdict and mu_jam of a two-palm squeeze.

Python: ``fscells.squeeze(load_part(PART), I, PALM, PHI, MU)`` (:mod:`fscells.device.squeeze`);
``--export FILE`` writes the squeeze's contact system as the JSON file that ``fscells check``
reads (``report`` is exactly what ``fscells check --json`` prints for it). ``--opening-squeeze``
analyses the squeeze that opens the cone instead (it breaks the contact with the other palm).
"""

from __future__ import annotations

import argparse

from quasistatic.cli.framework import add_part_argument
from quasistatic.files import check_output_path, write_json_file
from quasistatic.part import load_part

from ..analysis import format_report
from ..device.squeeze import SqueezeResult, squeeze

NAME = "squeeze"
HELP = "FS-cell verdict and mu_jam of a closing squeeze of the two-palm device"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_part_argument(parser)
    parser.add_argument("--edge", type=int, required=True, metavar="I",
                        help="the stable edge resting on the palm")
    parser.add_argument("--palm", required=True, metavar="left|right",
                        help="the palm the part rests on (horizontal)")
    parser.add_argument("--opening", type=float, required=True, metavar="PHI",
                        help="cone opening in (0, pi] rad")
    parser.add_argument("--mu", type=float, required=True, metavar="MU",
                        help="friction coefficient of the palms (>= 0)")
    parser.add_argument("--opening-squeeze", dest="closing", action="store_false",
                        help="the squeeze opens the cone (default: it closes it)")
    parser.add_argument("--export", metavar="FILE", default=None,
                        help="write the contact system as a JSON file for `fscells check`")


def run(args: argparse.Namespace) -> SqueezeResult:
    if args.export is not None:  # checked before the work: '' or a directory fails at once
        check_output_path(args.export, "--export")
    result = squeeze(load_part(args.part), args.edge, args.palm, args.opening, args.mu,
                     closing=args.closing)
    if args.export is not None:
        write_json_file(args.export, result.system.to_dict(), "--export")
    return result


def _v(x: bool | float | None) -> str:
    """A verdict or a number of the text report: yes, no, - (none), or six digits."""
    if x is None:
        return "-"
    if isinstance(x, bool):
        return "yes" if x else "no"
    return f"{x:.6g}"


def format_text(r: SqueezeResult) -> str:
    c = r.config
    kind = "closing" if r.closing else "opening"
    lines = [f"{kind} squeeze of {c.part.name}: edge {c.edge} on the {c.palm} palm, opening "
             f"{c.opening:.6g} rad, mu = {r.mu:g}",
             "contacts (name, palm, vertex, point):"]
    for k in c.contacts:
        lines.append(f"  {k.name:<12} {k.palm:<6} {k.vertex:>3}  ({k.point[0]:.6g}, "
                     f"{k.point[1]:.6g})")
    if c.degenerate:
        lines.append(f"degenerate: {c.degenerate}")
    lines.append(f"first-order stable: {_v(r.first_order_stable)}; jamming possible: "
                 f"{_v(r.jamming_possible)}; mu_jam: {_v(r.mu_jam)}")
    return "\n".join(lines) + "\n" + format_report(r.report)

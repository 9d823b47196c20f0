"""``fscells example block-finger [--x X] [--mu MU] [--alpha A] [--beta B] [--mg W] [--json]
[--export FILE] [--sweep PARAM=START:STOP:STEP]``: the jamming example of Fig. 4.

Python: ``fscells.example.block_finger_report(x=X, mu=MU, alpha=A, beta=B, mg=W)`` (the report is
``.report``, the system ``.system``; ``fscells.analyze(fscells.block_finger_system(...))`` gives the
same report), ``fscells.example.block_finger_sweep("x", values, mu=MU, ...)`` for a sweep.
``--export`` writes ``system.to_dict()`` as the JSON file that ``fscells check`` reads.
"""

from __future__ import annotations

import argparse

from quasistatic.cli.framework import csv_text
from quasistatic.errors import InputError
from quasistatic.files import check_output_path, write_json_file

from ..analysis import format_report
from ..example import (
    BLOCK_FINGER_DEFAULTS,
    ExampleResult,
    SweepResult,
    block_finger_report,
    block_finger_sweep,
    parse_sweep,
)

NAME = "example"
HELP = "the FS-cell paper's worked examples (block-finger: Fig. 4, eq. (41)-(44))"

EXAMPLES = ("block-finger",)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("example", metavar="EXAMPLE", choices=EXAMPLES,
                        help="the example: block-finger (Fig. 4 of the FS-cell paper: a block on "
                             "a fixed palm, pushed by a position-controlled revolute stick "
                             "finger turning clockwise about the origin; lengths in any unit)")
    meaning = {
        "x": "position of the block's left edge on the palm, measured from the finger's pivot "
             "(x <= 0 lies outside the contact-formation cell)",
        "mu": "friction coefficient at all three contacts (>= 0)",
        "alpha": "block height (> 0): the finger's side touches the block's upper-left corner "
                 "(x, alpha)",
        "beta": "block width (> 0)",
        "mg": "block weight (> 0), acting at the block's centre",
    }
    for key, label in (("x", "X"), ("mu", "MU"), ("alpha", "A"), ("beta", "B"), ("mg", "W")):
        parser.add_argument(f"--{key}", type=float, default=None, metavar=label,
                            help=f"{meaning[key]}; default {BLOCK_FINGER_DEFAULTS[key]:g}")
    parser.add_argument("--sweep", metavar="PARAM=START:STOP:STEP", default=None,
                        help="report at every value of one parameter (STOP included)")
    parser.add_argument("--export", metavar="FILE", default=None,
                        help="write the system as a JSON file for `fscells check`")


def run(args: argparse.Namespace) -> ExampleResult | SweepResult:
    fixed = {k: getattr(args, k) for k in BLOCK_FINGER_DEFAULTS if getattr(args, k) is not None}
    if args.sweep is not None:
        if args.export is not None:
            raise InputError("--export", args.export, "no --export together with --sweep")
        name, values = parse_sweep(args.sweep)
        if name in fixed:
            raise InputError("--sweep", args.sweep, f"a parameter other than --{name} (given)")
        return block_finger_sweep(name, values, **fixed)
    if args.export is not None:  # checked before the work: '' or a directory fails at once
        check_output_path(args.export, "--export")
    result = block_finger_report(**fixed)
    if args.export is not None:
        write_json_file(args.export, result.system.to_dict(), "--export")
    return result


def format_csv(result: ExampleResult | SweepResult) -> str:
    """One row per parameter value (a single report: one row): the parameters, the verdicts and
    the contact forces c_A (empty where undetermined)."""
    items = (list(zip(result.values, result.results, strict=True))
             if isinstance(result, SweepResult) else [(None, result)])
    first = items[0][1]
    labels = list(first.report.contact_force_labels)
    header = list(first.parameters) + ["first_order_stable", "forces_ok", "jamming_possible"]
    header += [f"c_A {lab}" for lab in labels]
    rows = []
    for _, r in items:
        rep = r.report
        forces = ([None] * len(labels) if rep.contact_forces is None
                  else list(rep.contact_forces))
        rows.append(list(r.parameters.values())
                    + [rep.first_order_stable, rep.forces_ok, rep.jamming_possible] + forces)
    return csv_text(header, rows)


def format_text(result: ExampleResult | SweepResult) -> str:
    if isinstance(result, SweepResult):
        lines = [f"block-finger sweep over {result.parameter} ({len(result.values)} values)",
                 f"{result.parameter:>10}  {'stable':>6}  {'forces':>6}  {'jam?':>5}  c_A"]
        for v, r in zip(result.values, result.results, strict=True):
            rep = r.report
            ca = ("undetermined" if rep.contact_forces is None
                  else "[" + ", ".join(f"{c:.4g}" for c in rep.contact_forces) + "]")
            jam = {True: "yes", False: "no", None: "?"}[rep.jamming_possible]
            lines.append(f"{v:>10.6g}  {'yes' if rep.first_order_stable else 'no':>6}  "
                         f"{'ok' if rep.forces_ok else 'bad':>6}  {jam:>5}  {ca}")
        return "\n".join(lines) + "\n"
    head = "block-finger example: " + ", ".join(f"{k} = {v:g}"
                                                for k, v in result.parameters.items())
    return head + "\n" + format_report(result.report)

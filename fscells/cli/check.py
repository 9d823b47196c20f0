"""``fscells check SYSTEM.json [--json]``: the FS-cell report of a system file.

Python: ``fscells.analyze(fscells.ContactSystem.from_dict(json.load(open(path))))``; the file
format is :meth:`fscells.ContactSystem.to_dict` (README, section FS-cells; ``fscells example
block-finger --export FILE`` writes one).
"""

from __future__ import annotations

import argparse

from quasistatic.files import read_json_file

from ..analysis import FSCellReport, analyze, format_report
from ..system import ContactSystem

NAME = "check"
HELP = "FS-cell / jamming report of a contact-system JSON file"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("system", metavar="SYSTEM.json", help="a contact-system JSON file")


def load_system(path: str) -> ContactSystem:
    """Read and validate a system file (InputError for unreadable or malformed files)."""
    doc = read_json_file(path, "SYSTEM.json")
    return ContactSystem.from_dict(doc)


def run(args: argparse.Namespace) -> FSCellReport:
    return analyze(load_system(args.system))


def format_text(result: FSCellReport) -> str:
    return format_report(result)

"""Command-line entry point.

Each subcommand lives in its own module under ``harness.commands`` and exposes
``HELP`` (one line), ``add_arguments(parser)`` and ``run(args) -> int``, so that
subcommands can grow independently without touching this file.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

# Order is the order shown by --help: the data flow of a campaign.
SUBCOMMANDS: tuple[str, ...] = (
    "cases",
    "generate",
    "run",
    "submit",
    "status",
    "study",
    "verify",
    "bench",
    "calibrate",
    "data",
    "report",
    "compare",
    "history",
    "pipeline",
)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="harness",
        description="CFD-DEM validation harness (OpenFOAM v1912 + LIGGGHTS 3.8).",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name in SUBCOMMANDS:
        module = importlib.import_module(f"harness.commands.{name}")
        p = sub.add_parser(name, help=module.HELP, description=module.HELP)
        module.add_arguments(p)
        p.set_defaults(_run=module.run)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    return int(args._run(args))


if __name__ == "__main__":
    sys.exit(main())

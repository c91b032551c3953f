"""`harness verify`: run the physics verification checks"""

from __future__ import annotations

import argparse

from harness.commands._notimpl import not_implemented

HELP = "run the physics verification checks"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--json", metavar="FILE", help="write the checks as a JSON list")


def run(args: argparse.Namespace) -> int:
    return not_implemented("verify", "coupled CFD-DEM solver")

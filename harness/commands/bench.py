"""`harness bench`: performance benchmark of the coupled solver on the Muller bed"""

from __future__ import annotations

import argparse

from harness.commands._notimpl import not_implemented

HELP = "performance benchmark of the coupled solver on the Muller bed"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--json", metavar="FILE", help="write the figures as JSON")


def run(args: argparse.Namespace) -> int:
    return not_implemented("bench", "coupled CFD-DEM solver")

"""`harness generate`: write the run folders (OpenFOAM case, LIGGGHTS input, run.json) of a tier"""

from __future__ import annotations

import argparse

from harness.commands._notimpl import not_implemented

HELP = "write the run folders (OpenFOAM case, LIGGGHTS input, run.json) of a tier"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--tier", required=True, choices=["smoke", "nightly", "release"])
    parser.add_argument("--case", help="only this case")
    parser.add_argument("--out", help="output folder")


def run(args: argparse.Namespace) -> int:
    return not_implemented("generate", "case specs and harness")

"""`harness run`: run a campaign locally with mpirun (resumes an interrupted one)"""

from __future__ import annotations

import argparse

from harness.commands._notimpl import not_implemented

HELP = "run a campaign locally with mpirun (resumes an interrupted one)"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--tier", default="smoke", choices=["smoke", "nightly", "release"])
    parser.add_argument("--case", help="only this case")
    parser.add_argument("--np", type=int, default=1, help="MPI ranks per run")
    parser.add_argument("--campaign", help="campaign folder")


def run(args: argparse.Namespace) -> int:
    return not_implemented("run", "case specs and harness")

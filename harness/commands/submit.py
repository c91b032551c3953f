"""`harness submit`: submit a campaign to a scheduler as a job array"""

from __future__ import annotations

import argparse

from harness.commands._notimpl import not_implemented

HELP = "submit a campaign to a scheduler as a job array"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--tier", default="smoke", choices=["smoke", "nightly", "release"])
    parser.add_argument("--scheduler", default="slurm", choices=["slurm"])
    parser.add_argument("--partition")
    parser.add_argument("--ntasks", type=int, default=1)
    parser.add_argument("--time", default="01:00:00", help="HH:MM:SS")


def run(args: argparse.Namespace) -> int:
    return not_implemented("submit", "case specs and harness")

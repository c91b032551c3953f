"""`harness status`: show the state of each run of a campaign"""

from __future__ import annotations

import argparse

from harness.commands._notimpl import not_implemented

HELP = "show the state of each run of a campaign"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--campaign", required=True, help="campaign folder")


def run(args: argparse.Namespace) -> int:
    return not_implemented("status", "case specs and harness")

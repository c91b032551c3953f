"""`harness cases`: list the runs of a tier"""

from __future__ import annotations

import argparse

from harness.commands._notimpl import not_implemented

HELP = "list the runs of a tier"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--tier", default="smoke", choices=["smoke", "nightly", "release"])
    parser.add_argument("--json", action="store_true", help="print a JSON list")


def run(args: argparse.Namespace) -> int:
    return not_implemented("cases", "case specs and harness")

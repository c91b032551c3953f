"""`harness compare`: compare a campaign with the committed baseline of its tier"""

from __future__ import annotations

import argparse

from harness.commands._notimpl import not_implemented

HELP = "compare a campaign with the committed baseline of its tier"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--campaign", required=True, help="campaign folder")
    parser.add_argument("--baseline", help="baseline folder (default: the tier baseline under cases/)")


def run(args: argparse.Namespace) -> int:
    return not_implemented("compare", "statistics and report")

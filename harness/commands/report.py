"""`harness report`: post-process a campaign and write the HTML and PDF validation report"""

from __future__ import annotations

import argparse

from harness.commands._notimpl import not_implemented

HELP = "post-process a campaign and write the HTML and PDF validation report"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--campaign", required=True, help="campaign folder")


def run(args: argparse.Namespace) -> int:
    return not_implemented("report", "statistics and report")

"""`harness report`: post-process a campaign and write the HTML and PDF validation report"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

HELP = "post-process a campaign and write the HTML and PDF validation report"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--campaign", required=True, help="campaign folder")
    parser.add_argument("--out", help="output folder (default: report/out/<campaign name>)")
    parser.add_argument("--no-pdf", action="store_true", help="write the HTML only")
    parser.add_argument("--history", metavar="FILE",
                        help="nightly history.jsonl for the trend plots (default: the one beside the campaign folder)")


def run(args: argparse.Namespace) -> int:
    from contracts.names import NameError_, check_name

    if not args.out:  # report/out/<campaign name>: a name, not "..", "" or "/"
        try:
            check_name("campaign folder name (give --out)", Path(args.campaign).name)
        except NameError_ as err:
            print(f"harness report: {err}", file=sys.stderr)
            return 2
    from report.build import build_report
    from report.campaign import CampaignError

    from harness.execution.integrity import CampaignStateError, check_campaign_state
    from harness.postprocess import ResultsError, ensure_results

    try:
        if Path(args.campaign).is_dir():  # before the post-processing writes results.json
            check_campaign_state(Path(args.campaign), harness_schema=False)
        # The report reads results.json only: the statistics stage runs here, first.
        ensure_results(Path(args.campaign))
        result = build_report(Path(args.campaign), Path(args.out) if args.out else None, pdf=not args.no_pdf,
                              history_file=Path(args.history) if args.history else None)
    except (CampaignError, CampaignStateError, ResultsError) as err:
        print(f"harness report: {err}", file=sys.stderr)
        return 2
    for message in result.messages:
        print(f"harness report: {message}")
    print(f"harness report: open {result.html}")
    return 0

"""`harness status`: show the state of each run of a campaign"""

from __future__ import annotations

import argparse
import json
import sys
from collections import Counter
from pathlib import Path

from harness.execution.integrity import CampaignStateError, check_campaign_state
from harness.execution.status import campaign_status, format_table

HELP = "show the state of each run of a campaign"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--campaign", required=True, type=Path, help="campaign folder")
    parser.add_argument("--json", action="store_true", help="a JSON list instead of a table")


def run(args: argparse.Namespace) -> int:
    if not args.campaign.is_dir():
        print(f"harness status: {args.campaign}: no such campaign folder", file=sys.stderr)
        return 2
    try:
        check_campaign_state(args.campaign)
        rows = campaign_status(args.campaign)
    except CampaignStateError as err:
        print(f"harness status: {err}", file=sys.stderr)
        return 2
    if not rows:
        print(f"harness status: {args.campaign} has no run folders", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps([r.as_dict() for r in rows], indent=2))
        return 0
    print(format_table(rows))
    counts = Counter(r.state for r in rows)
    print(", ".join(f"{n} {state}" for state, n in sorted(counts.items())))
    return 0

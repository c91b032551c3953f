"""`harness compare`: compare a campaign with the committed baseline of its tier"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from harness.regression.batch_test import ComparisonContext

HELP = "compare a campaign with the committed baseline of its tier"

EXIT_PASS, EXIT_FAIL, EXIT_BAD_INPUT = 0, 1, 2


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--campaign", required=True, help="campaign folder")
    parser.add_argument(
        "--baseline",
        help="baseline folder holding results.json (or the file itself); "
        "default: cases/baselines/<tier>/results.json",
    )
    parser.add_argument(
        "--case", action="append", metavar="C",
        help="compare only this case's runs of the baseline (repeatable; for a campaign run with --case)",
    )


def spec_context(campaign: Path) -> "ComparisonContext":
    """The inlet-ramp ends and headline quantities of the campaign's runs, from the spec
    file each names (the regression does not read specs itself: harness/regression)."""
    import json

    from harness.regression.batch_test import ComparisonContext
    from harness.spec.startup import spec_facts
    from harness.toolchain_env import REPO_ROOT

    try:
        results = json.loads((campaign / "results.json").read_text())
    except (OSError, ValueError) as err:
        return ComparisonContext(notes=(f"case specs not read ({err}): inlet ramps not known",))
    facts = spec_facts(results, REPO_ROOT)
    return ComparisonContext(facts.inlet_ramp_end, facts.headline_quantities, tuple(facts.notes))


def run(args: argparse.Namespace) -> int:
    from harness.execution.integrity import CampaignStateError, check_campaign_state
    from harness.postprocess import ResultsError, ensure_results
    from harness.regression.baseline import BaselineError, run_compare

    try:
        if Path(args.campaign).is_dir():  # before the post-processing writes results.json
            check_campaign_state(Path(args.campaign), harness_schema=False)
        # The regression reads results.json only: make it here, in the orchestration.
        ensure_results(Path(args.campaign))
        comparison, written = run_compare(
            Path(args.campaign), Path(args.baseline) if args.baseline else None, args.case,
            spec_context(Path(args.campaign)),
        )
    except (BaselineError, ResultsError, CampaignStateError) as err:
        print(f"harness compare: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    print(f"harness compare: wrote {written}")
    return EXIT_PASS if comparison["passed"] else EXIT_FAIL

"""`harness pipeline`: a campaign from run to report (what `make report`, `make nightly` and `make release` run)"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from harness.pipeline.driver import REGRESSION_MODES, SCHEDULERS, resolve, run_pipeline
from harness.spec.case_spec import TIERS

HELP = "run or submit a campaign, wait, verify, compare, post-process, record the night, write the report"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("tier", choices=list(TIERS))
    parser.add_argument("--scheduler", default="local", choices=list(SCHEDULERS),
                        help="local: harness run; slurm: harness submit, then wait for the jobs (default local)")
    parser.add_argument("--on-regression", default="print", choices=list(REGRESSION_MODES),
                        help="exit: the exit status is the verdict (0 pass, 1 fail, 2 none); "
                        "exit-if-baseline: the same, but 0 when the tier has no baseline; "
                        "print: only print it (default)")
    parser.add_argument("--campaign", type=Path, metavar="DIR",
                        help="campaign folder (default campaigns/<tier>; nightly: <nightly root>/<date>-<commit>)")
    parser.add_argument("--nightly-root", type=Path, metavar="DIR",
                        help="folder of the nightly campaigns and history.jsonl (default $NIGHTLY_ROOT "
                        "or campaigns/nightly)")
    parser.add_argument("--baseline", type=Path, metavar="FILE",
                        help="baseline results.json (default cases/baselines/<tier>/results.json)")
    parser.add_argument("--no-verify", action="store_true",
                        help="skip the physics verification (e.g. when only the report is wanted)")
    parser.add_argument("--no-calibration", action="store_true",
                        help="runs do not time the machine calibration (wall times are then not compared)")
    parser.add_argument("--report-out", type=Path, metavar="DIR", help="report folder (default report/out/<campaign name>)")
    parser.add_argument("--no-pdf", action="store_true", help="write the HTML report only")


def run(args: argparse.Namespace) -> int:
    pipeline = resolve(args.tier, args.scheduler, args.on_regression, campaign=args.campaign,
                       baseline=args.baseline, root=args.nightly_root, verify=not args.no_verify,
                       calibration=not args.no_calibration, report_out=args.report_out, pdf=not args.no_pdf)
    from contracts.names import NameError_

    try:
        pipeline.report_dir  # noqa: B018 - a campaign named ".." is refused before any stage
    except NameError_ as err:
        print(f"harness pipeline: {err}", file=sys.stderr)
        return 2
    try:
        return run_pipeline(pipeline)
    except KeyboardInterrupt:
        print(f"harness pipeline: interrupted; the same command again resumes {pipeline.campaign}",
              file=sys.stderr)
        return 130

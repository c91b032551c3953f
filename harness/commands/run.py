"""`harness run`: run a campaign locally with mpirun (resumes an interrupted one)"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from harness.cost.machine_calibration import CalibrationError, ensure_calibrated, load_calibration
from harness.execution.campaign_manifest import RunState, load_manifest
from harness.execution.discover import (
    CampaignSpecError,
    GenerateUnavailable,
    campaign_runs,
    default_campaign,
)
from harness.execution.integrity import CampaignStateError, check_campaign_state
from harness.execution.local import LocalRunner, TierMismatch, prepare_manifest
from harness.execution.run_state import RunFolderError, load_run_state
from harness.spec.case_spec import TIERS

HELP = "run a campaign locally with mpirun (resumes an interrupted one)"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--tier", default="smoke", choices=list(TIERS))
    parser.add_argument("--case", help="only this case")
    parser.add_argument("--run", dest="run_id", metavar="RUN",
                        help="only the runs with this run id (e.g. M75_U1.20; with --case)")
    parser.add_argument("--np", type=int, default=1,
                        help="MPI ranks per run (used when the campaign is generated)")
    parser.add_argument("--campaign", type=Path, help="campaign folder (default campaigns/<tier>)")
    parser.add_argument("--cores", type=int,
                        help="cores to fill with runs (default: all of this machine's)")
    parser.add_argument("--no-progress", action="store_true", help="plain lines, no progress bars")
    parser.add_argument("--no-calibration", action="store_true",
                        help="do not time the machine calibration (wall times are then not compared)")


def run(args: argparse.Namespace) -> int:
    campaign: Path = args.campaign or default_campaign(args.tier)
    try:
        if campaign.is_dir():  # before anything is generated, locked or written
            check_campaign_state(campaign)
        runs = campaign_runs(campaign, args.tier, args.case, args.np, run_id=args.run_id)
        if not runs:
            what = f"case {args.case!r}" if args.case else "any case"
            what += f", run {args.run_id!r}" if args.run_id else ""
            print(f"harness run: {campaign} has no run folders of {what}", file=sys.stderr)
            return 2
        prepare_manifest(campaign, args.tier, runs)
    except GenerateUnavailable as err:
        print(f"harness run: {err}", file=sys.stderr)
        return 3
    except (RunFolderError, TierMismatch, CampaignSpecError, CampaignStateError) as err:
        print(f"harness run: {err}", file=sys.stderr)
        return 2

    if not args.no_calibration:
        calibrate(campaign, runs, args.cores)
    runner = LocalRunner(campaign, runs, cores=args.cores, progress=not args.no_progress)
    try:
        ok = runner.run()
    except KeyboardInterrupt:
        print("harness run: interrupted; `harness run` again resumes the campaign",
              file=sys.stderr)
        return 130
    manifest = load_manifest(campaign)
    assert manifest is not None
    already = len(runs) - len(runner.finished) - len(runner.failed) - len(runner.skipped)
    print(f"campaign {campaign}: {len(runner.finished)} run(s) finished now, "
          f"{len(runner.failed)} failed, {already} were already finished"
          + (f", {len(runner.skipped)} running elsewhere" if runner.skipped else ""))
    for key in runner.failed:
        record = manifest.runs[key]
        print(f"  FAILED {key}: {record.failure}")
    return 0 if ok and not runner.skipped else 1


def calibrate(campaign: Path, runs: list[Path], cores: int | None) -> None:
    """Time the machine calibration once per campaign and host, before its runs.

    Only when a run is left to do: a finished campaign keeps the calibration of the
    machine that ran it (or has none). A failed calibration does not stop the
    campaign; its wall times are then "not compared" by `harness compare`.
    """
    if all(load_run_state(r).state == RunState.finished for r in runs):
        return
    known = load_calibration(campaign)
    if known is None or not known.hosts:
        print("harness run: timing the machine calibration (fixed liggghts + icoFoam workload)",
              file=sys.stderr, flush=True)
    try:
        cal = ensure_calibrated(campaign, copies=cores)
    except CalibrationError as err:
        print(f"harness run: no calibration ({err}); wall times will not be compared",
              file=sys.stderr)
        return
    print(f"harness run: calibration of {cal.host}: {cal.calibration_s:.2f} s", file=sys.stderr)

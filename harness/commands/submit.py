"""`harness submit`: submit a campaign to a scheduler as a job array"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from harness.campaign import RunState, load_manifest
from harness.execution.discover import (
    CampaignSpecError,
    GenerateUnavailable,
    campaign_runs,
    default_campaign,
)
from harness.execution.integrity import check_campaign_state
from harness.execution.local import TierMismatch, prepare_manifest
from harness.execution.run_state import RunFolderError, load_run_spec, load_run_state, run_key
from harness.execution.slurm import (
    ACTIVE_STATES,
    SlurmError,
    check_time_limit,
    scheduler_states,
    submit_runs,
)
from harness.specs import TIERS

HELP = "submit a campaign to a scheduler as a job array"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--tier", default="smoke", choices=list(TIERS))
    parser.add_argument("--case", help="only this case")
    parser.add_argument("--scheduler", default="slurm", choices=["slurm"])
    parser.add_argument("--partition")
    parser.add_argument("--ntasks", type=int,
                        help="Slurm tasks (MPI ranks) per array task (default: the largest np)")
    parser.add_argument("--np", type=int, default=1,
                        help="MPI ranks per run (used when the campaign is generated)")
    parser.add_argument("--time", default="01:00:00", help="time limit per run, HH:MM:SS")
    parser.add_argument("--campaign", type=Path, help="campaign folder (default campaigns/<tier>)")
    parser.add_argument("--no-calibration", action="store_true",
                        help="tasks do not time the machine calibration (wall times are then not compared)")


def run(args: argparse.Namespace) -> int:
    campaign: Path = (args.campaign or default_campaign(args.tier)).resolve()
    try:
        time_limit = check_time_limit(args.time)
        if campaign.is_dir():  # before anything is generated, locked, written or submitted
            check_campaign_state(campaign)
        runs = campaign_runs(campaign, args.tier, args.case, args.np)
        if not runs:
            print(f"harness submit: {campaign} has no run folders", file=sys.stderr)
            return 2
        manifest = load_manifest(campaign)
        # Runs still queued or running from an earlier submission are left alone.
        queued_jobs = {}
        if manifest is not None:
            queued_jobs = {k: r.job_id for k, r in manifest.runs.items() if r.job_id}
        states = scheduler_states(list(queued_jobs.values()))
        busy = {k for k, j in queued_jobs.items() if states.get(j, "") in ACTIVE_STATES}
        prepare_manifest(campaign, args.tier, runs, keep=frozenset(busy))
        todo = [r for r in runs if load_run_state(r).state != RunState.finished
                and run_key(campaign, r) not in busy]
        if not todo:
            print(f"harness submit: nothing to submit: every run of {campaign} is finished"
                  f"{' or queued' if busy else ''}")
            return 0
        widest = max(load_run_spec(r).np for r in todo)
        ntasks = args.ntasks or widest
        if ntasks < widest:
            print(f"harness submit: --ntasks {ntasks} is less than the {widest} MPI ranks "
                  "a run needs", file=sys.stderr)
            return 2
        keys = [run_key(campaign, r) for r in todo]
        submission = submit_runs(campaign, todo, keys, tier=args.tier, ntasks=ntasks,
                                 time_limit=time_limit, partition=args.partition,
                                 calibrate=not args.no_calibration)
    except GenerateUnavailable as err:
        print(f"harness submit: {err}", file=sys.stderr)
        return 3
    except (RunFolderError, TierMismatch, CampaignSpecError, ValueError) as err:
        print(f"harness submit: {err}", file=sys.stderr)
        return 2
    except SlurmError as err:
        print(f"harness submit: {err}", file=sys.stderr)
        return 1
    skipped = len(runs) - len(todo)
    print(f"submitted job array {submission.job_id} ({len(todo)} run(s), script "
          f"{campaign / submission.script}); {skipped} run(s) finished or queued already")
    for i, key in enumerate(keys):
        print(f"  {submission.job_id}_{i}  {key}")
    print(f"follow it with: harness status --campaign {campaign}")
    return 0

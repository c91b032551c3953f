"""`harness submit`: submit a campaign to a scheduler as a job array"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from harness.execution.campaign_manifest import RunState, load_manifest
from harness.cost.calibration_file import CostCalibrationError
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
from harness.execution.time_limit import (
    FLOOR_S,
    SAFETY_FACTOR,
    format_time_limit,
    time_limit_s,
    manifest_estimate_s,
)
from harness.spec.case_spec import TIERS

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
    parser.add_argument("--time", default="auto",
                        help="time limit per run, HH:MM:SS; auto (default): the cost model's wall time of the "
                             "longest run x --time-safety, at least --time-floor minutes")
    parser.add_argument("--time-safety", type=float, default=SAFETY_FACTOR,
                        help=f"safety factor on the estimate for --time auto (default {SAFETY_FACTOR:g})")
    parser.add_argument("--time-floor", type=float, default=FLOOR_S / 60, metavar="MIN",
                        help=f"smallest --time auto in minutes (default {FLOOR_S / 60:g})")
    parser.add_argument("--cost-calibration", type=Path, metavar="FILE",
                        help="cost calibration for --time auto (default: this host's, else the fallback)")
    parser.add_argument("--dry-run", action="store_true",
                        help="print the runs and the --time it would choose; generate and submit nothing")
    parser.add_argument("--campaign", type=Path, help="campaign folder (default campaigns/<tier>)")
    parser.add_argument("--no-calibration", action="store_true",
                        help="tasks do not time the machine calibration (wall times are then not compared)")


def _auto_time(estimates: list[tuple[str, int, float]], args: argparse.Namespace, source: str) -> str:
    """One limit for the array: the longest run's; prints each run's."""
    floor_s = args.time_floor * 60
    print(f"--time auto: {source}; estimate x {args.time_safety:g}, at least {args.time_floor:g} min")
    limits = []
    for key, ranks, est in estimates:
        limit = time_limit_s(est, args.time_safety, floor_s)
        limits.append(limit)
        print(f"  {key:<34} {ranks:>3} ranks  estimate {est / 3600:8.2f} h  limit {format_time_limit(limit)}")
    chosen = format_time_limit(max(limits))
    print(f"--time {chosen} (the longest run's limit; one array, one limit)")
    return chosen


def _dry_run(args: argparse.Namespace) -> int:
    """What --time auto would choose for the tier's runs, from the specs alone."""
    from harness.cost.calibration_file import CostCalibrationError, choose_cost_model
    from harness.cost.model import predicted_wall_s
    from harness.spec.derived import bed_of, run_work, with_cost
    from harness.run_folder.generate import tier_runs
    from harness.spec.case_spec import SpecError

    try:
        model = choose_cost_model(args.cost_calibration)
        runs = [with_cost(r, model.coefficients, bed_of(model, r)) for _, r in tier_runs(args.tier, args.case)]
        estimates = [(f"{r.case}/{r.run_id}", args.np, predicted_wall_s(model.coefficients, run_work(r, args.np, model.coefficients, bed_of(model, r))))
                     for r in runs]
        chosen = _auto_time(estimates, args, model.describe()) if args.time == "auto" else check_time_limit(args.time)
    except (SpecError, CostCalibrationError, ValueError) as err:
        print(f"harness submit: {err}", file=sys.stderr)
        return 2
    print(f"dry run: would submit {len(runs)} run(s) of tier {args.tier} with --ntasks {args.ntasks or args.np} "
          f"--time {chosen}; nothing generated or submitted")
    return 0


def run(args: argparse.Namespace) -> int:
    if args.dry_run:
        return _dry_run(args)
    campaign: Path = (args.campaign or default_campaign(args.tier)).resolve()
    try:
        if args.time != "auto":
            check_time_limit(args.time)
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
        if args.time == "auto":
            from harness.cost.calibration_file import choose_cost_model

            model = choose_cost_model(args.cost_calibration)
            manifests = [load_run_spec(r) for r in todo]
            time_limit = _auto_time([(k, m.np, manifest_estimate_s(m, model.coefficients))
                                     for k, m in zip(keys, manifests)], args, model.describe())
        else:
            time_limit = args.time
        submission = submit_runs(campaign, todo, keys, tier=args.tier, ntasks=ntasks,
                                 time_limit=time_limit, partition=args.partition,
                                 calibrate=not args.no_calibration)
    except GenerateUnavailable as err:
        print(f"harness submit: {err}", file=sys.stderr)
        return 3
    except (RunFolderError, TierMismatch, CampaignSpecError, CostCalibrationError, ValueError) as err:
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

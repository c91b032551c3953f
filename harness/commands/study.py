"""`harness study cases|generate|run|submit|status|report FILE`: a parameter study as a campaign

A study file (cases/<case>/studies/<name>.yaml, cases/README.md "Studies") becomes one
ordinary campaign (harness/study/): `generate` writes its run folders, `run`, `submit`
and `status` are `harness run|submit|status` on that campaign (resume, Slurm and the
cost estimate as for any campaign), `report` writes the study's statistics
(postproc/study_results.py) and prints them. Every subcommand loads the study first: a
bad study file or override is refused in one line before anything is written.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from harness.commands import run as run_command
from harness.commands import status as status_command
from harness.commands import submit as submit_command
from harness.cost.calibration_file import CostCalibrationError, choose_cost_model
from harness.execution.run_state import find_run_folders
from harness.study.generate import check_study_campaign, generate_study
from harness.study.plan import StudyPlan, cost_rows, load_plan
from harness.study.study_file import StudyError

HELP = "a parameter study (cases/<case>/studies/<name>.yaml) as a campaign: cases, generate, run, submit, status, report"


def _common(p: argparse.ArgumentParser, campaign: bool = True) -> None:
    p.add_argument("study_file", type=Path, metavar="STUDY", help="the study file, e.g. cases/muller/studies/sensitivity.yaml")
    if campaign:
        p.add_argument("--campaign", type=Path,
                       help="campaign folder (default campaigns/<case>-<study>)")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    sub = parser.add_subparsers(dest="study_command", metavar="ACTION", required=True)
    p = sub.add_parser("cases", help="list the study's runs and what each costs (cost model of `harness cases`)")
    _common(p, campaign=False)
    p.add_argument("--np", type=int, default=1, help="MPI ranks per run for the wall-time column (default 1)")
    p.add_argument("--json", action="store_true", help="print a JSON list")
    p.add_argument("--cost-calibration", type=Path, metavar="FILE",
                   help="cost calibration of `harness calibrate` (default: this host's, else the fallback)")
    p = sub.add_parser("generate", help="write the run folders of the base and every variant")
    _common(p)
    p.add_argument("--np", type=int, default=1, help="MPI ranks per run (decomposition)")
    p = sub.add_parser("run", help="run the study's campaign locally (generates it first; resumes it)")
    _common(p)
    p.add_argument("--variant", help="only this variant (or the base's id)")
    p.add_argument("--np", type=int, default=1, help="MPI ranks per run (used when the campaign is generated)")
    p.add_argument("--cores", type=int, help="cores to fill with runs (default: all of this machine's)")
    p.add_argument("--no-progress", action="store_true", help="plain lines, no progress bars")
    p.add_argument("--no-calibration", action="store_true",
                   help="do not time the machine calibration (wall times are then not compared)")
    p = sub.add_parser("submit", help="submit the study's campaign to Slurm as a job array (generates it first)")
    _common(p)
    p.add_argument("--np", type=int, default=1, help="MPI ranks per run (used when the campaign is generated)")
    p.add_argument("--partition")
    p.add_argument("--ntasks", type=int)
    p.add_argument("--time", default="auto", help="time limit per run, HH:MM:SS or auto (as `harness submit`)")
    p.add_argument("--cost-calibration", type=Path, metavar="FILE")
    p.add_argument("--dry-run", action="store_true", help="print the runs and the --time auto; generate and submit nothing")
    p.add_argument("--no-calibration", action="store_true")
    p = sub.add_parser("status", help="the state of each run of the study's campaign")
    _common(p)
    p.add_argument("--json", action="store_true")
    p = sub.add_parser("report", help="variant - base per profile and point (Welch 95 %% CI) and the change in every agreement figure")
    _common(p)
    p.add_argument("--base-results", type=Path, metavar="RESULTS",
                   help="take the base run from this results.json (a campaign's or a committed baseline's) "
                        "instead of the study campaign's own base run")
    p.add_argument("--json", action="store_true", help="print study_results.json instead of the table")


def _campaign(args: argparse.Namespace, plan: StudyPlan) -> Path:
    return args.campaign or Path("campaigns") / f"{plan.study.case}-{plan.study.study}"


def _fail(action: str, err: Exception | str, code: int = 2) -> int:
    print(f"harness study {action}: error: {err}", file=sys.stderr)
    return code


def _print_costs(rows: list[dict[str, Any]], np_: int, describe: str) -> None:
    print(f"{'variant':<18} {'cells':>7} {'particles':>9} {'dt_DEM_s':>9} {'end_s':>6} {'cost_s':>9} "
          f"{'wall_s@np' + str(np_):>11}  overrides")
    for row in rows:
        what = "base" if row["base"] else ", ".join(f"{k}={v}" for k, v in row["overrides"].items())
        print(f"{row['run_id']:<18} {row['cells']:>7} {row['particles']:>9} {row['dem_timestep']:>9.3g} "
              f"{row['end_time']:>6g} {row['estimated_cost_s']:>9.0f} {row['estimated_wall_s']:>11.0f}  {what}")
    total = sum(r["estimated_cost_s"] for r in rows)
    wall = sum(r["estimated_wall_s"] for r in rows)
    print(f"{len(rows)} runs, estimated {total:.0f} core-seconds ({total / 3600:.1f} core-hours), "
          f"{wall / 3600:.1f} h one after another on {np_} rank(s)")
    print(describe)


def _cases(args: argparse.Namespace, plan: StudyPlan) -> int:
    try:
        model = choose_cost_model(args.cost_calibration)
    except CostCalibrationError as err:
        return _fail("cases", err)
    rows = cost_rows(plan, model, args.np)
    if args.json:
        print(json.dumps(rows, indent=2))
        return 0
    s = plan.study
    print(f"study {s.study} ({plan.file}): {s.case}, tier {s.tier}, base run {s.base.run} as {plan.base.id}, "
          f"{len(plan.variants)} variant(s)")
    _print_costs(rows, args.np, model.describe())
    return 0


def _generate(args: argparse.Namespace, plan: StudyPlan) -> int:
    campaign = _campaign(args, plan)
    try:
        model = choose_cost_model()
        folders = generate_study(plan, campaign, np=args.np, cost=model)
    except (StudyError, CostCalibrationError) as err:
        return _fail("generate", err)
    print(f"wrote {len(folders)} run folders of study {plan.study.study} under {campaign} "
          f"(base {plan.base.id}, variants {', '.join(v.id for v in plan.variants)})")
    _print_costs(cost_rows(plan, model, args.np), args.np, model.describe())
    print(f"run it with: harness study run {plan.file} --campaign {campaign}")
    return 0


def _ensure_generated(action: str, args: argparse.Namespace, plan: StudyPlan) -> Path | int:
    """The study's campaign folder, generated first when it has no run folders."""
    campaign = _campaign(args, plan)
    try:
        check_study_campaign(plan, campaign, for_generate=False)
        if not (campaign.is_dir() and find_run_folders(campaign)):
            folders = generate_study(plan, campaign, np=args.np)
            print(f"harness study {action}: wrote {len(folders)} run folders under {campaign}", file=sys.stderr)
    except (StudyError, CostCalibrationError) as err:
        return _fail(action, err)
    return campaign


def _delegate(module: Any, argv: list[str]) -> int:
    parser = argparse.ArgumentParser(prog=f"harness {module.__name__.rsplit('.', 1)[-1]}")
    module.add_arguments(parser)
    return int(module.run(parser.parse_args(argv)))


def _run(args: argparse.Namespace, plan: StudyPlan) -> int:
    ids = [m.id for m in plan.members]
    if args.variant is not None and args.variant not in ids:
        return _fail("run", f"--variant: {args.variant!r} is not a run of study {plan.study.study} (one of {', '.join(ids)})")
    campaign = _ensure_generated("run", args, plan)
    if isinstance(campaign, int):
        return campaign
    argv = ["--tier", plan.study.tier, "--campaign", str(campaign), "--case", plan.study.case, "--np", str(args.np)]
    if args.variant is not None:
        argv += ["--run", args.variant]
    if args.cores is not None:
        argv += ["--cores", str(args.cores)]
    argv += ["--no-progress"] * args.no_progress + ["--no-calibration"] * args.no_calibration
    return _delegate(run_command, argv)


def _submit(args: argparse.Namespace, plan: StudyPlan) -> int:
    if args.dry_run:
        try:
            model = choose_cost_model(args.cost_calibration)
        except CostCalibrationError as err:
            return _fail("submit", err)
        rows = cost_rows(plan, model, args.np)
        _print_costs(rows, args.np, model.describe())
        ns = argparse.Namespace(time_floor=submit_command.FLOOR_S / 60, time_safety=submit_command.SAFETY_FACTOR)
        chosen = submit_command._auto_time([(f"{plan.study.case}/{r['run_id']}", args.np, r["estimated_wall_s"]) for r in rows],
                                           ns, model.describe()) if args.time == "auto" else args.time
        print(f"dry run: would submit {len(rows)} run(s) of study {plan.study.study} with --ntasks "
              f"{args.ntasks or args.np} --time {chosen}; nothing generated or submitted")
        return 0
    campaign = _ensure_generated("submit", args, plan)
    if isinstance(campaign, int):
        return campaign
    argv = ["--tier", plan.study.tier, "--campaign", str(campaign), "--case", plan.study.case,
            "--np", str(args.np), "--time", args.time]
    for flag, value in (("--partition", args.partition), ("--ntasks", args.ntasks), ("--cost-calibration", args.cost_calibration)):
        if value is not None:
            argv += [flag, str(value)]
    argv += ["--no-calibration"] * args.no_calibration
    return _delegate(submit_command, argv)


def _status(args: argparse.Namespace, plan: StudyPlan) -> int:
    campaign = _campaign(args, plan)
    try:
        check_study_campaign(plan, campaign, for_generate=False)
    except StudyError as err:
        return _fail("status", err)
    if not args.json:
        print(f"study {plan.study.study}: {plan.study.case} {plan.study.tier}, base {plan.base.id}, "
              f"variants {', '.join(v.id for v in plan.variants)}")
    return _delegate(status_command, ["--campaign", str(campaign)] + ["--json"] * args.json)


def _report(args: argparse.Namespace, plan: StudyPlan) -> int:
    from harness.postprocess import ResultsError, ensure_results
    from postproc.study_results import format_table, write_study_results

    campaign = _campaign(args, plan)
    try:
        check_study_campaign(plan, campaign, for_generate=False)
        if not campaign.is_dir():
            return _fail("report", f"{campaign}: no such campaign folder (harness study run {plan.file} first)")
        ensure_results(campaign)
        result = write_study_results(campaign, base_results=args.base_results)
    except (StudyError, ResultsError, OSError, ValueError) as err:
        return _fail("report", err)
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        print(format_table(result))
        print(f"(written to {campaign / 'study_results.json'})")
    return 0


ACTIONS = {"cases": _cases, "generate": _generate, "run": _run, "submit": _submit, "status": _status, "report": _report}


def run(args: argparse.Namespace) -> int:
    try:
        plan = load_plan(args.study_file)
    except StudyError as err:
        return _fail(args.study_command, err)
    return ACTIONS[args.study_command](args, plan)

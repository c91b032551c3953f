"""`harness cases`: list the runs of a tier"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from harness.cost.calibration_file import CostCalibrationError, choose_cost_model
from harness.cost.model import core_seconds, predicted_wall_s
from harness.run_folder.generate import tier_runs
from harness.spec.case_spec import TIERS, SpecError
from harness.spec.derived import bed_of, run_summary, run_work, with_cost

HELP = "list the runs of a tier"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--tier", default="smoke", choices=list(TIERS))
    parser.add_argument("--case", help="only this case")
    parser.add_argument("--json", action="store_true", help="print a JSON list")
    parser.add_argument("--np", type=int, default=1, help="MPI ranks per run for the wall-time column (default 1)")
    parser.add_argument("--cost-calibration", type=Path, metavar="FILE",
                        help="cost calibration of `harness calibrate` (default: this host's, else the fallback)")


def _conditions(c: dict[str, float]) -> str:
    return " ".join(f"{k}={v:g}" for k, v in c.items())


def run(args: argparse.Namespace) -> int:
    try:
        model = choose_cost_model(args.cost_calibration)
        runs = [with_cost(r, model.coefficients, bed_of(model, r)) for _, r in tier_runs(args.tier, args.case)]
    except (SpecError, CostCalibrationError) as exc:
        print(f"harness cases: error: {exc}", file=sys.stderr)
        return 2
    rows = []
    for r in runs:
        row = run_summary(r)
        found = model.bed_state(r.case, *r.bed_state_ids, r.end_time, r.n_particles)
        bed = found[1] if found else None
        work = run_work(r, args.np, model.coefficients, bed)
        row["estimated_wall_s"] = round(predicted_wall_s(model.coefficients, work), 1)
        # per phase, so that a finished run's timing.json can be set against each part
        row["estimated_core_s_by_phase"] = {
            **{k: round(v, 1) for k, v in core_seconds(model.coefficients, work).items()},
            "startup": round(model.coefficients.startup_s * args.np, 1),
        }
        row["estimated_steps"] = {"dem": round(work.n_dem_steps), "gas": round(work.n_gas_steps),
                                  "contact_pairs": None if work.contact_pairs is None else round(work.contact_pairs, 1)}
        row["np"] = args.np
        row["bed_state"] = found[0] if found else None
        if bed is not None and bed.n_particles is not None and bed.n_particles != r.n_particles:
            row["bed_state"] += f" ({bed.n_particles}-particle bed)"  # a prior from another bed
        rows.append(row)
    if args.json:
        print(json.dumps(rows, indent=2))
        return 0
    print(f"{'case':<12} {'run':<16} {'particles':>9} {'end_s':>7} {'cost_s':>10} {'wall_s@np' + str(args.np):>11}  {'bed state':<46} conditions")
    for row in rows:
        print(f"{row['case']:<12} {row['run_id']:<16} {row['particles']:>9} {row['end_time']:>7g} "
              f"{row['estimated_cost_s']:>10.0f} {row['estimated_wall_s']:>11.0f}  {row['bed_state'] or 'packing estimate':<46} "
              f"{_conditions(row['conditions'])}")
    total = sum(r["estimated_cost_s"] for r in rows)
    print(f"{len(rows)} runs, estimated {total:.0f} core-seconds ({total / 3600:.1f} core-hours)")
    comparable = {r["comparable_with_experiment"] for r in rows}
    if comparable == {True}:
        print(f"tier {args.tier}: comparable with the experiment (full beds, meshes, inventories and conditions)")
    elif comparable == {False}:
        print(f"tier {args.tier}: pipeline check: not comparable with the experiment")
    print(model.describe())
    return 0

"""`harness cases`: list the runs of a tier"""

from __future__ import annotations

import argparse
import json
import sys

from harness.derived import cost_model_text, run_summary
from harness.generate import tier_runs
from harness.specs import TIERS, SpecError

HELP = "list the runs of a tier"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--tier", default="smoke", choices=list(TIERS))
    parser.add_argument("--case", help="only this case")
    parser.add_argument("--json", action="store_true", help="print a JSON list")


def _conditions(c: dict[str, float]) -> str:
    return " ".join(f"{k}={v:g}" for k, v in c.items())


def run(args: argparse.Namespace) -> int:
    try:
        rows = [run_summary(r) for _, r in tier_runs(args.tier, args.case)]
    except SpecError as exc:
        print(f"harness cases: error: {exc}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(rows, indent=2))
        return 0
    print(f"{'case':<12} {'run':<16} {'particles':>9} {'end_s':>7} {'cost_s':>10}  conditions")
    for row in rows:
        print(f"{row['case']:<12} {row['run_id']:<16} {row['particles']:>9} {row['end_time']:>7g} "
              f"{row['estimated_cost_s']:>10.0f}  {_conditions(row['conditions'])}")
    total = sum(r["estimated_cost_s"] for r in rows)
    print(f"{len(rows)} runs, estimated {total:.0f} core-seconds ({total / 3600:.1f} core-hours)")
    comparable = {r["comparable_with_experiment"] for r in rows}
    if comparable == {True}:
        print(f"tier {args.tier}: comparable with the experiment (full beds, meshes, inventories and conditions)")
    elif comparable == {False}:
        print(f"tier {args.tier}: pipeline check: not comparable with the experiment")
    print(cost_model_text())
    return 0

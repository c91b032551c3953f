"""`harness history`: the last nights of the nightly regression"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

HELP = "print the last nights of the nightly regression (runs, verification, results, verdict, calibrated wall time, headline quantities)"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--root", type=Path, default=None,
                        help="nightly root holding history.jsonl (default: $NIGHTLY_ROOT or campaigns/nightly)")
    parser.add_argument("--last", type=int, default=10, metavar="N", help="the last N nights (default 10)")
    parser.add_argument("--json", action="store_true", help="the history lines as a JSON list")


def _fmt(value: float | None, digits: int = 4) -> str:
    return "-" if value is None else f"{value:.{digits}g}"


def run(args: argparse.Namespace) -> int:
    from harness.pipeline.history import HistoryError, nightly_root, read_history

    root = args.root or nightly_root()
    try:
        nights, problems = read_history(root, args.last if args.last > 0 else None)
    except HistoryError as err:
        print(f"harness history: {err}", file=sys.stderr)
        return 2
    for problem in problems:
        print(f"harness history: {problem}", file=sys.stderr)
    if args.json:
        print(json.dumps([n.model_dump() for n in nights], indent=2))
        return 0
    header = (f"{'date':<10}  {'commit':<10}  {'host':<16}  {'runs':<7}  {'verif.':<7}  {'results':<7}  "
              f"{'verdict':<7}  {'flagged':>7}  {'calib s':>8}  {'wall/calib':>10}  runs")
    print(header)
    for n in nights:
        calibrated = [r.calibrated_wall_time for r in n.runs if r.calibrated_wall_time is not None]
        checks = "  ".join(f"{v or '-':<7}" for v in (n.runs_verdict, n.verification_verdict, n.results_verdict))
        print(f"{n.date:<10}  {n.commit:<10}  {n.host[:16]:<16}  {checks}  {n.verdict:<7}  {_fmt(n.n_flagged):>7}  "
              f"{_fmt(n.calibration_s):>8}  {_fmt(sum(calibrated) if calibrated else None):>10}  {len(n.runs)}")
    if nights:
        latest = nights[-1]
        print(f"\nheadline quantities of {latest.date} ({latest.commit}):")
        for r in latest.runs:
            for h in r.headlines:
                ci = "" if h.ci95 is None else f" +- {_fmt(h.ci95)}"
                print(f"  {r.case}/{r.run_id} {h.name} ({h.reduction}): {_fmt(h.mean)}{ci} {h.unit or ''}".rstrip())
    return 1 if problems else 0

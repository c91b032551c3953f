"""`harness verify`: run the physics verification checks"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

from harness.verification.registry import all_checks, select
from harness.verification.result import CheckResult

HELP = "run the physics verification checks"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--json", metavar="FILE", help="write the checks as a JSON list")
    parser.add_argument(
        "--only", nargs="+", metavar="NAME",
        help="run only these checks: " + ", ".join(c.name for c in all_checks()),
    )
    parser.add_argument("--keep", metavar="DIR", help="keep the run folders under DIR (default: a temporary folder)")


def _fmt(v: float | None) -> str:
    return "-" if v is None else f"{v:.6g}"


def format_table(results: list[CheckResult]) -> str:
    header = f"{'check':42s} {'value':>13s} {'reference':>13s} {'tol':>8s} {'unit':>5s}  result"
    lines = [header, "-" * len(header)]
    for r in results:
        tol = f"{r.tolerance:g}" + (" abs" if r.tolerance_kind == "absolute" else " rel")
        verdict = "PASS" if r.passed else ("NOT RUN" if r.detail.startswith("not run") else "FAIL")
        lines.append(f"{r.name:42s} {_fmt(r.value):>13s} {_fmt(r.reference):>13s} {tol:>8s} {r.unit:>5s}  {verdict}")
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    try:
        checks = select(args.only)
    except KeyError as err:
        print(f"harness verify: {err.args[0]}", file=sys.stderr)
        return 2
    results: list[CheckResult] = []
    with tempfile.TemporaryDirectory(prefix="harness_verify_") as tmp:
        root = Path(args.keep) if args.keep else Path(tmp)
        root.mkdir(parents=True, exist_ok=True)
        for check in checks:
            start = time.monotonic()
            print(f"[verify] {check.name}: {check.description} ...", file=sys.stderr, flush=True)
            try:
                got = check.run(root / check.name)
            except Exception as err:  # a crashed check is a failed check, reported, not a traceback
                got = [CheckResult(name=check.name, value=None, reference=None, tolerance=0.0, unit="-",
                                   passed=False, detail=f"error: {type(err).__name__}: {err}"[:2000])]
            results.extend(got)
            print(f"[verify] {check.name}: {sum(r.passed for r in got)}/{len(got)} passed "
                  f"in {time.monotonic() - start:.0f} s", file=sys.stderr, flush=True)
    print(format_table(results))
    for r in results:
        if not r.passed and r.detail:
            print(f"  {r.name}: {r.detail}")
    if args.json:
        Path(args.json).write_text(json.dumps([r.model_dump() for r in results], indent=2) + "\n")
    n_pass = sum(r.passed for r in results)
    print(f"{n_pass}/{len(results)} checks passed")
    return 0 if n_pass == len(results) else 1

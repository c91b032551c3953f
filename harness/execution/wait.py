"""Wait for a submitted campaign to finish (the pipeline's wait stage, `harness pipeline TIER --scheduler slurm`).

    python -m harness.execution.wait CAMPAIGN_DIR [--timeout SECONDS] [--poll SECONDS]

Polls `harness status --campaign DIR --json` (states from the run folders and from
squeue/sacct) until no run is pending or running. Exit 0 when every run finished,
1 when any failed, 124 on timeout.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

from harness.progress import Progress

DONE = frozenset({"finished"})
FAILED = frozenset({"failed"})
SCHEDULER_ACTIVE = frozenset({"PENDING", "RUNNING", "CONFIGURING", "COMPLETING", "REQUEUED", "SUSPENDED"})


def snapshot(campaign: Path) -> list[dict[str, object]]:
    proc = subprocess.run([sys.executable, "-m", "harness", "status", "--campaign", str(campaign), "--json"],
                          capture_output=True, text=True, timeout=120)
    if proc.returncode != 0:
        raise RuntimeError(f"harness status failed: {proc.stderr.strip()}")
    return list(json.loads(proc.stdout))


def settled(row: dict[str, object]) -> bool:
    return str(row.get("state")) in DONE | FAILED and str(row.get("scheduler")) not in SCHEDULER_ACTIVE


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m harness.execution.wait", description=__doc__.splitlines()[0])
    parser.add_argument("campaign", type=Path)
    parser.add_argument("--timeout", type=float, default=7 * 24 * 3600.0)
    parser.add_argument("--poll", type=float, default=30.0)
    args = parser.parse_args(argv)
    start = time.monotonic()
    rows = snapshot(args.campaign)
    # A bar on a terminal, plain periodic lines in a log (harness.progress)
    bar = Progress(total=len(rows), desc=f"waiting for {args.campaign}", unit="runs settled")
    try:
        while True:
            n_settled = sum(settled(r) for r in rows)
            bar.advance_to(n_settled)
            if rows and n_settled == len(rows):
                break
            if time.monotonic() - start > args.timeout:
                print(f"harness wait: timeout after {args.timeout:.0f} s", file=sys.stderr)
                return 124
            time.sleep(args.poll)
            rows = snapshot(args.campaign)
    finally:
        bar.close()
    failed = [str(r.get("run")) for r in rows if str(r.get("state")) in FAILED]
    if failed:
        print(f"harness wait: failed runs: {', '.join(failed)}", file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

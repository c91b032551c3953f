"""`harness generate`: write the run folders (OpenFOAM case, LIGGGHTS input, run.json) of a tier"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from harness.run_folder.generate import generate_campaign
from harness.spec.case_spec import REPO_ROOT, TIERS, SpecError

HELP = "write the run folders (OpenFOAM case, LIGGGHTS input, run.json) of a tier"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--tier", required=True, choices=list(TIERS))
    parser.add_argument("--case", help="only this case")
    parser.add_argument("--out", help="output folder (default campaigns/<tier>)")
    parser.add_argument("--np", type=int, default=1, help="MPI ranks per run (decomposition)")


def run(args: argparse.Namespace) -> int:
    out = Path(args.out) if args.out else REPO_ROOT / "campaigns" / args.tier
    try:
        folders = generate_campaign(args.tier, out, case=args.case, np=args.np, progress=True)
    except SpecError as exc:
        print(f"harness generate: error: {exc}", file=sys.stderr)
        return 2
    print(f"wrote {len(folders)} run folders under {out}")
    return 0

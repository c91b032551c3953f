"""python -m postproc CAMPAIGN_DIR [...]: write results.json for each campaign (or run) folder."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from postproc.campaign_results import campaign_results
from postproc.run_results import run_results


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m postproc", description=__doc__)
    parser.add_argument("folders", nargs="+", type=Path, help="campaign folders (or single run folders with run.json)")
    parser.add_argument("--data-dir", type=Path, help="experimental data (default $HARNESS_DATA_DIR or ../shared/validation-data)")
    args = parser.parse_args(argv)
    status = 0
    for folder in args.folders:
        try:
            if (folder / "run.json").is_file():
                result = run_results(folder, args.data_dir)
                print(f"{folder / 'results.json'}: {len(result['quantities'])} quantities, {len(result['problems'])} problems")
            else:
                result = campaign_results(folder, args.data_dir)
                print(f"{folder / 'results.json'}: {len(result['runs'])} runs, "
                      f"{len(result['replicate_groups'])} replicate groups, {len(result['failures'])} failures")
                status = status or (1 if result["failures"] else 0)
        except (OSError, ValueError) as err:
            print(f"postproc: {folder}: {err}", file=sys.stderr)
            status = 2
    return status


if __name__ == "__main__":
    sys.exit(main())

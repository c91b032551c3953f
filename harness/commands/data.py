"""`harness data`: fetch the experimental data from its public upstream, or list what is there."""

from __future__ import annotations

import argparse
import os
import sys

from harness.experiment_data import BASE_URL_ENV, DATA_DIR_ENV, DataError, data_root, fetch, status
from harness.spec.case_spec import case_names

HELP = "fetch the experimental data (fetch) or list what the data directory holds (status)"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    sub = parser.add_subparsers(dest="action", metavar="ACTION", required=True)
    f = sub.add_parser("fetch", help="download the registered data files (cases/<case>/data.yaml), SHA-256 checked")
    f.add_argument("--case", choices=list(case_names()), help="only this case (a folder of cases/, or of $HARNESS_CASES_DIR)")
    f.add_argument("--base-url", help=f"a mirror with the upstream layout instead of the registry's URL (also ${BASE_URL_ENV})")
    sub.add_parser("status", help="per case: which data files are present and where they came from")


def run(args: argparse.Namespace) -> int:
    root = data_root()
    if args.action == "status":
        try:
            rows = status(root)
        except DataError as err:
            print(f"harness data status: error: {err}", file=sys.stderr)
            return 2
        print(f"data directory: {root} ({'$' + DATA_DIR_ENV if DATA_DIR_ENV in os.environ else 'default'})"
              + ("" if root.is_dir() else " - does not exist yet: run `harness data fetch`"))
        print(f"{'case':<12} {'file':<32} {'state':<26} source")
        for r in rows:
            print(f"{r.case:<12} {r.file:<32} {r.state:<26} {r.source}")
        return 0
    try:
        done = fetch([args.case] if args.case else None, root, args.base_url)
    except DataError as err:
        print(f"harness data fetch: error: {err}; nothing written to {root}", file=sys.stderr)
        return 1
    for d in done:
        print(f"{d.state:<16} {d.file}  ({d.url})")
    print(f"{len(done)} files in {root}")
    return 0

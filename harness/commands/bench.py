"""`harness bench`: performance benchmark of the coupled solver on the Muller bed"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from harness.toolchain_env import REPO_ROOT

HELP = "performance benchmark of the coupled solver on the Muller bed"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--json", metavar="FILE", help="write the figures as JSON")
    parser.add_argument("--sim-time", type=float, default=0.05, metavar="S",
                        help="simulated seconds of the coupled, DEM-alone and gas-alone legs (default 0.05)")
    parser.add_argument("--dpmfoam-time", type=float, default=1e-3, metavar="S",
                        help="simulated seconds of the DPMFoam leg (default 0.001: it runs ~6e4 x slower than real time here)")
    parser.add_argument("--ranks", type=int, nargs="+", default=[1, 2], choices=[1, 2],
                        help="MPI rank counts to measure (default 1 2)")
    parser.add_argument("--work", metavar="DIR", default=str(REPO_ROOT / ".cache" / "bench" / "runs"),
                        help="where the leg folders are written (kept for inspection)")


def _fmt(v: object) -> str:
    return f"{v:.4g}" if isinstance(v, float) else str(v)


def run(args: argparse.Namespace) -> int:
    from harness.benchmark.runner import run_bench

    def log(msg: str) -> None:
        print(msg, file=sys.stderr, flush=True)

    figures = run_bench(Path(args.work), args.sim_time, args.dpmfoam_time, tuple(sorted(set(args.ranks))), log)
    keys = ["coupled_s_per_s", "dem_alone_s_per_s", "gas_alone_s_per_s", "dpmfoam_s_per_s",
            "coupled_np1_s_per_s", "coupled_np2_s_per_s", "dem_alone_np1_s_per_s", "gas_alone_np1_s_per_s",
            "dpmfoam_np1_s_per_s", "overhead", "overhead_np1", "speedup_vs_dpmfoam", "speedup_vs_dpmfoam_np1",
            "parallel_speedup", "dem_alone_parallel_speedup", "dem_steps", "gas_steps", "dpmfoam_gas_steps",
            "cost_split", "peak_rss_mb", "targets_met", "starved_legs", "bench_wall_s", "load_average_1min"]
    for k in keys:
        if k in figures:
            print(f"{k:28s} {_fmt(figures[k])}")
    for note in figures["notes"]:  # type: ignore[union-attr]
        print(f"note: {note}")
    if args.json:
        Path(args.json).write_text(json.dumps(figures, indent=2) + "\n")
    return 0

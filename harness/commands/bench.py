"""`harness bench`: performance benchmark of the coupled solver (Muller bed) and its strong scaling"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from harness.benchmark.scaling import BEDS
from harness.toolchain_env import REPO_ROOT

HELP = "performance benchmark of the coupled solver: parts, DPMFoam and strong scaling"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--json", metavar="FILE", help="write the figures as JSON")
    parser.add_argument("--sim-time", type=float, default=0.05, metavar="S",
                        help="simulated seconds of the coupled, DEM-alone and gas-alone legs (default 0.05)")
    parser.add_argument("--dpmfoam-time", type=float, default=1e-3, metavar="S",
                        help="simulated seconds of the DPMFoam leg (default 0.001: it runs ~6e4 x slower than real time here)")
    parser.add_argument("--ranks", type=_rank_counts, nargs="+", default=[[1, 2]], metavar="N[,N...]",
                        help="MPI rank counts, e.g. 1,2,4,8 (default 1,2): the scaling legs run at each; "
                        "the comparison legs at 1 and 2; counts above the machine's cores run "
                        "oversubscribed, for correctness only")
    parser.add_argument("--beds", nargs="*", default=list(BEDS), choices=list(BEDS), metavar="BED",
                        help=f"beds of the scaling legs (default: {' '.join(BEDS)}; none: no scaling legs)")
    parser.add_argument("--goldschmidt-time", type=float, default=2e-3, metavar="S",
                        help="simulated seconds of the Goldschmidt scaling leg (default 0.002)")
    parser.add_argument("--repeat", type=int, default=1, metavar="K",
                        help="run each scaling leg that has its cores K times; median kept, spread shown (default 1)")
    parser.add_argument("--scaling-only", action="store_true",
                        help="only the scaling legs (no DEM-alone, gas-alone or DPMFoam legs)")
    parser.add_argument("--work", metavar="DIR", default=None,
                        help="where the leg folders are written (kept for inspection; default: a new "
                             ".cache/bench/runs.<pid>.* folder of this process)")


def _private_work_folder() -> Path:
    """A work folder of this process only: two benches at once do not share leg folders."""
    import os
    import tempfile

    root = REPO_ROOT / ".cache" / "bench"
    root.mkdir(parents=True, exist_ok=True)
    return Path(tempfile.mkdtemp(prefix=f"runs.{os.getpid()}.", dir=root))


def _rank_counts(text: str) -> list[int]:
    try:
        counts = [int(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"rank counts are integers separated by commas, not {text!r}") from None
    if not counts or min(counts) < 1:
        raise argparse.ArgumentTypeError(f"rank counts must be at least 1: {text!r}")
    return counts


def _fmt(v: object) -> str:
    return f"{v:.4g}" if isinstance(v, float) else str(v)


def run(args: argparse.Namespace) -> int:
    from harness.benchmark.runner import run_bench
    from harness.benchmark.scaling import format_table

    def log(msg: str) -> None:
        print(msg, file=sys.stderr, flush=True)

    if args.repeat < 1:
        print("harness bench: --repeat must be at least 1", file=sys.stderr)
        return 2
    ranks = tuple(sorted({n for group in args.ranks for n in group}))
    if args.beds and 1 not in ranks:
        ranks = (1,) + ranks  # efficiency and the correctness check are relative to 1 rank
    work = Path(args.work) if args.work else _private_work_folder()
    log(f"[bench] leg folders in {work}")
    figures = run_bench(work, args.sim_time, args.dpmfoam_time, ranks, log,
                        scaling_beds=tuple(args.beds), goldschmidt_time=args.goldschmidt_time,
                        repeat=args.repeat, comparison=not args.scaling_only)
    keys = ["coupled_s_per_s", "dem_alone_s_per_s", "gas_alone_s_per_s", "dpmfoam_s_per_s",
            "coupled_np1_s_per_s", "coupled_np2_s_per_s", "dem_alone_np1_s_per_s", "gas_alone_np1_s_per_s",
            "dpmfoam_np1_s_per_s", "overhead", "overhead_np1", "speedup_vs_dpmfoam", "speedup_vs_dpmfoam_np1",
            "parallel_speedup", "dem_alone_parallel_speedup", "dem_steps", "gas_steps", "dpmfoam_gas_steps",
            "cost_split", "peak_rss_mb", "targets_met", "starved_legs", "bench_wall_s", "load_average_1min"]
    for k in keys:
        if k in figures:
            print(f"{k:28s} {_fmt(figures[k])}")
    if "scaling" in figures:
        for line in format_table(figures["scaling"]):  # type: ignore[arg-type]
            print(line)
    for note in figures["notes"]:  # type: ignore[union-attr]
        print(f"note: {note}")
    if args.json:
        Path(args.json).write_text(json.dumps(figures, indent=2) + "\n")
    return 0

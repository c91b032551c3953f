"""Build run folders (contracts/RUN_FOLDER.md layout, as far as execution reads it)
whose prepare and solve commands run the test-only stand-in solver."""

from __future__ import annotations

import sys
from pathlib import Path

from contracts.run_manifest import RunManifest, write_run_manifest

STANDIN = Path(__file__).resolve().parent / "standin_solver.py"


def make_standin_run(
    campaign: Path,
    case: str,
    run_id: str,
    *,
    end_time: float = 0.4,
    delta_t: float = 0.01,
    write_interval: float = 0.1,
    monitor_intervals: dict[str, float] | None = None,
    step_sleep: float = 0.01,
    solver_args: list[str] | None = None,
    np: int = 1,
    tier: str = "smoke",
    averaging: dict[str, float] | None = None,
) -> Path:
    """Write ``<campaign>/<case>/<run_id>/`` with run.json, system/controlDict and a
    prepare step; the stand-in runs ``end_time / delta_t`` steps. With ``averaging``
    (run.json's protocol: discard, batch_length, n_batches) postproc averages its
    monitors into quantities."""
    run_dir = Path(campaign) / case / run_id
    (run_dir / "system").mkdir(parents=True, exist_ok=True)
    monitor_intervals = monitor_intervals or {"probe": 0.02, "bed": 0.05}
    solve = [sys.executable, str(STANDIN), "--step-sleep", str(step_sleep), *(solver_args or [])]
    run = {
        "schema": 1,
        "case": case,
        "run_id": run_id,
        "tier": tier,
        "np": np,
        "solver": "standinFoam",
        "end_time": end_time,
        "commands": {
            "prepare": [[sys.executable, str(STANDIN), "--prepare"]],
            "solve": [solve],
        },
        "monitors": [
            {"name": name, "type": "gasVolumeFraction", "file": f"monitors/{name}.csv",
             "interval": interval, "x_centres": [0.01, 0.03]}  # the stand-in's two boxes
            for name, interval in monitor_intervals.items()
        ],
        "estimated_cost_s": end_time / delta_t * step_sleep,
        "expected_outputs": [f"monitors/{name}.csv" for name in monitor_intervals] + ["timing.json"],
    }
    if averaging is not None:
        run["averaging"] = averaging
    write_run_manifest(run_dir, RunManifest.model_validate(run))
    (run_dir / "system" / "controlDict").write_text(
        "application standinFoam;\nstartFrom latestTime;\nstartTime 0;\nstopAt endTime;\n"
        f"endTime {end_time};\ndeltaT {delta_t};\nwriteControl adjustableRunTime;\n"
        f"writeInterval {write_interval};\n"
    )
    (run_dir / "0").mkdir(exist_ok=True)
    return run_dir


def expected_sample_times(end_time: float, interval: float) -> list[float]:
    """The sample times a complete run writes: interval, 2 interval, ..., end_time."""
    n = round(end_time / interval)
    return [round(k * interval, 9) for k in range(1, n + 1)]


def monitor_times(csv_path: Path) -> list[float]:
    lines = Path(csv_path).read_text().splitlines()
    assert lines and lines[0].startswith("time,"), f"{csv_path}: no header"
    return [round(float(line.split(",")[0]), 9) for line in lines[1:]]

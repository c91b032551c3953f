"""The Slurm time limit of a run from the cost model (README "Cost model"): the
predicted wall time times a safety factor, never below a floor, rounded up to
whole minutes, so that a run is not killed by its own limit."""

from __future__ import annotations

import math

from contracts.run_manifest import RunManifest
from harness.cost.model import CostCoefficients, Work, predicted_wall_s

# 3, not 1.5: the model assumes ideal scaling (the 2-rank efficiency measured here is
# 0.61: 1.6x) and prices most full release beds from a reduced nightly bed's state,
# which for the one full bed measured (Muller, README "Cost model") under-counted the
# gas steps 1.4-1.6x; 1.6 x 1.6 = 2.6, and 3 covers it.
SAFETY_FACTOR = 3.0
FLOOR_S = 15 * 60.0


def format_time_limit(seconds: float) -> str:
    """Slurm's [D-]HH:MM:SS, rounded up to the minute."""
    minutes = math.ceil(seconds / 60.0)
    days, rest = divmod(minutes, 24 * 60)
    hours, mins = divmod(rest, 60)
    hms = f"{hours:02d}:{mins:02d}:00"
    return f"{days}-{hms}" if days else hms


def time_limit_s(estimate_s: float, safety: float = SAFETY_FACTOR, floor_s: float = FLOOR_S) -> float:
    if safety < 1.0:
        raise ValueError(f"--time-safety {safety:g}: must be at least 1 (a limit below the estimate kills the run)")
    return max(floor_s, safety * estimate_s)


def manifest_estimate_s(manifest: RunManifest, c: CostCoefficients) -> float:
    """A run's wall time on its ranks: priced again with coefficients c from what
    run.json says it steps (estimated_steps, written by `harness generate`), else the
    estimate recorded in it (estimated_wall_s, or estimated_cost_s over its ranks)."""
    ranks = manifest.np
    steps = manifest.estimated_steps
    if steps is not None and manifest.solver and manifest.n_particles is not None and manifest.n_cells is not None:
        w = Work(solver=manifest.solver, np=ranks, n_particles=manifest.n_particles,
                 n_cells=manifest.n_cells, n_dem_steps=float(steps.dem), n_gas_steps=float(steps.gas),
                 contact_pairs=steps.contact_pairs, dem_work_factor=steps.dem_work_factor or 1.0)
        return predicted_wall_s(c, w)
    for value, divisor in ((manifest.estimated_wall_s, 1), (manifest.estimated_cost_s, ranks)):
        if value is not None and value > 0:
            return float(value) / divisor
    raise ValueError(f"run {manifest.case}/{manifest.run_id}: run.json has no cost estimate "
                     "(estimated_steps, estimated_wall_s or estimated_cost_s): give --time HH:MM:SS")

"""Checks 5 and 6 read from monitors/conservation.csv (conservationLog yes) of a
short Muller-like run at dx/d_p = 1.15 with particles touching the walls.

5. Volume: |solid_volume_in_cells - particle_volume| / particle_volume, max over steps.
   Both sides come from the same particle radii, so this proves the bookkeeping of the
   deposition, not its geometry: the shares w_pc of every particle sum to one over the
   cells (satellites outside the box are moved in, not lost) and, in parallel, every
   satellite is deposited once, by one rank. It does not prove that the solid lands in
   the right cells (tests/test_conservation.py checks the eps field of the bed) nor that
   the particle count is right (the test compares particle_volume with count x pi d^3/6).

6. Momentum exchange: the particle impulse of a gas step is summed by the drag fix over
   its DEM substeps, F_p re-evaluated at each substep with the particle's current velocity;
   the gas impulse is evaluated from the drag matrix as assembled into the gas momentum
   equation with the solved velocity, plus model A's pressure exchange as the gas sees it
   on faces (coupling/README.md, "Exchange balance"). The substeps of gas step n + 1 run
   with the exchange the gas assembled in step n, so the check pairs those two, as mean
   forces (impulse / gas step): gap_n = |F_p(n + 1) + F_g(n)| / mean |F_p|. The gap is
   the frozen vs per-substep drag: the gas holds the drag at the particle velocities of
   the coupling, the particles feel it at their current velocity (the gas side alone
   equals the force handed to the particles to 4e-14 on this uniform mesh). Measured on
   this case: 8.4e-4 (max over 40 steps, 1 rank); the tolerance is 5e-3. Flipping the
   sign of KslUp in UEqn.H gives 0.12; scaling the gas' Ksl by 0.9 gives 7.2e-2, the
   particles' K_p by 0.9 7.8e-2 (coupling/README.md, "Exchange balance").
   Reported, not checked: the impulse gap over the run, |sum J_p + sum J_g| / sum |J_p|,
   which also holds the scheme's own imbalance when the gas step changes (the particles
   get F_g(n) over step n + 1, the gas over step n): 1.4e-2 here, mostly from the
   growing first steps.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from harness.verification.liggghts import ContactSpec, ParticleType
from harness.verification.result import CheckResult, compare, not_run
from harness.spec.particle_physics import box_lattice
from harness.verification.verification_case import Box, VerificationCase, write_run_folder
from harness.verification.solver import SolverMissing, read_monitor, run_case

VOLUME = "conservation_volume"
MOMENTUM = "conservation_momentum"
VOLUME_TOL = 1e-9
# measured 8.4e-4 on build_case(); 6x margin, below what a one-sided 10 % drag change gives
MOMENTUM_TOL = 5e-3

AXES = ("x", "y", "z")


def exchange_force_gap(time: np.ndarray, particle_impulse: np.ndarray, gas_impulse: np.ndarray) -> np.ndarray:
    """|F_p(n + 1) + F_g(n)| / mean_n |F_p(n)| for rows n = 1 .. N - 2 of the log, with
    F = impulse / gas step (row 0 is skipped: its step length needs the start time).
    time (N,), impulses (N, 3)."""
    step = np.diff(time)[:, None]
    fp = particle_impulse[1:] / step
    fg = gas_impulse[1:] / step
    scale = float(np.linalg.norm(fp, axis=1).mean())
    return np.asarray(np.linalg.norm(fp[1:] + fg[:-1], axis=1) / scale)


def run_impulse_gap(particle_impulse: np.ndarray, gas_impulse: np.ndarray) -> float:
    """|sum_n (J_p(n + 1) + J_g(n))| / sum_n |J_p(n + 1)| over the whole log."""
    jp, jg = particle_impulse[1:], gas_impulse[:-1]
    return float(np.linalg.norm((jp + jg).sum(axis=0)) / np.linalg.norm(jp, axis=1).sum())


def impulses(log: pd.DataFrame) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """time, particle_impulse (N, 3), gas_impulse (N, 3) of a conservation log."""
    return (log["time"].to_numpy(),
            log[[f"particle_impulse_{a}" for a in AXES]].to_numpy(),
            log[[f"gas_impulse_{a}" for a in AXES]].to_numpy())


def build_case() -> VerificationCase:
    dx = 1.375e-3  # Muller: 44 mm / 32 cells, dx/d_p = 1.15
    box = Box(16 * dx, 32 * dx, 8 * dx, 16, 32, 8)
    p = ParticleType(1.2e-3, 1000.0)
    pos = box_lattice(box.lx, box.lz, p.diameter, 12 * dx, 1.25 * p.diameter, wall_touching=True)
    return VerificationCase(
        box=box, types=[p], contact=ContactSpec.from_collision_time(p, 1e-4, 0.95, 0.95),
        particle_type=np.ones(len(pos), dtype=int), positions=pos,
        inlet_table=[(0.0, 0.6), (10.0, 0.6)], end_time=0.01, max_delta_t=2.5e-4, conservation_log=True,
    )


def check_conservation(workdir: Path) -> list[CheckResult]:
    case = build_case()
    folder = write_run_folder(workdir / "conservation", case, "conservation")
    try:
        run_case(folder, label="conservation")
    except SolverMissing as err:
        return [not_run(VOLUME, 0.0, VOLUME_TOL, "-", str(err), "absolute"),
                not_run(MOMENTUM, 0.0, MOMENTUM_TOL, "-", str(err), "absolute")]
    c = read_monitor(folder, "conservation")
    vol_err = np.abs(c["solid_volume_in_cells"] - c["particle_volume"]) / c["particle_volume"]
    time, jp, jg = impulses(c)
    gap = exchange_force_gap(time, jp, jg)
    n = len(c)
    return [
        compare(VOLUME, float(vol_err.max()), 0.0, VOLUME_TOL, "-", tolerance_kind="absolute",
                detail=f"max over {n} coupling steps, {len(case.positions)} particles, dx/d_p 1.15, wall-touching; "
                "proves sum_c w_pc = 1 and single deposition, not where the solid goes"),
        compare(MOMENTUM, float(gap.max()), 0.0, MOMENTUM_TOL, "-", tolerance_kind="absolute",
                detail=f"max over {gap.size} steps of |F_p(n+1) + F_g(n)| / mean|F_p|: particle force summed per DEM "
                "substep vs the drag matrix and face pressure force assembled in the gas step before (frozen vs "
                f"per-substep drag; measured 8.4e-4); run impulse gap "
                f"{run_impulse_gap(jp, jg):.2e} (not checked: includes gas-step changes)"),
    ]

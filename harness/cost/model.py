"""The cost model of a coupled run, and its fit to measured timing splits.

Pure functions. A run's wall time on `np` ranks is predicted as

    wall = startup + core_s / np
    core_s = n_dem (c_particle N + c_pair P)                   DEM (LIGGGHTS)
           + n_gas C c_gas[solver]                             gas solve (PIMPLE)
           + n_gas (c_cpl_cell C + c_cpl_particle N)           coupling: deposition, drag, exchange

in CPU seconds (what the run costs on an idle machine; a loaded machine stretches
it by its load factor, README "Cost model"), with N particles, P particle-particle contact pairs, C cells, n_dem DEM steps and
n_gas gas steps; ideal scaling over the ranks (the 2-rank Muller validation run
spent about the same core-seconds per cell-step as the 1-rank smoke runs,
README "Cost model"). The coefficients come from `harness calibrate` (the
coupled solver's own timing.json split on this machine) or, without a
calibration, from FALLBACK, the old planning figures.
"""

from __future__ import annotations

import math
import statistics
from dataclasses import dataclass

import numpy as np
from pydantic import BaseModel, ConfigDict, Field
from scipy.optimize import nnls

# OpenFOAM's adjustable time step grows by at most this factor per step
# (setDeltaT.H: min(min(maxDeltaFact, 1 + 0.1 maxDeltaFact), 1.2)).
DELTA_T_GROWTH = 1.2


class CostCoefficients(BaseModel):
    """Core-seconds per unit of work on one machine (README "Cost model")."""

    model_config = ConfigDict(extra="forbid")

    dem_s_per_particle_step: float = Field(ge=0)
    dem_s_per_pair_step: float = Field(ge=0)
    contact_pairs_per_particle: float = Field(ge=0, description="packing estimate used for a run not yet run")
    gas_s_per_cell_step: dict[str, float] = Field(description="per solver (cfdDemFoam, cfdDemRhoFoam)")
    coupling_s_per_cell_step: float = Field(ge=0)
    coupling_s_per_particle_step: float = Field(ge=0)
    startup_s: float = Field(ge=0, description="per solver invocation: start-up, I/O, what the split leaves out")
    courant_velocity_factor: float = Field(gt=0, description="largest interstitial gas speed / superficial inlet speed")

    def gas_coefficient(self, solver: str) -> float:
        """c_gas of this solver; a solver not calibrated gets the largest one measured."""
        if solver in self.gas_s_per_cell_step:
            return self.gas_s_per_cell_step[solver]
        return max(self.gas_s_per_cell_step.values())


# Without a calibration: the planning figures this model replaced (6e-7 s per
# particle-step with coupling included, 2e-6 s per cell-step, no start-up,
# interstitial speed at eps = 0.4), so the fallback gives the estimates it always gave.
FALLBACK = CostCoefficients(
    dem_s_per_particle_step=6.0e-7, dem_s_per_pair_step=0.0, contact_pairs_per_particle=0.0,
    gas_s_per_cell_step={"cfdDemFoam": 2.0e-6, "cfdDemRhoFoam": 2.0e-6},
    coupling_s_per_cell_step=0.0, coupling_s_per_particle_step=0.0, startup_s=0.0,
    courant_velocity_factor=1 / 0.4,
)
FALLBACK_TEXT = ("no cost calibration: fallback planning figures 6e-7 core-s per particle-step (DEM and "
                 "coupling), 2e-6 core-s per cell-step (gas), no start-up (run `harness calibrate`)")


# The largest gas speed grows with the bed's depth: a bed state measured on a shallower
# bed of the same case (a reduced tier's, fewer particles over the same cross-section)
# has a lower velocity factor than the full bed. Scaled by the bubble rise speed,
# u_b = 0.711 sqrt(g D_b) (Davidson & Harrison 1963) with D_b ~ h^0.8 (Darton et al.
# 1977), i.e. (N_run / N_measured)^0.4 at the same cross-section. The exponent is the
# literature's, not fitted to a run here (README "Cost model", "Out of sample").
BUBBLE_SPEED_DEPTH_EXPONENT = 0.4


def scaled_velocity_factor(factor: float, n_measured: int | None, n_run: int) -> float:
    """A bed state's velocity factor carried to a bed of n_run particles (same case and
    cross-section); unchanged for the same bed or when the measured count is unknown."""
    if not n_measured or n_measured == n_run:
        return factor
    return factor * (n_run / n_measured) ** BUBBLE_SPEED_DEPTH_EXPONENT


# A bed state prices any longer run (its bed has developed and stays developed: a nightly
# bed of 0.75-4.5 s prices the 22-62 s release runs) and runs down to this many times
# shorter, not a 0.05 s smoke run whose bed has not yet moved.
BED_STATE_LENGTH_RATIO = 10.0


class BedState(BaseModel):
    """What a finished run measured about its bed, for pricing the next run of the same
    case and condition (`harness calibrate --bed-states-from CAMPAIGN`). The machine
    coefficients cannot know it: a settled or defluidized bed keeps about 2 contact
    pairs per particle, a bubbling one 0.03-0.8, a spout almost none (the nightly beds
    of README "Cost model"); the gas step follows the bed's own interstitial speed; and
    a spout's fast particles rebuild the neighbour lists far more often than the 30 ms
    calibration beds (Link: 2.5-2.9 times the DEM work per particle-step)."""

    model_config = ConfigDict(extra="forbid")

    contact_pairs_per_particle: float = Field(ge=0, description="time mean over the run's restarts")
    courant_velocity_factor: float | None = Field(
        None, gt=0, description="from the run's gas steps (courant_factor); None: maxDeltaT or a jet set the step")
    dem_work_factor: float | None = Field(
        1.0, gt=0, description="the run's DEM seconds over the model's at its steps and pairs, each relative to "
        "its gas and coupling seconds (so the machine's load cancels): neighbour-list rebuilds of fast particles "
        "in a spout, denser neighbour lists in a packed bed; None: not measured (a multi-rank run, whose gas "
        "seconds include waiting for the other ranks), priced as 1")
    end_time: float = Field(gt=0, description="simulated seconds of the measured run")
    n_particles: int | None = Field(None, ge=0, description="the measured bed's particles")
    source: str = Field(description="the run folder it was measured in")


def bed_state_for(states: dict[str, BedState], case: str, run_id: str, condition_id: str,
                  end_time: float, n_particles: int | None = None) -> tuple[str, BedState] | None:
    """The measured bed state that prices a run: the same case and run (any tier), else
    the same case and condition (another seed); of several, one of the same bed (particle
    count) first, then the one whose measured run was closest in length (a 0.05 s smoke
    bed has not fluidized, a 2.75 s nightly one has); none from a run more than
    BED_STATE_LENGTH_RATIO times longer than this one. Keys are "tier/case/run_id".
    A state of another bed (a reduced tier's) is a prior, not a measurement of this bed:
    `harness cases` says so."""
    def matches(key: str, same_condition: bool) -> bool:
        _, k_case, k_run = key.split("/", 2)
        if k_case != case:
            return False
        return k_run == run_id if not same_condition else k_run.rsplit("_seed", 1)[0] == condition_id

    for same_condition in (False, True):
        keys = [k for k in states if matches(k, same_condition)
                and states[k].end_time <= BED_STATE_LENGTH_RATIO * end_time]
        if keys:
            best = min(keys, key=lambda k: (states[k].n_particles != n_particles,
                                            abs(math.log(states[k].end_time / end_time)), k))
            return best, states[best]
    return None


@dataclass(frozen=True)
class Work:
    """What one run steps: the inputs of the model."""

    solver: str
    np: int
    n_particles: int
    n_cells: int
    n_dem_steps: float
    n_gas_steps: float
    contact_pairs: float | None = None  # mean particle-particle pairs; None: packing estimate
    dem_work_factor: float = 1.0  # the bed's DEM work per step over the model's (BedState)


def core_seconds(c: CostCoefficients, w: Work) -> dict[str, float]:
    """The model's core-seconds per phase (dem, gas, coupling)."""
    pairs = w.contact_pairs if w.contact_pairs is not None else c.contact_pairs_per_particle * w.n_particles
    return {
        "dem": w.n_dem_steps * (c.dem_s_per_particle_step * w.n_particles + c.dem_s_per_pair_step * pairs)
        * w.dem_work_factor,
        "gas": w.n_gas_steps * w.n_cells * c.gas_coefficient(w.solver),
        "coupling": w.n_gas_steps * (c.coupling_s_per_cell_step * w.n_cells
                                     + c.coupling_s_per_particle_step * w.n_particles),
    }


def predicted_core_s(c: CostCoefficients, w: Work) -> float:
    return sum(core_seconds(c, w).values()) + c.startup_s * w.np


def predicted_wall_s(c: CostCoefficients, w: Work) -> float:
    """Wall seconds on w.np ranks at ideal scaling, start-up once."""
    return c.startup_s + sum(core_seconds(c, w).values()) / w.np


def gas_steps(end_time: float, dt0: float, dt_limit: float) -> float:
    """Steps of OpenFOAM's adjustable time step from dt0 to end_time when the step
    grows by DELTA_T_GROWTH per step up to dt_limit (then constant)."""
    if dt_limit <= dt0:
        return math.ceil(end_time / dt_limit)
    k = math.ceil(math.log(dt_limit / dt0) / math.log(DELTA_T_GROWTH))
    ramp_time = dt0 * (DELTA_T_GROWTH**k - 1) / (DELTA_T_GROWTH - 1)
    if ramp_time >= end_time:
        return math.ceil(math.log(1 + end_time * (DELTA_T_GROWTH - 1) / dt0) / math.log(DELTA_T_GROWTH))
    return k + math.ceil((end_time - ramp_time) / dt_limit)


def courant_limit(max_courant: float, cell_size: float, velocity: float) -> float:
    """dt with Co = u dt / dx = max_courant."""
    return max_courant * cell_size / max(velocity, 1e-9)


# --- the fit ------------------------------------------------------------------------------


class MeasuredWorkload(BaseModel):
    """One calibration run: what it stepped and its timing.json split."""

    model_config = ConfigDict(extra="forbid")

    name: str
    solver: str
    np: int = Field(ge=1)
    n_particles: int = Field(ge=0)
    n_cells: int = Field(ge=1)
    n_dem_steps: int = Field(ge=1)
    n_gas_steps: int = Field(ge=1)
    contact_pairs: float = Field(ge=0, description="mean of the pairs in contact at the start and at the end")
    dem_s: float = Field(ge=0)
    gas_s: float = Field(ge=0)
    coupling_s: float = Field(ge=0)
    io_s: float = Field(ge=0)
    wall_s: float = Field(gt=0, description="wall time of the run's prepare and solve commands")
    cpu_s: float | None = Field(None, gt=0, description="CPU seconds those processes got; None: not measured")

    @property
    def cpu_share(self) -> float:
        """CPU seconds per rank-second of wall: 1 on an idle machine, less when other
        work took the cores. The split (wall seconds) times this is CPU seconds."""
        if self.cpu_s is None:
            return 1.0
        return min(1.0, self.cpu_s / (self.np * self.wall_s))
    # for the Courant fit
    end_time: float = Field(gt=0)
    first_delta_t: float = Field(gt=0)
    max_delta_t: float = Field(gt=0)
    min_cell_size: float = Field(gt=0)
    inlet_velocity: float = Field(ge=0)
    jet_velocity: float = Field(0.0, ge=0)
    max_courant: float = Field(gt=0)

    def work(self) -> Work:
        return Work(self.solver, self.np, self.n_particles, self.n_cells, self.n_dem_steps,
                    self.n_gas_steps, self.contact_pairs)


def _nonnegative_fit(rows: list[list[float]], target: list[float]) -> list[float]:
    """Least squares with coefficients >= 0, each row scaled by its target so every
    workload weighs by its relative error, not by its size."""
    a = np.array(rows, dtype=float)
    b = np.array(target, dtype=float)
    w = 1.0 / np.maximum(b, 1e-12)
    return [float(x) for x in nnls(a * w[:, None], b * w)[0]]


def courant_factor(m: MeasuredWorkload) -> float | None:
    """The velocity factor f (u = f U_inlet) that reproduces the measured gas steps,
    or None when the run was held by maxDeltaT or has a jet (then the steps say
    nothing of the bed's gas speed)."""
    return velocity_factor(m.n_gas_steps, m.end_time, m.first_delta_t, m.max_delta_t, m.min_cell_size,
                           m.inlet_velocity, m.jet_velocity, m.max_courant)


def velocity_factor(n_gas_steps: float, end_time: float, first_delta_t: float, max_delta_t: float,
                    min_cell_size: float, inlet_velocity: float, jet_velocity: float, max_courant: float) -> float | None:
    """courant_factor of a run given by its numbers."""
    if jet_velocity > 0 or inlet_velocity <= 0:
        return None  # a jet sets the step (or there is no inlet speed to scale)
    lo, hi = 1e-6, max_delta_t
    if gas_steps(end_time, first_delta_t, hi) >= n_gas_steps:
        return None
    for _ in range(80):  # bisection: gas_steps decreases with dt_limit
        mid = math.sqrt(lo * hi)
        if gas_steps(end_time, first_delta_t, mid) > n_gas_steps:
            lo = mid
        else:
            hi = mid
    return max_courant * min_cell_size / hi / inlet_velocity


def fit(workloads: list[MeasuredWorkload]) -> CostCoefficients:
    """Coefficients from calibration runs (core-seconds = timing split x ranks)."""
    if len(workloads) < 2:
        raise ValueError("the fit needs at least two workloads (DEM per particle and per pair)")
    # Core-seconds of CPU: the wall split x ranks x the CPU share the run got, so a
    # workload slowed by other work on the machine does not inflate the coefficients.
    dem = _nonnegative_fit([[m.n_dem_steps * m.n_particles, m.n_dem_steps * m.contact_pairs] for m in workloads],
                           [m.dem_s * m.np * m.cpu_share for m in workloads])
    cpl = _nonnegative_fit([[m.n_gas_steps * m.n_cells, m.n_gas_steps * m.n_particles] for m in workloads],
                           [m.coupling_s * m.np * m.cpu_share for m in workloads])
    gas: dict[str, float] = {}
    for solver in sorted({m.solver for m in workloads}):
        mine = [m for m in workloads if m.solver == solver]
        gas[solver] = (sum(m.gas_s * m.np * m.cpu_share for m in mine)
                       / sum(m.n_gas_steps * m.n_cells for m in mine))
    startup = statistics.median(max(0.0, m.wall_s - (m.dem_s + m.gas_s + m.coupling_s)) * m.cpu_share
                                for m in workloads)
    factors = [f for m in workloads if (f := courant_factor(m)) is not None]
    return CostCoefficients(
        dem_s_per_particle_step=dem[0], dem_s_per_pair_step=dem[1],
        # packing estimate for a run not yet run: the calibration beds' pairs per particle
        contact_pairs_per_particle=sum(m.contact_pairs for m in workloads) / max(1, sum(m.n_particles for m in workloads)),
        gas_s_per_cell_step=gas, coupling_s_per_cell_step=cpl[0], coupling_s_per_particle_step=cpl[1],
        startup_s=startup,
        courant_velocity_factor=statistics.median(factors) if factors else FALLBACK.courant_velocity_factor,
    )

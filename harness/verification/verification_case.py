"""Verification beds and their run folders (layout: contracts/RUN_FOLDER.md).

A verification case is a box, a uniform inlet (velocity table), particles given as
arrays, optionally frozen, monitors and OpenFOAM function objects (pressure probes,
patch averages) for the pressure readings, and for the thermal checks an ideal gas.
It is turned into the run-folder builder's options (harness/run_folder/options.py)
and written by the same builder as the validation runs.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from harness.run_folder.builder import build_run_folder
from harness.run_folder.options import (BoxMesh, DemOptions, GasOptions, MonitorOption, RunFolderOptions,
                                        SolverTolerances, ThermalOptions, TimeControl)
from contracts.run_manifest import RUN_SCHEMA, Commands, ParticleTypeEntry, RunManifest
from harness.spec.seeding import Bed
from harness.verification.liggghts import ContactSpec, ParticleType, contact_matrices

@dataclass(frozen=True)
class Box:
    lx: float
    ly: float
    lz: float
    nx: int
    ny: int
    nz: int

    @property
    def cell_volume(self) -> float:
        return self.lx * self.ly * self.lz / (self.nx * self.ny * self.nz)


@dataclass
class VerificationCase:
    box: Box
    types: list[ParticleType]
    contact: ContactSpec
    particle_type: np.ndarray  # (N,) ints from 1
    positions: np.ndarray  # (N, 3) m
    inlet_table: list[tuple[float, float]]  # (time, superficial velocity)
    end_time: float
    tau_coll: float = 1e-4
    rho_gas: float = 1.2
    mu_gas: float = 1.8e-5
    frozen: bool = False
    gas_slip_walls: bool = False
    conservation_log: bool = False
    max_delta_t: float = 5e-4
    write_interval: float | None = None
    decomposition: tuple[int, int, int] = (1, 1, 1)
    monitors: dict[str, dict[str, object]] = field(default_factory=dict)
    function_objects: str = ""
    # Linear-solver tolerance; decomposition check: tight, so that 1 and 2 ranks
    # differ by round-off rather than by solver tolerance.
    solver_tolerance: float = 1e-8
    p_rel_tol: float = 0.01
    # The cases' drag law; a check of one branch (Ergun) selects GidaspowSharp
    drag_model: str = "GidaspowBlended"
    transported_tolerance: float | None = None  # None: solver_tolerance, as for p
    transported_solver: str = "smoothSolver"
    # ideal-gas bed (cfdDemRhoFoam, harness/verification/thermal.py); adiabatic walls
    thermal: ThermalOptions | None = None
    closed: bool = False  # all faces walls: no inlet or outlet flow

    @property
    def solver(self) -> str:
        return "cfdDemFoam" if self.thermal is None else "cfdDemRhoFoam"

    @property
    def dem_time_step(self) -> float:
        return self.tau_coll / 32.0

    @property
    def n_ranks(self) -> int:
        px, py, pz = self.decomposition
        return px * py * pz


def _monitor(name: str, spec: dict[str, object]) -> MonitorOption:
    boxes = tuple((tuple(lo), tuple(hi)) for lo, hi in spec.get("boxes", ()))  # type: ignore[attr-defined]
    extra = set(spec) - {"type", "interval", "boxes", "field"}
    if extra:
        raise ValueError(f"monitor {name}: unknown keys {sorted(extra)}")
    return MonitorOption(name, str(spec["type"]), float(spec["interval"]), boxes,  # type: ignore[arg-type]
                         None if spec.get("field") is None else str(spec["field"]))


def solve_command(case: VerificationCase) -> list[str]:
    n = case.n_ranks
    return [case.solver] if n == 1 else ["mpirun", "-np", str(n), case.solver, "-parallel"]


def run_folder_options(case: VerificationCase, case_name: str) -> RunFolderOptions:
    """The run-folder builder's options for a verification bed."""
    b = case.box
    write_interval = case.write_interval or case.end_time
    kn, gamma_n, cof = contact_matrices(case.types, case.contact)
    types = np.asarray(case.particle_type, dtype=int)
    bed = Bed(positions=np.asarray(case.positions, dtype=float),
              diameters=np.array([case.types[t - 1].diameter for t in types], dtype=float),
              densities=np.array([case.types[t - 1].density for t in types], dtype=float),
              types=types)
    prepare = [["blockMesh"]] + ([["decomposePar", "-force"]] if case.n_ranks > 1 else [])
    thermal = case.thermal is not None
    manifest = RunManifest(
        schema=RUN_SCHEMA,
        case=f"verify_{case_name}",
        run_id=case_name,
        tier="verification",
        np=case.n_ranks,
        solver=case.solver,
        end_time=case.end_time,
        commands=Commands(prepare=prepare, solve=[solve_command(case)]),
        particle_types=[
            ParticleTypeEntry(type=i + 1, diameter=t.diameter, density=t.density,
                              count=int(np.sum(types == i + 1)))
            for i, t in enumerate(case.types)
        ],
        expected_outputs=(["monitors/thermal.csv"] if thermal else []) + ["timing.json"],
    )
    return RunFolderOptions(
        solver=case.solver,
        mesh=BoxMesh(((0.0, b.lx, b.nx),), ((0.0, b.lz, b.nz),), b.ly, b.ny),
        # finer output than the validation runs: the checks read the written fields
        time=TimeControl(end_time=case.end_time, max_delta_t=case.max_delta_t,
                         first_delta_t=min(case.max_delta_t, 32 * case.dem_time_step),
                         write_interval=write_interval, write_precision=12, time_precision=8),
        gas=GasOptions(density=case.rho_gas, viscosity=case.mu_gas, drag_model=case.drag_model,
                       inlet=tuple(case.inlet_table), slip_walls=case.gas_slip_walls, closed=case.closed,
                       adiabatic_walls=thermal, thermal=case.thermal),
        dem=DemOptions(bed=bed, n_types=len(case.types), dem_timestep=case.dem_time_step, k_n=kn,
                       gamma_n=gamma_n, friction=cof,
                       # half the largest diameter, as these beds have always had: the
                       # checks' reference numbers were taken with it (lists are rebuilt
                       # on demand either way, neigh_modify delay 0)
                       neighbour_skin=0.5 * max(t.diameter for t in case.types),
                       frozen=case.frozen, title=f"verification case {case_name}: written by harness verify"),
        manifest=manifest,
        decomposition=case.decomposition,
        tolerances=SolverTolerances(pressure=case.solver_tolerance, pressure_rel=case.p_rel_tol,
                                    transported=(case.solver_tolerance if case.transported_tolerance is None
                                                 else case.transported_tolerance),
                                    transported_solver=case.transported_solver, pressure_reference=True),
        monitors=tuple(_monitor(n, m) for n, m in case.monitors.items()),
        conservation_log=case.conservation_log,
        function_objects=case.function_objects,
    )


def write_run_folder(folder: Path, case: VerificationCase, case_name: str) -> Path:
    """Write a fresh verification run folder with the run-folder builder (left-over
    time directories would make the solver resume)."""
    return build_run_folder(folder, run_folder_options(case, case_name))


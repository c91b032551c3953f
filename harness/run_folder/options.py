"""What goes into a run folder, said explicitly (contracts/RUN_FOLDER.md): the options of
the one run-folder builder (harness/run_folder/builder.py).

Every writer of run folders (``harness generate``, the verification checks, the
bench, the solver test fixture) fills these in and hands them to the builder; no
folder is patched after it is written. The options hold values, not case specs, so
that a verification bed (particles given as arrays) and a validation case (resolved
from its spec) are written by the same code.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from contracts.run_manifest import RunManifest
from harness.spec.coupling_models import SOLVERS
from harness.spec.seeding import Bed

# OpenFOAM's own solvers of the bench comparison legs (the coupled ones: coupling_models.SOLVERS)
OPENFOAM_SOLVERS = ("pimpleFoam", "DPMFoam")

Segment = tuple[float, float, int]  # (from, to, cells) of one blockMesh block along x or z
Schedule = tuple[tuple[float, float], ...]  # (time s, superficial velocity m/s) points


@dataclass(frozen=True)
class BoxMesh:
    """The bed box [0, Lx] x [0, height] x [0, Lz], split into blocks along x and z."""

    x_segments: tuple[Segment, ...]
    z_segments: tuple[Segment, ...]
    height: float
    y_cells: int
    # (x0, z0) of the bottom face block that is the patch `jet` (else all is `inlet`)
    jet_corner: tuple[float, float] | None = None
    # shift in x of the top face (m): a sheared mesh that is not a box grid (a test of
    # the solver's cell locator off the box-grid path)
    top_shear: float = 0.0

    @property
    def lengths(self) -> tuple[float, float, float]:
        return self.x_segments[-1][1], self.height, self.z_segments[-1][1]


@dataclass(frozen=True)
class TimeControl:
    """system/controlDict: the gas step adapts (maxCo 0.9) up to max_delta_t."""

    end_time: float
    max_delta_t: float
    first_delta_t: float
    write_interval: float  # also the DEM dump and restart cadence (dumpInterval)
    write_precision: int = 10
    time_precision: int = 10
    adjust_time_step: bool = True  # False: the fixed step first_delta_t (gas-alone bench leg)


@dataclass(frozen=True)
class SolverTolerances:
    """system/fvSolution: GAMG for p, a smoother (or PBiCGStab) for the transported fields."""

    pressure: float = 1e-7
    pressure_rel: float = 0.01
    transported: float = 1e-8
    # "smoothSolver" (symGaussSeidel) or "PBiCGStab" (DILU): the conservation checks
    # measure to 1e-8..1e-6 and need the Krylov solver at a tight tolerance
    transported_solver: str = "smoothSolver"
    # pRefCell / pRefValue in PIMPLE: needed when no boundary fixes the pressure level
    pressure_reference: bool = False


@dataclass(frozen=True)
class MonitorOption:
    """One monitor of constant/couplingProperties (contracts/RUN_FOLDER.md)."""

    name: str
    type: str
    interval: float
    boxes: tuple[tuple[tuple[float, float, float], tuple[float, float, float]], ...] = ()
    field: str | None = None


@dataclass(frozen=True)
class SpeciesField:
    """0/<name>: initial mass fraction, inlet value or ramp table ((t, Y), ...)."""

    name: str
    initial: float
    inlet_ramp: tuple[tuple[float, float], ...] | None = None  # None: fixedValue = initial


@dataclass(frozen=True)
class ThermalOptions:
    """Ideal-gas run (cfdDemRhoFoam, contracts/RUN_FOLDER.md "Ideal-gas runs").

    ``transport`` is the `thermal` sub-dictionary of transportProperties and
    ``species_dictionary`` the `species` one, key by key as the solver reads them
    (nested dicts are sub-dictionaries)."""

    transport: dict[str, Any]
    gas_species: tuple[tuple[str, float, float], ...]  # (name, molar mass kg/mol, c_p J/kg/K)
    outlet_pressure: float  # Pa, absolute: 0/p
    inlet_temperature: float
    initial_temperature: float
    wall_temperature: float
    particle_temperature: float  # initial, in.liggghts fix temperature
    log_interval: float  # thermalLogInterval (s); 0: every coupling step
    species_dictionary: dict[str, Any] | None = None
    species_fields: tuple[SpeciesField, ...] = ()
    adsorption: bool = False  # in.liggghts fix loading (per-particle CO2 loading)


@dataclass(frozen=True)
class GasOptions:
    """constant/transportProperties, constant/couplingProperties and 0/U, 0/p."""

    density: float  # kg/m3 (reference density of an ideal gas: at p_out, T_in)
    viscosity: float  # Pa s
    drag_model: str
    inlet: Schedule
    jet: Schedule | None = None
    slip_walls: bool = False  # slip instead of no-slip gas walls (no wall shear)
    closed: bool = False  # all six faces walls: no inlet or outlet flow (thermal checks)
    adiabatic_walls: bool = False  # 0/T and species zeroGradient on the walls, not T_wall
    # OpenFOAM's own incompressible solver (pimpleFoam: the bench's gas-alone leg): 0/p in
    # m2/s2 (p / rho), transportProperties with nu = mu / rho, a laminar turbulenceProperties
    kinematic_units: bool = False
    thermal: ThermalOptions | None = None


@dataclass(frozen=True)
class DemAloneScript:
    """in.<name>: LIGGGHTS alone on the folder's own setup (the bench's DEM-alone leg,
    the settling of the bench bed): the variables the coupled solver would pass (the
    processor grid of the decomposition, a fresh start), in.liggghts, then ``commands``."""

    name: str
    commands: tuple[str, ...]


@dataclass(frozen=True)
class DemOptions:
    """in.liggghts and particles.data (contact lines: harness/spec/contact_lines.py)."""

    bed: Bed
    n_types: int  # particle types 1..T (the wall is T + 1)
    dem_timestep: float
    k_n: np.ndarray  # (T+1) x (T+1), N/m
    gamma_n: np.ndarray  # relative normal damping eta_n / m_eff, 1/s
    friction: np.ndarray
    neighbour_skin: float  # m
    frozen: bool = False  # no time integration: a fixed bed
    title: str = ""  # first comment line of in.liggghts
    alone_scripts: tuple[DemAloneScript, ...] = ()


@dataclass(frozen=True)
class KinematicCloudOptions:
    """OpenFOAM's DPMFoam particles (the bench's DPMFoam leg): constant/kinematicCloudProperties
    and kinematicCloudPositions, one particle per parcel of one size, pairSpringSliderDashpot
    contacts with b = 1 (what the values mean and how they match the LIGGGHTS contact:
    harness/benchmark/dpmfoam.py)."""

    positions: np.ndarray  # (N, 3) m
    diameter: float
    density: float
    restitution: float  # e of the rebound patches
    friction: float
    youngs_modulus: float
    poissons_ratio: float
    wall_youngs_modulus: float
    wall_poissons_ratio: float
    alpha: float  # dashpot coefficients, pair and wall
    wall_alpha: float
    collision_resolution_steps: float


@dataclass(frozen=True)
class RunFolderOptions:
    """Everything the builder writes: system/, constant/, 0/, in.liggghts, particles.data, run.json.

    The bench's comparison legs run OpenFOAM's own solvers in folders of the same bed:
    pimpleFoam (gas alone: ``dem`` None, ``gas.kinematic_units``) and DPMFoam (``cloud``
    set, ``dem`` None); neither has a run.json (``manifest`` None): the harness runs them
    itself, not through a manifest."""

    solver: str  # controlDict application: cfdDemFoam, cfdDemRhoFoam; pimpleFoam or DPMFoam (bench)
    mesh: BoxMesh
    time: TimeControl
    gas: GasOptions
    dem: DemOptions | None  # None: no in.liggghts, particles.data, couplingProperties, monitors/, dem/
    manifest: RunManifest | None  # None: no run.json
    decomposition: tuple[int, int, int] = (1, 1, 1)
    tolerances: SolverTolerances = field(default_factory=SolverTolerances)
    monitors: tuple[MonitorOption, ...] = ()
    conservation_log: bool = False  # monitors/conservation.csv every coupling step
    function_objects: str = ""  # entries of controlDict's functions { } (probes, patch averages)
    cloud: KinematicCloudOptions | None = None  # DPMFoam's particles and its own gas files

    def __post_init__(self) -> None:
        if self.solver not in SOLVERS + OPENFOAM_SOLVERS:
            raise ValueError(f"solver {self.solver}: not one of {', '.join(SOLVERS + OPENFOAM_SOLVERS)}")
        if self.solver in SOLVERS and (self.dem is None or self.manifest is None):
            raise ValueError(f"{self.solver} needs the DEM part and the run.json manifest")
        if (self.cloud is not None) != (self.solver == "DPMFoam"):
            raise ValueError("cloud options are DPMFoam's, and DPMFoam needs them")

    @property
    def n_ranks(self) -> int:
        px, py, pz = self.decomposition
        return px * py * pz

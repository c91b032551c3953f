"""Case specs: pydantic models of `cases/<case>/spec.yaml`, unit parsing, validation.

Every dimensional value in a spec is a string with its unit (``"1.2 mm"``); it is
parsed to SI here, and a unit of the wrong kind (``"1.2 kg"`` for a diameter) or a
bare number where a unit is needed is an error. Dimensionless values are numbers.
Models forbid unknown keys, so a misspelt key is an error too. Any problem is raised
as :class:`SpecError` naming the file, the dotted key and the reason, before anything
is written.
"""

from __future__ import annotations

import hashlib
import math
import os
import re
from pathlib import Path
from typing import Annotated, Any, Literal

import yaml
from pydantic import AfterValidator, BaseModel, BeforeValidator, ConfigDict, Field, ValidationError, field_validator, model_validator

from contracts.monitor_types import BOX_ROW_MONITORS, FIELD_MONITORS, MONITOR_TYPES
from contracts.names import name_problem
from harness.spec.coupling_models import ADSORPTION_MODELS, DRAG_MODELS, HEAT_TRANSFER_MODELS, SOLVERS

REPO_ROOT = Path(__file__).resolve().parents[2]
CASES_DIR = REPO_ROOT / "cases"


class SpecError(Exception):
    """A spec that cannot be used: which file, which key (dotted path), why."""

    def __init__(self, file: Path | str, key: str, reason: str) -> None:
        self.file = str(file)
        self.key = key
        self.reason = reason
        super().__init__(f"{self.file}: {key}: {reason}")


# --- units ------------------------------------------------------------------------

# unit text -> (dimension, factor to SI)
_UNITS: dict[str, tuple[str, float]] = {
    "m": ("length", 1.0), "cm": ("length", 1e-2), "mm": ("length", 1e-3), "um": ("length", 1e-6),
    "kg": ("mass", 1.0), "g": ("mass", 1e-3),
    "s": ("time", 1.0), "ms": ("time", 1e-3),
    "m/s": ("velocity", 1.0), "mm/s": ("velocity", 1e-3),
    "kg/m3": ("density", 1.0), "kg/m^3": ("density", 1.0), "g/cm3": ("density", 1e3),
    "Pa s": ("viscosity", 1.0), "Pa-s": ("viscosity", 1.0), "Pa.s": ("viscosity", 1.0),
    "kg/m/s": ("viscosity", 1.0),
    "N/m": ("stiffness", 1.0),
    "K": ("temperature", 1.0),
    "J/kg/K": ("specific_heat", 1.0), "J/kg-K": ("specific_heat", 1.0),
    "W/m/K": ("conductivity", 1.0), "W/m-K": ("conductivity", 1.0),
    "kg/mol": ("molar_mass", 1.0), "g/mol": ("molar_mass", 1e-3),
    "m2/s": ("diffusivity", 1.0), "m^2/s": ("diffusivity", 1.0),
    "J/mol": ("molar_energy", 1.0), "kJ/mol": ("molar_energy", 1e3),
    "J/kg": ("specific_energy", 1.0),
    "Pa": ("pressure", 1.0), "kPa": ("pressure", 1e3),
    "Hz": ("frequency", 1.0),
    "1/s": ("rate", 1.0),
}
_EXAMPLE = {"length": "1.2 mm", "mass": "75 g", "time": "0.5 s", "velocity": "0.6 m/s",
            "density": "1000 kg/m3", "viscosity": "1.8e-5 Pa s", "stiffness": "440 N/m",
            "temperature": "293.15 K", "specific_heat": "840 J/kg/K",
            "conductivity": "0.0254 W/m/K", "molar_mass": "0.028013 kg/mol",
            "diffusivity": "1.6e-5 m2/s", "molar_energy": "-30 kJ/mol",
            "specific_energy": "-6.82e5 J/kg", "pressure": "101325 Pa",
            "frequency": "100 Hz", "rate": "1.5e-5 1/s"}
_QUANTITY = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(.*?)\s*$")


def parse_quantity(value: Any, dimension: str) -> float:
    """``"1.2 mm"`` -> 0.0012 for dimension "length"; raises ValueError otherwise."""
    if isinstance(value, bool) or not isinstance(value, str):
        raise ValueError(
            f"needs a unit: write a {dimension} like '{_EXAMPLE[dimension]}', got {value!r}"
        )
    m = _QUANTITY.match(value)
    if not m:
        raise ValueError(f"not a quantity: {value!r} (expected e.g. '{_EXAMPLE[dimension]}')")
    number, unit = float(m.group(1)), m.group(2)
    if unit not in _UNITS:
        raise ValueError(f"unknown unit {unit!r} in {value!r}")
    dim, factor = _UNITS[unit]
    if dim != dimension:
        raise ValueError(f"wrong unit: {value!r} is a {dim}, expected a {dimension}")
    return float(f"{number * factor:.15g}")  # 2.49 mm -> 0.00249, not 0.0024900000000000005


def _q(dimension: str) -> BeforeValidator:
    return BeforeValidator(lambda v: parse_quantity(v, dimension))


Length = Annotated[float, _q("length")]
PositiveLength = Annotated[float, _q("length"), Field(gt=0)]
Mass = Annotated[float, _q("mass"), Field(gt=0)]
Time = Annotated[float, _q("time"), Field(ge=0)]
PositiveTime = Annotated[float, _q("time"), Field(gt=0)]
Velocity = Annotated[float, _q("velocity")]
Density = Annotated[float, _q("density"), Field(gt=0)]
Viscosity = Annotated[float, _q("viscosity"), Field(gt=0)]
Temperature = Annotated[float, _q("temperature"), Field(gt=0)]
SpecificHeat = Annotated[float, _q("specific_heat"), Field(gt=0)]
Conductivity = Annotated[float, _q("conductivity"), Field(gt=0)]
MolarMass = Annotated[float, _q("molar_mass"), Field(gt=0)]
Diffusivity = Annotated[float, _q("diffusivity"), Field(gt=0)]
MolarEnergy = Annotated[float, _q("molar_energy")]
SpecificEnergy = Annotated[float, _q("specific_energy")]
Pressure = Annotated[float, _q("pressure"), Field(gt=0)]
Rate = Annotated[float, _q("rate"), Field(gt=0)]
Fraction = Annotated[float, Field(gt=0, le=1)]


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


def _name(value: str) -> str:
    """A value that becomes one path component (contracts/names.py): not '.', '..',
    empty, absolute, nor holding a separator."""
    problem = name_problem(value)
    if problem is not None:
        raise ValueError(problem)
    return value


# A case, run or monitor id that names a folder or file.
PathName = Annotated[str, AfterValidator(_name)]


# --- the spec ---------------------------------------------------------------------


class Geometry(_Model):
    """The bed box [0, Lx] x [0, Ly] x [0, Lz], y up."""

    Lx: PositiveLength
    Ly: PositiveLength
    Lz: PositiveLength


class Mesh(_Model):
    cells: tuple[Annotated[int, Field(gt=0)], Annotated[int, Field(gt=0)], Annotated[int, Field(gt=0)]]
    report_cell_size: PositiveLength  # the report's cubic dx (its eq. 1 and monitor rules)


class Thermal(_Model):
    """Ideal-gas heat transfer parameters (Patil, Li-Janssen)."""

    gas_molar_mass: MolarMass
    gas_heat_capacity: SpecificHeat | Literal["mixture"]
    gas_conductivity: Conductivity
    outlet_pressure: Pressure
    inlet_temperature: Temperature
    gas_initial_temperature: Temperature
    wall_temperature: Temperature
    particle_initial_temperature: Temperature
    particle_heat_capacity: SpecificHeat
    heat_transfer_model: Literal[HEAT_TRANSFER_MODELS]


class Adsorption(_Model):
    """Li-Janssen fractional-order adsorption, report eqs. 7-9."""

    model: Literal[ADSORPTION_MODELS] = "fractionalOrder"
    pre_exponential: Rate
    activation_energy: MolarEnergy
    order: Annotated[float, Field(gt=0)]
    equilibrium_coefficient: Annotated[float, Field(gt=0)]
    equilibrium_exponent: Annotated[float, Field(gt=0)]
    heat_of_adsorption: MolarEnergy
    heat_of_adsorption_per_mass: SpecificEnergy
    equilibrium_table: list[tuple[Fraction, Annotated[float, Field(gt=0)]]]  # (Y_CO2, q_e g/g), Table 6


class Species(_Model):
    """N2/CO2 gas with CO2 fed after a linear ramp (Li-Janssen)."""

    molar_masses: dict[str, MolarMass]
    heat_capacities: dict[str, SpecificHeat] | None = None  # per species (gas_heat_capacity: mixture)
    diffusivity: Diffusivity
    carrier: str
    feed: str
    feed_ramp_start: Time
    feed_ramp_duration: PositiveTime
    initial_state_time: Time
    adsorption: Adsorption

    @model_validator(mode="after")
    def _known_species(self) -> Species:
        for role in ("carrier", "feed"):
            if getattr(self, role) not in self.molar_masses:
                raise ValueError(f"{role} {getattr(self, role)!r} has no entry in molar_masses")
        for name in self.heat_capacities or {}:
            if name not in self.molar_masses:
                raise ValueError(f"heat_capacities: species {name!r} has no entry in molar_masses")
        return self


class Gas(_Model):
    density: Density | None = None  # incompressible cases; ideal gas: from p, W, T
    viscosity: Viscosity
    model: Literal["incompressible", "idealGas"]
    drag_model: Literal[DRAG_MODELS]  # harness/spec/coupling_models.py
    thermal: Thermal | None = None
    species: Species | None = None

    @model_validator(mode="after")
    def _thermal_for_ideal_gas(self) -> Gas:
        if self.model == "idealGas" and self.thermal is None:
            raise ValueError("an idealGas case needs a thermal section")
        if self.model == "incompressible" and self.density is None:
            raise ValueError("an incompressible case needs density")
        if self.thermal is not None and self.thermal.gas_heat_capacity == "mixture":
            missing = [] if self.species is None else [n for n in self.species.molar_masses if n not in (self.species.heat_capacities or {})]
            if self.species is None or missing:
                raise ValueError(f"gas_heat_capacity: mixture needs species.heat_capacities for every species (missing: {missing or 'species section'})")
        return self


class ParticleType(_Model):
    name: str
    diameter: PositiveLength
    density: Density


WallOrType = int | Literal["wall"]


class ContactPair(_Model):
    types: tuple[WallOrType, WallOrType]
    restitution: Fraction
    friction: Annotated[float, Field(ge=0)]


class Contact(_Model):
    """Linear spring-dashpot, Coulomb friction, no tangential history (report ch. 2)."""

    collision_time: PositiveTime
    reference_pair: tuple[int, int]  # k_n is set so this pair has collision_time (eq. 2)
    # the report's k_t / k_n and eta_t / eta_n: kept for the record, unused by the
    # Coulomb sliding law (harness/spec/contact_lines.py) and not written to in.liggghts
    tangential_stiffness_ratio: Annotated[float, Field(gt=0)]  # k_t / k_n
    tangential_damping_ratio: Annotated[float, Field(ge=0)]  # eta_t / eta_n
    dem_substeps: Annotated[int, Field(gt=0)]  # dt_DEM = collision_time / dem_substeps
    pairs: list[ContactPair]


class Jet(_Model):
    """A rectangular inlet patch of its own, centred at (x_centre, z_centre)."""

    width: PositiveLength  # along x
    depth: PositiveLength  # along z
    x_centre: Length
    z_centre: Length
    velocity: Literal["condition", "zero"]  # the run's U_jet (flux-preserving) or no inflow
    reported_width: PositiveLength | None = None  # experiment's jet width (flux preservation)


class Inlet(_Model):
    """Superficial inlet velocity: ramp through the points, ending at the run's value."""

    ramp: list[tuple[Time, Velocity]] = []
    velocity: Literal["U_in", "U_bg_over_active_area"]
    jet: Jet | None = None

    @field_validator("ramp")
    @classmethod
    def _times_increase(cls, ramp: list[tuple[float, float]]) -> list[tuple[float, float]]:
        # The solver interpolates the table in time (seriesInterpolate); a time
        # that does not increase makes the velocity at that time ambiguous.
        for k in range(1, len(ramp)):
            if not ramp[k][0] > ramp[k - 1][0]:
                raise ValueError(f"times must increase: point {k} ({ramp[k][0]:g} s) is not after "
                                 f"point {k - 1} ({ramp[k - 1][0]:g} s)")
        return ramp


class LatticeBed(_Model):
    """Particles on sub-cell centres of the report's cubic mesh (per_cell = 1 or 8),
    sites where the sphere lies strictly inside the bed and below `height`.

    With `count` (the report's model count) the sites are filled layer by layer from
    the bottom and the filling stops at `count`: full layers, then one partly filled
    layer whose sites are spread evenly over it (harness/spec/particle_physics.py). Without it every
    site is kept. A tier that reduces the bed (width, depth or height) keeps every
    site of its reduced bed."""

    kind: Literal["lattice"]
    per_cell: Literal[1, 8]
    height: PositiveLength
    # where the report's mesh started relative to the bed (its cut-cell layout)
    origin: tuple[Length, Length, Length] = (0.0, 0.0, 0.0)
    type: int = 1
    count: Annotated[int, Field(ge=1)] | None = None


class RandomBed(_Model):
    """Random sequential placement in the whole domain, largest type first (Goldschmidt).
    Counts from report eqs. 5-6 with the run's X_small.

    `settling_time`: the particles fall and settle into a packed bed first; results are
    reported on an axis with t = 0 at this time (Goldschmidt ch. 5: "the first 2 s of
    simulation time is disregarded"). A tier that ends before it keeps the raw time."""

    kind: Literal["random"]
    static_height: PositiveLength  # h in eq. 5
    packing_fraction: Fraction  # phi_0 in eq. 5
    settling_time: Time = 0.0


InitialBed = Annotated[LatticeBed | RandomBed, Field(discriminator="kind")]


class Monitor(_Model):
    name: Annotated[str, Field(pattern=r"^[A-Za-z][A-Za-z0-9_.]*$")]
    type: Literal[MONITOR_TYPES]  # contracts/monitor_types.py
    quantity: str
    interval: PositiveTime
    # box rows (gasVolumeFraction, particleVelocity): boxes tiling the width
    elevation: Length | None = None  # centre height of the row
    box_width: PositiveLength | None = None
    box_height: PositiveLength | None = None
    z_range: tuple[Length, Length] | None = None  # default: the full depth
    field: str | None = None  # particleScalarMean

    @model_validator(mode="after")
    def _keys_for_type(self) -> Monitor:
        boxed = self.type in BOX_ROW_MONITORS
        for key in ("elevation", "box_width", "box_height"):
            if boxed and getattr(self, key) is None:
                raise ValueError(f"a {self.type} monitor needs {key}")
        if self.type in FIELD_MONITORS and not self.field:
            raise ValueError("a particleScalarMean monitor needs field")
        return self


class Averaging(_Model):
    """Non-overlapping batch means after a discarded start-up (report ch. 2)."""

    method: Literal["nobm", "replicates", "curve"] = "nobm"
    discard: Time
    batch_length: PositiveTime
    n_batches: Annotated[int, Field(ge=1)]


class Conditions(_Model):
    U_in: Velocity | None = None
    U_jet: Velocity | None = None  # the experiment's jet velocity
    U_bg: Velocity | None = None  # Patil background velocity over the whole cross-section
    bed_mass: Mass | None = None
    bed_height: PositiveLength | None = None
    X_small: Annotated[float, Field(gt=0, lt=1)] | None = None
    Y_CO2: Fraction | None = None


class Run(_Model):
    id: PathName  # <campaign>/<case>/<id>/
    conditions: Conditions


class Reduction(_Model):
    """A cheaper model for a tier: smaller box and/or bed (each use is noted)."""

    Lx: PositiveLength | None = None
    Ly: PositiveLength | None = None
    Lz: PositiveLength | None = None
    cells: tuple[int, int, int] | None = None
    bed_height: PositiveLength | None = None  # lattice beds
    # lattice beds: multiply each run's bed height (keeps the ratio between runs of
    # different bed mass, e.g. Patil 75 g / 125 g, which an absolute height would erase)
    bed_height_scale: Annotated[float, Field(gt=0.0, le=1.0)] | None = None
    static_height: PositiveLength | None = None  # random beds
    # Multiply every scheduled time of the run (the inlet and jet ramps; the species feed
    # ramp and the initial-state time) by this factor: a tier far shorter than the
    # schedule (smoke, 50 ms) then passes through it, so runs that differ only after a
    # ramp (Muller U0.6/U0.9, Li-Janssen's CO2 feeds) differ inside the tier at all.
    schedule_scale: Annotated[float, Field(gt=0.0, le=1.0)] | None = None

    @model_validator(mode="after")
    def _one_bed_height_rule(self) -> Reduction:
        if self.bed_height is not None and self.bed_height_scale is not None:
            raise ValueError("give bed_height or bed_height_scale, not both")
        return self


class Tier(_Model):
    # Whether runs of this tier are the experiment (full bed, mesh, inventory and
    # conditions, start-up excluded, enough batches): only then are agreement metrics
    # with the experimental data computed and reported (contracts/RESULTS.md).
    comparable_with_experiment: bool
    end_time: PositiveTime
    averaging: Averaging
    sample_interval: PositiveTime | None = None  # overrides every monitor's interval
    max_delta_t: PositiveTime | None = None
    write_interval: PositiveTime
    replicates: Annotated[int, Field(ge=1)] = 1
    reduce: Reduction | None = None

    @model_validator(mode="after")
    def _averaging_fits(self) -> Tier:
        a = self.averaging
        need = a.discard + a.n_batches * a.batch_length
        if need > self.end_time * (1 + 1e-9):
            raise ValueError(
                f"averaging needs {need:g} s (discard + n_batches x batch_length) "
                f"but end_time is {self.end_time:g} s"
            )
        return self


class Tiers(_Model):
    """Every spec gives every tier; the fields are the tier names (README.md, "Tiers")."""

    smoke: Tier
    nightly: Tier
    validation: Tier
    release: Tier


# The tiers, cheapest first: the CLI choices, generate's check and check_case read this.
TIERS: tuple[str, ...] = tuple(Tiers.model_fields)


class CaseSpec(_Model):
    case: PathName
    title: str
    report_chapter: int
    solver: Literal[SOLVERS]
    geometry: Geometry
    mesh: Mesh
    gas: Gas
    particles: list[ParticleType]
    contact: Contact
    inlet: Inlet
    initial_bed: InitialBed
    monitors: list[Monitor]
    headline_quantities: list[str] = []  # what the report's summary shows first (results quantity names)
    runs: list[Run]
    seeds: list[int] = [0]  # replicate seeds (random beds); the tier takes the first n
    tiers: Tiers
    notes: list[str]

    @model_validator(mode="after")
    def _consistency(self) -> CaseSpec:
        n = len(self.particles)
        if n == 0:
            raise ValueError("particles: at least one particle type is needed")
        wanted = {(i, j) for i in range(1, n + 1) for j in range(i, n + 1)}
        wanted |= {(i, "wall") for i in range(1, n + 1)}
        given: list[tuple[int, int | str]] = []
        for p in self.contact.pairs:
            a, b = p.types
            if a == "wall":
                a, b = b, a
            if a == "wall" or not isinstance(a, int) or not 1 <= a <= n or (
                isinstance(b, int) and not 1 <= b <= n
            ):
                raise ValueError(f"contact.pairs: {list(p.types)} is not a pair of types 1..{n} or wall")
            key = (min(a, b), max(a, b)) if isinstance(b, int) else (a, b)
            given.append(key)
        if len(given) != len(set(given)) or set(given) != wanted:
            missing = sorted(map(str, wanted - set(given)))
            raise ValueError(f"contact.pairs: need each type pair and type-wall pair once; missing {missing}")
        for t in self.contact.reference_pair:
            if not 1 <= t <= n:
                raise ValueError(f"contact.reference_pair: type {t} not in 1..{n}")
        if len({r.id for r in self.runs}) != len(self.runs):
            raise ValueError("runs: run ids must be unique")
        if len({m.name for m in self.monitors}) != len(self.monitors):
            raise ValueError("monitors: names must be unique")
        return self


# --- loading ----------------------------------------------------------------------


def spec_path(case: str, cases_dir: Path = CASES_DIR) -> Path:
    return cases_dir / case / "spec.yaml"


def _dotted(loc: tuple[Any, ...]) -> str:
    parts: list[str] = []
    for item in loc:
        if isinstance(item, int):
            parts.append(f"[{item}]")
        elif item in ("lattice", "random", "function-after", "function-before") or (
            isinstance(item, str) and item.startswith(("function-", "literal["))
        ):
            continue  # pydantic's union/validator tags are not keys of the file
        else:
            parts.append(("." if parts else "") + str(item))
    return "".join(parts) or "(top level)"


def _reason(err: dict[str, Any]) -> str:
    msg = str(err.get("msg", "invalid"))
    if err.get("type") == "extra_forbidden":
        return "unknown key"
    if err.get("type") == "missing":
        return "required value missing"
    return msg.removeprefix("Value error, ")


def validate_spec(data: Any, file: Path | str) -> CaseSpec:
    """Validate a spec mapping against the models; raise SpecError for the first problem.

    The checks that need resolved runs (bed and monitors inside the domain, per tier)
    are harness/spec/loader.py's: it loads spec files and runs both.
    """
    if not isinstance(data, dict):
        raise SpecError(file, "(top level)", "the spec must be a mapping")
    try:
        return CaseSpec.model_validate(data)
    except ValidationError as exc:
        err = exc.errors()[0]
        key, reason = _dotted(tuple(err["loc"])), _reason(err)
        # whole-spec checks name their key at the start of the message
        m = re.match(r"^([A-Za-z_][\w.\[\]]*): (.*)$", reason)
        if key == "(top level)" and m:
            key, reason = m.group(1), m.group(2)
        raise SpecError(file, key, reason) from None


def cases_dir_from_env() -> Path:
    """`$HARNESS_CASES_DIR` (tests point it at a scratch copy) or the repo's cases/."""
    env = os.environ.get("HARNESS_CASES_DIR")
    return Path(env) if env else CASES_DIR


def _report_chapter(spec_file: Path) -> int | None:
    try:
        data = yaml.safe_load(spec_file.read_text())
    except (OSError, yaml.YAMLError):
        return None  # loading the spec names the problem
    chapter = data.get("report_chapter") if isinstance(data, dict) else None
    return chapter if isinstance(chapter, int) and not isinstance(chapter, bool) else None


def case_names(cases_dir: Path | None = None) -> tuple[str, ...]:
    """The cases: every folder `<cases_dir>/<name>/spec.yaml` (default: cases_dir_from_env),
    in the order of the report's chapters (`report_chapter`), then by name; a spec
    without a chapter number comes last (its validation says why)."""
    root = cases_dir or cases_dir_from_env()
    chapters = {p.parent.name: _report_chapter(p) for p in root.glob("*/spec.yaml")}
    return tuple(sorted(chapters, key=lambda n: (chapters[n] is None, chapters[n] or 0, n)))


def spec_hash(path: Path) -> str:
    return "sha256:" + hashlib.sha256(path.read_bytes()).hexdigest()


def is_close(a: float, b: float, rel: float = 1e-9) -> bool:
    return math.isclose(a, b, rel_tol=rel, abs_tol=1e-12)

"""run.json, the manifest of a run folder (contracts/RUN_FOLDER.md, "run.json"): the one
model that every writer (the run-folder builder, test fixtures) and every reader
(execution, postproc, the report, verification, the bench) goes through.

It is part of the bottom layer (contracts/: it imports nothing of harness, postproc or
report, only pydantic), so that postproc and the report read run.json through it without
importing the harness (tests/test_layering.py). Keys are those of RUN_FOLDER.md; an unknown key is
an error, so a writer and a reader cannot drift apart silently. Only ``case`` and
``run_id`` are required of every manifest: a folder that is run needs more
(:func:`require_runnable`); postproc reads what is there.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field

RUN_JSON = "run.json"
RUN_SCHEMA = 1


class Commands(BaseModel):
    """What to run in the run folder: ``prepare`` once, ``solve`` again to resume."""

    model_config = ConfigDict(extra="forbid")

    prepare: list[list[str]] = Field(default_factory=list)
    solve: list[list[str]] = Field(min_length=1)


class Averaging(BaseModel):
    """The averaging protocol on the simulated time: start-up dropped, batch length (s), count."""

    model_config = ConfigDict(extra="forbid")

    method: str | None = None
    discard: float = Field(ge=0.0)
    batch_length: float = Field(gt=0.0)
    n_batches: int | None = Field(default=None, ge=1)


class MonitorEntry(BaseModel):
    """One monitor of constant/couplingProperties and the CSV it writes. Box monitors
    carry ``elevation`` (m, box centre height), ``boxes`` and ``x_centres``."""

    model_config = ConfigDict(extra="forbid")

    name: str
    type: str
    file: str
    interval: float | None = Field(default=None, gt=0)
    quantity: str | None = None
    elevation: float | None = None
    boxes: list[list[list[float]]] | None = None
    x_centres: list[float] | None = None
    field: str | None = None
    # particleTypeHeight of a bi-disperse bed: which type is the small, which the large
    small_type: int | None = None
    large_type: int | None = None
    # the monitor's own reported t = 0, when it differs from the run's time_origin
    time_origin: float | None = None


class ParticleTypeEntry(BaseModel):
    """A particle type of particles.data (types from 1; the wall type is not listed)."""

    model_config = ConfigDict(extra="forbid")

    type: int = Field(ge=1)
    name: str | None = None
    diameter: float = Field(gt=0)
    density: float = Field(gt=0)
    count: int | None = Field(default=None, ge=0)
    role: str | None = None  # "small" | "large" (bi-disperse), "single", "mixed"


class EstimatedSteps(BaseModel):
    """What the cost model priced (README "Cost model"): DEM and gas steps of the run,
    so that `harness submit --time auto` can price it again with another calibration."""

    model_config = ConfigDict(extra="forbid")

    dem: int = Field(ge=0)
    gas: int = Field(ge=0)
    # mean particle-particle contact pairs priced (a measured bed state); None: the packing estimate
    contact_pairs: float | None = Field(None, ge=0)
    # the measured bed's DEM work per step over the model's (harness.cost.model.BedState)
    dem_work_factor: float | None = Field(None, gt=0)


class CostModelEntry(BaseModel):
    """Which cost calibration priced the run (harness/cost/calibration_file.py); ``calibration``
    None: the documented fallback figures."""

    model_config = ConfigDict(extra="forbid")

    calibration: str | None = None
    host: str | None = None
    date: str | None = None
    startup_s: float | None = None
    # the machine calibration's seconds when the cost calibration was taken: the report's
    # load factor is a campaign's machine calibration over this
    machine_calibration_s: float | None = None
    # "tier/case/run_id" of the measured bed state that priced the run; None: packing estimate
    bed_state: str | None = None
    text: str | None = None


class StudyEntry(BaseModel):
    """The study a run belongs to (harness/study/): which study file, which of its runs
    this is and what it overrides in the case spec, so that the run folder explains
    itself without the study file (RUN_FOLDER.md, "run.json")."""

    model_config = ConfigDict(extra="forbid")

    name: str
    file: str  # the study file, relative to the repository when inside it
    file_hash: str  # "sha256:..." of the study file
    base_run: str  # the case spec's run the study varies (e.g. "U0.9")
    base: str  # the base's run id in the study campaign
    variant: str  # this run's variant id (= base for the base run)
    # dotted spec path -> value as the study file writes it; empty for the base
    overrides: dict[str, Any] = Field(default_factory=dict)
    note: str = ""


class RunManifest(BaseModel):
    """run.json. Field order is the order in the file (written with ``exclude_unset``:
    a key a writer did not set is not written)."""

    model_config = ConfigDict(extra="forbid", populate_by_name=True)

    schema_: int = Field(default=RUN_SCHEMA, alias="schema")
    case: str
    run_id: str
    tier: str | None = None
    # the tier's flag (cases/README.md): agreement metrics only when true; a run.json
    # that does not say so is a pipeline check
    comparable_with_experiment: bool = False
    spec_file: str | None = None
    spec_hash: str | None = None
    conditions: dict[str, Any] = Field(default_factory=dict)
    # Replicates (Goldschmidt seeds): the seed of the random initial bed and the name of
    # the group of runs of one condition over seeds
    seed: int | None = None
    replicate_group: str | None = None
    # simulated time of the reported t = 0 (RUN_FOLDER.md, "run.json")
    time_origin: float | None = None
    np: int = Field(default=1, ge=1)
    decomposition: list[int] | None = None
    solver: str | None = None
    end_time: float | None = Field(default=None, gt=0)
    commands: Commands | None = None
    commands_note: str | None = Field(default=None, alias="_commands_note")
    averaging: Averaging | None = None
    monitors: list[MonitorEntry] = Field(default_factory=list)
    particle_types: list[ParticleTypeEntry] = Field(default_factory=list)
    n_particles: int | None = None
    n_cells: int | None = None
    dem_timestep: float | None = None
    normal_stiffness: float | None = None
    # core-seconds (CPU) by the cost model, wall seconds on np ranks by the same model,
    # the steps it priced and the calibration it priced them with (README "Cost model")
    estimated_cost_s: float | None = None
    estimated_wall_s: float | None = None
    estimated_steps: EstimatedSteps | None = None
    cost_model: CostModelEntry | None = None
    tier_reductions: list[str] = Field(default_factory=list)
    expected_outputs: list[str] = Field(default_factory=list)
    study: StudyEntry | None = None  # only in a study's run folders

    @property
    def solver_name(self) -> str:
        """Name of the solver, for its log file: ``solver``, else the last word of the
        last solve command that is not an option."""
        if self.solver:
            return self.solver
        if self.commands is None:
            return "solver"
        words = [w for w in self.commands.solve[-1] if not w.startswith("-")]
        return Path(words[-1]).name if words else "solver"

    def to_json(self) -> str:
        """The file's text: the keys the writer set, in field order, indent 2."""
        return json.dumps(self.model_dump(mode="json", by_alias=True, exclude_unset=True), indent=2) + "\n"


def runnable_problem(manifest: RunManifest) -> str | None:
    """Why a manifest cannot be run (no commands, no end time), or None."""
    missing = [key for key in ("commands", "end_time") if getattr(manifest, key) is None]
    return f"missing {', '.join(missing)}" if missing else None


def parse_run_manifest(text: str | bytes, where: str | Path) -> RunManifest:
    """run.json text -> model; ValueError with the file name in one line."""
    try:
        return RunManifest.model_validate_json(text)
    except ValueError as err:
        first = str(err).splitlines()
        raise ValueError(f"{where}: invalid run manifest: {' '.join(first[:3])}") from None


def read_run_manifest(run_dir: Path) -> RunManifest:
    """The run.json of a run folder; FileNotFoundError without one, ValueError when invalid."""
    path = Path(run_dir) / RUN_JSON
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no run.json (not a run folder, see contracts/RUN_FOLDER.md)")
    return parse_run_manifest(path.read_bytes(), path)


def write_run_manifest(run_dir: Path, manifest: RunManifest) -> Path:
    path = Path(run_dir) / RUN_JSON
    path.write_text(manifest.to_json())
    return path

"""Reading a run folder: run.json (harness/RUN_FOLDER.md) and the monitor CSVs."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import NDArray
from pydantic import BaseModel, ConfigDict, Field

FloatArray = NDArray[np.float64]

MONITOR_TYPES = ("gasVolumeFraction", "particleVelocity", "particleTypeHeight", "particleScalarMean")


class Averaging(BaseModel):
    """run.json "averaging": start-up time dropped, batch length (s), number of batches."""

    model_config = ConfigDict(extra="allow")
    discard: float = Field(ge=0.0)
    batch_length: float = Field(gt=0.0)
    n_batches: int | None = Field(default=None, ge=1)


class Monitor(BaseModel):
    """One entry of run.json "monitors". Only type, name and file are required."""

    model_config = ConfigDict(extra="allow")
    name: str
    type: str
    file: str
    interval: float | None = None
    quantity: str | None = None
    elevation: float | None = None
    boxes: list[list[list[float]]] | None = None
    x_centres: list[float] | None = None
    field: str | None = None
    # simulated time of the reported t = 0: Li-Janssen 4 s (the initial state, report
    # chapter 7), Goldschmidt 2 s (end of settling, chapter 5)
    time_origin: float | None = None
    small_type: int | None = None
    large_type: int | None = None


class ParticleType(BaseModel):
    model_config = ConfigDict(extra="allow")
    type: int
    diameter: float
    density: float
    count: int | None = None
    role: str | None = None  # "small" | "large" (bi-disperse beds), optional


class RunManifest(BaseModel):
    """The parts of run.json that postproc reads; other keys are kept but not interpreted."""

    model_config = ConfigDict(extra="allow")
    schema_: int = Field(default=1, alias="schema")
    case: str
    run_id: str
    tier: str | None = None
    # harness generate copies the tier's flag (cases/README.md); a run.json that does not
    # say so is a pipeline check: no agreement metrics
    comparable_with_experiment: bool = False
    spec_file: str | None = None
    spec_hash: str | None = None
    conditions: dict[str, Any] = Field(default_factory=dict)
    end_time: float | None = None
    averaging: Averaging | None = None
    monitors: list[Monitor] = Field(default_factory=list)
    particle_types: list[ParticleType] = Field(default_factory=list)
    time_origin: float | None = None
    # Replicates (Goldschmidt seeds): the seed of the random initial bed, and optionally
    # the name of the replicate group (default: same case, same other conditions).
    seed: int | None = None
    replicate_group: str | None = None


def read_manifest(run_dir: Path) -> RunManifest:
    path = Path(run_dir) / "run.json"
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no run.json (not a run folder, see harness/RUN_FOLDER.md)")
    try:
        return RunManifest.model_validate(json.loads(path.read_text()))
    except (json.JSONDecodeError, ValueError) as err:
        raise ValueError(f"{path}: invalid run manifest: {err}") from err


def read_monitor(path: Path) -> pd.DataFrame:
    """A monitor CSV as a DataFrame sorted by time, one row per sample time.

    'nan' cells become NaN. Should a resumed run have written a time twice (the solver
    and harness both promise not to), the last row wins.
    """
    frame = pd.read_csv(path, skipinitialspace=True)
    frame.columns = [c.strip() for c in frame.columns]
    if not len(frame.columns) or frame.columns[0] != "time":
        raise ValueError(f"{path}: first column must be 'time', header is {list(frame.columns)}")
    frame = frame.apply(pd.to_numeric, errors="coerce")
    frame = frame.drop_duplicates(subset="time", keep="last").sort_values("time", kind="stable")
    return frame.reset_index(drop=True)


def box_x_centres(monitor: Monitor) -> list[float] | None:
    """Profile abscissa: x_centres from run.json, else the x mid-points of the boxes."""
    if monitor.x_centres is not None:
        return list(monitor.x_centres)
    if monitor.boxes:
        return [0.5 * (box[0][0] + box[1][0]) for box in monitor.boxes]
    return None


def indexed_columns(frame: pd.DataFrame, prefix: str) -> list[str]:
    """Columns prefix_0, prefix_1, ... in index order (box index or particle type)."""
    cols = [c for c in frame.columns if c.startswith(prefix + "_") and c[len(prefix) + 1 :].isdigit()]
    return sorted(cols, key=lambda c: int(c[len(prefix) + 1 :]))


def velocity_with_empty_as_nan(frame: pd.DataFrame, component: str = "uy") -> tuple[list[str], FloatArray]:
    """Box velocities (n_samples, n_boxes) with samples of boxes holding no particle set to nan.

    A box with n_k = 0 has no velocity: it is missing (DESIGN.md section 6), whatever
    number the solver wrote there.
    """
    cols = indexed_columns(frame, component)
    values = frame[cols].to_numpy(dtype=float, copy=True)
    for j, col in enumerate(cols):
        count_col = "n_" + col.split("_", 1)[1]
        if count_col in frame:
            values[frame[count_col].to_numpy(dtype=float) <= 0, j] = np.nan
    return cols, values

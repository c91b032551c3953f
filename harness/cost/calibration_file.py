"""The per-machine cost calibration file written by `harness calibrate`, and the
choice of the cost model a command uses (README "Cost model").

Location: `--cost-calibration FILE`, else `$HARNESS_COST_CALIBRATION`, else
`$XDG_CACHE_HOME/cfddem-harness/cost-calibration-<host>.json` (XDG_CACHE_HOME
defaults to ~/.cache). An explicitly named file that is missing or invalid is an
error; a missing default file means the documented fallback (harness.cost.model.FALLBACK).
"""

from __future__ import annotations

import json
import os
import socket
from dataclasses import dataclass, field
from pathlib import Path

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from harness.cost.model import FALLBACK, FALLBACK_TEXT, BedState, CostCoefficients, MeasuredWorkload, bed_state_for

SCHEMA = 1
ENV = "HARNESS_COST_CALIBRATION"


class CostCalibrationError(Exception):
    """A cost calibration file that cannot be used: `file: key: reason`."""


class CostCalibration(BaseModel):
    model_config = ConfigDict(extra="forbid")

    schema_: int = Field(SCHEMA, alias="schema")
    host: str
    date: str = Field(description="UTC, ISO 8601")
    commit: str
    cores: int = Field(ge=1)
    load_average_1min: list[float] = Field(description="at the start and the end of the measurement")
    measured: str = Field(description="what was run and how the contact pairs were counted")
    machine_calibration_s: float | None = Field(
        None, gt=0, description="CPU seconds of one copy of the harness/cost/machine_calibration.py workload (mean of before "
        "and after): a campaign's calibration_s (wall) over this is its load factor")
    workloads: list[MeasuredWorkload] = Field(min_length=2)
    coefficients: CostCoefficients
    bed_states: dict[str, BedState] = Field(
        default_factory=dict, description='"tier/case/run_id": what a finished campaign run measured about its bed '
        "(--bed-states-from); a run without one is priced with the packing estimate")


def default_path(host: str | None = None) -> Path:
    env = os.environ.get(ENV)
    if env:
        return Path(env)
    cache = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    return cache / "cfddem-harness" / f"cost-calibration-{host or socket.gethostname()}.json"


def read_calibration(path: Path) -> CostCalibration:
    """The file, validated; CostCalibrationError with the key and reason otherwise."""
    try:
        data = json.loads(path.read_text())
    except FileNotFoundError:
        raise CostCalibrationError(f"{path}: no such file (run `harness calibrate --out {path}`)") from None
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise CostCalibrationError(f"{path}: not a JSON file ({exc})") from None
    try:
        return CostCalibration.model_validate(data)
    except ValidationError as exc:
        err = exc.errors()[0]
        key = ".".join(str(p) for p in err["loc"]) or "(top level)"
        raise CostCalibrationError(f"{path}: {key}: {err['msg']}") from None


def write_calibration(path: Path, cal: CostCalibration) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(cal.model_dump(by_alias=True), indent=2) + "\n")
    tmp.replace(path)


@dataclass(frozen=True)
class CostModelChoice:
    """The coefficients a command prices runs with, and where they came from."""

    coefficients: CostCoefficients
    path: Path | None  # None: the fallback
    host: str | None = None
    date: str | None = None
    machine_calibration_s: float | None = None
    bed_states: dict[str, BedState] = field(default_factory=dict)

    def describe(self) -> str:
        if self.path is None:
            return f"cost model: {FALLBACK_TEXT}"
        beds = (f"; measured bed states of {len(self.bed_states)} runs" if self.bed_states
                else "; no measured bed states (packing estimate)")
        return f"cost model: calibration {self.path} (host {self.host}, {self.date}){beds}"

    def bed_state(self, case: str, run_id: str, condition_id: str, end_time: float,
                  n_particles: int | None = None) -> tuple[str, BedState] | None:
        """("tier/case/run_id", state) that prices this run, None: the packing estimate."""
        return bed_state_for(self.bed_states, case, run_id, condition_id, end_time, n_particles)

    def to_json(self, bed_state: str | None = None) -> dict[str, object]:
        """For run.json: which calibration and which measured bed state (key) priced the run."""
        return {"calibration": str(self.path) if self.path else None, "host": self.host, "date": self.date,
                "startup_s": self.coefficients.startup_s,
                "machine_calibration_s": self.machine_calibration_s,
                "bed_state": bed_state,
                "text": self.describe()}


def choose_cost_model(path: Path | None = None) -> CostModelChoice:
    """The named file (must exist and be valid), else the default file when there
    is one (must be valid), else the fallback."""
    explicit = path is not None or bool(os.environ.get(ENV))
    target = path or default_path()
    if not explicit and not target.exists():
        return CostModelChoice(FALLBACK, None)
    cal = read_calibration(target)
    return CostModelChoice(cal.coefficients, target, cal.host, cal.date, cal.machine_calibration_s, cal.bed_states)

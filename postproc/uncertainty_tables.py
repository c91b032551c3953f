"""The stated uncertainties a V&V 20 budget takes as data (issue 19).

Two small files per case, both documented in their own comments:
``cases/<case>/input_uncertainty.yaml`` (every uncertain input: value, standard
uncertainty, distribution, the study's one-sided step, basis and reason) and
``cases/<case>/experiment_uncertainty.yaml`` (per measured quantity: the MRI voxel width
across the profile and how the digitisation error is found). A file that breaks the
schema is refused with one line naming the file and the key.
"""

from __future__ import annotations

from pathlib import Path
from typing import Literal

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class UncertainInput(_Strict):
    name: str = Field(pattern=r"^[a-z][a-z0-9_]*$")
    spec_keys: tuple[str, ...]
    value: float
    standard_uncertainty: float = Field(gt=0.0)
    distribution: str
    study_step_to: float | None  # the study variant's value of the input; None: no variant
    basis: Literal["measured", "judgement"]
    reason: str = Field(min_length=20)

    @property
    def study_step(self) -> float | None:
        """dX of the one-sided difference: variant value - spec value."""
        return None if self.study_step_to is None else self.study_step_to - self.value

    @model_validator(mode="after")
    def _step_moves(self) -> "UncertainInput":
        if self.study_step_to is not None and self.study_step_to == self.value:
            raise ValueError(f"{self.name}: study_step_to equals value, the difference quotient has dX = 0")
        return self


class InputUncertaintyTable(_Strict):
    inputs: tuple[UncertainInput, ...]

    @model_validator(mode="after")
    def _unique(self) -> "InputUncertaintyTable":
        names = [i.name for i in self.inputs]
        if len(set(names)) != len(names):
            raise ValueError(f"input names must be unique, got {names}")
        return self

    def by_name(self, name: str) -> UncertainInput:
        for i in self.inputs:
            if i.name == name:
                return i
        raise KeyError(f"no input {name!r} in the table (has {[i.name for i in self.inputs]})")


class QuantityExperimentUncertainty(_Strict):
    voxel_width: float = Field(gt=0.0)  # m, across the profile
    x_abscissa_from: Literal["pitch_scatter"] | float  # "pitch_scatter" or a stated u_x in m
    value_axis_span: float = Field(gt=0.0)  # assumed span of the published figure's value axis


class ExperimentUncertaintyTable(_Strict):
    x_axis_span: float = Field(gt=0.0)  # m
    quantities: dict[str, QuantityExperimentUncertainty]


class UncertaintyFileError(ValueError):
    pass


def _load(path: Path, model: type[_Strict]) -> _Strict:
    try:
        raw = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as err:
        raise UncertaintyFileError(f"{path}: cannot read: {err}") from None
    try:
        return model.model_validate(raw)
    except ValidationError as err:
        first = err.errors()[0]
        where = ".".join(str(p) for p in first["loc"]) or "(top level)"
        raise UncertaintyFileError(f"{path}: {where}: {first['msg']}") from None


def load_input_uncertainty(path: Path) -> InputUncertaintyTable:
    table = _load(path, InputUncertaintyTable)
    assert isinstance(table, InputUncertaintyTable)
    return table


def load_experiment_uncertainty(path: Path) -> ExperimentUncertaintyTable:
    table = _load(path, ExperimentUncertaintyTable)
    assert isinstance(table, ExperimentUncertaintyTable)
    return table

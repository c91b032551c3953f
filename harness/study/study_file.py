"""The study file, `cases/<case>/studies/<name>.yaml`: pydantic models and loading.

A study names a base run of a case and tier and named variants, each overriding values
of the case spec (harness/study/overrides.py says how a path is written). The file's
keys are checked like a spec's: unknown keys are errors, and every problem is raised as
:class:`StudyError`, one line naming the file, the key (for a variant: its id) and why,
before anything is written. That an override path exists in the case spec and that the
spec's own validation accepts the value is harness/study/plan.py's check.
"""

from __future__ import annotations

import hashlib
import re
from pathlib import Path
from typing import Annotated, Any, Literal

import yaml
from pydantic import AfterValidator, BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from contracts.names import name_problem
from harness.spec.case_spec import TIERS


class StudyError(Exception):
    """A study file that cannot be used: which file, which key, why (one line)."""

    def __init__(self, file: Path | str, key: str, reason: str) -> None:
        self.file = str(file)
        self.key = key
        self.reason = reason
        super().__init__(f"{self.file}: {key}: {reason}")


def _name(value: str) -> str:
    """An id that becomes one path component (contracts/names.py): a variant id is the
    run id of its run folder, <campaign>/<case>/<variant>/."""
    problem = name_problem(value)
    if problem is not None:
        raise ValueError(problem)
    return value


Name = Annotated[str, AfterValidator(_name)]


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Base(_Model):
    """The run every variant is set against: one run of the case spec, on the study's tier."""

    run: Name  # a run id of the case spec (its `runs`)
    # the base's run id in the study campaign; default the spec's run id, so that the base
    # run folder is the tier's own run folder of that run
    id: Name | None = None


class Variant(_Model):
    id: Name
    note: str = ""  # why this variant: what it varies and from which value
    # dotted path into the case spec -> value as the spec writes it ("2e-4 s", 0.3, [16, 64, 4])
    overrides: dict[str, Any] = Field(min_length=1)

    @field_validator("overrides")
    @classmethod
    def _paths_are_text(cls, overrides: dict[str, Any]) -> dict[str, Any]:
        for path in overrides:
            if not isinstance(path, str) or not path:
                raise ValueError(f"an override path must be text like 'contact.collision_time', got {path!r}")
        return overrides


class StudyFile(_Model):
    study: Name  # the study's name (its campaign's default folder name)
    title: str
    case: Name
    tier: Literal[TIERS]  # type: ignore[valid-type]
    base: Base
    variants: list[Variant] = Field(min_length=1)
    notes: list[str] = []

    @property
    def base_id(self) -> str:
        return self.base.id or self.base.run

    @model_validator(mode="after")
    def _ids_unique(self) -> StudyFile:
        seen = {self.base_id: "the base"}
        for k, v in enumerate(self.variants):
            if v.id in seen:
                raise ValueError(f"variants[{k}].id: {v.id!r} is already {seen[v.id]}'s id")
            seen[v.id] = f"variants[{k}]"
        return self


def _dotted(loc: tuple[Any, ...]) -> str:
    parts: list[str] = []
    for item in loc:
        if isinstance(item, int):
            parts.append(f"[{item}]")
        elif isinstance(item, str) and item.startswith(("function-", "literal[")):
            continue
        else:
            parts.append(("." if parts else "") + str(item))
    return "".join(parts) or "(top level)"


def parse_study(data: Any, file: Path | str) -> StudyFile:
    """Validate a study mapping; StudyError (one line) for the first problem."""
    if not isinstance(data, dict):
        raise StudyError(file, "(top level)", "a study file is a mapping (study, title, case, tier, base, variants)")
    try:
        return StudyFile.model_validate(data)
    except ValidationError as exc:
        err = exc.errors()[0]
        key = _dotted(tuple(err["loc"]))
        if err.get("type") == "extra_forbidden":
            reason = "unknown key"
        elif err.get("type") == "missing":
            reason = "required value missing"
        else:
            reason = str(err.get("msg", "invalid")).removeprefix("Value error, ")
        # a variant's problem names the variant by its id too
        loc = tuple(err["loc"])
        if len(loc) >= 2 and loc[0] == "variants" and isinstance(loc[1], int):
            variants = data.get("variants")
            if isinstance(variants, list) and loc[1] < len(variants) and isinstance(variants[loc[1]], dict):
                vid = variants[loc[1]].get("id")
                if isinstance(vid, str):
                    key = f"{key} (variant {vid})"
        # whole-file checks name their key at the start of the message
        m = re.match(r"^([A-Za-z_][\w.\[\]]*): (.*)$", reason)
        if key == "(top level)" and m:
            key, reason = m.group(1), m.group(2)
        raise StudyError(file, key, reason) from None


def load_study(path: Path) -> StudyFile:
    """The validated study file at ``path``; StudyError (one line) otherwise."""
    try:
        text = Path(path).read_text()
    except OSError as exc:
        raise StudyError(path, "(file)", f"cannot read: {exc.strerror}") from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise StudyError(path, "(file)", f"not valid YAML: {str(exc).splitlines()[0]}") from None
    return parse_study(data, path)


def study_hash(path: Path) -> str:
    return "sha256:" + hashlib.sha256(Path(path).read_bytes()).hexdigest()

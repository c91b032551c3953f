"""A study file -> the base and each variant as an ordinary spec and its resolved runs.

Each variant is the case spec's mapping with the variant's overrides applied
(harness/study/overrides.py), its `runs` cut to the study's base run renamed to the
variant's id, and validated by the spec's own loader (harness/spec/loader.py: models and
every run of every tier resolved). So a variant's run folder comes from the one
generator, and a value the spec refuses (friction -0.1, a mesh the monitors do not fit,
an unknown drag law) is refused here, in one line naming the variant and the key,
before anything is written. The cost estimate prices every run with the cost model of
`harness cases` (harness/cost/); a measured bed state of the base run prices each
variant too (the same bed), so that the estimates differ by what the overrides change
(cells, DEM step, averaging length), not by which bed state was found.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import yaml

from harness.cost.calibration_file import CostModelChoice
from harness.cost.model import core_seconds, predicted_wall_s
from harness.spec.case_spec import REPO_ROOT, TIERS, CaseSpec, SpecError, case_names, cases_dir_from_env, spec_path
from harness.spec.derived import ResolvedRun, bed_of, run_work, runs_of_tier, with_cost
from harness.spec.loader import load_spec, parse_spec
from harness.study.overrides import OverrideError, apply_override, parse_path
from harness.study.study_file import StudyError, StudyFile, load_study, study_hash


@dataclass(frozen=True)
class VariantPlan:
    """One run of the study (the base or a variant): its spec and resolved runs."""

    id: str
    note: str
    overrides: dict[str, Any]  # as the study file writes them; {} for the base
    changed: tuple[str, ...]  # the concrete spec paths the overrides set
    spec: CaseSpec
    spec_data: dict[str, Any]  # the variant's spec mapping (what was validated)
    runs: tuple[ResolvedRun, ...]
    is_base: bool


@dataclass(frozen=True)
class StudyPlan:
    file: Path
    file_hash: str
    study: StudyFile
    spec_file: Path
    base: VariantPlan
    variants: tuple[VariantPlan, ...]

    @property
    def members(self) -> tuple[VariantPlan, ...]:
        """The base first, then the variants in the file's order."""
        return (self.base, *self.variants)

    def run_entry(self, member: VariantPlan) -> dict[str, Any]:
        """run.json's `study` block of one member's runs (contracts/run_manifest.py StudyEntry)."""
        return {"name": self.study.study, "file": relative_to_repo(self.file), "file_hash": self.file_hash,
                "base_run": self.study.base.run, "base": self.base.id, "variant": member.id,
                "overrides": dict(member.overrides), "note": member.note}


def relative_to_repo(path: Path) -> str:
    try:
        return str(Path(path).resolve().relative_to(REPO_ROOT))
    except ValueError:
        return str(Path(path).resolve())


def _variant_where(vid: str, path: str | None = None) -> str:
    return f"variant {vid}" + (f": {path}" if path else "")


def _check_paths(study: StudyFile, vid: str, overrides: dict[str, Any], file: Path) -> None:
    """Paths that are spec paths but never what a study means: refused by name."""
    for path in overrides:
        try:
            steps = parse_path(path)
        except OverrideError as exc:
            raise StudyError(file, _variant_where(vid, path), str(exc)) from None
        if steps[0] == "case":
            raise StudyError(file, _variant_where(vid, path), "the case is the study's `case`, not an override")
        if steps[0] == "tiers" and len(steps) > 1 and steps[1] in TIERS and steps[1] != study.tier:
            raise StudyError(file, _variant_where(vid, path),
                             f"the study runs tier {study.tier}: an override of tier {steps[1]} changes nothing it runs")


def _blame(overrides: dict[str, Any], changed: dict[str, list[str]], key: str) -> str | None:
    """The override whose path the spec's error key lies in (or that lies in it)."""
    for path, concrete in changed.items():
        for c in concrete:
            if key == c or key.startswith(c + ".") or key.startswith(c + "[") or c.startswith(key + ".") or c.startswith(key + "["):
                return path
    return next(iter(overrides)) if len(overrides) == 1 else None


def _member(study: StudyFile, file: Path, spec_file: Path, raw: dict[str, Any], run_index: int,
            vid: str, note: str, overrides: dict[str, Any], is_base: bool) -> VariantPlan:
    data = copy.deepcopy(raw)
    changed: dict[str, list[str]] = {}
    for path, value in overrides.items():
        try:
            changed[path] = apply_override(data, path, copy.deepcopy(value))
        except OverrideError as exc:
            raise StudyError(file, _variant_where(vid, path), str(exc)) from None
    runs = data.get("runs")
    if not isinstance(runs, list) or not 0 <= run_index < len(runs) or not isinstance(runs[run_index], dict):
        raise StudyError(file, _variant_where(vid), "its overrides leave no base run in the spec's runs")
    data["runs"] = [{**runs[run_index], "id": vid}]
    try:
        spec = parse_spec(data, spec_file)
        resolved = runs_of_tier(spec, study.tier)
    except SpecError as exc:
        if is_base:
            raise StudyError(file, "base", f"the case spec {exc}") from None
        path = _blame(overrides, changed, exc.key)
        where = _variant_where(vid, path if path is not None else ", ".join(overrides))
        reason = exc.reason if path is not None and exc.key in changed[path] else f"the spec then fails at {exc.key}: {exc.reason}"
        if exc.key == "(top level)":
            reason = exc.reason
        raise StudyError(file, where, reason) from None
    # the cost model looks up a measured bed state under the base run's id
    priced = tuple(replace(r, priced_as_run=(study.base.run + (f"_seed{r.seed}" if r.seed is not None else ""),
                                             study.base.run)) for r in resolved)
    return VariantPlan(id=vid, note=note, overrides=dict(overrides),
                       changed=tuple(c for cs in changed.values() for c in cs),
                       spec=spec, spec_data=data, runs=priced, is_base=is_base)


def _without_id(spec: CaseSpec) -> dict[str, Any]:
    dump = spec.model_dump()
    dump["runs"] = [{**r, "id": None} for r in dump["runs"]]
    return dump


def load_plan(study_file: Path, cases_dir: Path | None = None) -> StudyPlan:
    """The study's plan; StudyError (one line naming the file, variant and key) for a
    study file, base or override that cannot be used. Nothing is written."""
    file = Path(study_file)
    study = load_study(file)
    root = cases_dir or cases_dir_from_env()
    known = case_names(root)
    if study.case not in known:
        raise StudyError(file, "case", f"unknown case {study.case!r}; one of {', '.join(known)}")
    spec_file = spec_path(study.case, root)
    try:
        base_spec = load_spec(spec_file)
    except SpecError as exc:
        raise StudyError(file, "case", f"the case spec does not load: {exc}") from None
    ids = [r.id for r in base_spec.runs]
    if study.base.run not in ids:
        raise StudyError(file, "base.run", f"{study.base.run!r} is not a run of {study.case} (runs: {', '.join(ids)})")
    raw = yaml.safe_load(spec_file.read_text())
    run_index = ids.index(study.base.run)
    base = _member(study, file, spec_file, raw, run_index, study.base_id, "the base run", {}, True)
    variants = []
    for v in study.variants:
        _check_paths(study, v.id, v.overrides, file)
        member = _member(study, file, spec_file, raw, run_index, v.id, v.note, v.overrides, False)
        if _without_id(member.spec) == _without_id(base.spec):
            raise StudyError(file, _variant_where(v.id), "changes nothing: every override sets the base's own value")
        variants.append(member)
    return StudyPlan(file=file, file_hash=study_hash(file), study=study, spec_file=spec_file,
                     base=base, variants=tuple(variants))


def cost_rows(plan: StudyPlan, model: CostModelChoice, np_: int = 1) -> list[dict[str, Any]]:
    """Per run of the study, `harness cases`-style: what it steps and what it costs."""
    rows = []
    for member in plan.members:
        for r in member.runs:
            bed = bed_of(model, r)
            priced = with_cost(r, model.coefficients, bed)
            work = run_work(r, np_, model.coefficients, bed)
            found = model.bed_state(r.case, *r.bed_state_ids, r.end_time, r.n_particles)
            rows.append({
                "variant": member.id, "run_id": r.run_id, "base": member.is_base,
                "overrides": dict(member.overrides),
                "particles": r.n_particles, "cells": r.n_cells, "dem_timestep": r.contact.dem_timestep,
                "end_time": r.end_time,
                "estimated_cost_s": round(priced.estimated_cost_s, 1),
                "estimated_wall_s": round(predicted_wall_s(model.coefficients, work), 1),
                "estimated_core_s_by_phase": {k: round(v, 1) for k, v in core_seconds(model.coefficients, work).items()},
                "estimated_steps": {"dem": round(work.n_dem_steps), "gas": round(work.n_gas_steps)},
                "np": np_,
                "bed_state": found[0] if found else None,
            })
    return rows

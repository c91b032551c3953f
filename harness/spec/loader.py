"""Case spec files -> validated :class:`~harness.spec.case_spec.CaseSpec` whose every run resolves.

A spec is accepted only when the models accept it (harness/spec/case_spec.py) and every run of
every tier resolves (harness/spec/derived.py: the bed and the monitors fit the domain).
The loader sits above both so that case_spec.py imports nothing of derived.py, which
builds on the models: the import graph has no cycle (tests/test_layering.py).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from harness.spec.case_spec import CaseSpec, SpecError, case_names, cases_dir_from_env, spec_path, validate_spec
from harness.spec.derived import check_case


def parse_spec(data: Any, file: Path | str) -> CaseSpec:
    """Validate a spec mapping and resolve its runs; raise SpecError for the first problem."""
    spec = validate_spec(data, file)
    # Checks that need the whole resolved model (domain, bed, monitors) per tier.
    try:
        check_case(spec)
    except SpecError as exc:
        raise SpecError(file, exc.key, exc.reason) from None
    return spec


def load_spec(path: Path) -> CaseSpec:
    try:
        text = path.read_text()
    except OSError as exc:
        raise SpecError(path, "(file)", f"cannot read: {exc.strerror}") from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise SpecError(path, "(file)", f"not valid YAML: {str(exc).splitlines()[0]}") from None
    spec = parse_spec(data, path)
    if spec.case != path.parent.name:
        raise SpecError(path, "case", f"{spec.case!r} does not match its folder {path.parent.name!r}")
    return spec


def load_all_specs(cases_dir: Path | None = None) -> dict[str, CaseSpec]:
    """Every case's spec (each folder with a spec.yaml), validated, in the report's
    chapter order (harness.spec.case_spec.case_names)."""
    root = cases_dir or cases_dir_from_env()
    return {name: load_spec(spec_path(name, root)) for name in case_names(root)}

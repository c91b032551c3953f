"""One verification outcome: what `harness verify --json` writes per check."""

from __future__ import annotations

import math
from typing import Literal

from pydantic import BaseModel, ConfigDict


class CheckResult(BaseModel):
    """value is compared with reference: |value - reference| <= tolerance * |reference|
    (relative) or <= tolerance (absolute, for errors whose reference is 0)."""

    model_config = ConfigDict(extra="forbid")

    name: str
    value: float | None
    reference: float | None
    tolerance: float
    unit: str
    passed: bool
    tolerance_kind: Literal["relative", "absolute"] = "relative"
    detail: str = ""


def compare(
    name: str,
    value: float,
    reference: float,
    tolerance: float,
    unit: str,
    detail: str = "",
    tolerance_kind: Literal["relative", "absolute"] = "relative",
) -> CheckResult:
    allowed = tolerance * abs(reference) if tolerance_kind == "relative" else tolerance
    passed = math.isfinite(value) and abs(value - reference) <= allowed
    return CheckResult(
        name=name,
        value=value if math.isfinite(value) else None,
        reference=reference,
        tolerance=tolerance,
        unit=unit,
        passed=passed,
        tolerance_kind=tolerance_kind,
        detail=detail,
    )


def not_run(
    name: str, reference: float, tolerance: float, unit: str, reason: str,
    tolerance_kind: Literal["relative", "absolute"] = "relative",
) -> CheckResult:
    """A check that could not run counts as not passed, with the reason said."""
    return CheckResult(
        name=name, value=None, reference=reference if math.isfinite(reference) else None,
        tolerance=tolerance, unit=unit,
        passed=False, tolerance_kind=tolerance_kind, detail=f"not run: {reason}",
    )

"""What the regression needs to know from the case specs: when each run's inlet ramp ends,
and each case's headline quantities (harness/regression/batch_test.py ComparisonContext).

The ramp end is the time of the last point of the run's own inlet schedule
(harness/spec/derived.py: the spec's ``inlet.ramp`` up to its first point at the run's
velocity, so Müller U0.6 ends ramping at 1 s and U0.9 at 2 s); 0 for a constant inlet.
Batches of an averaging window that start before it are start-up, not the flow the
quantity is meant to average. (Li-Janssen's CO2 feed ramp changes the inlet composition,
not its velocity; its quantities are curves on the time axis that starts after it, not
batch-averaged time means, so it is not counted here.)
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from harness.spec.case_spec import SpecError
from harness.spec.derived import runs_of_tier
from harness.spec.loader import load_spec


@dataclass
class SpecFacts:
    inlet_ramp_end: dict[tuple[str, str], float] = field(default_factory=dict)
    headline_quantities: dict[str, list[str]] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)


def ramp_end(schedule: Iterable[tuple[float, float]]) -> float:
    """The time of the last point of a (time, velocity) inlet schedule; 0 for one point."""
    times = [float(t) for t, _ in schedule]
    return max(times[1:], default=0.0) if len(times) > 1 else 0.0


def spec_facts(results: Mapping[str, Any], repo_root: Path) -> SpecFacts:
    """Inlet-ramp ends and headline quantities of the runs of a campaign's results.json,
    from the spec file each run names (``spec_file``, relative to the repository). A spec
    that cannot be read leaves its runs out, with a note."""
    facts = SpecFacts()
    tier_of: dict[str, str] = {}
    file_of: dict[str, str] = {}
    for run in results.get("runs", []) or []:
        case, tier, spec_file = run.get("case"), run.get("tier") or results.get("tier"), run.get("spec_file")
        if case and tier and spec_file:
            tier_of.setdefault(str(case), str(tier))
            file_of.setdefault(str(case), str(spec_file))
    for case, spec_file in file_of.items():
        path = Path(spec_file)
        path = path if path.is_absolute() else repo_root / path
        try:
            spec = load_spec(path)
            resolved = runs_of_tier(spec, tier_of[case])
        except (SpecError, OSError, ValueError) as err:
            facts.notes.append(f"{case}: spec {spec_file} not read ({str(err).splitlines()[0]}): "
                               "its inlet ramp and headline quantities are not known")
            continue
        facts.headline_quantities[case] = list(spec.headline_quantities)
        for r in resolved:
            facts.inlet_ramp_end[(case, r.run_id)] = ramp_end(r.inlet_schedule)
    return facts

"""Read a campaign folder: the files the report is made of, and nothing else.

The report reads (contracts/RESULTS.md): ``<campaign>/results.json``, the campaign
manifest ``campaign.json``, each run's ``run.json`` and ``timing.json``, the spec
files named in run.json, ``verification.json`` and ``comparison.json`` (and, for the
trend plots, the nightly ``history.jsonl`` beside the folder: report/history.py). Any of
them may be missing; the loaded :class:`Campaign` says what was missing so the
report can say so instead of inventing values.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from contracts.results import RESULTS_JSON
from contracts.run_manifest import RUN_JSON, RunManifest, parse_run_manifest
from report.paths import resolve_spec_file


class CampaignError(RuntimeError):
    """The campaign folder cannot be reported on (missing, or unreadable files)."""


@dataclass(frozen=True)
class Spec:
    """A case spec file as written (YAML), not as any Python model interprets it."""

    path: Path
    data: dict[str, Any] | None  # None when the file is absent or unreadable
    problem: str | None = None  # why data is None

    @property
    def notes(self) -> list[str]:
        notes = (self.data or {}).get("notes") or []
        return [str(n) for n in notes] if isinstance(notes, list) else [str(notes)]

    @property
    def title(self) -> str | None:
        for key in ("title", "name", "experiment", "description"):
            value = (self.data or {}).get(key)
            if isinstance(value, str) and value.strip():
                return value.strip()
        return None


@dataclass
class Run:
    case: str
    run_id: str
    folder: Path | None
    manifest: RunManifest | None  # run.json (None when the folder has none)
    results: dict[str, Any] | None  # per-run entry of the campaign results.json
    timing: dict[str, Any] | None  # timing.json written by the solver
    state: dict[str, Any]  # the run's entry in campaign.json ({} when absent)

    @property
    def key(self) -> str:
        return f"{self.case}/{self.run_id}"

    @property
    def wall_time_s(self) -> float | None:
        for source, name in (
            (self.results or {}, "wall_time_s"),
            (self.state, "wall_time_s"),
            (self.state, "wall_time"),
        ):
            value = source.get(name)
            if isinstance(value, (int, float)):
                return float(value)
        return None

    @property
    def quantities(self) -> list[dict[str, Any]]:
        return list((self.results or {}).get("quantities") or [])


@dataclass
class Campaign:
    folder: Path
    name: str
    tier: str
    manifest: dict[str, Any]  # campaign.json ({} when absent)
    results: dict[str, Any]
    runs: list[Run]
    specs: dict[str, Spec]  # by case
    verification: list[dict[str, Any]] | None
    comparison: dict[str, Any] | None
    missing: list[str] = field(default_factory=list)  # files looked for and not found

    def cases(self) -> list[str]:
        """The cases of the runs in the order of the validation report's chapters (each
        spec's `report_chapter`); a case whose spec gives none follows, by name."""
        def chapter(case: str) -> int | None:
            spec = self.specs.get(case)
            value = (spec.data or {}).get("report_chapter") if spec is not None else None
            return value if isinstance(value, int) and not isinstance(value, bool) else None

        chapters = {r.case: chapter(r.case) for r in self.runs}
        return sorted(chapters, key=lambda c: (chapters[c] is None, chapters[c] or 0, c))

    def runs_of(self, case: str) -> list[Run]:
        return [r for r in self.runs if r.case == case]

    def replicate_groups(self, case: str) -> list[dict[str, Any]]:
        return [g for g in self.results.get("replicate_groups") or [] if g.get("case") == case]


def read_json(path: Path) -> Any:
    try:
        return json.loads(path.read_text())
    except json.JSONDecodeError as err:
        raise CampaignError(f"{path}: not valid JSON ({err})") from err


def read_run_manifest(folder: Path) -> RunManifest:
    """A run folder's run.json through the run-folder model (contracts/run_manifest.py)."""
    path = folder / RUN_JSON
    try:
        return parse_run_manifest(path.read_bytes(), path)
    except ValueError as err:
        raise CampaignError(str(err)) from None


def campaign_run_states(manifest: dict[str, Any]) -> dict[str, dict[str, Any]]:
    """Per-run entries of campaign.json keyed "case/run_id", whatever the layout:
    a list of objects with case/run_id, or a mapping keyed by "case/run_id" or by
    case then run id."""
    runs = manifest.get("runs")
    states: dict[str, dict[str, Any]] = {}
    if isinstance(runs, list):
        for entry in runs:
            if isinstance(entry, dict) and "case" in entry and "run_id" in entry:
                states[f"{entry['case']}/{entry['run_id']}"] = entry
    elif isinstance(runs, dict):
        for key, entry in runs.items():
            if not isinstance(entry, dict):
                continue
            if "case" in entry and "run_id" in entry:
                states[f"{entry['case']}/{entry['run_id']}"] = entry
            elif "/" in key:
                states[key] = entry
            elif all(isinstance(v, dict) for v in entry.values()):
                for run_id, sub in entry.items():
                    states[f"{key}/{run_id}"] = sub
    return states


def find_run_folders(campaign_dir: Path) -> dict[str, Path]:
    """Run folders (those holding a run.json) keyed "case/run_id" from the run.json."""
    folders: dict[str, Path] = {}
    for run_json in sorted(campaign_dir.glob(f"*/*/{RUN_JSON}")):
        try:
            manifest = parse_run_manifest(run_json.read_bytes(), run_json)
        except ValueError:
            continue
        folders[f"{manifest.case}/{manifest.run_id}"] = run_json.parent
    return folders


def read_spec(spec_file: str, campaign_dir: Path) -> Spec:
    path = resolve_spec_file(spec_file, campaign_dir)
    if not path.is_file():
        return Spec(path=path, data=None, problem=f"spec file {spec_file} is absent")
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as err:
        return Spec(path=path, data=None, problem=f"spec file {spec_file} is not valid YAML: {err}")
    if not isinstance(data, dict):
        return Spec(path=path, data=None, problem=f"spec file {spec_file} is not a mapping")
    return Spec(path=path, data=data)


def load_campaign(campaign_dir: Path) -> Campaign:
    """The campaign's files as read; results.json must exist (the report never runs the
    post-processing: `harness report` makes results.json first)."""
    campaign_dir = campaign_dir.resolve()
    if not campaign_dir.is_dir():
        raise CampaignError(f"campaign folder {campaign_dir} does not exist")
    missing: list[str] = []

    manifest_file = campaign_dir / "campaign.json"
    manifest: dict[str, Any] = read_json(manifest_file) if manifest_file.is_file() else {}
    if not manifest:
        missing.append("campaign.json")

    results_file = campaign_dir / RESULTS_JSON
    if not results_file.is_file():
        # The report never runs the statistics stage; `harness report` does, first.
        raise CampaignError(
            f"{results_file} does not exist: post-process the campaign first "
            "(`harness report` does, or python -m postproc)"
        )
    results = read_json(results_file)
    if not isinstance(results, dict) or not isinstance(results.get("runs"), list):
        raise CampaignError(f"{results_file}: expected an object with a 'runs' list")

    folders = find_run_folders(campaign_dir)
    states = campaign_run_states(manifest)
    results_by_key = {f"{r.get('case')}/{r.get('run_id')}": r for r in results["runs"]}

    runs: list[Run] = []
    for key in list(results_by_key) + [k for k in {**folders, **states} if k not in results_by_key]:
        if any(r.key == key for r in runs):
            continue
        case, run_id = key.split("/", 1)
        folder = folders.get(key)
        run_manifest = read_run_manifest(folder) if folder else None
        timing_file = folder / "timing.json" if folder else None
        timing = read_json(timing_file) if timing_file and timing_file.is_file() else None
        runs.append(
            Run(case, run_id, folder, run_manifest, results_by_key.get(key), timing, states.get(key, {}))
        )

    specs: dict[str, Spec] = {}
    for run in runs:
        spec_file = run.manifest.spec_file if run.manifest else None
        if run.case not in specs and spec_file:
            specs[run.case] = read_spec(str(spec_file), campaign_dir)

    verification_file = campaign_dir / "verification.json"
    verification = read_json(verification_file) if verification_file.is_file() else None
    if verification is not None and not isinstance(verification, list):
        raise CampaignError(f"{verification_file}: expected a JSON list of checks")
    comparison_file = campaign_dir / "comparison.json"
    comparison = read_json(comparison_file) if comparison_file.is_file() else None

    tier = str(results.get("tier") or manifest.get("tier") or "unknown")
    name = str(results.get("campaign") or manifest.get("name") or campaign_dir.name)
    return Campaign(
        folder=campaign_dir,
        name=name,
        tier=tier,
        manifest=manifest,
        results=results,
        runs=runs,
        specs=specs,
        verification=verification,
        comparison=comparison,
        missing=missing,
    )

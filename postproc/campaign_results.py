"""results.json of a campaign: every run's results plus replicate groups (contracts/RESULTS.md)."""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

import sys

import numpy as np
from tqdm import tqdm

from contracts.results import RESULTS_JSON, RESULTS_SCHEMA, to_json_safe, write_json_atomic
from postproc.completeness import campaign_completeness, run_completeness
from postproc.provenance import provenance
from postproc.replicates import replicate_curve
from postproc.run_results import attach_experiment, run_results

# Condition keys that name a replicate (Goldschmidt seeds), not a condition.
SEED_KEYS = ("seed", "replicate", "replicate_seed", "rng_seed")
_SEED_SUFFIX = re.compile(r"[_-]?(seed|rep|replicate|s)\d+$")
# A run id ending in _seed<N> marks a replicate even when run.json carries no seed key.
_SEED_IN_ID = re.compile(r"[_-]seed\d+$")


def find_run_dirs(campaign_dir: Path) -> list[Path]:
    """Every folder under the campaign holding a run.json, sorted."""
    return sorted(p.parent for p in Path(campaign_dir).rglob("run.json"))


def read_campaign_manifest(campaign_dir: Path) -> dict[str, Any]:
    path = Path(campaign_dir) / "campaign.json"
    if not path.is_file():
        return {}
    try:
        return json.loads(path.read_text())
    except json.JSONDecodeError as err:
        raise ValueError(f"{path}: not valid JSON: {err}") from err


def read_calibration(campaign_dir: Path) -> dict[str, Any] | None:
    """calibration.json of the campaign (harness/cost/machine_calibration.py), carried into
    results.json so that a committed baseline keeps the yardstick of its machine."""
    path = Path(campaign_dir) / "calibration.json"
    if not path.is_file():
        return None
    try:
        return json.loads(path.read_text())
    except json.JSONDecodeError as err:
        raise ValueError(f"{path}: not valid JSON: {err}") from err


def _manifest_runs(manifest: dict[str, Any]) -> dict[tuple[str, str], dict[str, Any]]:
    """campaign.json per-run entries keyed by (case, run_id); accepts a list or a mapping."""
    runs = manifest.get("runs", [])
    items = runs.values() if isinstance(runs, dict) else runs
    out = {}
    for entry in items:
        if isinstance(entry, dict) and "case" in entry and "run_id" in entry:
            out[(entry["case"], entry["run_id"])] = entry
    return out


def replicate_key(result: dict[str, Any]) -> tuple[str, str] | None:
    """(case, group label) of a replicate run, or None when the run is not a replicate.

    A run is a replicate when run.json names its replicate_group, or has a seed (top
    level or in its conditions), or a run id ending in _seed<N>; then the group is the same case with the same other conditions.
    """
    if result.get("replicate_group"):
        return result["case"], str(result["replicate_group"])
    conditions = result.get("conditions") or {}
    seed_in_id = _SEED_IN_ID.search(result["run_id"]) is not None
    if result.get("seed") is None and not seed_in_id and not any(k in conditions for k in SEED_KEYS):
        return None
    rest = {k: v for k, v in sorted(conditions.items()) if k not in SEED_KEYS}
    label = _SEED_SUFFIX.sub("", result["run_id"]) or json.dumps(rest, sort_keys=True)
    return result["case"], f"{label}|{json.dumps(rest, sort_keys=True)}"


def replicate_groups(runs: list[dict[str, Any]], data_root: Path | None = None) -> list[dict[str, Any]]:
    """Per group of replicate runs, every curve they share: per time mean and t-based 95 % CI."""
    groups: dict[tuple[str, str], list[dict[str, Any]]] = {}
    for r in runs:
        key = replicate_key(r)
        if key is not None:
            groups.setdefault(key, []).append(r)
    out = []
    for (case, key), members in sorted(groups.items()):
        label = key.split("|", 1)[0]
        names = [q["name"] for q in members[0]["quantities"] if q["kind"] == "curve"]
        quantities = []
        for name in names:
            series, unit, quantity = [], "-", name
            for r in members:
                q = next((q for q in r["quantities"] if q["name"] == name and q["kind"] == "curve"), None)
                if q is not None:
                    series.append((q["t"], [np.nan if v is None else v for v in q["mean"]]))
                    unit, quantity = q["unit"], q["quantity"]
            curve = replicate_curve(series)
            gq = {
                "name": name, "kind": "curve", "quantity": quantity, "unit": unit,
                "t": curve.t.tolist(), "mean": curve.mean.tolist(), "ci95": curve.ci95.tolist(),
                "n_replicates": len(series), "n_replicates_per_time": curve.n_replicates.tolist(),
                "inputs": {"runs": [r["run_id"] for r in members], "quantity": name,
                           "statistic": "mean over replicates, t(0.975, n-1) s/sqrt(n) half-width"},
            }
            if len(series) < 2:
                gq["warnings"] = ["fewer than 2 replicates: no confidence interval"]
            comparable = all(r.get("comparable_with_experiment") is True for r in members)
            attach_experiment(gq, case, label, members[0].get("conditions") or {}, (label,), data_root, comparable)
            quantities.append(gq)
        out.append({"case": case, "group": label, "runs": [r["run_id"] for r in members],
                    "comparable_with_experiment": all(r.get("comparable_with_experiment") is True for r in members),
                    "quantities": quantities})
    return out


def campaign_results(campaign_dir: Path, data_root: Path | None = None, progress: bool = True) -> dict[str, Any]:
    """Post-process every run of a campaign and write <campaign_dir>/results.json."""
    campaign_dir = Path(campaign_dir)
    if not campaign_dir.is_dir():
        raise FileNotFoundError(f"{campaign_dir}: no such campaign folder")
    manifest = read_campaign_manifest(campaign_dir)
    by_run = _manifest_runs(manifest)
    runs, failures = [], []
    for run_dir in tqdm(find_run_dirs(campaign_dir), desc="postproc", unit="run",
                        disable=not (progress and sys.stderr.isatty())):  # no cursor codes in logs
        try:
            result = run_results(run_dir, data_root)
        except (OSError, ValueError) as err:
            failures.append({"run_dir": str(run_dir.relative_to(campaign_dir)), "error": str(err)})
            continue
        entry = by_run.get((result["case"], result["run_id"]), {})
        if result.get("wall_time_s") is None:
            for key in ("wall_time_s", "wall_time"):
                # the harness writes 0.0 for a run that has not finished: not a measurement
                if isinstance(entry.get(key), (int, float)) and entry[key] > 0:
                    result["wall_time_s"] = float(entry[key])
        if entry.get("host"):
            result["host"] = entry["host"]  # whose calibration divides its wall time
        if "state" in entry:
            result["state"] = entry["state"]
        result["run_dir"] = str(run_dir.relative_to(campaign_dir))
        result["completeness"] = run_completeness(result, entry)
        runs.append(result)
    tiers = {r["tier"] for r in runs if r.get("tier")}
    results = to_json_safe({
        "schema": RESULTS_SCHEMA,
        "campaign": manifest.get("campaign") or manifest.get("name") or campaign_dir.name,
        "tier": manifest.get("tier") or (tiers.pop() if len(tiers) == 1 else None),
        "runs": runs,
        "replicate_groups": replicate_groups(runs, data_root),
        "failures": failures,
        "completeness": campaign_completeness(runs, failures),
        "provenance": provenance(manifest),
        "calibration": read_calibration(campaign_dir),
    })
    write_json_atomic(campaign_dir / RESULTS_JSON, results)
    return results

"""A campaign's results.json against its tier's baseline: find the baseline, compare
(harness/regression/comparison.py), print the table, write ``<campaign>/comparison.json``.

Reads two results.json files and nothing else; it never runs the post-processing
(`harness compare` makes results.json first when it is missing).
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from contracts.results import RESULTS_JSON
from harness.regression.comparison import compare_results
from harness.regression.results_status import results_status

REPO_ROOT = Path(__file__).resolve().parents[2]


class BaselineError(RuntimeError):
    """No usable baseline, or an unreadable results.json (exit status 2 of `harness compare`)."""


def baseline_results(tier: str) -> Path:
    """The committed baseline of a tier (cases/baselines/README.md)."""
    return REPO_ROOT / "cases" / "baselines" / tier / RESULTS_JSON


def read_json(path: Path) -> Any:
    try:
        return json.loads(path.read_text())
    except json.JSONDecodeError as err:
        raise BaselineError(f"{path}: not valid JSON ({err})") from err


def locate_baseline(baseline: Path | None, tier: str) -> Path:
    if baseline is None:
        path = baseline_results(tier)
        if not path.is_file():
            raise BaselineError(
                f"no baseline for tier {tier!r}: {path.relative_to(REPO_ROOT)} does not exist "
                "(commit one with `cases/baselines/<tier>/command` beside it, or pass --baseline)"
            )
        return path
    path = baseline / RESULTS_JSON if baseline.is_dir() else baseline
    if not path.is_file():
        raise BaselineError(f"baseline {path} does not exist")
    return path


def format_table(comparison: dict[str, Any]) -> str:
    rows = [("case", "run", "quantity", "points flagged", "max |diff|", "verdict")]
    for q in comparison["quantities"]:
        diff = q.get("max_abs_difference")
        rows.append(
            (
                str(q["case"]),
                str(q["run_id"]),
                str(q["name"]),
                f"{q['n_flagged']}/{q['n_points']}",
                "-" if diff is None else f"{diff:.3g}",
                q["verdict"].upper() if q["verdict"] == "fail" else q["verdict"],
            )
        )
    for p in comparison["performance"]:
        ratio = p.get("ratio")
        rows.append(
            (
                str(p["case"]),
                str(p["run_id"]),
                "wall time / calibration",
                "-",
                "-" if ratio is None else f"x{ratio:.2f} (limit x{p['limit']})",
                p["verdict"].upper() if p["verdict"] == "fail" else p["verdict"],
            )
        )
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    lines = ["  ".join(cell.ljust(w) for cell, w in zip(row, widths)).rstrip() for row in rows]
    lines.insert(1, "  ".join("-" * w for w in widths))
    for q in comparison["quantities"]:
        for reason in q["reasons"] if q["verdict"] != "pass" else []:
            lines.append(f"  {q['case']}/{q['run_id']} {q['name']}: {reason}")
    not_compared = [p for p in comparison["performance"] if p["verdict"] == "not compared"]
    if not_compared:
        lines.append(f"  performance of {len(not_compared)} run(s) not compared: {not_compared[0]['reason']}")
    verdict = "PASS" if comparison["passed"] else f"FAIL ({comparison['n_failed']} flagged)"
    lines.append(f"verdict: {verdict}")
    return "\n".join(lines)


def write_json_atomically(path: Path, data: Any) -> None:
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(json.dumps(data, indent=1))
    os.replace(tmp, path)


def restrict_to_cases(results: dict[str, Any], cases: list[str]) -> dict[str, Any]:
    """The baseline's runs and replicate groups of the named cases only (for a
    campaign made with `harness run --case C`)."""
    keep = set(cases)
    return results | {
        "runs": [r for r in results.get("runs", []) if r.get("case") in keep],
        "replicate_groups": [g for g in results.get("replicate_groups", []) or [] if g.get("case") in keep],
    }


def run_compare(
    campaign_dir: Path, baseline: Path | None, cases: list[str] | None = None
) -> tuple[dict[str, Any], Path]:
    """Compare, print the table, write <campaign>/comparison.json."""
    if not campaign_dir.is_dir():
        raise BaselineError(f"campaign folder {campaign_dir} does not exist")
    results_file = campaign_dir / RESULTS_JSON
    if not results_file.is_file():
        raise BaselineError(f"{results_file} does not exist: post-process the campaign first (python -m postproc)")
    current = read_json(results_file)
    tier = str(current.get("tier") or "")
    baseline_file = locate_baseline(baseline, tier)
    base = read_json(baseline_file)
    if not isinstance(base, dict) or not isinstance(base.get("runs"), list):
        raise BaselineError(f"baseline {baseline_file}: expected a results.json with a 'runs' list")
    if cases:
        base = restrict_to_cases(base, cases)
        if not base["runs"]:
            raise BaselineError(f"baseline {baseline_file} has no run of case(s) {', '.join(cases)}")
    comparison = compare_results(current, base)
    comparison["cases"] = cases or None
    comparison["baseline"] = str(baseline_file)
    command_file = baseline_file.parent / "command"
    if command_file.is_file():
        comparison["baseline_command"] = command_file.read_text().strip()
    # Whether the campaign judged is this tree's and whole (results_status.py): said beside
    # the verdict, so a partial or reused campaign is never judged silently.
    status = results_status(current)
    comparison["results_status"] = status.to_json()
    print(format_table(comparison))
    for line in status.lines():
        print(f"results: {line}")
    out = campaign_dir / "comparison.json"
    write_json_atomically(out, comparison)
    return comparison, out

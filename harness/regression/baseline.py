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
from harness.regression.batch_test import ComparisonContext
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


def _fmt(value: Any, digits: int = 3) -> str:
    return "-" if value is None else f"{value:.{digits}g}"


def format_table(comparison: dict[str, Any]) -> str:
    rows = [("case", "run", "quantity", "method", "points flagged", "max |diff|", "MDD (80 %)", "verdict")]
    for q in comparison["quantities"]:
        mdd = (q.get("mdd") or {}).get("median")
        rows.append(
            (
                str(q["case"]),
                str(q["run_id"]),
                str(q["name"]),
                str(q.get("method", "-")),
                f"{q['n_flagged']}/{q['n_points']}",
                _fmt(q.get("max_abs_difference")),
                _fmt(mdd),
                q["verdict"].upper() if q["verdict"] in ("fail", "refused") else q["verdict"],
            )
        )
    for p in comparison["performance"]:
        ratio = p.get("ratio")
        rows.append(
            (
                str(p["case"]),
                str(p["run_id"]),
                "wall time / calibration",
                "calibrated",
                "-",
                "-" if ratio is None else f"x{ratio:.2f} (limit x{p['limit']})",
                "-",
                p["verdict"].upper() if p["verdict"] == "fail" else p["verdict"],
            )
        )
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    lines = ["  ".join(cell.ljust(w) for cell, w in zip(row, widths)).rstrip() for row in rows]
    lines.insert(1, "  ".join("-" * w for w in widths))
    lines.extend(_grouped(comparison["quantities"], "reasons", ""))
    lines.extend(_grouped(comparison["quantities"], "warnings", "warning: "))
    not_compared = [p for p in comparison["performance"] if p["verdict"] == "not compared"]
    if not_compared:
        lines.append(f"  performance of {len(not_compared)} run(s) not compared: {not_compared[0]['reason']}")
    lines.extend(format_statistics(comparison))
    verdict = "PASS" if comparison["passed"] else f"FAIL ({comparison['n_failed']} flagged)"
    if comparison.get("n_refused"):
        verdict += f", {comparison['n_refused']} refused (not judged)"
    lines.append(f"verdict: {verdict}")
    return "\n".join(lines)


def _grouped(quantities: list[dict[str, Any]], key: str, prefix: str) -> list[str]:
    """One line per run and text: a reason (of a quantity not passed) or warning shared
    by several quantities of a run is printed once, naming how many."""
    seen: dict[tuple[str, str, str], list[str]] = {}
    for q in quantities:
        if key == "reasons" and q["verdict"] == "pass":
            continue
        for text in q.get(key) or []:
            seen.setdefault((str(q["case"]), str(q["run_id"]), text), []).append(str(q["name"]))
    lines = []
    for (case, run_id, text), names in seen.items():
        which = names[0] if len(names) == 1 else f"{len(names)} quantities ({names[0]}, ...)"
        lines.append(f"  {prefix}{case}/{run_id} {which}: {text}")
    return lines


def format_statistics(comparison: dict[str, Any]) -> list[str]:
    """The test, its family and power, the notes, and the MDD of each headline quantity."""
    test = comparison.get("statistical_test") or {}
    lines = []
    if test.get("applies"):
        alpha = test.get("per_point_alpha")
        lines.append(
            f"test: {test['test']}, {test['correction']} over {test['family']} "
            f"(m = {test['family_size']}), family-wise alpha {test['family_wise_alpha']:g}"
            + (f", per-point level {alpha:.2g}" if alpha else "")
            + f"; MDD at power {test['power']:g}")
    for note in comparison.get("notes") or []:
        lines.append(f"note: {note}")
    headline = comparison.get("headline_mdd") or []
    if headline:
        lines.append("minimum detectable difference (80 % power) of the headline quantities:")
        for h in headline:
            unit = f" {h['unit']}" if h.get("unit") and h["unit"] != "-" else ""
            if h.get("mdd") is None:
                lines.append(f"  {h['case']}/{h['run_id']} {h['name']}: none ({h['why_none']})")
            else:
                lines.append(f"  {h['case']}/{h['run_id']} {h['name']}: {h['mdd']:.3g}{unit} (median of "
                             f"{h['n_tested']} points; {h['mdd_min']:.3g}-{h['mdd_max']:.3g}), verdict {h['verdict']}")
    return lines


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
    campaign_dir: Path, baseline: Path | None, cases: list[str] | None = None,
    context: ComparisonContext | None = None,
) -> tuple[dict[str, Any], Path]:
    """Compare, print the table, write <campaign>/comparison.json. ``context``: the inlet
    ramps and headline quantities from the case specs (harness compare reads them)."""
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
    comparison = compare_results(current, base, context)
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

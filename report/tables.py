"""The report's tables as plain data (shared by the HTML and the LaTeX renderers).

Every cell comes from a file of the campaign: results.json, campaign.json, run.json,
timing.json, the spec YAML, verification.json, comparison.json.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from typing import Any

from report.campaign import Campaign, Run, Spec
from report.history import History

DASH = "–"


def verdict_lookup(comparison: dict[str, Any] | None) -> dict[tuple[str, str, str], str]:
    """(case, run_id, quantity name) -> verdict of comparison.json, for the summary tables."""
    if not comparison:
        return {}
    return {
        (str(q.get("case")), str(q.get("run_id")), str(q.get("name"))): str(q.get("verdict"))
        for q in comparison.get("quantities", [])
    }


@dataclass
class Table:
    columns: list[str]
    rows: list[list[str]] = field(default_factory=list)
    # per row: "" or a status word the renderers colour ("pass", "fail", "warn")
    status: list[str] = field(default_factory=list)
    caption: str = ""

    def add(self, cells: list[str], status: str = "") -> None:
        self.rows.append(cells)
        self.status.append(status)


def fmt(value: Any, digits: int = 4) -> str:
    if value is None:
        return DASH
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, (int, float)):
        if isinstance(value, float) and not math.isfinite(value):
            return "n/a"
        if isinstance(value, int):
            return str(value)
        return f"{value:.{digits}g}"
    return str(value)


def fmt_seconds(value: float | None) -> str:
    if value is None:
        return DASH
    if value >= 3600:
        return f"{value / 3600:.2f} h"
    if value >= 120:
        return f"{value / 60:.1f} min"
    return f"{value:.1f} s"


def _finite_list(values: Any) -> list[float]:
    if values is None:
        return []
    if isinstance(values, (int, float)):
        values = [values]
    return [float(v) for v in values if v is not None and math.isfinite(float(v))]


PIPELINE_CHECK = "pipeline check: not comparable with the experiment"
# page 1's short form; its lead sentence says what it means (not comparable with the experiment)
PIPELINE_CHECK_ONLY = "pipeline check only"


def run_comparable(run: Run) -> bool:
    """Whether the run's tier is comparable with the experiment (results.json, else run.json)."""
    flag = (run.results or {}).get("comparable_with_experiment", run.manifest.comparable_with_experiment if run.manifest else None)
    return flag is True


def agreement_text(q: dict[str, Any], comparable: bool) -> str:
    """The agreement cell: metrics only for a comparable run, whatever results.json holds."""
    exp = q.get("experiment")
    if not comparable:
        if q.get("kind") == "scalar":
            return f"{_scalar_value(q)} ({PIPELINE_CHECK})".replace("  ", " ")
        return PIPELINE_CHECK
    if exp:
        parts = [
            f"RMS {fmt(exp.get('rms_difference'), 3)}",
            f"bias {fmt(exp.get('mean_bias'), 3)}",
        ]
        inside = exp.get("fraction_inside_ci")
        if isinstance(inside, (int, float)) and math.isfinite(inside):
            parts.append(f"{100 * inside:.0f}% of points agree")
        if exp.get("n_points") is not None:
            parts.append(f"{exp.get('n_points')} points")
        return ", ".join(parts)
    if q.get("kind") == "scalar":
        return f"{_scalar_value(q)} (no experimental data)".replace("  ", " ")
    return "no experimental data"


def _scalar_value(q: dict[str, Any]) -> str:
    mean, ci = _finite_list(q.get("mean")), _finite_list(q.get("ci95"))
    value = f"{fmt(mean[0])} ± {fmt(ci[0], 2)}" if mean and ci else fmt(mean[0] if mean else None)
    unit = q.get("unit") if q.get("unit") not in (None, "-", "") else ""
    return f"{value} {unit}".strip()


def _headline(spec: Spec | None, quantities: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The case's headline quantities (spec key headline_quantities, canonical quantity
    names); without that key, those with experimental data, else the first one."""
    wanted = (spec.data or {}).get("headline_quantities") if spec is not None else None
    if isinstance(wanted, list) and wanted:
        return [q for q in quantities if q.get("quantity") in wanted and q.get("kind") != "scalar"]
    with_data = [q for q in quantities if q.get("experiment")]
    return with_data or quantities[:1]


def case_summary_tables(campaign: Campaign) -> list[Table]:
    """One compact table per case: headline quantity, tier, comparable or not, agreement."""
    verdicts = verdict_lookup(campaign.comparison)
    unmatched = "not in baseline" if campaign.comparison else DASH
    out = []
    for case in campaign.cases():
        spec = campaign.specs.get(case)
        title = spec.title if spec and spec.title else case
        table = Table(["run", "headline quantity", "tier", "comparable with experiment", "agreement", "regression"],
                      caption=title)
        groups = campaign.replicate_groups(case)
        grouped = {r for g in groups for r in g.get("runs") or []}
        entries: list[tuple[str, str, str, bool, list[dict[str, Any]]]] = []
        for run in campaign.runs_of(case):
            if run.run_id in grouped:
                continue
            tier = str((run.results or {}).get("tier") or (run.manifest.tier if run.manifest else None) or campaign.tier)
            entries.append((run.run_id, run.run_id, tier, run_comparable(run), run.quantities))
            if not run.quantities:
                table.add([run.run_id, DASH, tier, fmt(run_comparable(run)), f"no results ({run_state(run)})", DASH], "fail")
        for g in groups:
            members = [r for r in campaign.runs_of(case) if r.run_id in (g.get("runs") or [])]
            tier = str(next(((r.results or {}).get("tier") for r in members if r.results), None) or campaign.tier)
            n = len(g.get("runs") or [])
            entries.append((f"{g.get('group')} ({n} replicate{'' if n == 1 else 's'})", f"group {g.get('group')}",
                            tier, g.get("comparable_with_experiment") is True, list(g.get("quantities") or [])))
        for label, key, tier, comparable, quantities in entries:
            for q in _headline(spec, quantities):
                verdict = verdicts.get((case, key, str(q.get("name"))), unmatched)
                table.add([label, str(q.get("name")), tier, "yes" if comparable else "no",
                           agreement_text(q, comparable),
                           verdict], verdict if verdict in ("pass", "fail") else "")
        out.append(table)
    return out


def summary_table(campaign: Campaign) -> Table:
    verdicts = verdict_lookup(campaign.comparison)
    unmatched = "not in baseline" if campaign.comparison else DASH
    table = Table(["case", "run", "quantity", "agreement with experiment", "regression", "wall time"])
    for case in campaign.cases():
        for run in campaign.runs_of(case):
            if not run.quantities:
                table.add([case, run.run_id, DASH, f"no results ({run_state(run)})", DASH, fmt_seconds(run.wall_time_s)], "fail")
            for q in run.quantities:
                verdict = verdicts.get((case, run.run_id, str(q.get("name"))), unmatched)
                table.add(
                    [case, run.run_id, str(q.get("name")), agreement_text(q, run_comparable(run)), verdict,
                     fmt_seconds(run.wall_time_s)],
                    verdict if verdict in ("pass", "fail") else "",
                )
        for group in campaign.replicate_groups(case):
            comparable = group.get("comparable_with_experiment") is True
            for q in group.get("quantities", []):
                run_id = f"group {group.get('group')}"
                verdict = verdicts.get((case, run_id, str(q.get("name"))), unmatched)
                n = q.get("n_replicates") or len(group.get("runs") or [])
                table.add([case, f"{group.get('group')} ({n} replicate{'' if n == 1 else 's'})", str(q.get("name")),
                           agreement_text(q, comparable), verdict, DASH],
                          verdict if verdict in ("pass", "fail") else "")
    return table


def run_state(run: Run) -> str:
    state = str(run.state.get("state") or run.state.get("status") or "state not recorded")
    failure = run.state.get("failure")
    if failure:
        text = " ".join(str(failure).split())
        state = f"{state}: {text if len(text) <= 80 else text[:77] + '…'}"
    return state


# ------------------------------------------------------------------ spec parameters

SKIP_SPEC_KEYS = frozenset({"notes", "title", "name", "description", "experiment"})
MAX_LIST = 8
MAX_ROWS = 160


def _short(value: Any) -> str:
    text = json.dumps(value, ensure_ascii=False) if not isinstance(value, str) else value
    return text if len(text) <= 90 else text[:87] + "…"


def _flatten(prefix: str, value: Any, out: list[tuple[str, str]]) -> None:
    if isinstance(value, dict):
        if not value:
            out.append((prefix, "{}"))
        for key, sub in value.items():
            _flatten(f"{prefix}.{key}" if prefix else str(key), sub, out)
    elif isinstance(value, list):
        if all(not isinstance(v, (dict, list)) for v in value):
            if len(value) > MAX_LIST:
                out.append((prefix, f"{len(value)} values: {fmt(value[0])} … {fmt(value[-1])}"))
            else:
                out.append((prefix, ", ".join(fmt(v) for v in value) if value else "[]"))
        else:
            for i, sub in enumerate(value):
                label = sub.get("name") or sub.get("id") if isinstance(sub, dict) else None
                if isinstance(label, str) and isinstance(sub, dict):
                    # the label is the entry's name: not repeated as its first key
                    sub = {k: v for k, v in sub.items() if not (k in ("name", "id") and v == label)}
                _flatten(f"{prefix}[{label if isinstance(label, str) else i}]", sub, out)
    else:
        out.append((prefix, _short(value) if not isinstance(value, (int, float, bool)) else fmt(value, 6)))


def parameter_table(spec: Spec) -> Table:
    table = Table(["parameter", "value"], caption=f"Parameters as written in {spec.path.name}")
    entries: list[tuple[str, str]] = []
    for key, value in (spec.data or {}).items():
        if key not in SKIP_SPEC_KEYS:
            _flatten(str(key), value, entries)
    for name, value in entries[:MAX_ROWS]:
        table.add([name, value])
    if len(entries) > MAX_ROWS:
        table.add([f"… {len(entries) - MAX_ROWS} more entries", f"see {spec.path}"])
    return table


def conditions_table(runs: list[Run]) -> Table:
    names: list[str] = []
    for run in runs:
        for key in (run.manifest.conditions if run.manifest else {}):
            if key not in names:
                names.append(key)
    table = Table(["run", *names, "end time (s)", "ranks", "state"])
    for run in runs:
        cond = (run.manifest.conditions if run.manifest else {})
        table.add([run.run_id, *(fmt(cond.get(n)) for n in names), fmt(run.manifest.end_time if run.manifest else None),
                   fmt(run.manifest.np if run.manifest else None), run_state(run)], "fail" if run_state(run).startswith("failed") else "")
    return table


def _short_warnings(warnings: list[str]) -> list[str]:
    """Each warning's first clause without its figures, counted: for the PDF appendix."""
    import re

    counts: dict[str, int] = {}
    for w in warnings:
        key = re.sub(r"\s*\([^)]*\)", "", str(w).split(":")[0]).strip()
        # the kind of warning, not its figures: "only 3 batches" and "only 1 batches" are one kind
        key = re.sub(r"\d+(\.\d+)?", "N", re.sub(r"\[[^\]]*\]", "[…]", key))
        counts[key] = counts.get(key, 0) + 1
    return [k if n == 1 else f"{k} (×{n})" for k, n in counts.items()]


def metrics_table(runs: list[Run], groups: list[dict[str, Any]], compact: bool = False) -> Table:
    """``compact`` (the PDF appendix): warnings shortened, and no agreement column when no run
    is comparable with the experiment (the caption says so)."""
    comparable_any = any(run_comparable(r) for r in runs) or any(g.get("comparable_with_experiment") is True for g in groups)
    drop_agreement = compact and not comparable_any
    table = Table(["run", "quantity", "mean ± 95% CI", "batches", "warnings", "agreement with experiment"])
    for label, quantities, comparable in [(r.run_id, r.quantities, run_comparable(r)) for r in runs] + [
        (f"group {g.get('group')}", g.get("quantities", []), g.get("comparable_with_experiment") is True) for g in groups
    ]:
        for q in quantities:
            mean, ci = _finite_list(q.get("mean")), _finite_list(q.get("ci95"))
            if q.get("kind") == "scalar" and mean:
                value = f"{fmt(mean[0])} ± {fmt(ci[0], 2)}" if ci else fmt(mean[0])
            elif mean:
                spread = f"{fmt(min(mean), 3)} … {fmt(max(mean), 3)}"
                value = f"{spread}; CI ≤ {fmt(max(ci), 2)}" if ci else f"{spread}; no CI"
            else:
                value = "no finite value"
            diags = q.get("diagnostics") or []
            batches = sorted({d.get("n_batches") for d in diags if isinstance(d, dict) and d.get("n_batches") is not None})
            warnings = sorted({w for d in diags if isinstance(d, dict) for w in (d.get("warnings") or [])})
            if compact:
                warnings = _short_warnings([w for d in diags if isinstance(d, dict) for w in (d.get("warnings") or [])])
            excluded = sum(int(d.get("n_excluded_empty") or 0) for d in diags if isinstance(d, dict))
            if excluded:
                warnings.append(f"{excluded} empty-region samples excluded")
            unit = q.get("unit")
            table.add(
                [label, f"{q.get('name')} [{unit}]" if unit else str(q.get("name")), value,
                 ", ".join(str(b) for b in batches) or (f"{q.get('n_replicates')} replicate(s)" if q.get("n_replicates") else DASH),
                 "; ".join(warnings) or "none", agreement_text(q, comparable)][:5 if drop_agreement else 6],
                "warn" if warnings else "",
            )
    if drop_agreement:
        table.columns = table.columns[:5]
        table.caption = f"No run of this case is comparable with the experiment: every quantity is a {PIPELINE_CHECK.split(':')[0]}."
    return table


def verification_table(checks: list[dict[str, Any]]) -> Table:
    table = Table(["check", "value", "reference", "tolerance", "unit", "result"])
    for c in checks:
        passed = bool(c.get("passed"))
        table.add([str(c.get("name")), fmt(c.get("value")), fmt(c.get("reference")), fmt(c.get("tolerance")),
                   str(c.get("unit") or ""), "pass" if passed else "fail"], "pass" if passed else "fail")
    return table


# The solver's phases in timing.json (contracts/RUN_FOLDER.md), in the order a reader
# compares them: the split says where the run's time went, not every key of the file.
TIMING_PHASES: tuple[tuple[str, str], ...] = (("dem_s", "DEM"), ("gas_s", "gas"), ("coupling_s", "coupling"), ("io_s", "I/O"))


def _timing_split(timing: dict[str, Any] | None) -> str:
    """'DEM 2.4 s, gas 4.1 s, coupling 1.5 s, I/O 0.1 s; 403 gas steps (2 segments)'."""
    if not timing:
        return "no timing.json"
    phases = [f"{label} {fmt_seconds(float(timing[key]))}" for key, label in TIMING_PHASES
              if isinstance(timing.get(key), (int, float)) and not isinstance(timing.get(key), bool)]
    steps = timing.get("n_gas_steps_kept", timing.get("n_gas_steps"))
    segments = timing.get("segments")
    count = [f"{steps:,} gas steps"] if isinstance(steps, int) else []
    if isinstance(segments, list) and len(segments) > 1:
        count.append(f"({len(segments)} segments)")
    parts = [", ".join(phases)] if phases else []
    if count:
        parts.append(" ".join(count))
    return "; ".join(parts) or "timing.json holds no phase times"


def performance_table(campaign: Campaign) -> Table:
    perf = {(p.get("case"), p.get("run_id")): p for p in (campaign.comparison or {}).get("performance", [])}
    table = Table(["case", "run", "ranks", "wall time", "baseline", "ratio", "where the time went (timing.json)"])
    for case in campaign.cases():
        for run in campaign.runs_of(case):
            p = perf.get((case, run.run_id), {})
            table.add(
                [case, run.run_id, fmt(run.manifest.np if run.manifest else None), fmt_seconds(run.wall_time_s),
                 fmt_seconds(p.get("baseline_wall_time_s")), _ratio_text(p), _timing_split(run.timing)],
                str(p.get("verdict")) if p.get("verdict") in ("pass", "fail") else "",
            )
    for p in perf.values():
        if p.get("pooled_row"):
            table.add([str(p.get("case")), str(p.get("run_id")), DASH, fmt_seconds(p.get("wall_time_s")),
                       fmt_seconds(p.get("baseline_wall_time_s")), _ratio_text(p),
                       "summed calibrated wall times of the runs marked pooled"], str(p.get("verdict")))
    return table


def _ratio_text(p: dict[str, Any]) -> str:
    ratio = p.get("ratio")
    if ratio is None:
        return str(p.get("verdict") or DASH)
    return f"×{ratio:.2f} pooled" if p.get("verdict") == "pooled" else f"×{ratio:.2f}"



# A run whose measured wall time differs from the cost model's prediction by more than
# this share is marked (issue 13: the model is good when every run is inside it).
PREDICTION_TOLERANCE = 0.25


def _host_calibration_s(campaign: Campaign, run: Any) -> float | None:
    hosts = ((campaign.results.get("calibration") or {}).get("hosts") or {})
    host = (run.results or {}).get("host")
    entry = hosts.get(host) if host else (next(iter(hosts.values())) if len(hosts) == 1 else None)
    value = (entry or {}).get("calibration_s")
    return float(value) if isinstance(value, (int, float)) else None


def _cpu_time_s(folder: Any) -> float | None:
    """cpu_time.json of a run folder (contracts/RUN_FOLDER.md), None when absent."""
    import json

    if folder is None or not (folder / "cpu_time.json").is_file():
        return None
    try:
        value = json.loads((folder / "cpu_time.json").read_text()).get("cpu_s")
    except (OSError, ValueError, AttributeError):
        return None
    return float(value) if isinstance(value, (int, float)) else None


def prediction_rows(campaign: Campaign) -> list[dict[str, Any]]:
    """Per run: the cost model's wall time (run.json estimated_wall_s, priced when the
    run folder was generated), scaled by the load factor (this campaign's machine
    calibration over the one timed with the cost calibration: a loaded or slower
    machine runs everything slower), against the measured wall time."""
    rows = []
    for case in campaign.cases():
        for run in campaign.runs_of(case):
            m = run.manifest
            cost = m.cost_model if m else None
            predicted = m.estimated_wall_s if m else None
            ref = cost.machine_calibration_s if cost else None
            now = _host_calibration_s(campaign, run)
            factor = now / ref if ref is not None and ref > 0 and now else None
            scaled = predicted * factor if predicted is not None and factor is not None else predicted
            measured = run.wall_time_s
            ratio = measured / scaled if measured is not None and scaled else None
            cpu = _cpu_time_s(run.folder)
            ranks = m.np if m else 1
            cpu_ratio = cpu / ranks / predicted if cpu is not None and predicted else None
            # The model predicts CPU seconds: judged on CPU when the run recorded it
            # (load-free), else on the wall time at the campaign's load factor.
            judged = cpu_ratio if cpu_ratio is not None else ratio
            rows.append({"case": case, "run_id": run.run_id, "np": m.np if m else None, "predicted_s": predicted,
                         "load_factor": factor, "predicted_scaled_s": scaled, "measured_s": measured,
                         "ratio": ratio, "measured_cpu_s": cpu, "cpu_ratio": cpu_ratio, "cost_model": cost.text if cost else None,
                         "bed_state": (cost.bed_state or "packing estimate") if cost else None,
                         "within": None if judged is None else abs(judged - 1.0) <= PREDICTION_TOLERANCE})
    return rows


def prediction_table(campaign: Campaign) -> Table:
    rows = prediction_rows(campaign)
    table = Table(["case", "run", "ranks", "predicted", "load factor", "predicted at load", "measured",
                   "measured / predicted", "CPU per rank / predicted", "bed state",
                   f"within {PREDICTION_TOLERANCE:.0%}"])
    for r in rows:
        within = r["within"]
        table.add([r["case"], r["run_id"], fmt(r["np"]), fmt_seconds(r["predicted_s"]),
                   DASH if r["load_factor"] is None else f"{r['load_factor']:.2f}",
                   fmt_seconds(r["predicted_scaled_s"]), fmt_seconds(r["measured_s"]),
                   DASH if r["ratio"] is None else f"{r['ratio']:.2f}",
                   DASH if r["cpu_ratio"] is None else f"{r['cpu_ratio']:.2f}",
                   r["bed_state"] or DASH,
                   DASH if within is None else ("yes" if within else "OUTSIDE")],
                  "" if within is None else ("pass" if within else "fail"))
    models = sorted({str(r["cost_model"]) for r in rows if r["cost_model"]})
    outside = [f"{r['case']}/{r['run_id']}" for r in rows if r["within"] is False]
    table.caption = (("Priced by " + "; ".join(models) + ". Judged on the CPU seconds per rank "
                      "(cpu_time.json) where the run recorded them, else on the wall time at the load factor. "
                      "Bed state: the measured run whose contact pairs, gas speed and DEM work priced this one "
                      "(README \"Cost model\"), or the packing estimate. ")
                     if models else
                     "The run folders record no cost model (generated before it existed). ") + (
        f"{len(outside)} run(s) outside {PREDICTION_TOLERANCE:.0%}: {', '.join(outside)}." if outside
        else f"Every run with a prediction and a wall time is within {PREDICTION_TOLERANCE:.0%}.")
    return table


PROVENANCE_KEYS: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("tier", ("tier",)),
    ("git commit", ("git_commit", "commit", "git.commit", "git.sha")),
    ("git tree dirty", ("git_dirty", "dirty", "git.dirty")),
    ("host", ("host", "hostname")),
    ("cores", ("cores", "ncpus", "cpu_count")),
    ("started", ("start_time", "started", "start", "started_at")),
    ("finished", ("end_time", "ended", "finished", "end", "finished_at")),
    ("scheduler", ("scheduler",)),
)


def _lookup(data: dict[str, Any], dotted: str) -> Any:
    value: Any = data
    for part in dotted.split("."):
        if not isinstance(value, dict) or part not in value:
            return None
        value = value[part]
    return value


def provenance_table(campaign: Campaign) -> Table:
    m = campaign.manifest
    table = Table(["item", "value"])
    used: set[str] = {"runs"}
    for label, keys in PROVENANCE_KEYS:
        value = next((v for k in keys if (v := _lookup(m, k)) is not None), None)
        used.update(k.split(".")[0] for k in keys)
        table.add([label, fmt(value) if value is not None else "not recorded in campaign.json"])
    versions = m.get("versions")
    used.add("versions")
    if isinstance(versions, dict):
        for name, version in versions.items():
            table.add([f"version: {name}", fmt(version)])
    else:
        table.add(["versions (OpenFOAM, LIGGGHTS, MPI)", "not recorded in campaign.json"])
    for key, value in m.items():  # anything else the manifest records, as it is
        if key not in used and not isinstance(value, (list, dict)):
            table.add([key, fmt(value)])
    table.add(["campaign folder", str(campaign.folder)])
    return table


def spec_hash_table(campaign: Campaign) -> Table:
    """One row per case, spec file, hash and solver, naming its runs: the runs of a case
    normally share one spec, so one hash per case (a run made from another spec stands out
    as its own row)."""
    table = Table(["case", "runs", "spec file", "spec hash", "solver"])
    rows: dict[tuple[str, str, str, str], list[str]] = {}
    for case in campaign.cases():
        for run in campaign.runs_of(case):
            h = (run.manifest.spec_hash if run.manifest else None) or (run.results or {}).get("spec_hash")
            key = (case, str((run.manifest.spec_file if run.manifest else None) or DASH), fmt(h),
                   fmt(run.manifest.solver if run.manifest else None))
            rows.setdefault(key, []).append(run.run_id)
    for (case, spec_file, spec_hash, solver), run_ids in rows.items():
        table.add([case, ", ".join(run_ids), spec_file, spec_hash, solver])
    return table


def comparison_table(comparison: dict[str, Any], case_order: list[str]) -> Table:
    """The compared quantities, cases in `case_order` (Campaign.cases), others after."""
    table = Table(["case", "run", "quantity", "points flagged", "max |difference|", "verdict", "reason"])
    order = {case: i for i, case in enumerate(case_order)}
    rows = sorted(comparison.get("quantities", []), key=lambda q: (order.get(str(q.get("case")), len(order)), str(q.get("case"))))
    for q in rows:
        table.add([str(q.get("case")), str(q.get("run_id")), str(q.get("name")),
                   f"{q.get('n_flagged')}/{q.get('n_points')}", fmt(q.get("max_abs_difference"), 3),
                   str(q.get("verdict")), "; ".join(q.get("reasons") or []) or DASH], str(q.get("verdict")))
    return table


def regression_method_text(comparison: dict[str, Any]) -> str:
    """How the quantities were judged, from comparison.json's ``statistical_test`` and notes
    (harness/regression/comparison.py); an older comparison.json without them: CI overlap."""
    test = comparison.get("statistical_test")
    if not test:
        return "A quantity is flagged when its 95% CI no longer overlaps the baseline's."
    if not test.get("applies"):
        return ("A quantity is flagged when it moves beyond its tolerance (table below): "
                + "; ".join(n for n in comparison.get("notes") or [] if n.startswith("smoke tier")) + ".")
    alpha = test.get("per_point_alpha")
    text = (f"Each point with batch means on both sides is tested by {test.get('test')}, "
            f"{test.get('correction')} over {test.get('family')} (m = {test.get('family_size')}), "
            f"family-wise error rate {fmt(test.get('family_wise_alpha'))}"
            + (f", i.e. a per-point level of {fmt(alpha, 2)} for a single changed point" if alpha else "")
            + f". The minimum detectable difference (MDD) is the true change found with probability "
              f"{fmt(test.get('power'))} at that level; batches that start before a run's inlet ramp ends are "
              f"dropped, and a quantity with fewer than {test.get('min_batches_after_ramp')} batches after the ramp "
              "is refused. Points without batch means are compared by tolerance, or by CI overlap where both "
              "sides have a CI.")
    return text


def power_table(comparison: dict[str, Any]) -> Table | None:
    """The MDD at 80 % power of each run's headline quantities (comparison.json
    ``headline_mdd``), beside the regression verdict; None for an older comparison.json."""
    rows = comparison.get("headline_mdd")
    if rows is None:
        return None
    # a table of "none (smoke tier: compared by tolerance, no test)" rows says nothing the
    # method sentence does not (2 PDF pages of the real smoke report): left out
    if not any(h.get("mdd") is not None or h.get("verdict") in ("refused", "fail") for h in rows):
        return None
    table = Table(["case", "run", "headline quantity", "MDD (80 % power, median)", "range over points",
                   "points tested", "verdict"],
                  caption="Minimum detectable difference of the headline quantities: a change smaller "
                          "than this is likely to pass unnoticed.")
    for h in rows:
        unit = f" {h['unit']}" if h.get("unit") and h.get("unit") != "-" else ""
        if h.get("mdd") is None:
            mdd, spread = f"none: {h.get('why_none')}", DASH
        else:
            mdd, spread = f"{fmt(h['mdd'], 3)}{unit}", f"{fmt(h.get('mdd_min'), 3)}-{fmt(h.get('mdd_max'), 3)}{unit}"
        verdict = str(h.get("verdict"))
        table.add([str(h.get("case")), str(h.get("run_id")), str(h.get("name")), mdd, spread,
                   fmt(h.get("n_tested")), verdict], "fail" if verdict == "fail" else "warn" if verdict == "refused" else "")
    return table


def regression_notes(comparison: dict[str, Any]) -> list[str]:
    """The comparison's notes (fallbacks, refusals, spec problems), one line each."""
    return [str(n) for n in comparison.get("notes") or []]


def tolerance_table(comparison: dict[str, Any]) -> Table:
    table = Table(["quantity", "absolute", "relative", "meaning"])
    for name, tol in (comparison.get("tolerances") or {}).items():
        table.add([name, fmt(tol.get("absolute")), fmt(tol.get("relative")), str(tol.get("why") or "")])
    return table


def history_table(history: History) -> Table:
    """The nights of the trend window, one row each; flagged nights carry status "fail"."""
    table = Table(["night", "commit", "host", "calibration", "runs", "verification", "results", "flagged items",
                   "verdict"])
    for n in history.nights:
        checks = [n.checks.get(name) or "not recorded" for name in ("runs", "verification", "results")]
        table.add([n.date, n.commit or "not recorded", n.host or "not recorded",
                   fmt_seconds(n.calibration_s) if n.calibration_s is not None else "not recorded", *checks,
                   fmt(n.n_flagged) if n.n_flagged is not None else "not recorded", n.verdict or "not recorded"],
                  "fail" if n.flagged else "pass" if n.verdict == "pass" else "")
    return table


# ------------------------------------------------------------------ recorded problems


def chapter_anchor(case: str) -> str:
    """The HTML id and LaTeX label of a case's chapter."""
    return f"case-{case}"


@dataclass(frozen=True)
class RunProblems:
    """What the post-processing recorded as wrong with one run (results.json "problems",
    or the campaign's "failures" for a run.json it could not read)."""

    run_id: str
    problems: list[str]


def recorded_problems(campaign: Campaign, case: str) -> list[RunProblems]:
    """Per run of ``case`` with any, its recorded problems, in the order of the runs."""
    out = [RunProblems(run.run_id, [str(p) for p in (run.results or {}).get("problems") or []])
           for run in campaign.runs_of(case)]
    for failure in campaign.results.get("failures") or []:
        parts = str(failure.get("run_dir", "")).split("/")
        if len(parts) >= 2 and parts[-2] == case:
            out.append(RunProblems(parts[-1], [f"not post-processed: {failure.get('error')}"]))
    return [r for r in out if r.problems]


@dataclass(frozen=True)
class CaseProblemCount:
    case: str
    anchor: str  # the case chapter's anchor / LaTeX label
    n_runs: int  # runs with at least one problem
    n_problems: int


def problem_counts(campaign: Campaign) -> list[CaseProblemCount]:
    """The summary's "recorded problems" block: one entry per case with any problem."""
    counts = []
    for case in campaign.cases():
        runs = recorded_problems(campaign, case)
        if runs:
            counts.append(CaseProblemCount(case, chapter_anchor(case), len(runs), sum(len(r.problems) for r in runs)))
    return counts


# ------------------------------------------------------------------ page 1 and the exceptions


@dataclass(frozen=True)
class RegressionSummary:
    """The regression as exceptions: counts of what passed, the flagged items listed."""

    passed: bool
    n_quantities: int
    n_within: int
    n_not_compared: int
    n_runs: int
    n_runs_within: int
    flagged: Table  # flagged quantities and runs only
    n_runs_pooled: int = 0  # short runs judged together in one pooled verdict (regression/comparison.py)

    @property
    def sentence(self) -> str:
        text = f"{self.n_within} of {self.n_quantities} quantities within tolerance"
        if self.n_not_compared:
            text += f" ({self.n_not_compared} not compared: not in the baseline, not measured, or refused)"
        if self.n_runs:
            text += f"; {self.n_runs_within} of {self.n_runs} wall-time verdicts within the limit"
            if self.n_runs_pooled:
                text += f" ({self.n_runs_pooled} short runs judged as one)"
        return text


def regression_summary(comparison: dict[str, Any], case_order: list[str],
                       figure_of: dict[tuple[str, str, str], str] | None = None) -> RegressionSummary:
    """``figure_of``: (case, run_id, quantity name) -> the label of the figure that shows it."""
    figure_of = figure_of or {}
    quantities = list(comparison.get("quantities") or [])
    performance = list(comparison.get("performance") or [])
    order = {case: i for i, case in enumerate(case_order)}
    table = Table(["case", "run", "quantity or wall time", "points flagged", "max |difference|", "reason", "figure"])
    for q in sorted(quantities, key=lambda q: order.get(str(q.get("case")), len(order))):
        if q.get("verdict") == "fail":
            key = (str(q.get("case")), str(q.get("run_id")), str(q.get("name")))
            table.add([key[0], key[1], key[2], f"{q.get('n_flagged')}/{q.get('n_points')}",
                       fmt(q.get("max_abs_difference"), 3), "; ".join(q.get("reasons") or []) or DASH,
                       figure_of.get(key, DASH)], "fail")
    for p in performance:
        if p.get("verdict") == "fail":
            table.add([str(p.get("case")), str(p.get("run_id")), "wall time / calibration", DASH,
                       DASH if p.get("ratio") is None else f"×{p['ratio']:.2f} the baseline's",
                       "; ".join(p.get("reasons") or []) or DASH, DASH], "fail")
    compared = [q for q in quantities if q.get("verdict") in ("pass", "fail")]
    runs = [p for p in performance if p.get("verdict") in ("pass", "fail")]
    return RegressionSummary(
        passed=bool(comparison.get("passed")), n_quantities=len(compared),
        n_within=sum(q.get("verdict") == "pass" for q in compared),
        n_not_compared=len(quantities) - len(compared), n_runs=len(runs),
        n_runs_within=sum(p.get("verdict") == "pass" for p in runs), flagged=table,
        n_runs_pooled=sum(p.get("verdict") == "pooled" for p in performance))


@dataclass(frozen=True)
class CheckRow:
    """A row of page 1's verdicts besides the regression and the verification (issue 21)."""

    check: str  # "Runs", "Results"
    verdict: str  # "pass", "fail", "none"
    sentence: str

    @property
    def word(self) -> str:
        return {"pass": "PASS", "fail": "FAIL"}.get(self.verdict, "not judged")


def runs_row(campaign: Campaign) -> CheckRow:
    """Did every run finish: each run's state in campaign.json."""
    states = {r.key: r.state.get("state") or (r.results or {}).get("state") for r in campaign.runs}
    recorded = {k: v for k, v in states.items() if v is not None}
    if not recorded:
        return CheckRow("Runs", "none", "no run state recorded (no campaign.json)")
    unfinished = [f"{k} ({v})" for k, v in recorded.items() if v != "finished"]
    text = f"{len(recorded) - len(unfinished)} of {len(recorded)} runs finished"
    return CheckRow("Runs", "fail" if unfinished else "pass", text + (f"; not finished: {', '.join(unfinished)}"
                                                                        if unfinished else ""))


def results_row(campaign: Campaign) -> CheckRow:
    """Fresh and complete: results.json's ``completeness`` and ``provenance`` (contracts/RESULTS.md)."""
    completeness = campaign.results.get("completeness")
    made = campaign.results.get("provenance")
    if not isinstance(completeness, dict) or not isinstance(made, dict):
        return CheckRow("Results", "none", "results.json records no completeness or provenance "
                                           "(post-processed before they were recorded)")
    parts: list[str] = []
    if made.get("same_commit") is False:
        parts.append(f"stale: campaign made by commit {str(made.get('campaign_commit'))[:10]} (this tree is "
                     f"{str(made.get('postprocessed_commit'))[:10]}); its runs were not rerun for this tree")
    for p in completeness.get("partial_runs") or []:
        parts.append(f"partial: {p.get('case')}/{p.get('run_id')}: {'; '.join(p.get('reasons') or [])}")
    for folder in completeness.get("unprocessed_run_folders") or []:
        parts.append(f"partial: {folder} could not be post-processed")
    if parts:
        return CheckRow("Results", "fail", " | ".join(parts))
    commit = made.get("campaign_commit")
    return CheckRow("Results", "pass", f"fresh and complete: {len(campaign.results.get('runs') or [])} runs"
                                       + (f", made by commit {str(commit)[:10]}, this tree's" if commit else ""))


@dataclass(frozen=True)
class VerificationSummary:
    n_checks: int
    n_passed: int
    failed: list[str]

    @property
    def sentence(self) -> str:
        text = f"{self.n_passed} of {self.n_checks} physics checks passed"
        return text + (f"; failed: {', '.join(self.failed)}" if self.failed else "")


def verification_summary(checks: list[dict[str, Any]] | None) -> VerificationSummary | None:
    if checks is None:
        return None
    failed = [str(c.get("name")) for c in checks if not c.get("passed")]
    return VerificationSummary(len(checks), len(checks) - len(failed), failed)


def campaign_agreement(campaign: Campaign, case: str) -> str:
    """Page 1's "this campaign" cell: a pipeline check, or its headline agreement figures."""
    runs = campaign.runs_of(case)
    if not runs:
        return "no runs"
    tier = str((runs[0].results or {}).get("tier") or campaign.tier)
    if not any(run_comparable(r) for r in runs):
        return f"{tier} tier: {PIPELINE_CHECK_ONLY}"
    spec = campaign.specs.get(case)
    parts = []
    for run in runs:
        for q in _headline(spec, run.quantities):
            exp = q.get("experiment") or {}
            if exp.get("rms_difference") is not None:
                inside = exp.get("fraction_inside_ci")
                parts.append(f"{run.run_id} {q.get('name')}: RMS {fmt(exp.get('rms_difference'), 3)}"
                             + ("" if inside is None else f", {100 * inside:.0f} % inside the CI"))
    return f"{tier} tier: " + ("; ".join(parts) if parts else "comparable, but no experimental data in the data directory")


# ------------------------------------------------------------------ spec parameters, grouped

PARAMETER_GROUPS: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("geometry", ("geometry", "mesh")),
    ("gas", ("gas",)),
    ("particles", ("particles", "initial_bed")),
    ("contact", ("contact",)),
    ("inlet", ("inlet",)),
    ("monitors", ("monitors", "headline_quantities")),
    ("tiers", ("tiers",)),
    ("runs", ("runs", "seeds")),
)


def parameter_groups(spec: Spec) -> list[tuple[str, Table]]:
    """The spec's parameters by group (geometry, gas, particles, contact, inlet, monitors,
    tiers, runs, then anything else), keys relative to their group."""
    data = {k: v for k, v in (spec.data or {}).items() if k not in SKIP_SPEC_KEYS | {"report_chapter"}}
    out: list[tuple[str, Table]] = []
    used: set[str] = set()
    for group, keys in (*PARAMETER_GROUPS, ("other", tuple(k for k in data if k not in
                                                          {k for _, ks in PARAMETER_GROUPS for k in ks}))):
        entries: list[tuple[str, str]] = []
        for key in keys:
            if key in data and key not in used:
                used.add(key)
                _flatten("" if key == group else key, data[key], entries)
        if entries:
            table = Table(["parameter", "value"], caption=group)
            for name, value in entries[:MAX_ROWS]:
                table.add([name.lstrip(".") or group, value])
            out.append((group, table))
    return out

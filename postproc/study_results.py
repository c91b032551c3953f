"""A parameter study's statistics: each variant against the base, per quantity and point.

For every NOBM quantity (profile or scalar) that the base and a variant both have, per
point: the difference variant − base of the time means, its 95 % CI, Welch dof and
two-sided p (postproc/mean_difference.py: Welch's t on the batch means of the two runs,
each run's batch means taken as independent draws, the NOBM premise of postproc/nobm.py),
the p-value adjusted by Holm's step-down over every point of the variant (the family a
reader scans for "did this change anything?"), and the change variant − base of every
agreement figure of postproc/agreement.py (RMS difference, mean bias, share of points
inside the CI) where both runs were compared with the experiment.

The study comes from the campaign's campaign.json (`study`, written by `harness study
generate`), the runs from the campaign's results.json; the base may instead come from
another results.json (a committed baseline of the same tier and spec). Written to
`<campaign>/study_results.json` (contracts/RESULTS.md, "Per study"). The functions
below the I/O are pure.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from contracts.results import RESULTS_JSON, STUDY_RESULTS_JSON, STUDY_RESULTS_SCHEMA, to_json_safe, write_json_atomic
from postproc.mean_difference import CONFIDENCE, holm_adjusted, welch_difference

# the agreement figures of postproc/agreement.py whose change a study reports
AGREEMENT_FIGURES: tuple[str, ...] = ("rms_difference", "mean_bias", "fraction_inside_ci")
NOBM_KINDS = ("profile", "scalar")
FAMILY_ALPHA = 0.05  # Holm's family-wise level for "significant" in the summary

METHODS = {
    "difference": "variant - base of the NOBM time means, per point",
    "ci95": f"t({0.5 + CONFIDENCE / 2:g}, dof) x sqrt(s_b^2/n_b + s_v^2/n_v) over the two runs' batch means (Welch 1947)",
    "dof": "Welch-Satterthwaite",
    "p": "two-sided Welch t test of no difference, per point",
    "p_holm": "Holm (1979) step-down over every tested point of the variant (family-wise error rate)",
    "agreement_change": "variant - base of each agreement figure of postproc/agreement.py (experiment block)",
}


def _nan(v: Any) -> float:
    return float("nan") if v is None else float(v)


def batch_matrix(q: dict[str, Any]) -> np.ndarray:
    """The batch means of a NOBM quantity as (n_batches, n_points); an empty batch is nan."""
    diags = q.get("diagnostics")
    if not isinstance(diags, list) or not diags:
        raise ValueError(f"{q.get('name')}: no per-point diagnostics with batch means")
    columns = []
    for d in diags:
        if not isinstance(d, dict) or not isinstance(d.get("batch_means"), list):
            raise ValueError(f"{q.get('name')}: a point has no batch means")
        columns.append([_nan(v) for v in d["batch_means"]])
    n = max(len(c) for c in columns)
    return np.array([c + [float("nan")] * (n - len(c)) for c in columns], dtype=float).T


def _points(q: dict[str, Any]) -> list[float] | None:
    return None if q.get("kind") == "scalar" else [float(v) for v in q.get("x") or []]


def _as_list(v: Any) -> list[Any]:
    return v if isinstance(v, list) else [v]


def agreement_change(base_q: dict[str, Any], variant_q: dict[str, Any]) -> dict[str, Any] | None:
    """Per agreement figure: base, variant and variant − base (null where either run has
    none); None when neither run's quantity was compared with the experiment."""
    be, ve = base_q.get("experiment"), variant_q.get("experiment")
    compared = [e for e in (be, ve) if isinstance(e, dict) and e.get("comparable_with_experiment") is True]
    if not compared:
        return None
    out: dict[str, Any] = {"experiment_file": compared[0].get("file"),
                           "compared": {"base": be in compared, "variant": ve in compared}}
    if isinstance(be, dict) and isinstance(ve, dict) and be.get("file") != ve.get("file"):
        out["experiment_files"] = {"base": be.get("file"), "variant": ve.get("file")}
    for figure in AGREEMENT_FIGURES:
        b = be.get(figure) if be in compared else None
        v = ve.get(figure) if ve in compared else None
        change = v - b if isinstance(b, (int, float)) and isinstance(v, (int, float)) else None
        out[figure] = {"base": b, "variant": v, "change": change}
    return out


def quantity_difference(base_q: dict[str, Any], variant_q: dict[str, Any]) -> dict[str, Any]:
    """The study's entry of one quantity: per point difference, ci95, dof, p (Holm's
    adjusted p is set over the variant by compare_runs). ValueError when the two are not
    the same quantity on the same points."""
    name = base_q["name"]
    if base_q.get("kind") != variant_q.get("kind") or base_q.get("unit") != variant_q.get("unit"):
        raise ValueError(f"{name}: base is a {base_q.get('kind')} in {base_q.get('unit')}, "
                         f"the variant a {variant_q.get('kind')} in {variant_q.get('unit')}")
    xb, xv = _points(base_q), _points(variant_q)
    if xb is not None and (xv is None or len(xb) != len(xv) or not np.allclose(xb, xv, rtol=0, atol=1e-9)):
        raise ValueError(f"{name}: the base and the variant have different points "
                         f"({len(xb)} vs {len(xv or [])}): not compared point by point")
    a, b = batch_matrix(base_q), batch_matrix(variant_q)
    if a.shape[1] != b.shape[1]:
        raise ValueError(f"{name}: {a.shape[1]} base points, {b.shape[1]} variant points")
    d = welch_difference(a, b)
    entry: dict[str, Any] = {"name": name, "kind": base_q.get("kind"), "quantity": base_q.get("quantity"),
                             "unit": base_q.get("unit"), "statistic": base_q.get("statistic")}
    if base_q.get("elevation") is not None:
        entry["elevation"] = base_q["elevation"]
    if xb is not None:
        entry["x"] = xb
    entry.update(
        base_mean=_as_list(base_q.get("mean")), variant_mean=_as_list(variant_q.get("mean")),
        difference=d.difference.tolist(), ci95=d.ci95.tolist(), dof=d.dof.tolist(), p=d.p_value.tolist(),
        n_base=d.n_base.tolist(), n_variant=d.n_variant.tolist(),
        agreement_change=agreement_change(base_q, variant_q),
    )
    return entry


def _nobm(run: dict[str, Any]) -> dict[str, dict[str, Any]]:
    return {q["name"]: q for q in run.get("quantities", []) if q.get("kind") in NOBM_KINDS and q.get("diagnostics")}


def compare_runs(base: dict[str, Any], variant: dict[str, Any]) -> tuple[list[dict[str, Any]], list[str]]:
    """Every NOBM quantity of both runs compared; problems name the ones left out."""
    bq, vq = _nobm(base), _nobm(variant)
    problems = [f"{n}: only the base has it" for n in bq if n not in vq]
    problems += [f"{n}: only the variant has it" for n in vq if n not in bq]
    out = []
    for name in bq:
        if name not in vq:
            continue
        try:
            out.append(quantity_difference(bq[name], vq[name]))
        except ValueError as err:
            problems.append(str(err))
    # Holm over every tested point of the variant
    flat = np.array([p for q in out for p in (_nan(v) for v in q["p"])], dtype=float)
    adjusted = holm_adjusted(flat) if flat.size else flat
    k = 0
    for q in out:
        n = len(q["p"])
        q["p_holm"] = adjusted[k:k + n].tolist()
        k += n
        diffs = np.array([_nan(v) for v in q["difference"]])
        holm = np.array([_nan(v) for v in q["p_holm"]])
        finite = diffs[np.isfinite(diffs)]
        q["summary"] = {
            "n_points": n,
            "n_tested": int(np.isfinite(holm).sum()),
            "n_significant": int(np.sum(holm < FAMILY_ALPHA)),
            "max_abs_difference": float(np.max(np.abs(finite))) if finite.size else None,
            "rms_difference_to_base": float(np.sqrt(np.mean(finite**2))) if finite.size else None,
        }
    return out, problems


def _run_of(runs: list[dict[str, Any]], case: str, run_id: str) -> dict[str, Any] | None:
    return next((r for r in runs if r.get("case") == case and r.get("run_id") == run_id), None)


def _unfinished(run: dict[str, Any]) -> str | None:
    state = run.get("state")
    return None if state in (None, "finished") else f"not finished (state {state})"


def study_results(study: dict[str, Any], runs: list[dict[str, Any]], base_run: dict[str, Any] | None = None,
                  base_source: str = "campaign") -> dict[str, Any]:
    """The study results (contracts/RESULTS.md, "Per study") from the study record and
    the campaign's runs; ``base_run`` replaces the campaign's own base run."""
    case, base_id = study["case"], study["base"]["id"]
    problems: list[str] = []
    own_base = _run_of(runs, case, base_id)
    base = base_run if base_run is not None else own_base
    if base_run is not None and own_base is not None and own_base.get("spec_hash") != base_run.get("spec_hash"):
        problems.append(f"the base from {base_source} was made from another case spec "
                        f"({base_run.get('spec_hash')}) than this study's base ({own_base.get('spec_hash')})")
    if base is not None and base.get("tier") not in (None, study["tier"]):
        raise ValueError(f"the base from {base_source} is tier {base.get('tier')}, the study's tier is {study['tier']}")
    base_problem = "no results of the base run" if base is None else _unfinished(base)
    variants = []
    for member in study["variants"]:
        entry: dict[str, Any] = {"variant": member["id"], "note": member.get("note", ""),
                                 "overrides": member.get("overrides", {}), "run_dir": None, "state": None,
                                 "quantities": [], "problems": []}
        run = _run_of(runs, case, member["id"])
        if run is not None:
            entry.update(run_dir=run.get("run_dir"), state=run.get("state"))
        why = base_problem and f"base {base_id}: {base_problem}"
        if run is None:
            why = "no results of this variant's run"
        elif _unfinished(run):
            why = _unfinished(run)
        if why or base is None or run is None:
            entry["problems"].append(f"not compared: {why}")
        else:
            entry["quantities"], entry["problems"] = compare_runs(base, run)
        variants.append(entry)
    return to_json_safe({
        "schema": STUDY_RESULTS_SCHEMA,
        "study": study["name"], "title": study.get("title"), "case": case, "tier": study["tier"],
        "study_file": study.get("file"), "study_hash": study.get("file_hash"),
        "base": {"id": base_id, "base_run": study.get("base_run"), "source": base_source,
                 "run_dir": None if base is None else base.get("run_dir"),
                 "state": None if base is None else base.get("state"),
                 "spec_hash": None if base is None else base.get("spec_hash")},
        "confidence": CONFIDENCE, "family_alpha": FAMILY_ALPHA,
        "methods": METHODS,
        "variants": variants,
        "problems": problems,
    })


# --- files ------------------------------------------------------------------------


def _read_json(path: Path) -> Any:
    try:
        return json.loads(Path(path).read_text())
    except FileNotFoundError:
        raise ValueError(f"{path}: no such file") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as err:
        raise ValueError(f"{path}: not valid JSON: {err}") from None


def base_from_file(path: Path, study: dict[str, Any]) -> dict[str, Any]:
    """The base run from a results.json of a campaign (its `runs`) or of one run: the
    study's case, run id the base's or the spec's run (U0.9)."""
    data = _read_json(path)
    runs = data.get("runs") if isinstance(data, dict) and "runs" in data else [data]
    for run_id in (study["base"]["id"], study["base_run"]):
        run = _run_of([r for r in runs if isinstance(r, dict)], study["case"], run_id)
        if run is not None:
            return run
    raise ValueError(f"{path}: no run {study['base_run']!r} of {study['case']} to take as the base")


def write_study_results(campaign: Path, base_results: Path | None = None) -> dict[str, Any]:
    """Read the campaign's campaign.json and results.json, write study_results.json."""
    campaign = Path(campaign)
    manifest = _read_json(campaign / "campaign.json")
    study = manifest.get("study") if isinstance(manifest, dict) else None
    if not isinstance(study, dict):
        raise ValueError(f"{campaign / 'campaign.json'}: not a study's campaign (no `study`; harness study generate)")
    runs = _read_json(campaign / RESULTS_JSON).get("runs", [])
    base = None if base_results is None else base_from_file(base_results, study)
    result = study_results(study, runs, base, "campaign" if base_results is None else str(base_results))
    write_json_atomic(campaign / STUDY_RESULTS_JSON, result)
    return result


# --- the compact table ------------------------------------------------------------


def _g(v: Any, fmt: str = ".3g", signed: bool = False) -> str:
    if not isinstance(v, (int, float)) or (isinstance(v, float) and not math.isfinite(v)):
        return "-"
    return f"{v:+{fmt}}" if signed else f"{v:{fmt}}"


def format_table(result: dict[str, Any]) -> str:
    """One line per variant and quantity: the largest |difference| with its CI, how many
    points differ at Holm's 5 %, and the change of each agreement figure."""
    lines = [f"study {result['study']} ({result['case']}, tier {result['tier']}): variant - base "
             f"(base {result['base']['id']} from {result['base']['source']}), Welch 95 % CI on batch means",
             f"{'variant':<18} {'quantity':<40} {'max|diff|':>10} {'ci95 there':>10} {'signif.':>8} "
             f"{'d rms':>9} {'d bias':>9} {'d inside':>9}"]
    for v in result["variants"]:
        if not v["quantities"]:
            lines.append(f"{v['variant']:<18} {'; '.join(v['problems']) or 'no quantity in common'}")
            continue
        for q in v["quantities"]:
            diffs = [abs(_nan(d)) for d in q["difference"]]
            k = int(np.nanargmax(diffs)) if any(math.isfinite(d) for d in diffs) else None
            biggest = None if k is None else q["difference"][k]
            ci = None if k is None else q["ci95"][k]
            s = q["summary"]
            ac = q.get("agreement_change") or {}
            lines.append(
                f"{v['variant']:<18} {q['name']:<40} {_g(biggest, '.3g', True):>10} {_g(ci):>10} "
                f"{str(s['n_significant']) + '/' + str(s['n_tested']):>8} "
                f"{_g((ac.get('rms_difference') or {}).get('change'), '.3g', True):>9} "
                f"{_g((ac.get('mean_bias') or {}).get('change'), '.3g', True):>9} "
                f"{_g((ac.get('fraction_inside_ci') or {}).get('change'), '.2f', True):>9}")
        for p in v["problems"]:
            lines.append(f"{'':<18} ({p})")
    for p in result["problems"]:
        lines.append(f"note: {p}")
    lines.append("signif.: points whose Holm-adjusted p < 0.05 / points tested; d rms, d bias, d inside: "
                 "change of the agreement figures (variant - base), '-' where not compared with the experiment")
    return "\n".join(lines)

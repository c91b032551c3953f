"""`harness report`: a campaign folder -> report/out/<campaign>/index.html and report.pdf."""

from __future__ import annotations

import datetime as _dt
import shutil
from dataclasses import dataclass
from pathlib import Path
import sys
from typing import Any

from tqdm import tqdm

from report import tables
from report.campaign import Campaign, load_campaign
from report.evidence import CaseEvidence, load_evidence
from report.figures import Figure, case_figures
from report.history import TREND_NIGHTS, History, locate_history, read_history
from report.paths import data_dir, default_out_dir
from report.render import compile_pdf, render_html, render_tex
from report.trends import trend_figures


@dataclass(frozen=True)
class ReportOutput:
    html: Path
    pdf: Path | None
    messages: list[str]
    chapters: list["Chapter"]


@dataclass(frozen=True)
class Chapter:
    number: int
    case: str
    anchor: str
    title: str
    conditions: tables.Table
    parameters: tables.Table | None
    spec_path: str
    spec_problem: str
    notes: list[str]
    figures: list[Figure]
    metrics: tables.Table
    metrics_compact: tables.Table
    has_data: bool
    problems: list[tables.RunProblems]
    evidence: CaseEvidence
    parameter_groups: list[tuple[str, tables.Table]]
    flat_notes: list[str]
    tier: str
    comparable: bool


def _chapter(campaign: Campaign, case: str, number: int, out_dir: Path, evidence: CaseEvidence) -> Chapter:
    runs = campaign.runs_of(case)
    spec = campaign.specs.get(case)
    groups = campaign.replicate_groups(case)
    flat_notes: list[str] = []
    figures = case_figures(campaign, case, out_dir, flat_notes)
    quantities = [q for r in runs for q in r.quantities] + [q for g in groups for q in g.get("quantities", [])]
    has_data = any(q.get("experiment") for q in quantities)
    title = spec.title if spec and spec.title else case
    if spec is None:
        problem = "The runs of this case name no spec file in run.json, so no parameter table can be shown."
    else:
        problem = f"Spec file not available: {spec.problem}." if spec.data is None else ""
    return Chapter(
        number=number, case=case, anchor=tables.chapter_anchor(case), title=title,
        conditions=tables.conditions_table(runs),
        parameters=tables.parameter_table(spec) if spec and spec.data is not None else None,
        spec_path=str(spec.path) if spec else "", spec_problem=problem,
        notes=spec.notes if spec and spec.data is not None else [],
        figures=figures, metrics=tables.metrics_table(runs, groups),
        metrics_compact=tables.metrics_table(runs, groups, compact=True), has_data=has_data,
        problems=tables.recorded_problems(campaign, case),
        evidence=evidence,
        parameter_groups=tables.parameter_groups(spec) if spec and spec.data is not None else [],
        flat_notes=flat_notes,
        tier=str(next(((r.results or {}).get("tier") for r in runs if r.results), None) or campaign.tier),
        comparable=any(tables.run_comparable(r) for r in runs),
    )


@dataclass(frozen=True)
class HistorySection:
    """The regression chapter's trends: the last nights of the nightly history, or why none."""

    path: str  # the history file read ("" when none)
    no_history: str  # why there is no history ("" when there is one)
    n_total: int
    n_shown: int
    first: str
    last: str
    flagged: list[str]  # labels of the flagged nights in the window
    this_night: str  # the label of this campaign's night in the window ("" when not in it)
    problems: list[str]
    table: tables.Table | None
    figures: list[Figure]


def history_section(campaign: Campaign, out_dir: Path, history_file: Path | None) -> HistorySection:
    path = locate_history(campaign.folder, history_file)
    empty: dict[str, Any] = {"n_total": 0, "n_shown": 0, "first": "", "last": "", "flagged": [], "this_night": "",
                             "problems": [], "table": None, "figures": []}
    if path is None:
        return HistorySection(**{**empty, "path": "", "no_history": (
            f"this campaign is not a nightly one: there is no history.jsonl beside it ({campaign.folder.parent}), "
            f"so there is no history of earlier nights to show (a nightly campaign lives in the nightly root; "
            f"the option --history FILE of harness report names another).")})
    history: History = read_history(path, TREND_NIGHTS)
    nights = history.nights
    if not nights:
        return HistorySection(**{**empty, "path": str(path), "n_total": history.n_total,
                                 "problems": history.problems, "no_history": f"{path} holds no readable night."})
    this_night = history.night_of(campaign.folder)
    return HistorySection(
        path=str(path), no_history="", n_total=history.n_total, n_shown=len(nights), first=nights[0].date,
        last=nights[-1].date, flagged=[n.label for n in history.flagged],
        this_night=this_night.label if this_night else "", problems=history.problems,
        table=tables.history_table(history), figures=trend_figures(history, out_dir, campaign.cases()),
    )


def _figure_labels(chapters: list[Chapter], campaign: Campaign) -> dict[tuple[str, str, str], str]:
    """(case, run_id, quantity name) -> "Figure c.n" of the figure that draws it (file names of
    report/figures.py)."""
    from report.figures import _slug

    labels: dict[tuple[str, str, str], str] = {}
    for ch in chapters:
        by_stem = {Path(f.file).stem: f"Figure {ch.number}.{i}" for i, f in enumerate(ch.figures, start=1)}
        for run in campaign.runs_of(ch.case):
            for q in run.quantities:
                name = str(q.get("name"))
                for stem in (f"{ch.case}_{run.run_id}_{q.get('quantity') or name}", f"{ch.case}_run_{name}",
                             f"{ch.case}_scalar_{name}"):
                    if _slug(stem) in by_stem:
                        labels[(ch.case, run.run_id, name)] = by_stem[_slug(stem)]
        for g in campaign.replicate_groups(ch.case):
            for q in g.get("quantities") or []:
                stem = _slug(f"{ch.case}_replicate group_{q.get('name')}")
                if stem in by_stem:
                    labels[(ch.case, f"group {g.get('group')}", str(q.get("name")))] = by_stem[stem]
    return labels


def report_context(campaign: Campaign, out_dir: Path, history_file: Path | None = None,
                   evidence_dir: Path | None = None) -> dict[str, Any]:
    chapters = []
    cases = campaign.cases()
    evidence = load_evidence(cases, out_dir, evidence_dir)
    for i, case in enumerate(tqdm(cases, desc="report: figures", unit="case", leave=False,
                                          disable=not sys.stderr.isatty()), start=1):
        chapters.append(_chapter(campaign, case, i, out_dir, evidence[case]))
    problems = [f"{name} not found in the campaign folder: the tables that need it say 'not recorded'."
                for name in campaign.missing]
    if campaign.comparison is None:
        reason = "no comparison.json in the campaign folder (run `harness compare` against a baseline)"
    else:
        reason = ""
    root = data_dir()
    return {
        "campaign": campaign,
        "n_runs": len(campaign.runs),
        "generated": _dt.datetime.now().astimezone().strftime("%Y-%m-%d %H:%M %Z"),
        "chapters": chapters,
        "problems": problems,
        "evidence": [evidence[c] for c in cases],
        "this_campaign": {c: tables.campaign_agreement(campaign, c) for c in cases},
        "regression": (tables.regression_summary(campaign.comparison, cases, _figure_labels(chapters, campaign))
                       if campaign.comparison else None),
        "verification_summary": tables.verification_summary(campaign.verification),
        "check_rows": [tables.runs_row(campaign), tables.results_row(campaign)],
        "costs": [evidence[c].cost for c in cases if evidence[c].cost is not None],
        "summary": tables.summary_table(campaign),
        "case_summaries": tables.case_summary_tables(campaign),
        "problem_counts": tables.problem_counts(campaign),
        "comparison": campaign.comparison,
        "comparison_table": tables.comparison_table(campaign.comparison, campaign.cases()) if campaign.comparison else None,
        "tolerance_table": tables.tolerance_table(campaign.comparison) if campaign.comparison else None,
        "regression_method": tables.regression_method_text(campaign.comparison) if campaign.comparison else None,
        "power_table": tables.power_table(campaign.comparison) if campaign.comparison else None,
        "regression_notes": tables.regression_notes(campaign.comparison) if campaign.comparison else [],
        "no_comparison_reason": reason,
        "history": history_section(campaign, out_dir, history_file),
        "trend_nights": TREND_NIGHTS,
        "verification": tables.verification_table(campaign.verification) if campaign.verification else None,
        "performance": tables.performance_table(campaign),
        "prediction": tables.prediction_table(campaign),
        "provenance": tables.provenance_table(campaign),
        "spec_hashes": tables.spec_hash_table(campaign),
        "data_dir": str(root) if root else "no data directory found ($HARNESS_DATA_DIR unset and ../shared/validation-data absent)",
    }


def build_report(campaign_dir: Path, out_dir: Path | None = None, pdf: bool = True,
                 history_file: Path | None = None, evidence_dir: Path | None = None) -> ReportOutput:
    """``history_file``: the nightly history to plot (default: history.jsonl beside the campaign);
    ``evidence_dir``: the committed validation evidence (default: cases/baselines/validation)."""
    campaign = load_campaign(campaign_dir)
    out = (out_dir or default_out_dir(campaign.folder.name)).resolve()
    # Start clean so no figure of an earlier run of the report survives.
    if (out / "figures").is_dir():
        shutil.rmtree(out / "figures")
    out.mkdir(parents=True, exist_ok=True)
    context = report_context(campaign, out, history_file, evidence_dir)
    html = render_html(context, out)
    messages = [f"wrote {html}"]
    pdf_path: Path | None = None
    stale = out / "report.pdf"
    if pdf:
        tex = render_tex(context, out)
        pdf_path, message = compile_pdf(tex)
        messages.append(message)
        if pdf_path is None and stale.is_file():
            stale.unlink()  # never leave a PDF of an earlier campaign state beside the new HTML
    return ReportOutput(html, pdf_path, messages, context["chapters"])

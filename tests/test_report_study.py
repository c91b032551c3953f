"""A committed parameter study in the report (issue 19): report/study_evidence.py reads
``<evidence>/<case>/study/`` (study_results.json, study_budget.json, the campaign's
results.json, command) and the Müller chapter shows the variants against the base, the
data and the second code, and the V&V 20 table.

The study here is planted: the committed validation baseline's Müller U0.9 run is the base,
and three variants are that run with every profile shifted by a known amount, put through
the real post-processing (postproc/study_results.py, postproc/study_budget.py). So the
figures and the tables must show exactly those shifts."""

from __future__ import annotations

import copy
import json
import re
import shutil
import subprocess
from pathlib import Path
from typing import Any

import pytest
import yaml

from postproc.study_budget import STUDY_BUDGET_JSON, base_mesh_cells, study_budgets
from postproc.study_results import study_results
from postproc.uncertainty_tables import load_experiment_uncertainty, load_input_uncertainty

REPO = Path(__file__).resolve().parents[1]
EVIDENCE = REPO / "cases" / "baselines" / "validation"
MULLER = REPO / "cases" / "muller"
SHIFTS = {"mesh16x64x4": 0.01, "friction0.3": 0.3, "restitution0.85": -0.005}


def _study() -> dict[str, Any]:
    raw = yaml.safe_load((MULLER / "studies" / "sensitivity.yaml").read_text())
    return {"name": raw["study"], "title": raw["title"], "case": raw["case"], "tier": raw["tier"],
            "base": {"id": raw["base"]["run"]}, "base_run": raw["base"]["run"], "variants": raw["variants"]}


def _variant(base: dict[str, Any], run_id: str, shift: float) -> dict[str, Any]:
    run = copy.deepcopy(base)
    run.update(run_id=run_id, state="finished", run_dir=f"muller/{run_id}")
    for q in run["quantities"]:
        if q["kind"] != "profile":
            continue
        q["mean"] = [None if v is None else v + shift for v in q["mean"]]
        for d in q.get("diagnostics") or []:
            d["batch_means"] = [None if v is None else v + shift for v in d["batch_means"]]
        exp = q.get("experiment")
        if exp and exp.get("simulated_at_x"):  # the agreement figures of a run shifted by `shift`
            sim = [None if v is None else v + shift for v in exp["simulated_at_x"]]
            pairs = [(s, d) for s, d in zip(sim, exp["value"]) if s is not None]
            exp["simulated_at_x"] = sim
            exp["rms_difference"] = (sum((s - d) ** 2 for s, d in pairs) / len(pairs)) ** 0.5
            exp["mean_bias"] = sum(s - d for s, d in pairs) / len(pairs)
    return run


@pytest.fixture(scope="module")
def evidence_root(tmp_path_factory: pytest.TempPathFactory) -> Path:
    root = tmp_path_factory.mktemp("evidence")
    shutil.copy(EVIDENCE / "results.json", root / "results.json")
    shutil.copy(EVIDENCE / "command", root / "command")
    (root / "muller").mkdir()
    shutil.copy(EVIDENCE / "muller" / "second_code.json", root / "muller" / "second_code.json")
    shutil.copy(EVIDENCE / "muller" / "command", root / "muller" / "command")
    base = next(r for r in json.loads((EVIDENCE / "results.json").read_text())["runs"]
                if r["case"] == "muller" and r["run_id"] == "U0.9")
    runs = [_variant(base, vid, shift) for vid, shift in SHIFTS.items()]
    study = _study()
    folder = root / "muller" / "study"
    folder.mkdir()
    (folder / "results.json").write_text(json.dumps({"runs": runs}))
    (folder / "study_results.json").write_text(json.dumps(study_results(study, runs, base, "baseline")))
    budget = study_budgets(study, runs, base, base_mesh_cells(MULLER),
                           load_input_uncertainty(MULLER / "input_uncertainty.yaml"),
                           load_experiment_uncertainty(MULLER / "experiment_uncertainty.yaml"))
    (folder / STUDY_BUDGET_JSON).write_text(json.dumps(budget))
    (folder / "command").write_text("# planted study of tests/test_report_study.py, at commit 0123456 on 2026-12-25\n")
    return root


def test_the_evidence_reads_the_study(evidence_root: Path, tmp_path: Path) -> None:
    from report.evidence import load_evidence

    ev = load_evidence(["muller"], tmp_path, evidence_root)["muller"]
    study = ev.study
    assert study is not None and study.problems == []
    assert study.status_text == ("3 of 5 variants finished (not yet: drag_beetstra, averaging_x2)")
    assert study.provenance.commit == "0123456"
    variants = study.variants_table()
    rows = {r[0]: r for r in variants.rows}
    assert variants.columns[3:] == ["Δ RMS diff. ε y16.5", "Δ RMS diff. ε y31.625", "Δ RMS diff. v y15.125",
                                    "Δ RMS diff. v y24.75", "Δ RMS diff. v y34.375"]
    assert rows["drag_beetstra"][1:3] == ["not run", "–"]
    # 0.3 (void fraction CIs 0.01-0.03, velocity CIs up to 0.1 m/s) moves every tested point
    n_moved, n_tested = (int(v) for v in rows["friction0.3"][2].split(" of "))
    assert n_tested > 0 and n_moved == n_tested
    budget = study.budget_table()
    assert [r[0] for r in budget.rows] == ["ε y16.5", "ε y31.625", "v y15.125", "v y24.75", "v y34.375"]
    assert all(r[6] == "input:particle_diameter (no study variant)" for r in budget.rows)
    # the figure: one panel per profile, the base, each variant, the data and the second code
    assert len(study.figures) == 1 and (tmp_path / study.figures[0].file).is_file()
    caption = study.figures[0].caption
    assert "mesh16x64x4, friction0.3, restitution0.85" in caption and "not data" in caption


def test_the_figure_draws_each_variant_as_shifted(evidence_root: Path, tmp_path: Path) -> None:
    from report.evidence import load_evidence
    from report.evidence_figures import SECOND_CODE_STYLE, study_figure
    from report.study_evidence import STUDY_FOLDER

    ev = load_evidence(["muller"], tmp_path, evidence_root)["muller"]
    assert ev.study is not None
    runs = json.loads((evidence_root / "muller" / STUDY_FOLDER / "results.json").read_text())["runs"]
    base = next(r for r in ev.runs if r["run_id"] == "U0.9")
    second = {c["name"]: c for c in json.loads((EVIDENCE / "muller" / "second_code.json").read_text())["comparisons"]
              if c["run_id"] == "U0.9"}
    panels = []
    for name in ev.study.profiles:
        q = next(q for q in base["quantities"] if q["name"] == name)
        panels.append((q, [(r["run_id"], next(x for x in r["quantities"] if x["name"] == name)) for r in runs],
                       second.get(name)))
    _, _, axes = study_figure("muller", "U0.9", panels, ev.study.provenance, tmp_path)
    assert len(axes) == 5
    for ax, (q, _, row) in zip(axes, panels):
        lines = {line.get_label(): line for line in ax.get_lines()}
        base_y = lines["base U0.9, mean"].get_ydata()
        for vid, shift in SHIFTS.items():
            assert lines[vid].get_ydata() == pytest.approx(base_y + shift, nan_ok=True)
        assert lines["experiment (MRI)"].get_marker() == "o" and lines["experiment (MRI)"].get_linestyle() == "None"
        if row is not None:
            drawn = lines[row["second_code"]["label"]]  # "sediFoam (CFD-DEM, second code)"
            assert drawn.get_linestyle() == SECOND_CODE_STYLE["ls"]


@pytest.mark.integration  # a whole report build
@pytest.mark.timeout(1800)
def test_the_muller_chapter_shows_the_study(evidence_root: Path, tmp_path: Path) -> None:
    from fixtures.report_html import without_nobr
    from fixtures.synthetic_campaign import write_campaign
    from harness.postprocess import ensure_results
    from report.build import build_report

    campaign = write_campaign(tmp_path / "smoke")
    ensure_results(campaign)
    built = build_report(campaign, tmp_path / "out", pdf=True, evidence_dir=evidence_root)
    html = without_nobr(built.html.read_text())
    muller = html.split('<section id="case-muller"')[1].split("</section>")[0]
    section = muller.split('id="case-muller-study"')[1].split('id="case-muller-campaign"')[0]
    assert section.startswith(">What explains the disagreement: a sensitivity study and its V&amp;V 20 budget</h4>")
    assert "3 of 5 variants finished" in section
    assert len(re.findall(r"<figcaption>Figure \d+\.S1: ", section)) == 1
    budget = section.split("ASME V&amp;V 20 budget of the base profiles")[1].split("</table>")[0]
    assert budget.count("<tr") == 6  # the header and five profiles
    # the PDF has the same section, with both tables (pdflatex set them)
    assert built.pdf is not None and built.pdf.is_file()
    text = " ".join(subprocess.run(["pdftotext", str(built.pdf), "-"], capture_output=True, text=True,
                                   check=True).stdout.split())
    assert "What explains the disagreement: a sensitivity study and its V&V 20 budget" in text
    assert "ASME V&V 20 budget of the base profiles" in text and "input:particle_diameter" in text

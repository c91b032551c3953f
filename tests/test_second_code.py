"""A second code beside the Müller experiment (issue 19): sediFoam's own CFD-DEM profiles in
the data registry (SHA-256 of the upstream byte copies and of the CSVs the harness
writes), both codes against the MRI on 4-40 mm (postproc/second_code.py, the figures of
postproc/agreement.py) equal to the issue's table, and the report drawing and naming it
as a simulation, never as data."""

from __future__ import annotations

import hashlib
import json
import os
import re
from pathlib import Path

import pytest
from pydantic import ValidationError

from harness.experiment_data import DataFile, load_registry, two_column_csv
from postproc.second_code import COMMON_RANGE_M, SEDIFOAM_LABEL, compare_results

REPO = Path(__file__).resolve().parents[1]
EVIDENCE = REPO / "cases" / "baselines" / "validation"
for candidate in (Path(os.environ.get("HARNESS_DATA_DIR", "")), REPO.parent / "shared" / "validation-data",
                  Path("/work/shared/validation-data")):
    if (candidate / "upstream" / "sediFoam").is_dir():
        UPSTREAM: Path | None = candidate / "upstream" / "sediFoam"
        break
else:
    UPSTREAM = None
needs_upstream = pytest.mark.skipif(UPSTREAM is None, reason="no copy of the upstream files (validation-data/upstream)")

# Issue 19's table: RMS difference from the MRI on 4-40 mm, (run, profile) -> (sediFoam, this project)
ISSUE_TABLE = {
    ("U0.9", "void_fraction_y16.5"): (0.021, 0.040),
    ("U0.9", "void_fraction_y31.625"): (0.095, 0.078),
    ("U0.9", "particle_vertical_velocity_y15.125"): (0.021, 0.041),
    ("U0.9", "particle_vertical_velocity_y24.75"): (0.024, 0.041),
    ("U0.9", "particle_vertical_velocity_y34.375"): (0.100, 0.096),
    ("U0.6", "void_fraction_y16.5"): (0.027, 0.034),
    ("U0.6", "void_fraction_y31.625"): (0.057, 0.060),
}
ROUNDING = 0.0005 + 1e-9  # the table gives three decimals


def _second_code_entries() -> list[DataFile]:
    registry = load_registry("muller")
    assert registry is not None
    return [e for e in registry.files if e.kind == "second_code"]


def test_registry_names_sedifoam_as_a_second_code_in_its_own_folder() -> None:
    entries = _second_code_entries()
    assert len(entries) == 7 and {e.code for e in entries} == {"sediFoam"}
    assert all(e.file.startswith("sediFoam/") and "/sets_bench/" in e.upstream for e in entries)
    experiment = [e for e in load_registry("muller").files if e.kind == "experiment"]  # type: ignore[union-attr]
    assert len(experiment) == 7 and all("/" not in e.file for e in experiment)
    good = entries[0].model_dump()
    with pytest.raises(ValidationError, match="lives in sediFoam/"):  # never beside the data
        DataFile.model_validate({**good, "file": "U0.9_voidfraction_y16.4mm.csv"})
    with pytest.raises(ValidationError, match="names its code"):
        DataFile.model_validate({**good, "code": None})


@needs_upstream
def test_registry_hashes_are_those_of_the_upstream_files_and_of_the_csvs() -> None:
    assert UPSTREAM is not None
    for entry in _second_code_entries():
        raw = (UPSTREAM / entry.upstream).read_bytes()
        assert hashlib.sha256(raw).hexdigest() == entry.upstream_sha256, entry.upstream
        csv = two_column_csv(raw.decode(), entry.columns, entry.file)
        assert hashlib.sha256(csv.encode()).hexdigest() == entry.sha256, entry.file
        assert csv.splitlines()[0] == ",".join(entry.columns)


@pytest.fixture(scope="module")
def data_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A data directory as `harness data fetch` fills it (the registry's conversion of the
    upstream byte copies, each checked against its SHA-256; test_data_fetch.py runs the
    download itself)."""
    if UPSTREAM is None:
        pytest.skip("no copy of the upstream files (validation-data/upstream)")
    root = tmp_path_factory.mktemp("data")
    for entry in load_registry("muller").files:  # type: ignore[union-attr]
        text = two_column_csv((UPSTREAM / entry.upstream).read_text(), entry.columns, entry.file)
        assert hashlib.sha256(text.encode()).hexdigest() == entry.sha256
        target = root / "muller" / entry.file
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_text(text)
    return root


def test_both_codes_against_the_mri_on_4_to_40_mm_as_in_the_issue(data_dir: Path) -> None:
    rows = compare_results(json.loads((EVIDENCE / "results.json").read_text()), data_dir)
    got = {(r["run_id"], r["name"]): r for r in rows}
    assert set(got) == set(ISSUE_TABLE)
    for key, (sedifoam, ours) in ISSUE_TABLE.items():
        r = got[key]
        assert r["range_m"] == list(COMMON_RANGE_M)
        assert abs(r["second_code"]["rms_difference"] - sedifoam) <= ROUNDING, (key, r["second_code"]["rms_difference"])
        assert abs(r["this_code"]["rms_difference"] - ours) <= ROUNDING, (key, r["this_code"]["rms_difference"])
        assert r["second_code"]["fraction_inside_ci"] is None  # sediFoam gives no CI
        assert r["n_points_in_range"] == r["this_code"]["n_points"] == r["second_code"]["n_points"] >= 19
        assert r["second_code"]["label"] == SEDIFOAM_LABEL and r["second_code"]["file"].startswith("muller/sediFoam/")


def test_the_committed_comparison_is_what_the_code_computes(data_dir: Path) -> None:
    committed = json.loads((EVIDENCE / "muller" / "second_code.json").read_text())["comparisons"]
    fresh = compare_results(json.loads((EVIDENCE / "results.json").read_text()), data_dir)
    assert len(committed) == len(fresh) == 7
    for c, f in zip(committed, fresh):
        for code in ("this_code", "second_code"):
            for k in ("rms_difference", "mean_bias", "n_points"):
                assert c[code][k] == pytest.approx(f[code][k], rel=1e-12, abs=0), (c["name"], code, k)
    command = (EVIDENCE / "muller" / "command").read_text()
    assert "python -m postproc.second_code cases/baselines/validation/results.json" in command


def test_the_figure_draws_it_as_a_simulation(tmp_path: Path) -> None:
    from report.evidence import load_evidence

    ev = load_evidence(["muller"], tmp_path)["muller"]
    assert ev.second_code is not None and len(ev.second_code.figures) == 2 and ev.figures == ev.second_code.figures
    from report.evidence_figures import code_comparison_figure

    results = json.loads((EVIDENCE / "results.json").read_text())
    comparisons = json.loads((EVIDENCE / "muller" / "second_code.json").read_text())["comparisons"]
    run = next(r for r in results["runs"] if r["run_id"] == "U0.9")
    panels = [(next(q for q in run["quantities"] if q["name"] == c["name"]), c) for c in comparisons
              if c["run_id"] == "U0.9"]
    _, caption, axes = code_comparison_figure("muller", "U0.9", panels, ev.provenance, ev.second_code.provenance, tmp_path)
    assert len(axes) == 5
    for ax in axes:
        lines = {line.get_label(): line for line in ax.get_lines()}
        second, experiment = lines[SEDIFOAM_LABEL], lines["experiment (MRI)"]
        assert second.get_linestyle() == "-." and second.get_marker() in ("None", "", None)  # a line, not points
        assert experiment.get_linestyle() == "None" and experiment.get_marker() == "o"
        assert second.get_color() != experiment.get_markeredgecolor()
    assert "second simulation" in caption and "not data" in caption and "4–40 mm" in caption


@pytest.mark.integration  # a whole report build
@pytest.mark.timeout(1800)
def test_the_report_labels_it_as_a_simulation(tmp_path: Path) -> None:
    from fixtures.report_html import without_nobr
    from fixtures.synthetic_campaign import write_campaign
    from harness.postprocess import ensure_results
    from report.build import build_report

    campaign = write_campaign(tmp_path / "smoke")
    ensure_results(campaign)
    html = without_nobr(build_report(campaign, tmp_path / "out", pdf=False).html.read_text())
    muller = html.split('<section id="case-muller"')[1].split("</section>")[0]
    evidence = muller.split('id="case-muller-campaign"')[0]
    section = evidence.split('id="case-muller-second-code"')[1]
    assert section.startswith(f">A second code: {SEDIFOAM_LABEL}</h4>")
    assert "drawn as a simulation (dash-dot line), never as data" in section
    assert "common range 4–40 mm" in section
    table = section.split("<tbody>")[1].split("</tbody>")[0]
    assert table.count("<tr") == 7
    row = next(r for r in re.findall(r"<tr>(.*?)</tr>", table) if "U0.9" in r and "void_fraction_y16.5" in r)
    assert "<td>0.040</td>" in row and "<td>0.021</td>" in row  # this project, sediFoam
    # the figures say "second simulation" and "not data"; the experiment's table never names it
    captions = re.findall(r"<figcaption>(.*?)</figcaption>", evidence)
    assert len(captions) == 2 and all("a second simulation, " + SEDIFOAM_LABEL in c and "not data" in c
                                      for c in captions)
    experiment_table = evidence.split("Agreement of the committed runs with the experiment")[1].split("</table>")[0]
    assert "sediFoam" not in experiment_table

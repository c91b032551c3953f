"""Extension points: a new case is a folder, and each list of names lives in one place.

Cases are found from `cases/*/spec.yaml` (harness.spec.case_spec.case_names), ordered by
`report_chapter`; the coupling's model names (harness/spec/coupling_models.py) and the
monitor types (contracts/monitor_types.py) are the ones the C++ classes register and
the ones the spec validation and the post-processing dispatch use.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from contracts.monitor_types import BOX_ROW_MONITORS, FIELD_MONITORS, MONITOR_TYPES, TYPE_MONITORS
from harness.spec import coupling_models
from harness.spec.case_spec import CASES_DIR, REPO_ROOT, TIERS, SpecError, Tiers, case_names, validate_spec
from postproc.run_results import BUILDERS
from standin.runs import STANDIN

SRC = REPO_ROOT / "coupling" / "src"


def type_names(folder: Path) -> set[str]:
    """TypeName("...") of every class under a model family's folder, its base class excepted."""
    names = set()
    for path in folder.rglob("*.[CH]"):
        names.update(re.findall(r'TypeName\("(\w+)"\)', path.read_text()))
    return names


@pytest.mark.parametrize("names, folder, base", [
    (coupling_models.DRAG_MODELS, "cfdDemCoupling/dragModels", "dragModel"),
    (coupling_models.HEAT_TRANSFER_MODELS, "cfdDemThermal/heatTransferModels", "heatTransferModel"),
    (coupling_models.ADSORPTION_MODELS, "cfdDemThermal/adsorptionModels", "adsorptionModel"),
    (MONITOR_TYPES, "cfdDemCoupling/monitors", "couplingMonitor"),
])
def test_model_names_are_the_classes_the_coupling_registers(names: tuple[str, ...], folder: str, base: str) -> None:
    assert set(names) == type_names(SRC / folder) - {base}
    assert len(set(names)) == len(names)


def test_solver_names_are_the_applications() -> None:
    apps = {p.name for p in (REPO_ROOT / "coupling" / "applications").iterdir() if p.is_dir()}
    assert set(coupling_models.SOLVERS) <= apps


def test_monitor_types_feed_the_postproc_dispatch() -> None:
    assert set(BUILDERS) == set(MONITOR_TYPES)
    assert set(BOX_ROW_MONITORS) | set(TYPE_MONITORS) | set(FIELD_MONITORS) == set(MONITOR_TYPES)


def test_spec_validation_takes_its_names_from_the_lists() -> None:
    spec = yaml.safe_load((CASES_DIR / "muller" / "spec.yaml").read_text())
    for name in coupling_models.DRAG_MODELS:
        spec["gas"]["drag_model"] = name
        assert validate_spec(spec, "muller/spec.yaml").gas.drag_model == name
    spec["gas"]["drag_model"] = "Gidaspow"
    with pytest.raises(SpecError, match="gas.drag_model"):
        validate_spec(spec, "muller/spec.yaml")
    spec = yaml.safe_load((CASES_DIR / "muller" / "spec.yaml").read_text())
    spec["monitors"][0]["type"] = "gasVelocity"
    with pytest.raises(SpecError, match=r"monitors\.0\.type|monitors\[0\]\.type"):
        validate_spec(spec, "muller/spec.yaml")
    assert TIERS == tuple(Tiers.model_fields) == ("smoke", "nightly", "validation", "release")


def test_case_names_follow_the_report_chapters(tmp_path: Path) -> None:
    for name, chapter in (("zeta", 1), ("alpha", 9), ("beta", 2), ("gamma", None)):
        (tmp_path / name).mkdir()
        (tmp_path / name / "spec.yaml").write_text("title: x\n" + ("" if chapter is None else f"report_chapter: {chapter}\n"))
    (tmp_path / "baselines").mkdir()  # a folder without spec.yaml is not a case
    assert case_names(tmp_path) == ("zeta", "beta", "alpha", "gamma")
    assert case_names(CASES_DIR) == ("muller", "link", "goldschmidt", "patil", "li_janssen")


def _harness(args: list[str], env: dict[str, str], cwd: Path) -> subprocess.CompletedProcess[str]:
    proc = subprocess.run([sys.executable, "-m", "harness", *args], env=env, cwd=cwd, capture_output=True,
                          text=True, timeout=3000, check=False)
    assert proc.returncode == 0, f"harness {' '.join(args)}:\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}"
    return proc


@pytest.mark.integration
@pytest.mark.timeout(3600)
def test_a_sixth_case_folder_goes_through_generate_run_postproc_and_report(tmp_path: Path) -> None:
    """A sixth case is a new folder in a scratch copy of cases/ (here a copy of Müller's
    spec named `bubbling_bed`, chapter 8): generate writes it, the stand-in solver runs it
    through `harness run`, postproc reads its monitors and the report has its chapter,
    all without a change of code. Its name sorts before `muller`, its chapter after."""
    cases = tmp_path / "cases"
    shutil.copytree(CASES_DIR, cases)
    text = (CASES_DIR / "muller" / "spec.yaml").read_text()
    text = re.sub(r"^case: muller$", "case: bubbling_bed", text, count=1, flags=re.M)
    text = re.sub(r"^title: .*$", "title: A sixth bubbling bed", text, count=1, flags=re.M)
    text = re.sub(r"^report_chapter: 3$", "report_chapter: 8", text, count=1, flags=re.M)
    (cases / "bubbling_bed").mkdir()
    (cases / "bubbling_bed" / "spec.yaml").write_text(text)
    assert case_names(cases)[-1] == "bubbling_bed"
    env = {**os.environ, "HARNESS_CASES_DIR": str(cases), "HARNESS_DATA_DIR": str(tmp_path / "no-data")}

    listed = _harness(["cases", "--tier", "smoke"], env, tmp_path)
    assert "bubbling_bed" in listed.stdout
    campaign = tmp_path / "campaign"
    _harness(["generate", "--tier", "smoke", "--case", "bubbling_bed", "--out", str(campaign)], env, tmp_path)
    runs = sorted(p.parent for p in (campaign / "bubbling_bed").glob("*/run.json"))
    assert [r.name for r in runs] == ["U0.6", "U0.9"]

    # The stand-in solver instead of blockMesh and cfdDemFoam: it writes every monitor
    # of run.json with its type's columns (contracts/RUN_FOLDER.md).
    for run in runs:
        manifest = json.loads((run / "run.json").read_text())
        assert manifest["case"] == "bubbling_bed" and manifest["solver"] == "cfdDemFoam"
        manifest["commands"] = {"prepare": [[sys.executable, str(STANDIN), "--prepare"]],
                                "solve": [[sys.executable, str(STANDIN), "--step-sleep", "0"]]}
        (run / "run.json").write_text(json.dumps(manifest, indent=2))
    _harness(["run", "--tier", "smoke", "--campaign", str(campaign), "--no-calibration", "--no-progress"], env, tmp_path)
    state = json.loads((campaign / "campaign.json").read_text())
    assert sorted(state["runs"]) == ["bubbling_bed/U0.6", "bubbling_bed/U0.9"]
    assert all(r["state"] == "finished" for r in state["runs"].values()), state["runs"]

    proc = subprocess.run([sys.executable, "-m", "postproc", str(campaign)], env=env, capture_output=True,
                          text=True, timeout=3000, check=False)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    results = json.loads((campaign / "results.json").read_text())
    run_results = {r["run_id"]: r for r in results["runs"]}
    assert sorted(run_results) == ["U0.6", "U0.9"]
    quantities = {q["name"] for q in run_results["U0.6"]["quantities"]}
    spec_monitors = yaml.safe_load(text)["monitors"]
    assert any(q.startswith("void_fraction") for q in quantities), quantities
    assert any(q.startswith("particle_vertical_velocity") for q in quantities), quantities
    assert len(quantities) >= len(spec_monitors)

    out = tmp_path / "report"
    _harness(["report", "--campaign", str(campaign), "--out", str(out), "--no-pdf"], env, tmp_path)
    html = (out / "index.html").read_text()
    assert "A sixth bubbling bed" in html and "bubbling_bed" in html

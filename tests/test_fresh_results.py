"""Fresh and complete results only (issue 21): a run that failed or stopped before its end
time is partial (postproc/completeness.py), a campaign made by another commit is stale
(postproc/provenance.py), `harness compare`, the report and the nightly history say so,
and `ensure_results` never reuses a results.json older than its inputs or made by another
commit (harness/postprocess.py). On synthetic campaigns post-processed by the real postproc."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from fixtures.synthetic_campaign import END_TIME, write_campaign
from harness.pipeline.history import night_entry
from harness.postprocess import ensure_results, staleness
from harness.regression.results_status import results_status
from postproc.campaign_results import campaign_results
from postproc.provenance import tree_commit

REPO_ROOT = Path(__file__).resolve().parent.parent


def _cut_monitors(run_dir: Path, last_time: float) -> None:
    """Every monitor of the run ends at ``last_time``, as when the solver died there."""
    for csv in (run_dir / "monitors").glob("*.csv"):
        lines = csv.read_text().splitlines()
        kept = [lines[0]] + [line for line in lines[1:] if float(line.split(",")[0]) <= last_time + 1e-9]
        csv.write_text("\n".join(kept) + "\n")


def _set_state(campaign: Path, run_id: str, state: str, exit_status: int) -> None:
    manifest = json.loads((campaign / "campaign.json").read_text())
    for entry in manifest["runs"]:
        if entry["run_id"] == run_id:
            entry.update(state=state, exit_status=exit_status)
    (campaign / "campaign.json").write_text(json.dumps(manifest))


@pytest.fixture
def died_halfway(tmp_path: Path) -> Path:
    """A synthetic smoke campaign whose Müller U0.9 run died at t = 0.5 s of its 1 s."""
    campaign = write_campaign(tmp_path / "smoke")
    _cut_monitors(campaign / "muller" / "U0.9", 0.5)
    _set_state(campaign, "U0.9", "failed", 137)
    campaign_results(campaign, progress=False)
    return campaign


def test_a_run_that_died_halfway_is_partial(died_halfway: Path) -> None:
    """Caught when the end-time rule or the state rule of postproc/completeness.py is removed."""
    results = json.loads((died_halfway / "results.json").read_text())
    run = next(r for r in results["runs"] if r["run_id"] == "U0.9")
    assert END_TIME == 1.0
    assert run["completeness"]["reasons"] == [
        "state failed, exit status 137",
        "monitors end at t = 0.5 s, before the end time 1 s (1 of 4 averaging batches)"]
    assert run["completeness"]["complete"] is False
    others = [r for r in results["runs"] if r["run_id"] != "U0.9"]
    assert all(r["completeness"]["complete"] for r in others) and len(others) == 14
    assert results["completeness"]["complete"] is False
    status = results_status(results)
    assert not status.passed and status.partial == [
        "muller/U0.9: state failed, exit status 137; monitors end at t = 0.5 s, before the end time 1 s "
        "(1 of 4 averaging batches)"]


def test_a_run_that_stopped_early_without_a_failed_state_is_partial(tmp_path: Path) -> None:
    """The time rule alone (state finished): the last batch of 4 is missing."""
    campaign = write_campaign(tmp_path / "smoke")
    _cut_monitors(campaign / "link" / "B2", 0.78)
    results = campaign_results(campaign, progress=False)
    run = next(r for r in results["runs"] if r["run_id"] == "B2")
    assert run["completeness"]["reasons"] == [
        "monitors end at t = 0.78 s, before the end time 1 s (2 of 4 averaging batches)"]
    # one sample interval short of the end is a complete run
    campaign = write_campaign(tmp_path / "again")
    _cut_monitors(campaign / "link" / "B2", 1.0 - 0.005)
    results = campaign_results(campaign, progress=False)
    assert next(r for r in results["runs"] if r["run_id"] == "B2")["completeness"]["complete"] is True


@pytest.mark.integration  # harness compare and harness report through the CLI
@pytest.mark.timeout(900)
def test_compare_and_the_report_say_partial_and_made_by_commit(died_halfway: Path, tmp_path: Path) -> None:
    """The synthetic campaign.json says commit 0123456789abcdef: not this tree's."""
    baseline = tmp_path / "baseline"
    baseline.mkdir()
    (baseline / "results.json").write_text((died_halfway / "results.json").read_text())
    proc = subprocess.run([sys.executable, "-m", "harness", "compare", "--campaign", str(died_halfway),
                           "--baseline", str(baseline)], capture_output=True, text=True, timeout=300, cwd=REPO_ROOT)
    assert proc.returncode in (0, 1), proc.stderr
    this_tree = (tree_commit()[0] or "unknown")[:10]
    assert (f"results: stale: campaign made by commit 0123456789 (this tree is {this_tree}): its runs were not "
            "rerun for this tree") in proc.stdout.splitlines()
    assert ("results: partial: 1 of 15 runs: muller/U0.9: state failed, exit status 137; monitors end at t = 0.5 s, "
            "before the end time 1 s (1 of 4 averaging batches)") in proc.stdout.splitlines()
    comparison = json.loads((died_halfway / "comparison.json").read_text())
    assert comparison["results_status"]["passed"] is False and comparison["results_status"]["stale"] is True

    out = tmp_path / "report"
    report = subprocess.run([sys.executable, "-m", "harness", "report", "--campaign", str(died_halfway), "--out",
                             str(out), "--no-pdf"], capture_output=True, text=True, timeout=600, cwd=REPO_ROOT)
    assert report.returncode == 0, report.stderr
    html = " ".join((out / "index.html").read_text().split())
    summary = html.split('<section id="summary">')[1].split("</section>")[0]
    # (the banner goes on with the monitor-file line when no run recorded a problem)
    runs_banner = re.search(r'id="verdict-runs">(.*?)</p>', summary)
    assert runs_banner and runs_banner.group(1).startswith(
        "Runs: FAIL, 14 of 15 runs finished; not finished: muller/U0.9 (failed)"), summary[:3000]
    assert (f'id="verdict-results">Results: FAIL, stale: campaign made by commit 0123456789 (this tree is '
            f"{this_tree}); its runs were not rerun for this tree | partial: muller/U0.9: state failed, exit status "
            "137; monitors end at t = 0.5 s, before the end time 1 s (1 of 4 averaging batches)</p>") in summary


def test_the_history_line_carries_each_check(died_halfway: Path) -> None:
    entry = night_entry(died_halfway, date="2026-12-24", commit="c0ffee", host="h", verdict_status=0)
    # read from the files: a failed run state, no verification.json, partial and stale results
    assert (entry.runs_verdict, entry.verification_verdict, entry.results_verdict) == ("fail", None, "fail")
    assert entry.failed_checks == ["runs", "results"]
    given = night_entry(died_halfway, date="2026-12-24", commit="c0ffee", host="h", verdict_status=1,
                        checks={"runs": "pass", "verification": "not run", "results": None})
    assert (given.runs_verdict, given.verification_verdict, given.results_verdict) == ("pass", "not run", "fail")
    assert json.loads(given.model_dump_json())["verification_verdict"] == "not run"


def _fresh(campaign: Path) -> dict[str, Any]:
    return json.loads((campaign / "results.json").read_text())["provenance"]


def test_staleness_reasons(tmp_path: Path) -> None:
    """Caught when ensure_results goes back to reusing any existing results.json."""
    campaign = write_campaign(tmp_path / "smoke")
    campaign_results(campaign, progress=False)
    made = _fresh(campaign)
    tree = (made["postprocessed_commit"], False)
    if made["postprocessed_dirty"] or tree[0] is None:
        # this checkout has uncommitted changes (or no git): every results.json is stale, and says why
        assert staleness(campaign, tree_commit()) is not None
        data = json.loads((campaign / "results.json").read_text())
        data["provenance"]["postprocessed_dirty"] = False
        (campaign / "results.json").write_text(json.dumps(data))
        tree = (tree[0] or "f" * 40, False)
        data["provenance"]["postprocessed_commit"] = tree[0]
        (campaign / "results.json").write_text(json.dumps(data))
    assert staleness(campaign, tree) is None
    assert staleness(campaign, ("deadbeef" * 5, False)) == \
        f"it was post-processed by commit {tree[0][:10]}, this tree is deadbeefde"
    assert staleness(campaign, (tree[0], True)) == \
        "the tree has uncommitted changes, so the code that made it may not be this code"
    monitor = campaign / "muller" / "U0.6" / "monitors" / "voidfraction_y16.5.csv"
    later = (campaign / "results.json").stat().st_mtime_ns + 1_000_000_000
    os.utime(monitor, ns=(later, later))
    assert staleness(campaign, tree) == \
        "1 of its input file(s) changed after it was written (first: muller/U0.6/monitors/voidfraction_y16.5.csv)"


def test_ensure_results_remakes_a_results_json_of_another_commit(tmp_path: Path,
                                                                  capsys: pytest.CaptureFixture[str]) -> None:
    campaign = write_campaign(tmp_path / "smoke")
    results = campaign_results(campaign, progress=False)
    results["provenance"]["postprocessed_commit"] = "0" * 40
    results["runs"] = results["runs"][:1]  # not what the run folders give
    (campaign / "results.json").write_text(json.dumps(results))
    ensure_results(campaign)
    remade = json.loads((campaign / "results.json").read_text())
    assert len(remade["runs"]) == 15 and remade["provenance"]["postprocessed_commit"] == tree_commit()[0]
    assert "post-processing" in capsys.readouterr().err
    # an old results.json without provenance (made before it was recorded) is remade too
    del remade["provenance"]
    (campaign / "results.json").write_text(json.dumps(remade))
    ensure_results(campaign)
    assert "provenance" in json.loads((campaign / "results.json").read_text())


def test_a_nan_void_fraction_is_a_recorded_problem(tmp_path: Path) -> None:
    """A void fraction is never empty: a nan sample is recorded (a Lagrangian box's is not).
    Caught when void_fraction_nan_problems is not called (the nan is then dropped silently)."""
    campaign = write_campaign(tmp_path / "smoke")
    csv = campaign / "muller" / "U0.6" / "monitors" / "voidfraction_y16.5.csv"
    lines = csv.read_text().splitlines()
    fields = lines[40].split(",")
    fields[3] = "nan"  # eps_2 at the 40th sample
    lines[40] = ",".join(fields)
    csv.write_text("\n".join(lines) + "\n")
    results = campaign_results(campaign, progress=False)
    run = next(r for r in results["runs"] if r["run_id"] == "U0.6")
    assert [p for p in run["problems"] if "nan" in p] == [
        "voidfraction_y16.5: monitors/voidfraction_y16.5.csv: 1 void-fraction sample(s) are nan in 1 line(s), "
        "first line 41 (eps_2): a void fraction is never empty, so this is a solver or write defect; those samples "
        "are left out of the batch means"]
    velocity = next(r for r in results["runs"] if r["case"] == "link")
    assert not [p for p in velocity["problems"] if "nan" in p]  # empty Lagrangian boxes are not problems

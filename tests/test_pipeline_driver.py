"""The pipeline driver behind `make report`, `make nightly` and `make release`
(harness/pipeline/driver.py): its exit-code policy and stage order as pure functions,
the composition with a runner that logs commands, and `harness pipeline` end to end
on a stand-in campaign."""

from __future__ import annotations

import json
import subprocess
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import pytest

from harness.pipeline.driver import (
    EXIT_FAILED,
    EXIT_NO_REPORT,
    Verdict,
    campaign_folder,
    exit_status,
    resolve,
    run_pipeline,
    stage_plan,
    verdict_of,
)
from harness.pipeline.night_checks import Check
from standin.runs import make_standin_run

# (verdict, mode, tier has a baseline) -> exit status, written out case by case.
EXIT_TABLE = [
    (Verdict.PASS, "exit", True, 0), (Verdict.FAIL, "exit", True, 1), (Verdict.NONE, "exit", True, 2),
    (Verdict.PASS, "exit", False, 0), (Verdict.FAIL, "exit", False, 1), (Verdict.NONE, "exit", False, 2),
    (Verdict.PASS, "exit-if-baseline", True, 0), (Verdict.FAIL, "exit-if-baseline", True, 1),
    (Verdict.NONE, "exit-if-baseline", True, 2), (Verdict.NONE, "exit-if-baseline", False, 0),
    (Verdict.PASS, "print", True, 0), (Verdict.FAIL, "print", True, 0), (Verdict.NONE, "print", False, 0),
]


@pytest.mark.parametrize(("verdict", "mode", "has_baseline", "expected"), EXIT_TABLE)
def test_exit_status_policy(verdict: Verdict, mode: str, has_baseline: bool, expected: int) -> None:
    assert exit_status(verdict, mode, has_baseline) == expected  # type: ignore[arg-type]
    passing = [Check("runs", "pass", ""), Check("verification", "not run", ""), Check("results", "pass", "")]
    assert exit_status(verdict, mode, has_baseline, passing) == expected  # type: ignore[arg-type]


@pytest.mark.parametrize("failed", ["runs", "verification", "results"])
@pytest.mark.parametrize(("verdict", "mode", "has_baseline"), [row[:3] for row in EXIT_TABLE])
def test_any_failed_check_fails_the_pipeline_in_every_mode(failed: str, verdict: Verdict, mode: str,
                                                             has_baseline: bool) -> None:
    """A failed run, verification or results check is exit status 1 whatever the regression
    verdict and mode: `make report` (print) too, after its report is written."""
    checks = [Check(name, "fail" if name == failed else "pass", "") for name in ("runs", "verification", "results")]
    assert exit_status(verdict, mode, has_baseline, checks) == EXIT_FAILED  # type: ignore[arg-type]


@pytest.mark.parametrize(("status", "verdict"), [(0, Verdict.PASS), (1, Verdict.FAIL), (2, Verdict.NONE),
                                                 (None, Verdict.NONE), (137, Verdict.NONE)])
def test_verdict_of_compare_status(status: int | None, verdict: Verdict) -> None:
    assert verdict_of(status) is verdict


def test_stage_plans() -> None:
    assert stage_plan("smoke", "local") == ("run", "verify", "postprocess", "compare", "report")
    assert stage_plan("release", "slurm") == ("submit", "wait", "verify", "postprocess", "compare", "report")
    # the night is in the history before its own report
    assert stage_plan("nightly", "local", verify=False) == ("run", "postprocess", "compare", "record night",
                                                            "bed states", "report")


def test_campaign_folders(tmp_path: Path) -> None:
    root = tmp_path / "nights"
    assert campaign_folder(tmp_path, "nightly", root=root, date="2026-12-16", commit="abc1234567") \
        == root / "2026-12-16-abc1234567"
    assert campaign_folder(tmp_path, "smoke", root=root, date="2026-12-16", commit="abc") \
        == tmp_path / "campaigns" / "smoke"


def fresh_results(commit: str = "c0ffee0000") -> dict[str, Any]:
    """A campaign results.json as postproc writes it for a whole campaign of this tree."""
    return {"schema": 1, "tier": "smoke", "runs": [{"case": "muller", "run_id": "U0.6", "state": "finished",
                                                   "quantities": []}],
            "failures": [],
            "completeness": {"complete": True, "n_runs": 1, "partial_runs": [], "unprocessed_run_folders": []},
            "provenance": {"campaign_commit": commit, "postprocessed_commit": commit, "same_commit": True,
                           "campaign_dirty": False, "postprocessed_dirty": False}}


class ScriptedRunner:
    """Logs each command; exits with the status given for the first word that matches, and
    writes what the stage writes: verify its verification.json (one check, passed when it
    exits 0), postproc the given results.json (default: fresh and complete)."""

    def __init__(self, statuses: dict[str, int] | None = None, results: dict[str, Any] | None = None) -> None:
        self.statuses = statuses or {}
        self.results = results if results is not None else fresh_results()
        self.calls: list[list[str]] = []

    def __call__(self, argv: Sequence[str]) -> int:
        words = list(argv)
        self.calls.append(words)
        status = next((s for word, s in self.statuses.items() if word in words), 0)
        if "verify" in words:
            target = Path(words[words.index("--json") + 1])
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_text(json.dumps([{"name": "check_1", "passed": status == 0}]))
        if words[1:3] == ["-m", "postproc"] and status in (0, 1):
            Path(words[3]).mkdir(parents=True, exist_ok=True)
            (Path(words[3]) / "results.json").write_text(json.dumps(self.results))
        return status

    def stages(self) -> list[str]:
        return [c[3] if c[2] == "harness" else c[2] for c in self.calls]


def _baseline(tmp_path: Path) -> Path:
    baseline = tmp_path / "baseline" / "results.json"
    baseline.parent.mkdir()
    baseline.write_text("{}")
    return baseline


def test_regression_fail_is_recorded_and_is_the_exit_status(tmp_path: Path) -> None:
    runner = ScriptedRunner({"compare": 1})
    p = resolve("nightly", "local", "exit", root=tmp_path / "nights", baseline=_baseline(tmp_path),
                repo=tmp_path)
    assert run_pipeline(p, run=runner) == 1
    assert runner.stages() == ["run", "verify", "postproc", "compare", "harness.pipeline.history", "calibrate",
                               "report"]
    assert runner.calls[4][4:] == ["--verdict-status", "1", "--runs", "pass", "--verification", "pass",
                                   "--results", "pass"]
    assert runner.calls[5][3:] == ["calibrate", "--bed-states-only", "--bed-states-from", str(p.campaign)]
    p_print = resolve("smoke", "local", "print", baseline=p.baseline, repo=tmp_path)
    assert run_pipeline(p_print, run=ScriptedRunner({"compare": 1})) == 0


def _campaign_with_a_failed_run(campaign: Path) -> None:
    """campaign.json as harness run leaves it when one of two runs failed."""
    from harness.execution.campaign_manifest import Manifest, atomic_write_json

    campaign.mkdir(parents=True, exist_ok=True)
    manifest = Manifest.model_validate({
        "schema": 1, "tier": "nightly", "git": {"commit": "c0ffee0000", "dirty": False}, "versions": {},
        "host": "h", "cores": 2, "started": "2026-12-24T01:00:00+00:00",
        "runs": {"muller/U0.6": {"case": "muller", "run_id": "U0.6", "state": "finished", "exit_status": 0},
                 "muller/U0.9": {"case": "muller", "run_id": "U0.9", "state": "failed", "exit_status": 137}}})
    atomic_write_json(campaign / "campaign.json", manifest.to_json())


PARTIAL = fresh_results() | {"completeness": {
    "complete": False, "n_runs": 1, "unprocessed_run_folders": [],
    "partial_runs": [{"case": "muller", "run_id": "U0.6", "reasons": [
        "monitors end at t = 0.14 s, before the end time 0.3 s (0 of 4 averaging batches)"]}]}}
STALE = fresh_results() | {"provenance": {"campaign_commit": "aaaa111111", "postprocessed_commit": "bbbb222222",
                                          "same_commit": False, "campaign_dirty": False,
                                          "postprocessed_dirty": False}}
# (failure, runner statuses, results.json, the pipeline's line for it, the history argument)
FAILURES = [
    ("run stage", {"run": 1}, None, "== runs: FAIL, `harness run` exited 1 (no campaign.json lists the runs)",
     ["--runs", "fail"]),
    ("failed run", {}, None, "== runs: FAIL, 1 of 2 runs finished; not finished: muller/U0.9 (failed, exit 137)",
     ["--runs", "fail"]),
    ("verification", {"verify": 1}, None,
     "== verification: FAIL, 0 of 1 checks passed; failed: check_1; `harness verify` exited 1",
     ["--verification", "fail"]),
    ("partial results", {}, PARTIAL, "== results: FAIL, partial: 1 of 1 runs: muller/U0.6: monitors end at "
     "t = 0.14 s, before the end time 0.3 s (0 of 4 averaging batches)", ["--results", "fail"]),
    ("stale results", {}, STALE, "== results: FAIL, stale: campaign made by commit aaaa111111 (this tree is "
     "bbbb222222): its runs were not rerun for this tree", ["--results", "fail"]),
    ("regression", {"compare": 1}, None, "== regression verdict: FAIL (see the report's regression chapter)",
     ["--verdict-status", "1"]),
]


@pytest.mark.parametrize(("failure", "statuses", "results", "line", "history_args"), FAILURES,
                         ids=[f[0] for f in FAILURES])
def test_every_failure_fails_the_night(tmp_path: Path, capsys: pytest.CaptureFixture[str], failure: str,
                                       statuses: dict[str, int], results: dict[str, Any] | None, line: str,
                                       history_args: list[str]) -> None:
    """Each failure alone: exit status 1, its own line, and its field in the history line.
    (Caught when run_pipeline drops the run or verify status again, as before issue 21: the
    run-stage, failed-run and verification cases then exit 0.)"""
    p = resolve("nightly", "local", "exit", root=tmp_path / "nights", baseline=_baseline(tmp_path), repo=tmp_path)
    if failure == "failed run":
        _campaign_with_a_failed_run(p.campaign)
    runner = ScriptedRunner(statuses, results)
    assert run_pipeline(p, run=runner) == 1
    out = capsys.readouterr().out
    assert line in out.splitlines(), out
    name = history_args[0].lstrip("-").replace("verdict-status", "regression")
    assert f"== night: FAIL ({name}); exit status 1" in out
    history = next(c for c in runner.calls if "harness.pipeline.history" in c)
    i = history.index(history_args[0])
    assert history[i:i + 2] == history_args


def test_a_night_without_failure_says_so(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    p = resolve("nightly", "local", "exit", root=tmp_path / "nights", baseline=_baseline(tmp_path), repo=tmp_path)
    assert run_pipeline(p, run=ScriptedRunner()) == 0
    out = capsys.readouterr().out
    for expected in ("== runs: PASS, the run stage exited 0", "== verification: PASS, 1 of 1 checks passed",
                     "== results: PASS, fresh and complete: 1 runs, made by commit c0ffee0000",
                     "== regression verdict: PASS", "== night: no failure; exit status 0"):
        assert expected in out, out


def test_failed_submit_skips_the_wait_but_not_the_report(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    runner = ScriptedRunner({"submit": 2})
    p = resolve("release", "slurm", "exit-if-baseline", campaign=tmp_path / "c", baseline=_baseline(tmp_path),
                repo=tmp_path)
    assert run_pipeline(p, run=runner) == EXIT_FAILED  # nothing ran: the runs failed
    assert runner.stages() == ["submit", "verify", "postproc", "compare", "report"]
    out, err = capsys.readouterr()
    assert "== stage submit failed: `harness submit --scheduler slurm --tier release" in err and "exited 2" in err
    assert "== runs: FAIL, `harness submit` exited 2 (no campaign.json lists the runs)" in out


def test_stage_failures_name_the_stage_the_command_and_where_to_look(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    campaign = tmp_path / "c"
    runner = ScriptedRunner({"run": 1, "verify": 1, "report": 2})
    p = resolve("smoke", "local", "print", campaign=campaign, baseline=tmp_path / "none.json", repo=tmp_path)
    # the report is the one stage that stops the pipeline, whatever the mode
    assert run_pipeline(p, run=runner) == EXIT_NO_REPORT
    out, err = capsys.readouterr()
    assert f"== stage run failed: `harness run --tier smoke --campaign {campaign}` exited 1" in err
    assert f"each run's log.* in its folder under {campaign}" in err
    assert f"== stage verify failed: `harness verify --json {campaign / 'verification.json'}` exited 1" in err
    assert f"== stage report failed: `harness report --campaign {campaign}` exited 2" in err
    assert "regression verdict" not in out  # nothing claimed about a report that is not there


def test_without_a_baseline_an_earlier_comparison_is_removed(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    campaign = tmp_path / "c"
    campaign.mkdir()
    (campaign / "comparison.json").write_text('{"passed": true}')
    runner = ScriptedRunner()
    p = resolve("smoke", "local", "exit", campaign=campaign, baseline=tmp_path / "none.json", repo=tmp_path,
                verify=False)
    assert run_pipeline(p, run=runner) == 2
    assert runner.stages() == ["run", "postproc", "report"] and not (campaign / "comparison.json").exists()
    out = capsys.readouterr().out
    assert f"== no baseline {tmp_path / 'none.json'}: no regression comparison" in out
    assert "== verification: not run, the physics verification was skipped" in out
    assert "== regression verdict: none (no baseline or bad input)" in out
    assert f"== report: {tmp_path / 'report' / 'out' / 'c' / 'index.html'} (and report.pdf)" in out


def _pipeline(campaign: Path, baseline: Path, mode: str, out: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "harness", "pipeline", "smoke", "--campaign", str(campaign), "--baseline",
         str(baseline), "--on-regression", mode, "--no-verify", "--no-calibration", "--no-pdf",
         "--report-out", str(out)],
        capture_output=True, text=True, timeout=600)


@pytest.mark.integration  # runs stand-in campaigns through the CLI, post-processing and reports
@pytest.mark.timeout(900)
def test_harness_pipeline_on_a_stand_in_campaign(tmp_path: Path) -> None:
    campaign = tmp_path / "campaign"
    averaging = {"discard": 0.1, "batch_length": 0.05, "n_batches": 4}
    for run_id in ("U0.6", "U0.9"):
        make_standin_run(campaign, "muller", run_id, end_time=0.3, averaging=averaging)
    out = tmp_path / "out"

    first = _pipeline(campaign, tmp_path / "none.json", "exit", out)
    assert first.returncode == 2, first.stdout + first.stderr
    assert f"== smoke campaign (local) in {campaign}" in first.stdout
    assert "2 run(s) finished now" in first.stdout
    assert "== regression verdict: none" in first.stdout and (out / "index.html").is_file()
    results = json.loads((campaign / "results.json").read_text())
    assert [q["name"] for q in results["runs"][0]["quantities"]] == ["void_fraction_probe", "void_fraction_bed"]
    assert _pipeline(campaign, tmp_path / "none.json", "exit-if-baseline", out).returncode == 0

    same = tmp_path / "same.json"
    same.write_text(json.dumps(results))
    passed = _pipeline(campaign, same, "exit", out)
    assert passed.returncode == 0, passed.stdout + passed.stderr
    assert "2 were already finished" in passed.stdout and "== regression verdict: PASS" in passed.stdout
    assert json.loads((campaign / "comparison.json").read_text())["passed"] is True

    # a baseline whose U0.6 void fraction is 0.1 higher everywhere: the campaign regressed
    for q in results["runs"][0]["quantities"]:
        q["mean"] = [m + 0.1 for m in q["mean"]]
    shifted = tmp_path / "shifted.json"
    shifted.write_text(json.dumps(results))
    failed = _pipeline(campaign, shifted, "exit", out)
    assert failed.returncode == 1, failed.stdout + failed.stderr
    assert "== regression verdict: FAIL (see the report's regression chapter)" in failed.stdout
    assert json.loads((campaign / "comparison.json").read_text())["passed"] is False
    assert _pipeline(campaign, shifted, "print", out).returncode == 0

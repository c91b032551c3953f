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

import pytest

from harness.pipeline.driver import (
    EXIT_NO_REPORT,
    Verdict,
    campaign_folder,
    exit_status,
    resolve,
    run_pipeline,
    stage_plan,
    verdict_of,
)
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


@pytest.mark.parametrize(("status", "verdict"), [(0, Verdict.PASS), (1, Verdict.FAIL), (2, Verdict.NONE),
                                                 (None, Verdict.NONE), (137, Verdict.NONE)])
def test_verdict_of_compare_status(status: int | None, verdict: Verdict) -> None:
    assert verdict_of(status) is verdict


def test_stage_plans() -> None:
    assert stage_plan("smoke", "local") == ("run", "verify", "compare", "report")
    assert stage_plan("release", "slurm") == ("submit", "wait", "verify", "compare", "report")
    # the night is in the history before its own report
    assert stage_plan("nightly", "local", verify=False) == ("run", "compare", "postprocess", "record night",
                                                            "bed states", "report")


def test_campaign_folders(tmp_path: Path) -> None:
    root = tmp_path / "nights"
    assert campaign_folder(tmp_path, "nightly", root=root, date="2026-12-16", commit="abc1234567") \
        == root / "2026-12-16-abc1234567"
    assert campaign_folder(tmp_path, "smoke", root=root, date="2026-12-16", commit="abc") \
        == tmp_path / "campaigns" / "smoke"


class ScriptedRunner:
    """Logs each command; exits with the status given for the first word that matches."""

    def __init__(self, statuses: dict[str, int] | None = None) -> None:
        self.statuses = statuses or {}
        self.calls: list[list[str]] = []

    def __call__(self, argv: Sequence[str]) -> int:
        words = list(argv)
        self.calls.append(words)
        return next((s for word, s in self.statuses.items() if word in words), 0)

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
    assert runner.stages() == ["run", "verify", "compare", "postproc", "harness.pipeline.history", "calibrate",
                               "report"]
    assert runner.calls[4][-2:] == ["--verdict-status", "1"]
    assert runner.calls[5][3:] == ["calibrate", "--bed-states-only", "--bed-states-from", str(p.campaign)]
    p_print = resolve("smoke", "local", "print", baseline=p.baseline, repo=tmp_path)
    assert run_pipeline(p_print, run=ScriptedRunner({"compare": 1})) == 0


def test_failed_submit_skips_the_wait_but_not_the_report(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    runner = ScriptedRunner({"submit": 2})
    p = resolve("release", "slurm", "exit-if-baseline", campaign=tmp_path / "c", baseline=_baseline(tmp_path),
                repo=tmp_path)
    assert run_pipeline(p, run=runner) == 0
    assert runner.stages() == ["submit", "verify", "compare", "report"]
    err = capsys.readouterr().err
    assert "== stage submit failed: `harness submit --scheduler slurm --tier release" in err and "exited 2" in err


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
    assert runner.stages() == ["run", "report"] and not (campaign / "comparison.json").exists()
    out = capsys.readouterr().out
    assert f"== no baseline {tmp_path / 'none.json'}: no regression comparison" in out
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

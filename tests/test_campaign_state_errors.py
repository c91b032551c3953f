"""Every command that reads campaign state (status, run, submit, report, compare) answers a
missing, cut-short or non-JSON campaign.json or run.json with one line naming the file
and what is wrong, exit status 2, and leaves the campaign folder as it was."""

from __future__ import annotations

import hashlib
import json
import shutil
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import pytest
from standin.runs import make_standin_run

from harness.execution.integrity import CampaignStateError, check_campaign_state

REPO_ROOT = Path(__file__).resolve().parent.parent
# The CLI end to end on a stand-in campaign (40 harness subprocesses): integration,
# not part of `make test-fast`; the fixture runs the stand-in solver, slow on a loaded machine.
pytestmark = [pytest.mark.integration, pytest.mark.timeout(900)]
RUN = "muller/U0.6"


def _harness(*args: str, timeout: float = 300) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "harness", *args], capture_output=True, text=True,
                          timeout=timeout, cwd=REPO_ROOT)


@pytest.fixture(scope="module")
def finished(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A campaign of two stand-in runs that `harness run` has finished."""
    campaign = tmp_path_factory.mktemp("state") / "smoke"
    make_standin_run(campaign, "muller", "U0.6", end_time=0.1)
    make_standin_run(campaign, "muller", "U0.9", end_time=0.1)
    proc = _harness("run", "--tier", "smoke", "--campaign", str(campaign), "--no-progress")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert json.loads((campaign / "campaign.json").read_text())["runs"][RUN]["state"] == "finished"
    return campaign


def _cut_short(path: Path) -> None:
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])


def _not_json(path: Path) -> None:
    path.write_text("tier: smoke\nruns: [muller/U0.6]\n")


def _empty(path: Path) -> None:
    path.write_bytes(b"")


def _missing(path: Path) -> None:
    path.unlink()


CORRUPTIONS: dict[str, tuple[Callable[[Path], None], str]] = {
    "cut_short": (_cut_short, "before the JSON is complete"),
    "not_json": (_not_json, "not valid JSON"),
    "empty": (_empty, "empty file"),
    "missing": (_missing, "missing"),
}
FILES = {"campaign.json": "campaign.json", "run.json": f"{RUN}/run.json"}


def _snapshot(folder: Path) -> dict[str, str]:
    """Every file and folder below ``folder`` with a hash of its content."""
    return {str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest() if p.is_file() else "dir"
            for p in sorted(folder.rglob("*"))}


def _command(name: str, campaign: Path, out: Path) -> list[str]:
    return {
        "status": ["status", "--campaign", str(campaign)],
        "run": ["run", "--tier", "smoke", "--campaign", str(campaign), "--no-progress"],
        "submit": ["submit", "--tier", "smoke", "--scheduler", "slurm", "--campaign", str(campaign)],
        "report": ["report", "--campaign", str(campaign), "--out", str(out), "--no-pdf"],
        "compare": ["compare", "--campaign", str(campaign), "--baseline", str(out)],
    }[name]


@pytest.mark.parametrize("command", ["status", "run", "submit", "report", "compare"])
@pytest.mark.parametrize("which", list(FILES))
@pytest.mark.parametrize("corruption", list(CORRUPTIONS))
def test_bad_state_file_is_one_line_exit_2_and_changes_nothing(
    finished: Path, tmp_path: Path, command: str, which: str, corruption: str
) -> None:
    campaign = tmp_path / "smoke"
    shutil.copytree(finished, campaign)
    damage, words = CORRUPTIONS[corruption]
    target = campaign / FILES[which]
    damage(target)
    before = _snapshot(campaign)
    out = tmp_path / "out"

    proc = _harness(*_command(command, campaign, out))

    assert proc.returncode == 2, proc.stdout + proc.stderr
    lines = proc.stderr.splitlines()
    assert len(lines) == 1, proc.stderr
    assert lines[0].startswith(f"harness {command}: ") and FILES[which] in lines[0] and words in lines[0], lines[0]
    assert "Traceback" not in proc.stdout and proc.stdout == ""
    assert _snapshot(campaign) == before
    assert not out.exists()


def test_truncated_harness_run_json_is_one_line_too(finished: Path, tmp_path: Path) -> None:
    campaign = tmp_path / "smoke"
    shutil.copytree(finished, campaign)
    _cut_short(campaign / RUN / "harness-run.json")
    before = _snapshot(campaign)
    proc = _harness("status", "--campaign", str(campaign))
    assert proc.returncode == 2 and len(proc.stderr.splitlines()) == 1, proc.stderr
    assert f"{RUN}/harness-run.json: not valid JSON" in proc.stderr
    assert _snapshot(campaign) == before


def test_manifest_with_wrong_content_is_named(finished: Path, tmp_path: Path) -> None:
    campaign = tmp_path / "smoke"
    shutil.copytree(finished, campaign)
    manifest = json.loads((campaign / "campaign.json").read_text())
    manifest["runs"][RUN]["state"] = "exploded"
    (campaign / "campaign.json").write_text(json.dumps(manifest))
    with pytest.raises(CampaignStateError, match=r"campaign.json: key 'runs.muller/U0.6.state'"):
        check_campaign_state(campaign)
    check_campaign_state(campaign, harness_schema=False)  # the report reads it loosely


def test_fresh_and_finished_campaigns_pass(finished: Path, tmp_path: Path) -> None:
    check_campaign_state(finished)
    fresh = tmp_path / "fresh"
    make_standin_run(fresh, "muller", "U0.6")
    check_campaign_state(fresh)  # generated, never run: no campaign.json yet, and that is fine
    (fresh / "muller" / "U0.6" / "run.json").unlink()
    check_campaign_state(fresh)  # nothing says a run should be there


def test_listed_run_folder_gone_is_named(finished: Path, tmp_path: Path) -> None:
    campaign = tmp_path / "smoke"
    shutil.copytree(finished, campaign)
    shutil.rmtree(campaign / "muller" / "U0.9")
    with pytest.raises(CampaignStateError, match=r"muller/U0.9/run.json: missing \(campaign.json lists this run\)"):
        check_campaign_state(campaign)

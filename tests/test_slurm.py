"""`harness submit` and `harness status` against a real one-node Slurm cluster.

The runs are stand-in runs (tests/standin) going through the same code path as the
coupled solver's: job array -> harness.execution.task -> prepare once, solve.
"""

from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path

import pytest
from slurm_cluster import SlurmCluster, slurm_cluster  # noqa: F401  (fixture)
from standin.runs import expected_sample_times, make_standin_run, monitor_times

from harness.execution.run_state import latest_written_time
from harness.execution.slurm import batch_script, check_time_limit

REPO_ROOT = Path(__file__).resolve().parent.parent
WAIT_S = 90


def harness(cluster: SlurmCluster, *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "harness", *args], capture_output=True,
                          text=True, env=cluster.env, cwd=REPO_ROOT, timeout=60)


def wait_until_done(cluster: SlurmCluster, campaign: Path, n_runs: int) -> list[dict]:
    deadline = time.monotonic() + WAIT_S
    while True:
        proc = harness(cluster, "status", "--campaign", str(campaign), "--json")
        assert proc.returncode == 0, proc.stderr
        rows = json.loads(proc.stdout)
        done = [r for r in rows if r["state"] in ("finished", "failed")
                and r["scheduler"] not in ("PENDING", "RUNNING", "COMPLETING")]
        if len(rows) == n_runs and len(done) == n_runs:
            return rows
        if time.monotonic() > deadline:
            squeue = subprocess.run(["squeue"], capture_output=True, text=True, env=cluster.env)
            pytest.fail(f"runs not done after {WAIT_S} s: {rows}\n{squeue.stdout}\n"
                        + cluster.log_tails())
        time.sleep(1.0)


@pytest.mark.slurm
def test_submit_job_array_and_resubmit_only_unfinished(
    slurm_cluster: SlurmCluster, tmp_path: Path  # noqa: F811
) -> None:
    campaign = tmp_path / "campaign"
    runs = [make_standin_run(campaign, "muller", "U0.6", end_time=0.3),
            make_standin_run(campaign, "link", "B1", end_time=0.2, monitor_intervals={"v": 0.04})]

    proc = harness(slurm_cluster, "submit", "--tier", "smoke", "--scheduler", "slurm",
                   "--partition", "debug", "--time", "00:05:00", "--campaign", str(campaign))
    assert proc.returncode == 0, proc.stdout + proc.stderr
    manifest = json.loads((campaign / "campaign.json").read_text())
    assert len(manifest["submissions"]) == 1
    job_id = manifest["submissions"][0]["job_id"]
    assert job_id.isdigit()
    assert {r["job_id"] for r in manifest["runs"].values()} == {f"{job_id}_0", f"{job_id}_1"}
    script = (campaign / manifest["submissions"][0]["script"]).read_text()
    assert "#SBATCH --array=0-1" in script and "harness.execution.task" in script

    rows = wait_until_done(slurm_cluster, campaign, 2)
    assert all(r["state"] == "finished" for r in rows), rows
    manifest = json.loads((campaign / "campaign.json").read_text())
    for run_dir in runs:
        spec = json.loads((run_dir / "run.json").read_text())
        record = manifest["runs"][f"{spec['case']}/{spec['run_id']}"]
        assert record["state"] == "finished" and record["exit_status"] == 0, record
        assert record["job_id"].startswith(f"{job_id}_") and record["host"]
        for monitor in spec["monitors"]:
            assert monitor_times(run_dir / monitor["file"]) == expected_sample_times(
                spec["end_time"], monitor["interval"])
        assert (run_dir / "timing.json").is_file()
        task = record["job_id"].split("_")[1]
        out = (campaign / "slurm" / f"{job_id}_{task}.out").read_text()
        assert f"{spec['case']}/{spec['run_id']}: finished" in out
    assert manifest["ended"] is not None

    table = harness(slurm_cluster, "status", "--campaign", str(campaign))
    assert table.returncode == 0 and "2 finished" in table.stdout, table.stdout

    # Nothing left to do: no new job.
    again = harness(slurm_cluster, "submit", "--tier", "smoke", "--campaign", str(campaign))
    assert again.returncode == 0 and "nothing to submit" in again.stdout, again.stdout
    assert len(json.loads((campaign / "campaign.json").read_text())["submissions"]) == 1

    # A run that is not finished (here: a new one) is the only one submitted next time.
    extra = make_standin_run(campaign, "patil", "75g_1.343", end_time=0.2)
    third = harness(slurm_cluster, "submit", "--tier", "smoke", "--campaign", str(campaign))
    assert third.returncode == 0, third.stdout + third.stderr
    manifest = json.loads((campaign / "campaign.json").read_text())
    assert manifest["submissions"][1]["runs"] == ["patil/75g_1.343"]
    rows = wait_until_done(slurm_cluster, campaign, 3)
    assert all(r["state"] == "finished" for r in rows), rows
    assert monitor_times(extra / "monitors/probe.csv") == expected_sample_times(0.2, 0.02)
    for run_dir in runs:  # the first two were not run again
        assert json.loads((run_dir / "harness-run.json").read_text())["attempts"] == 1
    # The job's tasks timed the node's calibration once (campaign.json's host).
    hosts = json.loads((campaign / "calibration.json").read_text())["hosts"]
    assert set(hosts) == {json.loads((campaign / "campaign.json").read_text())["runs"]["muller/U0.6"]["host"]}


def test_batch_script_maps_array_index_to_run(tmp_path: Path) -> None:
    runs = [tmp_path / "a" / "r 1", tmp_path / "b" / "r2"]
    script = batch_script(tmp_path, runs, job_name="harness-smoke", ntasks=2,
                          time_limit="00:10:00", partition=None, python="/venv/bin/python")
    path = tmp_path / "s.sbatch"
    path.write_text(script.replace("exec ", "echo "))
    for index, run_dir in enumerate(runs):
        out = subprocess.run(["bash", str(path)], capture_output=True, text=True, check=True,
                             env={"SLURM_ARRAY_TASK_ID": str(index), "PATH": "/usr/bin:/bin"})
        assert out.stdout.split() == ["/venv/bin/python", "-m", "harness.execution.task",
                                      *str(run_dir).split(), "--campaign", str(tmp_path)]
    assert "#SBATCH --ntasks=2" in script and "--partition" not in script
    # Each task first times the node's calibration (a failure does not stop the run).
    assert f"-m harness.cost.machine_calibration --campaign {tmp_path}" in script
    assert "harness.cost.machine_calibration" not in batch_script(tmp_path, runs, job_name="j", ntasks=1, time_limit="00:01:00",
                                                     partition=None, calibrate=False)


def test_time_limit_is_checked() -> None:
    assert check_time_limit("01:30:00") == "01:30:00"
    assert check_time_limit("2-00:00:00") == "2-00:00:00"
    with pytest.raises(ValueError, match="HH:MM:SS"):
        check_time_limit("90 minutes")


@pytest.mark.slurm
def test_cancelled_job_resumes_on_resubmit(
    slurm_cluster: SlurmCluster, tmp_path: Path  # noqa: F811
) -> None:
    campaign = tmp_path / "campaign"
    run_dir = make_standin_run(campaign, "muller", "U0.9", end_time=2.0, write_interval=0.1,
                               step_sleep=0.02)
    proc = harness(slurm_cluster, "submit", "--tier", "smoke", "--campaign", str(campaign))
    assert proc.returncode == 0, proc.stdout + proc.stderr
    job_id = json.loads((campaign / "campaign.json").read_text())["submissions"][0]["job_id"]

    deadline = time.monotonic() + WAIT_S
    while latest_written_time(run_dir) < 0.3:
        assert time.monotonic() < deadline, "the job never got going\n" + slurm_cluster.log_tails()
        time.sleep(0.2)
    subprocess.run(["scancel", job_id], check=True, env=slurm_cluster.env)
    rows = wait_until_done(slurm_cluster, campaign, 1)
    assert rows[0]["state"] == "failed" and "interrupted" in rows[0]["failure"], rows
    restart = latest_written_time(run_dir)
    assert 0.3 <= restart < 2.0

    again = harness(slurm_cluster, "submit", "--tier", "smoke", "--campaign", str(campaign))
    assert again.returncode == 0 and "1 run(s)" in again.stdout, again.stdout + again.stderr
    rows = wait_until_done(slurm_cluster, campaign, 1)
    assert rows[0]["state"] == "finished", rows
    assert rows[0]["attempts"] == 2
    assert f"startTime {restart:.6g}," in (run_dir / "log.standinFoam").read_text()
    for name, interval in (("probe", 0.02), ("bed", 0.05)):
        assert monitor_times(run_dir / "monitors" / f"{name}.csv") == expected_sample_times(
            2.0, interval)
    assert (run_dir / "prepare-calls.txt").read_text().count("prepare") == 1


@pytest.mark.parametrize(
    ("state", "alive", "scheduler", "shown"),
    [
        ("running", True, "RUNNING", "running"),
        ("running", False, "-", "failed"),  # local run killed with its harness
        ("running", None, "RUNNING", "running"),  # on another node, still queued
        ("running", None, "gone", "failed"),  # node lost / SIGKILL after scancel
        ("pending", False, "PENDING", "pending"),
        ("pending", False, "CANCELLED", "failed"),
        ("pending", False, "-", "pending"),  # never submitted
        ("finished", False, "gone", "finished"),
    ],
)
def test_effective_state(state: str, alive: bool | None, scheduler: str, shown: str) -> None:
    from harness.execution.campaign_manifest import RunState
    from harness.execution.status import effective_state

    result, failure = effective_state(RunState(state), alive, scheduler, None)
    assert result.value == shown
    assert (failure is not None) == (shown != state)

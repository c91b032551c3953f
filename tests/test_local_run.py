"""`harness run` on campaigns of stand-in runs: completion, failure isolation,
scheduling within the cores, progress output, and no rerun of finished runs."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
from standin.runs import expected_sample_times, make_standin_run, monitor_times

from harness.execution.logwatch import LogWatcher, divergence_in_line, time_in_line


REPO_ROOT = Path(__file__).resolve().parent.parent


def harness_run(campaign: Path, *extra: str, timeout: float = 90,
                env: dict[str, str] | None = None) -> subprocess.CompletedProcess[str]:
    # Stand-in runs: the machine calibration (real liggghts + icoFoam) is not
    # what these tests are about; tests/test_calibration.py runs it.
    return subprocess.run(
        [sys.executable, "-m", "harness", "run", "--tier", "smoke", "--campaign", str(campaign),
         "--no-calibration", *extra],
        capture_output=True, text=True, timeout=timeout, cwd=REPO_ROOT, env=env,
    )


def manifest(campaign: Path) -> dict:
    return json.loads((campaign / "campaign.json").read_text())


@pytest.mark.integration  # runs a stand-in campaign through harness run
def test_campaign_runs_to_the_end(tmp_path: Path) -> None:
    runs = [make_standin_run(tmp_path, "muller", "U0.6"),
            make_standin_run(tmp_path, "muller", "U0.9", end_time=0.3),
            make_standin_run(tmp_path, "link", "B1", monitor_intervals={"v": 0.03}, end_time=0.3)]
    proc = harness_run(tmp_path, "--no-progress")
    assert proc.returncode == 0, proc.stdout + proc.stderr

    data = manifest(tmp_path)
    assert data["tier"] == "smoke"
    assert data["ended"] is not None and data["started"] <= data["ended"]
    assert set(data["runs"]) == {"muller/U0.6", "muller/U0.9", "link/B1"}
    for run_dir in runs:
        spec = json.loads((run_dir / "run.json").read_text())
        record = data["runs"][f"{spec['case']}/{spec['run_id']}"]
        assert record["state"] == "finished" and record["exit_status"] == 0
        assert record["wall_time_s"] > 0 and record["attempts"] == 1
        for monitor in spec["monitors"]:
            assert monitor_times(run_dir / monitor["file"]) == expected_sample_times(
                spec["end_time"], monitor["interval"])
        assert (run_dir / "timing.json").is_file()
        assert (run_dir / "prepare-calls.txt").read_text().count("prepare") == 1
        state = json.loads((run_dir / "harness-run.json").read_text())
        assert state["prepared"] is True and state["state"] == "finished"


@pytest.mark.integration  # runs a stand-in campaign through harness run
def test_failed_runs_are_recorded_and_the_others_go_on(tmp_path: Path) -> None:
    failing = {
        "exit": (["--crash-at", "0.1"], "solver exit status 1"),
        "segv": (["--crash-at", "0.1", "--crash-signal"], "killed by signal SIGSEGV"),
        "nan": (["--nan-at", "0.1"], "NaN in solver output"),
        "courant": (["--courant-at", "0.1"], "Courant number blow-up"),
        "fatal": (["--fatal-at", "0.1"], "FOAM FATAL ERROR"),
    }
    for run_id, (args, _) in failing.items():
        # Long enough that a diverging run which keeps going is visibly cut short.
        make_standin_run(tmp_path, "bad", run_id, solver_args=args, end_time=1.0)
    good = make_standin_run(tmp_path, "good", "ok", end_time=0.3)

    proc = harness_run(tmp_path, "--no-progress")
    assert proc.returncode == 1, proc.stdout + proc.stderr
    runs = manifest(tmp_path)["runs"]
    assert runs["good/ok"]["state"] == "finished"
    assert monitor_times(good / "monitors/probe.csv") == expected_sample_times(0.3, 0.02)
    for run_id, (_, reason) in failing.items():
        record = runs[f"bad/{run_id}"]
        assert record["state"] == "failed", run_id
        assert reason in record["failure"], (run_id, record["failure"])
        # The stored tail is the end of that run's own log, and it is printed too.
        log_lines = [ln for ln in (tmp_path / "bad" / run_id / "log.standinFoam").read_text()
                     .splitlines() if ln.strip()]
        assert record["log_tail"].splitlines() == log_lines[-30:], run_id
        assert "Time = " in record["log_tail"]
        assert f"bad/{run_id}: FAILED" in proc.stderr
        assert record["log_tail"].splitlines()[-1] in proc.stderr
    table = subprocess.run([sys.executable, "-m", "harness", "status", "--campaign",
                            str(tmp_path)], capture_output=True, text=True, check=True).stdout
    rows = {line.split()[0]: line.split() for line in table.splitlines()[1:-1]}
    assert rows["good/ok"][1:3] == ["finished", "-"] and rows["good/ok"][4:7] == ["0.3", "/", "0.3"]
    assert rows["bad/exit"][1] == "failed" and rows["bad/exit"][4] == "0.1"
    assert table.splitlines()[-1] == "5 failed, 1 finished"
    # A diverging solver that keeps going is stopped, not left to run to the end.
    for run_id in ("nan", "courant"):
        times = monitor_times(tmp_path / "bad" / run_id / "monitors/probe.csv")
        assert max(times) < 1.0, run_id


@pytest.mark.integration  # runs a stand-in campaign through harness run
def test_finished_runs_are_not_redone(tmp_path: Path) -> None:
    run_dir = make_standin_run(tmp_path, "muller", "U0.6", end_time=0.2)
    assert harness_run(tmp_path, "--no-progress").returncode == 0
    log_before = (run_dir / "log.standinFoam").read_text()
    proc = harness_run(tmp_path, "--no-progress")
    assert proc.returncode == 0, proc.stderr
    assert (run_dir / "log.standinFoam").read_text() == log_before
    assert (run_dir / "prepare-calls.txt").read_text().count("prepare") == 1
    assert manifest(tmp_path)["runs"]["muller/U0.6"]["attempts"] == 1


def _intervals(run_dirs: list[Path]) -> list[tuple[float, float]]:
    timings = [json.loads((r / "timing.json").read_text()) for r in run_dirs]
    return sorted((t["started_epoch"], t["ended_epoch"]) for t in timings)


@pytest.mark.integration  # runs a stand-in campaign through harness run
def test_runs_share_the_cores_by_their_ranks(tmp_path: Path) -> None:
    serial = [make_standin_run(tmp_path / "serial", "c", f"r{i}", end_time=0.3, step_sleep=0.03)
              for i in range(2)]
    assert harness_run(tmp_path / "serial", "--cores", "2", "--no-progress").returncode == 0
    (a0, a1), (b0, _) = _intervals(serial)
    assert b0 < a1, "two 1-rank runs on 2 cores should run at the same time"

    wide = [make_standin_run(tmp_path / "wide", "c", f"r{i}", end_time=0.3, step_sleep=0.03, np=2)
            for i in range(2)]
    assert harness_run(tmp_path / "wide", "--cores", "2", "--no-progress").returncode == 0
    (_, a1), (b0, _) = _intervals(wide)
    assert b0 >= a1, "two 2-rank runs on 2 cores must not overlap"


@pytest.mark.integration  # runs a stand-in campaign through harness run
def test_progress_to_a_pipe_is_plain_periodic_lines(tmp_path: Path) -> None:
    # stdout and stderr are pipes here: no bar, no carriage return, no cursor code,
    # but a line with the simulated time every interval.
    make_standin_run(tmp_path, "muller", "U0.6", end_time=1.2, step_sleep=0.05)
    env = {**os.environ, "HARNESS_PROGRESS_INTERVAL_S": "0.3"}
    proc = harness_run(tmp_path, env=env)
    assert proc.returncode == 0, proc.stderr
    output = proc.stdout + proc.stderr
    assert "\r" not in output and "\x1b[" not in output, repr(output[-2000:])
    run_lines = [m for m in re.finditer(r"^muller/U0\.6: +(\d+)% ([\d.e+-]+)/1\.2 s \(\d+ s elapsed\)$",
                                        proc.stderr, re.M)]
    simulated = [float(m.group(2)) for m in run_lines]
    assert len(simulated) >= 3, proc.stderr  # start, at least one periodic line, end
    assert simulated == sorted(simulated) and simulated[-1] == pytest.approx(1.2)
    assert any(0.0 < t < 1.2 for t in simulated), simulated
    assert re.search(r"^campaign: 100% 1/1 run ", proc.stderr, re.M), proc.stderr


@pytest.mark.integration  # runs a stand-in campaign through harness run
def test_commands_that_cannot_start_or_prepare_that_fails(tmp_path: Path) -> None:
    missing = make_standin_run(tmp_path, "x", "missing")
    spec = json.loads((missing / "run.json").read_text())
    spec["commands"]["solve"] = [["cfdDemFoamThatIsNotBuilt", "-parallel"]]
    (missing / "run.json").write_text(json.dumps(spec))
    bad_prepare = make_standin_run(tmp_path, "x", "prepare")
    spec = json.loads((bad_prepare / "run.json").read_text())
    spec["commands"]["prepare"] = [[sys.executable, "-c", "print('no mesh'); raise SystemExit(4)"]]
    (bad_prepare / "run.json").write_text(json.dumps(spec))

    proc = harness_run(tmp_path, "--no-progress")
    assert proc.returncode == 1
    runs = manifest(tmp_path)["runs"]
    assert runs["x/missing"]["failure"].startswith("cannot start cfdDemFoamThatIsNotBuilt")
    assert runs["x/prepare"]["failure"].startswith("prepare step ")
    assert runs["x/prepare"]["exit_status"] == 4 and "no mesh" in runs["x/prepare"]["log_tail"]
    # The solve step did not run after a failed prepare, and prepare is not marked done.
    assert not (bad_prepare / "log.standinFoam").exists()
    assert json.loads((bad_prepare / "harness-run.json").read_text())["prepared"] is False


@pytest.mark.integration  # runs a stand-in campaign through harness run
def test_an_empty_campaign_is_generated_first(tmp_path: Path) -> None:
    import importlib.util

    if importlib.util.find_spec("harness.run_folder.generate") is None:
        from harness.execution.discover import GenerateUnavailable, campaign_runs

        with pytest.raises(GenerateUnavailable, match="generate_campaign"):
            campaign_runs(tmp_path, "smoke", case="muller")
        return
    from harness.execution.discover import campaign_runs

    runs = campaign_runs(tmp_path, "smoke", case="muller")
    assert runs and all((r / "run.json").is_file() for r in runs)
    assert {json.loads((r / "run.json").read_text())["case"] for r in runs} == {"muller"}
    assert campaign_runs(tmp_path, "smoke", case="muller") == runs  # not generated twice
    only = campaign_runs(tmp_path, "smoke", case="muller", run_id="U0.6")
    assert [json.loads((r / "run.json").read_text())["run_id"] for r in only] == ["U0.6"]
    assert campaign_runs(tmp_path, "smoke", case="muller", run_id="U9.9") == []


# --- log reading (pure functions) -------------------------------------------

@pytest.mark.parametrize(
    ("line", "reason"),
    [
        ("Courant Number mean: 0.2 max: 0.85", None),
        ("Courant Number mean: 3e3 max: 1.2e5", "Courant number blow-up"),
        ("Courant Number mean: nan max: nan", "Courant number blow-up"),
        ("smoothSolver:  Solving for Ux, Initial residual = -nan, Final residual = -nan", "NaN"),
        ("DILUPBiCG:  Solving for p, Initial residual = NaN", "NaN"),
        ("--> FOAM FATAL IO ERROR:", "solver error"),
        ("Create mesh for time = 0 (monitor 'nanoprobe' and the word Nancy are fine)", None),
        ("ExecutionTime = 1.5 s  ClockTime = 2 s", None),
    ],
)
def test_divergence_in_line(line: str, reason: str | None) -> None:
    found = divergence_in_line(line)
    if reason is None:
        assert found is None
    else:
        assert found is not None and reason in found


def test_time_lines_and_growing_log(tmp_path: Path) -> None:
    assert time_in_line("Time = 0.0125") == 0.0125
    assert time_in_line("ExecutionTime = 3.2 s  ClockTime = 4 s") is None
    log = tmp_path / "log.solver"
    log.write_text("Time = 0.01\n\nTime = 0.0")
    watcher = LogWatcher(log)
    watcher.poll()
    assert watcher.sim_time == 0.01  # "Time = 0.0" is not a whole line yet
    with open(log, "a") as f:
        f.write("2\nExecutionTime = 1 s\n")
    watcher.poll()
    assert watcher.sim_time == 0.02 and watcher.divergence is None

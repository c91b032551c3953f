"""The whole cost of a run (issue 22): cpu_time.json and timing.json add up every
segment of a resumed run, from the best source each segment left (segments.py).
The real kill-and-resume is in test_job_lock.py's integration test."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from harness.execution import segments


def _segment(attempt: int, start: float, times: list[float], cpu: float | None, clock: float | None,
             end: bool = False) -> str:
    lines = [segments.segment_start_line(start).rstrip("\n"),
             f"// harness: mpirun -np 2 cfdDemFoam -parallel (attempt {attempt}, 2026-12-24T20:0{attempt}:00+00:00, host vm)"]
    for t in times:
        lines += [f"Time = {t:g}", "", "DEM: 10 steps"]
        if cpu is not None:
            lines.append(f"ExecutionTime = {cpu * t / times[-1]:.2f} s  ClockTime = {round(clock * t / times[-1])} s")
    if end:
        lines.append("End")
    return "\n".join(lines) + "\n"


def _run(tmp_path: Path) -> Path:
    run = tmp_path / "run"
    run.mkdir()
    log = (
        # attempt 1: killed with its task (a shutdown) at t = 0.05, last write 0.03
        _segment(1, 0.0, [0.01, 0.02, 0.03, 0.04, 0.05], cpu=40.0, clock=50.0)
        # attempt 2: stopped by SIGTERM (the task measured it) at 0.07, last write 0.06
        + "// harness: resume: removed processor0/0.07 (no writeComplete)\n"
        + _segment(2, 0.03, [0.04, 0.05, 0.06, 0.07], cpu=30.0, clock=35.0)
        # attempt 3: finished
        + _segment(3, 0.06, [0.07, 0.08, 0.09, 0.1], cpu=20.0, clock=22.0, end=True)
    )
    (run / "log.cfdDemFoam").write_text(log)
    return run


def test_segments_add_up_with_their_sources(tmp_path: Path) -> None:
    run = _run(tmp_path)
    solver = {"wall_time_s": 21.5, "dem_s": 10.0, "gas_s": 8.0, "coupling_s": 2.0, "io_s": 1.0,
              "n_gas_steps": 4, "n_dem_steps": 40, "start_time": 0.06, "end_time": 0.1,
              "per_rank": {"wall_time_s": [21.5, 21.4]}, "peak_rss_mb": [100, 101]}
    ledger = segments.account(run, 2, finished=False, latest_time=0.06,
                              exact={2: {"wall_s": 36.2, "wall_source": "harness", "cpu_s": 70.5,
                                         "cpu_source": "harness"}})
    # before the last attempt: 1 from its log, 2 exact
    by = {s["attempt"]: s for s in ledger["segments"]}
    assert by[1]["wall_source"] == "log" and by[1]["wall_s"] == 50.0
    assert by[1]["cpu_source"].startswith("log") and by[1]["cpu_s"] == pytest.approx(80.0)
    assert by[2]["wall_source"] == "harness" and by[2]["cpu_s"] == 70.5
    assert by[1]["gas_steps"] == 5 and by[1]["gas_steps_kept"] == 3  # 0.04, 0.05 were redone
    assert by[2]["gas_steps_kept"] == 3  # up to 0.06, the latest write now
    assert not (run / "timing.json").exists()  # no segment ended normally: none is made up
    ledger = segments.account(run, 2, finished=True, latest_time=0.1,
                              exact={3: {"wall_s": 23.0, "wall_source": "harness", "cpu_s": 44.0,
                                         "cpu_source": "harness", "solver": solver}})
    by = {s["attempt"]: s for s in ledger["segments"]}
    assert by[2]["wall_source"] == "harness" and by[2]["wall_s"] == 36.2  # kept across rebuilds
    assert by[3]["wall_source"] == "timing.json" and by[3]["wall_s"] == 21.5
    assert ledger["wall_s"] == pytest.approx(50.0 + 36.2 + 21.5)
    assert ledger["cpu_s"] == pytest.approx(80.0 + 70.5 + 44.0)
    cpu_file = json.loads((run / "cpu_time.json").read_text())
    assert cpu_file["cpu_s"] == ledger["cpu_s"] and len(cpu_file["segments"]) == 3
    timing = json.loads((run / "timing.json").read_text())
    assert timing["wall_time_s"] == pytest.approx(107.7)
    assert timing["n_gas_steps"] == 13 and timing["n_gas_steps_kept"] == 10  # 0.01 ... 0.1 once each
    assert timing["split_wall_s"] == 21.5 and timing["dem_s"] == 10.0 and timing["split_n_gas_steps"] == 4
    assert timing["start_time"] == 0.0 and timing["last_segment"] == solver
    assert timing["peak_rss_mb"] == [100, 101] and len(timing["segments"]) == 3
    # the solver's file is not mistaken for a fresh one once rewritten
    assert segments.fresh_solver_timing(run, 0.0) is None


def test_a_log_without_segment_lines_counts_steps_before_the_next_start(tmp_path: Path) -> None:
    """Logs of runs before this change have no 'segment starts at' line."""
    run = _run(tmp_path)
    log = run / "log.cfdDemFoam"
    log.write_text("".join(l for l in log.read_text().splitlines(keepends=True) if "segment starts" not in l))
    ledger = segments.account(run, 2, finished=True, latest_time=0.1)
    kept = [s["gas_steps_kept"] for s in ledger["segments"]]
    assert kept == [3, 3, 4]


def test_wall_time_of_postproc_is_the_total(tmp_path: Path) -> None:
    from postproc.run_results import wall_time

    run = _run(tmp_path)
    segments.account(run, 2, finished=True, latest_time=0.1,
                     exact={3: {"wall_s": 23.0, "cpu_s": 44.0, "solver": {"wall_time_s": 21.5, "n_gas_steps": 4}}})
    assert wall_time(run) == pytest.approx(50.0 + 35.0 + 21.5)


def test_an_old_format_ledger_is_carried_as_one_segment(tmp_path: Path) -> None:
    """A run resumed by this harness after attempts of one before segments existed: its
    cpu_time.json is {"cpu_s": X} (every earlier attempt's CPU seconds, added up) and
    harness-run.json has their wall time; both become one segment, whose attempts' log
    segments are not counted a second time."""
    run = _run(tmp_path)
    log = run / "log.cfdDemFoam"
    text = log.read_text()
    third = text.index(segments.segment_start_line(0.06))
    # the two old attempts wrote no 'segment starts' line
    log.write_text("".join(l for l in text[:third].splitlines(keepends=True) if "segment starts" not in l)
                   + text[third:])
    (run / "cpu_time.json").write_text(json.dumps({"cpu_s": 151.25}) + "\n")
    prior = segments.Prior(attempts=2, wall_s=88.5)
    ledger = segments.account(run, 2, finished=False, latest_time=0.06, prior=prior)  # attempt 3 starts
    assert len(ledger["segments"]) == 2  # the carried one and attempt 3's (its log is already there)
    old = ledger["segments"][0]
    assert old["attempts"] == [1, 2] and old["cpu_s"] == 151.25 and old["wall_s"] == 88.5
    assert old["cpu_source"] == segments.LEGACY_CPU_SOURCE and old["wall_source"] == segments.LEGACY_WALL_SOURCE
    assert old["gas_steps"] == 9 and old["gas_steps_kept"] == 6  # 0.01-0.05 then 0.04-0.07, kept to 0.03 and 0.06
    solver = {"wall_time_s": 21.5, "n_gas_steps": 4, "dem_s": 10.0}
    ledger = segments.account(run, 2, finished=True, latest_time=0.1, prior=prior,
                              exact={3: {"wall_s": 23.0, "wall_source": "harness", "cpu_s": 44.0,
                                         "cpu_source": "harness", "solver": solver}})
    by = {s["attempt"]: s for s in ledger["segments"]}
    assert sorted(by) == [2, 3] and by[2]["cpu_s"] == 151.25 and by[3]["wall_source"] == "timing.json"
    assert ledger["cpu_s"] == pytest.approx(151.25 + 44.0)
    assert ledger["wall_s"] == pytest.approx(88.5 + 21.5)
    timing = json.loads((run / "timing.json").read_text())
    assert timing["wall_time_s"] == pytest.approx(110.0)
    assert timing["n_gas_steps"] == 13 and timing["n_gas_steps_kept"] == 10
    # read back without a Prior (a later attempt): the carried segment stays as it is
    again = segments.account(run, 2, finished=True, latest_time=0.1)
    assert again == ledger

"""Monitor CSVs are read strictly (contracts/RESULTS.md, "Monitor problems"): every kind of
corruption is a recorded problem naming file, line and reason; a cut-off last line is
dropped with a note, anything else leaves that monitor out of the statistics."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from postproc.run_results import run_results
from postproc.monitors import read_monitor

VOID = "monitors/voidfraction_y16.5.csv"
TEMP = "monitors/meanTemperature.csv"
N_BOX = 3


def _run(root: Path) -> Path:
    """A run with a 3-box void fraction monitor (0.01 s) and a bed temperature monitor."""
    run_dir = root / "muller" / "U0.6"
    (run_dir / "monitors").mkdir(parents=True)
    manifest = {
        "schema": 1, "case": "muller", "run_id": "U0.6", "tier": "smoke", "end_time": 1.0,
        "averaging": {"discard": 0.2, "batch_length": 0.2, "n_batches": 4},
        "monitors": [
            {"name": "voidfraction_y16.5", "type": "gasVolumeFraction", "file": VOID, "interval": 0.01,
             "elevation": 0.0165, "x_centres": [0.005, 0.015, 0.025]},
            {"name": "meanTemperature", "type": "particleScalarMean", "file": TEMP, "interval": 0.01,
             "field": "temperature"},
        ],
    }
    (run_dir / "run.json").write_text(json.dumps(manifest))
    rng = np.random.default_rng(3)
    t = np.round(np.arange(1, 101) * 0.01, 10)
    rows = ["time," + ",".join(f"eps_{k}" for k in range(N_BOX))]
    rows += [f"{ti:.10g}," + ",".join(f"{v:.6f}" for v in 0.5 + 0.05 * rng.standard_normal(N_BOX)) for ti in t]
    (run_dir / VOID).write_text("\n".join(rows) + "\n")
    temps = ["time,n,mean_temperature"] + [f"{ti:.10g},100,{300 + ti:.6f}" for ti in t]
    (run_dir / TEMP).write_text("\n".join(temps) + "\n")
    return run_dir


def _lines(run_dir: Path) -> list[str]:
    return (run_dir / VOID).read_text().splitlines()


def _write(run_dir: Path, lines: list[str], end: str = "\n") -> None:
    (run_dir / VOID).write_text("\n".join(lines) + end)


def _void(result: dict) -> dict | None:
    return next((q for q in result["quantities"] if q["name"] == "void_fraction_y16.5"), None)


def _assert_excluded(result: dict, line: int, words: str) -> None:
    """The void fraction monitor is out of the statistics, with a problem on ``line``."""
    assert _void(result) is None
    assert result["excluded_monitors"] == ["voidfraction_y16.5"]
    entries = [p for p in result["monitor_problems"] if p["monitor"] == "voidfraction_y16.5"]
    assert entries and entries[0]["file"] == VOID and entries[0]["line"] == line
    assert entries[0]["action"] == "excluded" and words in entries[0]["reason"], entries
    text = next(p for p in result["problems"] if p.startswith("voidfraction_y16.5:"))
    assert f"{VOID} line {line}" in text and words in text and "excluded from the statistics" in text
    # the other monitor of the run is still averaged
    assert any(q["name"] == "mean_particle_temperature" for q in result["quantities"])


def test_clean_files_have_no_problem(tmp_path: Path) -> None:
    result = run_results(_run(tmp_path))
    assert result["problems"] == [] and result["monitor_problems"] == [] and result["excluded_monitors"] == []
    assert _void(result) is not None


def test_non_numeric_value(tmp_path: Path) -> None:
    run_dir = _run(tmp_path)
    lines = _lines(run_dir)
    fields = lines[9].split(",")
    fields[2] = "abc"
    lines[9] = ",".join(fields)  # file line 10
    _write(run_dir, lines)
    _assert_excluded(run_results(run_dir), 10, "'abc' in column eps_1 is not a number")


def test_empty_field_is_not_a_missing_value(tmp_path: Path) -> None:
    run_dir = _run(tmp_path)
    lines = _lines(run_dir)
    lines[40] = lines[40].rsplit(",", 1)[0] + ","  # file line 41, last cell empty
    _write(run_dir, lines)
    _assert_excluded(run_results(run_dir), 41, "'' in column eps_2 is not a number")


def test_wrong_column_count(tmp_path: Path) -> None:
    run_dir = _run(tmp_path)
    lines = _lines(run_dir)
    lines[11] = lines[11].rsplit(",", 1)[0]  # file line 12: one field short, line end intact
    lines[20] = lines[20] + ",0.5"  # file line 21: one field too many
    _write(run_dir, lines)
    result = run_results(run_dir)
    _assert_excluded(result, 12, f"{N_BOX} fields, the header has {N_BOX + 1}")
    assert [p["line"] for p in result["monitor_problems"]] == [12, 21]


def test_sample_time_not_increasing(tmp_path: Path) -> None:
    run_dir = _run(tmp_path)
    lines = _lines(run_dir)
    # the issue's example: after the last sample (t = 1.0) a row from t = 0.5 again
    _write(run_dir, lines + ["0.5," + ",".join(["0.4"] * N_BOX)])
    _assert_excluded(run_results(run_dir), 102, "sample time 0.5 does not follow 1")


def test_repeated_sample_time(tmp_path: Path) -> None:
    run_dir = _run(tmp_path)
    lines = _lines(run_dir)
    _write(run_dir, lines[:51] + [lines[50]] + lines[51:])  # file line 52 repeats t = 0.5
    _assert_excluded(run_results(run_dir), 52, "sample time 0.5 does not follow 0.5")


def test_appended_garbage_line_of_the_issue(tmp_path: Path) -> None:
    run_dir = _run(tmp_path)
    _write(run_dir, _lines(run_dir) + ["1.2,abc,def"])
    result = run_results(run_dir)
    _assert_excluded(result, 102, f"3 fields, the header has {N_BOX + 1}")


def test_cut_off_last_line_is_dropped_with_a_note(tmp_path: Path) -> None:
    clean = run_results(_run(tmp_path / "clean"))
    run_dir = _run(tmp_path / "cut")
    # a kill mid-write: the next row started, no line end, fewer fields
    (run_dir / VOID).write_text((run_dir / VOID).read_text() + "1.01,0.51,0.4")
    result = run_results(run_dir)
    assert result["excluded_monitors"] == []
    [entry] = result["monitor_problems"]
    assert entry == {"monitor": "voidfraction_y16.5", "file": VOID, "line": 102, "action": "line_dropped",
                     "reason": f"last line cut off mid-write (3 of {N_BOX + 1} fields, no line end)"}
    [text] = result["problems"]
    assert f"{VOID} line 102" in text and "line dropped" in text
    # the statistics are those of the file without the cut-off line
    assert _void(result)["mean"] == _void(clean)["mean"] and _void(result)["ci95"] == _void(clean)["ci95"]


@pytest.mark.parametrize("tail", ["1.01,0.51,0.4,0.4", "1.01,0.51,0.4,0.4e-"])
def test_unterminated_last_line_is_always_dropped(tmp_path: Path, tail: str) -> None:
    """Complete fields but no line end: the last number may be cut short (0.4e-05 -> 0.4),
    so the row is not used; a number cut to something unparsable says so."""
    run_dir = _run(tmp_path)
    (run_dir / VOID).write_text((run_dir / VOID).read_text() + tail)
    table = read_monitor(run_dir / VOID, VOID)
    assert table.frame is not None and len(table.frame) == 100
    [problem] = table.problems
    assert problem.line == 102 and not problem.excluded
    assert ("not a number" if tail.endswith("e-") else "may be cut short") in problem.reason


def test_cut_off_line_and_other_corruption_both_recorded(tmp_path: Path) -> None:
    run_dir = _run(tmp_path)
    lines = _lines(run_dir)
    lines[4] = lines[4].replace(",", ",x", 1)  # file line 5
    _write(run_dir, lines + ["1.01,0.5"], end="")
    result = run_results(run_dir)
    actions = [(p["line"], p["action"]) for p in result["monitor_problems"]]
    assert actions == [(102, "line_dropped"), (5, "excluded")]
    assert result["excluded_monitors"] == ["voidfraction_y16.5"]


def test_many_bad_rows_are_listed_then_counted(tmp_path: Path) -> None:
    run_dir = _run(tmp_path)
    lines = _lines(run_dir)
    for i in range(10, 30):
        lines[i] = lines[i] + ",9"
    _write(run_dir, lines)
    problems = read_monitor(run_dir / VOID, VOID).problems
    assert [p.line for p in problems[:5]] == [11, 12, 13, 14, 15]
    assert problems[5].line is None and "15 more rows" in problems[5].reason and len(problems) == 6


def test_missing_file_is_recorded_with_its_name(tmp_path: Path) -> None:
    run_dir = _run(tmp_path)
    (run_dir / VOID).unlink()
    result = run_results(run_dir)
    assert result["excluded_monitors"] == ["voidfraction_y16.5"]
    [entry] = result["monitor_problems"]
    assert entry["file"] == VOID and entry["line"] is None and "missing" in entry["reason"]


def test_long_first_row_and_short_row_that_balance_are_both_found(tmp_path: Path) -> None:
    """The comma total is right, and pandas would read a long first row as an index."""
    run_dir = _run(tmp_path)
    lines = _lines(run_dir)
    lines[1] = lines[1] + ",0.5"  # file line 2: one field too many
    lines[30] = lines[30].rsplit(",", 1)[0]  # file line 31: one field short
    _write(run_dir, lines)
    problems = read_monitor(run_dir / VOID, VOID).problems
    assert [(p.line, p.excluded) for p in problems] == [(2, True), (31, True)]


def test_blank_line_inside_the_file(tmp_path: Path) -> None:
    run_dir = _run(tmp_path)
    lines = _lines(run_dir)
    _write(run_dir, lines[:60] + [""] + lines[60:])
    _assert_excluded(run_results(run_dir), 61, f"1 field, the header has {N_BOX + 1}")

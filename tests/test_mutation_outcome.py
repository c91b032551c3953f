"""The mutation check's verdicts (tests/mutation_outcome.py) on real pytest runs:
small planted test files run with the mutation check's own pytest command, so that
only a failed assertion is "caught" and a fixture error, a timeout, a crash or a
wall-time test never is."""

from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

import mutation_check
from mutation_outcome import MutationOutcome, classify, problems_from_junit

PYTEST_INI = """[pytest]
markers =
    wall_time: judges a measured wall time
"""


def _run_planted(tmp_path: Path, body: str) -> MutationOutcome:
    (tmp_path / "pytest.ini").write_text(PYTEST_INI)
    (tmp_path / "test_planted.py").write_text(textwrap.dedent(body))
    junit = tmp_path / "report.junit.xml"
    cmd = mutation_check.pytest_command(("test_planted.py",), junit)
    status = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, check=False).returncode
    return classify(status, junit.read_text() if junit.is_file() else None)


def test_a_failed_assertion_is_caught_with_its_test_and_message(tmp_path: Path) -> None:
    outcome = _run_planted(tmp_path, """
        def test_drag():
            k = 0.9
            assert k == 1.0, "drag coefficient off by 10 %"
    """)
    assert outcome.verdict == "caught" and outcome.caught
    assert outcome.detail == "test_planted.py::test_drag: drag coefficient off by 10 %"


def test_a_fixture_error_is_not_a_catch(tmp_path: Path) -> None:
    outcome = _run_planted(tmp_path, """
        import pytest
        @pytest.fixture
        def run():
            raise RuntimeError("the solver run did not finish")
        def test_uses_run(run):
            assert False, "never reached"
    """)
    assert outcome.verdict == "fixture error" and not outcome.caught
    assert "RuntimeError: the solver run did not finish" in outcome.detail


def test_a_pytest_timeout_is_not_a_catch(tmp_path: Path) -> None:
    outcome = _run_planted(tmp_path, """
        import time
        import pytest
        @pytest.mark.timeout(1)
        def test_hangs():
            time.sleep(30)
    """)
    assert outcome.verdict == "timeout" and not outcome.caught, outcome


def test_a_subprocess_timeout_is_not_a_catch(tmp_path: Path) -> None:
    outcome = _run_planted(tmp_path, """
        import subprocess, sys
        def test_solver_hangs():
            subprocess.run([sys.executable, "-c", "import time; time.sleep(30)"], timeout=0.5)
    """)
    assert outcome.verdict == "timeout" and not outcome.caught, outcome


def test_an_exception_other_than_an_assertion_is_a_crash(tmp_path: Path) -> None:
    outcome = _run_planted(tmp_path, """
        def test_reads_output():
            raise FileNotFoundError("monitors/thermal.csv")
    """)
    assert outcome.verdict == "crash" and not outcome.caught
    assert "FileNotFoundError" in outcome.detail


def test_pytest_killed_without_a_report_is_a_crash(tmp_path: Path) -> None:
    outcome = _run_planted(tmp_path, """
        import os
        def test_dies():
            os._exit(3)
    """)
    assert outcome.verdict == "crash" and not outcome.caught
    assert "no junit report" in outcome.detail


def test_a_wall_time_test_never_catches(tmp_path: Path) -> None:
    outcome = _run_planted(tmp_path, """
        import pytest
        @pytest.mark.wall_time
        def test_slower_than_the_baseline():
            assert False, "wall time 3x the baseline"
        def test_physics():
            assert True
    """)
    assert outcome.verdict == "NOT CAUGHT", outcome
    only_wall_time = _run_planted(tmp_path, """
        import pytest
        @pytest.mark.wall_time
        def test_slower_than_the_baseline():
            assert False, "wall time 3x the baseline"
    """)
    assert only_wall_time.verdict == "no test ran", only_wall_time


def test_passing_tests_are_not_caught(tmp_path: Path) -> None:
    outcome = _run_planted(tmp_path, "def test_fine():\n    assert 1 + 1 == 2\n")
    assert outcome.verdict == "NOT CAUGHT"


def test_unreadable_or_inconsistent_reports_are_crashes() -> None:
    assert classify(1, "<testsuites><testsuite").verdict == "crash"
    assert classify(1, "<testsuites><testsuite><testcase name='t'/></testsuite></testsuites>").verdict == "crash"
    assert classify(2, None).verdict == "crash"
    assert problems_from_junit("<testsuites/>") == ()


def test_the_table_shows_each_mutations_assertion_message() -> None:
    rows = [{"mutation": "m", "what": "w", "tests": "tests/t.py", "verdict": "caught",
             "detail": "tests/t.py::test_x: value 1 | 2\nsecond line", "seconds": 1.0}]
    table = mutation_check.markdown_table(rows)
    assert table[2] == ("| m | w | `tests/t.py` | caught | tests/t.py::test_x: value 1 \\| 2 second line | 1.0 |")


def _collected(args: tuple[str, ...]) -> list[str]:
    proc = subprocess.run([sys.executable, "-m", "pytest", "--collect-only", "-q", "-p", "no:cacheprovider", *args],
                          cwd=mutation_check.REPO_ROOT, capture_output=True, text=True, check=False)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    return [line for line in proc.stdout.splitlines() if "::" in line]


@pytest.mark.parametrize("mutation", mutation_check.MUTATIONS, ids=lambda m: m.name)
def test_no_mutation_is_caught_by_a_wall_time_test(mutation) -> None:
    """A mutation's selection collects tests, and the same ones with the wall_time
    tests deselected: none of its catchers judges a wall time (the restitution
    mutation's smoke regression test judged the wall times as well until issue 21)."""
    selected = _collected(mutation.tests)
    assert selected, f"{mutation.name}: no test selected by {mutation.tests}"
    assert _collected((*mutation_check.DESELECT, *mutation.tests)) == selected, (
        f"{mutation.name}: its selection includes a wall_time test")

"""What a mutated suite's pytest run says about one mutation (tests/mutation_check.py).

A mutation is *caught* only when a named test failed on an assertion: the test's own
``assert`` (AssertionError) in its call phase. Everything else that makes pytest exit
non-zero says nothing about the physics and is reported as what it is:

- *fixture error*: a test errored in setup or teardown (junit ``<error>``), e.g. a
  fixture's solver run that did not finish;
- *timeout*: pytest-timeout stopped a test ("Failed: Timeout"), or a test's own
  ``subprocess`` call timed out (``TimeoutExpired``);
- *no test ran*: the selection is empty once wall-time tests are deselected;
- *crash*: a test raised something other than AssertionError (a solver that died, a
  file that was never written), or pytest ended without a complete junit report
  (killed, interpreter crash, collection error, usage error).

Pure functions over the junit XML text and pytest's exit status, so that they are
tested on real pytest reports (tests/test_mutation_outcome.py)."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from typing import Literal

Kind = Literal["assertion", "fixture error", "timeout", "crash"]
Verdict = Literal["caught", "NOT CAUGHT", "fixture error", "timeout", "crash", "no test ran"]

# pytest's exit statuses (pytest.ExitCode): 0 all passed, 1 tests failed, 5 none collected
TESTS_FAILED = 1
NO_TESTS_COLLECTED = 5
MESSAGE_CHARS = 300  # the first line of an assertion message is what the table shows


@dataclass(frozen=True)
class TestProblem:
    """One test that did not pass: its node id, what kind of failure, first message line."""

    test: str
    kind: Kind
    message: str


@dataclass(frozen=True)
class MutationOutcome:
    verdict: Verdict
    problems: tuple[TestProblem, ...]
    detail: str  # one line for the table: the caught assertion, or why it is not a catch

    @property
    def caught(self) -> bool:
        return self.verdict == "caught"


def _first_line(text: str) -> str:
    line = next((ln.strip() for ln in text.splitlines() if ln.strip()), "")
    return line[:MESSAGE_CHARS]


def _kind(tag: str, message: str) -> Kind:
    if tag == "error":
        return "fixture error"
    if message.startswith("Failed: Timeout") or "TimeoutExpired" in message.split(":", 1)[0]:
        return "timeout"
    if message.startswith("AssertionError"):
        return "assertion"
    return "crash"


def _node_id(case: ET.Element) -> str:
    classname, name = case.get("classname", ""), case.get("name", "")
    return f"{classname.replace('.', '/')}.py::{name}" if classname else name


def problems_from_junit(xml_text: str) -> tuple[TestProblem, ...]:
    """Every failed or errored testcase of a pytest junit report, in report order."""
    root = ET.fromstring(xml_text)
    out: list[TestProblem] = []
    for case in root.iter("testcase"):
        for child in case:
            if child.tag in ("failure", "error"):
                message = child.get("message", "") or (child.text or "")
                if child.tag == "error":
                    # "failed on setup with "RuntimeError: ..."": keep the exception
                    message = message.removeprefix("failed on setup with ").removeprefix("failed on teardown with ")
                    message = message.strip('"')
                kind = _kind(child.tag, message)
                text = message.removeprefix("AssertionError: ") if kind == "assertion" else message
                out.append(TestProblem(_node_id(case), kind, _first_line(text)))
    return tuple(out)


def classify(exit_status: int, junit_xml: str | None) -> MutationOutcome:
    """The verdict of one mutation from pytest's exit status and its junit report
    (None: pytest wrote none)."""
    if junit_xml is None:
        return MutationOutcome("crash", (), f"pytest exit status {exit_status}, no junit report")
    try:
        problems = problems_from_junit(junit_xml)
    except ET.ParseError as exc:
        return MutationOutcome("crash", (), f"pytest exit status {exit_status}, unreadable junit report ({exc})")
    if exit_status == NO_TESTS_COLLECTED:
        return MutationOutcome("no test ran", problems,
                               "pytest exit status 5: no test selected (a wall_time test is deselected)")
    if exit_status == 0 and not problems:
        return MutationOutcome("NOT CAUGHT", (), "every selected test passed")
    if exit_status != TESTS_FAILED:
        return MutationOutcome("crash", problems, f"pytest exit status {exit_status} (not 'tests failed')")
    assertions = [p for p in problems if p.kind == "assertion"]
    if assertions:
        return MutationOutcome("caught", problems, "; ".join(f"{p.test}: {p.message}" for p in assertions))
    if not problems:
        return MutationOutcome("crash", (), "pytest said tests failed but the junit report has no failure")
    first = problems[0]
    return MutationOutcome(first.kind, problems, f"{first.test}: {first.message}")  # type: ignore[arg-type]

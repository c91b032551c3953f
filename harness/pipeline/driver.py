"""The whole pipeline of one campaign: run or submit it, wait, verify, compare,
post-process, record the night, report (`make report`, `make nightly`, `make release`).

    harness pipeline TIER [--scheduler local|slurm] [--on-regression print|exit|exit-if-baseline]

One place for the three Makefile targets, so that they cannot drift apart. Each
stage is a function of paths, tier and scheduler that runs one `harness` (or
`postproc`) command as a child process, with the terminal's output left to it (its
progress bars and messages appear as when it is run by hand), and returns that
command's exit status; :func:`run_pipeline` composes them in the order of
:func:`stage_plan`. Data flows one way (README "Layout"): each stage reads the files
the one before it wrote in the campaign folder.

Which stages stop the pipeline: only the report. Runs that did not finish, failed
verification checks, a night that could not be recorded are said on stderr (which
stage, which command, where its details are) and the pipeline goes on, because the
report is where they are shown.

Every failure fails the night (issue 21). Four checks are judged, each one line of
the pipeline's output (``== runs: ...``, ``== verification: ...``, ``== results: ...``,
``== regression verdict: ...``), a field of the nightly history line and a row of the
report's verdicts: the runs (every run finished, the run stage exited 0), the physics
verification, the results (fresh and complete: no partial run, made by this tree's
commit; harness/regression/results_status.py) and the regression. The exit status is
:func:`exit_status` of them.
"""

from __future__ import annotations

import subprocess
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from datetime import datetime, timezone
from enum import IntEnum
from pathlib import Path
from typing import Literal, get_args

from contracts.names import check_name
from harness.pipeline.history import REPO_ROOT, git_commit, night_folder_name, nightly_root
from harness.pipeline.night_checks import Check, results_check, runs_check, verification_check

Scheduler = Literal["local", "slurm"]
RegressionMode = Literal["print", "exit", "exit-if-baseline"]
SCHEDULERS: tuple[str, ...] = get_args(Scheduler)
REGRESSION_MODES: tuple[str, ...] = get_args(RegressionMode)
NIGHTLY_TIER = "nightly"
# What the pipeline exits with when the report could not be written (whatever the verdict).
EXIT_NO_REPORT = 2


class Verdict(IntEnum):
    """The regression verdict, valued as `harness compare`'s exit status."""

    PASS = 0
    FAIL = 1
    NONE = 2  # no baseline, or a comparison that could not be made


VERDICT_LINES: dict[Verdict, str] = {
    Verdict.PASS: "regression verdict: PASS",
    Verdict.FAIL: "regression verdict: FAIL (see the report's regression chapter)",
    Verdict.NONE: "regression verdict: none (no baseline or bad input)",
}


def verdict_of(compare_status: int | None) -> Verdict:
    """`harness compare`'s exit status as a verdict; None: compare did not run."""
    if compare_status == 0:
        return Verdict.PASS
    if compare_status == 1:
        return Verdict.FAIL
    return Verdict.NONE


# The exit status of a pipeline whose runs, verification or results failed, in every mode.
EXIT_FAILED = 1


def exit_status(verdict: Verdict, mode: RegressionMode, has_baseline: bool,
                checks: Sequence[Check] = ()) -> int:
    """The pipeline's exit status once the report is written.

    ``checks`` (runs, verification, results): any of them failed gives EXIT_FAILED
    (1) in every mode, since then the report is not of a whole, fresh, verified
    campaign. Otherwise the regression verdict: ``exit``: the verdict (0 pass, 1
    fail, 2 none). ``exit-if-baseline``: the same when the tier has a baseline, else 0
    (a tier whose first baseline is still to be made is not a failure). ``print``: 0,
    the verdict is only printed (`make report`: a smoke regression is expected to move
    on every physics change, and the report is where it is looked at).
    """
    if any(c.failed for c in checks):
        return EXIT_FAILED
    if mode == "exit" or (mode == "exit-if-baseline" and has_baseline):
        return int(verdict)
    return 0


def stage_plan(tier: str, scheduler: Scheduler, *, verify: bool = True) -> tuple[str, ...]:
    """The stages, in order, of a pipeline of this tier and scheduler.

    ``postprocess`` and ``compare`` are always there: without a baseline it says so and removes an earlier
    comparison.json. A nightly campaign is post-processed and recorded in the history
    before its report, so that the report's trend plots (regression chapter, last 30
    nights of history.jsonl) end with this night; its runs' bed states then go into
    this machine's cost calibration, so that the next night is priced from this one.
    """
    stages: list[str] = ["submit", "wait"] if scheduler == "slurm" else ["run"]
    if verify:
        stages.append("verify")
    # Post-processed before the comparison in every tier: the results check reads the
    # fresh results.json, and compare and report then find it fresh (harness/postprocess.py).
    stages += ["postprocess", "compare"]
    if tier == NIGHTLY_TIER:
        stages += ["record night", "bed states"]
    stages.append("report")
    return tuple(stages)


def campaign_folder(repo: Path, tier: str, *, root: Path, date: str, commit: str) -> Path:
    """``<repo>/campaigns/<tier>``; a nightly campaign gets one folder per night and
    commit, kept, ``<root>/<YYYY-MM-DD>-<commit>`` (a rerun the same night on the
    same commit resumes it), with history.jsonl beside them."""
    if tier == NIGHTLY_TIER:
        return root / night_folder_name(date, commit)
    return repo / "campaigns" / tier


def default_baseline(repo: Path, tier: str) -> Path:
    return repo / "cases" / "baselines" / tier / "results.json"


def default_report_dir(repo: Path, campaign: Path) -> Path:
    """Where `harness report` writes without --out (report/paths.py); the campaign
    folder's name must be a name (contracts/names.py: not "..", not empty)."""
    return repo / "report" / "out" / check_name("campaign folder name (give --report-out)", campaign.name)


@dataclass(frozen=True)
class Pipeline:
    """Everything a pipeline run depends on, resolved before the first stage."""

    repo: Path
    tier: str
    scheduler: Scheduler
    on_regression: RegressionMode
    campaign: Path
    baseline: Path
    verify: bool = True
    calibration: bool = True
    report_out: Path | None = None
    pdf: bool = True

    @property
    def has_baseline(self) -> bool:
        return self.baseline.is_file()

    @property
    def report_dir(self) -> Path:
        return self.report_out or default_report_dir(self.repo, self.campaign)


# How a stage runs a command: argv -> exit status (a test may log instead).
Runner = Callable[[Sequence[str]], int]


def progress(line: str) -> None:
    print(f"== {line}", flush=True)


def warn(line: str) -> None:
    print(f"== {line}", file=sys.stderr, flush=True)


def subprocess_runner(repo: Path) -> Runner:
    """Run each command from the repository root, output inherited."""
    def run(argv: Sequence[str]) -> int:
        sys.stdout.flush()
        sys.stderr.flush()
        try:
            return subprocess.run(list(argv), cwd=repo, check=False).returncode
        except OSError as err:  # the program itself cannot start
            warn(f"cannot start {argv[0]}: {err}")
            return 127
    return run


def harness_command(*args: str) -> list[str]:
    return [sys.executable, "-m", "harness", *args]


def shown(argv: Sequence[str]) -> str:
    """A command as a person would type it (`harness run ...`, `python -m postproc ...`)."""
    words = list(argv)
    if words[:3] == [sys.executable, "-m", "harness"]:
        words = ["harness", *words[3:]]
    elif words[:2] == [sys.executable, "-m"]:
        words = ["python", *words[1:]]
    return " ".join(words)


def stage_failed(stage: str, argv: Sequence[str], status: int, details: str) -> None:
    """One line saying which stage failed, its command and exit status, and where to look."""
    warn(f"stage {stage} failed: `{shown(argv)}` exited {status}; {details}")


def _runs_log_hint(p: Pipeline) -> str:
    return (f"each run's log.* in its folder under {p.campaign} "
            f"(`harness status --campaign {p.campaign}` lists their states)")


def run_local(p: Pipeline, run: Runner) -> int:
    """`harness run`: the campaign on this machine (generated first when new; resumed)."""
    argv = harness_command("run", "--tier", p.tier, "--campaign", str(p.campaign),
                           *([] if p.calibration else ["--no-calibration"]))
    status = run(argv)
    if status != 0:
        stage_failed("run", argv, status, f"some runs did not finish, the report shows which; {_runs_log_hint(p)}")
    return status


def submit(p: Pipeline, run: Runner) -> int:
    """`harness submit`: the campaign as one Slurm job array."""
    argv = harness_command("submit", "--scheduler", "slurm", "--tier", p.tier, "--campaign", str(p.campaign),
                           *([] if p.calibration else ["--no-calibration"]))
    status = run(argv)
    if status != 0:
        stage_failed("submit", argv, status, "nothing to wait for; its message above says why")
    return status


def wait(p: Pipeline, run: Runner) -> int:
    """Until no run of the submitted campaign is pending or running (harness/execution/wait.py)."""
    argv = [sys.executable, "-m", "harness.execution.wait", str(p.campaign)]
    status = run(argv)
    if status != 0:
        stage_failed("wait", argv, status, "some runs did not finish (124: timeout), the report shows which; "
                     f"{_runs_log_hint(p)} and the Slurm .out files")
    return status


def verify_physics(p: Pipeline, run: Runner) -> int:
    """The physics verification checks -> <campaign>/verification.json, for the report."""
    target = p.campaign / "verification.json"
    progress(f"harness verify -> {target}")
    argv = harness_command("verify", "--json", str(target))
    status = run(argv)
    if status != 0:
        stage_failed("verify", argv, status, f"some verification checks failed, the report shows which ({target})")
    return status


def compare(p: Pipeline, run: Runner) -> Verdict:
    """The regression against the tier's baseline -> <campaign>/comparison.json."""
    # Never leave a comparison of an earlier state for the report to show.
    (p.campaign / "comparison.json").unlink(missing_ok=True)
    if not p.has_baseline:
        progress(f"no baseline {p.baseline}: no regression comparison")
        return Verdict.NONE
    progress(f"harness compare against {p.baseline}")
    argv = harness_command("compare", "--campaign", str(p.campaign), "--baseline", str(p.baseline))
    status = run(argv)
    if status not in (0, 1):
        stage_failed("compare", argv, status, "no verdict; its message above says which input was bad")
    return verdict_of(status)


def postprocess(p: Pipeline, run: Runner) -> int:
    """The statistics stage -> <campaign>/results.json."""
    argv = [sys.executable, "-m", "postproc", str(p.campaign)]
    status = run(argv)
    # Status 1 only says some run could not be post-processed: results.json lists it.
    if status not in (0, 1):
        stage_failed("postprocess", argv, status, f"no {p.campaign / 'results.json'}")
    return status


def record_night(p: Pipeline, verdict: Verdict, run: Runner, checks: Sequence[Check] = ()) -> int:
    """One line for this night in <nightly root>/history.jsonl (harness/pipeline/history.py),
    with the verdict of each check (runs, verification, results) as a field."""
    argv = [sys.executable, "-m", "harness.pipeline.history", str(p.campaign), "--verdict-status", str(int(verdict)),
            *[arg for c in checks for arg in (f"--{c.name}", c.verdict)]]
    status = run(argv)
    if status != 0:
        stage_failed("record night", argv, status,
                     f"the night could not be added to {p.campaign.parent / 'history.jsonl'}")
    return status


def record_bed_states(p: Pipeline, run: Runner) -> int:
    """This campaign's bed states into this machine's cost calibration (README "Cost model")."""
    argv = harness_command("calibrate", "--bed-states-only", "--bed-states-from", str(p.campaign))
    status = run(argv)
    if status != 0:
        stage_failed("bed states", argv, status,
                     "the next campaign is priced with the bed states it had (without a calibration: run "
                     "`harness calibrate` once)")
    return status


def write_report(p: Pipeline, run: Runner) -> int:
    """The HTML (and PDF) report -> report/out/<campaign name>/ or --report-out."""
    progress("harness report")
    argv = harness_command("report", "--campaign", str(p.campaign),
                           *(["--out", str(p.report_out)] if p.report_out else []),
                           *([] if p.pdf else ["--no-pdf"]))
    status = run(argv)
    if status != 0:
        stage_failed("report", argv, status, "the report could not be written; its message above says why")
    return status


def run_pipeline(p: Pipeline, run: Runner | None = None) -> int:
    """Every stage of :func:`stage_plan` in order; the exit status of :func:`exit_status`,
    or EXIT_NO_REPORT when the report could not be written."""
    run = run or subprocess_runner(p.repo)
    progress(f"{p.tier} campaign ({p.scheduler}) in {p.campaign}")
    verdict = Verdict.NONE
    submitted = True
    run_statuses: list[tuple[str, int]] = []
    verify_status: int | None = None
    checks: list[Check] = []
    for stage in stage_plan(p.tier, p.scheduler, verify=p.verify):
        if stage == "run":
            run_statuses.append(("harness run", run_local(p, run)))
        elif stage == "submit":
            status = submit(p, run)
            submitted = status == 0
            run_statuses.append(("harness submit", status))
        elif stage == "wait" and submitted:
            run_statuses.append(("wait", wait(p, run)))
        elif stage == "verify":
            verify_status = verify_physics(p, run)
        elif stage == "postprocess":
            postprocess(p, run)
            # judged here, before the night is recorded: the history line carries them
            checks = [runs_check(p.campaign, run_statuses), verification_check(p.campaign, verify_status),
                      results_check(p.campaign)]
        elif stage == "compare":
            verdict = compare(p, run)
        elif stage == "record night":
            record_night(p, verdict, run, checks)
        elif stage == "bed states":
            record_bed_states(p, run)
        elif stage == "report" and write_report(p, run) != 0:
            return EXIT_NO_REPORT
    progress(f"report: {p.report_dir / 'index.html'}" + (" (and report.pdf)" if p.pdf else ""))
    for check in checks:
        progress(check.line)
    progress(VERDICT_LINES[verdict])
    status = exit_status(verdict, p.on_regression, p.has_baseline, checks)
    failed = [c.name for c in checks if c.failed] + (["regression"] if verdict is Verdict.FAIL else [])
    progress(f"night: {'FAIL (' + ', '.join(failed) + ')' if failed else 'no failure'}; exit status {status}")
    return status


def resolve(tier: str, scheduler: Scheduler, on_regression: RegressionMode, *, repo: Path = REPO_ROOT,
            campaign: Path | None = None, baseline: Path | None = None, root: Path | None = None,
            verify: bool = True, calibration: bool = True, report_out: Path | None = None,
            pdf: bool = True) -> Pipeline:
    """The pipeline's paths: the given ones (absolute), else the defaults of the tier."""
    if campaign is None:
        date = datetime.now(timezone.utc).date().isoformat()
        campaign = campaign_folder(repo, tier, root=root or nightly_root(), date=date, commit=git_commit(repo))
    return Pipeline(
        repo=repo, tier=tier, scheduler=scheduler, on_regression=on_regression,
        campaign=campaign.absolute(), baseline=(baseline or default_baseline(repo, tier)).absolute(),
        verify=verify, calibration=calibration, report_out=report_out.absolute() if report_out else None, pdf=pdf,
    )

"""Measured power of the nightly regression (issue 21, "Measured power"): `make nightly`
on an unchanged tree twice, and once with each of four physics changes.

Each variant is a commit of its own on a detached scratch worktree of this checkout
(outside the work tree, `git worktree add --detach`): the edits (none for an unchanged
night) are applied exactly as often as they say (a pattern that no longer matches is an
error of this script, never a silent no-op) and committed there, so the night sees a
clean tree at a new commit, as a developer's pushed change would be seen. The coupling is
rebuilt in the scratch tree when an edit touched C++, then

    make nightly VENV=<this checkout's .venv> NIGHTLY_ROOT=<scratch>/nights/<variant>

runs with PYTHONPATH set to the scratch tree (its own harness, postproc and report, its
own binaries) against the committed nightly baseline (cases/baselines/nightly/). The
variants run one after another: each night takes both cores for most of an hour.

The verdict of each night is read from its history line (harness/pipeline/history.py:
the runs, verification, results and regression verdicts) and its comparison.json (the
flagged quantities): an unchanged night must be green; a changed one is *caught* when
`make nightly` exited non-zero and at least one stage failed, and the table names the
stages and the first flagged quantities.

Six nights take six hours or more, longer than a working session: the record is kept
night by night. After each night its row goes into tests/NIGHTLY_POWER.json (rows by
night, with the base commit they were measured at) and the table into
tests/NIGHTLY_POWER.md, marked *partial* until every night has a row at that commit;
both are to be committed as they grow, and README.md's "Measured power" quotes the table.
A later call with the same base commit (``--base``, default this checkout's HEAD) skips
the nights already recorded (``--again`` reruns them), so a run cut off by the end of a
session, or lost with its machine, goes on from the last finished night.

Usage:  .venv/bin/python tests/nightly_power.py [--only NAME ...] [--base COMMIT] [--again] --scratch DIR
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from mutation_check import MUTATIONS, Edit, _run, write_outputs, write_record

REPO_ROOT = Path(__file__).resolve().parent.parent
RECORD = REPO_ROOT / "tests" / "NIGHTLY_POWER.md"
RECORD_ROWS = REPO_ROOT / "tests" / "NIGHTLY_POWER.json"
STAGES = ("runs", "verification", "results", "regression")


def _mutation_edits(name: str) -> tuple[Edit, ...]:
    return next(m.edits for m in MUTATIONS if m.name == name)


@dataclass(frozen=True)
class Variant:
    name: str
    what: str
    edits: tuple[Edit, ...]

    @property
    def expect_red(self) -> bool:
        return bool(self.edits)

    @property
    def rebuild(self) -> bool:
        return any(e.path.startswith("coupling/") for e in self.edits)


GIDASPOW = "coupling/src/cfdDemCoupling/dragModels/Gidaspow/Gidaspow.C"
GUNN = "coupling/src/cfdDemThermal/heatTransferModels/Gunn/Gunn.C"

VARIANTS: tuple[Variant, ...] = (
    Variant("unchanged_1", "the tree as it is", ()),
    Variant("unchanged_2", "the tree as it is, a second night", ()),
    Variant("drag_K_x0.95", "Gidaspow interphase coefficient K_p x 0.95 (blended and sharp laws share it)",
            (Edit(GIDASPOW, "return KbyV*pi*d*d*d/6.0;", "return 0.95*KbyV*pi*d*d*d/6.0;"),)),
    Variant("gunn_h_x0.9", "Gunn heat transfer coefficient h x 0.9",
            (Edit(GUNN, "    return\n        (7 - 10*eps", "    return 0.9*(\n        (7 - 10*eps"),
             Edit(GUNN, "*pow(Re0, 0.7)*Pr13;\n", "*pow(Re0, 0.7)*Pr13);\n"))),
    Variant("muller_restitution_0.90", "Muller spec: particle restitution 0.95 -> 0.90",
            _mutation_edits("muller_restitution_0.90")),
    Variant("friction_halved", "tangential (Coulomb) friction coefficient halved in every case's contact lines",
            _mutation_edits("friction_halved")),
)


def apply_edits(tree: Path, edits: tuple[Edit, ...]) -> None:
    """Apply each edit in turn; stop on the first whose text does not occur as often as it says."""
    for edit in edits:
        path = tree / edit.path
        text = path.read_text()
        found = text.count(edit.old)
        if found != edit.count:
            raise SystemExit(f"nightly-power: {edit.path}: expected {edit.count} occurrence(s) of {edit.old!r}, "
                             f"found {found}; update the variant in tests/nightly_power.py")
        path.write_text(text.replace(edit.old, edit.new))


def night_verdict(history_line: dict[str, Any] | None, comparison: dict[str, Any] | None,
                  exit_status: int, expect_red: bool) -> dict[str, Any]:
    """One night as a row: each stage's verdict, the flagged quantities, and whether the
    night did what it should (green unchanged, red changed)."""
    if history_line is None:
        return {"stages": {s: None for s in STAGES}, "failed": [], "flagged": [], "exit": exit_status,
                "verdict": "no history line (the night did not get as far as its post-processing)"}
    stages = {"runs": history_line.get("runs_verdict"), "verification": history_line.get("verification_verdict"),
              "results": history_line.get("results_verdict"), "regression": history_line.get("verdict")}
    failed = [s for s in STAGES if stages[s] == "fail"]
    flagged = [f"{q['case']}/{q['run_id']} {q['name']}" for q in (comparison or {}).get("quantities", [])
               if q.get("verdict") == "fail"]
    flagged += [f"{p['case']}/{p['run_id']} wall time x{p['ratio']:.2f}" for p in (comparison or {}).get("performance", [])
                if p.get("verdict") == "fail"]
    red = exit_status != 0 and bool(failed)
    if expect_red:
        verdict = "caught" if red else ("NOT CAUGHT" if exit_status == 0 else "exit non-zero, no stage failed")
    else:
        verdict = "green" if exit_status == 0 and not failed else "RED on an unchanged tree"
    return {"stages": stages, "failed": failed, "flagged": flagged, "exit": exit_status, "verdict": verdict}


def markdown_table(rows: list[dict[str, Any]]) -> list[str]:
    def cell(text: object) -> str:
        return str(text).replace("|", "\\|").replace("\n", " ")

    table = ["| night | change | runs | verification | results | regression | exit | verdict | flagged (first 3) "
             "| wall min |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        s = r["stages"]
        flagged = "; ".join(r["flagged"][:3]) + (f" (+{len(r['flagged']) - 3})" if len(r["flagged"]) > 3 else "")
        # the exit status beside the stages: 2 is "the report could not be written" (driver.EXIT_NO_REPORT)
        table.append(f"| {r['night']} | {cell(r['what'])} | {s['runs']} | {s['verification']} | {s['results']} "
                     f"| {s['regression']} | {r['exit']} | {r['verdict']} | {cell(flagged) or '-'} | {r['minutes']} |")
    return table


def _git(tree: Path, *args: str) -> str:
    return subprocess.run(["git", *args], cwd=tree, capture_output=True, text=True, check=True).stdout.strip()


def recorded_rows(rows_file: Path, base_commit: str) -> dict[str, dict[str, Any]]:
    """The nights already recorded at this base commit (none for another commit, or no file)."""
    if not rows_file.is_file():
        return {}
    record = json.loads(rows_file.read_text())
    return dict(record["nights"]) if record.get("base_commit") == base_commit else {}


def record_result(rows: dict[str, dict[str, Any]]) -> str:
    """The record's result line: complete or partial, and whether every night did what it should."""
    left = [v.name for v in VARIANTS if v.name not in rows]
    good = all(r["verdict"] in ("green", "caught") for r in rows.values())
    judged = "unchanged nights green, every change caught" if good else "NOT as it should be"
    if not left:
        return judged
    return f"partial: {len(rows)} of {len(VARIANTS)} nights run (left: {', '.join(left)}); so far {judged}"


def write_night_record(rows: dict[str, dict[str, Any]], base_commit: str) -> None:
    """Rows (JSON) and table (Markdown) of every night recorded at this base commit, in the order of VARIANTS."""
    ordered = {v.name: rows[v.name] for v in VARIANTS if v.name in rows}
    RECORD_ROWS.write_text(json.dumps({"base_commit": base_commit, "nights": ordered}, indent=2) + "\n")
    write_record(RECORD, "Measured power of the nightly regression (`tests/nightly_power.py`)", base_commit[:10],
                 record_result(ordered), markdown_table(list(ordered.values())))


def _last_night(root: Path) -> tuple[dict[str, Any] | None, dict[str, Any] | None]:
    history = root / "history.jsonl"
    if not history.is_file() or not history.read_text().strip():
        return None, None
    line = json.loads(history.read_text().strip().splitlines()[-1])
    comparison_file = Path(line["campaign"]) / "comparison.json"
    comparison = json.loads(comparison_file.read_text()) if comparison_file.is_file() else None
    return line, comparison


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", nargs="+", help="run only these nights (names)")
    parser.add_argument("--scratch", type=Path, required=True,
                        help="scratch folder outside the work tree (the worktree and the nights go there)")
    parser.add_argument("--base", default="HEAD", help="the commit whose nights are measured (default: HEAD)")
    parser.add_argument("--again", action="store_true", help="rerun nights already recorded at this commit")
    args = parser.parse_args(argv)
    variants = [v for v in VARIANTS if not args.only or v.name in args.only]
    if args.only and len(variants) != len(args.only):
        print(f"nightly-power: unknown night in {args.only}; known: {', '.join(v.name for v in VARIANTS)}",
              file=sys.stderr)
        return 2

    scratch = args.scratch.resolve()
    scratch.mkdir(parents=True, exist_ok=True)
    tree, log = scratch / "repo", scratch / "nightly-power.log"
    base_commit = _git(REPO_ROOT, "rev-parse", args.base)
    if not tree.exists():
        _git(REPO_ROOT, "worktree", "add", "--detach", str(tree), base_commit)
        (tree / ".cache").symlink_to((REPO_ROOT / ".cache").resolve())
    venv = (REPO_ROOT / ".venv").resolve()
    env = dict(os.environ, PYTHONPATH=str(tree), PYTHONDONTWRITEBYTECODE="1")
    data = Path(os.environ.get("HARNESS_DATA_DIR", REPO_ROOT.parent / "shared" / "validation-data"))
    if data.is_dir():
        env["HARNESS_DATA_DIR"] = str(data.resolve())
    print(f"nightly-power: scratch worktree {tree} at {base_commit[:10]} (log {log})", flush=True)

    recorded = recorded_rows(RECORD_ROWS, base_commit)
    rows: list[dict[str, Any]] = []
    binaries_mutated = True  # unknown state of a reused scratch tree: build once
    for v in variants:
        if v.name in recorded and not args.again:
            print(f"  {v.name}: recorded at {base_commit[:10]} ({recorded[v.name]['verdict']}); skipped", flush=True)
            rows.append(recorded[v.name])
            continue
        start = time.monotonic()
        _git(tree, "checkout", "--quiet", "--detach", base_commit)
        apply_edits(tree, v.edits)
        if v.edits:
            _git(tree, "-c", "user.name=nightly-power", "-c", "user.email=nightly-power@localhost",
                 "commit", "--quiet", "-am", f"nightly power: {v.name} ({v.what})")
        # rebuilt when this night changes C++, or the last one did (its binaries are still there)
        build = v.rebuild or binaries_mutated
        binaries_mutated = v.rebuild
        if build and _run(["coupling/Allwmake"], tree, env, log) != 0:
            rows.append({"night": v.name, "what": v.what, "stages": {s: None for s in STAGES}, "failed": [],
                         "flagged": [], "exit": None, "verdict": "broken: does not build (see the log)",
                         "minutes": round((time.monotonic() - start) / 60, 1)})
            continue
        root = scratch / "nights" / v.name
        status = _run(["make", "nightly", f"VENV={venv}", f"NIGHTLY_ROOT={root}"], tree, env, log)
        row = night_verdict(*_last_night(root), exit_status=status, expect_red=v.expect_red)
        rows.append({"night": v.name, "what": v.what, **row, "commit": _git(tree, "rev-parse", "--short=10", "HEAD"),
                     "minutes": round((time.monotonic() - start) / 60, 1)})
        print(f"  {v.name}: {row['verdict']} (failed: {', '.join(row['failed']) or 'none'}; "
              f"{rows[-1]['minutes']} min)", flush=True)
        recorded[v.name] = rows[-1]
        write_night_record(recorded, base_commit)  # kept night by night: a session may end before the last
    _git(tree, "checkout", "--quiet", "--detach", base_commit)

    table = markdown_table(rows)
    write_outputs(scratch, "nightly-power", rows, table)
    good = all(r["verdict"] in ("green", "caught") for r in rows)
    return 0 if good else 1


if __name__ == "__main__":
    sys.exit(main())

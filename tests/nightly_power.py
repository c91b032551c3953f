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
stages and the first flagged quantities. A full run (no --only) writes the table, with
the commit and the date, to tests/NIGHTLY_POWER.md, to be committed; README.md's
"Measured power" quotes it.

Usage:  .venv/bin/python tests/nightly_power.py [--only NAME ...] [--scratch DIR]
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

    table = ["| night | change | runs | verification | results | regression | verdict | flagged (first 3) | wall min |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        s = r["stages"]
        flagged = "; ".join(r["flagged"][:3]) + (f" (+{len(r['flagged']) - 3})" if len(r["flagged"]) > 3 else "")
        table.append(f"| {r['night']} | {cell(r['what'])} | {s['runs']} | {s['verification']} | {s['results']} "
                     f"| {s['regression']} | {r['verdict']} | {cell(flagged) or '-'} | {r['minutes']} |")
    return table


def _git(tree: Path, *args: str) -> str:
    return subprocess.run(["git", *args], cwd=tree, capture_output=True, text=True, check=True).stdout.strip()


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
    args = parser.parse_args(argv)
    variants = [v for v in VARIANTS if not args.only or v.name in args.only]
    if args.only and len(variants) != len(args.only):
        print(f"nightly-power: unknown night in {args.only}; known: {', '.join(v.name for v in VARIANTS)}",
              file=sys.stderr)
        return 2

    scratch = args.scratch.resolve()
    scratch.mkdir(parents=True, exist_ok=True)
    tree, log = scratch / "repo", scratch / "nightly-power.log"
    base_commit = _git(REPO_ROOT, "rev-parse", "HEAD")
    if not tree.exists():
        _git(REPO_ROOT, "worktree", "add", "--detach", str(tree), base_commit)
        (tree / ".cache").symlink_to((REPO_ROOT / ".cache").resolve())
    venv = (REPO_ROOT / ".venv").resolve()
    env = dict(os.environ, PYTHONPATH=str(tree), PYTHONDONTWRITEBYTECODE="1")
    data = Path(os.environ.get("HARNESS_DATA_DIR", REPO_ROOT.parent / "shared" / "validation-data"))
    if data.is_dir():
        env["HARNESS_DATA_DIR"] = str(data.resolve())
    print(f"nightly-power: scratch worktree {tree} at {base_commit[:10]} (log {log})", flush=True)

    rows: list[dict[str, Any]] = []
    binaries_mutated = True  # unknown state of a reused scratch tree: build once
    for v in variants:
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
    _git(tree, "checkout", "--quiet", "--detach", base_commit)

    table = markdown_table(rows)
    write_outputs(scratch, "nightly-power", rows, table)
    good = all(r["verdict"] in ("green", "caught") for r in rows)
    if not args.only:
        write_record(RECORD, "Measured power of the nightly regression (`tests/nightly_power.py`)", base_commit[:10],
                     "unchanged nights green, every change caught" if good else "NOT as it should be", table)
    return 0 if good else 1


if __name__ == "__main__":
    sys.exit(main())

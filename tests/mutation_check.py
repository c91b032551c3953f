"""Mutation check: does the suite notice a physics bug? (`make mutation-check`)

Each mutation below is a small, realistic defect in the physics (a drag law 10 %
off, a sign error in the gas momentum equation, a dropped force, a cruder deposition,
no heat transfer, a wrong spec value, half the friction). For each one this script

1. copies the working tree into a scratch folder (once; the OpenFOAM source cache
   is linked, not copied), builds the coupling there and runs every selected test
   on the unmutated copy, which must pass (otherwise "caught" would mean nothing);
2. applies the mutation to the scratch copy, asserting that its text matched
   exactly as often as expected (a pattern that no longer matches is an error of
   this script, never a silent no-op), rebuilds if it touched C++, and runs the part
   of the suite that should catch it;
3. restores the file.

A mutation is *caught* only when a named test failed on an assertion; the table
gives the test and the assertion's message (tests/mutation_outcome.py reads pytest's
junit report). A fixture error, a timeout, a crash (any other exception, or pytest
ending without a complete report) is reported as such and is not a catch; a build
failure is *broken*. Tests marked ``wall_time`` (they judge a measured wall time)
are deselected from every run, so that no catch rests on how busy the machine was.
The script exits 0 only when every mutation is caught, and writes a table
(Markdown) and ``mutation-check.json`` into the scratch folder; a full run (no
``--only``) also writes the table, with the commit and date, to
tests/MUTATION_CHECK.md in this checkout, to be committed.

The scratch copy runs with this checkout's ``.venv`` Python and ``PYTHONPATH`` set
to the copy, so the copy's own ``harness``/``postproc``/``report`` packages and its
own ``coupling/platforms`` binaries are the ones exercised.

Usage:  .venv/bin/python tests/mutation_check.py [--only NAME ...] [--scratch DIR] [--keep]
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

from mutation_outcome import MutationOutcome, classify

REPO_ROOT = Path(__file__).resolve().parent.parent
RECORD = REPO_ROOT / "tests" / "MUTATION_CHECK.md"
# Tests that judge a measured wall time: never the ones that catch a mutation.
DESELECT = ("-m", "not wall_time")


@dataclass(frozen=True)
class Edit:
    """Replace ``old`` by ``new`` in ``path`` (relative to the repository root);
    ``count`` is how many times ``old`` must occur."""

    path: str
    old: str
    new: str
    count: int = 1


@dataclass(frozen=True)
class Mutation:
    name: str
    what: str
    edits: tuple[Edit, ...]
    tests: tuple[str, ...]  # pytest arguments (node ids, -k expressions)
    rebuild: bool = field(default=True)


MUTATIONS: tuple[Mutation, ...] = (
    Mutation(
        "drag_K_x0.9",
        "Gidaspow interphase coefficient K_p scaled by 0.9 (blended and sharp laws share it)",
        (Edit("coupling/src/cfdDemCoupling/dragModels/Gidaspow/Gidaspow.C",
              "return KbyV*pi*d*d*d/6.0;",
              "return 0.9*KbyV*pi*d*d*d/6.0;"),),
        ("tests/test_verification.py", "-k", "packed_bed or settling or fluidized_bed"),
    ),
    Mutation(
        "KslUp_sign",
        "sign of the explicit drag source KslUp flipped in cfdDemFoam's UEqn",
        (Edit("coupling/applications/cfdDemFoam/UEqn.H",
              " ==\n    KslUp/rhoGas\n", " ==\n  - KslUp/rhoGas\n"),),
        ("tests/test_verification.py", "-k", "fluidized_bed or packed_bed or conservation"),
    ),
    Mutation(
        "no_pressure_gradient_force",
        "the particles' share (1 - eps) grad p of the pressure gradient dropped (F_p = 0)",
        (Edit("coupling/src/cfdDemCoupling/momentumExchange/momentumExchange.C",
              "const vector fp = -sphereVolume(r[p])*gradpP;",
              "const vector fp = 0*sphereVolume(r[p])*gradpP;"),),
        ("tests/test_verification.py", "-k", "fluidized_bed or settling or conservation"),
    ),
    Mutation(
        "centre_cell_deposition",
        "each particle deposited into the cell of its centre instead of divided over the cells it overlaps",
        (Edit("coupling/src/cfdDemCoupling/voidFractionModels/divided/dividedVoidFraction.C",
              "const label c = locator_.localCell(centre + radius*u);",
              "const label c = locator_.localCell(centre + 0*radius*u);"),),
        ("tests/test_conservation.py",),
    ),
    Mutation(
        "heat_transfer_off",
        "Gunn heat transfer coefficient h = 0",
        (Edit("coupling/src/cfdDemThermal/heatTransferModels/Gunn/Gunn.C",
              "    return\n        (7 - 10*eps", "    return 0*(\n        (7 - 10*eps"),
         Edit("coupling/src/cfdDemThermal/heatTransferModels/Gunn/Gunn.C",
              "*pow(Re0, 0.7)*Pr13;\n", "*pow(Re0, 0.7)*Pr13);\n")),
        ("tests/test_thermal.py", "-k", "lumped_cooling or energy"),
    ),
    Mutation(
        "adsorbed_mass_wet_basis",
        "adsorbed mass per step from the wet particle mass m_p dq instead of the dry m_p/(1+q) dq",
        (Edit("coupling/src/cfdDemThermal/particleThermalExchange/particleThermalExchange.C",
              "dm_[p] = m[p]/(1 + q[p])*(qNew_[p] - q[p]);", "dm_[p] = m[p]*(qNew_[p] - q[p]);"),),
        ("tests/test_thermal.py", "-k", "adsorption"),
    ),
    Mutation(
        "heat_of_adsorption_dropped",
        "the heat of adsorption left out of the particle energy update",
        (Edit("coupling/src/cfdDemThermal/particleThermalExchange/particleThermalExchange.C",
              "- Qdt + dm_[p]*(hg - dH);", "- Qdt + dm_[p]*hg;"),),
        ("tests/test_thermal.py", "-k", "adsorption"),
    ),
    Mutation(
        "heat_transfer_at_gas_speed",
        "Gunn's Reynolds number from the gas speed at the particle instead of the slip |u - v|",
        (Edit("coupling/src/cfdDemThermal/particleThermalExchange/particleThermalExchange.C",
              "            sqr(a[1] - v[p][0]) + sqr(a[2] - v[p][1]) + sqr(a[3] - v[p][2])",
              "            sqr(a[1]) + sqr(a[2]) + sqr(a[3])"),),
        ("tests/test_verification.py", "-k", "settling_ideal_gas"),
    ),
    Mutation(
        "drag_at_reference_density",
        "the ideal-gas solver's drag with the constant reference rhoGas instead of the local gas density",
        (Edit("coupling/src/cfdDemCoupling/momentumExchange/momentumExchange.C",
              "        Kp_[p] = rho\n", "        Kp_[p] = false\n"),),
        ("tests/test_verification.py", "-k", "settling_ideal_gas"),
    ),
    Mutation(
        "no_void_fraction_floor",
        "the gas void-fraction floor 0.36 removed (the gas equations take the deposited eps)",
        (Edit("coupling/src/cfdDemCoupling/gasPhase/gasVoidFraction.H",
              "static constexpr scalar epsMin = 0.36;", "static constexpr scalar epsMin = 0.0;"),),
        ("tests/test_verification.py", "-k", "void_fraction_floor"),
    ),
    Mutation(
        "muller_restitution_0.90",
        "Muller spec: particle restitution 0.95 -> 0.90 (caught by the smoke regression)",
        (Edit("cases/muller/spec.yaml", "restitution: 0.95", "restitution: 0.90", count=2),),
        ("tests/test_smoke_regression.py::test_unchanged_tree_matches_the_smoke_baseline",),
        rebuild=False,
    ),
    Mutation(
        "friction_halved",
        "tangential (Coulomb) friction coefficient halved in the one writer of the LIGGGHTS contact lines",
        (Edit("harness/spec/contact_lines.py", "{_matrix(friction)}", "{_matrix(0.5 * friction)}"),),
        ("tests/test_verification.py", "-k", "oblique or case_contacts"),
        rebuild=False,
    ),
    Mutation(
        "sticking_damping_x0.05",
        "tangential dashpot gamma_t 20 times too weak: sliding friction unchanged, the slip of a sticking contact no longer stopped",
        (Edit("harness/spec/contact_lines.py", "    return TANGENTIAL_MASS_FRACTION / dem_timestep",
              "    return 0.05 * TANGENTIAL_MASS_FRACTION / dem_timestep"),),
        ("tests/test_verification.py", "-k", "case_contacts"),
        rebuild=False,
    ),
    Mutation(
        "damping_of_the_reference_pair",
        "every pair's normal damping eta_n from the reference pair's m_eff (wrong for Goldschmidt's large type)",
        (Edit("harness/spec/particle_physics.py",
              "eta[i, j] = normal_damping(m_eff, k_n, float(restitution[i, j]))",
              "eta[i, j] = normal_damping(reduced_mass(masses[0], masses[0]), k_n, float(restitution[i, j]))"),),
        ("tests/test_verification.py", "-k", "case_contacts"),
        rebuild=False,
    ),
)


def _run(cmd: list[str], cwd: Path, env: dict[str, str], log: Path) -> int:
    with log.open("a") as out:
        out.write(f"\n$ {' '.join(cmd)}\n")
        out.flush()
        return subprocess.run(cmd, cwd=cwd, env=env, stdout=out, stderr=subprocess.STDOUT, check=False).returncode


def _copy_tree(scratch: Path) -> Path:
    """The working tree's tracked and untracked-but-not-ignored files."""
    files = subprocess.run(
        ["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
        cwd=REPO_ROOT, capture_output=True, check=True,
    ).stdout.decode().split("\0")
    copy = scratch / "repo"
    for rel in filter(None, files):
        src = REPO_ROOT / rel
        if not src.exists():
            continue  # deleted in the working tree
        dst = copy / rel
        dst.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(src, dst)
    (copy / ".cache").symlink_to((REPO_ROOT / ".cache").resolve())
    # This checkout's build products (wmake's dependency files are relative), so
    # that the copy rebuilds only what a mutation touches.
    for built in [REPO_ROOT / "coupling" / "platforms",
                  *REPO_ROOT.glob("coupling/**/Make/linux64*"), *REPO_ROOT.glob("coupling/**/lnInclude")]:
        if built.is_dir():
            dst = copy / built.relative_to(REPO_ROOT)
            if not dst.exists():
                shutil.copytree(built, dst, symlinks=True)
    return copy


def _apply(copy: Path, edit: Edit) -> str:
    path = copy / edit.path
    text = path.read_text()
    found = text.count(edit.old)
    if found != edit.count:
        raise SystemExit(
            f"mutation-check: {edit.path}: expected {edit.count} occurrence(s) of {edit.old!r}, found {found}; "
            "update the mutation in tests/mutation_check.py"
        )
    path.write_text(text.replace(edit.old, edit.new))
    return text


def pytest_command(args: tuple[str, ...], junit: Path) -> list[str]:
    """The pytest call of one mutation (or of its baseline): stop at the first
    failure, a junit report to classify it, wall-time tests deselected."""
    return [sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider", *DESELECT,
            f"--junitxml={junit}", *args]


def _pytest(copy: Path, env: dict[str, str], args: tuple[str, ...], log: Path) -> MutationOutcome:
    junit = log.with_suffix(".junit.xml")
    junit.unlink(missing_ok=True)
    status = _run(pytest_command(args, junit), copy, env, log)
    return classify(status, junit.read_text() if junit.is_file() else None)


def _commit() -> str:
    head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=REPO_ROOT, capture_output=True, text=True,
                          check=True).stdout.strip()
    dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=REPO_ROOT,
                           capture_output=True, text=True, check=True).stdout.strip()
    return head + (" (with uncommitted changes)" if dirty else "")


def markdown_table(rows: list[dict[str, object]]) -> list[str]:
    """One row per mutation: its verdict and the caught assertion (or why not)."""
    def cell(text: object) -> str:
        return str(text).replace("|", "\\|").replace("\n", " ")

    table = ["| mutation | what | tests run | verdict | assertion message (or why not caught) | s |",
             "|---|---|---|---|---|---|"]
    table += [f"| {r['mutation']} | {cell(r['what'])} | `{cell(r['tests'])}` | {r['verdict']} | {cell(r['detail'])} "
              f"| {r['seconds']} |" for r in rows]
    return table


def write_outputs(scratch: Path, stem: str, rows: list[dict[str, object]], table: list[str]) -> None:
    """The run's table (Markdown) and rows (JSON) into the scratch folder, the table printed."""
    (scratch / f"{stem}.md").write_text("\n".join(table) + "\n")
    (scratch / f"{stem}.json").write_text(json.dumps(rows, indent=2) + "\n")
    print("\n".join(table))


def write_record(record: Path, title: str, commit: str, result: str, table: list[str]) -> None:
    """The committed record of the last full run: title, commit, date, result, table."""
    record.write_text(
        f"# {title}\n\n"
        f"- commit: {commit}\n- date (UTC): {datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M}\n"
        f"- result: {result}\n\n" + "\n".join(table) + "\n")
    print(f"{record.stem.lower().replace('_', '-')}: wrote {record}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", nargs="+", help="run only these mutations (names)")
    parser.add_argument("--scratch", type=Path, help="scratch folder (default: a new temporary folder)")
    parser.add_argument("--keep", action="store_true", help="keep the scratch folder")
    args = parser.parse_args(argv)

    mutations = [m for m in MUTATIONS if not args.only or m.name in args.only]
    if args.only and len(mutations) != len(args.only):
        known = ", ".join(m.name for m in MUTATIONS)
        print(f"mutation-check: unknown mutation in {args.only}; known: {known}", file=sys.stderr)
        return 2

    scratch = args.scratch or Path(tempfile.mkdtemp(prefix="mutation-check-"))
    scratch.mkdir(parents=True, exist_ok=True)
    log = scratch / "mutation-check.log"
    print(f"mutation-check: scratch copy in {scratch} (log {log})", flush=True)
    copy = _copy_tree(scratch)
    env = dict(os.environ, PYTHONPATH=str(copy), PYTHONDONTWRITEBYTECODE="1")
    # The copy has no data folder beside it: point it at this checkout's.
    data = Path(os.environ.get("HARNESS_DATA_DIR", REPO_ROOT.parent / "shared" / "validation-data"))
    if data.is_dir():
        env["HARNESS_DATA_DIR"] = str(data.resolve())

    if _run(["coupling/Allwmake"], copy, env, log) != 0:
        print("mutation-check: the unmutated copy does not build (see the log)", file=sys.stderr)
        return 2
    selection: list[str] = []
    for m in mutations:
        print(f"  baseline: {' '.join(m.tests)}", flush=True)
        baseline = _pytest(copy, env, m.tests, scratch / f"{m.name}.baseline.log")
        if baseline.verdict != "NOT CAUGHT":
            print(f"mutation-check: the unmutated copy fails {' '.join(m.tests)} ({baseline.verdict}: "
                  f"{baseline.detail}): fix the suite first", file=sys.stderr)
            return 2
        selection.append(" ".join(m.tests))

    rows: list[dict[str, object]] = []
    for m in mutations:
        start = time.monotonic()
        originals = [(e, _apply(copy, e)) for e in m.edits]
        if m.rebuild and _run(["coupling/Allwmake"], copy, env, log) != 0:
            verdict, detail = "broken", "does not build (see the log)"
        else:
            test_log = scratch / f"{m.name}.pytest.log"
            test_log.unlink(missing_ok=True)
            outcome = _pytest(copy, env, m.tests, test_log)
            verdict, detail = outcome.verdict, outcome.detail
            with log.open("a") as out:
                out.write(test_log.read_text())
        for e, text in reversed(originals):
            (copy / e.path).write_text(text)
        rows.append({"mutation": m.name, "what": m.what, "tests": " ".join(m.tests), "verdict": verdict,
                     "detail": detail, "seconds": round(time.monotonic() - start, 1)})
        print(f"  {m.name}: {verdict}: {detail} ({rows[-1]['seconds']} s)", flush=True)
    if any(m.rebuild for m in mutations):
        _run(["coupling/Allwmake"], copy, env, log)  # leave the copy as it was

    table = markdown_table(rows)
    write_outputs(scratch, "mutation-check", rows, table)
    all_caught = all(r["verdict"] == "caught" for r in rows)
    if not args.only:
        # the record of the last full run (commit it): table, commit, date
        write_record(RECORD, "Last full mutation check (`make mutation-check`)", _commit(),
                     "every mutation caught" if all_caught else "NOT every mutation caught", table)
    if not args.keep and all_caught and args.scratch is None:
        shutil.rmtree(scratch, ignore_errors=True)
    print(f"mutation-check: {'every mutation caught' if all_caught else 'NOT every mutation caught'}")
    return 0 if all_caught else 1


if __name__ == "__main__":
    sys.exit(main())

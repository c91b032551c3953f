"""Specs -> run folders (harness/RUN_FOLDER.md).

Everything is validated and resolved before the first file is written; each run
folder is written in a hidden temporary sibling and renamed into place, so a
failure never leaves a half-written run folder.
"""

from __future__ import annotations

import shutil
import tempfile
from pathlib import Path
from typing import Any

from harness.derived import ResolvedRun, runs_of_tier
from harness.progress import iterate
from harness.run_folder_schema import RUN_SCHEMA, RunManifest, write_run_manifest
from harness.foamcase import decomposition, write_foam_case
from harness.liggghts_input import liggghts_script
from harness.seeding import Bed, lattice_bed, random_bed, write_particles_data
from harness.spec_files import load_all_specs, load_spec
from harness.specs import (CASE_NAMES, REPO_ROOT, TIERS, CaseSpec, LatticeBed, SpecError,
                           cases_dir_from_env, spec_hash, spec_path)


def tier_runs(tier: str, case: str | None = None, cases_dir: Path | None = None) -> list[tuple[Path, ResolvedRun]]:
    """(spec file, resolved run) for every run of a tier; raises SpecError."""
    if tier not in TIERS:
        raise SpecError("(command line)", "--tier", f"unknown tier {tier!r}; one of {', '.join(TIERS)}")
    root = cases_dir or cases_dir_from_env()
    if case is not None:
        if case not in CASE_NAMES:
            raise SpecError("(command line)", "--case", f"unknown case {case!r}; one of {', '.join(CASE_NAMES)}")
        specs = {case: load_spec(spec_path(case, root))}
    else:
        specs = load_all_specs(root)
    out = []
    for name, spec in specs.items():
        path = spec_path(name, root)
        try:
            out += [(path, r) for r in runs_of_tier(spec, tier)]
        except SpecError as exc:
            raise SpecError(path, exc.key, exc.reason) from None
    return out


def initial_bed(r: ResolvedRun) -> Bed:
    from harness.derived import lattice_counts

    spec: CaseSpec = r.spec
    if isinstance(r.bed, LatticeBed):
        assert r.bed_height is not None
        xs, ys, zs = lattice_counts(r.bed, spec, r.Lx, r.Ly, r.Lz, r.bed_height)
        p = spec.particles[r.bed.type - 1]
        return lattice_bed(xs, ys, zs, p.diameter, p.density, r.bed.type, count=r.type_counts[r.bed.type - 1])
    assert r.seed is not None
    return random_bed((r.Lx, r.Ly, r.Lz), r.type_counts, [p.diameter for p in spec.particles],
                      [p.density for p in spec.particles], seed=r.seed)


def _relative(path: Path) -> str:
    try:
        return str(path.resolve().relative_to(REPO_ROOT))
    except ValueError:
        return str(path.resolve())


def particle_roles(r: ResolvedRun) -> list[str]:
    """"small"/"large" for a bi-disperse bed (segregation index), else "single"."""
    d = [p.diameter for p in r.spec.particles]
    if len(d) == 1:
        return ["single"]
    if len(d) == 2:
        return ["small", "large"] if d[0] < d[1] else ["large", "small"]
    return ["mixed"] * len(d)


def run_manifest(r: ResolvedRun, spec_file: Path, np_: int) -> RunManifest:
    solver = r.spec.solver
    if np_ == 1:
        commands = {"prepare": [["blockMesh"]], "solve": [[solver]]}
    else:
        commands = {"prepare": [["blockMesh"], ["decomposePar", "-force"]],
                    "solve": [["mpirun", "-np", str(np_), solver, "-parallel"]]}
    roles = particle_roles(r)
    monitors = []
    for m in r.monitors:
        entry: dict[str, Any] = {"name": m.name, "type": m.type, "file": f"monitors/{m.name}.csv",
                                 "interval": m.interval, "quantity": m.quantity}
        if m.boxes:
            entry.update(elevation=m.elevation, boxes=[[list(a), list(b)] for a, b in m.boxes], x_centres=m.x_centres)
        if m.field:
            entry["field"] = m.field
        if m.type == "particleTypeHeight" and len(roles) == 2:
            entry.update(small_type=roles.index("small") + 1, large_type=roles.index("large") + 1)
        monitors.append(entry)
    a = r.tier_spec.averaging
    return RunManifest.model_validate({
        "schema": RUN_SCHEMA,
        "case": r.case, "run_id": r.run_id, "tier": r.tier,
        "comparable_with_experiment": r.tier_spec.comparable_with_experiment,
        "spec_file": _relative(spec_file), "spec_hash": spec_hash(spec_file),
        "conditions": r.conditions,
        "seed": r.seed,
        "replicate_group": r.run_id.rsplit("_seed", 1)[0] if r.seed is not None else None,
        "time_origin": r.time_origin,
        "np": np_,
        "decomposition": list(decomposition(np_, r)),
        "solver": solver,
        "end_time": r.end_time,
        "commands": commands,
        "_commands_note": "run in the run folder with harness.toolchain_env.foam_environment(); prepare once, solve again to resume",
        "averaging": {"method": a.method, "discard": a.discard, "batch_length": a.batch_length, "n_batches": a.n_batches},
        "monitors": monitors,
        "particle_types": [
            {"type": i + 1, "name": p.name, "diameter": p.diameter, "density": p.density, "count": n,
             "role": role}
            for i, (p, n, role) in enumerate(zip(r.spec.particles, r.type_counts, roles))
        ],
        "n_particles": r.n_particles,
        "n_cells": r.n_cells,
        "dem_timestep": r.contact.dem_timestep,
        "normal_stiffness": float(r.contact.k_n[0, 0]),
        "estimated_cost_s": round(r.estimated_cost_s, 1),
        "tier_reductions": r.reductions,
        "expected_outputs": [m["file"] for m in monitors] + ["timing.json"],
    })


def write_run_folder(target: Path, r: ResolvedRun, spec_file: Path, np_: int, bed: Bed) -> Path:
    """Write into a temporary sibling, then rename into place (replacing an old one)."""
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent))
    try:
        write_foam_case(tmp, r, np_)
        (tmp / "in.liggghts").write_text(liggghts_script(r))
        write_particles_data(tmp / "particles.data", bed, (r.Lx, r.Ly, r.Lz), len(r.spec.particles) + 1)
        (tmp / "monitors").mkdir()
        (tmp / "dem").mkdir()
        write_run_manifest(tmp, run_manifest(r, spec_file, np_))
        if target.exists():
            old = target.with_name(f".{target.name}.old")
            if old.exists():
                shutil.rmtree(old)
            target.rename(old)
            tmp.rename(target)
            shutil.rmtree(old)
        else:
            tmp.rename(target)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return target


def generate_campaign(tier: str, out: Path, case: str | None = None, np: int = 1,
                      cases_dir: Path | None = None, progress: bool = False) -> list[Path]:
    """Write the run folders <out>/<case>/<run_id> of a tier; returns them.

    Raises SpecError (nothing written) when a spec is invalid or a bed cannot be seeded."""
    if np < 1:
        raise SpecError("(command line)", "--np", "must be at least 1")
    runs = tier_runs(tier, case, cases_dir)
    beds = []
    iterator: Any = runs
    if progress:
        iterator = iterate(runs, f"seeding {tier}", unit="run")
    for path, r in iterator:
        try:
            beds.append(initial_bed(r))
        except ValueError as exc:
            raise SpecError(path, "initial_bed", str(exc)) from None
    written = []
    pairs: Any = list(zip(runs, beds))
    if progress:
        pairs = iterate(pairs, f"writing {tier}", unit="run")
    for (path, r), bed in pairs:
        written.append(write_run_folder(Path(out) / r.case / r.run_id, r, path, np, bed))
    return written

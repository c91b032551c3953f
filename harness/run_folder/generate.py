"""Specs -> run folders (contracts/RUN_FOLDER.md).

Everything is validated and resolved before the first file is written; each run is
turned into the run-folder builder's explicit options (harness/run_folder/options.py)
and written by the builder (harness/run_folder/builder.py), which writes it whole in a
hidden temporary sibling and renames it into place.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from contracts.names import NameError_, check_inside, check_name
from contracts.run_manifest import RUN_SCHEMA, RunManifest, write_run_manifest
from harness.cost.calibration_file import CostCalibrationError, CostModelChoice, choose_cost_model
from harness.cost.model import FALLBACK, predicted_core_s, predicted_wall_s
from harness.progress import iterate
from harness.run_folder.builder import build_run_folder
from harness.run_folder.options import (BoxMesh, DemOptions, GasOptions, MonitorOption, RunFolderOptions, SpeciesField,
                                        ThermalOptions, TimeControl)
from harness.spec.case_spec import (REPO_ROOT, TIERS, CaseSpec, LatticeBed, SpecError,
                                    case_names, cases_dir_from_env, spec_hash, spec_path)
from harness.spec.derived import ResolvedRun, ideal_gas_density, run_work, runs_of_tier
from harness.spec.loader import load_all_specs, load_spec
from harness.spec.seeding import Bed, lattice_bed, random_bed


def tier_runs(tier: str, case: str | None = None, cases_dir: Path | None = None) -> list[tuple[Path, ResolvedRun]]:
    """(spec file, resolved run) for every run of a tier; raises SpecError."""
    if tier not in TIERS:
        raise SpecError("(command line)", "--tier", f"unknown tier {tier!r}; one of {', '.join(TIERS)}")
    root = cases_dir or cases_dir_from_env()
    if case is not None:
        try:
            check_name("--case", case)
        except NameError_ as exc:
            raise SpecError("(command line)", "--case", str(exc).removeprefix("--case ")) from None
        known = case_names(root)
        if case not in known:
            raise SpecError("(command line)", "--case", f"unknown case {case!r}; one of {', '.join(known)}")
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
    from harness.spec.derived import lattice_counts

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


def run_manifest(r: ResolvedRun, spec_file: Path, np_: int, cost: CostModelChoice | None = None,
                 study: dict[str, Any] | None = None) -> RunManifest:
    """run.json of a run; ``study``: its block when the run belongs to a parameter study
    (contracts/run_manifest.py StudyEntry)."""
    cost = cost or CostModelChoice(FALLBACK, None)
    found = cost.bed_state(r.case, *r.bed_state_ids, r.end_time, r.n_particles)
    work = run_work(r, np_, cost.coefficients, found[1] if found else None)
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
        "replicate_group": r.condition_id if r.seed is not None else None,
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
        "estimated_cost_s": round(predicted_core_s(cost.coefficients, work), 1),
        "estimated_wall_s": round(predicted_wall_s(cost.coefficients, work), 1),
        "estimated_steps": {"dem": round(work.n_dem_steps), "gas": round(work.n_gas_steps),
                            **({"contact_pairs": round(work.contact_pairs, 1), "dem_work_factor": round(work.dem_work_factor, 3)}
                               if work.contact_pairs is not None else {})},
        "cost_model": cost.to_json(found[0] if found else None),
        "tier_reductions": r.reductions,
        "expected_outputs": [m["file"] for m in monitors] + ["timing.json"],
        **({"study": study} if study is not None else {}),
    })


def decomposition(np_: int, r: ResolvedRun) -> tuple[int, int, int]:
    """Split across the width (x) first: beds sit at the bottom, so a split in y would
    leave the particles on one rank; then across the depth. px must divide the x cells
    and pz the z cells (the solver's aligned-decomposition check, coupling/README.md
    "Parallel design"): Goldschmidt's 40 x 4 cells on 16 ranks is 8 x 1 x 2, not 16 x 1 x 1."""
    grid = _xz_grid(np_, r)
    if grid is None:
        # a y split leaves the bed on one rank, and the solver rejects it at start-up
        raise SpecError("(command line)", "--np",
                        f"{np_} ranks have no x-z processor grid for {r.case}'s {_cells(r)} mesh "
                        f"(px must divide the x cells, pz the z cells); counts that work: "
                        f"{', '.join(map(str, valid_rank_counts(r)))}")
    return grid


def _cells(r: ResolvedRun) -> str:
    return f"{sum(s[2] for s in r.x_segments)} x {r.y_cells} x {sum(s[2] for s in r.z_segments)}"


def _xz_grid(np_: int, r: ResolvedRun) -> tuple[int, int, int] | None:
    nx = sum(s[2] for s in r.x_segments)
    nz = sum(s[2] for s in r.z_segments)
    for px in range(min(np_, nx), 0, -1):
        if np_ % px == 0 and nx % px == 0 and nz % (np_ // px) == 0:
            return px, 1, np_ // px
    return None


def valid_rank_counts(r: ResolvedRun, up_to: int = 64) -> list[int]:
    """The rank counts up to ``up_to`` with an x-z processor grid for the run's mesh."""
    return [n for n in range(1, up_to + 1) if _xz_grid(n, r) is not None]


def neighbor_skin(r: ResolvedRun) -> float:
    """Skin of a tenth of the largest diameter (LIGGGHTS rebuilds lists on demand)."""
    return 0.1 * max(p.diameter for p in r.spec.particles)


def _thermal_options(r: ResolvedRun) -> ThermalOptions | None:
    """The ideal-gas part of a case (cfdDemRhoFoam): transportProperties' thermal and
    species sub-dictionaries, thermophysical species, 0/T and the species fields."""
    gas = r.spec.gas
    th, sp = gas.thermal, gas.species
    if th is None:
        return None
    transport = dict(
        molarMass=th.gas_molar_mass,
        Cp=th.gas_heat_capacity if isinstance(th.gas_heat_capacity, float) else "mixture",
        kappa=th.gas_conductivity, pOutlet=th.outlet_pressure, TInlet=th.inlet_temperature,
        TGasInitial=th.gas_initial_temperature, TWall=th.wall_temperature,
        TParticleInitial=th.particle_initial_temperature, CpParticle=th.particle_heat_capacity,
        heatTransferModel=th.heat_transfer_model,
    )
    species_dictionary = None
    if sp is not None and r.inlet_co2_mass_fraction is not None:
        assert r.species_schedule is not None
        a = sp.adsorption
        species_dictionary = dict(
            names=list(sp.molar_masses), molarMasses=dict(sp.molar_masses),
            carrier=sp.carrier, feed=sp.feed, diffusivity=sp.diffusivity,
            initialStateTime=r.species_schedule.initial_state_time,
            adsorption=dict(model=a.model, k0=a.pre_exponential, Ea=a.activation_energy, n=a.order,
                            qeCoefficient=a.equilibrium_coefficient, qeExponent=a.equilibrium_exponent,
                            heatOfAdsorption=a.heat_of_adsorption_per_mass),
        )
    # (name, molar mass, c_p) per species; the carrier alone when the case has no species
    if sp is None:
        assert isinstance(th.gas_heat_capacity, float)
        gas_species = [("N2", th.gas_molar_mass, th.gas_heat_capacity)]
    else:
        cps = sp.heat_capacities or {}
        gas_species = []
        for name, w in sp.molar_masses.items():
            cp = cps.get(name, th.gas_heat_capacity)
            assert isinstance(cp, float), f"species {name} has no heat capacity"
            gas_species.append((name, w, cp))
    # mass fractions: carrier 1 initially; the feed ramps linearly at the inlet from 0
    # to its mass fraction over the run's feed_ramp_start .. feed_ramp_end
    fields = []
    for name, _, _ in gas_species:
        is_feed = sp is not None and name == sp.feed
        initial = 0.0 if is_feed else 1.0
        ramp = None
        if r.species_schedule is not None and r.inlet_co2_mass_fraction is not None:
            x = r.inlet_co2_mass_fraction if is_feed else 1.0 - r.inlet_co2_mass_fraction
            feed = r.species_schedule
            ramp = ((0.0, initial), (feed.feed_ramp_start, initial), (feed.feed_ramp_end, x))
        fields.append(SpeciesField(name, initial, ramp))
    return ThermalOptions(
        transport=transport, gas_species=tuple(gas_species), outlet_pressure=th.outlet_pressure,
        inlet_temperature=th.inlet_temperature, initial_temperature=th.gas_initial_temperature,
        wall_temperature=th.wall_temperature, particle_temperature=th.particle_initial_temperature,
        # monitors/thermal.csv at the monitors' sampling rate
        log_interval=min((m.interval for m in r.monitors), default=0.0),
        species_dictionary=species_dictionary, species_fields=tuple(fields),
        adsorption=sp is not None,
    )


def run_folder_options(r: ResolvedRun, spec_file: Path, np_: int, bed: Bed,
                       cost: CostModelChoice | None = None, study: dict[str, Any] | None = None) -> RunFolderOptions:
    """The builder's options for one run of a case (tolerances: the builder's defaults;
    run.json priced by `cost`, default the fallback figures)."""
    gas = r.spec.gas
    th = gas.thermal
    density = gas.density if gas.density is not None else ideal_gas_density(th.outlet_pressure, th.gas_molar_mass, th.inlet_temperature)  # type: ignore[union-attr]
    c = r.contact
    return RunFolderOptions(
        solver=r.spec.solver,
        mesh=BoxMesh(tuple(r.x_segments), tuple(r.z_segments), r.Ly, r.y_cells,
                     None if r.jet_box is None else (r.jet_box[0], r.jet_box[2])),
        time=TimeControl(end_time=r.end_time, max_delta_t=r.max_delta_t,
                         first_delta_t=min(r.max_delta_t, 32 * c.dem_timestep),
                         write_interval=r.tier_spec.write_interval),
        gas=GasOptions(density=density, viscosity=gas.viscosity, drag_model=gas.drag_model,
                       inlet=tuple(r.inlet_schedule),
                       jet=None if r.jet_schedule is None else tuple(r.jet_schedule),
                       thermal=_thermal_options(r)),
        dem=DemOptions(bed=bed, n_types=len(r.spec.particles), dem_timestep=c.dem_timestep, k_n=c.k_n,
                       gamma_n=c.gamma_n, friction=c.friction, neighbour_skin=neighbor_skin(r),
                       title=f"{r.case} {r.run_id} ({r.tier}): written by harness generate"),
        manifest=run_manifest(r, spec_file, np_, cost, study),
        decomposition=decomposition(np_, r),
        monitors=tuple(MonitorOption(m.name, m.type, m.interval, tuple(m.boxes), m.field) for m in r.monitors),
    )


def run_folder_path(out: Path, case: str, run_id: str) -> Path:
    """``<out>/<case>/<run_id>``, each a name (contracts/names.py) and the folder inside
    ``out``; raises NameError_ in one line otherwise."""
    target = Path(out) / check_name("case", case) / check_name("run id", run_id)
    check_inside(target, out, f"run folder {case}/{run_id}")
    return target


def write_run_folder(target: Path, r: ResolvedRun, spec_file: Path, np_: int, bed: Bed,
                     cost: CostModelChoice | None = None, study: dict[str, Any] | None = None) -> Path:
    """Write one run folder with the run-folder builder (replacing an old one)."""
    return build_run_folder(target, run_folder_options(r, spec_file, np_, bed, cost, study))


def generate_campaign(tier: str, out: Path, case: str | None = None, np: int = 1,
                      cases_dir: Path | None = None, progress: bool = False,
                      cost: CostModelChoice | None = None) -> list[Path]:
    """Write the run folders <out>/<case>/<run_id> of a tier; returns them.

    Each run.json is priced by `cost` (default: this host's cost calibration, else the
    fallback; harness/cost/calibration_file.py). Raises SpecError (nothing written) when a
    spec or the cost calibration file is invalid or a bed cannot be seeded."""
    if np < 1:
        raise SpecError("(command line)", "--np", "must be at least 1")
    if cost is None:
        try:
            cost = choose_cost_model()
        except CostCalibrationError as exc:
            raise SpecError("(cost calibration)", "file", str(exc)) from None
    runs = tier_runs(tier, case, cases_dir)
    for path, r in runs:  # before anything is written
        try:
            run_folder_path(out, r.case, r.run_id)
        except NameError_ as exc:
            raise SpecError(path, "runs", str(exc)) from None
        decomposition(np, r)  # a rank count with no grid for this mesh: SpecError, one line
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
        written.append(write_run_folder(run_folder_path(out, r.case, r.run_id), r, path, np, bed, cost))
    return written

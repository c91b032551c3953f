"""Values derived from a spec's primary ones, and the resolution of one run of a tier.

Pure functions: each formula cites the report (small-scale-validation-report.txt)
equation or section it comes from. Nothing here is typed from the report's printed
results; tests compare these functions with them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from contracts.monitor_types import BOX_ROW_MONITORS
from harness.cost.model import (FALLBACK, BedState, CostCoefficients, Work, courant_limit, gas_steps,
                                predicted_core_s, scaled_velocity_factor)
from harness.spec.case_spec import TIERS, CaseSpec, LatticeBed, RandomBed, SpecError, Tier, is_close
from harness.spec.particle_physics import lattice_axis, normal_stiffness, pair_damping, particle_mass, reduced_mass, sphere_volume

MAX_COURANT = 0.9  # report ch. 2
MIN_CFD_STEPS = 60  # maxDeltaT <= end_time / this, so every run has >= 50 CFD steps
DEFAULT_MAX_DELTA_T = 1e-3


# --- contact (report eq. 2, harness.spec.particle_physics) ------------------------------------


@dataclass(frozen=True)
class ContactTable:
    """Per type pair (types 1..T, wall = T+1) matrices, LIGGGHTS peratomtypepair order."""

    k_n: np.ndarray
    eta_n: np.ndarray  # N s/m, per pair from its e and m_eff
    gamma_n: np.ndarray  # eta_n / m_eff (1/s): LIGGGHTS's relative `gamman`
    friction: np.ndarray
    restitution: np.ndarray
    dem_timestep: float


def contact_table(spec: CaseSpec) -> ContactTable:
    c = spec.contact
    masses = [particle_mass(p.diameter, p.density) for p in spec.particles]
    n = len(masses) + 1  # + wall
    wall = n - 1
    e = np.zeros((n, n))
    mu = np.zeros((n, n))
    for pair in c.pairs:
        i, j = (wall if t == "wall" else int(t) - 1 for t in pair.types)
        e[i, j] = e[j, i] = pair.restitution
        mu[i, j] = mu[j, i] = pair.friction
    a, b = (t - 1 for t in c.reference_pair)
    k_n = normal_stiffness(reduced_mass(masses[a], masses[b]), e[a, b], c.collision_time)
    eta, gamma = pair_damping(masses, e, k_n)
    e[wall, wall] = 1.0  # wall-wall never meets; LIGGGHTS still wants a value
    kn = np.full((n, n), k_n)
    return ContactTable(
        k_n=kn,
        eta_n=eta,
        gamma_n=gamma,
        friction=mu,
        restitution=e,
        dem_timestep=c.collision_time / c.dem_substeps,
    )


# --- case-specific derived values -------------------------------------------------------


def goldschmidt_counts(
    x_small: float, packing_fraction: float, Lx: float, h: float, Lz: float, d_small: float, d_large: float
) -> tuple[int, int]:
    """N_1 from report eq. 5, N_2 from eq. 6 (rounded to whole particles)."""
    n1 = 6.0 * x_small * packing_fraction * Lx * h * Lz / (math.pi * d_small**3)
    n2 = n1 * (1.0 - x_small) / x_small * (d_small / d_large) ** 3
    return round(n1), round(n2)


def flux_preserving_velocity(u_reported: float, reported_width: float, model_width: float) -> float:
    """Link ch. 4: same depth, wider model jet, same volumetric flux."""
    return u_reported * reported_width / model_width


def active_area_velocity(u_bg: float, Lx: float, Lz: float, blocked_area: float) -> float:
    """Patil ch. 6: U_in = U_bg Lx Lz / A_in, A_in = Lx Lz - (jet area)."""
    return u_bg * Lx * Lz / (Lx * Lz - blocked_area)


def mass_fraction(mole_fraction: float, molar_mass: float, other_molar_mass: float) -> float:
    """Binary mixture: X = Y W / (Y W + (1 - Y) W_other) (Li-Janssen ch. 7)."""
    y = mole_fraction
    return y * molar_mass / (y * molar_mass + (1.0 - y) * other_molar_mass)


def ideal_gas_density(pressure: float, molar_mass: float, temperature: float) -> float:
    return pressure * molar_mass / (8.314462618 * temperature)


# --- geometry helpers ---------------------------------------------------------------------


def split_axis(length: float, n_cells: int, cuts: list[float]) -> list[tuple[float, float, int]]:
    """Segments [a, b] with cell counts near the uniform spacing length / n_cells."""
    edges = [0.0, *sorted(cuts), length]
    spacing = length / n_cells
    segs = []
    for a, b in zip(edges[:-1], edges[1:]):
        if b - a <= 1e-12:
            continue
        segs.append((a, b, max(1, round((b - a) / spacing))))
    return segs


# --- one run of a tier -------------------------------------------------------------------


@dataclass(frozen=True)
class BoxMonitor:
    name: str
    type: str
    quantity: str
    interval: float
    elevation: float | None = None
    boxes: list[tuple[tuple[float, float, float], tuple[float, float, float]]] = field(default_factory=list)
    x_centres: list[float] = field(default_factory=list)
    field: str | None = None


@dataclass(frozen=True)
class SpeciesSchedule:
    """The species feed on the run's time axis (the spec's times times the tier's
    reduce.schedule_scale): the feed's inlet mass fraction ramps linearly from 0 over
    feed_ramp_start .. feed_ramp_end (Li-Janssen, report ch. 7), and the initial state,
    the reported t = 0, is at initial_state_time."""
    feed_ramp_start: float
    feed_ramp_end: float
    initial_state_time: float


@dataclass(frozen=True)
class ResolvedRun:
    case: str
    run_id: str
    tier: str
    spec: CaseSpec
    conditions: dict[str, float]
    Lx: float
    Ly: float
    Lz: float
    x_segments: list[tuple[float, float, int]]
    y_cells: int
    z_segments: list[tuple[float, float, int]]
    jet_box: tuple[float, float, float, float] | None  # x0, x1, z0, z1
    inlet_schedule: list[tuple[float, float]]
    jet_schedule: list[tuple[float, float]] | None
    type_counts: list[int]
    bed: LatticeBed | RandomBed
    bed_height: float | None
    seed: int | None
    monitors: list[BoxMonitor]
    tier_spec: Tier
    end_time: float
    max_delta_t: float
    contact: ContactTable
    inlet_co2_mass_fraction: float | None
    estimated_cost_s: float
    reductions: list[str]
    time_origin: float  # simulated time of the reported t = 0 (run.json time_origin)
    # the tier's reduce.schedule_scale (1: the spec's schedule), already applied to
    # inlet_schedule and species_schedule
    schedule_scale: float = 1.0
    species_schedule: SpeciesSchedule | None = None  # None: the case has no species
    # (run id, condition id) of the case's run whose measured bed state prices this one:
    # None, its own; a study variant (harness/study/plan.py), its base run's
    priced_as_run: tuple[str, str] | None = None

    @property
    def n_particles(self) -> int:
        return sum(self.type_counts)

    @property
    def condition_id(self) -> str:
        """The run's condition without its replicate seed (run.json replicate_group)."""
        return self.run_id.rsplit("_seed", 1)[0] if self.seed is not None else self.run_id

    @property
    def bed_state_ids(self) -> tuple[str, str]:
        """(run id, condition id) under which the cost model looks up a measured bed state."""
        return self.priced_as_run or (self.run_id, self.condition_id)

    @property
    def n_cells(self) -> int:
        return sum(s[2] for s in self.x_segments) * self.y_cells * sum(s[2] for s in self.z_segments)

    @property
    def min_cell_size(self) -> float:
        sizes = [(b - a) / n for a, b, n in self.x_segments + self.z_segments]
        return min(min(sizes), self.Ly / self.y_cells)


def _schedule(ramp: list[tuple[float, float]], target: float, where: str) -> list[tuple[float, float]]:
    """The ramp up to its first point at the run's velocity (Muller, Goldschmidt ch. 3, 5)."""
    if not ramp:
        return [(0.0, target)]
    for k, (_, u) in enumerate(ramp):
        if is_close(u, target, 1e-6):
            return [tuple(p) for p in ramp[: k + 1]]  # type: ignore[misc]
    raise SpecError("", where, f"the run's inlet velocity {target:g} m/s is not a point of inlet.ramp")


def lattice_counts(bed: LatticeBed, spec: CaseSpec, Lx: float, Ly: float, Lz: float, height: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    spacing = spec.mesh.report_cell_size / (1 if bed.per_cell == 1 else 2)
    d = spec.particles[bed.type - 1].diameter
    if spacing < d * (1 - 1e-9):
        raise SpecError("", "initial_bed.per_cell", f"lattice spacing {spacing:g} m is below the diameter {d:g} m (overlap)")
    r = d / 2
    ox, _, oz = bed.origin
    return (
        lattice_axis(ox, spacing, Lx, r),
        lattice_axis(0.0, spacing, Ly, r, top=height),
        lattice_axis(oz, spacing, Lz, r),
    )


def lattice_fill_count(bed: LatticeBed, spec: CaseSpec, axes: tuple[np.ndarray, np.ndarray, np.ndarray],
                       n_sites: int, run_sets_height: bool, where: str, notes: list[str]) -> int:
    """Particles of a lattice bed with `count` (the report's model count): `count` on the
    spec's own bed, every site of a bed a tier has reduced (another width, depth or
    height gives other sites); SpecError if `count` exceeds the sites of the spec's bed."""
    assert bed.count is not None
    if run_sets_height:
        raise SpecError("", f"{where}.bed_height", "initial_bed.count belongs to initial_bed.height; give one of them per run")
    g = spec.geometry
    full = lattice_counts(bed, spec, g.Lx, g.Ly, g.Lz, bed.height)
    n_full = math.prod(len(a) for a in full)
    if bed.count > n_full:
        raise SpecError("", "initial_bed.count",
                        f"{bed.count} particles do not fit the {n_full} lattice sites up to the bed height {bed.height:g} m")
    if all(len(a) == len(b) and np.allclose(a, b, rtol=0.0, atol=1e-12) for a, b in zip(axes, full)):
        return bed.count
    notes.append(f"reduced bed: every lattice site ({n_sites}), not the full bed's count {bed.count}")
    return n_sites


# Box monitors that average over the cells whose centre lies in the box (the solver's
# gasVolumeFraction, coupling/src/cfdDemCoupling/monitors/monitorTypes.C, boundBox::contains
# with its edges included); particleVelocity boxes hold particles, not cells.
CELL_BOX_MONITORS: tuple[str, ...] = ("gasVolumeFraction",)


def _centres(segments: list[tuple[float, float, int]]) -> np.ndarray:
    return np.concatenate([a + (np.arange(n) + 0.5) * (b - a) / n for a, b, n in segments])


def _mesh_text(x_segments: list[tuple[float, float, int]], ny: int, z_segments: list[tuple[float, float, int]]) -> str:
    return f"{sum(s[2] for s in x_segments)} x {ny} x {sum(s[2] for s in z_segments)}"


def cell_box_problem(boxes: list[tuple[tuple[float, float, float], tuple[float, float, float]]],
                     x_segments: list[tuple[float, float, int]], y_axis: tuple[float, int],
                     z_segments: list[tuple[float, float, int]]) -> str | None:
    """Why a cell-averaging box row cannot be trusted on this mesh, or None: an edge of a
    box that passes through a row of cell centres (whether those cells are in the box is
    then decided by round-off: a 16 x 64 x 4 Müller mesh puts the centres of two cell rows
    exactly on the edges of the 2.75 mm box at 16.5 mm), or a box that holds no cell centre
    (its mean is always nan)."""
    Ly, ny = y_axis
    axes = (_centres(x_segments), (np.arange(ny) + 0.5) * Ly / ny, _centres(z_segments))
    sizes = [np.min(np.diff(np.concatenate([[0.0], c]))) if c.size else 1.0 for c in axes]
    for lo, hi in boxes:
        for axis, (centres, a, b, size) in enumerate(zip(axes, lo, hi, sizes)):
            tol = 1e-6 * size
            for edge in (a, b):
                on = centres[np.abs(centres - edge) <= tol]
                if on.size:
                    return (f"the box edge {'xyz'[axis]} = {edge * 1e3:.6g} mm passes through cell centres, so which "
                            f"cells it averages is decided by round-off; give a box_height (or width) that holds "
                            f"whole cells of this mesh")
            if not np.any((centres > a) & (centres < b)):
                return f"a box ({'xyz'[axis]} {a * 1e3:.6g}..{b * 1e3:.6g} mm) holds no cell centre: its mean would always be nan"
    return None


def species_schedule(spec: CaseSpec, schedule_scale: float) -> SpeciesSchedule | None:
    """The species feed's times on the run's time axis (None: the case has no species)."""
    sp = spec.gas.species
    if sp is None:
        return None
    start = sp.feed_ramp_start * schedule_scale
    return SpeciesSchedule(feed_ramp_start=start, feed_ramp_end=start + sp.feed_ramp_duration * schedule_scale,
                           initial_state_time=sp.initial_state_time * schedule_scale)


def time_origin(spec: CaseSpec, end_time: float, species: SpeciesSchedule | None) -> float:
    """Simulated time of the reported t = 0: Li-Janssen's initial state (report ch. 7,
    t = 4 s, on the run's time axis), Goldschmidt's end of settling (ch. 5, "the first
    2 s ... disregarded"); a run that ends before the settling ends keeps the raw time
    (origin 0)."""
    if species is not None:
        return species.initial_state_time
    bed = spec.initial_bed
    if isinstance(bed, RandomBed) and bed.settling_time < end_time:
        return bed.settling_time
    return 0.0


def resolve_run(spec: CaseSpec, tier_name: str, run_index: int, seed_index: int = 0) -> ResolvedRun:
    """Everything the writers need for one run of one tier. Raises SpecError (key only)."""
    tier: Tier = getattr(spec.tiers, tier_name)
    run = spec.runs[run_index]
    red = tier.reduce
    notes: list[str] = []
    g = spec.geometry
    Lx, Ly, Lz = g.Lx, g.Ly, g.Lz
    cells = list(spec.mesh.cells)
    if red is not None:
        for axis, k in (("Lx", 0), ("Ly", 1), ("Lz", 2)):
            v = getattr(red, axis)
            if v is not None:
                old = getattr(g, axis)
                cells[k] = max(1, round(cells[k] * v / old))
                notes.append(f"{axis} {old * 1e3:g} -> {v * 1e3:g} mm")
        Lx, Ly, Lz = red.Lx or Lx, red.Ly or Ly, red.Lz or Lz
        if red.cells is not None:
            cells = list(red.cells)
    cond = run.conditions
    where = f"runs[{run_index}].conditions"

    # jet and the mesh blocks around it
    inlet = spec.inlet
    jet_box = None
    x_cuts: list[float] = []
    z_cuts: list[float] = []
    if inlet.jet is not None:
        j = inlet.jet
        jet_box = (j.x_centre - j.width / 2, j.x_centre + j.width / 2, j.z_centre - j.depth / 2, j.z_centre + j.depth / 2)
        x0, x1, z0, z1 = jet_box
        if x0 <= 0 or x1 >= Lx or z0 <= 0 or z1 >= Lz:
            raise SpecError("", "inlet.jet", f"the jet [{x0:g}, {x1:g}] x [{z0:g}, {z1:g}] m is not inside the inlet plane")
        x_cuts, z_cuts = [x0, x1], [z0, z1]
    x_segments = split_axis(Lx, cells[0], x_cuts)
    z_segments = split_axis(Lz, cells[2], z_cuts)

    # inlet velocities
    if inlet.velocity == "U_in":
        if cond.U_in is None:
            raise SpecError("", f"{where}.U_in", "required value missing")
        u_in = cond.U_in
    else:
        if cond.U_bg is None:
            raise SpecError("", f"{where}.U_bg", "required value missing")
        blocked = (jet_box[1] - jet_box[0]) * (jet_box[3] - jet_box[2]) if jet_box else 0.0
        u_in = active_area_velocity(cond.U_bg, g.Lx, g.Lz, blocked)
    inlet_schedule = _schedule(list(inlet.ramp), u_in, "inlet.ramp")
    scale = red.schedule_scale if red is not None and red.schedule_scale is not None else 1.0
    if scale != 1.0:
        inlet_schedule = [(t * scale, u) for t, u in inlet_schedule]
        notes.append(f"schedule x {scale:g}: the inlet ramp and species feed times scaled")
    jet_schedule = None
    conditions: dict[str, float] = {k: v for k, v in cond.model_dump().items() if v is not None}
    if inlet.jet is not None:
        if inlet.jet.velocity == "zero":
            jet_schedule = [(0.0, 0.0)]
        else:
            if cond.U_jet is None:
                raise SpecError("", f"{where}.U_jet", "required value missing")
            u_jet = cond.U_jet
            if inlet.jet.reported_width is not None:
                u_jet = flux_preserving_velocity(cond.U_jet, inlet.jet.reported_width, inlet.jet.width)
            jet_schedule = [(0.0, u_jet)]
            conditions["U_jet_model"] = u_jet
    conditions["U_inlet_model"] = u_in

    # initial bed and particle counts
    bed = spec.initial_bed
    seed = None
    bed_height = None
    if isinstance(bed, LatticeBed):
        if bed.height > g.Ly:
            raise SpecError("", "initial_bed.height", f"bed height {bed.height:g} m does not fit the domain height {g.Ly:g} m")
        bed_height, height_key = bed.height, "initial_bed.height"
        if cond.bed_height is not None:
            bed_height, height_key = cond.bed_height, f"{where}.bed_height"
        if red is not None and red.bed_height is not None:
            notes.append(f"bed height {bed_height * 1e3:g} -> {red.bed_height * 1e3:g} mm")
            bed_height, height_key = red.bed_height, f"tiers.{tier_name}.reduce.bed_height"
        if red is not None and red.bed_height_scale is not None:
            scaled = bed_height * red.bed_height_scale
            notes.append(f"bed height {bed_height * 1e3:g} -> {scaled * 1e3:.3g} mm (x {red.bed_height_scale:g})")
            bed_height, height_key = scaled, f"tiers.{tier_name}.reduce.bed_height_scale"
        if bed_height > Ly:
            raise SpecError("", height_key, f"bed height {bed_height:g} m does not fit the domain height {Ly:g} m")
        xs, ys, zs = lattice_counts(bed, spec, Lx, Ly, Lz, bed_height)
        n = len(xs) * len(ys) * len(zs)
        if n == 0:
            raise SpecError("", "initial_bed", "the lattice bed holds no particle inside the domain")
        if bed.count is not None:
            n = lattice_fill_count(bed, spec, (xs, ys, zs), n, cond.bed_height is not None, where, notes)
        type_counts = [0] * len(spec.particles)
        type_counts[bed.type - 1] = n
    else:
        if cond.X_small is None:
            raise SpecError("", f"{where}.X_small", "required value missing")
        if len(spec.particles) != 2:
            raise SpecError("", "particles", "a random bi-disperse bed needs exactly two types (small, large)")
        h = bed.static_height
        if red is not None and red.static_height is not None:
            notes.append(f"static bed height {h * 1e3:g} -> {red.static_height * 1e3:g} mm")
            h = red.static_height
        small, large = spec.particles
        n1, n2 = goldschmidt_counts(cond.X_small, bed.packing_fraction, Lx, h, Lz, small.diameter, large.diameter)
        type_counts = [n1, n2]
        solid = sum(n * sphere_volume(p.diameter) for n, p in zip(type_counts, spec.particles))
        if solid / (Lx * Ly * Lz) > 0.3:
            raise SpecError("", "initial_bed", f"random bed fills {solid / (Lx * Ly * Lz):.2f} of the domain; random placement needs < 0.3")
        seed = spec.seeds[seed_index]
        if 0.0 < bed.settling_time and tier.end_time <= bed.settling_time:
            notes.append(f"ends before the {bed.settling_time:g} s settling: results on the raw time axis (time_origin 0)")

    # monitors, clipped to nothing: a monitor outside the domain is an error
    monitors: list[BoxMonitor] = []
    for k, m in enumerate(spec.monitors):
        interval = tier.sample_interval or m.interval
        if m.type in BOX_ROW_MONITORS:
            assert m.elevation is not None and m.box_width is not None and m.box_height is not None
            nbox = round(Lx / m.box_width)
            if nbox < 1 or not is_close(nbox * m.box_width, Lx, 1e-6):
                raise SpecError("", f"monitors[{k}].box_width", f"{m.box_width:g} m does not tile the width {Lx:g} m")
            y0, y1 = m.elevation - m.box_height / 2, m.elevation + m.box_height / 2
            z0, z1 = m.z_range if m.z_range else (0.0, Lz)
            if y0 < -1e-12 or y1 > Ly + 1e-12 or z0 < -1e-12 or z1 > Lz + 1e-12 or z1 <= z0:
                raise SpecError("", f"monitors[{k}]", f"monitor {m.name} ({y0:g}..{y1:g} m high, z {z0:g}..{z1:g} m) is outside the domain")
            boxes = [((i * m.box_width, y0, z0), ((i + 1) * m.box_width, y1, z1)) for i in range(nbox)]
            if m.type in CELL_BOX_MONITORS:
                problem = cell_box_problem(boxes, x_segments, (Ly, cells[1]), z_segments)
                if problem is not None:
                    raise SpecError("", f"monitors[{k}]", f"monitor {m.name} on the {_mesh_text(x_segments, cells[1], z_segments)} "
                                    f"mesh: {problem}")
            monitors.append(BoxMonitor(m.name, m.type, m.quantity, interval, m.elevation, boxes,
                                       [(i + 0.5) * m.box_width for i in range(nbox)]))
        else:
            monitors.append(BoxMonitor(m.name, m.type, m.quantity, interval, field=m.field))

    contact = contact_table(spec)
    max_dt = min(tier.max_delta_t or DEFAULT_MAX_DELTA_T, tier.end_time / MIN_CFD_STEPS)
    co2 = None
    sp = spec.gas.species
    if sp is not None:
        if cond.Y_CO2 is None:
            raise SpecError("", f"{where}.Y_CO2", "required value missing")
        co2 = mass_fraction(cond.Y_CO2, sp.molar_masses[sp.feed], sp.molar_masses[sp.carrier])
        conditions["X_CO2_inlet"] = co2

    run_id = run.id if seed is None else f"{run.id}_seed{seed}"
    species = species_schedule(spec, scale)
    resolved = ResolvedRun(
        case=spec.case, run_id=run_id, tier=tier_name, spec=spec, conditions=conditions,
        Lx=Lx, Ly=Ly, Lz=Lz, x_segments=x_segments, y_cells=cells[1], z_segments=z_segments,
        jet_box=jet_box, inlet_schedule=inlet_schedule, jet_schedule=jet_schedule,
        type_counts=type_counts, bed=bed, bed_height=bed_height, seed=seed, monitors=monitors,
        tier_spec=tier, end_time=tier.end_time, max_delta_t=max_dt, contact=contact,
        inlet_co2_mass_fraction=co2, estimated_cost_s=0.0, reductions=notes,
        time_origin=time_origin(spec, tier.end_time, species), schedule_scale=scale, species_schedule=species,
    )
    return with_cost(resolved)


def first_delta_t(r: ResolvedRun) -> float:
    """controlDict deltaT (harness/run_folder/foamcase.py): one gas step of 32 DEM steps at most."""
    return min(r.max_delta_t, 32 * r.contact.dem_timestep)


def velocity_reached(schedule: list[tuple[float, float]], end_time: float) -> float:
    """The largest speed of a piecewise-linear (time, speed) schedule up to end_time
    (a run that ends inside its inlet ramp never sees the ramp's last speed)."""
    times = [t for t, _ in schedule]
    speeds = [u for _, u in schedule]
    inside = [u for t, u in schedule if t <= end_time]
    return max(inside + [float(np.interp(end_time, times, speeds))])


def jet_speed(r: ResolvedRun) -> float:
    """The largest speed of the run's jet schedule; 0 without a jet."""
    return max((u for _, u in r.jet_schedule), default=0.0) if r.jet_schedule else 0.0


def estimated_cfd_steps(r: ResolvedRun, c: CostCoefficients = FALLBACK, bed: BedState | None = None) -> int:
    """Gas steps: the adjustable step grows from deltaT to the Courant limit (Co 0.9 at
    the largest gas speed: a velocity factor x the inlet's superficial speed reached by
    the end of the run, or the jet) or maxDeltaT, whichever is smaller
    (harness.cost.model.gas_steps). The factor is the bed's own when a measured bed
    state has one (scaled to this bed's depth when it was measured on another bed:
    harness.cost.model.scaled_velocity_factor), else the calibration's."""
    if bed is not None and bed.courant_velocity_factor:
        factor = scaled_velocity_factor(bed.courant_velocity_factor, bed.n_particles, r.n_particles)
    else:
        factor = c.courant_velocity_factor
    u = max(velocity_reached(r.inlet_schedule, r.end_time) * factor, jet_speed(r))
    dt = min(r.max_delta_t, courant_limit(MAX_COURANT, r.min_cell_size, u))
    return int(gas_steps(r.end_time, first_delta_t(r), dt))


def run_work(r: ResolvedRun, np_: int, c: CostCoefficients = FALLBACK, bed: BedState | None = None) -> Work:
    """What the run will step, for the cost model: contact pairs and gas speed from a
    measured bed state of the same case and condition, else the packing estimate and
    the calibration's velocity factor."""
    pairs = bed.contact_pairs_per_particle * r.n_particles if bed is not None else None
    return Work(solver=r.spec.solver, np=np_, n_particles=r.n_particles, n_cells=r.n_cells,
                n_dem_steps=r.end_time / r.contact.dem_timestep, n_gas_steps=estimated_cfd_steps(r, c, bed),
                contact_pairs=pairs, dem_work_factor=(bed.dem_work_factor or 1.0) if bed is not None else 1.0)


class BedStates(Protocol):
    """Where measured bed states come from (harness.cost.calibration_file.CostModelChoice)."""

    def bed_state(self, case: str, run_id: str, condition_id: str, end_time: float,
                  n_particles: int | None = None) -> tuple[str, BedState] | None: ...


def bed_of(model: BedStates, r: ResolvedRun) -> BedState | None:
    """The measured bed state that prices r, None: the packing estimate."""
    found = model.bed_state(r.case, *r.bed_state_ids, r.end_time, r.n_particles)
    return found[1] if found else None


def estimated_cost_s(r: ResolvedRun, c: CostCoefficients = FALLBACK, np_: int = 1, bed: BedState | None = None) -> float:
    """Core-seconds of the run by the cost model (harness/cost/model.py) with coefficients c:
    the calibration of `harness calibrate`, or the documented fallback."""
    return predicted_core_s(c, run_work(r, np_, c, bed))


def with_cost(r: ResolvedRun, c: CostCoefficients = FALLBACK, bed: BedState | None = None) -> ResolvedRun:
    from dataclasses import replace

    return replace(r, estimated_cost_s=estimated_cost_s(r, c, bed=bed))


def runs_of_tier(spec: CaseSpec, tier_name: str) -> list[ResolvedRun]:
    """Every run of a tier: release replicates each condition over the first n seeds."""
    tier: Tier = getattr(spec.tiers, tier_name)
    n_seeds = tier.replicates if isinstance(spec.initial_bed, RandomBed) else 1
    if n_seeds > len(spec.seeds):
        raise SpecError("", f"tiers.{tier_name}.replicates", f"{n_seeds} replicates but only {len(spec.seeds)} seeds")
    out = []
    for i in range(len(spec.runs)):
        for s in range(n_seeds):
            try:
                out.append(resolve_run(spec, tier_name, i, s))
            except SpecError as exc:
                raise SpecError(exc.file, exc.key, f"{exc.reason} (tier {tier_name})") from None
    return out


def check_case(spec: CaseSpec) -> None:
    """Resolve every run of every tier: raises SpecError on a bed or monitor that does not fit."""
    for tier_name in TIERS:
        runs_of_tier(spec, tier_name)


def run_summary(r: ResolvedRun) -> dict[str, Any]:
    return {
        "case": r.case, "run_id": r.run_id, "tier": r.tier,
        "comparable_with_experiment": r.tier_spec.comparable_with_experiment,
        "conditions": {k: round(v, 6) for k, v in r.conditions.items()},
        "particles": r.n_particles, "end_time": r.end_time,
        "estimated_cost_s": round(r.estimated_cost_s, 1),
    }

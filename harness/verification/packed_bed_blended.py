"""Check 3b: the blended Gidaspow law (GidaspowBlended) across its transition eps = 0.8.

Check 3 (packed_bed.py) reads Ergun below the transition with GidaspowSharp; every
case runs GidaspowBlended, whose blend phi = arctan(262.5 (eps - 0.8)) / pi + 0.5
(MFIX-Exa; coupling/README.md, "Drag") no coupled run exercised. This one is check
3's frozen lattice bed (8 spheres per 2.5 mm cell at the quarter points, slip gas
walls, probe planes at cell centres), stacked in three zones of 6 cell layers whose
sphere diameters put the zone's cells at eps = 0.79, 0.80 and 0.81 (phi = 0.12,
0.50, 0.88), with 2 empty layers above. One run covers the three: in a frozen bed the
superficial velocity U is the same in every zone (continuity), and the probe cells
(zone layers 2 and 4) and the cells next to them lie inside their zone, so the
pressure gradient between them is the zone's own.

Reference: steady, uniform, frozen bed with slip walls; the gas momentum equation of
coupling/README.md ("Equations as implemented", model A) loses its time, convective
and viscous terms and is 0 = -eps dp/dy - eps rho_g g - Ksl u, with the
interstitial u = U / eps and Ksl = sum_p K_p / V_c = n beta V_p / ((1 - eps) V_c) =
beta (n V_p / V_c = 1 - eps, the deposited eps). Hence

    -dp/dy - rho_g g = beta(eps, |u - v| = U / eps) U / eps^2

with beta = references.gidaspow_beta (blended). Its Ergun branch is exactly
references.ergun_pressure_gradient, check 3's reference. eps is the solver's own
(gasVolumeFraction monitor over the cells between the zone's probe planes, 15
digits), and it is also what the drag law sees: in a uniform lattice eps_p = eps_c.

Why these eps and velocities: Ergun and Wen-Yu almost agree at low Re (at eps 0.8,
U 0.1 m/s: +-1.4 % of the blend), so U = 0.3 and 0.6 m/s (Re 18, 36), where the
sharp law misses the blend by -6.1 / -13 % at eps 0.80, +1.4 / +2.7 % at 0.79 and
-1.4 / -3.3 % at 0.81; eps 0.79 and 0.81 rather than 0.78 and 0.82 because the blend
is still far from either branch there (0.78: the sharp law is within 0.75 % at U 0.3),
so a wrong slope also shows (150 instead of 262.5: phi 0.19 instead of 0.12 at 0.79,
-1.7 % at U 0.6; +2.1 % at 0.81). Tolerance 0.5 %, check 3's: it reads Ergun to 2e-6 (README), and
here the reference is the same balance with another beta; 0.5 % is below a third of
the smallest of the sharp law's misses above.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from harness.spec.particle_physics import cell_lattice
from harness.verification import references as ref
from harness.verification.liggghts import ContactSpec, ParticleType
from harness.verification.result import CheckResult, compare, not_run
from harness.verification.solver import (
    SolverMissing, probes_block, read_function_object, read_monitor, run_case, solver_path, time_window_mean,
)
from harness.verification.verification_case import Box, VerificationCase, write_run_folder

TOL = 0.005
EPS_GUARD = 0.002  # a zone's measured eps further than this from its design eps: the bed is not the one designed
DENSITY = 2500.0
PER_CELL = 8  # cell_lattice's quarter points
CELL = 2.5e-3  # cubic cells, as check 3
ZONE_EPS = (0.79, 0.80, 0.81)  # bottom to top
ZONE_LAYERS = 6
EMPTY_LAYERS = 2
PROBE_LAYERS = (2, 4)  # within a zone: both probe cells and their neighbours inside it
VELOCITIES = (0.3, 0.6)
PLATEAU = 0.04  # s per velocity; gas relaxation rho / beta <= 4 ms here, the window starts >= 23 ms after a step


def lattice_diameter(eps: float, per_cell: int = PER_CELL, cell: float = CELL) -> float:
    """d for a cell eps of per_cell spheres in a cubic cell: eps = 1 - n (pi/6) (d/dx)^3."""
    return cell * ((1.0 - eps) / (per_cell * math.pi / 6.0)) ** (1.0 / 3.0)


def result_name(eps: float, u: float) -> str:
    return f"packed_bed_blended_eps{eps:.2f}_U{u:g}"


def probe_planes(zone: int) -> tuple[float, float]:
    """y of the zone's two probe planes (cell centres)."""
    first = zone * ZONE_LAYERS
    return tuple((first + j + 0.5) * CELL for j in PROBE_LAYERS)  # type: ignore[return-value]


def build_case(drag_model: str = "GidaspowBlended") -> VerificationCase:
    """`drag_model` other than the default only to show that the check fails on it."""
    nx = nz = 4
    ny = len(ZONE_EPS) * ZONE_LAYERS + EMPTY_LAYERS
    box = Box(nx * CELL, ny * CELL, nz * CELL, nx, ny, nz)
    types = [ParticleType(lattice_diameter(e), DENSITY) for e in ZONE_EPS]
    bed_layers = len(ZONE_EPS) * ZONE_LAYERS
    pos = cell_lattice((CELL, CELL, CELL), (nx, bed_layers, nz))
    # cell_lattice fills layer by layer (y outermost): layer j = rows j * per_layer ...
    per_layer = nx * nz * PER_CELL
    particle_type = np.repeat(np.arange(bed_layers) // ZONE_LAYERS + 1, per_layer)
    table: list[tuple[float, float]] = []
    for i, u in enumerate(VELOCITIES):
        table += [(i * PLATEAU + (0.005 if i else 0.0), u), ((i + 1) * PLATEAU, u)]
    xz = [0.375 * box.lx, 0.625 * box.lx]  # the four cells around the axis, as check 3
    points = [(x, y, z) for zone in range(len(ZONE_EPS)) for y in probe_planes(zone) for x in xz for z in xz]
    boxes = [((0.0, lo, 0.0), (box.lx, hi, box.lz)) for lo, hi in map(probe_planes, range(len(ZONE_EPS)))]
    return VerificationCase(
        box=box, types=types,
        # no contacts: lattice spacing 1.25 mm > the largest d (0.92 mm); check 3's contact and DEM step
        contact=ContactSpec.from_collision_time(types[0], 1e-4, 0.97, 0.97),
        particle_type=particle_type, positions=pos, inlet_table=table,
        end_time=len(VELOCITIES) * PLATEAU, frozen=True, gas_slip_walls=True, max_delta_t=2.5e-4,
        monitors={"zone_voidage": {"type": "gasVolumeFraction", "interval": 0.005, "boxes": boxes}},
        function_objects=probes_block("pressureProbes", "p", points),
        drag_model=drag_model,
    )


def blended_pressure_gradient(u: float, eps: float, diameter: float, rho_gas: float, mu_gas: float) -> float:
    """-dp/dy - rho_g g = beta U / eps^2 (module docstring), beta of GidaspowBlended at slip U / eps."""
    return ref.gidaspow_beta(eps, u / eps, diameter, rho_gas, mu_gas, blended=True) * u / eps**2


def check_packed_bed_blended(workdir: Path, drag_model: str = "GidaspowBlended") -> list[CheckResult]:
    names = [result_name(e, u) for e in ZONE_EPS for u in VELOCITIES]
    try:
        solver_path()
        case = build_case(drag_model)
        folder = write_run_folder(workdir / "packed_bed_blended", case, "packed_bed_blended")
        run_case(folder, label="packed_bed_blended")
    except SolverMissing as err:
        return [not_run(n, float("nan"), TOL, "Pa/m", str(err)) for n in names]
    voidage = read_monitor(folder, "zone_voidage")
    probes = read_function_object(folder, "pressureProbes", "p")
    results = []
    for zone, (eps_design, p_type) in enumerate(zip(ZONE_EPS, case.types)):
        eps = float(voidage[f"eps_{zone}"].mean())
        y_low, y_high = probe_planes(zone)
        first = 1 + 8 * zone  # probe columns: 4 at y_low, then 4 at y_high, zone by zone
        for i, u in enumerate(VELOCITIES):
            t1 = (i + 1) * PLATEAU
            t0 = t1 - 0.3 * PLATEAU
            low = np.mean([time_window_mean(probes, t0, t1, c) for c in range(first, first + 4)])
            high = np.mean([time_window_mean(probes, t0, t1, c) for c in range(first + 4, first + 8)])
            gradient = (low - high) / (y_high - y_low) - case.rho_gas * ref.GRAVITY
            reference = blended_pressure_gradient(u, eps, p_type.diameter, case.rho_gas, case.mu_gas)
            branches = {law: beta_fn(eps, u / eps, p_type.diameter, case.rho_gas, case.mu_gas) * u / eps**2
                        for law, beta_fn in (("Ergun", ref.ergun_beta), ("Wen-Yu", ref.wen_yu_beta))}
            result = compare(
                result_name(eps_design, u), gradient, reference, TOL, "Pa/m",
                detail=f"{drag_model}, U {u} m/s, d {p_type.diameter * 1e3:.4f} mm, measured eps {eps:.6f} "
                       f"(phi {ref.wen_yu_weight(eps):.3f}), mean over t in [{t0:.3g}, {t1:.3g}] s, hydrostatic "
                       f"rho_g g removed; Ergun {branches['Ergun']:.4g}, Wen-Yu {branches['Wen-Yu']:.4g} Pa/m")
            if abs(eps - eps_design) > EPS_GUARD:
                result = result.model_copy(update={
                    "passed": False,
                    "detail": f"zone eps {eps:.4f} is not the design {eps_design}: not across the transition; "
                              + result.detail})
            results.append(result)
    return results

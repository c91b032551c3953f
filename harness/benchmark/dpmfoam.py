"""The DPMFoam (OpenFOAM v1912, Debian binary) version of the bench bed.

Same mesh, particles (settled positions, manualInjection, one particle per
parcel), gas, U and ErgunWenYuDrag. Contacts: pairSpringSliderDashpot with b = 1
(linear spring) whose stiffness kN = 4/3 sqrt(R) E* (R = d/4 for equal spheres,
E* = E / (2 (1 - nu^2)); OpenFOAM's PairSpringSliderDashpot.C) is set equal to the
LIGGGHTS k_n, so the undamped collision duration is the same pi sqrt(m_eff/k_n);
the wall model likewise with R = d/2 and E* = 1/((1-nu^2)/E + (1-nu_w^2)/E_w).
OpenFOAM's dashpot is eta = alpha sqrt(M kN) delta^(1/4) (Tsuji form), so alpha
is chosen to give the linear eta_n at the peak overlap of a 0.5 m/s collision:
restitution is matched only near that speed. collisionResolutionSteps is set so
that DPMFoam's collision sub-step equals tau_coll/32 when its worst-case relative
speed (2 max|U_p|) is 1 m/s.

These values are the builder's ``cloud`` options (dpmfoam_options); the one run-folder
builder writes the folder, DPMFoam's files through harness/run_folder/dpmfoam_files.py.
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np

from harness.benchmark import muller as bed
from harness.run_folder.builder import build_run_folder
from harness.run_folder.options import KinematicCloudOptions, RunFolderOptions
from harness.spec.particle_physics import reduced_mass
from harness.verification.verification_case import run_folder_options

POISSON = 0.35
WALL_POISSON = 0.3
REFERENCE_SPEED = 0.5  # m/s, relative normal speed at which the dashpot is matched
DPM_MAX_DELTA_T = 1e-4  # DPMFoam's first collision sub-step is the whole gas step: keep it <= tau_coll


def contact_coefficients() -> dict[str, float]:
    d, m, k_n = bed.PARTICLE.diameter, bed.PARTICLE.mass, bed.CONTACT.k_n
    e_star_pair = k_n / (4.0 / 3.0 * math.sqrt(d / 4.0))
    youngs = 2.0 * (1.0 - POISSON**2) * e_star_pair
    e_star_wall = k_n / (4.0 / 3.0 * math.sqrt(d / 2.0))
    wall_term = 1.0 / e_star_wall - (1.0 - POISSON**2) / youngs
    wall_youngs = (1.0 - WALL_POISSON**2) / wall_term
    ln_e = math.log(bed.RESTITUTION)
    c_lin = 2.0 * (-ln_e) / math.sqrt(math.pi**2 + ln_e**2)
    m_pair = reduced_mass(m, m)
    delta_pair = REFERENCE_SPEED * math.sqrt(m_pair / k_n)
    delta_wall = REFERENCE_SPEED * math.sqrt(m / k_n)
    r_min = d / 4.0
    steps = 32.0 * 5.429675 * r_min * (bed.PARTICLE.density / (e_star_pair * math.sqrt(1.0))) ** 0.4 / bed.TAU_COLL
    return {
        "youngsModulus": youngs, "wallYoungsModulus": wall_youngs,
        "alpha": c_lin / delta_pair**0.25, "wallAlpha": c_lin / delta_wall**0.25,
        "collisionResolutionSteps": steps,
        "collision_duration_undamped": math.pi * math.sqrt(m_pair / k_n),
    }


def dpmfoam_options(positions: np.ndarray, sim_time: float, grid: tuple[int, int, int]) -> RunFolderOptions:
    """The bench bed's mesh, controlDict (DPMFoam's application and time steps) and
    decomposition, with DPMFoam's gas and cloud files in place of the coupled run's."""
    options = run_folder_options(bed.bench_case(np.zeros((0, 3)), sim_time, grid), "dpmfoam")
    c = contact_coefficients()
    cloud = KinematicCloudOptions(
        positions=positions, diameter=bed.PARTICLE.diameter, density=bed.PARTICLE.density,
        restitution=bed.RESTITUTION, friction=bed.FRICTION,
        youngs_modulus=c["youngsModulus"], poissons_ratio=POISSON,
        wall_youngs_modulus=c["wallYoungsModulus"], wall_poissons_ratio=WALL_POISSON,
        alpha=c["alpha"], wall_alpha=c["wallAlpha"], collision_resolution_steps=c["collisionResolutionSteps"],
    )
    return replace(options, solver="DPMFoam", dem=None, manifest=None, cloud=cloud, time=replace(
        options.time, first_delta_t=bed.TAU_COLL / 32, max_delta_t=DPM_MAX_DELTA_T))


def write_dpmfoam_case(folder: Path, positions: np.ndarray, sim_time: float, grid: tuple[int, int, int]) -> dict[str, object]:
    build_run_folder(folder, dpmfoam_options(positions, sim_time, grid))
    return {"contact": contact_coefficients(), "max_delta_t": DPM_MAX_DELTA_T}

"""The verification checks, in the order `harness verify` runs them.

Each entry runs in its own scratch folder and returns one or more CheckResults;
`--only NAME` selects entries by their name (or by a result name prefix).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from harness.verification.case_contacts import check_case_contacts
from harness.verification.collision import check_collisions, check_oblique_impacts
from harness.verification.result import CheckResult


@dataclass(frozen=True)
class Check:
    name: str
    description: str
    needs_solver: bool
    run: Callable[[Path], list[CheckResult]]


def _solver_checks() -> list[Check]:
    # Imported lazily so that DEM-only checks work while the solver modules grow.
    from harness.verification import (conservation, decomposition, fluidized_bed, packed_bed, packed_bed_blended,
                                      settling, thermal, void_fraction_floor)

    return [
        Check("settling", "single particle terminal velocity vs Gidaspow (Wen-Yu) balance", True, settling.check_settling),
        Check("packed_bed", "frozen lattice bed (eps 0.732): pressure gradient vs Ergun at 3 velocities", True, packed_bed.check_packed_bed),
        Check("packed_bed_blended", "frozen lattice bed in 3 zones at eps 0.79, 0.80, 0.81: pressure gradient vs "
              "the blended Gidaspow law (GidaspowBlended) at 2 velocities", True, packed_bed_blended.check_packed_bed_blended),
        Check("fluidized_bed", "fluidized bed: mean pressure drop vs (weight - buoyancy)/area", True, fluidized_bed.check_fluidized_bed),
        Check("conservation", "volume deposition and momentum exchange from conservation.csv", True, conservation.check_conservation),
        Check("void_fraction_floor", "overfilled frozen cell: gas continuity with eps_gas = max(eps, 0.36)", True,
              void_fraction_floor.check_void_fraction_floor),
        Check("decomposition", "1 vs 2 MPI ranks: particle count, mean bed height", True, decomposition.check_decomposition),
        # Ideal-gas solver (cfdDemRhoFoam): issue "Thermal and reacting coupling".
        Check("thermal_lumped_cooling", "hot particles in plug flow vs Gunn exponential", True, thermal.check_lumped_cooling),
        Check("thermal_energy", "closed adiabatic box: particle + gas enthalpy", True, thermal.check_energy_conservation),
        Check("adsorption", "q(t) vs solve_ivp; CO2 gas/particle mass balance; dry-mass basis; energy with the "
              "heat of adsorption", True, thermal.check_adsorption),
        Check("settling_ideal_gas", "cfdDemRhoFoam, N2 at 900 K: terminal slip at the ideal-gas density; heating "
              "of the falling bead vs Gunn at its slip", True, settling.check_settling_ideal_gas),
    ]


def all_checks() -> list[Check]:
    return [
        Check("collision", "binary collisions (LIGGGHTS alone): restitution and contact duration", False, check_collisions),
        Check("oblique_collision", "oblique impacts (LIGGGHTS alone): Coulomb impulse and spin, v_t/v_n = 1, 2, 5",
              False, check_oblique_impacts),
        Check("case_contacts", "every case's generated in.liggghts, every spec pair (LIGGGHTS alone): restitution, "
              "sliding (Coulomb) and sticking friction", False, check_case_contacts),
        *_solver_checks(),
    ]


def select(names: list[str] | None) -> list[Check]:
    checks = all_checks()
    if not names:
        return checks
    known = {c.name for c in checks}
    unknown = [n for n in names if n not in known]
    if unknown:
        raise KeyError(f"unknown check(s) {unknown}; known: {sorted(known)}")
    return [c for c in checks if c.name in names]

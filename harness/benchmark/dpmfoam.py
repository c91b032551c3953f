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
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np

from harness.benchmark import muller as bed
from harness.particle_physics import reduced_mass
from harness.run_folder_builder import build_run_folder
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


def _header(cls: str, obj: str) -> str:
    return f"FoamFile {{ version 2.0; format ascii; class {cls}; object {obj}; }}\n"


def write_dpmfoam_case(folder: Path, positions: np.ndarray, sim_time: float, grid: tuple[int, int, int]) -> dict[str, object]:
    case = bed.bench_case(np.zeros((0, 3)), sim_time, grid)
    # the bench bed's mesh and controlDict from the run-folder builder, with DPMFoam's
    # application and time steps given up front; the coupled-run files are not DPMFoam's
    options = run_folder_options(case, "dpmfoam")
    build_run_folder(folder, replace(options, solver="DPMFoam", time=replace(
        options.time, first_delta_t=bed.TAU_COLL / 32, max_delta_t=DPM_MAX_DELTA_T)))
    for name in ("in.liggghts", "particles.data", "constant/couplingProperties", "0/U", "run.json"):
        (folder / name).unlink()
    c = contact_coefficients()
    (folder / "system/fvSolution").write_text(_header("dictionary", "fvSolution") + """
solvers
{
    "(p|kinematicCloud:theta)"      { solver GAMG; tolerance 1e-8; relTol 0.01; smoother GaussSeidel; }
    "(p|kinematicCloud:theta)Final" { solver GAMG; tolerance 1e-8; relTol 0; smoother GaussSeidel; }
    "U.air.*" { solver smoothSolver; smoother symGaussSeidel; tolerance 1e-8; relTol 0; }
}
PIMPLE { nOuterCorrectors 1; nCorrectors 2; momentumPredictor yes; nNonOrthogonalCorrectors 0; pRefCell 0; pRefValue 0; }
""")
    (folder / "system/fvSchemes").write_text(_header("dictionary", "fvSchemes") + """
ddtSchemes { default Euler; }
gradSchemes { default Gauss linear; }
divSchemes
{
    default none;
    div(alphaPhi.air,U.air) Gauss limitedLinearV 1;
    div(((alpha.air*nuEff.air)*dev2(T(grad(U.air))))) Gauss linear;
}
laplacianSchemes { default Gauss linear corrected; }
interpolationSchemes { default linear; }
snGradSchemes { default corrected; }
""")
    (folder / "constant/transportProperties").write_text(_header("dictionary", "transportProperties") + f"""
continuousPhase air;
rho.air {bed.RHO_GAS};
transportModel Newtonian;
nu {bed.MU_GAS / bed.RHO_GAS:.10g};
""")
    (folder / "constant/turbulenceProperties.air").write_text(
        _header("dictionary", "turbulenceProperties") + "simulationType laminar;\n")
    u = bed.U_IN
    (folder / "0/U.air").write_text(_header("volVectorField", "U.air") + f"""
dimensions [0 1 -1 0 0 0 0];
internalField uniform (0 0 0);
boundaryField
{{
    inlet  {{ type interstitialInletVelocity; inletVelocity uniform (0 {u} 0); value uniform (0 {u} 0); phi phi.air; alpha alpha.air; }}
    outlet {{ type pressureInletOutletVelocity; phi phi.air; inletValue uniform (0 0 0); value uniform (0 0 0); }}
    walls  {{ type noSlip; }}
}}
""")
    (folder / "0/p").write_text(_header("volScalarField", "p") + """
dimensions [0 2 -2 0 0 0 0];
internalField uniform 0;
boundaryField
{
    inlet  { type fixedFluxPressure; value uniform 0; }
    outlet { type fixedValue; value uniform 0; }
    walls  { type fixedFluxPressure; value uniform 0; }
}
""")
    pts = "\n".join(f"({x:.10g} {y:.10g} {z:.10g})" for x, y, z in positions)
    (folder / "constant/kinematicCloudPositions").write_text(
        _header("vectorField", "kinematicCloudPositions") + f"(\n{pts}\n)\n")
    d, e, mu = bed.PARTICLE.diameter, bed.RESTITUTION, bed.FRICTION
    (folder / "constant/kinematicCloudProperties").write_text(_header("dictionary", "kinematicCloudProperties") + f"""
solution
{{
    active true; coupled true; transient yes; cellValueSourceCorrection off;
    interpolationSchemes {{ rho.air cell; U.air cellPoint; mu.air cell; }}
    integrationSchemes {{ U Euler; }}
    sourceTerms {{ schemes {{ U semiImplicit 1; }} }}
}}
constantProperties
{{
    parcelTypeId 1; rhoMin 1e-15; minParcelMass 1e-15; rho0 {bed.PARTICLE.density};
    youngsModulus {c['youngsModulus']:.10g}; poissonsRatio {POISSON}; constantVolume false; alphaMax 0.99;
}}
subModels
{{
    particleForces {{ ErgunWenYuDrag {{ alphac alpha.air; }} gravity; }}
    injectionModels
    {{
        bed
        {{
            type manualInjection; massTotal 0; parcelBasisType fixed; nParticle 1; SOI 0;
            positionsFile "kinematicCloudPositions"; U0 (0 0 0);
            sizeDistribution {{ type fixedValue; fixedValueDistribution {{ value {d}; }} }}
        }}
    }}
    dispersionModel none;
    patchInteractionModel localInteraction;
    localInteractionCoeffs
    {{
        patches ( inlet {{ type rebound; e {e}; mu {mu}; }} outlet {{ type rebound; e {e}; mu {mu}; }} walls {{ type rebound; e {e}; mu {mu}; }} );
    }}
    heatTransferModel none;
    surfaceFilmModel none;
    collisionModel pairCollision;
    pairCollisionCoeffs
    {{
        maxInteractionDistance {d};
        writeReferredParticleCloud no;
        pairModel pairSpringSliderDashpot;
        pairSpringSliderDashpotCoeffs
        {{
            useEquivalentSize no; alpha {c['alpha']:.10g}; b 1; mu {mu}; cohesionEnergyDensity 0;
            collisionResolutionSteps {c['collisionResolutionSteps']:.10g};
        }}
        wallModel wallSpringSliderDashpot;
        wallSpringSliderDashpotCoeffs
        {{
            useEquivalentSize no; collisionResolutionSteps {c['collisionResolutionSteps']:.10g};
            youngsModulus {c['wallYoungsModulus']:.10g}; poissonsRatio {WALL_POISSON};
            alpha {c['wallAlpha']:.10g}; b 1; mu {mu}; cohesionEnergyDensity 0;
        }}
        U U.air;
    }}
    stochasticCollisionModel none;
    radiation off;
}}
cloudFunctions {{}}
""")
    return {"contact": c, "max_delta_t": DPM_MAX_DELTA_T}

"""The files of OpenFOAM's DPMFoam in a run folder of the bench's DPMFoam leg, from the
builder's options (harness/run_folder/options.py, ``cloud``): its own fvSchemes,
fvSolution, transportProperties and turbulenceProperties.air, 0/U.air and 0/p, and
the particles (kinematicCloudProperties, kinematicCloudPositions). The mesh,
controlDict, decomposeParDict and g are the coupled runs' (harness/run_folder/foamcase.py).

DPMFoam's dictionaries are written as text: its cloud dictionary holds bare keywords
(``gravity;``) and lists of patch dictionaries, and the positions file is a bare
vectorField.
"""

from __future__ import annotations

from pathlib import Path

from harness.run_folder.options import KinematicCloudOptions, RunFolderOptions, SolverTolerances


def _header(cls: str, obj: str) -> str:
    return f"FoamFile {{ version 2.0; format ascii; class {cls}; object {obj}; }}\n"


def _number(x: float) -> str:
    """A tolerance as OpenFOAM users write it: 1e-8, not Python's 1e-08."""
    mantissa, e, exponent = f"{x:.10g}".partition("e")
    return mantissa + (f"e{int(exponent)}" if e else "")


def fv_solution(tol: SolverTolerances) -> str:
    p, p_rel, u = _number(tol.pressure), _number(tol.pressure_rel), _number(tol.transported)
    transported = ("solver PBiCGStab; preconditioner DILU;" if tol.transported_solver == "PBiCGStab"
                   else "solver smoothSolver; smoother symGaussSeidel;")
    reference = " pRefCell 0; pRefValue 0;" if tol.pressure_reference else ""
    return _header("dictionary", "fvSolution") + f"""
solvers
{{
    "(p|kinematicCloud:theta)"      {{ solver GAMG; tolerance {p}; relTol {p_rel}; smoother GaussSeidel; }}
    "(p|kinematicCloud:theta)Final" {{ solver GAMG; tolerance {p}; relTol 0; smoother GaussSeidel; }}
    "U.air.*" {{ {transported} tolerance {u}; relTol 0; }}
}}
PIMPLE {{ nOuterCorrectors 1; nCorrectors 2; momentumPredictor yes; nNonOrthogonalCorrectors 0;{reference} }}
"""


FV_SCHEMES = _header("dictionary", "fvSchemes") + """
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
"""


def transport_properties(density: float, viscosity: float) -> str:
    return _header("dictionary", "transportProperties") + f"""
continuousPhase air;
rho.air {density};
transportModel Newtonian;
nu {viscosity / density:.10g};
"""


def velocity_field(inlet_velocity: float) -> str:
    """Superficial inlet velocity: DPMFoam's interstitialInletVelocity divides by the
    inlet void fraction."""
    u = inlet_velocity
    return _header("volVectorField", "U.air") + f"""
dimensions [0 1 -1 0 0 0 0];
internalField uniform (0 0 0);
boundaryField
{{
    inlet  {{ type interstitialInletVelocity; inletVelocity uniform (0 {u} 0); value uniform (0 {u} 0); phi phi.air; alpha alpha.air; }}
    outlet {{ type pressureInletOutletVelocity; phi phi.air; inletValue uniform (0 0 0); value uniform (0 0 0); }}
    walls  {{ type noSlip; }}
}}
"""


PRESSURE_FIELD = _header("volScalarField", "p") + """
dimensions [0 2 -2 0 0 0 0];
internalField uniform 0;
boundaryField
{
    inlet  { type fixedFluxPressure; value uniform 0; }
    outlet { type fixedValue; value uniform 0; }
    walls  { type fixedFluxPressure; value uniform 0; }
}
"""


def cloud_positions(cloud: KinematicCloudOptions) -> str:
    pts = "\n".join(f"({x:.10g} {y:.10g} {z:.10g})" for x, y, z in cloud.positions)
    return _header("vectorField", "kinematicCloudPositions") + f"(\n{pts}\n)\n"


def cloud_properties(c: KinematicCloudOptions) -> str:
    d, e, mu = c.diameter, c.restitution, c.friction
    return _header("dictionary", "kinematicCloudProperties") + f"""
solution
{{
    active true; coupled true; transient yes; cellValueSourceCorrection off;
    interpolationSchemes {{ rho.air cell; U.air cellPoint; mu.air cell; }}
    integrationSchemes {{ U Euler; }}
    sourceTerms {{ schemes {{ U semiImplicit 1; }} }}
}}
constantProperties
{{
    parcelTypeId 1; rhoMin 1e-15; minParcelMass 1e-15; rho0 {c.density};
    youngsModulus {c.youngs_modulus:.10g}; poissonsRatio {c.poissons_ratio}; constantVolume false; alphaMax 0.99;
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
            useEquivalentSize no; alpha {c.alpha:.10g}; b 1; mu {mu}; cohesionEnergyDensity 0;
            collisionResolutionSteps {c.collision_resolution_steps:.10g};
        }}
        wallModel wallSpringSliderDashpot;
        wallSpringSliderDashpotCoeffs
        {{
            useEquivalentSize no; collisionResolutionSteps {c.collision_resolution_steps:.10g};
            youngsModulus {c.wall_youngs_modulus:.10g}; poissonsRatio {c.wall_poissons_ratio};
            alpha {c.wall_alpha:.10g}; b 1; mu {mu}; cohesionEnergyDensity 0;
        }}
        U U.air;
    }}
    stochasticCollisionModel none;
    radiation off;
}}
cloudFunctions {{}}
"""


def write_dpmfoam_files(folder: Path, o: RunFolderOptions) -> None:
    """DPMFoam's gas and particle files; the inlet velocity must be constant (DPMFoam's
    interstitialInletVelocity takes one value)."""
    cloud = o.cloud
    assert cloud is not None
    velocities = {u for _, u in o.gas.inlet}
    if len(velocities) != 1 or o.gas.jet is not None or o.gas.thermal is not None:
        raise ValueError("DPMFoam folder: one constant inlet velocity, no jet, no thermal part")
    files = {
        "system/fvSolution": fv_solution(o.tolerances),
        "system/fvSchemes": FV_SCHEMES,
        "constant/transportProperties": transport_properties(o.gas.density, o.gas.viscosity),
        "constant/turbulenceProperties.air": _header("dictionary", "turbulenceProperties") + "simulationType laminar;\n",
        "0/U.air": velocity_field(velocities.pop()),
        "0/p": PRESSURE_FIELD,
        "constant/kinematicCloudPositions": cloud_positions(cloud),
        "constant/kinematicCloudProperties": cloud_properties(cloud),
    }
    for name, text in files.items():
        (folder / name).parent.mkdir(parents=True, exist_ok=True)
        (folder / name).write_text(text)

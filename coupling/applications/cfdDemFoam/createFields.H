// Gas properties (constant density: incompressible gas, model A)
IOdictionary transportProperties
(
    IOobject
    (
        "transportProperties", runTime.constant(), mesh,
        IOobject::MUST_READ, IOobject::NO_WRITE
    )
);
cfdDem::checkKeys(transportProperties, {"rhoGas", "muGas"});
const dimensionedScalar rhoGas("rhoGas", dimDensity, transportProperties);
const dimensionedScalar muGas("muGas", dimDynamicViscosity, transportProperties);
const dimensionedScalar nuGas("nuGas", muGas/rhoGas);

#include "readGravitationalAcceleration.H"

Info<< "Reading field p (Pa, relative to the outlet)\n" << endl;
volScalarField p
(
    IOobject("p", runTime.timeName(), mesh, IOobject::MUST_READ, IOobject::AUTO_WRITE),
    mesh
);

Info<< "Reading field U (interstitial gas velocity; boundary values superficial)\n" << endl;
volVectorField U
(
    IOobject("U", runTime.timeName(), mesh, IOobject::MUST_READ, IOobject::AUTO_WRITE),
    mesh
);
cfdDem::superficialInletVelocity inletVelocity(U);

#include "createPhi.H"
const bool phiWasRead = phi.headerOk();

label pRefCell = 0;
scalar pRefValue = 0.0;
setRefCell(p, pimple.dict(), pRefCell, pRefValue);
mesh.setFluxRequired(p.name());

// The particle side: LIGGGHTS, locator, models, exchange, coupling fields,
// monitors, dumps, restart and timing (coupling/README.md, "Coupled run")
cfdDem::coupledRun coupling
(
    runTime, mesh, U, p, inletVelocity, rhoGas, muGas, {"conservationLog"}
);
const volScalarField& epsGas = coupling.epsGas();
const surfaceScalarField& epsf = coupling.epsf();
const volScalarField& Ksl = coupling.Ksl();
const volVectorField& KslUp = coupling.KslUp();

// Both sides of the momentum exchange, monitors/conservation.csv (checks 5, 6)
autoPtr<cfdDem::csvFile> conservationLog;
if (coupling.dict().getOrDefault<bool>("conservationLog", false))
{
    conservationLog.reset
    (
        new cfdDem::csvFile
        (
            coupling.caseDir()/"monitors"/"conservation.csv",
            wordList
            {
                "particle_volume", "solid_volume_in_cells",
                "fluid_force_x", "fluid_force_y", "fluid_force_z",
                "particle_impulse_x", "particle_impulse_y", "particle_impulse_z",
                "gas_impulse_x", "gas_impulse_y", "gas_impulse_z"
            },
            runTime.value()
        )
    );
}

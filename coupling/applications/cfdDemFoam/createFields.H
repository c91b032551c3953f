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

// Coupling dictionary (harness/RUN_FOLDER.md)
IOdictionary couplingProperties
(
    IOobject
    (
        "couplingProperties", runTime.constant(), mesh,
        IOobject::MUST_READ, IOobject::NO_WRITE
    )
);
{
    wordList allowed
    {
        "demScript", "demTimeStep", "dragModel", "voidFractionModel",
        "couplingInterval", "conservationLog", "dumpInterval", "monitors"
    };
    allowed.append(couplingProperties.get<word>("dragModel") + "Coeffs");
    allowed.append(couplingProperties.get<word>("voidFractionModel") + "Coeffs");
    cfdDem::checkKeys(couplingProperties, allowed);
}
const fileName demScript(couplingProperties.get<fileName>("demScript"));
const scalar demTimeStep(couplingProperties.get<scalar>("demTimeStep"));
const label couplingInterval(couplingProperties.getOrDefault<label>("couplingInterval", 1));
const bool conservationLogOn(couplingProperties.getOrDefault<bool>("conservationLog", false));
const scalar dumpInterval(couplingProperties.getOrDefault<scalar>("dumpInterval", 0));
if (couplingInterval != 1)
{
    FatalIOErrorInFunction(couplingProperties)
        << "couplingInterval " << couplingInterval
        << ": only 1 (couple every gas step) is implemented"
        << exit(FatalIOError);
}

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

volScalarField eps
(
    IOobject("voidfraction", runTime.timeName(), mesh, IOobject::NO_READ, IOobject::AUTO_WRITE),
    mesh,
    dimensionedScalar("one", dimless, 1.0),
    zeroGradientFvPatchScalarField::typeName
);
// The gas equations use the deposited eps bounded below by the random close
// packing (cfdDem::gasVoidFraction); particles, drag and monitors use eps
cfdDem::gasVoidFraction gasEps(eps);
const volScalarField& epsGas = gasEps.field();
surfaceScalarField epsf("epsf", fvc::interpolate(epsGas));

#include "createPhi.H"
const bool phiWasRead = phi.headerOk();

// Particle momentum source fields: Ksl (kg/m^3/s) and sum_p w K_p v_p / V
volScalarField Ksl
(
    IOobject("Ksl", runTime.timeName(), mesh),
    mesh,
    dimensionedScalar(dimDensity/dimTime, Zero),
    zeroGradientFvPatchScalarField::typeName
);
volVectorField KslUp
(
    IOobject("KslUp", runTime.timeName(), mesh),
    mesh,
    dimensionedVector(dimDensity*dimVelocity/dimTime, Zero),
    zeroGradientFvPatchVectorField::typeName
);
volVectorField gradp
(
    IOobject("gradp", runTime.timeName(), mesh),
    fvc::reconstruct(fvc::snGrad(p)*mesh.magSf())
);

label pRefCell = 0;
scalar pRefValue = 0.0;
setRefCell(p, pimple.dict(), pRefCell, pRefValue);
mesh.setFluxRequired(p.name());

// The case folder (LIGGGHTS works there; monitors, dem/ and timing.json)
fileName caseDir(runTime.globalPath());
caseDir.toAbsolute();

// Processor grid shared by both codes
const labelVector procGrid(cfdDem::readProcessorGrid(caseDir));

// LIGGGHTS: fresh start or restart from this time's restart file
const fileName restartFile("dem/restart/" + runTime.timeName() + ".restart");
fileName demRestart("none");
if (isFile(caseDir/restartFile))
{
    demRestart = restartFile;
}
else if (runTime.value() > 0)
{
    FatalErrorInFunction
        << "starting from t = " << runTime.timeName() << " but there is no "
        << "LIGGGHTS restart file " << caseDir/restartFile
        << exit(FatalError);
}
Info<< "Starting LIGGGHTS: " << demScript << ", processors " << procGrid
    << ", restart " << demRestart << endl;
cfdDem::liggghtsBridge dem(caseDir, demScript, procGrid, demRestart);
if (mag(dem.timeStep() - demTimeStep) > 1e-9*demTimeStep)
{
    FatalErrorInFunction
        << "demTimeStep " << demTimeStep << " in couplingProperties differs "
        << "from the LIGGGHTS timestep " << dem.timeStep()
        << exit(FatalError);
}
Info<< "LIGGGHTS: " << dem.nGlobal() << " particles" << endl;

const cfdDem::boxCellLocator locator(mesh);
cfdDem::checkAlignedDecomposition(mesh, dem);

autoPtr<cfdDem::voidFractionModel> voidFraction
(
    cfdDem::voidFractionModel::New(couplingProperties, locator)
);
autoPtr<cfdDem::dragModel> drag
(
    cfdDem::dragModel::New(couplingProperties, rhoGas.value(), muGas.value())
);
cfdDem::momentumExchange exchange(dem, voidFraction(), drag());

const cfdDem::monitorContext monitorCtx{mesh, eps, dem, caseDir};
cfdDem::couplingMonitors monitors
(
    couplingProperties.subOrEmptyDict("monitors"),
    monitorCtx
);

autoPtr<cfdDem::csvFile> conservationLog;
if (conservationLogOn)
{
    conservationLog.reset
    (
        new cfdDem::csvFile
        (
            caseDir/"monitors"/"conservation.csv",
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

const cfdDem::particleVtkWriter particleWriter(caseDir/"dem");

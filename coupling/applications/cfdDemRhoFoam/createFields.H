// Ideal gas: OpenFOAM thermophysical model (heRhoThermo, multiComponentMixture,
// constant c_p and transport per species, perfect gas); p absolute (Pa)
Info<< "Reading thermophysical properties\n" << endl;
autoPtr<rhoReactionThermo> pThermo(rhoReactionThermo::New(mesh));
rhoReactionThermo& thermo = pThermo();
thermo.validate(args.executable(), "h");
basicSpecieMixture& composition = thermo.composition();
PtrList<volScalarField>& Y = composition.Y();

volScalarField& p = thermo.p();
const volScalarField& psi = thermo.psi();

volScalarField rho
(
    IOobject("rho", runTime.timeName(), mesh, IOobject::READ_IF_PRESENT, IOobject::AUTO_WRITE),
    thermo.rho()
);

// Gas and particle properties of the coupling (harness/RUN_FOLDER.md)
IOdictionary transportProperties
(
    IOobject
    (
        "transportProperties", runTime.constant(), mesh,
        IOobject::MUST_READ, IOobject::NO_WRITE
    )
);
cfdDem::checkKeys(transportProperties, {"rhoGas", "muGas", "thermal", "species"});
// Reference density of the case (ideal gas at p_out, inlet T); the drag law
// gets the local gas density at each particle (momentumExchange::updateDrag)
const dimensionedScalar rhoGas("rhoGas", dimDensity, transportProperties);
const dimensionedScalar muGas("muGas", dimDynamicViscosity, transportProperties);

const dictionary& thermalDict = transportProperties.subDict("thermal");
{
    wordList allowed
    {
        "molarMass", "Cp", "kappa", "pOutlet", "TInlet", "TGasInitial",
        "TWall", "TParticleInitial", "CpParticle", "heatTransferModel",
        "solveEnergy"
    };
    allowed.append(thermalDict.get<word>("heatTransferModel") + "Coeffs");
    cfdDem::checkKeys(thermalDict, allowed);
}
const scalar kappaGas(thermalDict.get<scalar>("kappa"));
const scalar CpParticle(thermalDict.get<scalar>("CpParticle"));
// Verification only: hold the gas temperature (no enthalpy equation)
const bool solveEnergy(thermalDict.getOrDefault<bool>("solveEnergy", true));

const bool hasSpecies(transportProperties.found("species"));
const dictionary& speciesDict
(
    hasSpecies ? transportProperties.subDict("species") : dictionary::null
);
if (hasSpecies)
{
    cfdDem::checkKeys
    (
        speciesDict,
        {
            "names", "molarMasses", "carrier", "feed", "diffusivity",
            "initialStateTime", "adsorption", "solveSpecies"
        }
    );
}
const word carrierName
(
    hasSpecies ? speciesDict.get<word>("carrier") : composition.species()[0]
);
if (!composition.species().found(carrierName))
{
    FatalErrorInFunction
        << "carrier species " << carrierName << " not in thermophysicalProperties "
        << "species " << composition.species() << exit(FatalError);
}
const label carrierIndex = composition.species()[carrierName];
label feedIndex = -1;
if (hasSpecies)
{
    const word feedName(speciesDict.get<word>("feed"));
    if (!composition.species().found(feedName))
    {
        FatalErrorInFunction
            << "feed species " << feedName << " not in thermophysicalProperties "
            << "species " << composition.species() << exit(FatalError);
    }
    feedIndex = composition.species()[feedName];
}
const dimensionedScalar Dg
(
    "Dg", dimArea/dimTime,
    hasSpecies ? speciesDict.get<scalar>("diffusivity") : 0.0
);
// Verification only: hold the gas composition
const bool solveSpecies
(
    hasSpecies && speciesDict.getOrDefault<bool>("solveSpecies", true)
);

#include "readGravitationalAcceleration.H"

// Coupling dictionary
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
        "couplingInterval", "conservationLog", "dumpInterval", "monitors",
        "thermalLogInterval"
    };
    allowed.append(couplingProperties.get<word>("dragModel") + "Coeffs");
    allowed.append(couplingProperties.get<word>("voidFractionModel") + "Coeffs");
    cfdDem::checkKeys(couplingProperties, allowed);
}
const fileName demScript(couplingProperties.get<fileName>("demScript"));
const scalar demTimeStep(couplingProperties.get<scalar>("demTimeStep"));
const label couplingInterval(couplingProperties.getOrDefault<label>("couplingInterval", 1));
const scalar dumpInterval(couplingProperties.getOrDefault<scalar>("dumpInterval", 0));
// monitors/thermal.csv every this many seconds (0: every gas step)
const scalar thermalLogInterval
(
    couplingProperties.getOrDefault<scalar>("thermalLogInterval", 0)
);
if (couplingInterval != 1)
{
    FatalIOErrorInFunction(couplingProperties)
        << "couplingInterval " << couplingInterval
        << ": only 1 (couple every gas step) is implemented"
        << exit(FatalIOError);
}
if (couplingProperties.getOrDefault<bool>("conservationLog", false))
{
    FatalIOErrorInFunction(couplingProperties)
        << "conservationLog is a cfdDemFoam feature; cfdDemRhoFoam writes "
        << "monitors/thermal.csv" << exit(FatalIOError);
}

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

// Mass flux rho u . Sf (interstitial)
Info<< "Reading/calculating face flux field phi\n" << endl;
surfaceScalarField phi
(
    IOobject("phi", runTime.timeName(), mesh, IOobject::READ_IF_PRESENT, IOobject::AUTO_WRITE),
    fvc::interpolate(rho*U) & mesh.Sf()
);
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

// Particle heat and mass source fields (particleThermalExchange)
volScalarField H
(
    IOobject("Hexchange", runTime.timeName(), mesh),
    mesh,
    dimensionedScalar(dimPower/dimVolume/dimTemperature, Zero),
    zeroGradientFvPatchScalarField::typeName
);
volScalarField HTp
(
    IOobject("HTpexchange", runTime.timeName(), mesh),
    mesh,
    dimensionedScalar(dimPower/dimVolume, Zero),
    zeroGradientFvPatchScalarField::typeName
);
volScalarField Sm
(
    IOobject("Smexchange", runTime.timeName(), mesh),
    mesh,
    dimensionedScalar(dimDensity/dimTime, Zero),
    zeroGradientFvPatchScalarField::typeName
);
// Gas temperature as the enthalpy equation saw it (linearised; see EEqn.H)
volScalarField TLin("TLin", thermo.T());
// Mole fraction of the feed species (adsorption)
volScalarField Xfeed
(
    IOobject("Xfeed", runTime.timeName(), mesh),
    mesh,
    dimensionedScalar(dimless, Zero),
    zeroGradientFvPatchScalarField::typeName
);

mesh.setFluxRequired(p.name());

fileName caseDir(runTime.globalPath());
caseDir.toAbsolute();

const labelVector procGrid(cfdDem::readProcessorGrid(caseDir));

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

autoPtr<cfdDem::heatTransferModel> heatTransfer
(
    cfdDem::heatTransferModel::New(thermalDict)
);
autoPtr<cfdDem::adsorptionModel> adsorption;
if (hasSpecies && speciesDict.found("adsorption"))
{
    adsorption = cfdDem::adsorptionModel::New(speciesDict.subDict("adsorption"));
}
cfdDem::particleThermalExchange thermalExchange
(
    dem, exchange.weights(), heatTransfer(), adsorption.get(),
    kappaGas, muGas.value(), CpParticle, constant::standard::Tstd.value()
);

const cfdDem::monitorContext monitorCtx{mesh, eps, dem, caseDir};
cfdDem::couplingMonitors monitors
(
    couplingProperties.subOrEmptyDict("monitors"),
    monitorCtx
);

cfdDem::csvFile thermalLog
(
    caseDir/"monitors"/"thermal.csv",
    wordList
    {
        "particle_enthalpy", "gas_enthalpy", "particle_mass", "gas_mass",
        "gas_feed_mass", "heat_to_gas", "mass_adsorbed",
        "mean_particle_temperature", "mean_loading", "mean_gas_temperature",
        "outlet_feed_mole_fraction"
    },
    runTime.value()
);

const cfdDem::particleVtkWriter particleWriter(caseDir/"dem");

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

Info<< "Reading field U (interstitial gas velocity; boundary values superficial)\n" << endl;
volVectorField U
(
    IOobject("U", runTime.timeName(), mesh, IOobject::MUST_READ, IOobject::AUTO_WRITE),
    mesh
);
cfdDem::superficialInletVelocity inletVelocity(U);

// Mass flux rho u . Sf (interstitial)
Info<< "Reading/calculating face flux field phi\n" << endl;
surfaceScalarField phi
(
    IOobject("phi", runTime.timeName(), mesh, IOobject::READ_IF_PRESENT, IOobject::AUTO_WRITE),
    fvc::interpolate(rho*U) & mesh.Sf()
);
const bool phiWasRead = phi.headerOk();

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

// The particle side: LIGGGHTS, locator, models, exchange, coupling fields,
// monitors, dumps, restart and timing (coupling/README.md, "Coupled run");
// the drag law gets the local gas density at each particle
cfdDem::coupledRun coupling
(
    runTime, mesh, U, p, inletVelocity, rhoGas, muGas,
    {"conservationLog", "thermalLogInterval"}, &rho
);
if (coupling.dict().getOrDefault<bool>("conservationLog", false))
{
    FatalIOErrorInFunction(coupling.dict())
        << "conservationLog is a cfdDemFoam feature; cfdDemRhoFoam writes "
        << "monitors/thermal.csv" << exit(FatalIOError);
}
// monitors/thermal.csv every this many seconds (0: every gas step)
const scalar thermalLogInterval
(
    coupling.dict().getOrDefault<scalar>("thermalLogInterval", 0)
);
const volScalarField& eps = coupling.eps();
const volScalarField& epsGas = coupling.epsGas();
const surfaceScalarField& epsf = coupling.epsf();
const volScalarField& Ksl = coupling.Ksl();
const volVectorField& KslUp = coupling.KslUp();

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
    coupling.dem(), coupling.exchange().weights(), heatTransfer(), adsorption.get(),
    kappaGas, muGas.value(), CpParticle, constant::standard::Tstd.value()
);

cfdDem::csvFile thermalLog
(
    coupling.caseDir()/"monitors"/"thermal.csv",
    wordList
    {
        "particle_enthalpy", "gas_enthalpy", "particle_mass", "gas_mass",
        "gas_feed_mass", "heat_to_gas", "mass_adsorbed",
        "mean_particle_temperature", "mean_loading", "mean_gas_temperature",
        "outlet_feed_mole_fraction", "enthalpy_in", "enthalpy_out",
        "heat_from_walls", "heat_conducted_in", "outlet_gas_temperature"
    },
    runTime.value()
);

#include "coupledRun.H"
#include "dictionaryKeys.H"
#include "parallelSetup.H"
#include "coupledWrite.H"
#include "fvc.H"
#include "zeroGradientFvPatchFields.H"

#include <cmath>

// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

const Foam::dictionary& Foam::cfdDem::coupledRun::checked
(
    const dictionary& dict,
    const wordList& solverKeys
)
{
    wordList allowed
    {
        "demScript", "demTimeStep", "dragModel", "voidFractionModel",
        "couplingInterval", "dumpInterval", "monitors"
    };
    allowed.append(solverKeys);
    allowed.append(dict.get<word>("dragModel") + "Coeffs");
    allowed.append(dict.get<word>("voidFractionModel") + "Coeffs");
    checkKeys(dict, allowed);

    const label couplingInterval
    (
        dict.getOrDefault<label>("couplingInterval", 1)
    );
    if (couplingInterval != 1)
    {
        FatalIOErrorInFunction(dict)
            << "couplingInterval " << couplingInterval
            << ": only 1 (couple every gas step) is implemented"
            << exit(FatalIOError);
    }
    return dict;
}


Foam::fileName Foam::cfdDem::coupledRun::demRestart
(
    const Time& runTime,
    const fileName& caseDir
)
{
    fileName file(restartFile(runTime.timeName()));
    if (!isFile(caseDir/file))
    {
        if (runTime.value() > 0)
        {
            FatalErrorInFunction
                << "starting from t = " << runTime.timeName() << " but there "
                << "is no LIGGGHTS restart file " << caseDir/file
                << exit(FatalError);
        }
        file = "none";
    }
    Info<< "Starting LIGGGHTS: processors " << readProcessorGrid(caseDir)
        << ", restart " << file << endl;
    return file;
}


void Foam::cfdDem::coupledRun::depositAndDrag()
{
    exchange_.depositVolume(eps_);
    gasEps_.update(eps_);
    epsf_ = fvc::interpolate(gasEps_.field());
    inletVelocity_.update();
    inletVelocity_.correct(U_, gasEps_.field());
    exchange_.updateDrag(U_, eps_, Ksl_, KslUp_, rho_);
}


void Foam::cfdDem::coupledRun::forces()
{
    gradp_ = fvc::reconstruct(fvc::snGrad(p_)*mesh_.magSf());
    exchange_.updateForces(U_, eps_, gradp_);
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::cfdDem::coupledRun::coupledRun
(
    Time& runTime,
    const fvMesh& mesh,
    volVectorField& U,
    const volScalarField& p,
    superficialInletVelocity& inletVelocity,
    const dimensionedScalar& rhoGas,
    const dimensionedScalar& muGas,
    const wordList& solverKeys,
    const volScalarField* rho
)
:
    runTime_(runTime),
    mesh_(mesh),
    U_(U),
    p_(p),
    inletVelocity_(inletVelocity),
    rho_(rho),
    timer_(),
    dict_
    (
        IOobject
        (
            "couplingProperties", runTime.constant(), mesh,
            IOobject::MUST_READ, IOobject::NO_WRITE
        )
    ),
    startTime_(runTime.value()),
    // The keys are checked before anything is read from them
    demTimeStep_(checked(dict_, solverKeys).get<scalar>("demTimeStep")),
    dumpInterval_(dict_.getOrDefault<scalar>("dumpInterval", 0)),
    writeInterval_(runTime.controlDict().get<scalar>("writeInterval")),
    writeOnTime_
    (
        runTime.controlDict().get<word>("writeControl") == "adjustableRunTime"
     || runTime.controlDict().get<word>("writeControl") == "runTime"
    ),
    caseDir_(fileName(runTime.globalPath()).toAbsolute()),
    eps_
    (
        IOobject
        (
            "voidfraction", runTime.timeName(), mesh,
            IOobject::NO_READ, IOobject::AUTO_WRITE
        ),
        mesh,
        dimensionedScalar("one", dimless, 1.0),
        zeroGradientFvPatchScalarField::typeName
    ),
    // The gas equations use the deposited eps bounded below by the random
    // close packing; particles, drag and monitors use eps
    gasEps_(eps_),
    epsf_("epsf", fvc::interpolate(gasEps_.field())),
    Ksl_
    (
        IOobject("Ksl", runTime.timeName(), mesh),
        mesh,
        dimensionedScalar(dimDensity/dimTime, Zero),
        zeroGradientFvPatchScalarField::typeName
    ),
    KslUp_
    (
        IOobject("KslUp", runTime.timeName(), mesh),
        mesh,
        dimensionedVector(dimDensity*dimVelocity/dimTime, Zero),
        zeroGradientFvPatchVectorField::typeName
    ),
    gradp_
    (
        IOobject("gradp", runTime.timeName(), mesh),
        fvc::reconstruct(fvc::snGrad(p)*mesh.magSf())
    ),
    dem_
    (
        caseDir_,
        dict_.get<fileName>("demScript"),
        readProcessorGrid(caseDir_),
        demRestart(runTime, caseDir_)
    ),
    locator_(mesh),
    voidFraction_(voidFractionModel::New(dict_, locator_)),
    drag_(dragModel::New(dict_, rhoGas.value(), muGas.value())),
    exchange_(dem_, voidFraction_(), drag_()),
    monitorCtx_{mesh, eps_, dem_, caseDir_},
    monitors_(dict_.subOrEmptyDict("monitors"), monitorCtx_),
    particleWriter_(caseDir_/"dem"),
    stepControl_(demTimeStep_, startFreeDeltaT(runTime)),
    nDem_(0),
    nGasSteps_(0),
    dumpIndex_
    (
        dumpInterval_ > 0
      ? label(std::floor(startTime_/dumpInterval_ + 1e-6))
      : -1
    )
{
    if (mag(dem_.timeStep() - demTimeStep_) > 1e-9*demTimeStep_)
    {
        FatalErrorInFunction
            << "demTimeStep " << demTimeStep_ << " in couplingProperties "
            << "differs from the LIGGGHTS timestep " << dem_.timeStep()
            << exit(FatalError);
    }
    Info<< "LIGGGHTS: " << dem_.nGlobal() << " particles" << endl;

    checkAlignedDecomposition(mesh, dem_);
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

void Foam::cfdDem::coupledRun::start()
{
    {
        auto s = timer_.scope(couplingTimer::coupling);
        depositAndDrag();
        // The initial eps is the old time of the first gas step
        gasEps_.field().oldTime();
        forces();
    }
    Info<< "Particle volume " << exchange_.particleVolume()
        << ", solid volume in cells " << exchange_.solidVolumeInCells()
        << ", min voidfraction " << gMin(eps_.primitiveField()) << endl;

    monitors_.start(startTime_);
    if (dumpInterval_ > 0 && startTime_ == 0)
    {
        auto s = timer_.scope(couplingTimer::io);
        particleWriter_.write(dem_, 0, 0);
    }
}


void Foam::cfdDem::coupledRun::setDeltaT(const scalar CoRate)
{
    const dictionary& controls = runTime_.controlDict();
    // The step taken lands on write times and endTime
    const scalar t0 = runTime_.value();
    const scalar nextWrite = writeOnTime_
      ? (std::floor((t0 - startTime_)/writeInterval_ + 1e-6) + 1)
       *writeInterval_ + startTime_
      : GREAT;
    nDem_ = stepControl_.nextSteps
    (
        controls.getOrDefault<bool>("adjustTimeStep", false),
        CoRate,
        controls.getOrDefault<scalar>("maxCo", 1),
        controls.getOrDefault<scalar>("maxDeltaT", GREAT),
        controls.get<scalar>("deltaT"), t0,
        {runTime_.endTime().value(), nextWrite}
    );
    runTime_.setDeltaT(nDem_*demTimeStep_, false);

    Info<< "Courant Number max: " << stepControl_.CoNum() << "  deltaT = "
        << runTime_.deltaTValue() << " (" << nDem_ << " DEM steps)" << nl;
}


void Foam::cfdDem::coupledRun::evolveParticles()
{
    auto s = timer_.scope(couplingTimer::dem);
    ++nGasSteps_;
    dem_.run(nDem_);
}


void Foam::cfdDem::coupledRun::couple()
{
    auto s = timer_.scope(couplingTimer::coupling);
    depositAndDrag();
}


void Foam::cfdDem::coupledRun::updateForces()
{
    auto s = timer_.scope(couplingTimer::coupling);
    forces();
}


void Foam::cfdDem::coupledRun::write()
{
    auto s = timer_.scope(couplingTimer::io);
    monitors_.sample(runTime_.value());

    if (dumpInterval_ > 0)
    {
        const label index =
            label(std::floor(runTime_.value()/dumpInterval_ + 1e-6));
        if (index > dumpIndex_)
        {
            dumpIndex_ = index;
            particleWriter_.write(dem_, index, runTime_.value());
        }
    }

    if (runTime_.writeTime())
    {
        // Restart first, then gas, then the marker (coupledWrite.H)
        writeCoupledTime(runTime_, dem_, stepControl_.freeDeltaT());
        Info<< "Wrote LIGGGHTS restart and gas fields at "
            << runTime_.timeName() << endl;
    }
}


void Foam::cfdDem::coupledRun::end() const
{
    timer_.write
    (
        caseDir_/"timing.json", nGasSteps_, dem_.nStepsRun(), startTime_,
        runTime_.value()
    );
    Info<< "Timing: dem " << timer_.seconds(couplingTimer::dem)
        << " s, gas " << timer_.seconds(couplingTimer::gas)
        << " s, coupling " << timer_.seconds(couplingTimer::coupling)
        << " s, io " << timer_.seconds(couplingTimer::io) << " s" << nl;
}


// ************************************************************************* //

/*---------------------------------------------------------------------------*\
Application
    cfdDemRhoFoam

Description
    Unresolved CFD-DEM with an ideal gas (open system, low Mach): OpenFOAM
    gas (model A; density p W/(R T) from the thermophysical model; sensible
    enthalpy; species mass fractions) coupled to LIGGGHTS particles that
    carry a temperature and, with an adsorption model, a CO2 loading.

    One gas step (dt = a whole number N of DEM steps, floating with maxCo):
      1. LIGGGHTS runs N DEM steps with the fluid force of the last coupling
      2. particle state -> eps, drag coefficients; heat-exchange
         coefficients (Gunn), adsorbed mass of the step
      3. gas PIMPLE: momentum, pressure, continuity, enthalpy (particle heat
         semi-implicit), species (adsorption sink)
      4. forces -> LIGGGHTS; particle temperature, loading and mass from
         the heat and mass the gas exchanged
      5. monitors, monitors/thermal.csv, output, restart files
    See coupling/README.md ("Thermal and reacting coupling").

Usage
    cfdDemRhoFoam                               (serial)
    mpirun -np N cfdDemRhoFoam -parallel        (decomposePar, simple n)

\*---------------------------------------------------------------------------*/

#include "fvCFD.H"
#include "pimpleControl.H"
#include "uniformDimensionedFields.H"
#include "rhoReactionThermo.H"
#include "basicSpecieMixture.H"
#include "constants.H"

#include "dictionaryKeys.H"
#include "liggghtsBridge.H"
#include "boxCellLocator.H"
#include "parallelSetup.H"
#include "voidFractionModel.H"
#include "dragModel.H"
#include "momentumExchange.H"
#include "couplingMonitor.H"
#include "couplingTimer.H"
#include "particleVtkWriter.H"
#include "superficialInletVelocity.H"
#include "inletHbyA.H"
#include "seriesInterpolate.H"
#include "gasVoidFraction.H"
#include "gasStepControl.H"
#include "coupledWrite.H"
#include "heatTransferModel.H"
#include "adsorptionModel.H"
#include "particleThermalExchange.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

int main(int argc, char *argv[])
{
    argList::addNote
    (
        "Ideal-gas CFD-DEM with heat transfer and adsorption: OpenFOAM gas "
        "coupled to LIGGGHTS"
    );

    #include "setRootCase.H"
    #include "createTime.H"
    #include "createMesh.H"
    #include "createControl.H"
    #include "createTimeControls.H"

    cfdDem::couplingTimer timer;
    const scalar startTime = runTime.value();

    #include "createFields.H"

    const scalar writeInterval = runTime.controlDict().get<scalar>("writeInterval");
    const word writeControl = runTime.controlDict().get<word>("writeControl");
    const bool writeOnTime =
        (writeControl == "adjustableRunTime" || writeControl == "runTime");

    // Feed mole fraction X = (Y_f/W_f) / sum_i (Y_i/W_i)
    auto updateFeedMoleFraction = [&]()
    {
        if (feedIndex < 0) return;
        volScalarField sumYbyW(Y[0]/composition.W(0));
        for (label i = 1; i < Y.size(); ++i)
        {
            sumYbyW += Y[i]/composition.W(i);
        }
        Xfeed = (Y[feedIndex]/composition.W(feedIndex))/sumYbyW;
    };

    const label outletPatch = mesh.boundaryMesh().findPatchID("outlet");
    scalar heatToGasSum = 0;
    scalar massAdsorbedSum = 0;
    label thermalLogIndex = -1;
    auto writeThermalLog = [&](bool force)
    {
        if (thermalLogInterval > 0 && !force)
        {
            const label index = label(std::floor(runTime.value()/thermalLogInterval + 1e-6));
            if (index <= thermalLogIndex) return;
            thermalLogIndex = index;
        }
        const scalarField& V = mesh.V().field();
        const scalarField epsRhoV(epsGas.primitiveField()*rho.primitiveField()*V);
        const scalar gasEnthalpy = gSum(epsRhoV*thermo.he().primitiveField());
        const scalar gasMass = gSum(epsRhoV);
        const scalar feedMass =
            feedIndex >= 0 ? gSum(epsRhoV*Y[feedIndex].primitiveField()) : 0;
        scalar outletX = 0;
        if (feedIndex >= 0 && outletPatch >= 0)
        {
            const scalarField& Xb = Xfeed.boundaryField()[outletPatch];
            const scalarField w(mag(phi.boundaryField()[outletPatch]));
            const scalar wSum = gSum(w);
            outletX = wSum > VSMALL
                ? gSum(w*Xb)/wSum
                : gSum(mesh.magSf().boundaryField()[outletPatch]*Xb)
                 /gSum(mesh.magSf().boundaryField()[outletPatch]);
        }
        thermalLog.row
        (
            runTime.value(),
            scalarList
            {
                thermalExchange.particleEnthalpy(), gasEnthalpy,
                thermalExchange.particleMass(), gasMass, feedMass,
                heatToGasSum, massAdsorbedSum,
                thermalExchange.meanTemperature(), thermalExchange.meanLoading(),
                gSum(thermo.T().primitiveField()*V)/gSum(V), outletX
            }
        );
    };

    // Initial coupling: volume fraction and forces for the first DEM steps
    {
        auto s = timer.scope(cfdDem::couplingTimer::coupling);
        exchange.depositVolume(eps);
        gasEps.update(eps);
        epsGas.oldTime();
        epsf = fvc::interpolate(epsGas);
        inletVelocity.update();
        inletVelocity.correct(U, epsGas);
        if (!phiWasRead)
        {
            phi = fvc::interpolate(rho)*fvc::flux(U);
        }
        exchange.updateDrag(U, eps, Ksl, KslUp, &rho);
        gradp = fvc::reconstruct(fvc::snGrad(p)*mesh.magSf());
        exchange.updateForces(U, eps, gradp);
        updateFeedMoleFraction();
    }
    Info<< "Particle volume " << exchange.particleVolume()
        << ", min voidfraction " << gMin(eps.primitiveField())
        << ", mean particle temperature " << thermalExchange.meanTemperature()
        << nl << endl;

    monitors.start(startTime);
    if (startTime == 0 || thermalLogInterval <= 0)
    {
        writeThermalLog(true);
    }
    thermalLogIndex = thermalLogInterval > 0
        ? label(std::floor(startTime/thermalLogInterval + 1e-6)) : -1;
    label dumpIndex = dumpInterval > 0
        ? label(std::floor(startTime/dumpInterval + 1e-6)) : -1;
    if (dumpInterval > 0 && startTime == 0)
    {
        auto s = timer.scope(cfdDem::couplingTimer::io);
        particleWriter.write(dem, 0, 0);
    }

    label nGasSteps = 0;
    // Free-running gas step kept apart from the step taken (gasStepControl)
    cfdDem::gasStepControl stepControl(demTimeStep, runTime.deltaTValue());

    Info<< "\nStarting time loop\n" << endl;

    while (runTime.run())
    {
        #include "readTimeControls.H"

        // Courant number per second of the interstitial gas velocity
        // (mass flux / rho); the step taken lands on write times and endTime
        const scalar CoRate = 0.5*gMax
        (
            fvc::surfaceSum(mag(phi))().primitiveField()
           /(rho.primitiveField()*mesh.V().field())
        );
        const scalar t0 = runTime.value();
        const scalar nextWrite = writeOnTime
            ? (std::floor((t0 - startTime)/writeInterval + 1e-6) + 1)*writeInterval + startTime
            : GREAT;
        const label nDem = stepControl.nextSteps
        (
            adjustTimeStep, CoRate, maxCo, maxDeltaT,
            runTime.controlDict().get<scalar>("deltaT"), t0,
            {runTime.endTime().value(), nextWrite}
        );
        const scalar CoNum = stepControl.CoNum();
        runTime.setDeltaT(nDem*demTimeStep, false);

        ++runTime;
        ++nGasSteps;
        const scalar dt = runTime.deltaTValue();

        Info<< "Courant Number max: " << CoNum << "  deltaT = "
            << dt << " (" << nDem << " DEM steps)" << nl;
        Info<< "Time = " << runTime.timeName() << nl << endl;

        // 1. DEM substeps with the last fluid forces
        {
            auto s = timer.scope(cfdDem::couplingTimer::dem);
            dem.run(nDem);
        }

        // 2. Particle state -> volume fraction, drag, heat and mass sources
        {
            auto s = timer.scope(cfdDem::couplingTimer::coupling);
            exchange.depositVolume(eps);
            gasEps.update(eps);
            epsf = fvc::interpolate(epsGas);
            inletVelocity.update();
            inletVelocity.correct(U, epsGas);
            exchange.updateDrag(U, eps, Ksl, KslUp, &rho);
            thermalExchange.prepare
            (
                eps, U, thermo.T(), rho, thermo.Cp(),
                feedIndex >= 0 ? &Xfeed : nullptr, dt, H, HTp, Sm
            );
        }

        // 3. Gas
        {
            auto s = timer.scope(cfdDem::couplingTimer::gas);
            while (pimple.loop())
            {
                #include "UEqn.H"

                while (pimple.correct())
                {
                    #include "pEqn.H"
                }

                #include "rhoEqn.H"
                #include "EEqn.H"
                #include "YEqn.H"

                thermo.correct();
                updateFeedMoleFraction();
            }
            if (!solveEnergy)
            {
                TLin = thermo.T();
            }
        }

        // 4. Fluid forces; particle temperature, loading, mass
        {
            auto s = timer.scope(cfdDem::couplingTimer::coupling);
            gradp = fvc::reconstruct(fvc::snGrad(p)*mesh.magSf());
            exchange.updateForces(U, eps, gradp);
            thermalExchange.updateParticles(TLin, thermo.he(), dt);
            heatToGasSum += thermalExchange.heatToGas();
            massAdsorbedSum += thermalExchange.massAdsorbed();
        }

        // 5. Monitors and output
        {
            auto s = timer.scope(cfdDem::couplingTimer::io);
            writeThermalLog(false);
            monitors.sample(runTime.value());

            if (dumpInterval > 0)
            {
                const label index =
                    label(std::floor(runTime.value()/dumpInterval + 1e-6));
                if (index > dumpIndex)
                {
                    dumpIndex = index;
                    particleWriter.write(dem, index, runTime.value());
                }
            }

            if (runTime.writeTime())
            {
                // Restart first, then gas, then the marker (coupledWrite.H)
                cfdDem::writeCoupledTime(runTime, dem);
                Info<< "Wrote LIGGGHTS restart and gas fields at "
                    << runTime.timeName() << endl;
            }
        }

        Info<< "Mean particle temperature " << thermalExchange.meanTemperature()
            << ", gas T min/max " << gMin(thermo.T().primitiveField()) << " "
            << gMax(thermo.T().primitiveField()) << nl;
        runTime.printExecutionTime(Info);
    }

    timer.write
    (
        caseDir/"timing.json", nGasSteps, dem.nStepsRun(), startTime,
        runTime.value()
    );
    Info<< "Timing: dem " << timer.seconds(cfdDem::couplingTimer::dem)
        << " s, gas " << timer.seconds(cfdDem::couplingTimer::gas)
        << " s, coupling " << timer.seconds(cfdDem::couplingTimer::coupling)
        << " s, io " << timer.seconds(cfdDem::couplingTimer::io) << " s" << nl;

    Info<< "End\n" << endl;
    return 0;
}


// ************************************************************************* //

/*---------------------------------------------------------------------------*\
Application
    cfdDemFoam

Description
    Unresolved CFD-DEM: incompressible gas (constant density, model A) on an
    OpenFOAM box mesh coupled to LIGGGHTS particles on the same MPI ranks.

    One gas step (dt = a whole number N of DEM steps, floating with maxCo,
    capped by maxDeltaT):
      1. LIGGGHTS runs N DEM steps with the fluid force of the last coupling
         (drag implicit in the particle velocity inside the substeps)
      2. read particle state -> deposit eps, drag coefficients Ksl, KslUp
      3. solve the gas (PIMPLE/PISO) with the semi-implicit drag
      4. per-particle drag + pressure-gradient force -> LIGGGHTS
      5. monitors, conservation log, output, restart files
    See coupling/README.md for the equations and harness/RUN_FOLDER.md for
    the files.

Usage
    cfdDemFoam                                  (serial)
    mpirun -np N cfdDemFoam -parallel           (decomposePar, simple n)

\*---------------------------------------------------------------------------*/

#include "fvCFD.H"
#include "pimpleControl.H"
#include "uniformDimensionedFields.H"
#include "wallFvPatch.H"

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

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

int main(int argc, char *argv[])
{
    argList::addNote
    (
        "Incompressible CFD-DEM: OpenFOAM gas (model A) coupled to LIGGGHTS"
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
            phi = fvc::flux(U);
        }
        exchange.updateDrag(U, eps, Ksl, KslUp);
        gradp = fvc::reconstruct(fvc::snGrad(p)*mesh.magSf());
        exchange.updateForces(U, eps, gradp);
    }
    Info<< "Particle volume " << exchange.particleVolume()
        << ", solid volume in cells " << exchange.solidVolumeInCells()
        << ", min voidfraction " << gMin(eps.primitiveField()) << nl << endl;

    monitors.start(startTime);
    label dumpIndex = dumpInterval > 0
        ? label(std::floor(startTime/dumpInterval + 1e-6)) : -1;
    if (dumpInterval > 0 && startTime == 0)
    {
        auto s = timer.scope(cfdDem::couplingTimer::io);
        particleWriter.write(dem, 0, 0);
    }

    label nGasSteps = 0;
    cfdDem::gasStepControl stepControl(demTimeStep, runTime.deltaTValue());

    Info<< "\nStarting time loop\n" << endl;

    while (runTime.run())
    {
        #include "readTimeControls.H"

        // Free-running step from the Courant number of the interstitial gas
        // velocity; the step taken lands on write times and endTime
        const scalar CoRate = 0.5*gMax
        (
            fvc::surfaceSum(mag(phi))().primitiveField()/mesh.V().field()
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

        Info<< "Courant Number max: " << CoNum << "  deltaT = "
            << runTime.deltaTValue() << " (" << nDem << " DEM steps)" << nl;
        Info<< "Time = " << runTime.timeName() << nl << endl;

        // 1. DEM substeps with the last fluid forces
        {
            auto s = timer.scope(cfdDem::couplingTimer::dem);
            dem.run(nDem);
        }

        // 2. Particle state -> volume fraction and drag coefficients
        {
            auto s = timer.scope(cfdDem::couplingTimer::coupling);
            exchange.depositVolume(eps);
            gasEps.update(eps);
            epsf = fvc::interpolate(epsGas);
            inletVelocity.update();
            inletVelocity.correct(U, epsGas);
            exchange.updateDrag(U, eps, Ksl, KslUp);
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

                // Exchange as assembled (drag matrix; face factor of the
                // pressure force, Dp rho/rAUf = eps_f) with this iteration's
                // solved U and p (the last outer iteration's is logged)
                if (conservationLog.valid())
                {
                    exchange.sumImpulses
                    (
                        dragEqn, rhoGas.value(), U, p, rhoGas*Dp/rAUf,
                        runTime.deltaTValue()
                    );
                }
            }
        }

        // 4. Fluid forces on the particles for the next DEM steps
        {
            auto s = timer.scope(cfdDem::couplingTimer::coupling);
            gradp = fvc::reconstruct(fvc::snGrad(p)*mesh.magSf());
            exchange.updateForces(U, eps, gradp);
        }

        // 5. Monitors and output
        {
            auto s = timer.scope(cfdDem::couplingTimer::io);
            if (conservationLog.valid())
            {
                const vector& F = exchange.fluidForce();
                const vector& Jp = exchange.particleImpulse();
                const vector& Jg = exchange.gasImpulse();
                conservationLog->row
                (
                    runTime.value(),
                    scalarList
                    {
                        exchange.particleVolume(), exchange.solidVolumeInCells(),
                        F.x(), F.y(), F.z(),
                        Jp.x(), Jp.y(), Jp.z(), Jg.x(), Jg.y(), Jg.z()
                    }
                );
            }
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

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

#include "coupledRun.H"
#include "inletHbyA.H"
#include "seriesInterpolate.H"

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

    #include "createFields.H"

    coupling.start();
    if (!phiWasRead)
    {
        phi = fvc::flux(U);
    }

    Info<< "\nStarting time loop\n" << endl;

    while (runTime.run())
    {
        // Free-running step from the Courant number of the interstitial gas
        // velocity (cfdDem::gasStepControl)
        coupling.setDeltaT
        (
            0.5*gMax
            (
                fvc::surfaceSum(mag(phi))().primitiveField()/mesh.V().field()
            )
        );

        ++runTime;

        Info<< "Time = " << runTime.timeName() << nl << endl;

        // 1. DEM substeps with the last fluid forces
        coupling.evolveParticles();

        // 2. Particle state -> volume fraction and drag coefficients
        coupling.couple();

        // 3. Gas
        {
            auto s = coupling.timer().scope(cfdDem::couplingTimer::gas);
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
                    coupling.exchange().sumImpulses
                    (
                        dragEqn, rhoGas.value(), U, p, rhoGas*Dp/rAUf,
                        runTime.deltaTValue()
                    );
                }
            }
        }

        // 4. Fluid forces on the particles for the next DEM steps
        coupling.updateForces();

        // 5. Conservation log, monitors, dumps, restart and gas fields
        if (conservationLog.valid())
        {
            auto s = coupling.timer().scope(cfdDem::couplingTimer::io);
            const cfdDem::momentumExchange& exchange = coupling.exchange();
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
        coupling.write();

    runTime.printExecutionTime(Info);
    }

    coupling.end();

    Info<< "End\n" << endl;
    return 0;
}


// ************************************************************************* //

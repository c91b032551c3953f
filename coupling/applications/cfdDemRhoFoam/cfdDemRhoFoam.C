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
    Gas: constant/thermophysicalProperties (heRhoThermo, multiComponentMixture),
         0/p (absolute), 0/T and a 0/ field per species

\*---------------------------------------------------------------------------*/

#include "fvCFD.H"
#include "pimpleControl.H"
#include "uniformDimensionedFields.H"
#include "rhoReactionThermo.H"
#include "basicSpecieMixture.H"
#include "constants.H"

#include "coupledRun.H"
#include "inletHbyA.H"
#include "seriesInterpolate.H"
#include "heatTransferModel.H"
#include "adsorptionModel.H"
#include "particleThermalExchange.H"
#include "runningTotals.H"
#include "boundaryHeatFlow.H"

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

    #include "createFields.H"

    #include "createThermalLog.H"

    coupling.start();
    if (!phiWasRead)
    {
        phi = fvc::interpolate(rho)*fvc::flux(U);
    }
    updateFeedMoleFraction();
    Info<< "Mean particle temperature " << thermalExchange.meanTemperature()
        << nl << endl;

    const scalar startTime = runTime.value();
    if (startTime == 0 || thermalLogInterval <= 0)
    {
        writeThermalLog(true);
    }
    thermalLogIndex = thermalLogInterval > 0
        ? label(std::floor(startTime/thermalLogInterval + 1e-6)) : -1;

    Info<< "\nStarting time loop\n" << endl;

    while (runTime.run())
    {
        // Courant number per second of the interstitial gas velocity
        // (mass flux / rho; cfdDem::gasStepControl)
        coupling.setDeltaT
        (
            0.5*gMax
            (
                fvc::surfaceSum(mag(phi))().primitiveField()
               /(rho.primitiveField()*mesh.V().field())
            )
        );

        ++runTime;
        const scalar dt = runTime.deltaTValue();

        Info<< "Time = " << runTime.timeName() << nl << endl;

        // 1. DEM substeps with the last fluid forces
        coupling.evolveParticles();

        // 2. Particle state -> volume fraction, drag, heat and mass sources
        coupling.couple();
        {
            auto s = coupling.timer().scope(cfdDem::couplingTimer::coupling);
            thermalExchange.prepare
            (
                eps, U, thermo.T(), rho, thermo.Cp(),
                feedIndex >= 0 ? &Xfeed : nullptr, dt, H, HTp, Sm
            );
        }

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
        coupling.updateForces();
        {
            auto s = coupling.timer().scope(cfdDem::couplingTimer::coupling);
            thermalExchange.updateParticles(TLin, thermo.he(), dt);
            addStepTotals(dt);
        }

        // 5. Thermal log, monitors, dumps, restart and gas fields
        {
            auto s = coupling.timer().scope(cfdDem::couplingTimer::io);
            writeThermalLog(false);
        }
        coupling.write();

        Info<< "Mean particle temperature " << thermalExchange.meanTemperature()
            << ", gas T min/max " << gMin(thermo.T().primitiveField()) << " "
            << gMax(thermo.T().primitiveField()) << nl;
        runTime.printExecutionTime(Info);
    }

    coupling.end();

    Info<< "End\n" << endl;
    return 0;
}


// ************************************************************************* //

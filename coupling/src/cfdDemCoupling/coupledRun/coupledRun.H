/*---------------------------------------------------------------------------*\
Class
    Foam::cfdDem::coupledRun

Description
    The particle side of one coupled run, shared by cfdDemFoam and
    cfdDemRhoFoam: both solvers keep only their gas fields and equations.
    It composes the one-job classes and adds no physics of its own:

      - constant/couplingProperties (strict keys: its own plus the solver's)
      - liggghtsBridge, started fresh or from the restart file of the start
        time (harness/RUN_FOLDER.md, section Restart)
      - boxCellLocator, voidFractionModel, dragModel, momentumExchange
      - the coupling fields: deposited eps (voidfraction), the bounded
        gasVoidFraction and its face values epsf, Ksl, KslUp, gradp
      - gasStepControl (gas step = N DEM steps, landing on write times)
      - couplingMonitors, particle VTK dumps, coupled write times
        (coupledWrite.H) and the couplingTimer (timing.json)

    One gas step in the solver's time loop:

        coupling.setDeltaT(CoRate);
        ++runTime;
        coupling.evolveParticles();     // 1. N DEM steps
        coupling.couple();              // 2. eps, inlet, Ksl and KslUp
        ... gas equations ...           // 3.
        coupling.updateForces();        // 4. forces -> LIGGGHTS
        coupling.write();               // 5. monitors, dumps, write times

    The equations are in coupling/README.md ("Equations as implemented").

SourceFiles
    coupledRun.C

\*---------------------------------------------------------------------------*/

#ifndef cfdDem_coupledRun_H
#define cfdDem_coupledRun_H

#include "fvMesh.H"
#include "IOdictionary.H"
#include "volFields.H"
#include "surfaceFields.H"

#include "liggghtsBridge.H"
#include "boxCellLocator.H"
#include "voidFractionModel.H"
#include "dragModel.H"
#include "momentumExchange.H"
#include "couplingMonitor.H"
#include "couplingTimer.H"
#include "particleVtkWriter.H"
#include "superficialInletVelocity.H"
#include "gasVoidFraction.H"
#include "gasStepControl.H"
#include "dictionaryKeys.H"

namespace Foam
{
namespace cfdDem
{

class coupledRun
{
    // References to the solver's gas

        Time& runTime_;
        const fvMesh& mesh_;
        volVectorField& U_;
        const volScalarField& p_;
        superficialInletVelocity& inletVelocity_;

        //- Gas density for the drag law (ideal gas); nullptr: rhoGas
        const volScalarField* rho_;


    // Settings

        couplingTimer timer_;
        IOdictionary dict_;
        const scalar startTime_;
        const scalar demTimeStep_;
        const scalar dumpInterval_;
        const scalar writeInterval_;
        const bool writeOnTime_;

        //- The case folder (LIGGGHTS works there; monitors, dem/, timing)
        const fileName caseDir_;


    // Coupling fields

        volScalarField eps_;
        gasVoidFraction gasEps_;
        surfaceScalarField epsf_;
        volScalarField Ksl_;
        volVectorField KslUp_;
        volVectorField gradp_;


    // Particles, models and output

        liggghtsBridge dem_;
        const boxCellLocator locator_;
        autoPtr<voidFractionModel> voidFraction_;
        autoPtr<dragModel> drag_;
        momentumExchange exchange_;
        const monitorContext monitorCtx_;
        couplingMonitors monitors_;
        const particleVtkWriter particleWriter_;
        gasStepControl stepControl_;

        //- DEM steps of the current gas step, gas steps run, last dump
        label nDem_;
        label nGasSteps_;
        label dumpIndex_;


    // Private member functions

        //- dict after checking its keys (its own and the solver's) and
        //  couplingInterval
        static const dictionary& checked
        (
            const dictionary& dict,
            const wordList& solverKeys
        );

        //- LIGGGHTS restart of the start time ("none": fresh start)
        static fileName demRestart(const Time& runTime, const fileName& caseDir);

        //- Deposit eps, bound it, inlet velocity, drag coefficients
        void depositAndDrag();

        //- Fluid forces from the current U and p
        void forces();


public:

    // Constructors

        //- Start LIGGGHTS and build the coupling for the gas (U, p) of
        //  mesh. solverKeys: the couplingProperties keys the solver reads
        //  itself; rho: the gas density at the particles (ideal gas), or
        //  nullptr for the constant rhoGas
        coupledRun
        (
            Time& runTime,
            const fvMesh& mesh,
            volVectorField& U,
            const volScalarField& p,
            superficialInletVelocity& inletVelocity,
            const dimensionedScalar& rhoGas,
            const dimensionedScalar& muGas,
            const wordList& solverKeys,
            const volScalarField* rho = nullptr
        );

        coupledRun(const coupledRun&) = delete;
        void operator=(const coupledRun&) = delete;


    // Member functions

        // Access

            //- constant/couplingProperties
            const dictionary& dict() const { return dict_; }
            const fileName& caseDir() const { return caseDir_; }
            liggghtsBridge& dem() { return dem_; }
            const momentumExchange& exchange() const { return exchange_; }
            momentumExchange& exchange() { return exchange_; }
            couplingTimer& timer() { return timer_; }

            //- Deposited gas volume fraction (particles, drag, monitors)
            const volScalarField& eps() const { return eps_; }

            //- eps bounded below for the gas equations, and its face values
            const volScalarField& epsGas() const { return gasEps_.field(); }
            const surfaceScalarField& epsf() const { return epsf_; }

            //- Ksl (kg/m^3/s) and sum_p w K_p v_p / V of the last couple()
            const volScalarField& Ksl() const { return Ksl_; }
            const volVectorField& KslUp() const { return KslUp_; }


        // Coupling steps

            //- Initial coupling: eps, drag and forces for the first DEM
            //  steps; opens the monitors, first particle dump
            void start();

            //- Choose this gas step (N DEM steps) and set the time step,
            //  with controlDict's adjustTimeStep, maxCo and maxDeltaT read
            //  anew each step (as OpenFOAM's readTimeControls.H does).
            //  CoRate: 0.5 max_c sum_f |phi_f|/V_c of the interstitial gas
            void setDeltaT(scalar CoRate);

            //- 1. The DEM steps of this gas step with the last fluid forces
            void evolveParticles();

            //- 2. Particle state -> eps, inlet velocity, Ksl and KslUp
            void couple();

            //- 4. Fluid forces on the particles from the solved U and p
            void updateForces();

            //- 5. Monitors, particle dumps, restart and gas fields
            void write();

            //- timing.json and the timing line of the log
            void end() const;
};


} // End namespace cfdDem
} // End namespace Foam

#endif

// ************************************************************************* //

/*---------------------------------------------------------------------------*\
Class
    Foam::cfdDem::gasStepControl

Description
    Gas time step of the coupled solvers: a whole number N of DEM steps.

    The free-running step dt_free follows OpenFOAM's setDeltaT rule (maxCo,
    growth <= 1.2x per step, capped by maxDeltaT); the step taken is the
    largest N dt_DEM <= dt_free, shortened to land exactly on the next target
    time (write time, endTime) and split in two rather than leave a sliver
    before it. dt_free is kept apart from the step actually taken: growing
    from a landing step instead (floor(1.2 N) = N for N < 5) would hold the
    gas step short for the rest of the run (a Patil run stuck at 1 DEM step
    per gas step).

\*---------------------------------------------------------------------------*/

#ifndef cfdDem_gasStepControl_H
#define cfdDem_gasStepControl_H

#include "scalar.H"
#include "label.H"
#include <initializer_list>

namespace Foam
{
namespace cfdDem
{

class gasStepControl
{
    const scalar dtDem_;
    scalar dtFree_;
    scalar CoNum_;

public:

    //- DEM step and the start value of the free-running gas step
    gasStepControl(scalar dtDem, scalar dtStart);

    //- DEM steps of the next gas step.
    //  CoRate: max Courant number per second of gas time (0.5 max over cells
    //  of sum_f |phi_f| / V_c, interstitial); adjust: adjustTimeStep, else
    //  the step is min(fixedDeltaT, maxDeltaT)
    label nextSteps
    (
        bool adjust,
        scalar CoRate,
        scalar maxCo,
        scalar maxDeltaT,
        scalar fixedDeltaT,
        scalar t,
        std::initializer_list<scalar> targets
    );

    //- Courant number of the free-running step at the last nextSteps
    scalar CoNum() const { return CoNum_; }

    //- Free-running step (s)
    scalar freeDeltaT() const { return dtFree_; }

    //- Largest whole number of DEM steps not above dtWanted, shortened to
    //  land on each target after t (split in two before a sliver)
    static label demSteps
    (
        scalar dtWanted,
        scalar dtDem,
        scalar t,
        std::initializer_list<scalar> targets
    );
};

} // End namespace cfdDem
} // End namespace Foam

#endif

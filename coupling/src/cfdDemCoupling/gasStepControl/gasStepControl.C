#include "gasStepControl.H"
#include "scalar.H"
#include <cmath>
#include <algorithm>

Foam::cfdDem::gasStepControl::gasStepControl(scalar dtDem, scalar dtStart)
:
    dtDem_(dtDem),
    dtFree_(std::max(dtStart, dtDem)),
    CoNum_(0)
{}


Foam::label Foam::cfdDem::gasStepControl::demSteps
(
    scalar dtWanted,
    scalar dtDem,
    scalar t,
    std::initializer_list<scalar> targets
)
{
    label n = std::max(label(1), label(std::floor(dtWanted/dtDem*(1 + 1e-9))));
    for (const scalar target : targets)
    {
        const label toTarget = label(std::round((target - t)/dtDem));
        if (toTarget < 1) continue;
        if (toTarget <= n)
        {
            n = toTarget;
        }
        else if (toTarget < 2*n)
        {
            n = (toTarget + 1)/2;
        }
    }
    return n;
}


Foam::label Foam::cfdDem::gasStepControl::nextSteps
(
    bool adjust,
    scalar CoRate,
    scalar maxCo,
    scalar maxDeltaT,
    scalar fixedDeltaT,
    scalar t,
    std::initializer_list<scalar> targets
)
{
    CoNum_ = CoRate*dtFree_;
    scalar dtWanted;
    if (adjust)
    {
        // OpenFOAM setDeltaT.H: damped growth, at most 1.2x per step
        const scalar maxDeltaFact = maxCo/(CoNum_ + SMALL);
        const scalar deltaTFact =
            std::min(std::min(maxDeltaFact, 1.0 + 0.1*maxDeltaFact), 1.2);
        dtWanted = std::min(deltaTFact*dtFree_, maxDeltaT);
        dtFree_ = std::max(dtWanted, dtDem_);
    }
    else
    {
        dtWanted = std::min(fixedDeltaT, maxDeltaT);
    }
    return demSteps(dtWanted, dtDem_, t, targets);
}

// ************************************************************************* //

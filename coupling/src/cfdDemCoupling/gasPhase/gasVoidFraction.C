#include "gasVoidFraction.H"

Foam::cfdDem::gasVoidFraction::gasVoidFraction(const volScalarField& eps)
:
    eps_
    (
        // The deposited field's name, so that the gas equations' scheme
        // keys (fvSchemes, harness/RUN_FOLDER.md) stay as they are; not
        // registered, so it does not clash with it
        IOobject
        (
            eps.name(), eps.time().timeName(), eps.mesh(),
            IOobject::NO_READ, IOobject::NO_WRITE, false
        ),
        eps
    ),
    maxClamped_(0),
    clampedCellSteps_(0),
    nSteps_(0),
    logged_(false)
{}


void Foam::cfdDem::gasVoidFraction::update(const volScalarField& eps)
{
    const scalarField& deposited = eps.primitiveField();
    scalarField& bounded = eps_.primitiveFieldRef();
    label nClamped = 0;
    forAll(deposited, celli)
    {
        if (deposited[celli] < epsMin)
        {
            bounded[celli] = epsMin;
            ++nClamped;
        }
        else
        {
            bounded[celli] = deposited[celli];
        }
    }
    eps_.correctBoundaryConditions();

    reduce(nClamped, sumOp<label>());
    maxClamped_ = max(maxClamped_, nClamped);
    clampedCellSteps_ += nClamped;
    ++nSteps_;

    if (!logged_ || eps.time().writeTime())
    {
        Info<< "Gas voidfraction floor " << epsMin << ": " << nClamped
            << " cells clamped (deposited min " << gMin(deposited)
            << "); since the last write at most " << maxClamped_
            << " per step, " << clampedCellSteps_ << " cell-steps in "
            << nSteps_ << " gas steps" << endl;
        logged_ = true;
        maxClamped_ = 0;
        clampedCellSteps_ = 0;
        nSteps_ = 0;
    }
}

// ************************************************************************* //

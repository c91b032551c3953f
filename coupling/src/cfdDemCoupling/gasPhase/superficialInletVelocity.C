#include "superficialInletVelocity.H"

Foam::cfdDem::superficialInletVelocity::superficialInletVelocity
(
    const volVectorField& U
)
:
    Usup_
    (
        IOobject
        (
            U.name() + "Superficial",
            U.time().timeName(),
            U.mesh(),
            IOobject::NO_READ,
            IOobject::NO_WRITE
        ),
        U
    )
{}


void Foam::cfdDem::superficialInletVelocity::update()
{
    Usup_.correctBoundaryConditions();
}


void Foam::cfdDem::superficialInletVelocity::correct
(
    volVectorField& U,
    const volScalarField& eps
) const
{
    auto& Ub = U.boundaryFieldRef();
    forAll(Ub, patchi)
    {
        if (Ub[patchi].fixesValue())
        {
            Ub[patchi] == Usup_.boundaryField()[patchi]/eps.boundaryField()[patchi];
        }
    }
}

// ************************************************************************* //

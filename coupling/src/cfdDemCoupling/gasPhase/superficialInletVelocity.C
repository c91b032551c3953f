#include "superficialInletVelocity.H"
#include "fixedValueFvPatchFields.H"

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
        // Fixed-value types only (inlets, jets, walls): a mixed outlet
        // (pressureInletOutletVelocity) also "fixes" its value but is left to
        // its own evaluation
        if (isA<fixedValueFvPatchVectorField>(Ub[patchi]))
        {
            Ub[patchi] == Usup_.boundaryField()[patchi]/eps.boundaryField()[patchi];
            // Mark the patch updated (fvPatchField's own updateCoeffs only
            // sets the flag): every fvMatrix constructor calls updateCoeffs,
            // which would otherwise re-evaluate a table/uniformFixedValue
            // patch to the SUPERFICIAL value, so UEqn's boundary source got
            // U_sup instead of U_sup/eps: the inflow momentum and wall-normal
            // shear of the first cell too small, measured as an excess
            // pressure drop of about (1 - eps) rho u_b^2 at the inlet
            Ub[patchi].fvPatchField<vector>::updateCoeffs();
        }
    }
}

// ************************************************************************* //

#include "inletHbyA.H"
#include "wallFvPatch.H"

void Foam::cfdDem::extrapolateInletHbyA
(
    volVectorField& HbyA,
    const volVectorField& U
)
{
    const fvMesh& mesh = U.mesh();
    forAll(HbyA.boundaryField(), patchi)
    {
        if
        (
            U.boundaryField()[patchi].fixesValue()
         && !isA<wallFvPatch>(mesh.boundary()[patchi])
        )
        {
            HbyA.boundaryFieldRef()[patchi] =
                HbyA.boundaryField()[patchi].patchInternalField();
        }
    }
}

// ************************************************************************* //

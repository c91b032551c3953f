#include "seriesInterpolate.H"
#include "reverseLinear.H"

Foam::tmp<Foam::surfaceScalarField> Foam::cfdDem::seriesInterpolate
(
    const volScalarField& k
)
{
    const dimensionedScalar kSmall("kSmall", k.dimensions(), VSMALL);
    return 1.0/reverseLinear<scalar>(k.mesh()).interpolate(1.0/max(k, kSmall));
}

// ************************************************************************* //

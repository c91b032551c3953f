#include "seriesInterpolate.H"
#include "reverseLinear.H"
#include "surfaceInterpolate.H"

Foam::tmp<Foam::surfaceScalarField> Foam::cfdDem::seriesInterpolate
(
    const volScalarField& k
)
{
    const dimensionedScalar kSmall("kSmall", k.dimensions(), VSMALL);
    return 1.0/reverseLinear<scalar>(k.mesh()).interpolate(1.0/max(k, kSmall));
}


Foam::tmp<Foam::surfaceScalarField> Foam::cfdDem::seriesFlux
(
    const volVectorField& q,
    const volScalarField& k,
    const surfaceScalarField& kf
)
{
    const fvMesh& mesh = q.mesh();
    const dimensionedScalar kSmall("kSmall", k.dimensions(), VSMALL);
    return kf*(reverseLinear<vector>(mesh).interpolate(q/max(k, kSmall)) & mesh.Sf());
}


Foam::tmp<Foam::surfaceScalarField> Foam::cfdDem::seriesDdtCorr
(
    const volVectorField& q0,
    const surfaceScalarField& flux0,
    const volScalarField& eps,
    const surfaceScalarField& kf
)
{
    const fvMesh& mesh = eps.mesh();
    const dimensionedScalar rDeltaT
    (
        "rDeltaT", dimless/dimTime, 1.0/mesh.time().deltaTValue()
    );

    // The old face flux spread over the two half cells as the time term of
    // H/eps (q^0/(eps dt)) is: flux^0 reverseLinear(1/eps)
    const surfaceScalarField faceTerm
    (
        flux0*reverseLinear<scalar>(mesh).interpolate(1.0/eps)
    );
    const surfaceScalarField corr
    (
        faceTerm - (reverseLinear<vector>(mesh).interpolate(q0/eps) & mesh.Sf())
    );

    // Coupling coefficient as OpenFOAM's ddtCouplingCoeff, 1 - min(|corr|/
    // |flux|, 1); none on boundary faces (their flux is set by the boundary
    // conditions)
    const dimensionedScalar smallFlux("smallFlux", flux0.dimensions(), SMALL);
    surfaceScalarField coeff
    (
        scalar(1) - min(mag(corr)/(mag(faceTerm) + smallFlux), scalar(1))
    );
    forAll(coeff.boundaryField(), patchi)
    {
        if (!coeff.boundaryField()[patchi].coupled())
        {
            coeff.boundaryFieldRef()[patchi] = 0;
        }
    }
    return kf*rDeltaT*coeff*corr;
}

// ************************************************************************* //

#include "boundaryHeatFlow.H"
#include "wallFvPatch.H"

// * * * * * * * * * * * * * * * Global Functions  * * * * * * * * * * * * * //

Foam::cfdDem::boundaryHeatFlows Foam::cfdDem::boundaryHeatFlow
(
    const surfaceScalarField& massFlux,
    const surfaceScalarField& conductance,
    const volScalarField& he
)
{
    const fvMesh& mesh = he.mesh();
    boundaryHeatFlows flows;
    forAll(mesh.boundary(), patchi)
    {
        const fvPatch& patch = mesh.boundary()[patchi];
        if (patch.coupled() || patch.size() == 0)
        {
            continue;  // processor and empty patches carry nothing out
        }
        const scalarField& F = massFlux.boundaryField()[patchi];
        const scalarField& hb = he.boundaryField()[patchi];
        const scalarField conducted
        (
            conductance.boundaryField()[patchi]*patch.magSf()
           *he.boundaryField()[patchi].snGrad()
        );
        forAll(F, facei)
        {
            const scalar convected = F[facei]*hb[facei];
            if (F[facei] < 0)
            {
                flows.enthalpyIn -= convected;
            }
            else
            {
                flows.enthalpyOut += convected;
            }
        }
        if (isA<wallFvPatch>(patch))
        {
            flows.heatFromWalls += sum(conducted);
        }
        else
        {
            flows.heatConductedIn += sum(conducted);
        }
    }
    reduce(flows.enthalpyIn, sumOp<scalar>());
    reduce(flows.enthalpyOut, sumOp<scalar>());
    reduce(flows.heatFromWalls, sumOp<scalar>());
    reduce(flows.heatConductedIn, sumOp<scalar>());
    return flows;
}


Foam::scalar Foam::cfdDem::outletMeanTemperature
(
    const surfaceScalarField& massFlux,
    const volScalarField& T,
    const label patchi
)
{
    scalar FT = 0, Fsum = 0, AT = 0, Asum = 0;
    if (patchi >= 0)
    {
        const scalarField& F = massFlux.boundaryField()[patchi];
        const scalarField& Tb = T.boundaryField()[patchi];
        const scalarField& A = T.mesh().magSf().boundaryField()[patchi];
        forAll(F, facei)
        {
            if (F[facei] > 0)
            {
                FT += F[facei]*Tb[facei];
                Fsum += F[facei];
            }
            AT += A[facei]*Tb[facei];
            Asum += A[facei];
        }
    }
    reduce(FT, sumOp<scalar>());
    reduce(Fsum, sumOp<scalar>());
    reduce(AT, sumOp<scalar>());
    reduce(Asum, sumOp<scalar>());
    return Fsum > VSMALL ? FT/Fsum : (Asum > VSMALL ? AT/Asum : 0);
}

// ************************************************************************* //

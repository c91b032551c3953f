// Species mass fractions (all but the carrier, which takes 1 - sum):
//   d(eps rho Y)/dt + div(eps phi Y) - div(eps rho D grad Y) = Sm (feed only)
if (solveSpecies)
{
    volScalarField Yt(0.0*Y[0]);
    const surfaceScalarField epsRhoD("epsRhoD", epsf*fvc::interpolate(rho)*Dg);
    forAll(Y, i)
    {
        if (i == carrierIndex) continue;
        volScalarField& Yi = Y[i];
        fvScalarMatrix YiEqn
        (
            fvm::ddt(epsGas, rho, Yi)
          + fvm::div(epsPhi, Yi, "div(epsPhi,Yi)")
          - fvm::laplacian(epsRhoD, Yi)
        );
        if (i == feedIndex)
        {
            YiEqn -= Sm;
        }
        YiEqn.solve(mesh.solver("Yi"));
        Yt += Yi;
    }
    Y[carrierIndex] = scalar(1) - Yt;
}

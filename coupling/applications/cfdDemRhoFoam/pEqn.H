// Pressure (low-Mach ideal gas): continuity
//   d(eps rho)/dt + div(eps phi) = Sm,   rho = psi p,
//   phi = phiHbyA - Dp snGrad(p) |Sf|   (mass flux, interstitial)
{
    rho = thermo.rho();
    const volScalarField psip0(psi*p);

    volVectorField HbyA(constrainHbyA(rAU*UEqn.H(), U, p));

    surfaceScalarField phiHbyA
    (
        "phiHbyA",
        rhof*fvc::flux(HbyA) + epsf*rhorAUf*fvc::ddtCorr(rho, U, phi)
    );
    phiHbyA += phig;

    // Inlet, jet and walls: fixedFluxPressure gives the boundary flux of U
    constrainPressure(p, rho, U, phiHbyA, Dp);

    fvScalarMatrix pDDtEqn
    (
        fvc::ddt(eps, rho) + eps*psi*correction(fvm::ddt(p))
      + fvc::div(epsf*phiHbyA)
     ==
        Sm
    );

    while (pimple.correctNonOrthogonal())
    {
        fvScalarMatrix pEqn(pDDtEqn - fvm::laplacian(epsf*Dp, p));

        pEqn.solve(mesh.solver(p.select(pimple.finalInnerIter())));

        if (pimple.finalNonOrthogonalIter())
        {
            phi = phiHbyA + pEqn.flux()/epsf;
        }
    }

    p.relax();

    U = HbyA + rAU*fvc::reconstruct((phi - phiHbyA + phig)/rhorAUf);
    U.correctBoundaryConditions();
    inletVelocity.correct(U, eps);

    thermo.correctRho(psi*p - psip0);

    // Enthalpy, species and continuity convect with the corrected flux
    epsPhi = epsf*phi;
}

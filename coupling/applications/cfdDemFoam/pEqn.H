// Pressure: continuity d(eps)/dt + div(eps phi) = 0 with
//   phi = phiHbyA - Dp snGrad(p) |Sf|
{
    volVectorField HbyA(constrainHbyA(rAU*UEqn.H(), U, p));

    surfaceScalarField phiHbyA
    (
        "phiHbyA",
        fvc::flux(HbyA) + epsf*rAUf*fvc::ddtCorr(U, phi)
    );
    phiHbyA += phiForces;

    // Inlet, jet and walls: fixedFluxPressure gives the boundary flux of U
    constrainPressure(p, U, phiHbyA, Dp);

    while (pimple.correctNonOrthogonal())
    {
        fvScalarMatrix pEqn
        (
            fvm::laplacian(epsf*Dp, p)
         ==
            fvc::ddt(eps) + fvc::div(epsf*phiHbyA)
        );

        pEqn.setReference(pRefCell, pRefValue);
        pEqn.solve(mesh.solver(p.select(pimple.finalInnerIter())));

        if (pimple.finalNonOrthogonalIter())
        {
            phi = phiHbyA - pEqn.flux()/epsf;

            p.relax();

            U = HbyA + rAU*fvc::reconstruct((phiForces - pEqn.flux()/epsf)/rAUf);
            U.correctBoundaryConditions();
            inletVelocity.correct(U, eps);
        }
    }
}

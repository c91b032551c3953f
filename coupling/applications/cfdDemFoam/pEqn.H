// Pressure: continuity d(eps)/dt + div(eps phi) = 0 with
//   phi = phiHbyA - Dp snGrad(p) |Sf|
{
    volVectorField HbyA(constrainHbyA(rAU*UEqn.H(), U, p));

    // Inlets and jets: HbyA extrapolated from the adjacent cell instead of
    // set to U_b (what fixedFluxExtrapolatedPressure does). fixedFluxPressure
    // then gives the boundary face the pressure gradient that drives the
    // adjacent cell's momentum balance (drag included) to U_b; with HbyA_b = U_b
    // it gives only rho g, so the first half cell of a bed carried no
    // pressure drop and its particles about half their drag and pressure
    // force (coupling/README.md, "Inlet"). The boundary flux is U_b . S_f
    // either way. Walls keep HbyA_b = U_b = 0.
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

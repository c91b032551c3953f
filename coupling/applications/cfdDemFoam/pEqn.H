// Pressure: continuity d(eps)/dt + div(eps phi) = 0 with
//   phi = phiHbyA - Dp snGrad(p) |Sf|
{
    volVectorField HbyA(constrainHbyA(rAU*UEqn.H(), U, p));

    // Inlets and jets: HbyA of the adjacent cell (coupling/README.md, "Inlet")
    cfdDem::extrapolateInletHbyA(HbyA, U);

    // Pressure-free face flux of two half cells in series, consistent with
    // the face conductance eps_f^2 rAU_f (cfdDem::seriesFlux; coupling/
    // README.md): superficial eps_f phiHbyA = k_f reverseLinear(H/eps) . S_f,
    // its time term corrected with the old face flux (cfdDem::seriesDdtCorr)
    surfaceScalarField phiHbyA
    (
        "phiHbyA",
        (
            cfdDem::seriesFlux(epsGas*HbyA, sqr(epsGas)*rAU, sqr(epsf)*rAUf)
          + cfdDem::seriesDdtCorr
            (
                epsGas.oldTime()*U.oldTime(),
                fvc::interpolate(epsGas.oldTime())*phi.oldTime(),
                epsGas, sqr(epsf)*rAUf
            )
        )/epsf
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
            fvc::ddt(epsGas) + fvc::div(epsf*phiHbyA)
        );

        pEqn.setReference(pRefCell, pRefValue);
        pEqn.solve(mesh.solver(p.select(pimple.finalInnerIter())));

        if (pimple.finalNonOrthogonalIter())
        {
            phi = phiHbyA - pEqn.flux()/epsf;

            p.relax();

            // Cell velocity from the superficial face fluxes: eps_c u_c =
            // reconstruct(eps_f phi). HbyA + rAU reconstruct(force) instead
            // mixes the cell's rAU with face forces set by the face rAU_f and
            // eps_f; where eps varies (a bed surface, the inlet) that put a
            // packed cell's velocity 25-50 % low in a uniform plug flow
            U.primitiveFieldRef() =
                fvc::reconstruct(epsf*phi)().primitiveField()
               /epsGas.primitiveField();
            U.correctBoundaryConditions();
            inletVelocity.correct(U, epsGas);
        }
    }
}

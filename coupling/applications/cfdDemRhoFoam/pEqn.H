// Pressure (low-Mach ideal gas): continuity
//   d(eps rho)/dt + div(eps phi) = Sm,   rho = psi p,
//   phi = phiHbyA - Dp snGrad(p) |Sf|   (mass flux, interstitial)
{
    rho = thermo.rho();
    const volScalarField psip0(psi*p);

    volVectorField HbyA(constrainHbyA(rAU*UEqn.H(), U, p));
    // Inlets and jets: HbyA of the adjacent cell (coupling/README.md, "Inlet")
    cfdDem::extrapolateInletHbyA(HbyA, U);

    // Pressure-free face mass flux of two half cells in series, consistent
    // with the conductance eps_f^2 (rho rAU)_f (cfdDem::seriesFlux, as
    // cfdDemFoam): superficial eps_f phiHbyA = k_f reverseLinear(H/eps) . S_f,
    // its time term corrected with the old face flux (cfdDem::seriesDdtCorr)
    surfaceScalarField phiHbyA
    (
        "phiHbyA",
        (
            cfdDem::seriesFlux(epsGas*rho*HbyA, sqr(epsGas)*rho*rAU, sqr(epsf)*rhorAUf)
          + cfdDem::seriesDdtCorr
            (
                epsGas.oldTime()*rho.oldTime()*U.oldTime(),
                fvc::interpolate(epsGas.oldTime())*phi.oldTime(),
                epsGas, sqr(epsf)*rhorAUf
            )
        )/epsf
    );
    phiHbyA += phig;

    // Inlet, jet and walls: fixedFluxPressure gives the boundary flux of U
    constrainPressure(p, rho, U, phiHbyA, Dp);

    fvScalarMatrix pDDtEqn
    (
        fvc::ddt(epsGas, rho) + epsGas*psi*correction(fvm::ddt(p))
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

    thermo.correctRho(psi*p - psip0);

    // Cell velocity from the superficial face mass fluxes: eps_c rho_c u_c =
    // reconstruct(eps_f phi) (as cfdDemFoam). HbyA + rAU reconstruct(force)
    // put the first cells of a uniform plug flow 2-10 % off U_sup/eps
    const volScalarField rhoNew(thermo.rho());
    U.primitiveFieldRef() =
        fvc::reconstruct(epsf*phi)().primitiveField()
       /(epsGas.primitiveField()*rhoNew.primitiveField());
    U.correctBoundaryConditions();
    inletVelocity.correct(U, epsGas);

    // Enthalpy, species and continuity convect with the corrected flux
    epsPhi = epsf*phi;
}

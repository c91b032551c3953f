// Pressure (low-Mach ideal gas): continuity
//   d(eps rho)/dt + div(eps phi) = Sm,   rho = psi p,
//   phi = phiHbyA - Dp snGrad(p) |Sf|   (mass flux, interstitial)
{
    rho = thermo.rho();
    const volScalarField psip0(psi*p);

    volVectorField HbyA(constrainHbyA(rAU*UEqn.H(), U, p));
    // Inlets and jets: HbyA of the adjacent cell (coupling/README.md, "Inlet")
    cfdDem::extrapolateInletHbyA(HbyA, U);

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

    thermo.correctRho(psi*p - psip0);

    // Cell velocity from the superficial face mass fluxes: eps_c rho_c u_c =
    // reconstruct(eps_f phi) (as cfdDemFoam). HbyA + rAU reconstruct(force)
    // put the first cells of a uniform plug flow 2-10 % off U_sup/eps
    const volScalarField rhoNew(thermo.rho());
    U.primitiveFieldRef() =
        fvc::reconstruct(epsf*phi)().primitiveField()
       /(eps.primitiveField()*rhoNew.primitiveField());
    U.correctBoundaryConditions();
    inletVelocity.correct(U, eps);

    // Enthalpy, species and continuity convect with the corrected flux
    epsPhi = epsf*phi;
}

// Gas momentum, model A, ideal gas (rho from the thermo, p absolute in Pa):
//   d(eps rho u)/dt + div(eps rho phi u) - u [d(eps rho)/dt + div(eps rho phi)]
//     - div(eps mu grad u) - div(eps mu dev2(grad u^T))
//     = -eps grad p + eps rho g - Ksl (u - KslUp/Ksl)
// The bracket equals the adsorption mass source Sm by continuity, so mass
// leaves the gas with the gas velocity. Drag semi-implicit; pressure and
// gravity enter through face fluxes (pEqn.H). eps is the gas volume fraction
// bounded below (epsGas, cfdDem::gasVoidFraction).
surfaceScalarField epsPhi("epsPhi", epsf*phi);
const volScalarField mu(thermo.mu());

fvVectorMatrix UEqn
(
    fvm::ddt(epsGas, rho, U) + fvm::div(epsPhi, U)
  - fvm::Sp(fvc::ddt(epsGas, rho) + fvc::div(epsPhi), U)
  - fvm::laplacian(epsf*fvc::interpolate(mu), U)
  - fvc::div((epsGas*mu)*dev2(T(fvc::grad(U))))
  + fvm::Sp(Ksl, U)
 ==
    KslUp
);

UEqn.relax();

volScalarField rAU(1.0/UEqn.A());
// Face rho rAU such that the pressure conductance eps_f^2 (rho rAU)_f is that
// of the two half cells in series (cfdDem::seriesInterpolate, as cfdDemFoam)
surfaceScalarField rhorAUf
(
    "rhorAUf", cfdDem::seriesInterpolate(sqr(epsGas)*rho*rAU)/sqr(epsf)
);
surfaceScalarField rhof("rhof", fvc::interpolate(rho));

// Mass flux per unit snGrad(p) |Sf| (the face velocity sees -eps grad p)
surfaceScalarField Dp("Dp", epsf*rhorAUf);

// Gravity as a face mass flux (balances hydrostatic p)
surfaceScalarField phig("phig", epsf*rhorAUf*rhof*(g & mesh.Sf()));

if (pimple.momentumPredictor())
{
    solve
    (
        UEqn
     ==
        fvc::reconstruct((phig - Dp*fvc::snGrad(p)*mesh.magSf())/rhorAUf)
    );
    inletVelocity.correct(U, epsGas);
}

// Gas momentum, model A, divided by the constant gas density (p in Pa):
//   d(eps u)/dt + div(eps phi u) - div(eps nu_eff grad u)
//     = -eps grad(p)/rho + eps g - (Ksl/rho)(u - KslUp/Ksl)
// The drag is semi-implicit (Sp on u); pressure and gravity enter through
// face fluxes (phiForces, Dp) as in the pressure equation.
// eps is the gas volume fraction bounded below (epsGas, cfdDem::gasVoidFraction).
surfaceScalarField epsPhi("epsPhi", epsf*phi);

// The drag as its own matrix: the conservation log evaluates exactly what
// the gas equation holds (momentumExchange::sumImpulses)
fvVectorMatrix dragEqn
(
    fvm::Sp(Ksl/rhoGas, U)
 ==
    KslUp/rhoGas
);

fvVectorMatrix UEqn
(
    fvm::ddt(epsGas, U) + fvm::div(epsPhi, U)
  - fvm::Sp(fvc::ddt(epsGas) + fvc::div(epsPhi), U)
  - fvm::laplacian(epsf*nuGas, U)
  - fvc::div((epsGas*nuGas)*dev2(T(fvc::grad(U))))
  + dragEqn
);

UEqn.relax();

volScalarField rAU(1.0/UEqn.A());
// Face rAU such that the pressure conductance eps_f^2 rAU_f is that of the two
// half cells in series (cfdDem::seriesInterpolate): a sharp bed surface keeps
// the pressure drop of its last packed half cell
surfaceScalarField rAUf
(
    "rAUf", cfdDem::seriesInterpolate(sqr(epsGas)*rAU)/sqr(epsf)
);

// Flux coefficient of snGrad(p): the face velocity sees -eps grad(p)/rho
surfaceScalarField Dp("Dp", epsf*rAUf/rhoGas);

// Gravity as a face flux (balances hydrostatic p exactly)
surfaceScalarField phiForces("phiForces", epsf*rAUf*(g & mesh.Sf()));

if (pimple.momentumPredictor())
{
    solve
    (
        UEqn
     ==
        fvc::reconstruct
        (
            (phiForces - Dp*fvc::snGrad(p)*mesh.magSf())/rAUf
        )
    );
    inletVelocity.correct(U, epsGas);
}

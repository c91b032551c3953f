/*---------------------------------------------------------------------------*\
Class
    Foam::cfdDem::Beetstra

Description
    Monodisperse drag law of Beetstra, van der Hoef & Kuipers (2007), "Drag
    force of intermediate Reynolds number flow past mono- and bidisperse
    arrays of spheres", AIChE J. 53(2):489-501: their fit to lattice-Boltzmann
    simulations of random arrays (commonly quoted range phi <= 0.6,
    Re <= 1000); its Re = 0 part is van der Hoef, Beetstra & Kuipers (2005),
    J. Fluid Mech. 528:233. The 2007 paper's equation number is not given
    here: the paper was not at hand when this was written. F is in the form
    MFIX documents for its BVK law, the same as OpenFOAM's reactingEulerFoam
    law (src/phaseSystemModels/.../dragModels/Beetstra in the v1912 source).
    With phi = 1 - eps and Re = eps rho |u-v| d / mu (superficial slip):

      F = 10 phi/eps^2 + eps^2 (1 + 1.5 sqrt(phi))
        + 0.413 Re/(24 eps^2)
          (1/eps + 3 phi eps + 8.4 Re^-0.343)/(1 + 10^(3 phi) Re^-(1+4 phi)/2)

    F is the drag force without the mean pressure-gradient force over
    Stokes' drag at the superficial slip, F = F_d/(3 pi mu d eps |u-v|) (in
    a lattice-Boltzmann box driven by a body force that is the force
    measured; the reading under which the dense Stokes term is
    Carman-Kozeny, below, and OpenFOAM's). That split is the coupling's (the
    particles get -V_p grad p apart, coupling/README.md "Particles"), so

      K_p = F_d/|u-v| = 3 pi mu d eps F,    beta = K_p (1-eps)/V_p
                                                 = 18 mu eps (1-eps) F/d^2.

    Checks of that convention: eps -> 1, Re -> 0 gives F -> 1 and K_p ->
    3 pi mu d; the dense Stokes term 10 phi/eps^2 gives K_p = V_p 180 mu
    phi/(eps d^2), the Carman-Kozeny form (150 -> 180) of Ergun's viscous
    K_E (Gidaspow.H). beta = 18 mu eps^2 (1-eps) F/d^2 instead would read
    F as the total force (pressure part included, as Tenneti et al.'s F
    is) and give eps x Carman-Kozeny (0.4 of it at eps 0.4). OpenFOAM's
    reactingEulerFoam has K = 18 mu eps (1-eps) F/d^2 for Beetstra and
    multiplies Tenneti's total F by eps "for consistency" (Tenneti.C).

    The inertial bracket is evaluated multiplied through by Re^s,
    s = (1+4 phi)/2 >= 1/2 > 0.343, which is the same function and finite at
    zero slip (Re = 0 gives the Stokes F).

    Same eps clip as the Gidaspow laws: eps in [dragModel::epsMin, 1],
    epsMin = 0.2 (outside the fit's phi <= 0.6 anyway). Monodisperse: the
    paper's bidisperse correction (needs the local mean diameter) is not
    applied; every particle type gets the law with its own d. No
    coefficients: `BeetstraCoeffs` is an error. `dragModel Beetstra;`.

\*---------------------------------------------------------------------------*/

#ifndef cfdDem_Beetstra_H
#define cfdDem_Beetstra_H

#include "dragModel.H"

namespace Foam
{
namespace cfdDem
{

class Beetstra
:
    public dragModel
{
public:

    TypeName("Beetstra");

    Beetstra(const dictionary& couplingDict, scalar rhoGas, scalar muGas);

    //- Dimensionless drag F(phi, Re) at solid fraction phi = 1 - eps,
    //  Re = eps rho |u-v| d / mu >= 0
    static scalar F(scalar phi, scalar Re);

    using dragModel::K;

    virtual scalar K
    (
        scalar eps, scalar slip, scalar d, label type, scalar rho
    ) const;
};


} // End namespace cfdDem
} // End namespace Foam

#endif

/*---------------------------------------------------------------------------*\
Class
    Foam::cfdDem::Gidaspow

Description
    Gidaspow (1994) drag: Ergun (1952) below eps = 0.8, Wen & Yu (1966) at
    and above it (DESIGN.md section 4), with beta per unit mixture volume

      eps <  0.8:  beta = 150 (1-eps)^2 mu/(eps d^2) + 1.75 (1-eps) rho |u-v|/d
      eps >= 0.8:  beta = 0.75 Cd eps (1-eps) rho |u-v| eps^-2.65 / d,
                   Cd = 24/Re (1 + 0.15 Re^0.687) (Re < 1000), 0.44 otherwise,
                   Re = eps rho |u-v| d / mu

    and K_p = beta V_p/(1 - eps), V_p = pi d^3/6, which (1 - eps cancelled)
    is
      eps <  0.8:  K_p/V_p = 150 (1-eps) mu/(eps d^2) + 1.75 rho |u-v|/d
      eps >= 0.8:  K_p/V_p = 18 mu (1 + 0.15 Re^0.687) eps^-2.65 / d^2
                   (Re < 1000), 0.33 eps rho |u-v| eps^-2.65 / d otherwise
    (the first Wen-Yu form uses Cd Re = 24 (1 + 0.15 Re^0.687), so it is
    regular at zero slip; at eps = 1 it is Stokes' 3 pi mu d).

    The eps used is clipped to [epsMin, 1] with epsMin = 0.2 so that an
    over-packed cell (possible at dx/d_p ~ 1) does not blow Ergun up; the
    clipping acts on the drag only, never on the deposited volume fraction.

    No coefficients: `GidaspowCoeffs` is an error.

\*---------------------------------------------------------------------------*/

#ifndef cfdDem_Gidaspow_H
#define cfdDem_Gidaspow_H

#include "dragModel.H"

namespace Foam
{
namespace cfdDem
{

class Gidaspow
:
    public dragModel
{
public:

    TypeName("Gidaspow");

    static constexpr scalar epsMin = 0.2;
    static constexpr scalar epsSwitch = 0.8;

    Gidaspow(const dictionary& couplingDict, scalar rhoGas, scalar muGas);

    using dragModel::K;

    virtual scalar K
    (
        scalar eps, scalar slip, scalar d, label type, scalar rho
    ) const;
};


} // End namespace cfdDem
} // End namespace Foam

#endif

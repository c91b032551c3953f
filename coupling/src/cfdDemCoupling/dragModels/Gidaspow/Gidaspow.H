/*---------------------------------------------------------------------------*\
Class
    Foam::cfdDem::Gidaspow

Description
    Common part of the two Gidaspow (1994) drag laws: the Ergun (1952) and
    Wen & Yu (1966) coefficients and their weighting. beta per unit mixture
    volume (coupling/README.md, "Drag"):

      Ergun:   beta_E = 150 (1-eps)^2 mu/(eps d^2) + 1.75 (1-eps) rho |u-v|/d
      Wen-Yu:  beta_W = 0.75 Cd eps (1-eps) rho |u-v| eps^-2.65 / d,
               Cd = 24/Re (1 + 0.15 Re^0.687) (Re < 1000), 0.44 otherwise,
               Re = eps rho |u-v| d / mu

      beta = (1 - phi(eps)) beta_E + phi(eps) beta_W

    with the Wen-Yu weight phi(eps) of the derived class (GidaspowSharp: a
    step at eps = 0.8, GidaspowBlended: MFIX-Exa's arctan blend). K_p =
    beta V_p/(1 - eps), V_p = pi d^3/6, with (1 - eps) cancelled:

      K_E/V_p = 150 (1-eps) mu/(eps d^2) + 1.75 rho |u-v|/d
      K_W/V_p = 18 mu (1 + 0.15 Re^0.687) eps^-2.65 / d^2      (Re < 1000)
              = 0.33 eps rho |u-v| eps^-2.65 / d                (otherwise)

    (Cd Re = 24 (1 + 0.15 Re^0.687) keeps K_W regular at zero slip; at
    eps = 1 it is Stokes' 3 pi mu d).

    The eps used is clipped to [dragModel::epsMin, 1], epsMin = 0.2, so that
    an over-packed cell (possible at dx/d_p ~ 1) does not blow Ergun up; the
    clipping acts on the drag only, never on the deposited volume fraction.

    Neither law has coefficients: `<name>Coeffs` is an error
    (dragModel::rejectCoeffs).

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
protected:

        //- Weight phi of Wen-Yu in [0, 1] at the (clipped) eps
        virtual scalar wenYuWeight(scalar eps) const = 0;


public:

    static constexpr scalar epsSwitch = 0.8;

    Gidaspow(scalar rhoGas, scalar muGas)
    :
        dragModel(rhoGas, muGas)
    {}

    //- Ergun K_E/V_p (1/s kg/m^3)
    scalar ergunKbyV(scalar eps, scalar slip, scalar d, scalar rho) const;

    //- Wen-Yu K_W/V_p
    scalar wenYuKbyV(scalar eps, scalar slip, scalar d, scalar rho) const;

    using dragModel::K;

    virtual scalar K
    (
        scalar eps, scalar slip, scalar d, label type, scalar rho
    ) const;
};


} // End namespace cfdDem
} // End namespace Foam

#endif

/*---------------------------------------------------------------------------*\
Class
    Foam::cfdDem::fractionalOrder

Description
    Fractional-order adsorption kinetics of Li et al. (2015) / Janssen
    (2016), report chapter 7, eqs. 7-9:

        dq/dt = k (q_e - q)^n            for q < q_e, else 0 (no desorption)
        k     = k0 exp(-E_a / (R T_p))   (E_a < 0: faster when colder)
        q_e   = a Y^b                    (Y the gas CO2 mole fraction)

    With T_p and Y frozen over a step dt the law integrates exactly: for
    u = q_e - q > 0 and n != 1,
        u(dt) = (u0^(1-n) + (n - 1) k dt)^(-1/(n-1)),
    (n = 1: u0 exp(-k dt)), so the step length does not change q(t).

    Keys (all required): model fractionalOrder; k0 (1/s); Ea (J/mol); n;
    qeCoefficient (a); qeExponent (b); heatOfAdsorption (J/kg).

\*---------------------------------------------------------------------------*/

#ifndef cfdDem_fractionalOrder_H
#define cfdDem_fractionalOrder_H

#include "adsorptionModel.H"

namespace Foam
{
namespace cfdDem
{

class fractionalOrder : public adsorptionModel
{
    scalar k0_;
    scalar Ea_;
    scalar n_;
    scalar a_;
    scalar b_;
    scalar dH_;

    scalar k(scalar Tp) const;

public:

    TypeName("fractionalOrder");

    explicit fractionalOrder(const dictionary& dict);

    scalar qe(scalar Y) const override;
    scalar rate(scalar q, scalar Tp, scalar Y) const override;
    scalar advance(scalar q, scalar Tp, scalar Y, scalar dt) const override;
    scalar heatOfAdsorption() const override { return dH_; }
};

} // End namespace cfdDem
} // End namespace Foam

#endif

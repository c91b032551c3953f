#include "fractionalOrder.H"
#include "addToRunTimeSelectionTable.H"
#include "dictionaryKeys.H"
#include "thermodynamicConstants.H"

namespace Foam
{
namespace cfdDem
{
    defineTypeNameAndDebug(fractionalOrder, 0);
    addToRunTimeSelectionTable(adsorptionModel, fractionalOrder, dictionary);
}
}

Foam::cfdDem::fractionalOrder::fractionalOrder(const dictionary& dict)
:
    k0_(dict.get<scalar>("k0")),
    Ea_(dict.get<scalar>("Ea")),
    n_(dict.get<scalar>("n")),
    a_(dict.get<scalar>("qeCoefficient")),
    b_(dict.get<scalar>("qeExponent")),
    dH_(dict.get<scalar>("heatOfAdsorption"))
{
    checkKeys
    (
        dict,
        {"model", "k0", "Ea", "n", "qeCoefficient", "qeExponent",
         "heatOfAdsorption"}
    );
    if (k0_ < 0 || n_ <= 0 || a_ < 0 || b_ < 0)
    {
        FatalIOErrorInFunction(dict)
            << "adsorption: need k0 >= 0, n > 0, qeCoefficient >= 0, "
            << "qeExponent >= 0" << exit(FatalIOError);
    }
}

Foam::scalar Foam::cfdDem::fractionalOrder::k(scalar Tp) const
{
    // R = 8.314462 J/mol/K (report: 8.3145)
    return k0_*std::exp(-Ea_/(constant::thermodynamic::RR*1e-3*Tp));
}

Foam::scalar Foam::cfdDem::fractionalOrder::qe(scalar Y) const
{
    return Y > 0 ? a_*std::pow(Y, b_) : 0;
}

Foam::scalar Foam::cfdDem::fractionalOrder::rate
(
    scalar q,
    scalar Tp,
    scalar Y
) const
{
    const scalar u = qe(Y) - q;
    return u > 0 ? k(Tp)*std::pow(u, n_) : 0;
}

Foam::scalar Foam::cfdDem::fractionalOrder::advance
(
    scalar q,
    scalar Tp,
    scalar Y,
    scalar dt
) const
{
    const scalar q_e = qe(Y);
    const scalar u0 = q_e - q;
    if (u0 <= 0 || dt <= 0) return q;
    const scalar kT = k(Tp);
    scalar u;
    if (mag(n_ - 1) < 1e-12)
    {
        u = u0*std::exp(-kT*dt);
    }
    else
    {
        // n < 1 reaches q_e in finite time: the base then drops to <= 0
        const scalar base = std::pow(u0, 1 - n_) + (n_ - 1)*kT*dt;
        u = (n_ < 1 && base <= 0) ? 0 : std::pow(base, -1/(n_ - 1));
    }
    return q_e - u;
}

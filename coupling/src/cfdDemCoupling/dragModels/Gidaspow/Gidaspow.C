#include "Gidaspow.H"
#include "mathematicalConstants.H"

Foam::scalar Foam::cfdDem::Gidaspow::ergunKbyV
(
    scalar eps,
    scalar slip,
    scalar d,
    scalar rho
) const
{
    // Ergun (1952), beta/(1-eps)
    return 150.0*(1.0 - eps)*muGas_/(eps*d*d) + 1.75*rho*slip/d;
}


Foam::scalar Foam::cfdDem::Gidaspow::wenYuKbyV
(
    scalar eps,
    scalar slip,
    scalar d,
    scalar rho
) const
{
    // Wen & Yu (1966), beta/(1-eps)
    const scalar Re = eps*rho*slip*d/muGas_;
    const scalar f = std::pow(eps, -2.65);
    if (Re < 1000.0)
    {
        return 18.0*muGas_*(1.0 + 0.15*std::pow(Re, 0.687))*f/(d*d);
    }
    return 0.75*0.44*eps*rho*slip*f/d;
}


Foam::scalar Foam::cfdDem::Gidaspow::K
(
    scalar eps,
    scalar slip,
    scalar d,
    label,
    scalar rho
) const
{
    using constant::mathematical::pi;
    eps = min(max(eps, epsMin), 1.0);
    const scalar phi = wenYuWeight(eps);
    scalar KbyV = 0;
    if (phi < 1)
    {
        KbyV += (1.0 - phi)*ergunKbyV(eps, slip, d, rho);
    }
    if (phi > 0)
    {
        KbyV += phi*wenYuKbyV(eps, slip, d, rho);
    }
    return KbyV*pi*d*d*d/6.0;
}

// ************************************************************************* //

#include "Gidaspow.H"
#include "addToRunTimeSelectionTable.H"
#include "mathematicalConstants.H"

namespace Foam
{
namespace cfdDem
{
    defineTypeNameAndDebug(Gidaspow, 0);
    addToRunTimeSelectionTable(dragModel, Gidaspow, dictionary);
}
}

Foam::cfdDem::Gidaspow::Gidaspow
(
    const dictionary& couplingDict,
    scalar rhoGas,
    scalar muGas
)
:
    dragModel(rhoGas, muGas)
{
    if (couplingDict.found(typeName + "Coeffs"))
    {
        FatalIOErrorInFunction(couplingDict)
            << "Gidaspow has no coefficients: remove " << typeName << "Coeffs"
            << exit(FatalIOError);
    }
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
    const scalar lo = epsMin;
    eps = min(max(eps, lo), 1.0);
    const scalar Vp = pi*d*d*d/6.0;
    scalar KbyV;
    if (eps < epsSwitch)
    {
        // Ergun (1952), beta/(1-eps)
        KbyV = 150.0*(1.0 - eps)*muGas_/(eps*d*d) + 1.75*rho*slip/d;
    }
    else
    {
        // Wen & Yu (1966), beta/(1-eps)
        const scalar Re = eps*rho*slip*d/muGas_;
        const scalar f = std::pow(eps, -2.65);
        if (Re < 1000.0)
        {
            KbyV = 18.0*muGas_*(1.0 + 0.15*std::pow(Re, 0.687))*f/(d*d);
        }
        else
        {
            KbyV = 0.75*0.44*eps*rho*slip*f/d;
        }
    }
    return KbyV*Vp;
}

// ************************************************************************* //

#include "Beetstra.H"
#include "addToRunTimeSelectionTable.H"
#include "mathematicalConstants.H"

#include <cmath>

namespace Foam
{
namespace cfdDem
{
    defineTypeNameAndDebug(Beetstra, 0);
    addToRunTimeSelectionTable(dragModel, Beetstra, dictionary);
}
}


Foam::cfdDem::Beetstra::Beetstra
(
    const dictionary& couplingDict,
    scalar rhoGas,
    scalar muGas
)
:
    dragModel(rhoGas, muGas)
{
    rejectCoeffs(couplingDict, typeName);
}


Foam::scalar Foam::cfdDem::Beetstra::F(scalar phi, scalar Re)
{
    const scalar eps = 1.0 - phi;
    const scalar eps2 = eps*eps;

    // Stokes part (van der Hoef et al. 2005)
    const scalar F0 = 10.0*phi/eps2 + eps2*(1.0 + 1.5*std::sqrt(phi));

    // Inertial part, numerator and denominator of the bracket times Re^s
    const scalar s = 0.5*(1.0 + 4.0*phi);
    const scalar ReS = std::pow(Re, s);
    const scalar F1 =
        0.413*Re/(24.0*eps2)
       *((1.0/eps + 3.0*phi*eps)*ReS + 8.4*std::pow(Re, s - 0.343))
       /(ReS + std::pow(10.0, 3.0*phi));

    return F0 + F1;
}


Foam::scalar Foam::cfdDem::Beetstra::K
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
    const scalar Re = eps*rho*slip*d/muGas_;
    return 3.0*pi*muGas_*d*eps*F(1.0 - eps, Re);
}

// ************************************************************************* //

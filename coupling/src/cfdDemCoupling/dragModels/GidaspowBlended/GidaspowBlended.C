#include "GidaspowBlended.H"
#include "addToRunTimeSelectionTable.H"
#include "mathematicalConstants.H"

namespace Foam
{
namespace cfdDem
{
    defineTypeNameAndDebug(GidaspowBlended, 0);
    addToRunTimeSelectionTable(dragModel, GidaspowBlended, dictionary);
}
}

Foam::cfdDem::GidaspowBlended::GidaspowBlended
(
    const dictionary& couplingDict,
    scalar rhoGas,
    scalar muGas
)
:
    Gidaspow(rhoGas, muGas)
{
    rejectCoeffs(couplingDict, typeName);
}


Foam::scalar Foam::cfdDem::GidaspowBlended::wenYuWeight(scalar eps) const
{
    using constant::mathematical::pi;
    return std::atan(blendSlope*(eps - epsSwitch))/pi + 0.5;
}

// ************************************************************************* //

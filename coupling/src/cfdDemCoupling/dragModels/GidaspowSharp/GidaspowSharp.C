#include "GidaspowSharp.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
namespace cfdDem
{
    defineTypeNameAndDebug(GidaspowSharp, 0);
    addToRunTimeSelectionTable(dragModel, GidaspowSharp, dictionary);
}
}

Foam::cfdDem::GidaspowSharp::GidaspowSharp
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

// ************************************************************************* //

#include "Gunn.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
namespace cfdDem
{
    defineTypeNameAndDebug(Gunn, 0);
    addToRunTimeSelectionTable(heatTransferModel, Gunn, dictionary);
}
}

Foam::cfdDem::Gunn::Gunn(const dictionary& thermalDict)
{
    if (thermalDict.found("GunnCoeffs"))
    {
        FatalIOErrorInFunction(thermalDict)
            << "the Gunn correlation has no coefficients: remove GunnCoeffs"
            << exit(FatalIOError);
    }
}

Foam::scalar Foam::cfdDem::Gunn::Nu(scalar eps, scalar Re, scalar Pr) const
{
    const scalar Re0 = max(Re, scalar(0));
    const scalar Pr13 = cbrt(Pr);
    return
        (7 - 10*eps + 5*eps*eps)*(1 + 0.7*pow(Re0, 0.2)*Pr13)
      + (1.33 - 2.4*eps + 1.2*eps*eps)*pow(Re0, 0.7)*Pr13;
}

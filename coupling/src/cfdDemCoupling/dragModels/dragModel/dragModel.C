#include "dragModel.H"

namespace Foam
{
namespace cfdDem
{
    defineTypeNameAndDebug(dragModel, 0);
    defineRunTimeSelectionTable(dragModel, dictionary);
}
}


void Foam::cfdDem::dragModel::rejectCoeffs
(
    const dictionary& couplingDict,
    const word& name
)
{
    if (couplingDict.found(name + "Coeffs"))
    {
        FatalIOErrorInFunction(couplingDict)
            << name << " has no coefficients: remove " << name << "Coeffs"
            << exit(FatalIOError);
    }
}


Foam::autoPtr<Foam::cfdDem::dragModel> Foam::cfdDem::dragModel::New
(
    const dictionary& couplingDict,
    scalar rhoGas,
    scalar muGas
)
{
    const word modelType(couplingDict.get<word>("dragModel"));
    Info<< "Selecting dragModel " << modelType << endl;

    auto cstrIter = dictionaryConstructorTablePtr_->cfind(modelType);
    if (!cstrIter.found())
    {
        FatalIOErrorInFunction(couplingDict)
            << "Unknown dragModel " << modelType << nl
            << "Valid models: " << dictionaryConstructorTablePtr_->sortedToc()
            << exit(FatalIOError);
    }
    return autoPtr<dragModel>(cstrIter()(couplingDict, rhoGas, muGas));
}

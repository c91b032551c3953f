#include "voidFractionModel.H"

namespace Foam
{
namespace cfdDem
{
    defineTypeNameAndDebug(voidFractionModel, 0);
    defineRunTimeSelectionTable(voidFractionModel, dictionary);
}
}

Foam::autoPtr<Foam::cfdDem::voidFractionModel>
Foam::cfdDem::voidFractionModel::New
(
    const dictionary& couplingDict,
    const boxCellLocator& locator
)
{
    const word modelType(couplingDict.get<word>("voidFractionModel"));
    Info<< "Selecting voidFractionModel " << modelType << endl;

    auto cstrIter = dictionaryConstructorTablePtr_->cfind(modelType);
    if (!cstrIter.found())
    {
        FatalIOErrorInFunction(couplingDict)
            << "Unknown voidFractionModel " << modelType << nl
            << "Valid models: " << dictionaryConstructorTablePtr_->sortedToc()
            << exit(FatalIOError);
    }
    return autoPtr<voidFractionModel>(cstrIter()(couplingDict, locator));
}

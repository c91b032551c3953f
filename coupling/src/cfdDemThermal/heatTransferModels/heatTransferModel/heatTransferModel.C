#include "heatTransferModel.H"
#include "error.H"

namespace Foam
{
namespace cfdDem
{
    defineTypeNameAndDebug(heatTransferModel, 0);
    defineRunTimeSelectionTable(heatTransferModel, dictionary);
}
}

Foam::autoPtr<Foam::cfdDem::heatTransferModel>
Foam::cfdDem::heatTransferModel::New(const dictionary& thermalDict)
{
    const word name(thermalDict.get<word>("heatTransferModel"));
    auto cstrIter = dictionaryConstructorTablePtr_->cfind(name);
    if (!cstrIter.found())
    {
        FatalIOErrorInFunction(thermalDict)
            << "unknown heatTransferModel " << name << nl
            << "Valid models: " << dictionaryConstructorTablePtr_->sortedToc()
            << exit(FatalIOError);
    }
    Info<< "Heat transfer model: " << name << endl;
    return cstrIter()(thermalDict);
}

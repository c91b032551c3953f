#include "adsorptionModel.H"
#include "error.H"

namespace Foam
{
namespace cfdDem
{
    defineTypeNameAndDebug(adsorptionModel, 0);
    defineRunTimeSelectionTable(adsorptionModel, dictionary);
}
}

Foam::autoPtr<Foam::cfdDem::adsorptionModel>
Foam::cfdDem::adsorptionModel::New(const dictionary& dict)
{
    const word name(dict.get<word>("model"));
    auto cstrIter = dictionaryConstructorTablePtr_->cfind(name);
    if (!cstrIter.found())
    {
        FatalIOErrorInFunction(dict)
            << "unknown adsorption model " << name << nl
            << "Valid models: " << dictionaryConstructorTablePtr_->sortedToc()
            << exit(FatalIOError);
    }
    Info<< "Adsorption model: " << name << endl;
    return cstrIter()(dict);
}

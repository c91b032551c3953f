#include "couplingMonitor.H"
#include "dictionaryKeys.H"
#include "Pair.H"

namespace Foam
{
namespace cfdDem
{
    defineTypeNameAndDebug(couplingMonitor, 0);
    defineRunTimeSelectionTable(couplingMonitor, dictionary);
}
}

// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::cfdDem::couplingMonitor::couplingMonitor
(
    const word& name,
    const dictionary& dict,
    const monitorContext& ctx
)
:
    name_(name),
    interval_(dict.get<scalar>("interval")),
    lastIndex_(0),
    file_(),
    ctx_(ctx)
{
    if (interval_ <= 0)
    {
        FatalIOErrorInFunction(dict)
            << "monitor " << name << ": interval must be > 0"
            << exit(FatalIOError);
    }
}


Foam::autoPtr<Foam::cfdDem::couplingMonitor>
Foam::cfdDem::couplingMonitor::New
(
    const word& name,
    const dictionary& dict,
    const monitorContext& ctx
)
{
    const word modelType(dict.get<word>("type"));
    auto cstrIter = dictionaryConstructorTablePtr_->cfind(modelType);
    if (!cstrIter.found())
    {
        FatalIOErrorInFunction(dict)
            << "Unknown monitor type " << modelType << " for " << name << nl
            << "Valid types: " << dictionaryConstructorTablePtr_->sortedToc()
            << exit(FatalIOError);
    }
    return autoPtr<couplingMonitor>(cstrIter()(name, dict, ctx));
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

Foam::wordList Foam::cfdDem::couplingMonitor::allowedKeys(const wordList& own)
{
    wordList keys{"type", "interval"};
    keys.append(own);
    return keys;
}


Foam::List<Foam::boundBox> Foam::cfdDem::couplingMonitor::readBoxes
(
    const dictionary& dict
)
{
    const List<Pair<point>> corners(dict.lookup("boxes"));
    List<boundBox> boxes(corners.size());
    forAll(corners, i)
    {
        boxes[i] = boundBox(corners[i].first(), corners[i].second());
        if (!boxes[i].valid())
        {
            FatalIOErrorInFunction(dict)
                << "box " << i << " has min > max: " << corners[i]
                << exit(FatalIOError);
        }
    }
    return boxes;
}


void Foam::cfdDem::couplingMonitor::start(scalar startTime)
{
    lastIndex_ = label(std::floor(startTime/interval_ + 1e-6));
    file_.reset
    (
        new csvFile(ctx_.caseDir/"monitors"/(name_ + ".csv"), columns(), startTime)
    );
}


void Foam::cfdDem::couplingMonitor::sample(scalar time)
{
    const label index = label(std::floor(time/interval_ + 1e-6));
    if (index <= lastIndex_) return;
    lastIndex_ = index;
    const scalarList v(values());
    file_->row(time, v);
}


Foam::cfdDem::couplingMonitors::couplingMonitors
(
    const dictionary& monitorsDict,
    const monitorContext& ctx
)
{
    const wordList names(monitorsDict.toc());
    setSize(names.size());
    forAll(names, i)
    {
        const dictionary* d = monitorsDict.findDict(names[i]);
        if (!d)
        {
            FatalIOErrorInFunction(monitorsDict)
                << "monitors: entry " << names[i] << " is not a dictionary"
                << exit(FatalIOError);
        }
        set(i, couplingMonitor::New(names[i], *d, ctx));
    }
}


void Foam::cfdDem::couplingMonitors::start(scalar startTime)
{
    for (couplingMonitor& m : *this) m.start(startTime);
}


void Foam::cfdDem::couplingMonitors::sample(scalar time)
{
    for (couplingMonitor& m : *this) m.sample(time);
}

// ************************************************************************* //

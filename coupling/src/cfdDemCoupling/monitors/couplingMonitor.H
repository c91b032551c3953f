/*---------------------------------------------------------------------------*\
Class
    Foam::cfdDem::couplingMonitor

Description
    Run-time selectable monitor of the coupled run (harness/RUN_FOLDER.md):
    every `interval` seconds of simulated time it reduces its values over
    all ranks and the master appends a row to monitors/<name>.csv.

    Types (monitorTypes.C): gasVolumeFraction, particleVelocity,
    particleTypeHeight, particleScalarMean. Each reads `type`, `interval`
    and its own keys; any other key is an error.

\*---------------------------------------------------------------------------*/

#ifndef cfdDem_couplingMonitor_H
#define cfdDem_couplingMonitor_H

#include "volFields.H"
#include "runTimeSelectionTables.H"
#include "autoPtr.H"
#include "PtrList.H"
#include "csvFile.H"
#include "boxCellLocator.H"
#include "liggghtsBridge.H"

namespace Foam
{
namespace cfdDem
{

//- What a monitor may look at
struct monitorContext
{
    const fvMesh& mesh;
    const volScalarField& eps;
    const liggghtsBridge& dem;
    fileName caseDir;
};


class couplingMonitor
{
    word name_;
    scalar interval_;
    label lastIndex_;
    autoPtr<csvFile> file_;

protected:

    const monitorContext& ctx_;

    //- Keys every monitor reads, plus the type's own
    static wordList allowedKeys(const wordList& own);

    //- Read a list of boxes ((min) (max))
    static List<boundBox> readBoxes(const dictionary& dict);

public:

    TypeName("couplingMonitor");

    declareRunTimeSelectionTable
    (
        autoPtr,
        couplingMonitor,
        dictionary,
        (const word& name, const dictionary& dict, const monitorContext& ctx),
        (name, dict, ctx)
    );

    couplingMonitor
    (
        const word& name,
        const dictionary& dict,
        const monitorContext& ctx
    );

    static autoPtr<couplingMonitor> New
    (
        const word& name,
        const dictionary& dict,
        const monitorContext& ctx
    );

    virtual ~couplingMonitor() = default;

    const word& name() const { return name_; }

    //- Column names after `time`
    virtual wordList columns() const = 0;

    //- Values (reduced over ranks, same on all)
    virtual scalarList values() const = 0;

    //- Open the CSV (truncating rows after startTime on resume)
    void start(scalar startTime);

    //- Sample if an interval boundary was crossed since the last sample
    void sample(scalar time);
};


//- All monitors of the couplingProperties `monitors` dictionary
class couplingMonitors
:
    public PtrList<couplingMonitor>
{
public:
    couplingMonitors(const dictionary& monitorsDict, const monitorContext& ctx);
    void start(scalar startTime);
    void sample(scalar time);
};


} // End namespace cfdDem
} // End namespace Foam

#endif

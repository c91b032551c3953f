/*---------------------------------------------------------------------------*\
Function
    Foam::cfdDem::writeCoupledTime

Description
    Crash-safe output of one coupled write time (both solvers), in this order:

      1. the LIGGGHTS restart dem/restart/<timeName>.restart, written to
         <file>.tmp and renamed (liggghtsBridge::writeRestart), so the final
         name only ever holds a complete file;
      2. the gas time folder (runTime.write(); processorN/<timeName> in
         parallel);
      3. on every rank, <time folder>/uniform/writeComplete, last.

    A kill at any point leaves either no new time, or a restart without a
    complete gas folder, or a gas folder without its marker: a time can be
    resumed exactly when the restart and the marker of every gas folder
    exist (harness/RUN_FOLDER.md, section Restart). The harness removes the
    others before it relaunches a run.

\*---------------------------------------------------------------------------*/

#ifndef cfdDem_coupledWrite_H
#define cfdDem_coupledWrite_H

#include "Time.H"

namespace Foam
{
namespace cfdDem
{

class liggghtsBridge;

//- LIGGGHTS restart of a write time, relative to the case folder
fileName restartFile(const word& timeName);

//- Name of the marker written last into <time>/uniform/
extern const word writeCompleteMarker;

//- Write the restart, then the gas fields, then the completion marker
void writeCoupledTime(Time& runTime, liggghtsBridge& dem);

} // End namespace cfdDem
} // End namespace Foam

#endif

// ************************************************************************* //

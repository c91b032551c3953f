/*---------------------------------------------------------------------------*\
Function
    Foam::cfdDem::writeCoupledTime

Description
    Crash-safe output of one coupled write time (both solvers), in this order:

      1. the LIGGGHTS restart dem/restart/<timeName>.restart, written to
         <file>.tmp and renamed (liggghtsBridge::writeRestart), so the final
         name only ever holds a complete file;
      2. the gas time folder (runTime.write(); processorN/<timeName> in
         parallel), with <time folder>/uniform/gasStepControl: the
         free-running gas step (gasStepControl) at full precision, which a
         resumed run starts from, so that it takes the uninterrupted run's
         gas steps (uniform/time holds the last step taken, shortened to land
         on this write time);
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

//- Name of the file in <time>/uniform/ with the free-running gas step
extern const word gasStepFile;

//- Write the restart, then the gas fields and the free-running gas step,
//  then the completion marker
void writeCoupledTime(Time& runTime, liggghtsBridge& dem, scalar freeDeltaT);

//- The free-running gas step to start from: that of the start time's
//  uniform/gasStepControl, else (a fresh start, or a time written before the
//  file existed) the start time's deltaT
scalar startFreeDeltaT(const Time& runTime);

} // End namespace cfdDem
} // End namespace Foam

#endif

// ************************************************************************* //

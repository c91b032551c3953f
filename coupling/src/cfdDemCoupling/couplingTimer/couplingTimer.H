/*---------------------------------------------------------------------------*\
Class
    Foam::cfdDem::couplingTimer

Description
    Wall-clock seconds per part of a coupled run (dem, gas, coupling, io)
    and the peak resident memory per rank (VmHWM of /proc/self/status),
    written as timing.json by the master at the end (harness/RUN_FOLDER.md).

    Usage: { auto s = timer.scope(couplingTimer::dem); lmp.run(n); }

\*---------------------------------------------------------------------------*/

#ifndef cfdDem_couplingTimer_H
#define cfdDem_couplingTimer_H

#include "fileName.H"
#include "FixedList.H"
#include <chrono>

namespace Foam
{
namespace cfdDem
{

class couplingTimer
{
public:

    enum section { dem = 0, gas, coupling, io, nSections };

    using clock = std::chrono::steady_clock;

    class scoped
    {
        couplingTimer& t_;
        section s_;
        clock::time_point start_;
    public:
        scoped(couplingTimer& t, section s)
        : t_(t), s_(s), start_(clock::now()) {}
        ~scoped()
        {
            t_.seconds_[s_] +=
                std::chrono::duration<double>(clock::now() - start_).count();
        }
    };

private:

    FixedList<double, nSections> seconds_;
    clock::time_point start_;

public:

    couplingTimer();

    scoped scope(section s) { return scoped(*this, s); }

    double seconds(section s) const { return seconds_[s]; }

    //- Peak resident set size of this process (MB), 0 if unknown
    static double peakRssMB();

    //- Gather and write the JSON (master); collective
    void write
    (
        const fileName& file,
        label nGasSteps,
        label nDemSteps,
        double startTime,
        double endTime
    ) const;
};


} // End namespace cfdDem
} // End namespace Foam

#endif

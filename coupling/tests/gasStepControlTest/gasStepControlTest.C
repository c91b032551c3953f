/*---------------------------------------------------------------------------*\
Application
    gasStepControlTest

Description
    Unit test of cfdDem::gasStepControl (tests/test_gas_step_control.py).
    Constructs one controller from -dtDem and -dtStart, as the solvers do,
    then reads commands from standard input, one per line, and answers each
    with one line (17 significant digits):

        step <adjust 0|1> <CoRate> <maxCo> <maxDeltaT> <fixedDeltaT> <t> [targets]
          -> N <n DEM steps> <CoNum> <free-running step after the call>
        demSteps <dtWanted> <dtDem> <t> [targets]
          -> D <n DEM steps>

    `step` calls nextSteps on the one controller, so a sequence of lines is
    a sequence of gas steps (the caller advances t). Needs no case.

Usage
    printf 'step 1 0 0.5 1e-3 0 0 1e-2\n' | gasStepControlTest -dtDem 1e-5 -dtStart 1e-4

\*---------------------------------------------------------------------------*/

#include "argList.H"
#include "IOstreams.H"
#include "gasStepControl.H"

#include <functional>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

using namespace Foam;

namespace
{

// nextSteps and demSteps take the targets as an initializer_list: the
// test passes up to two (the solvers pass endTime and the next write time)
label withTargets
(
    const std::vector<scalar>& targets,
    const std::function<label(std::initializer_list<scalar>)>& call
)
{
    switch (targets.size())
    {
        case 0: return call({});
        case 1: return call({targets[0]});
        case 2: return call({targets[0], targets[1]});
        default:
            FatalErrorInFunction
                << "at most 2 targets, got " << label(targets.size())
                << exit(FatalError);
    }
    return -1;
}

} // End anonymous namespace


int main(int argc, char *argv[])
{
    argList::addNote("Answer gasStepControl queries read from stdin");
    argList::noParallel();
    argList::noBanner();
    argList::addOption("dtDem", "value", "DEM time step (s)");
    argList::addOption("dtStart", "value", "start value of the gas step (s)");

    argList args(argc, argv);
    for (const word opt : {"dtDem", "dtStart"})
    {
        if (!args.found(opt))
        {
            FatalErrorInFunction << "missing -" << opt << exit(FatalError);
        }
    }

    cfdDem::gasStepControl control
    (
        args.get<scalar>("dtDem"), args.get<scalar>("dtStart")
    );

    Sout.precision(17);
    std::string line;
    while (std::getline(std::cin, line))
    {
        std::istringstream in(line);
        std::string command;
        if (!(in >> command)) continue;

        std::vector<scalar> numbers;
        scalar value;
        while (in >> value) numbers.push_back(value);

        if (command == "step" && numbers.size() >= 6)
        {
            const bool adjust = numbers[0] != 0;
            const std::vector<scalar> targets(numbers.begin() + 6, numbers.end());
            const label n = withTargets
            (
                targets,
                [&](std::initializer_list<scalar> tl)
                {
                    return control.nextSteps
                    (
                        adjust, numbers[1], numbers[2], numbers[3],
                        numbers[4], numbers[5], tl
                    );
                }
            );
            Sout<< "N " << n << ' ' << control.CoNum() << ' '
                << control.freeDeltaT() << nl;
        }
        else if (command == "demSteps" && numbers.size() >= 3)
        {
            const std::vector<scalar> targets(numbers.begin() + 3, numbers.end());
            const label n = withTargets
            (
                targets,
                [&](std::initializer_list<scalar> tl)
                {
                    return cfdDem::gasStepControl::demSteps
                    (
                        numbers[0], numbers[1], numbers[2], tl
                    );
                }
            );
            Sout<< "D " << n << nl;
        }
        else
        {
            FatalErrorInFunction
                << "cannot read the command line '" << line.c_str() << "'"
                << exit(FatalError);
        }
    }
    Sout<< flush;
    return 0;
}

// ************************************************************************* //

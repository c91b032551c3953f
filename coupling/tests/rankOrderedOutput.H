/*---------------------------------------------------------------------------*\
Description
    Print every rank's lines on the master, in rank order, so that a test
    program's output parses the same on 1 and N ranks (mpirun interleaves
    lines written by several ranks at once). Shared by the C++ unit tests.
\*---------------------------------------------------------------------------*/

#ifndef rankOrderedOutput_H
#define rankOrderedOutput_H

#include "Pstream.H"
#include "List.H"
#include "string.H"

#include <iostream>

namespace Foam
{

inline void printInRankOrder(const string& myLines)
{
    List<string> lines(Pstream::nProcs());
    lines[Pstream::myProcNo()] = myLines;
    Pstream::gatherList(lines);
    if (Pstream::master())
    {
        for (const string& rankLines : lines)
        {
            std::cout<< rankLines;
        }
        std::cout<< std::flush;
    }
}

} // End namespace Foam

#endif

// ************************************************************************* //

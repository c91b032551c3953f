/*---------------------------------------------------------------------------*\
Class
    Foam::cfdDem::csvFile

Description
    A monitor CSV (harness/RUN_FOLDER.md): one header line, one row per
    sample, time first, `nan` for a missing value. Written by the master
    rank only. When a run resumes from startTime > 0 the existing file is
    kept up to and including startTime and appended to, so no sample time
    is ever written twice; a fresh run (startTime 0) starts a new file.

\*---------------------------------------------------------------------------*/

#ifndef cfdDem_csvFile_H
#define cfdDem_csvFile_H

#include "fileName.H"
#include "wordList.H"
#include "scalarList.H"
#include "Pstream.H"
#include "OSspecific.H"

#include <fstream>
#include <sstream>
#include <iomanip>
#include <string>
#include <vector>
#include <cmath>

namespace Foam
{
namespace cfdDem
{

class csvFile
{
    fileName path_;
    std::ofstream os_;

public:

    csvFile(const fileName& path, const wordList& columns, scalar startTime)
    :
        path_(path)
    {
        if (!Pstream::master()) return;
        mkDir(path.path());

        std::vector<std::string> kept;
        std::string header;
        {
            std::ostringstream h;
            h << "time";
            for (const word& c : columns) h << ',' << c;
            header = h.str();
        }
        if (startTime > 0 && isFile(path))
        {
            std::ifstream in(path.c_str());
            std::string line;
            std::getline(in, line);
            if (line != header)
            {
                FatalErrorInFunction
                    << "cannot resume " << path << ": its header" << nl
                    << "    " << line.c_str() << nl << "differs from" << nl
                    << "    " << header.c_str() << exit(FatalError);
            }
            const double tol = 1e-9*std::max(1.0, double(startTime));
            while (std::getline(in, line))
            {
                if (line.empty()) continue;
                const double t = std::stod(line.substr(0, line.find(',')));
                if (t <= startTime + tol) kept.push_back(line);
            }
        }
        os_.open(path.c_str(), std::ios::out | std::ios::trunc);
        os_ << header << '\n';
        for (const std::string& l : kept) os_ << l << '\n';
        os_.flush();
        if (!os_)
        {
            FatalErrorInFunction << "cannot write " << path << exit(FatalError);
        }
    }

    //- Append one row (master only writes); non-finite values are `nan`
    void row(scalar time, const UList<scalar>& values)
    {
        if (!Pstream::master()) return;
        os_ << std::setprecision(15) << time;
        for (const scalar v : values)
        {
            os_ << ',';
            if (std::isfinite(v)) os_ << std::setprecision(15) << v;
            else os_ << "nan";
        }
        os_ << '\n';
        os_.flush();
    }
};


} // End namespace cfdDem
} // End namespace Foam

#endif

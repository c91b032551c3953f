#include "couplingTimer.H"
#include "Pstream.H"
#include "PstreamReduceOps.H"
#include "scalarList.H"
#include "OSspecific.H"

#include <fstream>
#include <sstream>
#include <string>
#include <iomanip>

Foam::cfdDem::couplingTimer::couplingTimer()
:
    seconds_(0.0),
    start_(clock::now())
{}


double Foam::cfdDem::couplingTimer::peakRssMB()
{
    std::ifstream in("/proc/self/status");
    std::string line;
    while (std::getline(in, line))
    {
        if (line.rfind("VmHWM:", 0) == 0)
        {
            std::istringstream is(line.substr(6));
            double kB = 0;
            is >> kB;
            return kB/1024.0;
        }
    }
    return 0;
}


void Foam::cfdDem::couplingTimer::write
(
    const fileName& file,
    label nGasSteps,
    label nDemSteps,
    double startTime,
    double endTime
) const
{
    const double wall =
        std::chrono::duration<double>(clock::now() - start_).count();

    // One row per rank: wall, dem, gas, coupling, io, rss
    List<scalarList> rows(Pstream::nProcs());
    rows[Pstream::myProcNo()] = scalarList
    {
        wall, seconds_[dem], seconds_[gas], seconds_[coupling], seconds_[io],
        peakRssMB()
    };
    Pstream::gatherList(rows);
    if (!Pstream::master()) return;

    auto maxCol = [&](int c)
    {
        double m = 0;
        for (const scalarList& r : rows) m = std::max(m, double(r[c]));
        return m;
    };
    auto col = [&](int c)
    {
        std::ostringstream os;
        os << '[';
        forAll(rows, i) os << (i ? ", " : "") << rows[i][c];
        os << ']';
        return os.str();
    };

    std::ofstream os(file.c_str());
    os  << std::setprecision(8)
        << "{\n"
        << "  \"schema\": 1,\n"
        << "  \"np\": " << Pstream::nProcs() << ",\n"
        << "  \"start_time\": " << startTime << ",\n"
        << "  \"end_time\": " << endTime << ",\n"
        << "  \"n_gas_steps\": " << nGasSteps << ",\n"
        << "  \"n_dem_steps\": " << nDemSteps << ",\n"
        << "  \"wall_time_s\": " << maxCol(0) << ",\n"
        << "  \"dem_s\": " << maxCol(1) << ",\n"
        << "  \"gas_s\": " << maxCol(2) << ",\n"
        << "  \"coupling_s\": " << maxCol(3) << ",\n"
        << "  \"io_s\": " << maxCol(4) << ",\n"
        << "  \"per_rank\": {\"wall_time_s\": " << col(0) << ", \"dem_s\": " << col(1)
        << ", \"gas_s\": " << col(2) << ", \"coupling_s\": " << col(3)
        << ", \"io_s\": " << col(4) << "},\n"
        << "  \"peak_rss_mb\": " << col(5) << "\n"
        << "}\n";
}

// ************************************************************************* //

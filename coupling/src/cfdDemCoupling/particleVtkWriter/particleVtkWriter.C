#include "particleVtkWriter.H"
#include "Pstream.H"
#include "scalarList.H"
#include "OSspecific.H"

#include <fstream>
#include <iomanip>
#include <sstream>
#include <functional>

void Foam::cfdDem::particleVtkWriter::write
(
    const liggghtsBridge& dem,
    label index,
    scalar t
) const
{
    // Per rank: 9 values per particle (x y z vx vy vz r id type)
    List<scalarList> data(Pstream::nProcs());
    scalarList& mine = data[Pstream::myProcNo()];
    mine.setSize(9*dem.nLocal());
    const double* const* x = dem.x();
    const double* const* v = dem.v();
    for (label p = 0; p < dem.nLocal(); ++p)
    {
        scalar* row = &mine[9*p];
        for (int d = 0; d < 3; ++d) { row[d] = x[p][d]; row[3 + d] = v[p][d]; }
        row[6] = dem.radius()[p];
        row[7] = dem.id()[p];
        row[8] = dem.type()[p];
    }
    Pstream::gatherList(data);
    if (!Pstream::master()) return;

    label n = 0;
    for (const scalarList& d : data) n += d.size()/9;

    mkDir(dir_);
    std::ostringstream name;
    name << "particles_" << std::setw(6) << std::setfill('0') << index << ".vtk";
    std::ofstream os((dir_/name.str()).c_str());
    os  << "# vtk DataFile Version 3.0\n"
        << "cfdDemFoam particles t = " << std::setprecision(10) << t << "\n"
        << "ASCII\nDATASET POLYDATA\n"
        << "POINTS " << n << " double\n" << std::setprecision(10);
    auto each = [&](const std::function<void(const scalar*)>& f)
    {
        for (const scalarList& d : data)
            for (label i = 0; i < d.size(); i += 9) f(&d[i]);
    };
    each([&](const scalar* r) { os << r[0] << ' ' << r[1] << ' ' << r[2] << '\n'; });
    os  << "VERTICES " << n << ' ' << 2*n << '\n';
    for (label i = 0; i < n; ++i) os << "1 " << i << '\n';
    os  << "POINT_DATA " << n << '\n'
        << "SCALARS id int 1\nLOOKUP_TABLE default\n";
    each([&](const scalar* r) { os << label(r[7]) << '\n'; });
    os  << "SCALARS type int 1\nLOOKUP_TABLE default\n";
    each([&](const scalar* r) { os << label(r[8]) << '\n'; });
    os  << "SCALARS radius double 1\nLOOKUP_TABLE default\n";
    each([&](const scalar* r) { os << r[6] << '\n'; });
    os  << "VECTORS velocity double\n";
    each([&](const scalar* r) { os << r[3] << ' ' << r[4] << ' ' << r[5] << '\n'; });
}

// ************************************************************************* //

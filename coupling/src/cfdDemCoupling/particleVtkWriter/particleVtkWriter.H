/*---------------------------------------------------------------------------*\
Class
    Foam::cfdDem::particleVtkWriter

Description
    Writes the particles as a legacy VTK polydata file (ParaView opens it;
    a series dem/particles_*.vtk loads as a time series), with id, type,
    radius and velocity. Collective: the owned particles are gathered to the
    master only at these coarse dump times.

\*---------------------------------------------------------------------------*/

#ifndef cfdDem_particleVtkWriter_H
#define cfdDem_particleVtkWriter_H

#include "liggghtsBridge.H"

namespace Foam
{
namespace cfdDem
{

class particleVtkWriter
{
    fileName dir_;

public:

    explicit particleVtkWriter(const fileName& dir) : dir_(dir) {}

    //- Write dem/particles_<index>.vtk for simulated time t; collective
    void write(const liggghtsBridge& dem, label index, scalar t) const;
};

} // End namespace cfdDem
} // End namespace Foam

#endif

/*---------------------------------------------------------------------------*\
Class
    Foam::cfdDem::boxCellLocator

Description
    Point-to-cell lookup for a uniform box mesh (blockMesh, one block, cells
    of equal size dx, dy, dz). A point maps to the global cell (i, j, k) by
    division; points outside the box are clamped to the nearest inside cell
    (which, for a box, is the cell whose index range holds the clamped
    point). The global cell is then looked up among this rank's cells, so the
    same mapping works serial and decomposed.

    The constructor checks that every cell centre sits at its (i, j, k)
    position and fails otherwise: other meshes need another locator.

\*---------------------------------------------------------------------------*/

#ifndef cfdDem_boxCellLocator_H
#define cfdDem_boxCellLocator_H

#include "fvMesh.H"
#include "boundBox.H"
#include "labelVector.H"

namespace Foam
{
namespace cfdDem
{

class boxCellLocator
{
    // Private data

        //- Global mesh bounds
        boundBox bounds_;

        //- Global cell counts per direction
        labelVector n_;

        //- Cell size per direction
        vector delta_;

        //- Global cell index (i + nx (j + ny k)) -> local cell, -1 elsewhere
        labelList globalToLocal_;


public:

    // Constructors

        explicit boxCellLocator(const fvMesh& mesh);


    // Member functions

        const boundBox& bounds() const { return bounds_; }
        const labelVector& nCells() const { return n_; }
        const vector& delta() const { return delta_; }

        //- Global index of the cell holding p (clamped into the box)
        inline label globalCell(const point& p) const
        {
            label ijk[3];
            for (direction d = 0; d < 3; ++d)
            {
                const scalar s = (p[d] - bounds_.min()[d])/delta_[d];
                label i = label(std::floor(s));
                i = (i < 0 ? 0 : (i >= n_[d] ? n_[d] - 1 : i));
                ijk[d] = i;
            }
            return ijk[0] + n_.x()*(ijk[1] + n_.y()*ijk[2]);
        }

        //- Local cell holding p (clamped into the box), -1 if not on this rank
        inline label localCell(const point& p) const
        {
            return globalToLocal_[globalCell(p)];
        }
};


} // End namespace cfdDem
} // End namespace Foam

#endif

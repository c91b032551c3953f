/*---------------------------------------------------------------------------*\
Class
    Foam::cfdDem::particleCellWeights

Description
    The sparse particle-cell share matrix w_pc of one coupling step, for all
    particles this rank sees (owned and ghost) and this rank's cells, in
    compressed rows. Deposition (particle -> cells) and interpolation
    (cells -> particle) use the same matrix, which is what makes the
    exchange conservative:
        deposit:      q_c  = sum_p w_pc q_p
        interpolate:  f_p  = sum_c w_pc f_c       (partial on each rank)

\*---------------------------------------------------------------------------*/

#ifndef cfdDem_particleCellWeights_H
#define cfdDem_particleCellWeights_H

#include "voidFractionModel.H"
#include "liggghtsBridge.H"

namespace Foam
{
namespace cfdDem
{

class particleCellWeights
{
    labelList offsets_;
    DynamicList<label> cells_;
    DynamicList<scalar> shares_;

public:

    particleCellWeights() = default;

    //- Rebuild for the bridge's current particles (owned + ghost)
    void build(const liggghtsBridge& dem, const voidFractionModel& model)
    {
        const label n = dem.nAll();
        offsets_.setSize(n + 1);
        cells_.clear();
        shares_.clear();
        const double* const* x = dem.x();
        const double* r = dem.radius();
        for (label p = 0; p < n; ++p)
        {
            offsets_[p] = cells_.size();
            model.weights(point(x[p][0], x[p][1], x[p][2]), r[p], cells_, shares_);
        }
        offsets_[n] = cells_.size();
    }

    label nParticles() const { return offsets_.size() - 1; }
    label begin(label p) const { return offsets_[p]; }
    label end(label p) const { return offsets_[p + 1]; }
    label cell(label k) const { return cells_[k]; }
    scalar share(label k) const { return shares_[k]; }

    //- cellValues[c] += sum_p w_pc q_p
    template<class Type, class GetValue>
    void deposit(Field<Type>& cellValues, const GetValue& q) const
    {
        for (label p = 0; p < nParticles(); ++p)
        {
            const Type qp = q(p);
            for (label k = begin(p); k < end(p); ++k)
            {
                cellValues[cells_[k]] += shares_[k]*qp;
            }
        }
    }
};


} // End namespace cfdDem
} // End namespace Foam

#endif

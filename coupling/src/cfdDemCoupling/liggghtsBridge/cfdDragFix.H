/*---------------------------------------------------------------------------*\
Class
    Foam::cfdDem::cfdDragFix

Description
    LIGGGHTS post-force fix that adds the fluid force
        F = K (ug - v) + fo
    to every owned atom of its group at every DEM substep, reading the seven
    coefficients (K, ug, fo) of each atom from the per-atom vector fix
    `cfdForce` (property/atom) that the bridge fills after each gas step.

    It does in compiled code what
        fix addforce v_cfdFx v_cfdFy v_cfdFz
    with atom-style variables over f_cfdForce did, with the same operations
    in the same order (the forces are bitwise the same). Measured on the
    Muller bed (9240 atoms, 1 rank): the variable parse-tree evaluation
    (Variable::eval_tree) took 36 % of the DEM CPU time, nearly as much as
    the pair forces (43 %); this loop takes about 1.3 % (perf, cpu-clock
    samples of a coupled run).

    LIGGGHTS 3.8 has no plugin mechanism for fix styles, so the bridge
    creates a placeholder `fix ... addforce 0 0 0` under the wanted id and
    swaps in an instance of this class (see liggghtsBridge.C); the fix is
    not written to restart files (nothing to store: the bridge refills
    cfdForce before the next DEM steps).

    It also sums the fluid impulse it gives its owned atoms, sum over
    substeps of F_i dt_DEM (this rank's part), for the conservation log: the
    bridge zeroes the sum before each `run`. The force of the setup
    evaluation (run setup, no time step) is not counted. Velocity Verlet
    gives an atom dt/2 (F_k + F_k+1) per step, so the sum differs from the
    impulse integrated by LIGGGHTS by dt/2 (F_0 - F_N) per run, which cancels
    from one run to the next except at the ends of a simulation.

    Header-only: used by liggghtsBridge.C alone.

\*---------------------------------------------------------------------------*/

#ifndef cfdDem_cfdDragFix_H
#define cfdDem_cfdDragFix_H

#include "fix.h"
#include "atom.h"
#include "modify.h"
#include "error.h"
#include "update.h"

namespace Foam
{
namespace cfdDem
{

class cfdDragFix
:
    public LAMMPS_NS::Fix
{
    //- The per-atom coefficient fix (7 columns: K, ug, fo)
    LAMMPS_NS::Fix* coeffs_;

    //- Id of the coefficient fix
    std::string coeffsId_;

    //- Sum over substeps and owned atoms of F dt since the last reset (N s)
    double impulse_[3];

    //- Add F = K (ug - v) + fo to the owned atoms; with dt > 0 also add
    //  F dt to the impulse sum
    void addFluidForce(const double dt)
    {
        double** f = atom->f;
        double** v = atom->v;
        const int* mask = atom->mask;
        const int nlocal = atom->nlocal;
        // array_atom moves when the per-atom arrays grow: read it each call
        double** c = coeffs_->array_atom;

        double sum[3] = {0, 0, 0};
        for (int i = 0; i < nlocal; ++i)
        {
            if (mask[i] & groupbit)
            {
                const double* r = c[i];
                const double fx = r[0]*(r[1] - v[i][0]) + r[4];
                const double fy = r[0]*(r[2] - v[i][1]) + r[5];
                const double fz = r[0]*(r[3] - v[i][2]) + r[6];
                f[i][0] += fx;
                f[i][1] += fy;
                f[i][2] += fz;
                sum[0] += fx;
                sum[1] += fy;
                sum[2] += fz;
            }
        }
        for (int k = 0; k < 3; ++k) impulse_[k] += dt*sum[k];
    }


public:

    //- Construct from LAMMPS-style arguments {id, group, style} and the id
    //  of the coefficient fix
    cfdDragFix(LAMMPS_NS::LAMMPS* lmp, char** arg, const std::string& coeffsId)
    :
        LAMMPS_NS::Fix(lmp, 3, arg),
        coeffs_(nullptr),
        coeffsId_(coeffsId),
        impulse_{0, 0, 0}
    {}

    int setmask() override
    {
        return LAMMPS_NS::FixConst::POST_FORCE;
    }

    //- Look the coefficient fix up again at each run setup (cheap, and
    //  safe should the script have replaced it)
    void init() override
    {
        const int i = modify->find_fix(coeffsId_.c_str());
        if (i < 0 || modify->fix[i]->size_peratom_cols != 7)
        {
            error->all
            (
                FLERR,
                "cfdDrag: per-atom vector fix with 7 values missing"
            );
        }
        coeffs_ = modify->fix[i];
    }

    //- As fix addforce: include the force in the setup force evaluation
    //  (not a time step: no impulse)
    void setup(int) override
    {
        addFluidForce(0);
    }

    void post_force(int) override
    {
        addFluidForce(update->dt);
    }

    //- This rank's fluid impulse on its owned atoms since the last reset
    const double* impulse() const
    {
        return impulse_;
    }

    void resetImpulse()
    {
        impulse_[0] = impulse_[1] = impulse_[2] = 0;
    }
};


} // End namespace cfdDem
} // End namespace Foam

#endif

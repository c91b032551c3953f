/*---------------------------------------------------------------------------*\
Class
    Foam::cfdDem::liggghtsBridge

Description
    The one LIGGGHTS instance of a run, on the same MPI ranks as OpenFOAM.

    It runs the case's LIGGGHTS script with -var px py pz (the processor grid
    shared with decomposeParDict) and -var restart (none or a restart file),
    then adds the coupling fixes:

      cfdForce  per-atom vector (K, ug_x, ug_y, ug_z, fo_x, fo_y, fo_z):
                the fluid force on a particle is
                    F = K (ug - v) + fo
                and is re-evaluated by the compiled fix cfdDrag
                (cfdDragFix.H) at every DEM substep, i.e. the drag is
                implicit in the particle's current velocity inside the
                substeps;
      cfdK      per-atom scalar, forward-communicated to ghosts (owner K to
                the ranks whose cells a particle overlaps);
      cfdAccum  per-atom vector of 7, reverse-communicated (ghost partial
                sums of cell-to-particle interpolation added to the owner).

    Particle state is read directly from LIGGGHTS' per-atom arrays (owned
    atoms first, then ghosts): no copy, no gather.

\*---------------------------------------------------------------------------*/

#ifndef cfdDem_liggghtsBridge_H
#define cfdDem_liggghtsBridge_H

#include "fileName.H"
#include "vector.H"
#include "boundBox.H"
#include "labelVector.H"

#include <vector>

namespace LAMMPS_NS
{
    class LAMMPS;
    class Fix;
}

namespace Foam
{
namespace cfdDem
{

class cfdDragFix;

class liggghtsBridge
{
    // Private data

        LAMMPS_NS::LAMMPS* lmp_;

        //- MPI was initialised here (serial OpenFOAM run), finalise at end
        bool ownsMpi_;

        LAMMPS_NS::Fix* forceFix_;
        LAMMPS_NS::Fix* kFix_;
        LAMMPS_NS::Fix* accumFix_;
        cfdDragFix* dragFix_;

        //- Next `run` needs LIGGGHTS' setup (after write_restart)
        bool needSetup_;

        //- DEM steps run so far by this process
        label nStepsRun_;

        scalar timeStep_;

        //- After a restart: cfdForce rows (7 per owned atom) of the restart
        //  file, put back before the first run; empty otherwise
        std::vector<double> restoredForce_;


    // Private Member Functions

        //- Add the fix cfdDrag (cfdDragFix) to LIGGGHTS
        void installDragFix();


public:

    //- Number of values in the reverse-communicated accumulator
    static constexpr int nAccum = 7;


    // Constructors

        //- Start LIGGGHTS in caseDir with the given script and variables
        liggghtsBridge
        (
            const fileName& caseDir,
            const fileName& script,
            const labelVector& procGrid,
            const fileName& restartFile
        );

        liggghtsBridge(const liggghtsBridge&) = delete;
        void operator=(const liggghtsBridge&) = delete;


    //- Destructor
    ~liggghtsBridge();


    // Member functions

        // Particle state (owned atoms 0..nLocal-1, then ghosts)

            label nLocal() const;
            label nGhost() const;
            label nAll() const { return nLocal() + nGhost(); }
            label nTypes() const;

            const double* const* x() const;
            const double* const* v() const;
            const double* radius() const;
            const int* type() const;
            const int* id() const;

            //- Global particle count
            double nGlobal() const;

            //- DEM time step of the script (s)
            scalar timeStep() const { return timeStep_; }

            //- This rank's LIGGGHTS sub-box
            boundBox subBox() const;

            //- Per-atom scalar property/atom by name, nullptr if none
            const double* scalarProperty(const word& name) const;

        // Generic per-atom fields (thermal/reacting coupling)

            //- Writable per-atom scalar property/atom by name, nullptr if none
            double* scalarPropertyRef(const word& name);

            //- Per-atom vector property/atom by name, nullptr if none
            double** vectorProperty(const word& name);

            //- Send owned values of a property/atom fix (created with
            //  comm_ghost yes) to their ghost copies
            void forwardCommProperty(const word& name);

            //- Per-atom mass and density (owned + ghost; writable)
            double* rmass();
            double* density();

        // Coupling data

            //- Refresh ghost positions and velocities from their owners
            void updateGhosts();

            //- Per-atom drag coefficient (owned + ghost slots)
            double* K();

            //- Send owned K to the ghost copies on other ranks
            void sendKToGhosts();

            //- Accumulator rows (owned + ghost), nAccum values each
            double** accum();

            //- Add ghost accumulator rows to their owners
            void sumAccumToOwners();

            //- Set the force of owned atom i: F = K (ug - v) + fo
            void setForce
            (
                label i,
                scalar K,
                const vector& ug,
                const vector& fo
            );

        // Stepping and output

            //- Run n DEM steps
            void run(label n);

            //- This rank's fluid impulse on its owned atoms over the DEM
            //  steps of the last `run`: sum over substeps of F dt_DEM (N s),
            //  F re-evaluated at every substep (cfdDragFix)
            vector fluidImpulse() const;

            label nStepsRun() const { return nStepsRun_; }

            //- Write a LIGGGHTS restart file (path relative to case): to
            //  <file>.tmp, fsync, rename; returns on all ranks once renamed
            void writeRestart(const fileName& file);

            //- Execute one LIGGGHTS command
            void command(const std::string& cmd);
};


} // End namespace cfdDem
} // End namespace Foam

#endif

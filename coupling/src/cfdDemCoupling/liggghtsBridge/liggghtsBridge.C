#include "liggghtsBridge.H"
#include "error.H"
#include "Pstream.H"
#include "OSspecific.H"

#include <mpi.h>
#include <fenv.h>
#include <unistd.h>
#include <fcntl.h>
#include <cstdio>
#include <string>
#include <vector>
#include <algorithm>
#include <sstream>
#include <iomanip>

#include "lammps.h"
#include "input.h"
#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "modify.h"
#include "fix.h"
#include "update.h"
#include "library.h"

#include "cfdDragFix.H"

namespace
{
    //- OpenFOAM traps floating-point exceptions (FOAM_SIGFPE); LIGGGHTS'
    //  contact code relies on IEEE semantics (e.g. 0/0 masked later), so the
    //  traps are off while LIGGGHTS runs and restored afterwards.
    class fpeTrapsOff
    {
        int saved_;
    public:
        fpeTrapsOff() : saved_(fegetexcept()) { fedisableexcept(FE_ALL_EXCEPT); }
        ~fpeTrapsOff()
        {
            feclearexcept(FE_ALL_EXCEPT);
            feenableexcept(saved_);
        }
    };
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::cfdDem::liggghtsBridge::liggghtsBridge
(
    const fileName& caseDir,
    const fileName& script,
    const labelVector& procGrid,
    const fileName& restartFile
)
:
    lmp_(nullptr),
    ownsMpi_(false),
    forceFix_(nullptr),
    kFix_(nullptr),
    accumFix_(nullptr),
    dragFix_(nullptr),
    needSetup_(true),
    nStepsRun_(0),
    timeStep_(0)
{
    // Without -parallel OpenFOAM leaves MPI alone, but LIGGGHTS needs it.
    int mpiInitialised = 0;
    MPI_Initialized(&mpiInitialised);
    if (!mpiInitialised)
    {
        MPI_Init(nullptr, nullptr);
        ownsMpi_ = true;
    }

    // LIGGGHTS opens the script's files (read_data, restart) relative to the
    // working directory: work in the case folder.
    if (::chdir(caseDir.c_str()) != 0)
    {
        FatalErrorInFunction
            << "cannot change to case folder " << caseDir << exit(FatalError);
    }
    if (!isFile(script))
    {
        FatalErrorInFunction
            << "LIGGGHTS script not found: " << caseDir/script
            << exit(FatalError);
    }

    std::vector<std::string> args
    {
        "liggghts", "-log", "log.liggghts", "-screen", "none",
        "-var", "px", std::to_string(procGrid.x()),
        "-var", "py", std::to_string(procGrid.y()),
        "-var", "pz", std::to_string(procGrid.z()),
        "-var", "restart", restartFile,
        // LIGGGHTS 3.8's `if` cannot compare strings: a numeric flag too
        "-var", "restarted", (restartFile == "none" ? "0" : "1")
    };
    std::vector<char*> argv;
    for (std::string& s : args)
    {
        argv.push_back(&s[0]);
    }
    {
        fpeTrapsOff guard;
        lmp_ = new LAMMPS_NS::LAMMPS(int(argv.size()), argv.data(), MPI_COMM_WORLD);
        lmp_->input->file(script.c_str());
    }

    if (lmp_->atom->radius == nullptr || lmp_->atom->rmass == nullptr)
    {
        FatalErrorInFunction
            << "the LIGGGHTS script must use atom_style granular"
            << exit(FatalError);
    }
    timeStep_ = lmp_->update->dt;

    // Coupling fixes (see class description). The force is evaluated every
    // DEM substep from the current particle velocity.
    // cfdForce is stored in restart files (see restoredForce_)
    command("fix cfdForce all property/atom cfdForce vector yes no no 0 0 0 0 0 0 0");
    command("fix cfdK all property/atom cfdK scalar no yes no 0");
    command("fix cfdAccum all property/atom cfdAccum vector no no yes 0 0 0 0 0 0 0");
    installDragFix();

    auto findFix = [this](const char* id)
    {
        const int i = lmp_->modify->find_fix(id);
        if (i < 0)
        {
            FatalErrorInFunction << "LIGGGHTS fix " << id << " missing"
                << exit(FatalError);
        }
        return lmp_->modify->fix[i];
    };
    forceFix_ = findFix("cfdForce");
    kFix_ = findFix("cfdK");
    accumFix_ = findFix("cfdAccum");

    // Set up neighbour lists and ghosts without moving anything.
    command("run 0 post no");
    needSetup_ = false;

    // After a restart, keep the forces the restart file brought back (every
    // K > 0: the file was written by a coupled run) for the first DEM steps.
    if (restartFile != "none")
    {
        const label n = nLocal();
        bool stored = true;
        for (label i = 0; i < n; ++i)
        {
            stored = stored && forceFix_->array_atom[i][0] > 0;
        }
        if (returnReduce(stored, andOp<bool>()))
        {
            restoredForce_.resize(7*n);
            for (label i = 0; i < n; ++i)
            {
                std::copy_n(forceFix_->array_atom[i], 7, &restoredForce_[7*i]);
            }
        }
    }
}


// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * //

void Foam::cfdDem::liggghtsBridge::installDragFix()
{
    // A placeholder under the id reserves the slot in LIGGGHTS' fix list
    // (there is no way to register a new fix style at run time); it is then
    // replaced by the compiled drag fix before the first run setup, which
    // builds the per-stage fix lists from fmask.
    command("fix cfdDrag all addforce 0 0 0");
    LAMMPS_NS::Modify& modify = *lmp_->modify;
    const int i = modify.find_fix("cfdDrag");
    if (i < 0)
    {
        FatalErrorInFunction << "LIGGGHTS fix cfdDrag missing"
            << exit(FatalError);
    }
    std::string id("cfdDrag"), group("all"), style("cfdDrag");
    char* arg[3] = {&id[0], &group[0], &style[0]};
    dragFix_ = new cfdDragFix(lmp_, arg, "cfdForce");
    delete modify.fix[i];
    modify.fix[i] = dragFix_;
    modify.fmask[i] = dragFix_->setmask();
}


// * * * * * * * * * * * * * * * * Destructor  * * * * * * * * * * * * * * * //

Foam::cfdDem::liggghtsBridge::~liggghtsBridge()
{
    delete lmp_;
    if (ownsMpi_ && !Pstream::parRun())
    {
        MPI_Finalize();
    }
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

Foam::label Foam::cfdDem::liggghtsBridge::nLocal() const
{
    return lmp_->atom->nlocal;
}

Foam::label Foam::cfdDem::liggghtsBridge::nGhost() const
{
    return lmp_->atom->nghost;
}

Foam::label Foam::cfdDem::liggghtsBridge::nTypes() const
{
    return lmp_->atom->ntypes;
}

const double* const* Foam::cfdDem::liggghtsBridge::x() const
{
    return lmp_->atom->x;
}

const double* const* Foam::cfdDem::liggghtsBridge::v() const
{
    return lmp_->atom->v;
}

const double* Foam::cfdDem::liggghtsBridge::radius() const
{
    return lmp_->atom->radius;
}

const int* Foam::cfdDem::liggghtsBridge::type() const
{
    return lmp_->atom->type;
}

const int* Foam::cfdDem::liggghtsBridge::id() const
{
    return lmp_->atom->tag;
}

double Foam::cfdDem::liggghtsBridge::nGlobal() const
{
    return lammps_get_natoms(lmp_);
}

Foam::boundBox Foam::cfdDem::liggghtsBridge::subBox() const
{
    const double* lo = lmp_->domain->sublo;
    const double* hi = lmp_->domain->subhi;
    return boundBox(point(lo[0], lo[1], lo[2]), point(hi[0], hi[1], hi[2]));
}

const double* Foam::cfdDem::liggghtsBridge::scalarProperty
(
    const word& name
) const
{
    LAMMPS_NS::Fix* fix = lmp_->modify->find_fix_property
    (
        name.c_str(), "property/atom", "scalar", 0, 0, "cfdDemFoam", false
    );
    return fix ? fix->vector_atom : nullptr;
}

double* Foam::cfdDem::liggghtsBridge::scalarPropertyRef(const word& name)
{
    LAMMPS_NS::Fix* fix = lmp_->modify->find_fix_property
    (
        name.c_str(), "property/atom", "scalar", 0, 0, "cfdDemFoam", false
    );
    return fix ? fix->vector_atom : nullptr;
}

double** Foam::cfdDem::liggghtsBridge::vectorProperty(const word& name)
{
    LAMMPS_NS::Fix* fix = lmp_->modify->find_fix_property
    (
        name.c_str(), "property/atom", "vector", 0, 0, "cfdDemFoam", false
    );
    return fix ? fix->array_atom : nullptr;
}

void Foam::cfdDem::liggghtsBridge::forwardCommProperty(const word& name)
{
    const int i = lmp_->modify->find_fix(name.c_str());
    if (i < 0)
    {
        FatalErrorInFunction << "LIGGGHTS fix " << name << " missing"
            << exit(FatalError);
    }
    fpeTrapsOff guard;
    lmp_->comm->forward_comm_fix(lmp_->modify->fix[i]);
}

double* Foam::cfdDem::liggghtsBridge::rmass()
{
    return lmp_->atom->rmass;
}

double* Foam::cfdDem::liggghtsBridge::density()
{
    return lmp_->atom->density;
}

void Foam::cfdDem::liggghtsBridge::updateGhosts()
{
    // Ghost velocities are half a step old after `run` (they travel with the
    // positions before the final integration): resend x and v.
    fpeTrapsOff guard;
    lmp_->comm->forward_comm();
}

double* Foam::cfdDem::liggghtsBridge::K()
{
    return kFix_->vector_atom;
}

void Foam::cfdDem::liggghtsBridge::sendKToGhosts()
{
    lmp_->comm->forward_comm_fix(kFix_);
}

double** Foam::cfdDem::liggghtsBridge::accum()
{
    return accumFix_->array_atom;
}

void Foam::cfdDem::liggghtsBridge::sumAccumToOwners()
{
    lmp_->comm->reverse_comm_fix(accumFix_);
}

void Foam::cfdDem::liggghtsBridge::setForce
(
    label i,
    scalar K,
    const vector& ug,
    const vector& fo
)
{
    double* row = forceFix_->array_atom[i];
    row[0] = K;
    row[1] = ug.x(); row[2] = ug.y(); row[3] = ug.z();
    row[4] = fo.x(); row[5] = fo.y(); row[6] = fo.z();
}

void Foam::cfdDem::liggghtsBridge::run(label n)
{
    dragFix_->resetImpulse();
    if (n <= 0) return;
    if (!restoredForce_.empty())
    {
        // First steps after a restart: the forces of the last coupling before
        // the write. The solver's start-up coupling recomputed K from the
        // written gas velocity, not from the one before that step's gas solve
        // that the drag was frozen with, and the particles would feel a
        // different drag than in an uninterrupted run.
        for (label i = 0; i < nLocal(); ++i)
        {
            std::copy_n(&restoredForce_[7*i], 7, forceFix_->array_atom[i]);
        }
        restoredForce_.clear();
    }
    std::ostringstream os;
    os  << "run " << n << (needSetup_ ? " pre yes" : " pre no") << " post no";
    command(os.str());
    needSetup_ = false;
    nStepsRun_ += n;
}

Foam::vector Foam::cfdDem::liggghtsBridge::fluidImpulse() const
{
    const double* J = dragFix_->impulse();
    return vector(J[0], J[1], J[2]);
}

void Foam::cfdDem::liggghtsBridge::writeRestart(const fileName& file)
{
    // Written under a temporary name and renamed once complete: a kill while
    // LIGGGHTS writes leaves only <file>.tmp, never a truncated <file>.
    const fileName tmp(file + ".tmp");
    if (Pstream::master())
    {
        mkDir(file.path());
    }
    command("write_restart " + tmp);
    // write_restart re-runs the border exchange: set up again before stepping
    needSetup_ = true;
    command("run 0 post no");
    needSetup_ = false;

    // One restart file, written by the master (LIGGGHTS gathers to rank 0)
    bool ok = true;
    if (Pstream::master())
    {
        const int fd = ::open(tmp.c_str(), O_RDONLY);
        ok = fd >= 0 && ::fsync(fd) == 0;
        if (fd >= 0) ::close(fd);
        ok = ok && std::rename(tmp.c_str(), file.c_str()) == 0;
        const int dir = ::open(file.path().c_str(), O_RDONLY);
        if (dir >= 0)
        {
            ::fsync(dir);
            ::close(dir);
        }
    }
    // The reduce is also the barrier: no rank goes on to write its gas
    // fields before the restart has its final name
    if (!returnReduce(ok, andOp<bool>()))
    {
        FatalErrorInFunction
            << "cannot complete the LIGGGHTS restart " << file
            << " (fsync or rename of " << tmp << " failed)" << exit(FatalError);
    }
}

void Foam::cfdDem::liggghtsBridge::command(const std::string& cmd)
{
    fpeTrapsOff guard;
    lmp_->input->one(cmd.c_str());
}

// ************************************************************************* //

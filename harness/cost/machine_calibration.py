"""Machine calibration of a campaign: a fixed workload timed where the runs run.

A wall time means something only next to the speed of the machine (and its load)
that produced it. Every campaign therefore times a short, FIXED workload on each
host that runs it and keeps the result in ``<campaign>/calibration.json``;
``harness.regression.comparison`` compares ``wall_time_s / calibration_s`` of a run with
the same ratio of the baseline, never raw wall times.

The workload is independent of this project's code, specs and generators, so that
a slowdown of our solver cannot slow the yardstick as well: Debian's ``liggghts``
on a fixed granular box (5400 spheres on a lattice, Hertz contacts, settling under
gravity for a fixed number of steps) and Debian's ``icoFoam`` on the lid-driven
cavity (a fixed mesh and step count). Both inputs are constants of this module.

The machine load changes from second to second on a shared machine, so each
workload is repeated and the MEDIAN of the repetitions is kept (robust to one
repetition hit by a burst of other work, while still following a load that lasts,
as the campaign's runs feel it). ``calibration_s`` is the sum of the two medians.
The workloads run as ``copies`` concurrent processes (by default one per core, the
way a campaign fills the cores), and a repetition's time is the mean wall time of
its copies: a campaign that shares the cores with its own runs is measured under
the same sharing.
"""

from __future__ import annotations

import contextlib
import fcntl
import json
import os
import shutil
import socket
import statistics
import subprocess
import tempfile
import time
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from harness.execution.campaign_manifest import atomic_write_json, now_iso

CALIBRATION_NAME = "calibration.json"
LOCK_NAME = "calibration.json.lock"
SCHEMA = 1
# Identifies the workload: a baseline measured with another workload is not comparable.
WORKLOAD_ID = "liggghts-lattice5400-1500steps+icoFoam-cavity40-200steps/v1"
DEFAULT_REPEATS = 3
DEBIAN_OPENFOAM = Path("/usr/share/openfoam")

LIGGGHTS_INPUT = """\
# Calibration workload (fixed; harness/cost/machine_calibration.py): 5400 glass-like spheres on a
# simple cubic lattice settle in a closed box. Hertz contacts, SI units.
atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
region domain block 0 0.04 0 0.04 0 0.08 units box
create_box 1 domain
neighbor 0.001 bin
neigh_modify delay 0
fix m1 all property/global youngsModulus peratomtype 5.e6
fix m2 all property/global poissonsRatio peratomtype 0.45
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.9
fix m4 all property/global coefficientFriction peratomtypepair 1 0.3
pair_style gran model hertz tangential history
pair_coeff * *
timestep 1e-5
fix gravi all gravity 9.81 vector 0.0 0.0 -1.0
fix wz1 all wall/gran model hertz tangential history primitive type 1 zplane 0.0
fix wz2 all wall/gran model hertz tangential history primitive type 1 zplane 0.08
fix wx1 all wall/gran model hertz tangential history primitive type 1 xplane 0.0
fix wx2 all wall/gran model hertz tangential history primitive type 1 xplane 0.04
fix wy1 all wall/gran model hertz tangential history primitive type 1 yplane 0.0
fix wy2 all wall/gran model hertz tangential history primitive type 1 yplane 0.04
lattice sc 0.0025
region fill block 0.001 0.039 0.001 0.039 0.001 0.06 units box
create_atoms 1 region fill
set group all diameter 0.002 density 2500
fix integr all nve/sphere
thermo 500
run 1500
"""

_FOAM_HEADER = """\
FoamFile
{{
    version 2.0;
    format ascii;
    class {cls};
    object {obj};
}}
"""

# The lid-driven cavity (OpenFOAM user guide, icoFoam tutorial), on 40 x 40 cells
# and 200 steps of 2.5 ms, writing nothing but the final time.
CAVITY_FILES: dict[str, tuple[str, str, str]] = {
    "system/blockMeshDict": ("dictionary", "blockMeshDict", """
scale 0.1;
vertices ((0 0 0) (1 0 0) (1 1 0) (0 1 0) (0 0 0.1) (1 0 0.1) (1 1 0.1) (0 1 0.1));
blocks (hex (0 1 2 3 4 5 6 7) (40 40 1) simpleGrading (1 1 1));
edges ();
boundary
(
    movingWall { type wall; faces ((3 7 6 2)); }
    fixedWalls { type wall; faces ((0 4 7 3) (2 6 5 1) (1 5 4 0)); }
    frontAndBack { type empty; faces ((0 3 2 1) (4 5 6 7)); }
);
mergePatchPairs ();
"""),
    "system/controlDict": ("dictionary", "controlDict", """
application icoFoam;
startFrom startTime;
startTime 0;
stopAt endTime;
endTime 0.5;
deltaT 0.0025;
writeControl timeStep;
writeInterval 1000;
purgeWrite 0;
writeFormat ascii;
writePrecision 6;
writeCompression off;
timeFormat general;
timePrecision 6;
runTimeModifiable false;
"""),
    "system/fvSchemes": ("dictionary", "fvSchemes", """
ddtSchemes { default Euler; }
gradSchemes { default Gauss linear; }
divSchemes { default none; div(phi,U) Gauss linear; }
laplacianSchemes { default Gauss linear orthogonal; }
interpolationSchemes { default linear; }
snGradSchemes { default orthogonal; }
"""),
    "system/fvSolution": ("dictionary", "fvSolution", """
solvers
{
    p { solver PCG; preconditioner DIC; tolerance 1e-06; relTol 0.05; }
    pFinal { solver PCG; preconditioner DIC; tolerance 1e-06; relTol 0; }
    U { solver smoothSolver; smoother symGaussSeidel; tolerance 1e-05; relTol 0; }
}
PISO { nCorrectors 2; nNonOrthogonalCorrectors 0; pRefCell 0; pRefValue 0; }
"""),
    "constant/transportProperties": ("dictionary", "transportProperties", """
nu 0.01;
"""),
    "0/U": ("volVectorField", "U", """
dimensions [0 1 -1 0 0 0 0];
internalField uniform (0 0 0);
boundaryField
{
    movingWall { type fixedValue; value uniform (1 0 0); }
    fixedWalls { type noSlip; }
    frontAndBack { type empty; }
}
"""),
    "0/p": ("volScalarField", "p", """
dimensions [0 2 -2 0 0 0 0];
internalField uniform 0;
boundaryField
{
    movingWall { type zeroGradient; }
    fixedWalls { type zeroGradient; }
    frontAndBack { type empty; }
}
"""),
}


class CalibrationError(RuntimeError):
    """The calibration workload could not run (missing liggghts/icoFoam: make setup)."""


class HostCalibration(BaseModel):
    """One host's measurement: the number wall times are divided by."""

    model_config = ConfigDict(extra="forbid")

    host: str
    workload: str = WORKLOAD_ID
    calibration_s: float = Field(gt=0)
    measured: str
    copies: int
    repeats: int
    liggghts_s: list[float]
    icofoam_s: list[float]


class CampaignCalibration(BaseModel):
    model_config = ConfigDict(extra="forbid")

    schema_: int = Field(SCHEMA, alias="schema")
    # The first host's calibration_s (a local campaign has only one host): the one
    # number for readers that want one (harness history).
    seconds: float | None = None
    hosts: dict[str, HostCalibration] = Field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        return self.model_dump(mode="json", by_alias=True)


def write_cavity(folder: Path) -> None:
    for rel, (cls, obj, body) in CAVITY_FILES.items():
        path = folder / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(_FOAM_HEADER.format(cls=cls, obj=obj) + body)


def _calibration_env() -> dict[str, str]:
    # Debian's binaries need none of the project's environment: Debian's own
    # OpenFOAM etc/ folder (for its global controlDict), and for liggghts (an MPI
    # program run as a singleton) only MPI's root guard and oversubscription.
    env = {k: v for k, v in os.environ.items() if not k.startswith(("WM_", "FOAM_"))}
    if (DEBIAN_OPENFOAM / "etc" / "controlDict").is_file():
        env["WM_PROJECT_DIR"] = str(DEBIAN_OPENFOAM)
    env.update({"OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1",
                "OMPI_MCA_rmaps_base_oversubscribe": "1"})
    return env


def _require(binary: str) -> str:
    path = shutil.which(binary)
    if path is None:
        raise CalibrationError(f"{binary}: not found (the calibration uses Debian's {binary}; make setup)")
    return path


def _timed_copies(commands: list[tuple[list[str], Path]], env: Mapping[str, str],
                  timeout_s: float) -> float:
    """Start the commands together; the mean of their wall times."""
    started = time.perf_counter()
    procs = [subprocess.Popen(cmd, cwd=cwd, env=env, stdout=subprocess.DEVNULL,
                              stderr=subprocess.PIPE) for cmd, cwd in commands]
    walls: list[float] = []
    for proc, (cmd, _) in zip(procs, commands):
        try:
            _, err = proc.communicate(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            for p in procs:
                p.kill()
            raise CalibrationError(f"{cmd[0]}: calibration workload took over {timeout_s} s") from None
        walls.append(time.perf_counter() - started)
        if proc.returncode != 0:
            raise CalibrationError(f"{' '.join(cmd)} failed (status {proc.returncode}): "
                                   f"{err.decode(errors='replace')[-500:]}")
    return statistics.fmean(walls)


def measure(copies: int | None = None, repeats: int = DEFAULT_REPEATS,
            timeout_s: float = 300.0) -> HostCalibration:
    """Time the fixed workload on this machine (a few seconds per repetition)."""
    copies = max(1, copies or os.cpu_count() or 1)
    liggghts, icofoam, blockmesh = _require("liggghts"), _require("icoFoam"), _require("blockMesh")
    env = _calibration_env()
    with tempfile.TemporaryDirectory(prefix="harness-calibration-") as tmp:
        root = Path(tmp)
        lig_cmds, foam_cmds = [], []
        for i in range(copies):
            lig = root / f"liggghts{i}"
            lig.mkdir()
            (lig / "in.calibration").write_text(LIGGGHTS_INPUT)
            lig_cmds.append(([liggghts, "-in", "in.calibration", "-log", "none", "-screen", "none"], lig))
            cavity = root / f"cavity{i}"
            write_cavity(cavity)
            mesh = subprocess.run([blockmesh], cwd=cavity, env=env, capture_output=True, text=True,
                                  check=False, timeout=timeout_s)
            if mesh.returncode != 0:
                raise CalibrationError(f"blockMesh of the calibration cavity failed: {mesh.stdout[-500:]}")
            foam_cmds.append(([icofoam], cavity))
        lig_s = [_timed_copies(lig_cmds, env, timeout_s) for _ in range(repeats)]
        foam_s = [_timed_copies(foam_cmds, env, timeout_s) for _ in range(repeats)]
    return HostCalibration(
        host=socket.gethostname(),
        calibration_s=statistics.median(lig_s) + statistics.median(foam_s),
        measured=now_iso(), copies=copies, repeats=repeats,
        liggghts_s=[round(x, 4) for x in lig_s], icofoam_s=[round(x, 4) for x in foam_s],
    )


def calibration_path(campaign: Path) -> Path:
    return Path(campaign) / CALIBRATION_NAME


def load_calibration(campaign: Path) -> CampaignCalibration | None:
    path = calibration_path(campaign)
    if not path.is_file():
        return None
    return CampaignCalibration.model_validate(json.loads(path.read_text(encoding="utf-8")))


@contextlib.contextmanager
def _locked(campaign: Path) -> Iterator[None]:
    with open(Path(campaign) / LOCK_NAME, "a+") as lock:
        fcntl.flock(lock.fileno(), fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(lock.fileno(), fcntl.LOCK_UN)


def ensure_calibrated(campaign: Path, copies: int | None = None,
                      repeats: int = DEFAULT_REPEATS) -> HostCalibration:
    """This host's calibration of the campaign, measured now if it has none yet.

    Under a lock, so that the array tasks of one Slurm job on the same node measure
    once (the others wait the few seconds and reuse it). A campaign resumed later
    keeps its first measurement: its runs' wall times are compared with it.
    """
    campaign = Path(campaign)
    campaign.mkdir(parents=True, exist_ok=True)
    host = socket.gethostname()
    with _locked(campaign):
        current = load_calibration(campaign) or CampaignCalibration(schema=SCHEMA)
        known = current.hosts.get(host)
        if known is not None and known.workload == WORKLOAD_ID:
            return known
        measured = measure(copies=copies, repeats=repeats)
        current.hosts[host] = measured
        if current.seconds is None:
            current.seconds = measured.calibration_s
        atomic_write_json(calibration_path(campaign), current.to_json())
        return measured


def main(argv: list[str] | None = None) -> int:
    """``python -m harness.cost.machine_calibration --campaign DIR [--copies N]`` (Slurm tasks)."""
    import argparse
    import sys

    parser = argparse.ArgumentParser(prog="python -m harness.cost.machine_calibration", description=__doc__.splitlines()[0])
    parser.add_argument("--campaign", type=Path, required=True)
    parser.add_argument("--copies", type=int, help="concurrent copies (default: one per core)")
    parser.add_argument("--repeats", type=int, default=DEFAULT_REPEATS)
    args = parser.parse_args(argv)
    try:
        cal = ensure_calibrated(args.campaign, copies=args.copies, repeats=args.repeats)
    except CalibrationError as err:
        print(f"calibration: {err}", file=sys.stderr)
        return 1
    print(f"calibration of {cal.host}: {cal.calibration_s:.3f} s ({cal.copies} copies, "
          f"median of {cal.repeats})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

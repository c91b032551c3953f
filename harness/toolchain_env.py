"""The OpenFOAM + LIGGGHTS + MPI environment the coupled applications run in.

``coupling/etc/foam-env.sh`` is the one place that knows how the Debian OpenFOAM
build is laid out; this module sources it once in a bash subprocess and hands the
resulting environment to whatever runs solvers (tests, local runs, Slurm jobs).
"""

from __future__ import annotations

import functools
import os
import subprocess
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parent.parent
FOAM_ENV_SCRIPT = REPO_ROOT / "coupling" / "etc" / "foam-env.sh"

# Open MPI refuses root unless told, and CI runs as root; a 2-core machine also
# needs oversubscription allowed when hyper-threads are not counted as slots.
# A waiting rank yields its core instead of spinning: on a loaded machine a 2-rank
# run took 16.6 s instead of 24.7 s, and on a quiet one it costs nothing measurable
# (22.03 vs 22.19 s for the 0.05 s bench bed).
MPI_ENV = {
    "OMPI_ALLOW_RUN_AS_ROOT": "1",
    "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1",
    "OMPI_MCA_rmaps_base_oversubscribe": "1",
    "OMPI_MCA_mpi_yield_when_idle": "1",
}


class ToolchainError(RuntimeError):
    """The OpenFOAM/LIGGGHTS toolchain is missing or broken (run `make setup`)."""


@functools.lru_cache(maxsize=1)
def _sourced_environment() -> tuple[tuple[str, str], ...]:
    if not FOAM_ENV_SCRIPT.is_file():
        raise ToolchainError(f"missing {FOAM_ENV_SCRIPT}")
    proc = subprocess.run(
        ["bash", "-c", f'. "{FOAM_ENV_SCRIPT}" >/dev/null && env -0'],
        capture_output=True,
        env={k: v for k, v in os.environ.items() if not k.startswith(("WM_", "FOAM_"))},
        check=False,
    )
    if proc.returncode != 0:
        raise ToolchainError(
            f"sourcing {FOAM_ENV_SCRIPT} failed: {proc.stderr.decode(errors='replace').strip()}"
        )
    pairs = (item.split("=", 1) for item in proc.stdout.decode().split("\0") if "=" in item)
    return tuple((k, v) for k, v in pairs)


def foam_environment() -> dict[str, str]:
    """A copy of the environment with OpenFOAM, LIGGGHTS and MPI set up."""
    env = dict(_sourced_environment())
    env.update(MPI_ENV)
    return env


def user_appbin() -> Path:
    """Where the coupling's applications are installed by coupling/Allwmake."""
    return Path(foam_environment()["FOAM_USER_APPBIN"])

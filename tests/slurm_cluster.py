"""A real one-node Slurm cluster on this machine, for the `slurm` tests.

``slurm_cluster`` (a pytest fixture; import it into a test module) writes a
slurm.conf in a scratch folder under /tmp, starts a private munged (its own socket,
pid and log files; the key is /etc/munge/munge.key, created if absent), slurmctld
and slurmd on free ports, waits until the node is idle, and yields the environment
(SLURM_CONF) that sbatch/squeue need. Afterwards it stops the three daemons by their
pid files, also when the test failed. Daemons left by an earlier run that was
killed before its teardown are stopped first, by the pid files in their scratch
folders, so they cannot get in the way. Needs root (SlurmUser=root, as CI runs).
"""

from __future__ import annotations

import contextlib
import glob
import os
import shutil
import signal
import socket
import subprocess
import tempfile
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path

import pytest

SCRATCH_PREFIX = "harness-slurm-"
MUNGE_KEY = Path("/etc/munge/munge.key")
DAEMONS = ("munged", "slurmctld", "slurmd")
START_TIMEOUT_S = 45.0


@dataclass
class SlurmCluster:
    root: Path
    conf: Path
    env: dict[str, str]

    def log_tails(self, n: int = 20) -> str:
        parts = []
        for name in ("munged.log", "slurmctld.log", "slurmd.log"):
            path = self.root / name
            if path.exists():
                lines = path.read_text(errors="replace").splitlines()[-n:]
                parts.append(f"--- {path}\n" + "\n".join(lines))
        return "\n".join(parts)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _pid_alive_as(pid: int, names: tuple[str, ...]) -> bool:
    try:
        cmdline = Path(f"/proc/{pid}/cmdline").read_bytes().split(b"\0")[0].decode()
    except (FileNotFoundError, ProcessLookupError, PermissionError):
        return False
    return Path(cmdline).name in names


def _stop_pid_file(pid_file: Path, timeout: float = 15.0) -> None:
    """Stop the daemon named in ``pid_file`` (if it is still that daemon)."""
    try:
        pid = int(pid_file.read_text().split()[0])
    except (FileNotFoundError, ValueError, IndexError):
        return
    if not _pid_alive_as(pid, DAEMONS):
        return
    with contextlib.suppress(ProcessLookupError):
        os.kill(pid, signal.SIGTERM)
    deadline = time.monotonic() + timeout
    while _pid_alive_as(pid, DAEMONS) and time.monotonic() < deadline:
        time.sleep(0.1)
    if _pid_alive_as(pid, DAEMONS):
        with contextlib.suppress(ProcessLookupError):
            os.kill(pid, signal.SIGKILL)


def stop_leftovers() -> None:
    """Stop daemons of earlier test clusters whose teardown never ran."""
    for folder in glob.glob(f"/tmp/{SCRATCH_PREFIX}*"):
        for name in ("slurmd.pid", "slurmctld.pid", "munged.pid"):
            _stop_pid_file(Path(folder) / name)
        shutil.rmtree(folder, ignore_errors=True)


def _node_line() -> str:
    """This node as slurmd itself measures it (CPUs, sockets, cores, memory), so the
    configuration matches the hardware and the node is not drained as invalid."""
    out = subprocess.run(["slurmd", "-C"], capture_output=True, text=True, check=True).stdout
    line = next(line for line in out.splitlines() if line.startswith("NodeName="))
    words = [w for w in line.split() if not w.startswith("NodeName=")]
    return " ".join(words)


def write_slurm_conf(root: Path, node: str) -> Path:
    conf = root / "slurm.conf"
    conf.write_text(f"""\
# One-node test cluster written by tests/slurm_cluster.py; everything lives in {root}.
ClusterName=harnesstest
SlurmctldHost={node}(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort={_free_port()}
SlurmdPort={_free_port()}
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket={root}/munge.socket
StateSaveLocation={root}/state
SlurmdSpoolDir={root}/spool
SlurmctldPidFile={root}/slurmctld.pid
SlurmdPidFile={root}/slurmd.pid
SlurmctldLogFile={root}/slurmctld.log
SlurmdLogFile={root}/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
MailProg=/bin/true
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
MinJobAge=300
KillWait=5
NodeName={node} NodeAddr=127.0.0.1 {_node_line()} State=UNKNOWN
PartitionName=debug Nodes={node} Default=YES MaxTime=INFINITE State=UP
""")
    return conf


def _ensure_munge_key() -> None:
    if MUNGE_KEY.exists():
        return
    MUNGE_KEY.parent.mkdir(parents=True, exist_ok=True)
    fd = os.open(MUNGE_KEY, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o400)
    with os.fdopen(fd, "wb") as f:
        f.write(os.urandom(1024))


def _wait_for(what: str, ok: Callable[[], bool], cluster: SlurmCluster) -> None:
    deadline = time.monotonic() + START_TIMEOUT_S
    while not ok():
        if time.monotonic() > deadline:
            raise RuntimeError(f"Slurm test cluster: {what} not ready in {START_TIMEOUT_S:.0f} s\n"
                               + cluster.log_tails())
        time.sleep(0.3)


def start_cluster() -> SlurmCluster:
    stop_leftovers()
    root = Path(tempfile.mkdtemp(prefix=SCRATCH_PREFIX, dir="/tmp"))
    for sub in ("state", "spool"):
        (root / sub).mkdir()
    node = socket.gethostname().split(".")[0]
    conf = write_slurm_conf(root, node)
    env = dict(os.environ, SLURM_CONF=str(conf))
    cluster = SlurmCluster(root, conf, env)
    try:
        _start_daemons(cluster)
    except BaseException:
        # Stop whatever did start; the folder (with its logs) is removed next time.
        stop_cluster(cluster, keep_root=True)
        raise
    return cluster


def _start_daemons(cluster: SlurmCluster) -> None:
    root, conf, env = cluster.root, cluster.conf, cluster.env
    _ensure_munge_key()
    # A private munged: a system one (or a leftover) on the default socket is not used.
    subprocess.run(["munged", "--force", f"--socket={root}/munge.socket",
                    f"--pid-file={root}/munged.pid", f"--log-file={root}/munged.log",
                    f"--seed-file={root}/munged.seed", f"--key-file={MUNGE_KEY}"],
                   check=True, capture_output=True, timeout=30)
    _wait_for("munged", lambda: (root / "munge.socket").exists(), cluster)
    subprocess.run(["slurmctld", "-f", str(conf)], check=True, env=env, capture_output=True,
                   timeout=30)
    subprocess.run(["slurmd", "-f", str(conf)], check=True, env=env, capture_output=True,
                   timeout=30)

    def node_idle() -> bool:
        proc = subprocess.run(["sinfo", "-h", "-N", "-o", "%T"], capture_output=True,
                              text=True, env=env, timeout=30)
        return proc.returncode == 0 and proc.stdout.strip().rstrip("*") in ("idle", "mixed")

    _wait_for("the node (idle in sinfo)", node_idle, cluster)


def stop_cluster(cluster: SlurmCluster, keep_root: bool = False) -> None:
    for name in ("slurmd.pid", "slurmctld.pid", "munged.pid"):
        _stop_pid_file(cluster.root / name)
    if not keep_root:
        shutil.rmtree(cluster.root, ignore_errors=True)


def _missing_requirements() -> str | None:
    if os.geteuid() != 0:
        return "the one-node Slurm test needs root (SlurmUser=root, munged key)"
    missing = [exe for exe in (*DAEMONS, "sbatch", "squeue", "sinfo") if shutil.which(exe) is None]
    if missing:
        return f"Slurm/munge not installed ({', '.join(missing)} missing): run make setup"
    return None


@pytest.fixture
def slurm_cluster() -> Iterator[SlurmCluster]:
    reason = _missing_requirements()
    if reason is not None:
        pytest.skip(reason)
    cluster = start_cluster()
    try:
        yield cluster
    finally:
        stop_cluster(cluster)

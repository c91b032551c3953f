"""The campaign manifest, ``<campaign>/campaign.json``.

One file per campaign folder says what was run, with what, where and how it went:
tier, git commit (and whether the tree was dirty), the OpenFOAM / LIGGGHTS / MPI
package versions, host, cores, start and end times, and one record per run (state,
wall time, exit status, the tail of the log of a failed run, Slurm job id).

Several processes update it at once (the local runner and each run's task, or the
tasks of a Slurm job array), so every update is a read-modify-write under an
exclusive ``flock`` on ``campaign.json.lock``, and every write is atomic: a temp file
in the same folder, fsync, ``os.replace``. A reader therefore always sees either the
old or the new complete file, even if a writer is killed half-way.
"""

from __future__ import annotations

import contextlib
import datetime as dt
import enum
import fcntl
import json
import os
import socket
import subprocess
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any, ClassVar, TypeVar

from pydantic import BaseModel, ConfigDict, Field, SerializerFunctionWrapHandler, ValidationError, model_serializer

ModelT = TypeVar("ModelT", bound=BaseModel)

MANIFEST_NAME = "campaign.json"
LOCK_NAME = "campaign.json.lock"
SCHEMA = 1

# Debian packages whose versions identify the toolchain of a campaign.
TOOLCHAIN_PACKAGES: tuple[str, ...] = ("openfoam", "liggghts", "openmpi-bin")


class RunState(str, enum.Enum):
    pending = "pending"
    running = "running"
    finished = "finished"
    failed = "failed"


class LastAttempt(BaseModel):
    """How a run's last attempt went: the fields that a run's own state file
    (``harness-run.json``, harness.execution.run_state.RunStateFile) and its record in
    the campaign manifest (RunRecord) share, defined once for both.

    Each file keeps its own key order (``key_order``, field names), so that the
    files read and written before the two models shared these fields stay the same
    byte for byte."""

    model_config = ConfigDict(extra="forbid")

    state: RunState = RunState.pending
    attempts: int = 0
    host: str | None = None  # where the last attempt ran
    started: str | None = None
    ended: str | None = None
    wall_time_s: float = 0.0
    exit_status: int | None = None
    failure: str | None = None
    log_tail: str | None = None

    key_order: ClassVar[tuple[str, ...]] = ()

    @classmethod
    def __pydantic_init_subclass__(cls, **kwargs: Any) -> None:
        super().__pydantic_init_subclass__(**kwargs)
        if sorted(cls.key_order) != sorted(cls.model_fields):
            raise TypeError(f"{cls.__name__}.key_order must name each field once: {sorted(cls.model_fields)}")

    @model_serializer(mode="wrap")
    def _in_key_order(self, handler: SerializerFunctionWrapHandler) -> dict[str, Any]:
        data = handler(self)
        fields = type(self).model_fields
        ordered: dict[str, Any] = {}
        for name in self.key_order or fields:
            key = name if name in data else fields[name].alias  # by_alias: "schema" for schema_
            if key in data:  # not excluded
                ordered[key] = data[key]
        return ordered

    def last_attempt(self) -> dict[str, Any]:
        """The values of the shared fields (a state file's, to copy into its run record)."""
        return {name: getattr(self, name) for name in LastAttempt.model_fields}


ATTEMPT_FIELDS: tuple[str, ...] = tuple(LastAttempt.model_fields)


class RunRecord(LastAttempt):
    """The manifest's view of one run (key: run folder relative to the campaign)."""

    case: str
    run_id: str
    np: int = 1
    job_id: str | None = None

    key_order = ("case", "run_id", "np", *ATTEMPT_FIELDS, "job_id")


class Submission(BaseModel):
    """One ``harness submit``: a scheduler job array and the runs of its tasks."""

    model_config = ConfigDict(extra="forbid")

    scheduler: str
    job_id: str
    submitted: str
    script: str
    runs: list[str]


class GitInfo(BaseModel):
    model_config = ConfigDict(extra="forbid")

    commit: str | None
    dirty: bool | None


class StudyMember(BaseModel):
    """One run of a parameter study: its id (the run id of its run folders), why, and
    what it overrides in the case spec (dotted path -> value as the study file writes it)."""

    model_config = ConfigDict(extra="forbid")

    id: str
    note: str = ""
    overrides: dict[str, Any] = Field(default_factory=dict)
    run_dirs: list[str] = Field(default_factory=list)  # relative to the campaign


class StudyRecord(BaseModel):
    """The parameter study a campaign runs (harness/study/, `harness study generate`)."""

    model_config = ConfigDict(extra="forbid")

    name: str
    title: str
    file: str
    file_hash: str  # "sha256:..." of the study file when the campaign was generated
    case: str
    tier: str
    base_run: str  # the case spec's run the study varies
    base: StudyMember
    variants: list[StudyMember]
    notes: list[str] = Field(default_factory=list)


class Manifest(BaseModel):
    model_config = ConfigDict(extra="forbid")

    schema_: int = Field(SCHEMA, alias="schema")
    tier: str
    git: GitInfo
    versions: dict[str, str | None]
    host: str
    cores: int
    started: str
    ended: str | None = None
    runs: dict[str, RunRecord] = Field(default_factory=dict)
    submissions: list[Submission] = Field(default_factory=list)
    study: StudyRecord | None = None  # a parameter study's campaign only

    def to_json(self) -> dict[str, Any]:
        data = self.model_dump(mode="json", by_alias=True)
        if data.get("study") is None:
            data.pop("study", None)  # an ordinary campaign's file is as it was
        return data


def now_iso() -> str:
    """Local time with offset, to the second: readable and unambiguous."""
    return dt.datetime.now().astimezone().isoformat(timespec="seconds")


def atomic_write_json(path: Path, data: Any) -> None:
    """Write ``data`` as JSON so that ``path`` is never seen half-written.

    The temp file lives in the same folder (``os.replace`` is atomic only within one
    file system) and is fsynced before the rename, and the folder after it, so a
    crash leaves either the old or the new file.
    """
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            json.dump(data, f, indent=2, sort_keys=False)
            f.write("\n")
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise
    dir_fd = os.open(path.parent, os.O_RDONLY)
    try:
        os.fsync(dir_fd)
    finally:
        os.close(dir_fd)


def git_info(repo: Path) -> GitInfo:
    """HEAD commit and whether tracked files differ from it (None outside git)."""
    try:
        commit = subprocess.run(
            ["git", "-C", str(repo), "rev-parse", "HEAD"],
            capture_output=True, text=True, check=True,
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "-C", str(repo), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True, text=True, check=True,
        ).stdout.strip() != ""
    except (OSError, subprocess.CalledProcessError):
        return GitInfo(commit=None, dirty=None)
    return GitInfo(commit=commit, dirty=dirty)


def package_versions(packages: tuple[str, ...] = TOOLCHAIN_PACKAGES) -> dict[str, str | None]:
    """Installed Debian package versions (None for a package that is not installed)."""
    versions: dict[str, str | None] = {}
    for pkg in packages:
        try:
            proc = subprocess.run(
                ["dpkg-query", "-W", "-f=${Version}", pkg],
                capture_output=True, text=True, check=False,
            )
            version = proc.stdout.strip() if proc.returncode == 0 else ""
            versions[pkg] = version or None
        except OSError:
            versions[pkg] = None
    return versions


def new_manifest(tier: str, repo: Path) -> Manifest:
    return Manifest(
        schema=SCHEMA,
        tier=tier,
        git=git_info(repo),
        versions=package_versions(),
        host=socket.gethostname(),
        cores=os.cpu_count() or 1,
        started=now_iso(),
    )


def manifest_path(campaign: Path) -> Path:
    return Path(campaign) / MANIFEST_NAME


class CampaignStateError(ValueError):
    """A campaign state file is missing, cut short, not JSON or not what it should hold
    (the message is one line naming the file)."""


def read_state_model(path: Path, model: type[ModelT], error: type[Exception]) -> ModelT:
    """A state file (campaign.json, run.json, harness-run.json) validated by ``model``;
    a file that is not JSON or not of the model's form raises ``error`` with one line
    naming the file and the first problem."""
    try:
        return model.model_validate(json.loads(path.read_text(encoding="utf-8")))
    except (json.JSONDecodeError, UnicodeDecodeError) as err:
        raise error(f"{path}: not valid JSON: {err}") from None
    except ValidationError as err:
        first = err.errors()[0]
        where = ".".join(str(p) for p in first["loc"])
        raise error(f"{path}: key {where!r}: {first['msg']}") from None


def load_manifest(campaign: Path) -> Manifest | None:
    """The campaign's manifest, or None when it has none yet."""
    path = manifest_path(campaign)
    if not path.is_file():
        return None
    return read_state_model(path, Manifest, CampaignStateError)


@contextlib.contextmanager
def _locked(campaign: Path) -> Iterator[None]:
    lock_path = Path(campaign) / LOCK_NAME
    with open(lock_path, "a+") as lock:
        fcntl.flock(lock.fileno(), fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(lock.fileno(), fcntl.LOCK_UN)


def update_manifest(
    campaign: Path,
    change: Callable[[Manifest | None], Manifest],
) -> Manifest:
    """Read the manifest, apply ``change`` (which gets None if there is none) and
    write the result atomically, all under the campaign lock."""
    campaign = Path(campaign)
    campaign.mkdir(parents=True, exist_ok=True)
    with _locked(campaign):
        manifest = change(load_manifest(campaign))
        atomic_write_json(manifest_path(campaign), manifest.to_json())
    return manifest


def update_run(campaign: Path, key: str, **fields: Any) -> Manifest:
    """Set fields of one run's record (creating the record if the run is new;
    ``case`` and ``run_id`` must then be among the fields)."""

    def change(manifest: Manifest | None) -> Manifest:
        if manifest is None:
            raise FileNotFoundError(f"{manifest_path(campaign)}: no campaign manifest")
        record = manifest.runs.get(key)
        data = record.model_dump() if record is not None else {}
        data.update(fields)
        manifest.runs[key] = RunRecord.model_validate(data)
        return manifest

    return update_manifest(campaign, change)

"""Experimental data: fetch it from its public upstream into the data directory, and
say what is there.

The registry is ``cases/<case>/data.yaml`` (data about the experiment, beside its
spec): the upstream source (repository, pinned commit, base URL), and per data file
the upstream path, the SHA-256 of the upstream file, the CSV header the harness adds
and the SHA-256 of the CSV it writes. A file is either measured data (``kind:
experiment``, the default) or another code's simulation of the same experiment
(``kind: second_code``, with the ``code`` that made it): fetched and checked alike, but
written under ``<case>/<code>/`` so that no experiment pattern (postproc/agreement.py)
ever takes it for data. The download is done by pooch, which checks the
upstream hash; every file of a case is downloaded and converted in a scratch folder
first, and only when all of them match are the CSVs moved into the data directory, so
a changed or corrupt file leaves nothing half-written there.
"""

from __future__ import annotations

import datetime as _dt
import hashlib
import json
import logging
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Literal

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from harness.spec.case_spec import REPO_ROOT, case_names, cases_dir_from_env

DATA_DIR_ENV = "HARNESS_DATA_DIR"
BASE_URL_ENV = "HARNESS_DATA_URL"
PROVENANCE_FILE = "provenance.json"
Sha256 = Annotated[str, Field(pattern=r"^[0-9a-f]{64}$")]


class DataError(Exception):
    """A registry, download or data file problem, in one line."""


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Source(_Model):
    name: str
    commit: str
    base_url: str  # upstream paths are relative to it


class DataFile(_Model):
    file: str  # written as <data dir>/<case>/<file>
    # the header line the harness adds: abscissa, then one name per upstream column
    columns: tuple[str, ...] = Field(min_length=2)
    upstream: str  # path relative to the source's base URL
    upstream_sha256: Sha256
    sha256: Sha256  # of the CSV as the harness writes it
    kind: Literal["experiment", "second_code"] = "experiment"
    code: str | None = None  # the code that computed a second_code file (its folder under <case>/)

    @model_validator(mode="after")
    def _second_code_has_its_folder(self) -> "DataFile":
        if self.kind == "second_code":
            if not self.code:
                raise ValueError(f"{self.file}: a second_code file names its code")
            if not self.file.startswith(f"{self.code}/"):
                raise ValueError(f"{self.file}: a second_code file lives in {self.code}/, never beside the data")
        elif self.code is not None or "/" in self.file:
            raise ValueError(f"{self.file}: an experiment file sits in the case folder and names no code")
        return self


class Registry(_Model):
    source: Source
    files: list[DataFile]


def data_root() -> Path:
    """Where the data goes: $HARNESS_DATA_DIR, else ../shared/validation-data beside the checkout."""
    env = os.environ.get(DATA_DIR_ENV)
    return Path(env) if env else REPO_ROOT.parent / "shared" / "validation-data"


def registry_path(case: str, cases_dir: Path | None = None) -> Path:
    return (cases_dir or cases_dir_from_env()) / case / "data.yaml"


def load_registry(case: str, cases_dir: Path | None = None) -> Registry | None:
    """The case's registry, or None when the case has no public data registered."""
    path = registry_path(case, cases_dir)
    if not path.is_file():
        return None
    try:
        return Registry.model_validate(yaml.safe_load(path.read_text()))
    except (yaml.YAMLError, ValidationError) as err:
        raise DataError(f"{path}: invalid data registry: {str(err).splitlines()[0]}") from None


def sha256_of(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def upstream_url(source: Source, entry: DataFile, base_url: str | None = None) -> str:
    """The file's URL: the registry's base URL, or a mirror with the same layout."""
    base = base_url or os.environ.get(BASE_URL_ENV) or source.base_url
    return base.rstrip("/") + "/" + entry.upstream.lstrip("/")


def two_column_csv(text: str, columns: tuple[str, ...], where: str) -> str:
    """An upstream table (whitespace separated, no header; two columns x, value, or as many
    as ``columns`` names) as the harness's CSV."""
    lines = [",".join(columns)]
    for k, raw in enumerate(text.splitlines(), start=1):
        fields = raw.split()
        if not fields:
            continue
        if len(fields) != len(columns):
            expected = "x, value" if len(columns) == 2 else ", ".join(columns)
            raise DataError(f"{where}: line {k} has {len(fields)} fields, expected {len(columns)} ({expected})")
        try:
            [float(f) for f in fields]
        except ValueError:
            raise DataError(f"{where}: line {k} is not {len(columns)} numbers: {raw.strip()!r}") from None
        lines.append(",".join(fields))
    if len(lines) < 2:
        raise DataError(f"{where}: no data rows")
    return "\n".join(lines) + "\n"


@dataclass(frozen=True)
class Fetched:
    case: str
    file: Path
    url: str
    state: str  # "downloaded" | "already present"


def _download(url: str, known_sha256: str, scratch: Path, where: str) -> Path:
    import pooch  # lazy: only `harness data fetch` needs it
    import requests

    pooch.get_logger().setLevel(logging.WARNING)  # no "Downloading ..." line per file
    try:
        return Path(pooch.retrieve(url, known_hash=f"sha256:{known_sha256}", fname=Path(where).name,
                                   path=scratch, progressbar=False))
    except ValueError as err:
        if "hash" in str(err).lower():
            raise DataError(f"{where}: {url} does not match the registry's SHA-256 {known_sha256}: "
                            "the upstream file changed or the download is corrupt") from None
        raise DataError(f"{where}: {url}: {str(err).splitlines()[0]}") from None
    except requests.exceptions.RequestException as err:
        raise DataError(f"{where}: cannot download {url}: {type(err).__name__}: {str(err).splitlines()[0]}") from None


def _write_atomic(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as fh:
            fh.write(text)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def fetch(cases: list[str] | None = None, root: Path | None = None, base_url: str | None = None,
          cases_dir: Path | None = None) -> list[Fetched]:
    """Download every registered data file of the cases into <root>/<case>/; raises DataError.

    Files already present with the registry's hash are left alone. Nothing is written to
    <root> unless every file of every case downloaded, matched its hash and converted.
    """
    root = root or data_root()
    planned: list[tuple[str, DataFile, str, str | None]] = []  # case, entry, url, csv text (None: present)
    with tempfile.TemporaryDirectory(prefix="harness-data-") as scratch_dir:
        scratch = Path(scratch_dir)
        for case in cases or list(case_names(cases_dir)):
            registry = load_registry(case, cases_dir)
            if registry is None:
                continue
            for entry in registry.files:
                target = root / case / entry.file
                url = upstream_url(registry.source, entry, base_url)
                where = f"{case}/{entry.file}"
                if target.is_file() and sha256_of(target) == entry.sha256:
                    planned.append((case, entry, url, None))
                    continue
                raw = _download(url, entry.upstream_sha256, scratch / case, where)
                text = two_column_csv(raw.read_text(), entry.columns, where)
                digest = hashlib.sha256(text.encode()).hexdigest()
                if digest != entry.sha256:
                    raise DataError(f"{where}: the CSV made from {url} has SHA-256 {digest}, "
                                    f"the registry expects {entry.sha256}")
                planned.append((case, entry, url, text))
    out: list[Fetched] = []
    now = _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
    provenance: dict[str, dict[str, dict[str, str]]] = {}
    for case, entry, url, text in planned:
        target = root / case / entry.file
        if text is not None:
            _write_atomic(target, text)
            provenance.setdefault(case, {})[entry.file] = {
                "url": url, "upstream_sha256": entry.upstream_sha256, "sha256": entry.sha256, "fetched": now}
        out.append(Fetched(case, target, url, "downloaded" if text is not None else "already present"))
    for case, files in provenance.items():
        path = root / case / PROVENANCE_FILE
        old = _read_provenance(root / case)
        _write_atomic(path, json.dumps({**old, **files}, indent=1, sort_keys=True) + "\n")
    return out


def _read_provenance(folder: Path) -> dict[str, dict[str, str]]:
    try:
        data = json.loads((folder / PROVENANCE_FILE).read_text())
    except (OSError, json.JSONDecodeError):
        return {}
    return data if isinstance(data, dict) else {}


@dataclass(frozen=True)
class FileStatus:
    case: str
    file: str
    state: str  # "present" | "missing" | "differs from the registry" | "not registered"
    source: str  # where it came from


def status(root: Path | None = None, cases_dir: Path | None = None) -> list[FileStatus]:
    """Per case every registered file (present, missing, or changed) and every other CSV found."""
    root = root or data_root()
    out: list[FileStatus] = []
    for case in case_names(cases_dir):
        registry = load_registry(case, cases_dir)
        fetched = _read_provenance(root / case)
        known: set[str] = set()
        for entry in (registry.files if registry else []):
            known.add(entry.file)
            path = root / case / entry.file
            record = fetched.get(entry.file)
            origin = (f"fetched {record.get('fetched')} from {record.get('url')}" if record
                      else f"{registry.source.name}: {upstream_url(registry.source, entry)}")  # type: ignore[union-attr]
            if not path.is_file():
                state = "missing"
            elif sha256_of(path) == entry.sha256:
                state = "present"
            else:
                state = "differs from the registry"
            out.append(FileStatus(case, entry.file, state, origin))
        folder = root / case
        for path in sorted(folder.glob("*.csv")) if folder.is_dir() else []:
            if path.name not in known:
                out.append(FileStatus(case, path.name, "not registered", "added by a user (no registry entry)"))
        if registry is None and not any(s.case == case for s in out):
            out.append(FileStatus(case, "-", "no data", "no public data registered; CSVs a user adds appear here (contracts/RESULTS.md)"))
    return out

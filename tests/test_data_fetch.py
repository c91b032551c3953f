"""`harness data fetch` / `status` against a loopback HTTP server (python http.server in a
thread) serving a copy of the upstream files, including a corrupted one. The real
upstream (raw.githubusercontent.com) is not reachable from this machine, so the base URL
is pointed at the loopback server."""

from __future__ import annotations

import functools
import hashlib
import os
import shutil
import subprocess
import sys
import threading
from http.server import SimpleHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from typing import Iterator

import pytest

from harness.experiment_data import DataError, load_registry, status, two_column_csv

# downloads from a loopback HTTP server: integration, not part of `make test-fast`
pytestmark = pytest.mark.integration

REPO = Path(__file__).resolve().parents[1]
SHARED = REPO.parent / "shared" / "validation-data"
# the upstream copy beside the data ($HARNESS_DATA_DIR, else ../shared/validation-data)
for candidate in (Path(os.environ.get("HARNESS_DATA_DIR", "")), SHARED):
    if (candidate / "upstream" / "sediFoam").is_dir():
        UPSTREAM = candidate / "upstream"
        break
else:
    UPSTREAM = None

needs_upstream = pytest.mark.skipif(UPSTREAM is None, reason="no copy of the upstream files (validation-data/upstream)")


class _Quiet(SimpleHTTPRequestHandler):
    def log_message(self, format: str, *args: object) -> None:  # noqa: A002 - the base class's name
        pass


@pytest.fixture
def mirror(tmp_path: Path) -> Iterator[tuple[str, Path]]:
    """(base URL, served folder): a copy of the upstream tree on 127.0.0.1, stopped after the test."""
    assert UPSTREAM is not None
    served = tmp_path / "served"
    shutil.copytree(UPSTREAM, served)
    server = ThreadingHTTPServer(("127.0.0.1", 0), functools.partial(_Quiet, directory=str(served)))
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{server.server_address[1]}/sediFoam/", served
    finally:
        server.shutdown()
        server.server_close()
        thread.join(timeout=10)


def _harness(*args: str, data_dir: Path) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "HARNESS_DATA_DIR": str(data_dir)}
    return subprocess.run([sys.executable, "-m", "harness", *args], capture_output=True, text=True, env=env, timeout=300)


def _files(folder: Path) -> list[str]:
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*")) if folder.exists() else []


def test_registry_hashes_are_sha256_of_the_csv_the_harness_writes() -> None:
    registry = load_registry("muller")
    assert registry is not None and len(registry.files) == 14  # 7 MRI profiles, 7 of sediFoam (a second code)
    assert sum(e.kind == "experiment" for e in registry.files) == 7
    assert registry.source.commit in registry.source.base_url
    for case in ("link", "goldschmidt", "patil", "li_janssen"):
        assert load_registry(case) is None  # no public data known (validation-data README)


def test_two_column_conversion() -> None:
    # a second code's velocity table: x and three components, as many columns as named
    assert two_column_csv("0.001 \t0.1 \t-0.2 \t0.0\n", ("x_m", "Ux", "Uy", "Uz"), "f") == "x_m,Ux,Uy,Uz\n0.001,0.1,-0.2,0.0\n"
    with pytest.raises(DataError, match="line 1 has 2 fields, expected 4"):
        two_column_csv("0.001 0.1\n", ("x_m", "Ux", "Uy", "Uz"), "f")
    assert two_column_csv("0.001\t0.4\n0.002 0.5\n\n", ("x_m", "void_fraction"), "f") == \
        "x_m,void_fraction\n0.001,0.4\n0.002,0.5\n"
    with pytest.raises(DataError, match="line 2 has 3 fields"):
        two_column_csv("1 2\n1 2 3\n", ("x_m", "v"), "f")
    with pytest.raises(DataError, match="not 2 numbers"):
        two_column_csv("a b\n", ("x_m", "v"), "f")


@needs_upstream
def test_fetch_then_status(mirror: tuple[str, Path], tmp_path: Path) -> None:
    base_url, _ = mirror
    data = tmp_path / "data"
    proc = _harness("data", "fetch", "--base-url", base_url, data_dir=data)
    assert proc.returncode == 0, proc.stderr
    assert "14 files in" in proc.stdout and proc.stdout.count("downloaded") == 14
    registry = load_registry("muller")
    assert registry is not None
    for entry in registry.files:
        written = data / "muller" / entry.file
        assert hashlib.sha256(written.read_bytes()).hexdigest() == entry.sha256
        assert written.read_text().splitlines()[0] == ",".join(entry.columns)
        given = UPSTREAM.parent / "muller" / entry.file  # type: ignore[union-attr]
        if given.is_file():  # byte for byte the CSVs the project was given
            assert written.read_bytes() == given.read_bytes()
    written_files = sorted(str(p.relative_to(data / "muller")) for p in (data / "muller").rglob("*") if p.is_file())
    assert written_files == sorted([e.file for e in registry.files] + ["provenance.json"])
    # a second fetch downloads nothing
    again = _harness("data", "fetch", "--base-url", base_url, data_dir=data)
    assert again.returncode == 0 and again.stdout.count("already present") == 14
    # status: per case, present and where from; a user's file and an edited file are named
    (data / "link").mkdir()
    (data / "link" / "B1_velocity_y15mm.csv").write_text("x_m,v\n0.01,0.1\n")
    edited = data / "muller" / "U0.6_voidfraction_y16.4mm.csv"
    edited.write_text(edited.read_text() + "0.05,0.5\n")
    rows = {(s.case, s.file): s for s in status(data)}
    assert rows[("muller", "U0.9_velocity_y15mm.csv")].state == "present"
    assert base_url in rows[("muller", "U0.9_velocity_y15mm.csv")].source
    assert rows[("muller", "U0.6_voidfraction_y16.4mm.csv")].state == "differs from the registry"
    assert rows[("link", "B1_velocity_y15mm.csv")].state == "not registered"
    assert rows[("patil", "-")].state == "no data"
    text = _harness("data", "status", data_dir=data).stdout
    assert "muller" in text and "present" in text and "differs from the registry" in text and "goldschmidt" in text


@needs_upstream
def test_a_corrupted_upstream_file_is_a_one_line_error_and_nothing_is_written(mirror: tuple[str, Path], tmp_path: Path) -> None:
    base_url, served = mirror
    corrupt = served / "sediFoam/cases/auto-testing/test-cases/expMueller06/data/experimentData/concentration2.dat"
    corrupt.write_text(corrupt.read_text().replace("0.399582", "0.399583"))
    data = tmp_path / "data"
    proc = _harness("data", "fetch", "--base-url", base_url, data_dir=data)
    assert proc.returncode == 1
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert "muller/U0.6_voidfraction_y31.2mm.csv" in lines[0] and "SHA-256" in lines[0] and "nothing written" in lines[0]
    assert _files(data) == []  # not even the six good files, no temporary file
    # a partly filled data directory keeps exactly what it had
    (data / "muller").mkdir(parents=True)
    (data / "muller" / "keep.csv").write_text("x_m,v\n0,1\n")
    assert _harness("data", "fetch", "--base-url", base_url, data_dir=data).returncode == 1
    assert _files(data) == ["muller", "muller/keep.csv"]


@needs_upstream
def test_a_missing_upstream_file_is_a_one_line_error(mirror: tuple[str, Path], tmp_path: Path) -> None:
    base_url, served = mirror
    (served / "sediFoam/cases/auto-testing/test-cases/expMueller09/data/experimentData/Uy2.dat").unlink()
    data = tmp_path / "data"
    proc = _harness("data", "fetch", "--base-url", base_url, data_dir=data)
    assert proc.returncode == 1 and len(proc.stderr.strip().splitlines()) == 1, proc.stderr
    assert "muller/U0.9_velocity_y25mm.csv" in proc.stderr and "404" in proc.stderr
    assert _files(data) == []


def test_unreachable_upstream_is_a_one_line_error(tmp_path: Path) -> None:
    import socket

    with socket.socket() as s:  # a loopback port with nobody listening
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    proc = _harness("data", "fetch", "--base-url", f"http://127.0.0.1:{port}/", data_dir=tmp_path / "data")
    assert proc.returncode == 1 and len(proc.stderr.strip().splitlines()) == 1, proc.stderr
    assert "cannot download" in proc.stderr and not (tmp_path / "data").exists()

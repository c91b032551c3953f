"""`harness data fetch` / `status` against a loopback HTTP server (python http.server in a
thread, 127.0.0.1, an ephemeral port).

The fetch, hash check, conversion and status tests run on any clone: they serve a
fixture made by the test in the upstream's format with its own registry
(tests/fixtures/upstream_data.py). One test checks the real registry's hashes against
the copy of the real upstream files kept beside the development checkout
(validation-data/upstream); it skips, saying so, where that copy is absent. The real
upstream (raw.githubusercontent.com) is not reachable from the development machine."""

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

from fixtures import upstream_data
from harness.experiment_data import DataError, load_registry, status, two_column_csv

# downloads from a loopback HTTP server: integration, not part of `make test-fast`
pytestmark = pytest.mark.integration

REPO = Path(__file__).resolve().parents[1]
SHARED = REPO.parent / "shared" / "validation-data"
# the copy of the real upstream beside the data ($HARNESS_DATA_DIR, else ../shared/validation-data)
for candidate in (Path(os.environ.get("HARNESS_DATA_DIR", "")), SHARED):
    if (candidate / "upstream" / "sediFoam").is_dir():
        UPSTREAM = candidate / "upstream"
        break
else:
    UPSTREAM = None

needs_upstream = pytest.mark.skipif(
    UPSTREAM is None, reason="no copy of the real upstream files (validation-data/upstream beside the checkout, "
    "or $HARNESS_DATA_DIR/upstream): the real registry's hashes are not checked; the fetch itself is, on the fixture")


class _Quiet(SimpleHTTPRequestHandler):
    def log_message(self, format: str, *args: object) -> None:  # noqa: A002 - the base class's name
        pass


@pytest.fixture
def real_mirror(tmp_path: Path) -> Iterator[tuple[str, Path]]:
    """(base URL, served folder): a copy of the real upstream tree on 127.0.0.1, stopped after the test."""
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


@pytest.fixture
def mirror(tmp_path: Path) -> Iterator[upstream_data.Mirror]:
    """The fixture upstream on 127.0.0.1 with its registry (a scratch cases folder)."""
    with upstream_data.mirror(tmp_path / "fixture") as m:
        yield m


def _harness(*args: str, data_dir: Path, cases: Path | None = None) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "HARNESS_DATA_DIR": str(data_dir)}
    if cases is not None:
        env["HARNESS_CASES_DIR"] = str(cases)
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


def test_fetch_then_status(mirror: upstream_data.Mirror, tmp_path: Path) -> None:
    data = tmp_path / "data"
    # the registry's own base URL (the fixture's registry points at the loopback server)
    proc = _harness("data", "fetch", data_dir=data, cases=mirror.cases)
    assert proc.returncode == 0, proc.stderr
    assert "7 files in" in proc.stdout and proc.stdout.count("downloaded") == 7
    registry = load_registry("muller", mirror.cases)
    assert registry is not None and registry.source.base_url == mirror.base_url
    by_file = {f.file: f for f in mirror.files}
    for entry in registry.files:
        written = data / "muller" / entry.file
        assert hashlib.sha256(written.read_bytes()).hexdigest() == entry.sha256
        # the CSV expected independently of the harness's conversion: header, then x,value
        assert written.read_text() == by_file[entry.file].csv_text
    assert sorted(p.name for p in (data / "muller").iterdir()) == sorted([e.file for e in registry.files] + ["provenance.json"])
    # a second fetch downloads nothing
    again = _harness("data", "fetch", data_dir=data, cases=mirror.cases)
    assert again.returncode == 0 and again.stdout.count("already present") == 7
    # status: per case, present and where from; a user's file and an edited file are named
    (data / "link").mkdir()
    (data / "link" / "B1_velocity_y15mm.csv").write_text("x_m,v\n0.01,0.1\n")
    edited = data / "muller" / "U0.6_voidfraction_y16.4mm.csv"
    edited.write_text(edited.read_text() + "0.05,0.5\n")
    rows = {(s.case, s.file): s for s in status(data, mirror.cases)}
    assert rows[("muller", "U0.9_velocity_y15mm.csv")].state == "present"
    assert mirror.base_url in rows[("muller", "U0.9_velocity_y15mm.csv")].source
    assert rows[("muller", "U0.6_voidfraction_y16.4mm.csv")].state == "differs from the registry"
    assert rows[("link", "B1_velocity_y15mm.csv")].state == "not registered"
    assert rows[("patil", "-")].state == "no data"
    text = _harness("data", "status", data_dir=data, cases=mirror.cases).stdout
    assert "muller" in text and "present" in text and "differs from the registry" in text and "goldschmidt" in text


def test_a_mirror_given_by_base_url(mirror: upstream_data.Mirror, tmp_path: Path) -> None:
    """--base-url replaces the registry's URL: the same files from a second server."""
    with upstream_data.serve(mirror.served) as url:
        data = tmp_path / "data"
        proc = _harness("data", "fetch", "--base-url", url + upstream_data.PREFIX, data_dir=data, cases=mirror.cases)
        assert proc.returncode == 0, proc.stderr
        provenance = (data / "muller" / "provenance.json").read_text()
        assert url in provenance and mirror.base_url not in provenance


def test_a_corrupted_upstream_file_is_a_one_line_error_and_nothing_is_written(mirror: upstream_data.Mirror,
                                                                               tmp_path: Path) -> None:
    entry = next(f for f in mirror.files if f.file == "U0.6_voidfraction_y31.2mm.csv")
    corrupt = mirror.served / upstream_data.PREFIX / entry.upstream
    text = corrupt.read_text()
    corrupt.write_text(text[:-2] + ("1" if text[-2] != "1" else "2") + "\n")  # one digit of the last value
    data = tmp_path / "data"
    proc = _harness("data", "fetch", data_dir=data, cases=mirror.cases)
    assert proc.returncode == 1
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert "muller/U0.6_voidfraction_y31.2mm.csv" in lines[0] and "SHA-256" in lines[0] and "nothing written" in lines[0]
    assert _files(data) == []  # not even the six good files, no temporary file
    # a partly filled data directory keeps exactly what it had
    (data / "muller").mkdir(parents=True)
    (data / "muller" / "keep.csv").write_text("x_m,v\n0,1\n")
    assert _harness("data", "fetch", data_dir=data, cases=mirror.cases).returncode == 1
    assert _files(data) == ["muller", "muller/keep.csv"]


def test_a_missing_upstream_file_is_a_one_line_error(mirror: upstream_data.Mirror, tmp_path: Path) -> None:
    entry = next(f for f in mirror.files if f.file == "U0.9_velocity_y25mm.csv")
    (mirror.served / upstream_data.PREFIX / entry.upstream).unlink()
    data = tmp_path / "data"
    proc = _harness("data", "fetch", data_dir=data, cases=mirror.cases)
    assert proc.returncode == 1 and len(proc.stderr.strip().splitlines()) == 1, proc.stderr
    assert "muller/U0.9_velocity_y25mm.csv" in proc.stderr and "404" in proc.stderr
    assert _files(data) == []


@needs_upstream
def test_the_real_registry_matches_the_real_upstream_files(real_mirror: tuple[str, Path], tmp_path: Path) -> None:
    """The repository's registry (cases/muller/data.yaml) against the copy of the real
    upstream: every hash, and byte for byte the CSVs the project was given."""
    base_url, _ = real_mirror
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
        if given.is_file():
            assert written.read_bytes() == given.read_bytes()
    # sediFoam's files (a second code) are in a folder of their own, muller/sediFoam/
    written_files = sorted(str(p.relative_to(data / "muller")) for p in (data / "muller").rglob("*") if p.is_file())
    assert written_files == sorted([e.file for e in registry.files] + ["provenance.json"])


def test_unreachable_upstream_is_a_one_line_error(tmp_path: Path) -> None:
    import socket

    with socket.socket() as s:  # a loopback port with nobody listening
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    proc = _harness("data", "fetch", "--base-url", f"http://127.0.0.1:{port}/", data_dir=tmp_path / "data")
    assert proc.returncode == 1 and len(proc.stderr.strip().splitlines()) == 1, proc.stderr
    assert "cannot download" in proc.stderr and not (tmp_path / "data").exists()

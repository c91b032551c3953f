"""The layers (ARCHITECTURE.md): data flows one way, and no package imports a layer above it.

Bottom to top:

    contracts  <  postproc  <  report  <  harness (its commands on top)

contracts (the run-folder and results.json contracts) imports none of the others;
postproc (monitor files -> results.json) imports only contracts; report (results.json,
manifests -> document) imports contracts and, by the order, may import postproc; harness
orchestrates and may import every layer below it. Inside harness, the subcommands
(harness/commands/) are the top: no other harness module imports them.

Two stage rules are stricter than the order: the report reads results.json, never
postproc's code (it imports nothing of postproc), and the regression (harness/regression:
two results.json -> comparison.json) imports nothing of postproc, report or the rest of
harness, except postproc's pure statistics of two runs' batch means
(postproc.mean_difference, postproc.batch_trend: numpy/scipy functions without I/O, which
the regression's test shares with the studies rather than keeping a second copy). Imports are read with ``ast``, so an import inside a function (a lazy import)
counts as much as one at the top of a module, and the import graph of all four packages
has no cycle, lazy imports included. Each module also imports alone in a fresh interpreter.
"""

from __future__ import annotations

import ast
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent

# Bottom to top: a package may import those before it, never those after it.
LAYERS = ("contracts", "postproc", "report", "harness")
PACKAGES = LAYERS

# Modules that run a program when imported (``python -m PACKAGE``): not imported alone.
ENTRY_POINTS = frozenset({"harness.__main__", "postproc.__main__"})

# The top of harness: the subcommands, loaded by harness.cli by name (importlib).
COMMANDS = "harness.commands"

# Stage rules stricter than the layer order: package (or subpackage) -> top-level
# packages it must not import, and the subpackages of those it may import all the same.
FORBIDDEN: dict[str, tuple[set[str], set[str]]] = {
    "report": ({"postproc"}, set()),
    "harness.regression": ({"harness", "postproc", "report"},
                           {"harness.regression", "postproc.mean_difference", "postproc.batch_trend"}),
}


def module_name(path: Path, root: Path = REPO) -> str:
    parts = list(path.relative_to(root).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def package_modules(package: str) -> list[str]:
    """Every module of a package folder that is importable (folders with __init__.py)."""
    names = []
    for path in sorted((REPO / package).rglob("*.py")):
        folders = path.relative_to(REPO).parent.parts
        if all((REPO.joinpath(*folders[: i + 1]) / "__init__.py").is_file() for i in range(len(folders))):
            names.append(module_name(path))
    return names


def import_statements(path: Path, root: Path = REPO) -> Iterator[tuple[str, list[str]]]:
    """Each import of a file (lazy ones included) as (absolute module, names taken from
    it): `import a.b` is ("a.b", []), `from ..m import x, y` is ("<package>.m", ["x", "y"])."""
    name = module_name(path, root)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield alias.name, []
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = ".".join(package.split(".")[: len(package.split(".")) - node.level + 1])
                source = f"{base}.{node.module}" if node.module else base
            else:
                source = node.module or ""
            yield source, [alias.name for alias in node.names]


def imported_modules(path: Path, root: Path = REPO) -> set[str]:
    """Absolute names of every module a file imports (relative imports resolved)."""
    found: set[str] = set()
    for source, names in import_statements(path, root):
        found.add(source)
        found.update(f"{source}.{n}" for n in names)
    return found


def violations(owner: str, root: Path = REPO) -> list[str]:
    forbidden, allowed = FORBIDDEN[owner]
    folder = root.joinpath(*owner.split("."))
    bad = []
    for path in sorted(folder.rglob("*.py")):
        targets = {
            t for t in imported_modules(path, root)
            if t.split(".")[0] in forbidden and not any(t == a or t.startswith(a + ".") for a in allowed)
        }
        # `from m import n` yields m and m.n: name the module once
        bad += [f"{path.relative_to(root)} imports {t}" for t in sorted(targets) if t.rpartition(".")[0] not in targets]
    return bad


def upward_imports(root: Path = REPO) -> list[str]:
    """Every import of a project package above the importer's own layer (lazy ones included)."""
    bad = []
    for level, package in enumerate(LAYERS):
        above = set(LAYERS[level + 1:])
        for path in sorted((root / package).rglob("*.py")):
            targets = {t for t in imported_modules(path, root) if t.split(".")[0] in above}
            bad += [f"{path.relative_to(root)} ({package}) imports {t} ({t.split('.')[0]}, a layer above)"
                    for t in sorted(targets) if t.rpartition(".")[0] not in targets]
    return bad


def command_imports(root: Path = REPO) -> list[str]:
    """Imports of harness.commands from anywhere but harness/commands/ itself."""
    bad = []
    for package in LAYERS:
        for path in sorted((root / package).rglob("*.py")):
            if path.is_relative_to(root.joinpath(*COMMANDS.split("."))):
                continue
            targets = {t for t in imported_modules(path, root) if t == COMMANDS or t.startswith(COMMANDS + ".")}
            bad += [f"{path.relative_to(root)} imports {t}" for t in sorted(targets)
                    if t.rpartition(".")[0] not in targets]
    return bad


def test_the_layers_are_the_packages_of_the_repository() -> None:
    # every Python package at the top of the repository has its place in the order
    packages = {p.parent.name for p in REPO.glob("*/__init__.py")}
    assert packages == set(LAYERS)


def test_nothing_imports_a_layer_above_it() -> None:
    assert upward_imports() == []


def test_the_contracts_import_nothing_of_the_project() -> None:
    for path in sorted((REPO / "contracts").rglob("*.py")):
        assert {t for t in imported_modules(path) if t.split(".")[0] in LAYERS[1:]} == set(), path


def test_every_layer_above_the_contracts_uses_them() -> None:
    # harness, postproc and report all read the contracts through the one package
    for package in LAYERS[1:]:
        assert any(t.split(".")[0] == "contracts" for path in (REPO / package).rglob("*.py")
                   for t in imported_modules(path)), package


def test_the_subcommands_are_the_top_of_harness() -> None:
    assert command_imports() == []


@pytest.mark.parametrize("owner", sorted(FORBIDDEN))
def test_stage_imports_no_later_stage(owner: str) -> None:
    assert violations(owner) == []


def test_the_import_check_sees_lazy_relative_and_upward_imports(tmp_path: Path) -> None:
    # the check itself: a function-level import and a relative one are both found
    sample = REPO / "report" / "campaign.py"
    assert "report.paths.resolve_spec_file" in imported_modules(sample)
    source = REPO / "harness" / "commands" / "report.py"
    assert "report.build" in imported_modules(source)  # imported inside run()
    for package in ("contracts", "postproc", "report/sub", "harness/spec", "harness/commands"):
        (tmp_path / package).mkdir(parents=True, exist_ok=True)
    probe = tmp_path / "report" / "sub" / "probe.py"
    probe.write_text("def f():\n    import postproc.nobm\n    from ..campaign import Run\n")
    assert {"postproc.nobm", "report.campaign.Run"} <= imported_modules(probe, tmp_path)
    assert violations("report", tmp_path) == ["report/sub/probe.py imports postproc.nobm"]
    assert upward_imports(tmp_path) == []  # report -> postproc is down the order
    (tmp_path / "harness" / "regression").mkdir(parents=True)
    (tmp_path / "harness" / "regression" / "baseline.py").write_text(
        "from contracts.results import RESULTS_JSON\n"
        "from harness.regression.comparison import compare_results\nfrom harness.toolchain_env import REPO_ROOT\n")
    assert violations("harness.regression", tmp_path) == ["harness/regression/baseline.py imports harness.toolchain_env"]
    # an upward import in any layer, lazy or not, is found
    (tmp_path / "contracts" / "results.py").write_text("import numpy\nfrom postproc.nobm import nobm\n")
    (tmp_path / "postproc" / "monitors.py").write_text("def f():\n    from report.tables import Table\n")
    (tmp_path / "report" / "build.py").write_text("from contracts.results import RESULTS_JSON\nimport harness.cli\n")
    assert upward_imports(tmp_path) == [
        "contracts/results.py (contracts) imports postproc.nobm (postproc, a layer above)",
        "postproc/monitors.py (postproc) imports report.tables (report, a layer above)",
        "report/build.py (report) imports harness.cli (harness, a layer above)",
    ]
    # and so is a harness module below the subcommands that imports one of them
    (tmp_path / "harness" / "commands" / "run.py").write_text("from harness.commands import status\n")
    (tmp_path / "harness" / "spec" / "derived.py").write_text("def f():\n    from harness.commands.cases import run\n")
    assert command_imports(tmp_path) == ["harness/spec/derived.py imports harness.commands.cases"]


ALONE = """
import importlib, sys, traceback
failed = []
for name in sys.argv[1:]:
    for loaded in [m for m in sys.modules if m.split(".")[0] in {packages!r}]:
        del sys.modules[loaded]
    try:
        importlib.import_module(name)
    except Exception:
        failed.append(name + ":\\n" + traceback.format_exc(limit=3))
print("\\n".join(failed))
sys.exit(1 if failed else 0)
"""


@pytest.mark.timeout(600)
@pytest.mark.parametrize("package", PACKAGES)
def test_each_module_imports_alone(package: str) -> None:
    """Each module in a clean sys.modules (of this project): an import cycle fails here."""
    modules = [m for m in package_modules(package) if m not in ENTRY_POINTS]
    assert len(modules) > 3
    proc = subprocess.run(
        [sys.executable, "-c", ALONE.format(packages=set(PACKAGES)), *modules],
        capture_output=True, text=True, cwd=REPO, timeout=540,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr


def import_edges(path: Path, modules: set[str], root: Path = REPO) -> set[str]:
    """Project modules a file imports (lazy imports included). ``from P import m`` with
    m a module is an edge to P.m, ``from m import name`` an edge to m; the implicit
    import of a module's own parent packages is not an edge (Python runs P/__init__.py
    first for any import of P.m, which is not a cycle)."""
    name = module_name(path, root)
    targets: set[str] = set()
    for source, names in import_statements(path, root):
        submodules = [f"{source}.{n}" for n in names if f"{source}.{n}" in modules]
        targets.update(submodules)
        if not names or len(submodules) < len(names):  # `import m`, or a name that is not a module
            targets.add(source)
    edges = set()
    for target in targets:
        while target and target not in modules:
            target = target.rpartition(".")[0]
        if target and target != name and not name.startswith(target + "."):
            edges.add(target)
    return edges


def import_graph(root: Path = REPO) -> dict[str, set[str]]:
    modules = {m for package in PACKAGES for m in package_modules(package)}
    graph = {}
    for name in modules:
        file = root.joinpath(*name.split("."))
        graph[name] = import_edges(file / "__init__.py" if file.is_dir() else file.with_suffix(".py"), modules, root)
    return graph


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    found: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def test_no_import_cycle_even_through_lazy_imports() -> None:
    # harness.spec.case_spec <-> harness.spec.derived was one (a function-level import in parse_spec);
    # the spec-file loader now sits above both (harness/spec/loader.py)
    graph = import_graph()
    assert "harness.spec.derived" not in graph["harness.spec.case_spec"]
    assert cycles(graph) == []
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]

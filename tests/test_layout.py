"""The code's shape: small modules, no private names borrowed across modules, no import cycles."""

from __future__ import annotations

import ast
from pathlib import Path

from conftest import REPO

PACKAGES = ("converters", "upexdyn_mj")
MAX_LINES = 500
"""400 lines of the hand layout the code had until ruff format took over, which lays the same code out in about
13 % more lines (34,638 -> 39,069 over the tracked Python): the largest module, millard2012.py, went 375 -> 495"""


def _modules() -> dict[str, Path]:
    out = {}
    for package in PACKAGES:
        for path in sorted((REPO / package).rglob("*.py")):
            parts = path.relative_to(REPO).with_suffix("").parts
            out[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
    return out


def _imports(path: Path, name: str) -> list[tuple[str, list[str]]]:
    """(module, names) of every import at any depth: in functions and ``if TYPE_CHECKING:`` blocks too."""
    tree = ast.parse(path.read_text())
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found += [(alias.name, []) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:  # relative: up from the importing module's package
                parts = package.split(".")
                base = ".".join(parts[: len(parts) - node.level + 1] + ([base] if base else []))
            found.append((base, [alias.name for alias in node.names]))
    return found


def test_no_module_is_longer_than_500_lines():
    long = {name: n for name, path in _modules().items() if (n := len(path.read_text().splitlines())) > MAX_LINES}
    assert not long


def test_no_private_name_is_imported_from_another_module():
    modules = _modules()
    borrowed = [
        (name, module, n)
        for name, path in modules.items()
        for module, names in _imports(path, name)
        if module in modules
        for n in names
        if n.startswith("_") and not n.startswith("__")
    ]
    assert not borrowed


def test_no_import_cycles():
    modules = _modules()
    graph: dict[str, set[str]] = {name: set() for name in modules}
    for name, path in modules.items():
        for module, names in _imports(path, name):
            targets = [f"{module}.{n}" for n in names if f"{module}.{n}" in modules] or [module]
            graph[name] |= {t for t in targets if t in modules and t != name}
    # a package's __init__ re-exporting its submodules is not a cycle with them
    for name in graph:
        graph[name] = {t for t in graph[name] if not (t == name.rpartition(".")[0] or name.startswith(t + "."))}
    cycles, state = [], dict.fromkeys(graph, 0)

    def visit(node: str, trail: list[str]) -> None:
        state[node] = 1
        for target in sorted(graph[node]):
            if state[target] == 1:
                cycles.append(trail[trail.index(target) :] + [target] if target in trail else [node, target])
            elif state[target] == 0:
                visit(target, trail + [target])
        state[node] = 2

    for name in sorted(graph):
        if state[name] == 0:
            visit(name, [name])
    assert not cycles


FLOORS = {
    "converters": ("upexdyn_mj", "opensim"),
    "upexdyn_mj.runtime": (
        "opensim",
        "upexdyn_mj.opensim_engine",
        "upexdyn_mj.fitting",
        "upexdyn_mj.checks",
        "upexdyn_mj.harness",
        "upexdyn_mj.report",
        "upexdyn_mj.cli",
        "upexdyn_mj.pictures",
    ),
    "upexdyn_mj.opensim_engine": (
        "upexdyn_mj.runtime",
        "upexdyn_mj.fitting",
        "upexdyn_mj.checks",
        "upexdyn_mj.harness",
        "upexdyn_mj.report",
        "upexdyn_mj.cli",
    ),
    "upexdyn_mj.bench_inputs": ("opensim", "upexdyn_mj.runtime", "upexdyn_mj.opensim_engine", "upexdyn_mj.checks"),
    "upexdyn_mj.harness": ("upexdyn_mj.report", "upexdyn_mj.cli"),
    "upexdyn_mj.checks": ("upexdyn_mj.report", "upexdyn_mj.cli"),
}
"""per floor, what its modules never import (at any depth, in functions too): the developers' brief's house"""


def _below(module: str, prefix: str) -> bool:
    return module == prefix or module.startswith(prefix + ".")


def test_each_floor_imports_only_what_it_may():
    crossings = sorted(
        (name, module)
        for name, path in _modules().items()
        for floor, banned in FLOORS.items()
        if _below(name, floor)
        for module, _ in _imports(path, name)
        if any(_below(module, b) for b in banned)
    )
    assert not crossings


FILE_READS = ("open", "read_text", "read_bytes", "load", "loadtxt", "genfromtxt", "from_xml_path", "from_file")
"""calls that read a file, which the runtime leaves to its callers (a model from a string in memory is no file)"""
OWN_SOURCES = {"upexdyn_mj.runtime.registry"}
"""hashes the runtime's own source files into numba's cache stamp: it reads code, never a model or data"""


def test_the_runtime_reads_no_files():
    reads = []
    for name, path in _modules().items():
        if not _below(name, "upexdyn_mj.runtime") or name in OWN_SOURCES:
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Call):
                called = node.func.attr if isinstance(node.func, ast.Attribute) else getattr(node.func, "id", "")
                if called in FILE_READS:
                    reads.append((name, node.lineno, called))
    assert not reads


def test_the_runtime_raises_only_upexdyn_errors():
    """Every error a user can cause is an UpexdynError (the package's promise), the runtime's too; an
    ``AssertionError`` marks a broken invariant of the code itself, which no input reaches."""
    import upexdyn_mj.errors

    allowed = {n for n in upexdyn_mj.errors.__all__} | {"AssertionError"}
    raised = []
    for name, path in _modules().items():
        if not _below(name, "upexdyn_mj.runtime"):
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Raise) and isinstance(node.exc, ast.Call) and isinstance(node.exc.func, ast.Name):
                if node.exc.func.id not in allowed:
                    raised.append((name, node.lineno, node.exc.func.id))
    assert not raised


MAX_FUNCTION_LINES = 80
OPENSIM_PORTS = {
    "upexdyn_mj.runtime.wraps.ellipsoid.wrap_ellipsoid": "WrapEllipsoid::wrapLine",
    "upexdyn_mj.runtime.wraps.ellipsoid_surface.calc_distance_on_ellipsoid": "WrapEllipsoid::CalcDistanceOnEllipsoid",
    "upexdyn_mj.runtime.wraps.ellipsoid_tangent.calc_tangent_point": "WrapEllipsoid::calcTangentPoint",
    "upexdyn_mj.runtime.wraps.sphere_cylinder.wrap_cylinder": "WrapCylinder::wrapLine",
    "upexdyn_mj.runtime.wraps.sphere_cylinder.wrap_sphere": "WrapSphere::wrapLine",
    "upexdyn_mj.runtime.wraps.torus_math.lmdif_circle": "lmdif_C (OpenSim's MINPACK)",
}
"""public functions that transcribe one of OpenSim's long routines operation for operation, so that the two agree
to rounding: split, they would no longer read against the C++ line by line"""


def test_no_public_function_is_longer_than_80_lines_but_opensims_own_routines():
    long = {}
    for name, path in _modules().items():
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.FunctionDef) and not node.name.startswith("_"):
                lines = node.end_lineno - node.lineno + 1
                if lines > MAX_FUNCTION_LINES and f"{name}.{node.name}" not in OPENSIM_PORTS:
                    long[f"{name}.{node.name}"] = lines
    assert not long

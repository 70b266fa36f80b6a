"""The code's shape: small modules, no private names borrowed across modules, no import cycles."""

from __future__ import annotations

import ast
from pathlib import Path

from conftest import REPO

PACKAGES = ("converters", "upexdyn_mj")
MAX_LINES = 400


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


def test_no_module_is_longer_than_400_lines():
    long = {name: n for name, path in _modules().items() if (n := len(path.read_text().splitlines())) > MAX_LINES}
    assert not long


def test_no_private_name_is_imported_from_another_module():
    modules = _modules()
    borrowed = [(name, module, n) for name, path in modules.items() for module, names in _imports(path, name)
                if module in modules for n in names if n.startswith("_") and not n.startswith("__")]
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
                cycles.append(trail[trail.index(target):] + [target] if target in trail else [node, target])
            elif state[target] == 0:
                visit(target, trail + [target])
        state[node] = 2

    for name in sorted(graph):
        if state[name] == 0:
            visit(name, [name])
    assert not cycles

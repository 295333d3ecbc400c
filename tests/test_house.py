"""The house rules that keep the code base one a newcomer can hold in their head (docs/development.md):
rooms of at most ~700 lines, functions of at most ~120 (signature included), no import cycle, no upward import.

The layers, bottom to top (a module may import its own layer and those below, never above):

    units, errors, jsonable, jit_cache                (neutral helpers)
    profiles                                          (files -> frozen dataclasses in SI)
    physics                                           (pure functions over them)
    io, export, trajectories, design, sweep, sensitivity, optimize, calibration, threed, plots   (clients of physics)
    reproduction                                      (the paper's report, over sweeps and plots)
    cli                                               (the terminal; only it imports tailright.cli)

Imports inside functions count too (a lazy import is still a dependency).
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parent.parent / "src" / "tailright"
MAX_LINES = 700
MAX_FUNCTION_LINES = 120
GENERATED = {"physics/kernels/constants.py"}
"""Files that are mostly generated code (the layout's constants), exempt from the length rule."""

LAYERS: dict[str, int] = {
    "units": 0,
    "errors": 0,
    "jsonable": 0,
    "jit_cache": 0,
    "__main__": 5,
    "profiles": 1,
    "physics": 2,
    "io": 3,
    "export": 3,
    "trajectories": 3,
    "design": 3,
    "sweep": 3,
    "sensitivity": 3,
    "optimize": 3,
    "calibration": 3,
    "threed": 3,
    "plots": 3,
    "reproduction": 4,
    "cli": 5,
}
"""The layer of each top-level module or package of ``tailright`` (``__init__``, the public API, sits on
top of everything it re-exports and is exempt)."""


def _modules() -> dict[str, Path]:
    out = {}
    for path in sorted(SRC.rglob("*.py")):
        rel = path.relative_to(SRC.parent).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


MODULES = _modules()


def _imports(path: Path, name: str) -> set[str]:
    """The ``tailright`` modules ``name`` imports (anywhere in the file), resolved to modules."""
    tree = ast.parse(path.read_text())
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found: set[str] = set()
    for node in ast.walk(tree):
        targets: list[str] = []
        if isinstance(node, ast.Import):
            targets = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parts = package.split(".")
                base = ".".join(parts[: len(parts) - node.level + 1] + ([base] if base else []))
            targets = [f"{base}.{alias.name}" for alias in node.names] + [base]
        for target in targets:
            while target and target not in MODULES:
                target = target.rpartition(".")[0]
            if target.startswith("tailright") and target != name:
                found.add(target)
    return found


GRAPH = {name: _imports(path, name) for name, path in MODULES.items()}


def _layer(module: str) -> int | None:
    parts = module.split(".")
    return LAYERS.get(parts[1]) if len(parts) > 1 else None


def _is_reexport(importer: str, imported: str) -> bool:
    """A package's ``__init__`` importing its own submodules (the facade)."""
    return MODULES[importer].name == "__init__.py" and imported.startswith(importer + ".")


@pytest.mark.parametrize("name", sorted(MODULES))
def test_each_room_is_small(name: str) -> None:
    path = MODULES[name]
    rel = path.relative_to(SRC).as_posix()
    lines = path.read_text().count("\n")
    if rel not in GENERATED:
        assert lines <= MAX_LINES, f"{rel}: {lines} lines (at most {MAX_LINES}): split it by responsibility"
    tree = ast.parse(path.read_text())
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            length = node.end_lineno - node.lineno + 1  # the whole function, its signature included
            assert length <= MAX_FUNCTION_LINES, f"{rel}: {node.name} is {length} lines"


def test_every_top_level_module_has_a_layer() -> None:
    tops = {name.split(".")[1] for name in MODULES if name.count(".") >= 1}
    assert tops <= set(LAYERS), f"give these a layer in tests/test_house.py: {sorted(tops - set(LAYERS))}"


def test_no_upward_import() -> None:
    upward = []
    for importer, imported in GRAPH.items():
        low = _layer(importer)
        if low is None:
            continue
        for target in imported:
            high = _layer(target)
            if high is not None and high > low and not _is_reexport(importer, target):
                upward.append(f"{importer} -> {target}")
            if target.startswith("tailright.cli") and not importer.startswith(("tailright.cli", "tailright.__main__")):
                upward.append(f"{importer} -> {target} (only the CLI imports tailright.cli)")
    assert not upward, "upward imports:\n" + "\n".join(sorted(set(upward)))


def test_no_import_cycle() -> None:
    """Tarjan's strongly connected components of the import graph (a package's facade importing its own
    rooms is not an edge back: the rooms never import the facade of their own package)."""
    graph = {m: {t for t in ts if not _is_reexport(m, t)} for m, ts in GRAPH.items()}
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    cycles: list[list[str]] = []
    counter = [0]

    def visit(v: str) -> None:
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                cycles.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    assert not cycles, "import cycles:\n" + "\n".join(" <-> ".join(c) for c in cycles)

"""The import graph: plugins use only the public API, the API never the loop, and no module cycle.

Every import statement of every module of the installed ``ei_plugins`` (function bodies and
``TYPE_CHECKING`` blocks included) may name, of ei_framework, only ``ei_framework.api`` and the kernel
``ei_framework._kernel``. A plugin that imported ``ei_framework.sim`` or ``ei_framework.world`` would tie
itself to the core's internals, which are free to change. The API in turn never imports the simulation
loop or the command line, which are built on it. And no two modules of ei_framework import each other,
even for types only: a cycle means neither can be read, or changed, without the other.
"""

from __future__ import annotations

import ast
import importlib.machinery
import importlib.util
from pathlib import Path

import pytest

PLUGIN_ALLOWED = ("ei_framework.api", "ei_framework._kernel")
API_FORBIDDEN = ("ei_framework.sim", "ei_framework.cli", "ei_framework.render", "ei_framework.report")


def imported_modules(source: str, package: str) -> list[tuple[int, str]]:
    """(line, full name) of everything ``source`` imports: ``a.b`` for ``import a.b`` and ``from a import b``.

    ``package`` is the package the source belongs to, against which relative imports resolve.
    """
    parts = package.split(".")
    found: list[tuple[int, str]] = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            found += [(node.lineno, alias.name) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parent = parts[: len(parts) - (node.level - 1)]
                base = ".".join([*parent, base] if base else parent)
            found += [(node.lineno, f"{base}.{alias.name}") for alias in node.names]
    return sorted(found)


def _within(name: str, prefixes: tuple[str, ...]) -> bool:
    return any(name == p or name.startswith(p + ".") for p in prefixes)


def plugin_violations(source: str, package: str) -> list[str]:
    """Imports of ei_framework outside the public API and the kernel, as ``line: name``."""
    return [
        f"{line}: {name}"
        for line, name in imported_modules(source, package)
        if _within(name, ("ei_framework",)) and not _within(name, PLUGIN_ALLOWED)
    ]


def module_graph(package: str) -> dict[str, set[str]]:
    """Module -> the modules of the same installed package it imports (``from a import b`` counts as ``a.b``
    when ``a.b`` is a module, else as ``a``)."""
    files = {}
    for parent, path in modules_of(package):
        files[parent if path.name == "__init__.py" else f"{parent}.{path.stem}"] = (parent, path)
    graph: dict[str, set[str]] = {}
    for name, (parent, path) in files.items():
        graph[name] = set()
        for _, imported in imported_modules(path.read_text(), parent):
            parts = imported.split(".")
            if _is_extension(imported):
                continue  # a compiled module imports nothing of the package: no edge can close a cycle
            known = next(
                (".".join(parts[:k]) for k in range(len(parts), 0, -1) if ".".join(parts[:k]) in files), None
            )
            if known is not None and known != name:
                graph[name].add(known)
    return graph


def _is_extension(name: str) -> bool:
    """Whether ``name`` is a compiled extension module (``ei_framework._kernel``), which has no .py file."""
    try:
        spec = importlib.util.find_spec(name)
    except (ImportError, ValueError):
        return False
    origin = spec.origin if spec is not None else None
    return origin is not None and origin.endswith(tuple(importlib.machinery.EXTENSION_SUFFIXES))


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan), each sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    found: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in sorted(graph.get(v, ())):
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
    return sorted(found)


def modules_of(package: str) -> list[tuple[str, Path]]:
    """(dotted name of the package each module is in, file) for every module of an installed package."""
    spec = importlib.util.find_spec(package)
    assert spec is not None and spec.origin is not None, f"{package} is not installed"
    # The directory of its __init__.py: an editable install also lists one holding only the compiled kernel.
    root = Path(spec.origin).parent
    out = []
    for path in sorted(root.rglob("*.py")):
        parts = path.relative_to(root).parent.parts
        out.append((".".join((package, *parts)), path))
    return out


PLUGIN_MODULES = modules_of("ei_plugins")
API_MODULES = modules_of("ei_framework.api")


def _ids(modules: list[tuple[str, Path]]) -> list[str]:
    return [f"{package}/{path.name}" for package, path in modules]


def test_the_plugin_modules_are_found():
    found = set(_ids(PLUGIN_MODULES))
    assert {"ei_plugins.allocators/greedy.py", "ei_plugins.state_features/task.py"} <= found
    assert len(found) >= 20


@pytest.mark.parametrize(("package", "path"), PLUGIN_MODULES, ids=_ids(PLUGIN_MODULES))
def test_a_plugin_imports_only_the_public_api_and_the_kernel(package, path):
    assert plugin_violations(path.read_text(), package) == []


@pytest.mark.parametrize(("package", "path"), API_MODULES, ids=_ids(API_MODULES))
def test_the_api_never_imports_the_loop_or_the_command_line(package, path):
    found = imported_modules(path.read_text(), package)
    assert [f"{line}: {name}" for line, name in found if _within(name, API_FORBIDDEN)] == []


@pytest.mark.parametrize(
    ("source", "bad"),
    [
        ("from ei_framework.sim.tasks import Task\n", ["1: ei_framework.sim.tasks.Task"]),
        ("import ei_framework.world.layout as layout\n", ["1: ei_framework.world.layout"]),
        ("from ei_framework import _kernel, sim\n", ["1: ei_framework.sim"]),
        (
            "if TYPE_CHECKING:\n    from ei_framework.world import Warehouse\n",
            ["2: ei_framework.world.Warehouse"],
        ),
        ("def f():\n    import ei_framework.cli.run\n", ["2: ei_framework.cli.run"]),
        ("import ei_framework\n", ["1: ei_framework"]),
        ("from ei_framework.api.learning import Learner\nfrom ei_framework.api import sim\n", []),
    ],
)
def test_the_check_catches_a_core_import(source, bad):
    assert plugin_violations(source, "ei_plugins.allocators") == bad


@pytest.mark.parametrize(
    "source",
    [
        "from ei_framework.api import TaskAllocator, register_allocator\n",
        "from ei_framework import _kernel\n",
        "from ei_framework import api\n",
        "import numpy as np\nfrom ei_plugins.learners.epsilon_greedy import greedy_min\n",
        "from .epsilon_greedy import greedy_min\n",
    ],
)
def test_the_check_lets_the_public_api_through(source):
    assert plugin_violations(source, "ei_plugins.learners") == []


def test_relative_imports_resolve_against_the_package():
    found = imported_modules("from ..methods import _timed\nfrom . import x\n", "ei_plugins.learners")
    assert found == [(1, "ei_plugins.methods._timed"), (2, "ei_plugins.learners.x")]


def test_the_core_has_no_import_cycle():
    graph = module_graph("ei_framework")
    assert "ei_framework.world.layout" in graph["ei_framework.world.warehouse"]  # the graph is real
    assert cycles(graph) == []


def test_cycles_are_found_through_type_only_and_function_level_imports():
    graph = {
        "a.config": {"a.layout"},
        "a.layout": {"a.config"},
        "a.x": {"a.y"},
        "a.y": {"a.z"},
        "a.z": {"a.x"},
    }
    assert cycles(graph) == [["a.config", "a.layout"], ["a.x", "a.y", "a.z"]]
    assert cycles({"a": {"b"}, "b": {"c"}, "c": set()}) == []

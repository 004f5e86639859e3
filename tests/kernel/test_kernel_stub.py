"""The typed stub ei_framework/_kernel.pyi names exactly what the compiled module has, class by class."""

import ast
from pathlib import Path

import pytest

from ei_framework import _kernel

STUB = Path(_kernel.__file__).parent / "_kernel.pyi"
if not STUB.exists():  # an editable install keeps the stub in the source tree
    STUB = Path(__file__).parents[2] / "ei_framework" / "_kernel.pyi"
TREE = ast.parse(STUB.read_text())
ALIASES = {"Event"}  # type aliases of the stub only


def names_in(body: list[ast.stmt]) -> set[str]:
    names: set[str] = set()
    for node in body:
        if isinstance(node, (ast.ClassDef, ast.FunctionDef)):
            names.add(node.name)
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            names.add(node.target.id)
        elif isinstance(node, ast.Assign):
            names.update(t.id for t in node.targets if isinstance(t, ast.Name))
    return {n for n in names if not n.startswith("_")}


def public(obj: object) -> set[str]:
    return {n for n in dir(obj) if not n.startswith("_")}


def test_module_level_names_match():
    assert names_in(TREE.body) - ALIASES == public(_kernel)


@pytest.mark.parametrize("cls", [n for n in TREE.body if isinstance(n, ast.ClassDef)], ids=lambda c: c.name)
def test_class_members_match(cls):
    assert names_in(cls.body) == public(getattr(_kernel, cls.name))

"""docs/plugins.md shows only code that exists: each Python, YAML and TOML block is in the example."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DOC = ROOT / "docs" / "plugins.md"
EXAMPLE = ROOT / "plugins" / "examples" / "ei_example_plugin"
CHECKED = ("python", "yaml", "toml")
BLOCK = re.compile(r"^```(\w+)\n(.*?)^```$", re.MULTILINE | re.DOTALL)


def _blocks() -> list[tuple[str, str]]:
    return [(lang, body) for lang, body in BLOCK.findall(DOC.read_text()) if lang in CHECKED]


def _sources() -> dict[str, str]:
    files = [
        p for p in EXAMPLE.rglob("*") if p.suffix in (".py", ".yaml", ".toml") and "build" not in p.parts
    ]
    return {str(p.relative_to(EXAMPLE)): p.read_text() for p in files}


def test_the_tutorial_has_code_blocks_to_check():
    assert {lang for lang, _ in _blocks()} == set(CHECKED)


@pytest.mark.parametrize(
    ("lang", "body"), _blocks(), ids=lambda v: v.splitlines()[0][:40] if "\n" in v else v
)
def test_every_code_block_is_copied_from_the_example_package(lang, body):
    holders = [name for name, text in _sources().items() if body in text]
    assert holders, f"this {lang} block of docs/plugins.md is in no file of {EXAMPLE}:\n{body}"

"""The suite tests the installed ei_framework, and ``tests`` is this package (see tests/__init__.py).

pytest puts the repository root on ``sys.path`` for the ``tests`` package; were it put first, the source
tree's ``ei_framework`` (no compiled ``_kernel`` unless installed in place) would shadow the installed one.
"""

from __future__ import annotations

import json
from importlib.machinery import EXTENSION_SUFFIXES
from importlib.metadata import distribution
from pathlib import Path
from urllib.parse import unquote, urlparse

import ei_framework
import tests


def installed_root() -> Path:
    """Where the installed ``ei_framework`` is: in site-packages, or the tree of an editable install."""
    dist = distribution("ei-framework")
    direct_url = dist.read_text("direct_url.json")
    if direct_url is not None:
        url = json.loads(direct_url)
        if url.get("dir_info", {}).get("editable"):
            return Path(unquote(urlparse(url["url"]).path)) / "ei_framework"
    return Path(str(dist.locate_file("ei_framework")))


def test_ei_framework_is_the_installed_package():
    imported = Path(ei_framework.__file__).resolve().parent
    assert imported == installed_root().resolve(), (
        f"imported {imported}, but ei-framework is installed at {installed_root()}: the source tree is "
        "shadowing the installed package (was pytest run as `python -m pytest`, or without "
        "--import-mode=append?)"
    )
    from ei_framework import _kernel

    assert _kernel.__file__ is not None
    assert _kernel.__file__.endswith(tuple(EXTENSION_SUFFIXES)), "the kernel is the compiled module"


def test_tests_is_this_package():
    assert Path(tests.__file__).resolve().parent == Path(__file__).resolve().parent

"""End to end: the example outside package, pip-installed, is found by ei-run and ei-plugins.

These tests install ``plugins/examples/ei_example_plugin`` into the running environment with
``pip install --no-deps --no-build-isolation`` (offline-safe), and uninstall it afterwards unless it was
installed before. The only network use is when the setuptools build backend is missing or too old to
build a wheel alone; then setuptools is installed first, and without a network the tests are skipped.
Every command runs in a subprocess, so this process's plugin registries never see the example.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from importlib import metadata
from pathlib import Path

import pytest

pytestmark = pytest.mark.installs_package

EXAMPLE = Path(__file__).resolve().parents[2] / "plugins" / "examples" / "ei_example_plugin"
DISTRIBUTION = "ei-example-plugin"
SHORT_RUN = ["robots=10", "duration=30", "window=15"]
# An editable ei-framework rebuilds its kernel on import and would print the build log on stdout.
ENV = {**os.environ, "SKBUILD_EDITABLE_VERBOSE": "0"}


def _version(name: str) -> tuple[int, ...] | None:
    try:
        return tuple(int(part) for part in metadata.version(name).split(".")[:2])
    except (metadata.PackageNotFoundError, ValueError):
        return None


def _can_build_wheels() -> bool:
    """setuptools >= 70.1 builds wheels alone; an older one (>= 61, for pyproject.toml) needs wheel."""
    setuptools = _version("setuptools")
    if setuptools is None or setuptools < (61, 0):
        return False
    return setuptools >= (70, 1) or _version("wheel") is not None


def _pip(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "pip", *args, "--disable-pip-version-check"],
        capture_output=True,
        text=True,
        env=ENV,
    )


def _installed() -> bool:
    try:
        metadata.distribution(DISTRIBUTION)
    except metadata.PackageNotFoundError:
        return False
    return True


@pytest.fixture(scope="module")
def example_installed(tmp_path_factory):
    """The example package installed from a clean copy of its sources (no stale build/ folders)."""
    if not _can_build_wheels():
        upgrade = _pip("install", "setuptools>=70.1")
        if upgrade.returncode != 0:
            pytest.skip(f"no setuptools able to build wheels, and installing one failed:\n{upgrade.stderr}")
    source = tmp_path_factory.mktemp("example") / "ei_example_plugin"
    shutil.copytree(EXAMPLE, source, ignore=shutil.ignore_patterns("build", "*.egg-info", "__pycache__"))
    was_installed = _installed()
    install = _pip("install", "--no-deps", "--no-build-isolation", str(source))
    assert install.returncode == 0, install.stdout + install.stderr
    yield source
    if not was_installed:
        _pip("uninstall", "-y", DISTRIBUTION)


def _script(name: str) -> str:
    beside = Path(sys.executable).with_name(name)
    found = str(beside) if beside.exists() else shutil.which(name)
    assert found, f"console script {name} is not installed"
    return found


def _ei_run(cwd: Path, *overrides: str) -> subprocess.CompletedProcess:
    cwd.mkdir(parents=True, exist_ok=True)
    return subprocess.run(
        [_script("ei-run"), *overrides, "hydra.run.dir=."], cwd=cwd, capture_output=True, text=True, env=ENV
    )


def _record(cwd: Path, *overrides: str) -> dict:
    run = _ei_run(cwd, *overrides)
    assert run.returncode == 0, run.stdout + run.stderr
    lines = (cwd / "results.jsonl").read_text().splitlines()
    assert len(lines) == 1
    return json.loads(lines[0])


def test_the_example_packages_own_tests_pass(example_installed, tmp_path):
    run = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", str(example_installed / "tests")],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        env=ENV,
    )
    assert run.returncode == 0, run.stdout + run.stderr


def test_ei_run_method_zigzag(example_installed, tmp_path):
    record = _record(tmp_path, "method=zigzag", *SHORT_RUN)
    assert record["method"] == "zigzag(60deg,200ms)"
    assert record["config"]["method"] == {
        "name": "zigzag",
        "duration_ms": 200,
        "angle_deg": 60,
        "alternate": True,
    }
    # The alternating side is Python state: no reflex, so Python answered every conflict.
    assert record["conflicts"] > 0
    assert record["python_decisions"] == record["conflicts"]


def test_ei_run_learner_softmax_q_over_paper_base(example_installed, tmp_path):
    record = _record(tmp_path, "learner=softmax_q", "actions=paper_base", *SHORT_RUN)
    assert record["method"] == "softmax_q(paper_base)"
    assert record["config"]["learner"] == {"name": "softmax_q", "rho": 0.5, "temperature": 0.05}
    learning = record["learning"]
    assert learning["learner"] == "softmax_q"
    assert learning["actions"] == [
        "original",
        "best_evade(20ms)",
        "repel(20ms)",
        "noise(20ms)",
        "aggression(20ms)",
    ]
    assert sum(a["chosen"] for a in learning["per_action_window"].values()) > 0


def test_ei_run_the_packages_action_set_mixes_plugin_and_builtin_methods(example_installed, tmp_path):
    record = _record(
        tmp_path, "learner=softmax_q", "learner.temperature=0.1", "actions=zigzag_mix", *SHORT_RUN
    )
    assert record["config"]["learner"]["temperature"] == 0.1
    assert record["learning"]["actions"] == [
        "original",
        "repel(200ms)",
        "zigzag(60deg,200ms)",
        "zigzag(60deg,200ms,one-sided)",
    ]


def test_one_sided_zigzag_reflex_and_python_answers_give_identical_runs(example_installed, tmp_path):
    runs = {
        flag: _record(
            tmp_path / flag, "method=zigzag", "method.alternate=false", f"use_reflexes={flag}", *SHORT_RUN
        )
        for flag in ("true", "false")
    }
    reflex, python = (
        {k: v for k, v in r.items() if k not in ("wall_seconds", "config")} for r in runs.values()
    )
    assert reflex.pop("python_decisions") == 0
    assert python.pop("python_decisions") == python["conflicts"] > 0
    assert reflex == python


def test_ei_run_refuses_a_bad_plugin_parameter_by_key(example_installed, tmp_path):
    run = _ei_run(tmp_path, "method=zigzag", "method.angle_deg=200", *SHORT_RUN)
    assert run.returncode == 2
    assert "method.angle_deg=200.0 is invalid: must be in [0, 180] degrees" in run.stderr
    assert not (tmp_path / "results.jsonl").exists()


def test_ei_plugins_lists_the_example_plugins_with_their_parameters(example_installed):
    run = subprocess.run(
        [_script("ei-plugins"), "--json", "--kind", "method", "--kind", "learner"],
        capture_output=True,
        text=True,
        env=ENV,
    )
    assert run.returncode == 0, run.stderr
    data = json.loads(run.stdout)
    (zigzag,) = [e for e in data["method"] if e["name"] == "zigzag"]
    (softmax_q,) = [e for e in data["learner"] if e["name"] == "softmax_q"]
    assert zigzag["distribution"] == softmax_q["distribution"] == DISTRIBUTION
    assert zigzag["class"] == "ei_example_plugin.zigzag.Zigzag"
    assert zigzag["params"] == [
        {"name": "duration_ms", "type": "float", "default": 200.0, "required": False},
        {"name": "angle_deg", "type": "float", "default": 60.0, "required": False},
        {"name": "alternate", "type": "bool", "default": True, "required": False},
    ]
    assert softmax_q["params"] == [
        {"name": "rho", "type": "float", "default": 0.5, "required": False},
        {"name": "temperature", "type": "float", "default": 0.05, "required": False},
    ]
    assert softmax_q["doc"].startswith("One Q value per action and robot; Boltzmann choice")
    # The built-ins are still there, from their own distribution.
    (original,) = [e for e in data["method"] if e["name"] == "original"]
    assert original["distribution"] == "ei-framework"

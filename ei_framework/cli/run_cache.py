"""A store of finished replications shared by jobs, so that a run the paper's figures share is simulated once.

The paper's experiments overlap: the original method at 10-100 robots is a line of Figures 2, 3 and 6,
``stateless_q_paper_auc`` one of Figures 3, 4 and 5, ``hierarchical_q_paper_sweep`` one of Figures 5 and 8,
and the AUC sweep's 20, 200, 500 and 2000 ms points are the fixed lines of Figures 2-4. A replication is
deterministic for its config and seed, so its record can serve every job that asks for the same one: the
experiment configs point ``run_cache`` at one folder, and about a quarter of the whole paper's runs are
then read instead of simulated.

A record is filed under a hash of three things: the job's config without the keys that do not change a
replication (``resume.comparable``), the seed, and the code that simulates it (every file of
``ei_framework`` and of each package that registered a plugin). Editing the simulator or a plugin therefore
misses the old entries instead of returning results of other code. Each entry is one JSON file written
atomically, so two jobs filing the same replication at once both leave a complete, identical entry.
"""

from __future__ import annotations

import functools
import hashlib
import importlib.util
import inspect
import json
import sys
from pathlib import Path
from typing import Any

from ei_framework.api import ALLOCATORS, LEARNERS, METHODS, REWARDS, STATE_FEATURES, ConfigError
from ei_framework.cli.resume import comparable, same_run
from ei_framework.results_file import is_record, write_jsonl_atomically

CODE_SUFFIXES = frozenset({".py", ".so", ".pyd", ".yaml"})
ENTRY_SUFFIX = ".json"


def cache_dir(value: object, launch_dir: Path) -> Path | None:
    """``run_cache`` as a folder (relative names from where ``ei-run`` started), or None for off.

    Checked before anything is simulated: a folder that cannot be made fails now, not after a replication.
    """
    if value is None or value == "":
        return None
    if not isinstance(value, str):
        raise ConfigError(f"run_cache={value!r} is invalid: must be a folder path, or null to switch it off")
    path = (launch_dir / value).resolve()
    if path.exists() and not path.is_dir():
        raise ConfigError(f"run_cache={value!r} is invalid: {path} exists and is not a folder")
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise ConfigError(f"run_cache={value!r} cannot be made: {error}") from None
    return path


def _package_root(module_name: str) -> Path | None:
    """The folder of the top-level package a module belongs to (None for a module without a file)."""
    top = sys.modules.get(module_name.split(".")[0])
    file = getattr(top, "__file__", None)
    if file is None:
        return None
    path = Path(file).resolve()
    return path.parent if path.name == "__init__.py" else path


@functools.cache
def code_identity() -> str:
    """A hash of every code file that can change a replication: the framework's and its plugins' packages.

    Computed once per process (a few hundred small files). A plugin registered from a lone module counts
    by that module's file, and the compiled kernel by its own file wherever the install put it.
    """
    package = Path(__file__).resolve().parents[1]
    kernel = importlib.util.find_spec("ei_framework._kernel")  # an editable install keeps it apart
    roots = {package} | ({Path(kernel.origin).resolve()} if kernel is not None and kernel.origin else set())
    for registry in (METHODS, ALLOCATORS, LEARNERS, REWARDS, STATE_FEATURES):
        for _, cls in registry.items():
            root = _package_root(cls.__module__)
            roots.add(root if root is not None else Path(inspect.getfile(cls)).resolve())
    digest = hashlib.sha256()
    for root in sorted(roots):
        files = [root] if root.is_file() else sorted(p for p in root.rglob("*") if p.suffix in CODE_SUFFIXES)
        for path in files:
            digest.update(str(path.relative_to(root.parent)).encode())
            digest.update(hashlib.sha256(path.read_bytes()).digest())
    return digest.hexdigest()


class RunCache:
    """Finished replications filed by config, seed and code (see the module's docstring)."""

    def __init__(self, folder: Path, code: str | None = None) -> None:
        self.folder = folder
        self.code = code_identity() if code is None else code

    def _entry(self, config: dict[str, Any], seed: int) -> Path:
        key = json.dumps({"code": self.code, "config": comparable(config), "seed": seed}, sort_keys=True)
        return self.folder / f"{hashlib.sha256(key.encode()).hexdigest()}{ENTRY_SUFFIX}"

    def get(self, config: dict[str, Any], seed: int) -> dict[str, Any] | None:
        """The filed record of this config and seed, as this job would have written it; None if absent.

        The record's ``config`` becomes the asking job's, which differs at most in the keys ``comparable``
        leaves out (how many seeds the job has, its processes). An entry that does not read back as a
        record of this config and seed (a hand edit, a hash collision) is ignored, not trusted.
        """
        path = self._entry(config, seed)
        try:
            lines = path.read_text(encoding="utf-8").splitlines()
            record = json.loads(lines[0]) if len(lines) == 1 else None
        except (OSError, ValueError):
            return None
        if not (is_record(record) and same_run(record, comparable(config), seed)):
            return None
        return {**record, "config": config}

    def put(self, record: dict[str, Any]) -> None:
        """File a finished record (atomically: a reader sees the whole entry or none)."""
        write_jsonl_atomically(self._entry(record["config"], record["seed"]), [record])

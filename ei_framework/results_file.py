"""Atomic JSON-lines results: a reader never sees a half-written file, and a crash loses nothing finished."""

from __future__ import annotations

import json
import os
import tempfile
from collections.abc import Iterable
from pathlib import Path
from typing import Any


def write_jsonl_atomically(path: Path, records: Iterable[dict[str, Any]]) -> None:
    """Write every record as one JSON line to a temporary file beside ``path``, then rename it over ``path``.

    The rename is atomic on POSIX file systems, so ``path`` holds either the previous complete set of
    records or the new one; rewriting the whole file after each finished replication costs little next to a
    simulation and keeps every finished replication on disk.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as out:
            for record in records:
                out.write(json.dumps(record, sort_keys=True) + "\n")
            out.flush()
            os.fsync(out.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def read_jsonl(path: Path) -> list[dict[str, Any]]:
    """All records of a results file."""
    with Path(path).open(encoding="utf-8") as source:
        return [json.loads(line) for line in source if line.strip()]

"""JSON-lines results files that lose nothing: atomic rewrites, a lock for concurrent writers, bad files kept.

A results file holds one JSON object per finished replication. Several ``ei-run`` jobs may write into one
folder at once (two sweeps aimed at the same ``hydra.sweep.dir``, a rerun started while the first still
runs), so every change is a read-merge-write under an exclusive lock on a sidecar ``.<name>.lock`` file:
each writer re-reads what the others wrote and adds to it. The lock is a POSIX record lock (``lockf``),
which works across processes on one machine and, through the lock daemon, on NFS: what a cluster's shared
home or scratch folder offers. Per-writer files merged later would avoid the lock but leave a folder that
``ei-report`` reads wrongly until the merge ran; one locked file is always complete.

Nothing finished is ever destroyed: a file that does not parse (torn by a crash of another tool, edited
by hand) is renamed aside under a fresh name, the message names it, and its good records are kept.
"""

from __future__ import annotations

import fcntl
import json
import os
import secrets
from collections.abc import Callable, Iterable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any, TypeGuard

RESULTS_SUFFIX = ".jsonl"


def write_jsonl_atomically(path: Path, records: Iterable[dict[str, Any]]) -> None:
    """Write every record as one JSON line to a temporary file beside ``path``, then rename it over ``path``.

    The rename is atomic on POSIX file systems, so ``path`` holds either the previous complete set of
    records or the new one. The file gets the usual permissions (0666 less the umask, as the CSV and the
    figures have): collaborators on a shared cluster must be able to read it. Callers that share the file
    with other writers hold :func:`locked` around the read and this write.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{secrets.token_hex(6)}.tmp")
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)  # the umask applies, unlike mkstemp's 0600
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as out:
            for record in records:
                out.write(json.dumps(record, sort_keys=True) + "\n")
            out.flush()
            os.fsync(out.fileno())
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def read_jsonl(path: Path) -> list[dict[str, Any]]:
    """All records of a results file that must be intact (raises on the first bad line)."""
    with Path(path).open(encoding="utf-8") as source:
        return [json.loads(line) for line in source if line.strip()]


def is_record(value: object) -> TypeGuard[dict[str, Any]]:
    """A results record: a JSON object with an integer ``seed`` and a ``config`` object."""
    return (
        isinstance(value, dict)
        and isinstance(value.get("seed"), int)
        and not isinstance(value.get("seed"), bool)
        and isinstance(value.get("config"), dict)
    )


def read_records(path: Path) -> tuple[list[dict[str, Any]], int]:
    """The good records of ``path`` and how many non-empty lines were not records (torn, garbage)."""
    records: list[dict[str, Any]] = []
    bad = 0
    with Path(path).open(encoding="utf-8", errors="replace") as source:
        for line in source:
            if not line.strip():
                continue
            try:
                value = json.loads(line)
            except json.JSONDecodeError:
                bad += 1
                continue
            if is_record(value):
                records.append(value)
            else:
                bad += 1
    return records, bad


def set_aside(path: Path, tag: str) -> Path:
    """Rename ``path`` to ``<name>.<tag>``, or ``<name>.<tag>.1``, ... : never over an earlier one."""
    path = Path(path)
    candidate = path.with_name(f"{path.name}.{tag}")
    k = 0
    while candidate.exists():
        k += 1
        candidate = path.with_name(f"{path.name}.{tag}.{k}")
    path.rename(candidate)
    return candidate


def lock_path(path: Path) -> Path:
    """The sidecar file whose lock guards ``path``."""
    path = Path(path)
    return path.with_name(f".{path.name}.lock")


@contextmanager
def locked(path: Path) -> Iterator[None]:
    """Hold the exclusive lock of results file ``path`` (blocks while another writer holds it)."""
    lock = lock_path(path)
    lock.parent.mkdir(parents=True, exist_ok=True)
    fd = os.open(lock, os.O_RDWR | os.O_CREAT, 0o666)
    try:
        fcntl.lockf(fd, fcntl.LOCK_EX)
        yield
    finally:
        os.close(fd)  # closing releases the lock


def load_keeping_good(path: Path, report: Callable[[str], None] = print) -> list[dict[str, Any]]:
    """The records of ``path`` (none if absent); a file with bad lines is set aside and its good records kept.

    Call under :func:`locked`. The good records are written back at once, so that the file is whole again
    even if the caller then fails.
    """
    path = Path(path)
    if not path.is_file():
        return []
    records, bad = read_records(path)
    if bad:
        aside = set_aside(path, "corrupt")
        write_jsonl_atomically(path, records)
        report(
            f"ei-run: {path} had {bad} line(s) that are not results records; the file is kept as {aside} "
            f"and its {len(records)} good record(s) stay in {path.name}"
        )
    return records

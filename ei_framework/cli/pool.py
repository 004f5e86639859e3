"""A process pool for a job's replications whose workers die with the job, fed a few tasks at a time.

``ProcessPoolExecutor.map`` submits every task at once (a million replications would be a million
pickled specs in memory before the first ran) and leaves its workers running when the parent is killed
with SIGKILL (nothing tells them; they would go on simulating for nobody, holding cores of a shared node).
Here at most two tasks per worker are in flight, results come back in order, and every worker watches its
parent: on Linux the kernel kills it when the parent dies (``PR_SET_PDEATHSIG``), elsewhere a thread that
polls the parent's pid ends it within a second.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import os
import signal
import sys
import threading
import time
from collections import deque
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import Future, ProcessPoolExecutor
from typing import TypeVar

T = TypeVar("T")
R = TypeVar("R")

_PR_SET_PDEATHSIG = 1
PARENT_POLL_S = 0.5


def _die_with(parent: int) -> None:
    """Worker initializer: end this process when ``parent`` (the job's process) is gone."""
    if sys.platform.startswith("linux"):
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6", use_errno=True)
        libc.prctl(_PR_SET_PDEATHSIG, signal.SIGKILL)
    # The parent may have died before prctl took effect; with forkserver the worker's parent is the fork
    # server (which exits with the job); elsewhere there is no prctl: a watcher thread covers all three.
    first_parent = os.getppid()

    def watch() -> None:
        while True:
            if os.getppid() != first_parent or not _alive(parent):
                os._exit(1)
            time.sleep(PARENT_POLL_S)

    threading.Thread(target=watch, name="ei-parent-watch", daemon=True).start()


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # exists, owned by someone else: a recycled pid, so our parent is gone
        return False
    return True


def pooled(function: Callable[[T], R], items: Iterable[T], workers: int) -> Iterator[R]:
    """``function(item)`` for every item, on ``workers`` processes, yielded in the items' order."""
    with ProcessPoolExecutor(max_workers=workers, initializer=_die_with, initargs=(os.getpid(),)) as pool:
        pending: deque[Future[R]] = deque()
        source = iter(items)
        for item in source:
            pending.append(pool.submit(function, item))
            if len(pending) >= 2 * workers:
                break
        try:
            while pending:
                result = pending.popleft().result()
                for item in source:
                    pending.append(pool.submit(function, item))
                    break
                yield result
        finally:
            for future in pending:  # a failed or abandoned job does not wait for replications not begun
                future.cancel()

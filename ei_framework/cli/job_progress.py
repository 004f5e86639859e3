"""Progress of the replications inside one ``ei-run`` job, drawn by tqdm on stderr.

On a terminal tqdm redraws one line in place. Into a file or a pipe (a cluster log, a test) a redrawn line
would be one endless line of carriage returns, so there every update becomes a line of its own.
"""

from __future__ import annotations

import sys
from collections.abc import Iterable, Iterator
from typing import IO, TypeVar

from tqdm import tqdm

T = TypeVar("T")


class LineStream:
    """A file for tqdm that writes each distinct progress state as one line of ``stream``."""

    def __init__(self, stream: IO[str]) -> None:
        self.stream = stream
        self._last = ""

    def write(self, text: str) -> int:
        """Write a tqdm redraw (carriage return, state) as one line; repeats and blanks are dropped."""
        line = text.replace("\r", "").strip()
        if line and line != self._last:
            self.stream.write(line + "\n")
            self._last = line
        return len(text)

    def flush(self) -> None:
        """Flush the underlying stream."""
        self.stream.flush()


def replication_progress(results: Iterable[T], total: int, stream: IO[str] | None = None) -> Iterator[T]:
    """``results`` as they come, with ``replications: 3/60 [00:12<03:56, 4.00s/run]`` after each one.

    A job of one replication shows nothing: its summary follows at once.
    """
    if total <= 1:
        yield from results
        return
    stream = sys.stderr if stream is None else stream
    tty = getattr(stream, "isatty", lambda: False)()
    target = stream if tty else LineStream(stream)
    # Every replication takes seconds, so every one is shown (tqdm would skip updates within 0.1 s). Off a
    # terminal the last update already is a line, so closing must not print it once more (leave=False).
    bar = tqdm(
        total=total, desc="replications", unit="run", file=target, dynamic_ncols=tty, mininterval=0, leave=tty
    )
    with bar:
        for result in results:
            yield result
            bar.update()

"""Pieces of ``conf/hydra/job_logging/ei.yaml``: console messages split by level between stdout and stderr."""

from __future__ import annotations

import logging


class BelowLevel(logging.Filter):
    """Passes records below ``level``, so that warnings and errors go only to the stderr handler."""

    def __init__(self, level: str | int = logging.WARNING) -> None:
        super().__init__()
        self.level = logging.getLevelName(level) if isinstance(level, str) else level

    def filter(self, record: logging.LogRecord) -> bool:
        """True for records below the level."""
        return record.levelno < self.level

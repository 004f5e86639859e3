"""Warehouse multi-robot coordination research framework."""

import os

# A simulation is single-threaded and sweeps run one per core; OpenBLAS's worker threads would only spin
# against the other simulations. Takes effect if numpy is not loaded yet.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

__version__ = "0.1.0"


def __getattr__(name: str) -> object:
    """``ei_framework.run`` on first use, so that importing the kernel does not import Hydra."""
    if name == "run":
        from ei_framework.run_api import run

        return run
    raise AttributeError(f"module 'ei_framework' has no attribute {name!r}")

"""Warehouse multi-robot coordination research framework."""

import os

# A simulation is single-threaded and sweeps run one per core; OpenBLAS's worker threads would only spin
# against the other simulations. Takes effect if numpy is not loaded yet.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

__version__ = "0.1.0"

"""Command-line entry points: ``ei-run`` (one Hydra job) and friends."""

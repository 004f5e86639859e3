"""ei_framework's built-in plugins: registered through the public API, exactly as an outside package.

The ``ei_framework.plugins`` entry point of the ei-framework distribution names this package; importing it
registers every built-in.
"""

from ei_plugins import allocators, learners, methods, rewards, state_features

__all__ = ["allocators", "learners", "methods", "rewards", "state_features"]

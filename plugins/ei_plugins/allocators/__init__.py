"""Task allocators: which job an idle robot takes next."""

from ei_plugins.allocators import greedy, simple

__all__ = ["greedy", "simple"]

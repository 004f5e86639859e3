"""Task allocators: which job an idle robot takes next."""

from ei_plugins.allocators import greedy, greedy_reference, simple

__all__ = ["greedy", "greedy_reference", "simple"]

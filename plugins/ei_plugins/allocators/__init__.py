"""Task allocators: which job an idle robot takes next."""

from ei_plugins.allocators import simple

__all__ = ["simple"]

"""State features: discrete factors of a multi-state learner's state (paper section 4.3)."""

from ei_plugins.state_features import heading, position, task

__all__ = ["heading", "position", "task"]

"""Coordination methods: how a robot handles an impending collision."""

from ei_plugins.methods import original

__all__ = ["original"]

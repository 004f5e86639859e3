"""Rewards: what a learner minimises after each conflict."""

from ei_plugins.rewards import effectiveness_index

__all__ = ["effectiveness_index"]

"""Learners: how a robot picks its coordination method at each conflict."""

from ei_plugins.learners import fixed, hierarchical_q, multistate_q, random_choice, stateless_q

__all__ = ["fixed", "hierarchical_q", "multistate_q", "random_choice", "stateless_q"]

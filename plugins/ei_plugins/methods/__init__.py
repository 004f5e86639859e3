"""Coordination methods: how a robot handles an impending collision.

Importing this package registers every built-in method: *original* (the simulator's evade), the paper's
time-based *best_evade*, *repel*, *noise* and *aggression*, the fixed directions of section 4.3
(*north*, *east*, *south*, *west*, *left*, *right*, *forward*, *back*) and *dynamic_window*.
"""

from ei_plugins.methods import aggression, best_evade, directions, dynamic_window, noise, original, repel

__all__ = ["aggression", "best_evade", "directions", "dynamic_window", "noise", "original", "repel"]

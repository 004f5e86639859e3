"""Example outside plugins for ei_framework: the *zigzag* coordination method and the *softmax_q* learner.

The ``ei_framework.plugins`` entry point of this distribution names this package, so importing it (which
ei_framework does once, on first use of a registry) registers both plugins.
"""

from ei_example_plugin import softmax_q, zigzag

__all__ = ["softmax_q", "zigzag"]

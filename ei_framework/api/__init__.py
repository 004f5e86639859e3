"""The public plugin API: base classes and the decorators that register plugins by name.

Built-in plugins (the ``ei_plugins`` package) and outside packages use exactly this module; see
``docs/plugins.md``.
"""

from ei_framework.api.allocation import TaskAllocator
from ei_framework.api.coordination import Conflict, CoordinationMethod, Reflex
from ei_framework.api.errors import ConfigError, PluginError
from ei_framework.api.learning import (
    ActionSet,
    KernelFeature,
    KernelHeading,
    KernelPosition,
    KernelQ,
    KernelReward,
    KernelTask,
    Learner,
    Reward,
    StateFeature,
)
from ei_framework.api.registry import Registry, build_params, load_plugins

METHODS: Registry = Registry("method", CoordinationMethod)
ALLOCATORS: Registry = Registry("allocator", TaskAllocator)
LEARNERS: Registry = Registry("learner", Learner)
REWARDS: Registry = Registry("reward", Reward)
STATE_FEATURES: Registry = Registry("state feature", StateFeature)

register_method = METHODS.register
register_allocator = ALLOCATORS.register
register_learner = LEARNERS.register
register_reward = REWARDS.register
register_state_feature = STATE_FEATURES.register

__all__ = [
    "ALLOCATORS",
    "LEARNERS",
    "METHODS",
    "REWARDS",
    "STATE_FEATURES",
    "ActionSet",
    "ConfigError",
    "Conflict",
    "CoordinationMethod",
    "KernelFeature",
    "KernelHeading",
    "KernelPosition",
    "KernelQ",
    "KernelReward",
    "KernelTask",
    "Learner",
    "PluginError",
    "Reflex",
    "Registry",
    "Reward",
    "StateFeature",
    "TaskAllocator",
    "build_params",
    "load_plugins",
    "register_allocator",
    "register_learner",
    "register_method",
    "register_reward",
    "register_state_feature",
]

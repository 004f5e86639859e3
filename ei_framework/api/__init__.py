"""The public plugin API: base classes and the decorators that register plugins by name.

Built-in plugins (the ``ei_plugins`` package) and outside packages use exactly this module; see
``docs/plugins.md``. What a plugin sees of a running simulation is typed here too: the views
(:class:`StateView`, :class:`AllocatorView`, :class:`WaypointView`), the tasks an allocator returns and the
world's parameters.
"""

from ei_framework.api.allocation import TaskAllocator
from ei_framework.api.coordination import Conflict, CoordinationMethod, Reflex, wrap_angle
from ei_framework.api.errors import ConfigError, PluginError, PluginFailure
from ei_framework.api.learning import (
    ActionSet,
    KernelFeature,
    KernelHeading,
    KernelPosition,
    KernelQ,
    KernelReward,
    KernelTask,
    Learner,
    RandomDraws,
    Reward,
    StateFeature,
)
from ei_framework.api.registry import Registry, build_params, load_plugins
from ei_framework.api.tasks import DeliverLetter, FetchBundle, Roam, StoreBucket, Task, TaskKind
from ei_framework.api.view import (
    AllocatorView,
    InventoryView,
    LetterManagerView,
    StateView,
    StationView,
    StorageView,
    WaypointView,
    WordManagerView,
)
from ei_framework.world.config import WorldConfig
from ei_framework.world.orders import AvailableBundle, OpenRequest

METHODS: Registry[type[CoordinationMethod]] = Registry("method", CoordinationMethod)
ALLOCATORS: Registry[type[TaskAllocator]] = Registry("allocator", TaskAllocator)
LEARNERS: Registry[type[Learner]] = Registry("learner", Learner)
REWARDS: Registry[type[Reward]] = Registry("reward", Reward)
STATE_FEATURES: Registry[type[StateFeature]] = Registry("state feature", StateFeature)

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
    "AllocatorView",
    "AvailableBundle",
    "ConfigError",
    "Conflict",
    "CoordinationMethod",
    "DeliverLetter",
    "FetchBundle",
    "InventoryView",
    "KernelFeature",
    "KernelHeading",
    "KernelPosition",
    "KernelQ",
    "KernelReward",
    "KernelTask",
    "Learner",
    "LetterManagerView",
    "OpenRequest",
    "PluginError",
    "PluginFailure",
    "RandomDraws",
    "Reflex",
    "Registry",
    "Reward",
    "Roam",
    "StateFeature",
    "StateView",
    "StationView",
    "StorageView",
    "StoreBucket",
    "Task",
    "TaskAllocator",
    "TaskKind",
    "WaypointView",
    "WordManagerView",
    "WorldConfig",
    "build_params",
    "load_plugins",
    "register_allocator",
    "register_learner",
    "register_method",
    "register_reward",
    "register_state_feature",
    "wrap_angle",
]

"""The public plugin API: base classes and the decorators that register plugins by name.

Built-in plugins (the ``ei_plugins`` package) and outside packages use exactly this module; see
``docs/plugins.md``.
"""

from ei_framework.api.allocation import TaskAllocator
from ei_framework.api.coordination import Conflict, CoordinationMethod, Reflex
from ei_framework.api.errors import ConfigError, PluginError
from ei_framework.api.registry import Registry, build_params, load_plugins

METHODS: Registry = Registry("method", CoordinationMethod)
ALLOCATORS: Registry = Registry("allocator", TaskAllocator)

register_method = METHODS.register
register_allocator = ALLOCATORS.register

__all__ = [
    "ALLOCATORS",
    "METHODS",
    "ConfigError",
    "Conflict",
    "CoordinationMethod",
    "PluginError",
    "Reflex",
    "Registry",
    "TaskAllocator",
    "build_params",
    "load_plugins",
    "register_allocator",
    "register_method",
]

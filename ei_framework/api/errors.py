"""Errors that reach users: they must name what is wrong and what would be right."""


class ConfigError(ValueError):
    """A configuration value, plugin name or file is unusable; raised before any simulation starts."""


class PluginError(TypeError):
    """A plugin is malformed (wrong base class, duplicate name, bad parameter declaration)."""


class PluginFailure(RuntimeError):
    """A plugin failed while a simulation ran (raised, or returned something unusable); names the plugin."""

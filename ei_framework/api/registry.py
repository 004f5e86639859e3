"""Name-based plugin registries shared by the core, the built-ins and outside packages.

Built-in plugins register exactly as an outside package does: through the decorators below, in modules
that the ``ei_framework.plugins`` entry-point group names. The core never imports a built-in by name, so a
plugin from another distribution is a first-class citizen.
"""

from __future__ import annotations

import dataclasses
import importlib
import sys
from collections.abc import Callable, Iterator
from importlib.metadata import entry_points
from typing import Any, Generic, TypeVar

from ei_framework.api.errors import ConfigError, PluginError

ENTRY_POINT_GROUP = "ei_framework.plugins"

T = TypeVar("T", bound=type)


class Registry(Generic[T]):
    """Plugins of one kind (method, learner, ...), each a subclass of ``base`` registered under a name."""

    def __init__(self, kind: str, base: type) -> None:
        self.kind = kind
        self.base = base
        self._classes: dict[str, T] = {}

    def register(self, name: str) -> Callable[[T], T]:
        """Class decorator; checks the class at import time, so a broken plugin fails loudly and early."""
        if not isinstance(name, str) or not name.isidentifier():
            raise PluginError(f"{self.kind} plugin name must be an identifier-like string, got {name!r}")

        def decorate(cls: T) -> T:
            if not (isinstance(cls, type) and issubclass(cls, self.base)):
                raise PluginError(
                    f"{self.kind} plugin {name!r}: {cls!r} must be a subclass of "
                    f"{self.base.__module__}.{self.base.__qualname__}"
                )
            existing = self._classes.get(name)
            if existing is not None and existing is not cls:
                raise PluginError(
                    f"{self.kind} plugin name {name!r} of {cls.__module__}.{cls.__qualname__} is already "
                    f"registered by {existing.__module__}.{existing.__qualname__}; choose another name"
                )
            params = getattr(cls, "Params", None)
            if params is None or not dataclasses.is_dataclass(params):
                raise PluginError(
                    f"{self.kind} plugin {name!r}: {cls.__qualname__}.Params must be a dataclass"
                )
            # A base may check more of its contract (a method must answer somehow), by the same rule.
            problem = getattr(self.base, "contract_problem", lambda cls: None)(cls)
            if problem is not None:
                raise PluginError(f"{self.kind} plugin {name!r}: {cls.__qualname__} {problem}")
            cls.plugin_name = name  # type: ignore[attr-defined]
            self._classes[name] = cls
            return cls

        return decorate

    def get(self, name: str) -> T:
        """The class registered as ``name``; an unknown name lists the allowed ones."""
        load_plugins()
        try:
            return self._classes[name]
        except KeyError:
            allowed = ", ".join(sorted(self._classes)) or "(none registered)"
            broken = "".join(
                f"; plugin package {package!r} failed to import ({error}), so its plugins are missing"
                for package, error in sorted(BROKEN_PACKAGES.items())
            )
            raise ConfigError(f"unknown {self.kind} {name!r}; allowed: {allowed}{broken}") from None

    def names(self) -> list[str]:
        """Registered names, sorted."""
        load_plugins()
        return sorted(self._classes)

    def items(self) -> Iterator[tuple[str, T]]:
        """(name, class) pairs, sorted by name."""
        load_plugins()
        for name in sorted(self._classes):
            yield name, self._classes[name]


_loaded = False
BUILTIN_PACKAGE = "builtin"

BROKEN_PACKAGES: dict[str, str] = {}
"""Outside plugin packages whose import failed: entry-point name -> the error (reported, then skipped)."""


def load_plugins() -> None:
    """Imports every module the entry-point group names, once per process.

    One broken outside package must not stop every run: its error is reported on stderr and kept in
    :data:`BROKEN_PACKAGES`, and a run that asks for one of its plugins is refused with that error
    (``Registry.get``). The built-in plugins are part of this distribution, so their failure still raises.
    """
    global _loaded
    if _loaded:
        return
    _loaded = True
    for entry in entry_points(group=ENTRY_POINT_GROUP):
        try:
            importlib.import_module(entry.value.split(":")[0])
        except Exception as error:
            message = f"plugin package {entry.name!r} ({entry.value}) failed to import: {error}"
            if entry.name == BUILTIN_PACKAGE:
                raise PluginError(message) from error
            BROKEN_PACKAGES[entry.name] = f"{type(error).__name__}: {error}"
            print(f"ei_framework: {message}; its plugins are skipped", file=sys.stderr)


def build_params(cls: type, kind: str, values: dict[str, Any]) -> Any:
    """Builds ``cls.Params`` from a config mapping, rejecting unknown keys and wrongly typed values."""
    params_cls = cls.Params  # type: ignore[attr-defined]
    fields = {f.name: f for f in dataclasses.fields(params_cls)}
    name = getattr(cls, "plugin_name", cls.__name__)
    for key in values:
        if key not in fields:
            allowed = ", ".join(sorted(fields)) or "(no parameters)"
            raise ConfigError(f"{kind}.{key}: unknown parameter of {kind} {name!r}; allowed: {allowed}")
    checked: dict[str, Any] = {}
    for key, value in values.items():
        checked[key] = _coerce(f"{kind}.{key}", fields[key].type, value)
    try:
        params = params_cls(**checked)
    except TypeError as error:
        raise ConfigError(f"{kind} {name!r}: {error}") from None
    validate = getattr(params, "validate", None)
    if callable(validate):
        try:
            validate()
        except ValueError as error:
            raise ConfigError(f"{kind}.{error}") from None
    return params


def _coerce(key: str, annotation: Any, value: Any) -> Any:
    """Accepts what YAML produces for a declared type; ints are accepted where floats are declared."""
    kind = annotation if isinstance(annotation, str) else getattr(annotation, "__name__", str(annotation))
    if kind.endswith(" | None"):
        # An optional parameter: null (YAML's ~) leaves it to the plugin, anything else is the base type.
        return None if value is None else _coerce(key, kind.removesuffix(" | None"), value)
    if kind == "float":
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise ConfigError(f"{key}: expected a number, got {value!r}")
        return float(value)
    if kind == "int":
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(f"{key}: expected an integer, got {value!r}")
        return value
    if kind == "bool":
        if not isinstance(value, bool):
            raise ConfigError(f"{key}: expected true or false, got {value!r}")
        return value
    if kind == "str":
        if not isinstance(value, str):
            raise ConfigError(f"{key}: expected a string, got {value!r}")
        return value
    return value

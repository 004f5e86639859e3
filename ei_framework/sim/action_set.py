"""Builds the ActionSet a learner sees from the configured coordination methods."""

from __future__ import annotations

from ei_framework.api.coordination import CoordinationMethod
from ei_framework.api.errors import ConfigError
from ei_framework.api.learning import ActionSet


def action_set(methods: list[CoordinationMethod]) -> ActionSet:
    """Labels from each method's ``describe()``; classes by plugin name, in first-appearance order."""
    classes: list[str] = []
    class_of = []
    for method in methods:
        if method.plugin_name not in classes:
            classes.append(method.plugin_name)
        class_of.append(classes.index(method.plugin_name))
    labels = tuple(m.describe() for m in methods)
    if len(set(labels)) != len(labels):
        duplicates = sorted({label for label in labels if labels.count(label) > 1})
        raise ConfigError(f"actions: the action set lists {', '.join(duplicates)} more than once")
    return ActionSet(labels, tuple(class_of), tuple(classes))

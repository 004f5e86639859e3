"""``ei-plugins``: every registered plugin by kind, with its parameters and where it comes from.

Examples: ``ei-plugins``, ``ei-plugins --kind method``, ``ei-plugins --kind learner --json``. The listing
is read from the registries after loading the ``ei_framework.plugins`` entry points, so it shows exactly
what ``ei-run`` can select: built-ins and outside packages alike.
"""

from __future__ import annotations

import argparse
import dataclasses
import inspect
import json
import math
import sys
from importlib.metadata import entry_points
from typing import Any

from ei_framework.api import (
    ALLOCATORS,
    LEARNERS,
    METHODS,
    REWARDS,
    STATE_FEATURES,
    PluginError,
    Registry,
)
from ei_framework.api.registry import ENTRY_POINT_GROUP, load_plugins

#: Command-line name of each kind, in listing order, and its registry.
KINDS: dict[str, Registry] = {
    "allocator": ALLOCATORS,
    "method": METHODS,
    "learner": LEARNERS,
    "reward": REWARDS,
    "state_feature": STATE_FEATURES,
}


def _kind_name(text: str) -> str:
    """``state-feature`` and ``state feature`` mean ``state_feature``; case does not matter."""
    return text.strip().lower().replace("-", "_").replace(" ", "_")


def _first_line(obj: object) -> str:
    doc = inspect.getdoc(obj) or ""
    return doc.splitlines()[0].strip() if doc else ""


def _params_doc(params_cls: type) -> str:
    """The Params docstring's first line, unless it is the signature dataclass() writes when there is none."""
    doc = _first_line(params_cls)
    return "" if doc.startswith(f"{params_cls.__name__}(") else doc


def _type_name(annotation: Any) -> str:
    # With ``from __future__ import annotations`` the field type is already the source text.
    if isinstance(annotation, str):
        return annotation
    return getattr(annotation, "__name__", str(annotation))


def _jsonable(value: Any) -> Any:
    """Defaults as JSON values; infinities and other objects become their repr, so the output stays JSON."""
    if value is None or isinstance(value, bool | int | str):
        return value
    if isinstance(value, float):
        return value if math.isfinite(value) else repr(value)
    if isinstance(value, tuple | list):
        return [_jsonable(v) for v in value]
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    return repr(value)


def parameters_of(params_cls: type) -> list[dict[str, Any]]:
    """Name, type, default and whether it is required, per field of a ``Params`` dataclass, in order."""
    rows = []
    for field in dataclasses.fields(params_cls):
        if field.default is not dataclasses.MISSING:
            default, required = field.default, False
        elif field.default_factory is not dataclasses.MISSING:
            default, required = field.default_factory(), False
        else:
            default, required = None, True
        rows.append(
            {
                "name": field.name,
                "type": _type_name(field.type),
                "default": _jsonable(default),
                "required": required,
            }
        )
    return rows


def _sources() -> list[tuple[str, str, str]]:
    """(module prefix, distribution, version) of every entry point of the plugin group."""
    sources = []
    for entry in entry_points(group=ENTRY_POINT_GROUP):
        dist = entry.dist
        sources.append((entry.value.split(":")[0], dist.name if dist else "?", dist.version if dist else "?"))
    # Longest prefix first, so a nested entry point wins over its parent package's.
    return sorted(sources, key=lambda s: -len(s[0]))


def _source_of(module: str, sources: list[tuple[str, str, str]]) -> tuple[str | None, str | None]:
    for prefix, dist, version in sources:
        if module == prefix or module.startswith(prefix + "."):
            return dist, version
    return None, None  # registered by an import outside the entry points (a script, a test)


def describe_plugins(kinds: list[str] | None = None) -> dict[str, list[dict[str, Any]]]:
    """The listing as data: per kind, one entry per registered plugin, sorted by name."""
    load_plugins()
    sources = _sources()
    listing: dict[str, list[dict[str, Any]]] = {}
    for kind in kinds or list(KINDS):
        entries = []
        for name, cls in KINDS[kind].items():
            dist, version = _source_of(cls.__module__, sources)
            entries.append(
                {
                    "name": name,
                    "doc": _first_line(cls),
                    "class": f"{cls.__module__}.{cls.__qualname__}",
                    "module": cls.__module__,
                    "distribution": dist,
                    "version": version,
                    "params_doc": _params_doc(cls.Params),
                    "params": parameters_of(cls.Params),
                }
            )
        listing[kind] = entries
    return listing


def _format_param(row: dict[str, Any]) -> str:
    if row["required"]:
        return f"{row['name']}: {row['type']} (required)"
    return f"{row['name']}: {row['type']} = {row['default']!r}"


def format_listing(listing: dict[str, list[dict[str, Any]]]) -> str:
    """Human-readable listing: kind headers, then per plugin its doc line, origin and parameters."""
    lines: list[str] = []
    for kind, entries in listing.items():
        if lines:
            lines.append("")
        lines.append(f"{kind} ({len(entries)} registered)")
        for entry in entries:
            doc = f"  {entry['doc']}" if entry["doc"] else ""
            lines.append(f"  {entry['name']}{doc}")
            origin = entry["distribution"] or "(not from an entry point)"
            if entry["version"]:
                origin += f" {entry['version']}"
            lines.append(f"      from {origin}: {entry['class']}")
            if entry["params"]:
                for row in entry["params"]:
                    lines.append(f"      {_format_param(row)}")
            else:
                lines.append("      (no parameters)")
    return "\n".join(lines)


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="ei-plugins",
        description="List the registered plugins (built-in and installed), their parameters and origin.",
    )
    parser.add_argument(
        "--kind",
        action="append",
        metavar="KIND",
        help=f"only this kind (repeatable): {', '.join(KINDS)}",
    )
    parser.add_argument("--json", action="store_true", help="machine-readable output")
    return parser


def main(argv: list[str] | None = None) -> int:
    """Console-script entry point; returns the exit status (2 for a usage error, 1 for a broken plugin)."""
    parser = _parser()
    args = parser.parse_args(argv)
    kinds = None
    if args.kind:
        kinds = [_kind_name(k) for k in args.kind]
        for given, kind in zip(args.kind, kinds, strict=True):
            if kind not in KINDS:
                parser.error(f"unknown kind {given!r}; allowed kinds: {', '.join(KINDS)}")  # exits 2
    try:
        listing = describe_plugins(kinds)
    except PluginError as error:
        print(f"ei-plugins: {error}", file=sys.stderr)
        return 1
    if args.json:
        print(json.dumps(listing, indent=2))
    else:
        print(format_listing(listing))
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Typed configuration over nested frozen dataclasses: YAML files and ``--set key=value``.

A configuration is a tree of frozen dataclasses (e.g. ``camera``, ``robot``, ``spa``, ...;
pydantic dataclasses made by :func:`~taunav.config.section.config_section`, strict, so text
is converted here, never by the section).
Keys are dotted paths into it (``spa.alpha_s``). Values from YAML or the command line are
coerced to the field's declared type (bool, int, float, str, Enum by value, nested
dataclass from a mapping); an unknown key is a :class:`~taunav.errors.ConfigError` with a
"did you mean". Nothing falls back silently: a value that does not fit its field is an error.
"""

from __future__ import annotations

import dataclasses
import enum
import functools
import math
import types
import typing
from pathlib import Path
from typing import Any, TypeVar, cast

from taunav.errors import ConfigError, did_you_mean
from taunav.yamlio import load_yaml_file, parse_yaml_value

if typing.TYPE_CHECKING:
    import os
    from collections.abc import Iterable, Mapping

__all__ = [
    "apply_overrides",
    "config_keys",
    "config_to_dict",
    "load_overrides_file",
    "parse_set_options",
]

T = TypeVar("T")

_TRUE = frozenset({"true", "yes", "on", "1"})
_FALSE = frozenset({"false", "no", "off", "0"})


def _fields(obj: object) -> dict[str, dataclasses.Field[Any]]:
    return {f.name: f for f in dataclasses.fields(cast("Any", obj)) if f.init}


@functools.cache  # evaluating the annotations (Field(...) calls among them) is not free
def _hints(cls: type) -> dict[str, Any]:
    return typing.get_type_hints(cls)


def config_keys(config: object, *, prefix: str = "") -> list[str]:
    """All dotted leaf keys of a dataclass tree, sorted.

    Args:
        config: A dataclass instance.
        prefix: Prepended to every key (used in recursion).
    """
    keys: list[str] = []
    for name in _fields(config):
        value = getattr(config, name)
        key = f"{prefix}{name}"
        if dataclasses.is_dataclass(value) and not isinstance(value, type):
            keys.extend(config_keys(value, prefix=f"{key}."))
        else:
            keys.append(key)
    return sorted(keys)


def _coerce_union(key: str, value: Any, target: Any) -> Any:
    options = typing.get_args(target)
    if value is None and type(None) in options:
        return None
    errors = []
    for option in options:
        if option is type(None):
            continue
        try:
            return _coerce_scalar(key, value, option)
        except ConfigError as exc:
            errors.append(str(exc))
    raise ConfigError(errors[0] if errors else f"{key}: cannot use {value!r}")


def _coerce_tuple(key: str, value: Any, target: Any) -> tuple[Any, ...]:
    args = typing.get_args(target)
    if isinstance(value, str):
        value = parse_yaml_value(value, source=key, error=ConfigError)
    if not isinstance(value, (list, tuple)):
        msg = f"{key}: expected a list, got {value!r}"
        raise ConfigError(msg)
    if len(args) == 2 and args[1] is Ellipsis:
        if _is_dataclass_type(args[0]):
            # A list of sections (sensor.faults): each element's key path carries its index.
            return tuple(_coerce_dataclass(f"{key}[{i}]", v, args[0]) for i, v in enumerate(value))
        return tuple(_coerce_scalar(key, v, args[0]) for v in value)
    if len(args) != len(value):
        msg = f"{key}: expected {len(args)} values, got {len(value)}"
        raise ConfigError(msg)
    return tuple(_coerce_scalar(key, v, a) for v, a in zip(value, args, strict=True))


def _is_dataclass_type(target: Any) -> bool:
    return isinstance(target, type) and dataclasses.is_dataclass(target)


def _coerce_dataclass(key: str, value: Any, target: type) -> Any:
    """A dataclass made from a mapping of its fields (one element of a list of sections).

    Every field is coerced to its type like a section's key; an error from the class's own
    validation, which names the field (``duration_s: ...``), gets the key path in front.
    """
    if isinstance(value, target):
        return value
    if not isinstance(value, dict):
        msg = f"{key}: expected a mapping of {target.__name__} fields, got {value!r}"
        raise ConfigError(msg)
    fields = {f.name for f in dataclasses.fields(target) if f.init}
    hints = _hints(target)
    kwargs: dict[str, Any] = {}
    for name, item in value.items():
        if name not in fields:
            given = f"{key}.{name}"
            hint = did_you_mean(given, [f"{key}.{f}" for f in fields])
            msg = f"unknown configuration key '{given}'{hint}"
            raise ConfigError(msg)
        kwargs[name] = _coerce_scalar(f"{key}.{name}", item, hints[name])
    try:
        return target(**kwargs)
    except ConfigError as exc:
        msg = f"{key}.{exc}"
        raise ConfigError(msg) from exc
    except TypeError as exc:  # a required field is missing
        missing = sorted(
            f.name
            for f in dataclasses.fields(target)
            if f.init
            and f.name not in kwargs
            and f.default is dataclasses.MISSING
            and f.default_factory is dataclasses.MISSING
        )
        msg = f"{key}: missing {', '.join(missing) or 'a field'}; expected {target.__name__} fields"
        raise ConfigError(msg) from exc


def _coerce_enum(key: str, value: Any, target: type[enum.Enum]) -> enum.Enum:
    if isinstance(value, target):
        return value
    for member in target:
        if str(value).lower() in (str(member.value).lower(), member.name.lower()):
            return member
    valid = ", ".join(str(m.value) for m in target)
    hint = did_you_mean(value, [str(m.value) for m in target])
    msg = f"{key}: expected one of {valid}, got {value!r}{hint}"
    raise ConfigError(msg)


def _coerce_bool(key: str, value: Any) -> bool:
    if isinstance(value, bool):
        return value
    text = str(value).strip().lower()
    if text in _TRUE:
        return True
    if text in _FALSE:
        return False
    msg = f"{key}: expected true or false, got {value!r}"
    raise ConfigError(msg)


def _coerce_number(key: str, value: Any, *, integer: bool) -> float | int:
    what = "an integer" if integer else "a finite number"
    number = math.nan
    if not isinstance(value, bool):
        try:
            number = float(value)
        except (TypeError, ValueError, OverflowError):  # OverflowError: a 400-digit integer
            number = math.nan
    if not math.isfinite(number) or (integer and number != int(number)):
        msg = f"{key}: expected {what}, got {value!r}"
        raise ConfigError(msg)
    return int(number) if integer else number


def _coerce_scalar(key: str, value: Any, target: Any) -> Any:  # noqa: PLR0911  # type dispatch
    origin = typing.get_origin(target)
    if origin in (typing.Union, types.UnionType):
        return _coerce_union(key, value, target)
    if origin is tuple:
        return _coerce_tuple(key, value, target)
    if isinstance(target, type) and issubclass(target, enum.Enum):
        return _coerce_enum(key, value, target)
    if target is bool:
        return _coerce_bool(key, value)
    if target in (int, float):
        return _coerce_number(key, value, integer=target is int)
    if target is str and not isinstance(value, (dict, list)):
        return str(value)
    if target is Any or target is object:
        return value
    msg = f"{key}: cannot use {value!r} for a field of type {getattr(target, '__name__', target)}"
    raise ConfigError(msg)


def _nest(overrides: Mapping[str, Any]) -> dict[str, Any]:
    tree: dict[str, Any] = {}
    for dotted, value in overrides.items():
        parts = str(dotted).split(".")
        node = tree
        for part in parts[:-1]:
            child = node.setdefault(part, {})
            if not isinstance(child, dict):
                msg = f"{dotted}: '{part}' is set both as a value and as a section"
                raise ConfigError(msg)
            node = child
        if isinstance(value, dict):
            node.setdefault(parts[-1], {}).update(value)
        else:
            node[parts[-1]] = value
    return tree


def _apply(obj: T, tree: Mapping[str, Any], prefix: str) -> T:
    fields = _fields(obj)
    hints = _hints(cast("Any", type(obj)))
    changes: dict[str, Any] = {}
    for name, value in tree.items():
        key = f"{prefix}{name}"
        if name not in fields:
            options = [f"{prefix}{f}" for f in fields]
            msg = f"unknown configuration key '{key}'{did_you_mean(key, options)}"
            raise ConfigError(msg)
        current = getattr(obj, name)
        if dataclasses.is_dataclass(current) and not isinstance(current, type):
            if not isinstance(value, dict):
                msg = f"{key}: is a section; set its keys ({key}.<name>=...)"
                raise ConfigError(msg)
            changes[name] = _apply(current, value, f"{key}.")
        else:
            changes[name] = _coerce_scalar(key, value, hints[name])
    if not changes:
        return obj
    try:
        return cast("T", dataclasses.replace(cast("Any", obj), **changes))
    except ConfigError as exc:
        msg = f"{prefix.rstrip('.') or 'config'}: {exc}"
        raise ConfigError(msg) from exc
    except (TypeError, ValueError) as exc:
        msg = f"{prefix.rstrip('.') or 'config'}: {exc}"
        raise ConfigError(msg) from exc


def apply_overrides(config: T, overrides: Mapping[str, Any]) -> T:
    """Return ``config`` with ``overrides`` applied; the original is not changed.

    Args:
        config: A frozen dataclass tree.
        overrides: Dotted keys (``"spa.alpha_s"``) or nested mappings to values; string
            values are coerced to the field's type.

    Raises:
        ConfigError: For an unknown key (with a suggestion), a value of the wrong type, or a
            value the section's own validation rejects.
    """
    return _apply(config, _nest(overrides), "")


def parse_set_options(options: Iterable[str]) -> dict[str, Any]:
    """Parse ``KEY=VALUE`` strings (``--set``) into a mapping; values parsed as YAML scalars.

    Raises:
        ConfigError: If an option has no ``=`` or an empty key.
    """
    result: dict[str, Any] = {}
    for option in options:
        key, sep, raw = option.partition("=")
        if not sep or not key.strip():
            msg = f"--set {option!r}: expected KEY=VALUE, e.g. spa.alpha_s=0.4"
            raise ConfigError(msg)
        source = f"--set {key.strip()}"
        value = parse_yaml_value(raw, source=source, error=ConfigError) if raw.strip() else ""
        result[key.strip()] = value
    return result


def load_overrides_file(path: str | os.PathLike[str]) -> dict[str, Any]:
    """Read a YAML configuration file (nested sections or dotted keys) as overrides.

    Raises:
        ConfigError: If the file is missing, is not YAML, or is not a mapping.
    """
    file = Path(path)
    data = load_yaml_file(file, error=ConfigError, what="configuration")
    if data is None:
        return {}
    if not isinstance(data, dict):
        msg = f"{file}: expected a mapping of configuration sections, got {type(data).__name__}"
        raise ConfigError(msg)
    return data


def config_to_dict(config: object) -> dict[str, Any]:
    """A plain, YAML/JSON-ready nested dict of a dataclass tree (Enums by value)."""
    result: dict[str, Any] = {}
    for name in _fields(config):
        value = getattr(config, name)
        if dataclasses.is_dataclass(value) and not isinstance(value, type):
            result[name] = config_to_dict(value)
        elif isinstance(value, enum.Enum):
            result[name] = value.value
        elif isinstance(value, tuple):
            result[name] = [_plain(v) for v in value]
        else:
            result[name] = value
    return result


def _plain(value: object) -> object:
    """One element of a tuple field, YAML/JSON-ready (a section as a dict, an Enum by value)."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return config_to_dict(value)
    return value.value if isinstance(value, enum.Enum) else value

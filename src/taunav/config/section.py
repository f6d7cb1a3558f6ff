"""The mechanism of every configuration section: a frozen pydantic dataclass, one error type.

:func:`config_section` makes a class a pydantic v2 dataclass with the project's settings
(:data:`SECTION_CONFIG`): frozen, unknown keys refused, strict types (a bool is not a number, a
string not a number; :mod:`taunav.config.overrides` converts ``--set`` text and YAML values to
the declared type before a section sees them), finite numbers. A section stays a real
dataclass, so ``dataclasses.replace`` (which validates again) and ``dataclasses.fields`` work on
it.

The schema is written once, on the fields: the range in ``Annotated[float, Field(gt=0, le=60)]``
and the description in the docstring under the field (or ``Field(description=...)``).
docs/config.md (scripts/gen_docs.py) and the ROS parameter descriptions
(:mod:`taunav.ros.params`) read both from here, through :func:`field_description` and
:func:`field_range`.

Every pydantic ``ValidationError`` becomes a :class:`~taunav.errors.ConfigError` naming the key
(``SpaConfig.alpha_s``, ``camera.hfov_deg``), what was expected (the range) and the value given,
with a "did you mean" for an unknown key. A ConfigError raised by a section's own checks (a
``BeforeValidator`` or ``__post_init__``, for what spans fields) comes out unchanged.
"""

from __future__ import annotations

import ast
import dataclasses
import enum
import functools
import inspect
import itertools
import sys
import types
import typing
from typing import Any, Final, NamedTuple, TypeVar, cast, dataclass_transform

import annotated_types
import pydantic
import pydantic.dataclasses
from pydantic import ConfigDict, ValidationError

from taunav.errors import ConfigError, did_you_mean

if typing.TYPE_CHECKING:
    from collections.abc import Callable

    from pydantic.fields import FieldInfo
    from pydantic_core import ErrorDetails

__all__ = [
    "FINITE_NUMBER",
    "SECTION_CONFIG",
    "NumberWords",
    "config_section",
    "field_description",
    "field_range",
    "is_section",
    "section_fields",
]

T = TypeVar("T")

#: The pydantic settings of every section. Strict: lax mode would take ``True`` for 1, ``"0.4"``
#: for 0.4 and 2.0 for the integer 2; the override layer converts text itself, so a section
#: only ever sees typed values. Enum fields that take their value too say ``Field(strict=False)``.
#: Not ``use_attribute_docstrings``: pydantic would read every class's source at import (120 ms
#: of ``import taunav.config`` on the development machine); :func:`field_description` reads the
#: same docstrings when docs or ROS parameters ask for them.
SECTION_CONFIG: Final = ConfigDict(
    extra="forbid",
    strict=True,
    allow_inf_nan=False,
    revalidate_instances="never",
)


class NumberWords(NamedTuple):
    """How a section's messages call what a number field expects (its messages predate this).

    Attributes:
        type: For a value that is not a number (``"a number"``).
        finite: For NaN or an infinity.
        range: For a number out of its range.
        integer: For an integer field's value of the wrong type or out of its range.
    """

    type: str
    finite: str
    range: str
    integer: str = "an integer"


#: The words of most sections: ``expected a finite number > 0, got -1.0``.
FINITE_NUMBER: Final = NumberWords("a finite number", "a finite number", "a finite number")

_TYPE_ERRORS: Final = frozenset({"float_type", "float_parsing", "int_type", "int_parsing"})
_RANGE_ERRORS: Final = frozenset(
    {"greater_than", "greater_than_equal", "less_than", "less_than_equal", "int_from_float"}
)
_MISSING: Final = frozenset(
    {
        "missing",
        "missing_argument",
        "missing_keyword_only_argument",
        "missing_positional_only_argument",
    }
)


def section_fields(cls: type) -> dict[str, FieldInfo]:
    """The pydantic fields (FieldInfo: annotation, constraints, description) of a section."""
    return cast("dict[str, FieldInfo]", getattr(cls, "__pydantic_fields__", {}))


def is_section(cls: object) -> bool:
    """Whether ``cls`` is a class made by :func:`config_section`."""
    return isinstance(cls, type) and getattr(cls, "__taunav_section__", False) is True


def field_description(cls: type, name: str) -> str:
    """The description of a section's field: the docstring under it, "" when it has none."""
    info = section_fields(cls).get(name)
    if info is not None and info.description:
        return info.description
    return _field_docstrings(cls).get(name, "")


@functools.cache
def _module_tree(module: str) -> ast.Module | None:
    """The parsed source of a module, None when its source is not available."""
    try:
        source = inspect.getsource(sys.modules[module])
    except (KeyError, OSError, TypeError):
        return None
    return ast.parse(source)


@functools.cache
def _field_docstrings(cls: type) -> dict[str, str]:
    """``{field: docstring}`` of a class: each string literal right below a field."""
    tree = _module_tree(cls.__module__)
    if tree is None:
        return {}
    node: ast.AST = tree
    for part in cls.__qualname__.split("."):
        found = [
            n for n in ast.iter_child_nodes(node) if isinstance(n, ast.ClassDef) and n.name == part
        ]
        if not found:
            return {}
        node = found[0]
    docs: dict[str, str] = {}
    body = getattr(node, "body", [])
    for statement, after in itertools.pairwise(body):
        if (
            isinstance(statement, ast.AnnAssign)
            and isinstance(statement.target, ast.Name)
            and isinstance(after, ast.Expr)
            and isinstance(after.value, ast.Constant)
            and isinstance(after.value.value, str)
        ):
            docs[statement.target.id] = inspect.cleandoc(after.value.value)
    return docs


def _bounds(metadata: list[Any]) -> tuple[float | None, bool, float | None, bool]:
    """(low, low open, high, high open) of a field's annotated_types constraints."""
    low: float | None = None
    high: float | None = None
    low_open = high_open = False
    for item in metadata:
        if isinstance(item, annotated_types.Gt):
            low, low_open = float(cast("float", item.gt)), True
        elif isinstance(item, annotated_types.Ge):
            low, low_open = float(cast("float", item.ge)), False
        elif isinstance(item, annotated_types.Lt):
            high, high_open = float(cast("float", item.lt)), True
        elif isinstance(item, annotated_types.Le):
            high, high_open = float(cast("float", item.le)), False
    return low, low_open, high, high_open


def _bound_text(bound: float) -> str:
    """A bound as written: 60, 1000000, 0.5, 6.28319."""
    return str(int(bound)) if bound.is_integer() else f"{bound:g}"


def _range_text(metadata: list[Any]) -> str:
    """``in (0, 60]``, ``> 0``, ``<= 1`` or "" for a field's constraints."""
    low, low_open, high, high_open = _bounds(metadata)
    if low is not None and high is not None:
        left, right = "(" if low_open else "[", ")" if high_open else "]"
        return f"in {left}{_bound_text(low)}, {_bound_text(high)}{right}"
    if low is not None:
        return f"{'>' if low_open else '>='} {_bound_text(low)}"
    if high is not None:
        return f"{'<' if high_open else '<='} {_bound_text(high)}"
    return ""


def _unwrap(annotation: Any) -> tuple[Any, list[Any]]:
    """(type, constraints) of ``Annotated[X, Field(gt=0)]``, of ``... | None`` too."""
    annotation = _optional(annotation)
    if typing.get_origin(annotation) is not typing.Annotated:
        return annotation, []
    base, *extra = typing.get_args(annotation)
    metadata: list[Any] = []
    for entry in extra:
        metadata.extend(getattr(entry, "metadata", [entry]))
    return _optional(base), metadata


def _constraints(info: FieldInfo) -> tuple[Any, list[Any]]:
    """(type, constraints) of a field, whether the constraints sit outside ``| None`` or in."""
    base, metadata = _unwrap(info.annotation)
    return base, [*info.metadata, *metadata]


def _item(annotation: Any) -> tuple[Any, list[Any]]:
    """(type, constraints) of one element of ``tuple[Annotated[int, Field(ge=1)], ...]``."""
    args = typing.get_args(annotation)
    return _unwrap(args[0] if args else annotation)


def field_range(cls: type, name: str) -> str:
    """A field's range as written in docs: ``(0, 60]``, ``> 0``, ``[1, 100] each``, or ""."""
    info = section_fields(cls).get(name)
    if info is None:
        return ""
    annotation, metadata = _constraints(info)
    text = _range_text(metadata)
    if text:
        return text.removeprefix("in ")
    if typing.get_origin(annotation) is tuple:
        item = _range_text(_item(annotation)[1]).removeprefix("in ")
        return f"{item} each" if item else ""
    return ""


def _optional(annotation: Any) -> Any:
    """``X`` of ``X | None``; the annotation itself otherwise."""
    if typing.get_origin(annotation) in (typing.Union, types.UnionType):
        options = [a for a in typing.get_args(annotation) if a is not type(None)]
        if len(options) == 1:
            return options[0]
    return annotation


def _enum_type(annotation: Any) -> type[enum.Enum] | None:
    base = _optional(annotation)
    return base if isinstance(base, type) and issubclass(base, enum.Enum) else None


def _section_error(cls: type, prefix: str, words: NumberWords, error: ErrorDetails) -> Exception:
    """The ConfigError (or TypeError, for a missing argument) of one pydantic error."""
    kind, loc, value = error["type"], error["loc"], error["input"]
    cause = (error.get("ctx") or {}).get("error")
    if isinstance(cause, ConfigError):
        return cause
    if kind == "unexpected_positional_argument":  # what a plain dataclass raises, a TypeError
        return TypeError(f"{cls.__name__}(): too many positional arguments")
    if kind in _MISSING:
        return TypeError(f"{cls.__name__}(): missing required argument '{loc[0] if loc else ''}'")
    fields = section_fields(cls)
    if loc and isinstance(loc[0], int) and loc[0] < len(fields):  # a positional argument
        loc = (list(fields)[loc[0]], *loc[1:])
    name = str(loc[0]) if loc else ""
    where = f"{prefix}.{name}" if prefix else name
    where += "".join(f"[{part}]" for part in loc[1:] if isinstance(part, int))
    if kind == "unexpected_keyword_argument":
        hint = did_you_mean(name, fields) or f"; expected one of {', '.join(fields)}"
        return ConfigError(f"{where}: unknown key{hint}")
    info = fields.get(name)
    if info is None:
        return ConfigError(f"{where or cls.__name__}: {error['msg']}, got {value!r}")
    annotation, metadata = _constraints(info)
    if len(loc) > 1 and typing.get_origin(annotation) is tuple:
        annotation, metadata = _item(annotation)
    return _value_error(where, annotation, metadata, words, error)


def _value_error(
    where: str, annotation: Any, metadata: list[Any], words: NumberWords, error: ErrorDetails
) -> ConfigError:
    """The ConfigError of a value a field refuses (``where`` names it)."""
    kind, value = error["type"], error["input"]
    rng = _range_text(metadata)
    rng = f" {rng}" if rng else ""
    if kind in ("bool_type", "bool_parsing"):
        return ConfigError(f"{where}: expected true or false, got {value!r}")
    choices = _enum_type(annotation)
    if choices is not None:
        names = [str(m.value) for m in choices]
        hint = did_you_mean(value, names) if isinstance(value, str) else ""
        return ConfigError(f"{where}: expected one of {', '.join(names)}, got {value!r}{hint}")
    if annotation is int and (kind in _TYPE_ERRORS or kind in _RANGE_ERRORS):
        return ConfigError(f"{where}: expected {words.integer}{rng}, got {value!r}")
    if kind in _TYPE_ERRORS or kind in _RANGE_ERRORS or kind == "finite_number":
        word = words.type if kind in _TYPE_ERRORS else words.range
        if kind == "finite_number":
            word = words.finite
        shown = float(value) if type(value) is int and kind in _RANGE_ERRORS else value
        return ConfigError(f"{where}: expected {word}{rng}, got {shown!r}")
    if dataclasses.is_dataclass(annotation) and isinstance(annotation, type):
        return ConfigError(f"{where}: expected {annotation.__name__}, got {value!r}")
    return ConfigError(f"{where}: {error['msg'][0].lower()}{error['msg'][1:]}, got {value!r}")


@dataclass_transform(frozen_default=True, field_specifiers=(dataclasses.field, pydantic.Field))
def config_section(
    *, prefix: str | None = None, words: NumberWords = FINITE_NUMBER, kw_only: bool = False
) -> Callable[[type[T]], type[T]]:
    """Make a class a configuration section: a frozen, strict, validated pydantic dataclass.

    Args:
        prefix: What messages put before a field's name (``camera`` -> ``camera.hfov_deg``);
            None = the class's name (``SpaConfig.alpha_s``); "" = the field's name alone (an
            element of a list, whose caller puts the key path in front).
        words: How messages call an expected number (:class:`NumberWords`).
        kw_only: Fields are keyword-only.

    Returns:
        The decorator.
    """

    def wrap(cls: type[T]) -> type[T]:
        section = cast(
            "Any",
            pydantic.dataclasses.dataclass(frozen=True, kw_only=kw_only, config=SECTION_CONFIG)(
                cls
            ),
        )
        where = cls.__name__ if prefix is None else prefix
        validate = section.__init__

        @functools.wraps(validate)
        def __init__(self: object, *args: Any, **kwargs: Any) -> None:  # noqa: N807
            try:
                validate(self, *args, **kwargs)
            except ValidationError as exc:
                errors = exc.errors(include_url=False)
                raise _section_error(section, where, words, errors[0]) from None

        section.__init__ = __init__
        section.__taunav_section__ = True
        return cast("type[T]", section)

    return wrap

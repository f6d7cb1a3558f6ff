"""The one YAML reader of taunav: safe, refuses duplicate keys, one-line errors.

World files, ``--config`` files, ``--set`` values, sweep specs and camera calibration files
are all read here. Plain ``yaml.safe_load`` keeps the last of two equal keys without a word
(``alpha_s: 0.3`` ... ``alpha_s: 0.5`` silently means 0.5); this loader refuses them, naming
the file, the key and both lines. Syntax errors become one line ``file:line:column: ...``.
Errors are raised as the caller's class (:class:`~taunav.errors.WorldError` for worlds,
:class:`~taunav.errors.ConfigError` for configurations and sweeps,
:class:`~taunav.errors.InputError` for calibrations), given with ``error=``.

This module sits at the bottom of the package: it imports nothing of taunav but
:mod:`taunav.errors`, so any module may use it.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import yaml

if TYPE_CHECKING:
    import os

    from taunav.errors import TaunavError

__all__ = ["load_yaml_file", "load_yaml_text", "parse_yaml_value", "read_text_file"]

_MERGE_TAG = "tag:yaml.org,2002:merge"


class _DuplicateKeyError(yaml.constructor.ConstructorError):
    """A key appears twice in one mapping."""

    def __init__(self, key: Any, first: yaml.Mark, second: yaml.Mark) -> None:
        lines = f"lines {first.line + 1} and {second.line + 1}"
        super().__init__(None, None, f"key {key!r} appears twice ({lines})", second)


class _UniqueKeyLoader(yaml.SafeLoader):
    """Safe loader that refuses a key given twice in one mapping (YAML keeps the last)."""


def _construct_unique_mapping(loader: _UniqueKeyLoader, node: yaml.MappingNode) -> dict[Any, Any]:
    first_marks: dict[Any, yaml.Mark] = {}
    for key_node, _ in node.value:
        if key_node.tag == _MERGE_TAG:  # '<<: *base' then 'key: ...' overrides on purpose
            continue
        key = loader.construct_object(key_node)
        try:
            first = first_marks.get(key)
        except TypeError:  # unhashable: construct_mapping reports it
            continue
        if first is not None:
            raise _DuplicateKeyError(key, first, key_node.start_mark)
        first_marks[key] = key_node.start_mark
    return loader.construct_mapping(node)


_UniqueKeyLoader.add_constructor(
    yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG,
    _construct_unique_mapping,
)


def _one_line(exc: yaml.YAMLError, *, source: str) -> str:
    mark = getattr(exc, "problem_mark", None)
    where = f"{source}:{mark.line + 1}:{mark.column + 1}" if mark is not None else source
    if isinstance(exc, _DuplicateKeyError):
        return f"{where}: {exc.problem}"
    problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
    return f"{where}: not valid YAML: {problem}"


def load_yaml_text(text: str, *, source: str, error: type[TaunavError]) -> Any:
    """Parse YAML ``text`` with the safe, duplicate-refusing loader.

    Args:
        text: The document.
        source: What to name in errors (the file path).
        error: The exception class to raise (the caller's: WorldError, ConfigError, ...).

    Returns:
        Plain Python data (dicts, lists, scalars); ``None`` for an empty document.

    Raises:
        TaunavError: Of class ``error``: ``source:line:column: not valid YAML: ...`` or
            ``source:line:column: key 'k' appears twice (lines 2 and 5)``.
    """
    try:
        return yaml.load(text, Loader=_UniqueKeyLoader)  # noqa: S506 (a SafeLoader subclass)
    except yaml.YAMLError as exc:
        raise error(_one_line(exc, source=source)) from None


def load_yaml_file(
    path: str | os.PathLike[str], *, error: type[TaunavError], what: str = "file"
) -> Any:
    """Read and parse a UTF-8 YAML file with :func:`load_yaml_text`.

    Args:
        path: The file.
        error: The exception class to raise.
        what: What the file is, for the "cannot read" message (e.g. ``"sweep spec"``).

    Raises:
        TaunavError: Of class ``error``, if the file cannot be read or is not valid YAML.
    """
    text = read_text_file(path, error=error, what=what)
    return load_yaml_text(text, source=str(Path(path)), error=error)


def read_text_file(
    path: str | os.PathLike[str], *, error: type[TaunavError], what: str = "file"
) -> str:
    """The UTF-8 text of a file, or one line naming the file and why it cannot be read.

    Args:
        path: The file.
        error: The exception class to raise.
        what: What the file is (e.g. ``"camera calibration"``).

    Raises:
        TaunavError: Of class ``error``: ``path: cannot read the <what> (reason)``.
    """
    file = Path(path)
    try:
        return file.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else exc
        msg = f"{file}: cannot read the {what} ({reason})"
        raise error(msg) from None


def parse_yaml_value(raw: str, *, source: str, error: type[TaunavError]) -> Any:
    """Parse a command-line value (``--set key=VALUE``) as YAML; keep it as text if not YAML.

    ``0.5`` becomes a float, ``[1, 2]`` a list, ``corridor`` stays a string, ``[1, 2`` too (the
    caller's validation names the key). Duplicate keys (``{a: 1, a: 2}``) are refused.

    Args:
        raw: The value as typed.
        source: What to name in errors (e.g. ``--set spa.alpha_s``).
        error: The exception class to raise.
    """
    try:
        return yaml.load(raw, Loader=_UniqueKeyLoader)  # noqa: S506 (a SafeLoader subclass)
    except _DuplicateKeyError as exc:
        raise error(_one_line(exc, source=source)) from None
    except yaml.YAMLError:
        return raw

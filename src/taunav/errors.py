"""Typed errors of taunav.

Every error the package raises on purpose derives from :class:`TaunavError`, so a caller (the
CLI, a ROS node) can catch one type and print one line. Messages name the file, field or value
and what was expected.
"""

from __future__ import annotations

import difflib
from typing import TYPE_CHECKING, Final

if TYPE_CHECKING:
    from collections.abc import Iterable

__all__ = [
    "SUGGEST_CUTOFF",
    "ConfigError",
    "InputError",
    "TaunavError",
    "WorldError",
    "did_you_mean",
]

#: Similarity (difflib ratio, 0..1) a known name needs to be suggested for a misspelt one.
#: 0.5 rather than difflib's 0.6 so that two-letter names get their neighbour (``y2`` ->
#: ``y1``: ratio 0.5, a region-of-interest key); longer names pass either way (``corridr`` ->
#: ``corridor``: 0.93, ``alpah_s`` -> ``alpha_s``: 0.86).
SUGGEST_CUTOFF: Final = 0.5


class TaunavError(Exception):
    """Base of every error raised on purpose by taunav."""


class ConfigError(TaunavError, ValueError):
    """A configuration key or value is unknown or outside its domain."""


class WorldError(TaunavError, ValueError):
    """A world file or world description is malformed."""


class InputError(TaunavError, ValueError):
    """An input (frame, file, message, command) cannot be used as given."""


def did_you_mean(name: object, options: Iterable[str]) -> str:
    """The one "did you mean" of taunav: a hint to append to an error about an unknown name.

    Args:
        name: The name given (a non-string key is compared as its ``str``).
        options: The names that would have been accepted.

    Returns:
        ``"; did you mean 'closest'?"`` for the most similar option (difflib ratio at least
        :data:`SUGGEST_CUTOFF`), or ``""`` when nothing is close.
    """
    close = difflib.get_close_matches(str(name), list(options), n=1, cutoff=SUGGEST_CUTOFF)
    return f"; did you mean '{close[0]}'?" if close else ""

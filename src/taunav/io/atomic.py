"""Atomic file writes: results appear whole or not at all.

Every file taunav writes goes through this module: a temporary file beside the target (so the
final ``os.replace`` is atomic), given the mode a plain ``open`` would (0666 less the umask,
where ``tempfile.mkstemp`` alone leaves 0600), removed again on failure.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from collections.abc import Iterator

__all__ = [
    "atomic_path",
    "new_temp_beside",
    "readable_by_all",
    "write_bytes_atomic",
    "write_text_atomic",
]


def readable_by_all(path: str | os.PathLike[str]) -> None:
    """Give a mkstemp file (mode 0600) the mode a plain ``open`` would: 0666 less the umask."""
    umask = os.umask(0)
    os.umask(umask)
    Path(path).chmod(0o666 & ~umask)


def new_temp_beside(path: str | os.PathLike[str], *, suffix: str | None = None) -> Path:
    """Create an empty temporary file beside ``path`` (mode 0666 less the umask); return it.

    For writers that keep the file open across calls (e.g. :class:`taunav.io.video.VideoWriter`)
    and rename it onto ``path`` themselves; everything else uses :func:`atomic_path`. The caller
    removes the file if it does not rename it.

    Args:
        path: Final destination. Its parent directory is created if missing.
        suffix: Suffix of the temporary file (default: the destination's), for writers that
            choose the format from the file name.
    """
    final = Path(path)
    final.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp_name = tempfile.mkstemp(
        prefix=f".{final.name}.",
        suffix=final.suffix if suffix is None else suffix,
        dir=final.parent,
    )
    os.close(fd)
    try:
        readable_by_all(tmp_name)
    except BaseException:
        Path(tmp_name).unlink(missing_ok=True)
        raise
    return Path(tmp_name)


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str], *, suffix: str | None = None) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; rename it onto ``path`` if the block succeeds.

    The temporary file lives in the same directory, so the final ``os.replace`` is atomic.
    On an exception the temporary file is removed and ``path`` is left untouched.

    Args:
        path: Final destination. Its parent directory is created if missing.
        suffix: Suffix of the temporary file (default: the destination's), for writers that
            choose the format from the file name (e.g. OpenCV's VideoWriter).
    """
    tmp = new_temp_beside(path, suffix=suffix)
    try:
        yield tmp
        tmp.replace(path)
    finally:
        tmp.unlink(missing_ok=True)


def write_bytes_atomic(path: str | os.PathLike[str], data: bytes) -> None:
    """Write ``data`` to ``path`` atomically."""
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)


def write_text_atomic(path: str | os.PathLike[str], text: str) -> None:
    """Write ``text`` (UTF-8) to ``path`` atomically."""
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")

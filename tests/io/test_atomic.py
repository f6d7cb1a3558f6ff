"""Every writer goes through taunav.io.atomic: mode 0666 & ~umask, nothing left on failure."""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pytest

from taunav.experiments.reproduce.figures import save_figure
from taunav.experiments.reproduce.report import write_report
from taunav.io.atomic import atomic_path, write_bytes_atomic, write_text_atomic
from taunav.io.video import VideoWriter

if TYPE_CHECKING:
    import io
    from collections.abc import Callable, Iterator


class _FakeFigure:
    """Enough of a matplotlib Figure for the figure writers: ``savefig`` into a buffer."""

    def savefig(self, buffer: io.BytesIO, **_: Any) -> None:
        buffer.write(b"\x89PNG fake")


def _text(path: Path) -> None:
    write_text_atomic(path, "text")


def _bytes(path: Path) -> None:
    write_bytes_atomic(path, b"bytes")


def _atomic_path(path: Path) -> None:
    with atomic_path(path) as tmp:
        tmp.write_text("block")


def _video(path: Path) -> None:
    with VideoWriter(path, fps=10.0, size_px=(32, 16)) as writer:
        writer.write(np.zeros((16, 32), np.uint8))


def _reproduce_report(path: Path) -> None:
    assert write_report([], out_dir=path.parent, fast=True) == path


def _reproduce_figure(path: Path) -> None:
    save_figure(_FakeFigure(), path)


def _lagrangian_figure(path: Path) -> None:
    save_figure(_FakeFigure(), path, tight=False)


WRITERS: dict[str, tuple[Callable[[Path], None], str]] = {
    "write_text_atomic": (_text, "a.txt"),
    "write_bytes_atomic": (_bytes, "a.bin"),
    "atomic_path": (_atomic_path, "a.csv"),
    "VideoWriter": (_video, "camera.mp4"),
    "reproduce.write_report": (_reproduce_report, "REPORT.md"),
    "reproduce.save_figure": (_reproduce_figure, "fig.png"),
    "reproduce.save_figure(tight=False)": (_lagrangian_figure, "fig.png"),
}


@pytest.fixture
def umask() -> Iterator[Callable[[int], None]]:
    old = os.umask(0o022)
    os.umask(old)

    def set_umask(value: int) -> None:
        os.umask(value)

    yield set_umask
    os.umask(old)


@pytest.mark.parametrize("name", sorted(WRITERS))
@pytest.mark.parametrize(("mask", "mode"), [(0o022, 0o644), (0o077, 0o600), (0o002, 0o664)])
def test_written_file_mode_follows_umask(
    tmp_path: Path, umask: Callable[[int], None], name: str, mask: int, mode: int
) -> None:
    writer, file_name = WRITERS[name]
    path = tmp_path / "out" / file_name
    umask(mask)
    writer(path)
    assert path.is_file()
    assert path.stat().st_mode & 0o777 == mode
    assert [p.name for p in path.parent.iterdir()] == [file_name]


@pytest.mark.parametrize("name", sorted(WRITERS))
def test_nothing_left_behind_on_failure(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, name: str
) -> None:
    writer, file_name = WRITERS[name]
    path = tmp_path / file_name

    def refuse(self: Path, target: object) -> Path:
        raise OSError(f"refused rename of {self} onto {target}")

    monkeypatch.setattr(Path, "replace", refuse)
    with pytest.raises(OSError, match="refused rename"):
        writer(path)
    assert list(tmp_path.iterdir()) == []


def test_failed_block_keeps_the_old_file(tmp_path: Path) -> None:
    path = tmp_path / "a.bin"
    write_bytes_atomic(path, b"old")
    with pytest.raises(TypeError):
        write_bytes_atomic(path, "not bytes")  # type: ignore[arg-type]
    assert path.read_bytes() == b"old"
    assert [p.name for p in tmp_path.iterdir()] == ["a.bin"]

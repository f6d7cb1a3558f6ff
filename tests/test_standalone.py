"""The repository stands alone: no tracked file names a path outside it.

A fresh clone with nothing beside it must pass its tests, so no code, test, doc or generated
report may point at the data or notes that sit beside the checkout on a development machine.
"""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent

# Built by concatenation so that this file does not contain them itself.
NEEDLES = (".." + "/shared", "000_871a" + "48b95f473c4a")

# Real data copied in with its licence (tests/data/README.md); not ours to edit.
SKIPPED_PREFIXES = ("tests/data/",)


def tracked_files() -> list[str]:
    if shutil.which("git") is None or not (ROOT / ".git").exists():
        pytest.skip("not a git checkout")
    out = subprocess.run(
        ["git", "ls-files", "-z"], cwd=ROOT, check=True, capture_output=True
    ).stdout
    return [name for name in out.decode("utf-8").split("\0") if name]


def text_of(path: Path) -> str | None:
    """The file's text, or None for a binary (or missing, e.g. deleted but not staged) file."""
    try:
        data = path.read_bytes()
    except (FileNotFoundError, IsADirectoryError):
        return None
    if b"\0" in data:
        return None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        return None


def test_no_tracked_file_names_a_path_outside_the_repository() -> None:
    files = tracked_files()
    assert files, "git ls-files listed nothing"
    hits = []
    for name in files:
        if name.startswith(SKIPPED_PREFIXES):
            continue
        text = text_of(ROOT / name)
        if text is None:
            continue
        hits.extend(
            f"{name}:{number}: {needle}"
            for number, line in enumerate(text.splitlines(), start=1)
            for needle in NEEDLES
            if needle in line
        )
    assert not hits, "paths outside the repository:\n" + "\n".join(hits)


def test_the_test_data_is_tracked() -> None:
    files = set(tracked_files())
    for name in (
        "tests/data/README.md",
        "tests/data/gazebo-worlds/LICENSE",
        "tests/data/gazebo-worlds/corridor.world",
        "tests/data/middlebury/RubberWhale/flow10.flo",
        "tests/data/middlebury/Dimetrodon/frame10.png",
    ):
        assert name in files, f"{name} is not committed"

"""The ``written`` fixture: the same five samples in each kind of bag."""

from __future__ import annotations

from typing import TYPE_CHECKING

import pytest

from .support import WRITERS, samples

if TYPE_CHECKING:
    from pathlib import Path


@pytest.fixture(params=sorted(WRITERS))
def written(request, tmp_path: Path) -> Path:
    write, name = WRITERS[request.param]
    path = tmp_path / name
    assert write(path, samples()) == 5
    return path

"""The ``hand_written`` fixture: the hand-written world imported, with every warning it gives."""

from __future__ import annotations

import warnings
from typing import TYPE_CHECKING

import pytest

from taunav.sim.sdf import world_dict_from_sdf

from .support import HAND_WRITTEN, write

if TYPE_CHECKING:
    from pathlib import Path


@pytest.fixture
def hand_written(tmp_path: Path) -> tuple[dict, list[warnings.WarningMessage]]:
    path = write(tmp_path, HAND_WRITTEN)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        data = world_dict_from_sdf(path)
    return data, list(caught)

"""Per-episode sweep metrics (taunav.experiments.sweep.task): the signed offset and crossings."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from taunav.errors import InputError
from taunav.experiments.sweep import centreline_crossings, signed_centreline_offset_m


def test_signed_offset_is_positive_on_the_left() -> None:
    # Centreline up +y: (0.3, 5) is 0.3 m to its right, (-0.2, 5) 0.2 m to its left.
    offsets = signed_centreline_offset_m(np.array([[0.3, 5.0], [-0.2, 5.0]]), [[0, 0], [0, 10]])
    assert offsets.tolist() == pytest.approx([-0.3, 0.2])
    # L-shaped line turning left at (0, 10): (-5, 10.4) is 0.4 m left of the second leg (-x).
    l_line = np.array([[0.0, 0.0], [0.0, 10.0], [-10.0, 10.0]])
    assert signed_centreline_offset_m(np.array([[-5.0, 10.4]]), l_line)[0] == pytest.approx(-0.4)
    assert signed_centreline_offset_m(np.array([[-5.0, 9.7]]), l_line)[0] == pytest.approx(0.3)


def test_crossing_pins() -> None:
    line = np.array([[0.0, -1.0], [0.0, 20.0]])
    y = np.linspace(0.0, 15.0, 400)
    # 0.3 cos(t) over one period: right, left, right -> 2 crossings.
    wave = np.column_stack([0.3 * np.cos(np.linspace(0, 2 * np.pi, 400)), y])
    assert centreline_crossings(wave, line) == 2
    # Exponential approach from 0.4 m without overshoot: none.
    approach = np.column_stack([0.4 * np.exp(-np.linspace(0, 6, 400)), y])
    assert centreline_crossings(approach, line) == 0
    # Wandering inside the dead band after the approach: still none.
    noisy = approach.copy()
    noisy[200:, 0] = 0.03 * np.sin(np.linspace(0, 40, 200))
    assert centreline_crossings(noisy, line) == 0
    assert centreline_crossings(noisy, line, deadband_m=0.0) > 10
    with pytest.raises(InputError, match="deadband_m"):
        centreline_crossings(noisy, line, deadband_m=-1.0)


@given(st.lists(st.floats(-1.0, 1.0), min_size=1, max_size=60))
def test_crossings_do_not_depend_on_the_side(offsets: list[float]) -> None:
    line = np.array([[0.0, 0.0], [0.0, 100.0]])
    y = np.linspace(1.0, 99.0, len(offsets))
    right = np.column_stack([offsets, y])
    left = np.column_stack([-np.asarray(offsets), y])
    count = centreline_crossings(right, line)
    assert count == centreline_crossings(left, line)
    assert 0 <= count < max(1, len(offsets))

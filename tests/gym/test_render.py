"""The top-down inset draws moving objects where they are at the frame's time."""

from __future__ import annotations

import numpy as np

from taunav.experiments.movers import mover_worlds
from taunav.gym.render import _MOVER_RGB, TopDownInset
from taunav.sim.world import Pose2D, load_world

POSE = Pose2D(0.0, 0.0, 0.0)


def _mover_columns(image: np.ndarray) -> np.ndarray:
    """Columns of the inset holding a mover pixel."""
    hits = np.all(image == np.array(_MOVER_RGB, dtype=np.uint8), axis=2)
    return np.flatnonzero(hits.any(axis=0))


def test_a_crossing_pillar_is_drawn_where_it_is() -> None:
    # cross-d3-v1: a pillar pingpongs from x = -1.5 to +1.5 m at 1 m/s, so at t = 0 it is at
    # the left end and at t = 3 s at the right end: its pixels move right by 3 m of map.
    inset = TopDownInset(mover_worlds()["cross-d3-v1"], side_px=120)
    start, end = inset.draw(POSE, t_s=0.0), inset.draw(POSE, t_s=3.0)
    left, right = _mover_columns(start), _mover_columns(end)
    assert left.size
    assert right.size
    assert right.mean() > left.mean() + 10.0
    np.testing.assert_array_equal(inset.draw(POSE, t_s=3.0), end)  # the same time, the same map


def test_a_box_mover_is_drawn_and_a_static_world_ignores_the_time() -> None:
    assert _mover_columns(TopDownInset(mover_worlds()["oncoming-box"], side_px=120).draw(POSE)).size
    static = TopDownInset(load_world("corridor"), side_px=120)
    np.testing.assert_array_equal(static.draw(POSE, t_s=0.0), static.draw(POSE, t_s=7.0))
    assert not _mover_columns(static.draw(POSE)).size

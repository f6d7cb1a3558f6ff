"""The 2.5D ray caster: kernels, paired casts and the compiled scene (taunav.sim.raycast)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from taunav.sim import raycast as rc

from .camera_support import uniform, world_with


@settings(max_examples=60, deadline=None)
@given(
    n=st.integers(1, 12),
    seed=st.integers(0, 2**16),
    theta=st.floats(-math.pi, math.pi),
)
def test_paired_casts_are_the_diagonal_of_the_full_casts(n: int, seed: int, theta: float) -> None:
    rng = np.random.default_rng(seed)
    origin = rng.uniform(-1.0, 1.0, 2)
    dirs = rc.ray_directions(rng.uniform(-2.0, 2.0, n), theta)
    p0 = rng.uniform(-5.0, 5.0, (n, 2))
    edge = rng.uniform(-5.0, 5.0, (n, 2))
    full = rc.intersect_segments(origin, dirs, p0, edge)
    np.testing.assert_array_equal(rc.intersect_segments_paired(origin, dirs, p0, edge),
                                  np.diagonal(full))  # fmt: skip
    centres = rng.uniform(-5.0, 5.0, (n, 2))
    radii = rng.uniform(0.05, 2.0, n)
    full = rc.intersect_circles(origin, dirs, centres, radii)
    np.testing.assert_array_equal(rc.intersect_circles_paired(origin, dirs, centres, radii),
                                  np.diagonal(full))  # fmt: skip


def test_compile_scene_numbers_walls_then_boxes_then_pillars() -> None:
    world = world_with(
        walls=[{"points": [[1.0, 0.0], [2.0, 0.0], [2.0, 1.0]], "height_m": 2.0}],
        boxes=[{"center": [5.0, 0.0], "size_m": [1.0, 2.0], "height_m": 0.5}],
        pillars=[{"center": [0.0, 5.0], "radius_m": 0.25, "height_m": 3.0}],
        ceiling={"texture": uniform(60), "height_m": 1.5},
    )
    scene, layouts, names = rc.compile_scene(world)
    assert names == ("walls[0]", "boxes[0]", "pillars[0]")
    # The wall's two segments, the box's four closed sides, then the pillar's circle.
    assert scene.n_segments == 6
    assert scene.surface_id.tolist() == [0, 0, 1, 1, 1, 1, 2]
    assert scene.seg_u0[:2].tolist() == [0.0, 1.0]
    assert scene.height_m.tolist() == [2.0, 2.0, 0.5, 0.5, 0.5, 0.5, 3.0]
    assert scene.visible_height_m.tolist() == [1.5, 1.5, 0.5, 0.5, 0.5, 0.5, 1.5]
    assert scene.ceiling_m == 1.5
    assert [layout.extent_u_m for layout in layouts] == pytest.approx([2.0, 6.0, 0.5 * math.pi])
    assert [layout.closed for layout in layouts] == [False, True, True]
    # Up the y axis from the origin only the pillar is met, 5 - 0.25 m ahead.
    origin = np.zeros(2)
    dirs = rc.ray_directions(np.array([0.0]), math.pi / 2)
    depth = scene.depths(origin, dirs)
    assert depth.shape == (1, 7)
    assert depth[0, 6] == pytest.approx(4.75)
    assert np.all(np.isinf(depth[0, :6]))
    paired = scene.pairing(np.array([6, 0, -1])).depths(origin, np.repeat(dirs, 3, axis=0))
    assert paired.tolist() == [depth[0, 6], np.inf, np.inf]

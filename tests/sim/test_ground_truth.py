"""Ground truth behind rendered frames: depth, surface ids, world points, geometric tau."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from taunav.errors import InputError
from taunav.sim.camera import project_points
from taunav.sim.ground_truth import (
    CEILING_ID,
    FLOOR_ID,
    SKY_ID,
    background_truth,
    cast_rays,
    geometric_tau_s,
)
from taunav.sim.raycast import compile_scene
from taunav.sim.renderer import Renderer
from taunav.sim.world import Pose2D

from .camera_support import AHEAD, ROUND, uniform, world_with

# -- geometric time-to-transit (eq. 3.2) --------------------------------------------------------


def test_geometric_tau_pins() -> None:
    # A point straight ahead at d = 4 m, approached at 2 m/s: tau = d / v = 2 s.
    assert geometric_tau_s(AHEAD, 2.0, [4.0, 0.0]).tolist() == [2.0]
    # 1 m to the left and 2 m ahead at 1 m/s: eq. 3.2 ignores the lateral offset, tau = 2 s.
    assert geometric_tau_s(AHEAD, 1.0, [[2.0, 1.0]]).tolist() == [2.0]
    # Facing +y from (1, 1): the point (0, 4) is 3 m ahead (and 1 m to the left); v = 1.5 m/s.
    north = Pose2D(1.0, 1.0, math.pi / 2)
    assert geometric_tau_s(north, 1.5, [[0.0, 4.0, 2.0]])[0] == pytest.approx(2.0)
    # Behind the robot, or reversing towards it: negative.
    assert geometric_tau_s(AHEAD, 1.0, [[-3.0, 0.0]])[0] == -3.0
    assert geometric_tau_s(AHEAD, -1.0, [[3.0, 0.0]])[0] == -3.0


@pytest.mark.parametrize("speed", [0.0, math.nan, math.inf])
def test_geometric_tau_needs_a_speed(speed: float) -> None:
    with pytest.raises(InputError, match="speed_mps: expected a finite non-zero speed"):
        geometric_tau_s(AHEAD, speed, [[1.0, 0.0]])


def test_geometric_tau_rejects_bad_points() -> None:
    with pytest.raises(InputError, match="points_xy: expected finite coordinates"):
        geometric_tau_s(AHEAD, 1.0, [[math.nan, 0.0]])
    with pytest.raises(InputError, match=r"points_xy: expected shape \(N, 2\)"):
        geometric_tau_s(AHEAD, 1.0, [[1.0, 2.0, 3.0, 4.0]])


# -- per-pixel maps and exact rays --------------------------------------------------------------


def test_ground_truth_arrays(corridor_renderer: Renderer) -> None:
    pose = Pose2D(0.2, -6.0, math.pi / 2 + 0.1)
    truth = corridor_renderer.ground_truth(pose)
    sky = truth.surface_id == SKY_ID
    assert truth.depth_m.shape == (120, 188)
    assert np.all(np.isinf(truth.depth_m[sky]))
    assert np.all(np.isfinite(truth.depth_m[~sky]))
    assert np.all(truth.depth_m[~sky] > 0.0)
    assert np.all(np.isnan(truth.points_m[sky]))
    assert np.all(np.isfinite(truth.points_m[~sky]))
    assert not truth.depth_m.flags.writeable
    # Points on the walls lie on x = +-1.85 between z = 0 and 2.5, floor points at z = 0.
    walls = (truth.surface_id == 0) | (truth.surface_id == 1)
    assert np.allclose(np.abs(truth.points_m[walls][:, 0]), 1.85)
    assert np.all((truth.points_m[walls][:, 2] >= 0.0) & (truth.points_m[walls][:, 2] <= 2.5))
    assert np.allclose(truth.points_m[truth.surface_id == FLOOR_ID][:, 2], 0.0, atol=1e-9)
    # Per-pixel tau is eq. 3.2 applied to the pixel's world point.
    tau = truth.geometric_tau_s(0.5)
    expected = geometric_tau_s(pose, 0.5, truth.points_m[~sky])
    assert np.allclose(tau[~sky], expected)
    assert np.all(np.isinf(tau[sky]))


def test_ray_hits_agree_with_the_per_pixel_maps() -> None:
    # Walls of two heights, a box and a pillar: exercises layer peeling against per-ray search.
    world = world_with(
        walls=[
            {"points": [[6.0, -6.0], [6.0, 6.0]], "height_m": 3.0, "texture": uniform(90)},
            {"points": [[1.0, 2.0], [4.0, 2.0]], "height_m": 1.0, "texture": uniform(120)},
        ],
        boxes=[{"center": [3.0, -0.5], "size_m": [0.4, 0.8], "yaw_deg": 30, "height_m": 0.7}],
        pillars=[{"center": [2.5, 0.8], "radius_m": 0.2, "height_m": 1.8}],
    )
    renderer = Renderer(world, ROUND)
    pose = Pose2D(0.0, 0.1, 0.05)
    truth = renderer.ground_truth(pose)
    rows, cols = np.mgrid[0:300, 0:400]
    hits = renderer.ray_hits(pose, cols.ravel(), rows.ravel())
    assert np.array_equal(hits.surface_id.reshape(300, 400), truth.surface_id)
    finite = np.isfinite(truth.depth_m)
    assert np.allclose(hits.depth_m.reshape(300, 400)[finite], truth.depth_m[finite])
    assert set(np.unique(truth.surface_id)) == {SKY_ID, FLOOR_ID, 0, 1, 2, 3}


@settings(max_examples=40, deadline=None)
@given(
    x=st.floats(-1.2, 1.2),
    y=st.floats(-8.0, 6.0),
    heading=st.floats(-math.pi, math.pi),
    col=st.floats(0.0, 187.0),
    row=st.floats(0.0, 119.0),
)
def test_world_points_project_back_to_their_pixel(
    corridor_renderer: Renderer, x: float, y: float, heading: float, col: float, row: float
) -> None:
    pose = Pose2D(x, y, heading)
    point = corridor_renderer.ground_truth(pose).world_point(col, row)
    if np.all(np.isnan(point)):
        return  # sky
    x_px, y_px, depth = project_points(corridor_renderer.camera, pose, point[None, :])
    assert depth[0] > 0.0
    assert x_px[0] == pytest.approx(col, abs=1e-7)
    assert y_px[0] == pytest.approx(row, abs=1e-7)


def test_ray_hits_validation(corridor_renderer: Renderer) -> None:
    with pytest.raises(InputError, match="ray_hits: expected finite x_px, y_px of one shape"):
        corridor_renderer.ray_hits(AHEAD, [1.0, 2.0], [1.0])
    with pytest.raises(InputError, match="ray_hits"):
        corridor_renderer.ray_hits(AHEAD, [math.nan], [1.0])
    with pytest.raises(InputError, match=re.escape("surface_id: expected -3..1, got 7")):
        corridor_renderer.surface_kind(7)


def test_cast_rays_is_what_the_renderer_casts(corridor_renderer: Renderer) -> None:
    pose = Pose2D(0.2, -6.0, 1.6)
    cols, rows = [0.0, 93.5, 187.0, 10.25], [0.0, 59.5, 119.0, 80.0]
    scene, _, _ = compile_scene(corridor_renderer.world)
    hits = cast_rays(scene, corridor_renderer.camera, pose, cols, rows)
    expected = corridor_renderer.ray_hits(pose, cols, rows)
    np.testing.assert_array_equal(hits.depth_m, expected.depth_m)
    np.testing.assert_array_equal(hits.surface_id, expected.surface_id)
    np.testing.assert_array_equal(hits.points_m, expected.points_m)


def test_background_truth_rows() -> None:
    # ROUND: cy = 150, fy = 200, mounted at 0.3 m. Floor row r lies 0.3 * 200 / (r - 150) ahead;
    # row 150 is the horizon itself, sky under open sky.
    depth, ids = background_truth(ROUND, None)
    assert ids[:151].tolist() == [SKY_ID] * 151
    assert ids[151:].tolist() == [FLOOR_ID] * 149
    assert np.all(np.isinf(depth[:151]))
    assert depth[170] == pytest.approx(3.0)
    assert not depth.flags.writeable
    assert not ids.flags.writeable
    # Under a ceiling 2.5 m up, row r < 150 sees it (2.5 - 0.3) * 200 / (150 - r) ahead.
    depth, ids = background_truth(ROUND, 2.5)
    assert ids[10] == CEILING_ID
    assert depth[10] == pytest.approx(2.2 * 200 / 140)
    assert ids[150] == SKY_ID
    assert depth[170] == pytest.approx(3.0)

"""The renderer: geometry pins of walls, boxes, pillars and planes, and texture filtering."""

from __future__ import annotations

import dataclasses
import math
import re
from typing import TYPE_CHECKING

import numpy as np
import pytest

from taunav.errors import ConfigError
from taunav.sim.camera import CameraConfig
from taunav.sim.ground_truth import CEILING_ID, FLOOR_ID, SKY_ID, SurfaceKind
from taunav.sim.renderer import MipFilter, Renderer, RenderOptions
from taunav.sim.world import Pose2D, load_world

from .camera_support import AHEAD, FLOOR, ROUND, SKY, frontal_wall, uniform, world_with

if TYPE_CHECKING:
    from pathlib import Path


# -- options ------------------------------------------------------------------------------------


def test_bad_render_options() -> None:
    with pytest.raises(ConfigError, match=re.escape("render.sky_gray")):
        RenderOptions(sky_gray=300)
    with pytest.raises(ConfigError, match=re.escape("render.mip_filter")):
        RenderOptions(mip_filter="linear")  # type: ignore[arg-type]
    with pytest.raises(ConfigError, match=re.escape("render.max_layers")):
        RenderOptions(max_layers=0)


# -- geometry pins ------------------------------------------------------------------------------


@pytest.mark.parametrize(("distance_m", "height_m"), [(2.0, 1.3), (2.7, 1.9), (4.3, 2.5)])
def test_frontal_wall_rows_and_depth(distance_m: float, height_m: float) -> None:
    renderer = Renderer(frontal_wall(distance_m, height_m), ROUND)
    frame = renderer.render(AHEAD)
    truth = renderer.ground_truth(AHEAD)
    fy, cy, mount = ROUND.fy_px, ROUND.cy_px, ROUND.mount_height_m
    top = cy - (height_m - mount) * fy / distance_m
    bottom = cy + mount * fy / distance_m
    column = 200
    rows = np.flatnonzero(truth.surface_id[:, column] == 0)
    # Pixel centres inside [top, bottom] see the wall.
    assert rows[0] == math.ceil(top)
    assert rows[-1] == math.floor(bottom)
    assert np.all(truth.depth_m[rows, column] == pytest.approx(distance_m))
    assert np.all(truth.surface_id[: rows[0], column] == SKY_ID)
    assert np.all(truth.surface_id[rows[-1] + 1 :, column] == FLOOR_ID)
    # Rendered: wall gray inside, sky above, floor below, edge pixels mixed by coverage.
    inside = frame[rows[0] + 1 : rows[-1], column]
    assert np.all(inside == 50)
    assert np.all(frame[: math.floor(top + 0.5), column] == SKY)
    assert np.all(frame[math.floor(bottom + 0.5) + 1 :, column] == FLOOR)
    top_pixel = math.floor(top + 0.5)
    cover = top_pixel + 0.5 - top
    assert frame[top_pixel, column] == pytest.approx(cover * 50 + (1 - cover) * SKY, abs=1.0)
    bottom_pixel = math.floor(bottom + 0.5)
    cover = bottom - (bottom_pixel - 0.5)
    assert frame[bottom_pixel, column] == pytest.approx(cover * 50 + (1 - cover) * FLOOR, abs=1.0)


def test_wall_segment_appears_at_the_predicted_columns() -> None:
    # A wall 2.2 m ahead from y = -0.9 (right) to y = 1.5 (left): col = cx - fx * y / depth,
    # 200 - 200 * 1.5 / 2.2 = 63.64 at its left end and 200 + 200 * 0.9 / 2.2 = 281.82 at its
    # right end. Image left is the robot's left.
    world = world_with(walls=[{"points": [[2.2, -0.9], [2.2, 1.5]], "texture": uniform(50)}])
    renderer = Renderer(world, ROUND)
    truth = renderer.ground_truth(AHEAD)
    columns = np.flatnonzero(truth.surface_id[150] == 0)
    assert (columns[0], columns[-1]) == (64, 281)
    assert len(columns) == 281 - 64 + 1
    # The end pixels are mixed by coverage: pixel 64 spans [63.5, 64.5], the wall covers
    # 64.5 - 63.636 = 0.864 of it (against sky 200 in row 120: 0.864 * 50 + 0.136 * 200 = 70.4);
    # pixel 282 is covered over 281.818 - 281.5 = 0.318 (0.318 * 50 + 0.682 * 200 = 152.3).
    frame = renderer.render(AHEAD)
    assert frame[120, 60:67].tolist() == [200, 200, 200, 200, 70, 50, 50]
    assert frame[120, 279:286].tolist() == [50, 50, 50, 152, 200, 200, 200]


def test_rotated_pose_keeps_left_on_the_left() -> None:
    # Facing +y from (5, 5): a wall 3 m ahead spanning x = 5 .. 7 is entirely on the robot's
    # right (-x is left when facing +y), so it fills columns cx .. cx + fx * 2 / 3 = 333.3.
    world = world_with(
        walls=[{"points": [[5.0, 8.0], [7.0, 8.0]], "texture": uniform(50)}],
        start={"x": 5.0, "y": 5.0},
    )
    truth = Renderer(world, ROUND).ground_truth(Pose2D(5.0, 5.0, math.pi / 2))
    columns = np.flatnonzero(truth.surface_id[150] == 0)
    assert (columns[0], columns[-1]) == (200, 333)


def test_pillar_depth_and_silhouette() -> None:
    # Pillar of radius 0.5 m centred 4 m ahead: nearest point at depth 3.5 m; its silhouette
    # rays touch the circle at asin(r / D) from the axis, col = cx +- fx * tan(asin(0.125)).
    world = world_with(pillars=[{"center": [4.0, 0.0], "radius_m": 0.5, "texture": uniform(50)}])
    renderer = Renderer(world, ROUND)
    truth = renderer.ground_truth(AHEAD)
    assert truth.depth_m[150, 200] == pytest.approx(3.5)
    half = 200.0 * math.tan(math.asin(0.5 / 4.0))
    columns = np.flatnonzero(truth.surface_id[150] == 0)
    assert columns[0] == math.ceil(200 - half)
    assert columns[-1] == math.floor(200 + half)
    assert renderer.surface_kind(0) == (SurfaceKind.PILLAR, 0)


def test_wall_seen_above_a_nearer_box() -> None:
    # Box 0.6 m high with its face 2 m ahead, in front of a 2.5 m wall 5 m ahead, centre column:
    # box top row 150 - (0.6 - 0.3) * 200 / 2 = 120, box foot 150 + 0.3 * 200 / 2 = 180,
    # wall top 150 - (2.5 - 0.3) * 200 / 5 = 62. Rows 62..119 show the wall behind the box.
    world = world_with(
        walls=[{"points": [[5.0, -9.0], [5.0, 9.0]], "texture": uniform(160)}],
        boxes=[
            {"center": [2.25, 0.0], "size_m": [0.5, 1.0], "height_m": 0.6, "texture": uniform(30)}
        ],
    )
    renderer = Renderer(world, ROUND)
    frame, truth = renderer.render(AHEAD), renderer.ground_truth(AHEAD)
    ids = truth.surface_id[:, 200]
    assert np.all(ids[:62] == SKY_ID)
    assert np.all(ids[62:120] == 0)
    assert np.all(ids[120:181] == 1)
    assert np.all(ids[181:] == FLOOR_ID)
    assert np.all(frame[63:119, 200] == 160)
    assert np.all(frame[121:180, 200] == 30)
    assert truth.depth_m[100, 200] == pytest.approx(5.0)
    assert truth.depth_m[150, 200] == pytest.approx(2.0)
    assert renderer.surface_kind(1) == (SurfaceKind.BOX, 0)
    assert renderer.surface_names == ("walls[0]", "boxes[0]")


def test_ceiling_rows() -> None:
    # A ceiling 2.5 m up: row r above the horizon sees it at depth (2.5 - 0.3) * 200 / (150 - r).
    world = world_with(
        walls=[{"points": [[30.0, -30.0], [30.0, 30.0]], "height_m": 4.0, "texture": uniform(50)}],
        ceiling={"texture": uniform(60), "height_m": 2.5},
    )
    renderer = Renderer(world, ROUND)
    frame, truth = renderer.render(AHEAD), renderer.ground_truth(AHEAD)
    assert truth.surface_id[10, 200] == CEILING_ID
    assert truth.depth_m[10, 200] == pytest.approx(2.2 * 200 / 140)
    assert frame[10, 200] == 60
    # The wall is cut at the ceiling: its top is at row 150 - 2.2 * 200 / 30 = 135.3.
    assert np.flatnonzero(truth.surface_id[:, 200] == 0)[0] == 136
    assert not np.any(truth.surface_id == SKY_ID)
    assert renderer.surface_kind(CEILING_ID) == (SurfaceKind.CEILING, 0)


# -- rendering quality --------------------------------------------------------------------------


def test_rendering_is_deterministic(corridor_renderer: Renderer) -> None:
    pose = Pose2D(0.1, -7.0, 1.5)
    frame = corridor_renderer.render(pose)
    assert frame.dtype == np.uint8
    assert frame.shape == (120, 188)
    assert np.array_equal(frame, corridor_renderer.render(pose))
    again = Renderer(load_world("corridor"), CameraConfig(width_px=188, height_px=120))
    assert np.array_equal(frame, again.render(pose))
    # Different texture seeds draw a different corridor.
    world = load_world("corridor")
    texture = dataclasses.replace(world.walls[0].texture, seed=99)
    reseeded = dataclasses.replace(
        world, walls=(dataclasses.replace(world.walls[0], texture=texture), world.walls[1])
    )
    other = Renderer(reseeded, CameraConfig(width_px=188, height_px=120))
    assert not np.array_equal(frame, other.render(pose))


@pytest.mark.parametrize("mip_filter", list(MipFilter))
def test_fine_texture_far_away_is_filtered_not_aliased(mip_filter: MipFilter) -> None:
    # A checker of 1 cm cells 10 m ahead: one pixel spans 10 m / 208 px = 4.8 cm, about five
    # cells. Filtered, the wall is its mean gray (130) everywhere; sampled without prefiltering
    # every pixel would land on a dark (25) or light (235) cell at random.
    world = world_with(
        walls=[
            {
                "points": [[10.0, -5.0], [10.0, 5.0]],
                "texture": {"kind": "checker", "cell_m": 0.01},
            }
        ]
    )
    renderer = Renderer(world, CameraConfig(), options=RenderOptions(mip_filter=mip_filter))
    frame = renderer.render(AHEAD)
    truth = renderer.ground_truth(AHEAD)
    interior = (truth.surface_id == 0) & np.roll(truth.surface_id == 0, 2, axis=0)
    interior &= np.roll(truth.surface_id == 0, -2, axis=0)
    values = frame[interior].astype(float)
    assert values.size > 1000
    assert abs(values.mean() - 130.0) < 6.0
    assert values.std() < 6.0


def test_grazing_side_wall_is_filtered_along_u() -> None:
    # Looking along a side wall 1 m to the right with a 5 cm checker: beyond 5 m a pixel column
    # spans many cells along the wall, so each row of the checker averages to its mean (130)
    # and a small step forward must not make the far wall flicker. Sampling the finest level
    # instead gives full-contrast aliasing (std ~96, mean change ~25 per 8 mm step).
    world = world_with(
        walls=[
            {"points": [[1.0, -1.0], [1.0, 40.0]], "texture": {"kind": "checker", "cell_m": 0.05}}
        ]
    )
    renderer = Renderer(world, CameraConfig())
    pose = Pose2D(0.0, 0.0, math.pi / 2)
    first = renderer.render(pose).astype(float)
    second = renderer.render(Pose2D(0.0, 0.008, math.pi / 2)).astype(float)
    truth = renderer.ground_truth(pose)
    far = (truth.surface_id == 0) & (truth.depth_m > 5.0)
    assert far.sum() > 1000
    assert abs(float(first[far].mean()) - 130.0) < 5.0
    assert float(first[far].std()) < 8.0
    assert float(np.mean(np.abs(second - first)[far])) < 2.0


def test_sub_pixel_motion_renders_as_sub_pixel_shifts(tmp_path: Path) -> None:
    import cv2  # noqa: PLC0415

    # One dark disc on a 4 m wide poster 2 m ahead. Moving the robot 2.5 mm to its left shifts
    # the disc by fx * 0.0025 / 2 = 0.25 px to the right each frame (col = cx - fx * y / d).
    poster = np.full((64, 256), 230, dtype=np.uint8)
    cv2.circle(poster, (128, 32), 12, 20, -1, lineType=cv2.LINE_AA)
    cv2.imwrite(str(tmp_path / "poster.png"), poster)
    (tmp_path / "w.yaml").write_text(
        "name: poster\n"
        "walls: [{points: [[2.0, -2.0], [2.0, 2.0]], height_m: 1.0,\n"
        "         texture: {kind: image, path: poster.png, width_m: 4.0}}]\n"
        "start: {x: 0.0, y: 0.0}\n",
        encoding="utf-8",
    )
    renderer = Renderer(load_world(tmp_path / "w.yaml"), ROUND)
    centroids = []
    for k in range(9):
        frame = renderer.render(Pose2D(0.0, 0.0025 * k, 0.0)).astype(float)
        window = np.clip(230.0 - frame[90:170, 150:250], 0.0, None)  # wall rows only
        centroids.append(float((window.sum(axis=0) * np.arange(150, 250)).sum() / window.sum()))
    steps = np.diff(centroids)
    assert np.all(np.abs(steps - 0.25) < 0.03), steps


def test_textured_floor_and_ceiling_show_the_right_cells() -> None:
    # A 0.5 m checker floor: the cell (i, j) = (floor(y / 0.5), floor(x / 0.5)) is dark when
    # i + j is even. From (0.25, 0.25) facing +x, row 150 + 0.3 * 200 / F sees the floor F m
    # ahead: row 210 sees (1.25, 0.25), cell (0, 2), dark; row 190 sees (1.75, 0.25), light.
    world = world_with(
        walls=[{"points": [[20.0, -20.0], [20.0, 20.0]], "texture": uniform(50)}],
        floor={"texture": {"kind": "checker", "cell_m": 0.5}},
        ceiling={"texture": {"kind": "noise", "scale_m": 0.4, "seed": 2}, "height_m": 3.0},
        start={"x": 0.25, "y": 0.25},
    )
    renderer = Renderer(world, ROUND)
    pose = Pose2D(0.25, 0.25, 0.0)
    frame = renderer.render(pose)
    assert frame[210, 200] == 25
    assert frame[190, 200] == 235
    # Facing -x from (0.75, 0.25) the same floor point (1.25 - 1.0 = 0.25 m behind) is not seen,
    # but (-0.25, 0.25), 1 m ahead in cell (0, -1), is light.
    assert renderer.render(Pose2D(0.75, 0.25, math.pi))[210, 200] == 235
    # The ceiling is textured (not a flat colour) and seeded.
    ceiling = frame[:100]
    assert float(ceiling.std()) > 5.0
    assert np.array_equal(frame, Renderer(world, ROUND).render(pose))
    truth = renderer.ground_truth(pose)
    assert truth.surface_id[10, 200] == CEILING_ID
    assert truth.points_m[10, 200, 2] == pytest.approx(3.0)
    assert truth.points_m[210, 200].tolist() == pytest.approx([1.25, 0.25, 0.0])

"""Camera configuration, projection, rendering and ground truth (taunav.sim.camera)."""

from __future__ import annotations

import dataclasses
import math
import re
from typing import TYPE_CHECKING, Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from taunav.errors import ConfigError, InputError
from taunav.sim.camera import CameraConfig, CameraPreset, project_points
from taunav.sim.ground_truth import CEILING_ID, FLOOR_ID, SKY_ID, SurfaceKind, geometric_tau_s
from taunav.sim.renderer import MipFilter, Renderer, RenderOptions
from taunav.sim.world import Pose2D, World, load_world, world_from_dict

if TYPE_CHECKING:
    from pathlib import Path

# A camera with round numbers: fx = fy = 200 px, principal point (200, 150), mounted at 0.3 m.
ROUND = CameraConfig(width_px=400, height_px=300, focal_x_px=200.0)
SKY, FLOOR = 200, 100  # default sky gray and the floor gray used below
AHEAD = Pose2D(0.0, 0.0, 0.0)  # at the origin looking along +x


def _world(**changes: Any) -> World:
    data: dict[str, Any] = {
        "name": "pins",
        "floor": {"texture": {"kind": "uniform", "gray": FLOOR}},
        "start": {"x": 0.0, "y": 0.0},
    }
    data.update(changes)
    return world_from_dict(data)


def _uniform(gray: int) -> dict[str, Any]:
    return {"kind": "uniform", "gray": gray}


def _frontal_wall(distance_m: float, height_m: float, *, gray: int = 50) -> World:
    return _world(
        walls=[
            {
                "points": [[distance_m, -20.0], [distance_m, 20.0]],
                "height_m": height_m,
                "texture": _uniform(gray),
            }
        ]
    )


# -- configuration ------------------------------------------------------------------------------


def test_default_is_the_mynt_eye_s1030() -> None:
    camera = CameraConfig()
    assert (camera.width_px, camera.height_px, camera.hfov_deg) == (752, 480, 122.0)
    assert (camera.rate_hz, camera.mount_height_m) == (60.0, 0.3)
    # (752 / 2) / tan(61 deg) = 376 / 1.804048 = 208.420 px; square pixels; image centre.
    assert camera.fx_px == pytest.approx(208.4202, abs=1e-4)
    assert camera.fy_px == camera.fx_px
    assert (camera.cx_px, camera.cy_px) == (376.0, 240.0)
    assert camera.period_s == pytest.approx(1 / 60)
    assert camera.vfov_deg == pytest.approx(2 * math.degrees(math.atan(240 / camera.fx_px)))
    assert camera.camera_matrix().tolist() == [
        [camera.fx_px, 0.0, 376.0],
        [0.0, camera.fx_px, 240.0],
        [0.0, 0.0, 1.0],
    ]


def test_presets() -> None:
    assert CameraConfig.from_preset(CameraPreset.MYNT_S1030) == CameraConfig()
    realsense = CameraConfig.from_preset("realsense-d435i-rgb")
    # Thesis table 9.1: 1920x1080 at 30 fps, 64 deg horizontal field of view.
    assert (realsense.width_px, realsense.height_px) == (1920, 1080)
    assert (realsense.hfov_deg, realsense.rate_hz) == (64.0, 30.0)
    custom = CameraConfig.from_preset(CameraPreset.CUSTOM, width_px=320, height_px=240)
    assert (custom.width_px, custom.hfov_deg) == (320, 122.0)
    with pytest.raises(ConfigError, match=re.escape("camera.preset: expected one of mynt-s1030")):
        CameraConfig.from_preset("gopro")
    with pytest.raises(ConfigError, match=re.escape("camera.hfov: unknown key")):
        CameraConfig.from_preset("custom", hfov=90.0)


def test_replace_rederives_the_focal_length_and_overrides_win() -> None:
    narrow = dataclasses.replace(CameraConfig(), hfov_deg=90.0)
    assert narrow.fx_px == pytest.approx(376.0)  # tan(45 deg) = 1
    assert ROUND.fx_px == 200.0
    assert ROUND.fy_px == 200.0
    assert (ROUND.cx_px, ROUND.cy_px) == (200.0, 150.0)
    shifted = CameraConfig(principal_x_px=10.5, principal_y_px=-3.0, focal_y_px=150.0)
    assert (shifted.cx_px, shifted.cy_px, shifted.fy_px) == (10.5, -3.0, 150.0)


@pytest.mark.parametrize(
    ("fields", "expected"),
    [
        ({"hfov_deg": 180.0}, "camera.hfov_deg: expected a number in (0, 180), got 180.0"),
        ({"hfov_deg": "wide"}, "camera.hfov_deg: expected a number in (0, 180), got 'wide'"),
        ({"width_px": 0}, "camera.width_px: expected a number in (1, 16385), got 0"),
        ({"height_px": 100.5}, "camera.height_px: expected a whole number of pixels"),
        ({"rate_hz": math.inf}, "camera.rate_hz: expected a number > 0, got inf"),
        ({"mount_height_m": 0.0}, "camera.mount_height_m: expected a number > 0"),
        ({"focal_x_px": -1.0}, "camera.focal_x_px: expected a number > 0"),
        ({"width_px": True}, "camera.width_px: expected a number"),
    ],
)
def test_bad_camera_fields(fields: dict[str, Any], expected: str) -> None:
    with pytest.raises(ConfigError) as info:
        CameraConfig(**fields)
    assert expected in str(info.value)


def test_bad_render_options() -> None:
    with pytest.raises(ConfigError, match=re.escape("render.sky_gray")):
        RenderOptions(sky_gray=300)
    with pytest.raises(ConfigError, match=re.escape("render.mip_filter")):
        RenderOptions(mip_filter="linear")  # type: ignore[arg-type]
    with pytest.raises(ConfigError, match=re.escape("render.max_layers")):
        RenderOptions(max_layers=0)


# -- geometric time-to-transit (eq. 3.2) and projection ------------------------------------------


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


def test_project_points_sign_conventions() -> None:
    # 2 m ahead, 0.5 m to the LEFT (+y), 1.3 m up: col = 200 - 200 * 0.5 / 2 = 150 (image left),
    # row = 150 - 200 * (1.3 - 0.3) / 2 = 50 (image up).
    x_px, y_px, depth = project_points(ROUND, AHEAD, [[2.0, 0.5, 1.3], [-1.0, 0.0, 0.0]])
    assert x_px[0] == pytest.approx(150.0)
    assert y_px[0] == pytest.approx(50.0)
    assert depth.tolist() == [2.0, -1.0]
    assert math.isnan(x_px[1])
    assert math.isnan(y_px[1])


# -- geometry pins ------------------------------------------------------------------------------


@pytest.mark.parametrize(("distance_m", "height_m"), [(2.0, 1.3), (2.7, 1.9), (4.3, 2.5)])
def test_frontal_wall_rows_and_depth(distance_m: float, height_m: float) -> None:
    renderer = Renderer(_frontal_wall(distance_m, height_m), ROUND)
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
    world = _world(walls=[{"points": [[2.2, -0.9], [2.2, 1.5]], "texture": _uniform(50)}])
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
    world = _world(
        walls=[{"points": [[5.0, 8.0], [7.0, 8.0]], "texture": _uniform(50)}],
        start={"x": 5.0, "y": 5.0},
    )
    truth = Renderer(world, ROUND).ground_truth(Pose2D(5.0, 5.0, math.pi / 2))
    columns = np.flatnonzero(truth.surface_id[150] == 0)
    assert (columns[0], columns[-1]) == (200, 333)


def test_pillar_depth_and_silhouette() -> None:
    # Pillar of radius 0.5 m centred 4 m ahead: nearest point at depth 3.5 m; its silhouette
    # rays touch the circle at asin(r / D) from the axis, col = cx +- fx * tan(asin(0.125)).
    world = _world(pillars=[{"center": [4.0, 0.0], "radius_m": 0.5, "texture": _uniform(50)}])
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
    world = _world(
        walls=[{"points": [[5.0, -9.0], [5.0, 9.0]], "texture": _uniform(160)}],
        boxes=[
            {"center": [2.25, 0.0], "size_m": [0.5, 1.0], "height_m": 0.6, "texture": _uniform(30)}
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
    world = _world(
        walls=[{"points": [[30.0, -30.0], [30.0, 30.0]], "height_m": 4.0, "texture": _uniform(50)}],
        ceiling={"texture": _uniform(60), "height_m": 2.5},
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


# -- ground truth -------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def corridor_renderer() -> Renderer:
    return Renderer(load_world("corridor"), CameraConfig(width_px=188, height_px=120))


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
    world = _world(
        walls=[
            {"points": [[6.0, -6.0], [6.0, 6.0]], "height_m": 3.0, "texture": _uniform(90)},
            {"points": [[1.0, 2.0], [4.0, 2.0]], "height_m": 1.0, "texture": _uniform(120)},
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
    world = _world(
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
    world = _world(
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
    world = _world(
        walls=[{"points": [[20.0, -20.0], [20.0, 20.0]], "texture": _uniform(50)}],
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

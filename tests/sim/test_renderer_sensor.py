"""What the renderer does for sensor realism: shading, the distorting lens, the ideal profile.

Pins: the ideal (default) configuration renders bit for bit what the renderer did before the
sensor section existed; shading scales a surface by the documented factor; a distorted frame
shows a world point where OpenCV's projectPoints puts it, and its ground truth describes the
distorted frame's own pixels.
"""

from __future__ import annotations

import hashlib
import math
import re

import cv2
import numpy as np
import pytest

from taunav.config import RunConfig, run_config
from taunav.errors import ConfigError, InputError
from taunav.sim import camera as camera_module
from taunav.sim.camera import CameraConfig, Lens, project_points, undistort_pixels
from taunav.sim.env import NavEnv, make, make_from_config
from taunav.sim.renderer import Renderer, RenderOptions
from taunav.sim.world import Pose2D, World, load_world

from .camera_support import AHEAD, FLOOR, ROUND, uniform, world_with

SMALL = CameraConfig(width_px=188, height_px=120)

# -- the ideal profile is the renderer as it was ------------------------------------------------

#: sha256 (first 16 hex digits) of frames rendered at commit 5f4d652, before the sensor section
#: (``git archive 5f4d652 src`` and the same calls). Should a new OpenCV or numpy round
#: differently, recompute them from that tree, not from the current one.
BEFORE = {
    ("corridor", 188, 120): "caf5a049ee807c6b",
    ("l-turn", 188, 120): "c15cd043d21ff4f8",
    ("lab-u-turn", 376, 240): "d5189125b512027a",
    ("central-obstacle", 188, 120): "6338cbf0b4c3a2b9",
}
POSES = {
    "corridor": Pose2D(0.1, -5.0, math.pi / 2 + 0.1),
    "l-turn": Pose2D(7.0, 5.0, 2.0),
    "lab-u-turn": Pose2D(0.0, 4.5, 1.8),
    "central-obstacle": Pose2D(0.1, 8.0, 1.5),
}
#: Frames of `make("corridor", camera=SMALL)` from reset(seed=3) and 30 steps of (0.5, 0.3),
#: hashed together, at the same commit.
BEFORE_EPISODE = "8d9fd600a6138d57"


def digest(*frames: np.ndarray) -> str:
    hasher = hashlib.sha256()
    for frame in frames:
        hasher.update(frame.tobytes())
    return hasher.hexdigest()[:16]


@pytest.mark.parametrize(("world", "width", "height"), list(BEFORE))
def test_default_renders_are_the_old_renders_bit_for_bit(
    world: str, width: int, height: int
) -> None:
    camera = CameraConfig(width_px=width, height_px=height)
    config = run_config({"camera.width_px": width, "camera.height_px": height})
    old_path = Renderer(load_world(world), camera).render(POSES[world])
    assert digest(old_path) == BEFORE[(world, width, height)]
    # The run's path: the renderer make_from_config builds from the default (ideal) sensor.
    env = make_from_config(world, config)
    assert isinstance(env.renderer, Renderer)
    assert np.array_equal(env.renderer.render(POSES[world]), old_path)
    assert env.renderer.lens is None


def episode(env: NavEnv) -> list[np.ndarray]:
    obs, _ = env.reset(seed=3)
    frames = [obs]
    for _ in range(30):
        obs, *_ = env.step((0.5, 0.3))
        frames.append(obs)
    return frames


def test_default_episode_frames_are_the_old_ones_bit_for_bit() -> None:
    old_path = episode(make("corridor", camera=SMALL))
    assert digest(*old_path) == BEFORE_EPISODE
    config = run_config({"camera.width_px": 188, "camera.height_px": 120})
    assert config.sensor == RunConfig().sensor
    new_path = episode(make_from_config("corridor", config))
    assert all(np.array_equal(a, b) for a, b in zip(old_path, new_path, strict=True))


# -- shading ---------------------------------------------------------------------------------------


def wall_through(point: tuple[float, float], *, incidence_deg: float, gray: int = 200) -> World:
    """A long uniform wall through ``point`` whose normal is ``incidence_deg`` off the x axis."""
    angle = math.radians(incidence_deg)
    tangent = (-math.sin(angle), math.cos(angle))
    return world_with(
        walls=[
            {
                "points": [
                    [point[0] - 20 * tangent[0], point[1] - 20 * tangent[1]],
                    [point[0] + 20 * tangent[0], point[1] + 20 * tangent[1]],
                ],
                "height_m": 2.5,
                "texture": uniform(gray),
            }
        ]
    )


def centre_gray(world: World, options: RenderOptions) -> int:
    """The gray of the principal column's ray at the horizon row, looking along +x."""
    return int(Renderer(world, ROUND, options=options).render(AHEAD)[150, 200])


def test_shading_pin_incidence() -> None:
    # The principal column's ray meets the wall 2 m ahead, head-on or at 60 degrees incidence.
    # Documented gain (1 - s) + s cos(i) without falloff: 1 head-on, 1 - s / 2 at 60 degrees.
    options = RenderOptions(shading=0.5)
    head_on = centre_gray(wall_through((2.0, 0.0), incidence_deg=0.0), options)
    oblique = centre_gray(wall_through((2.0, 0.0), incidence_deg=60.0), options)
    assert head_on == 200
    assert oblique == pytest.approx(200 * 0.75, abs=1.0)
    assert oblique / head_on == pytest.approx(0.75, abs=0.006)
    # Without shading both are the texture's gray.
    assert centre_gray(wall_through((2.0, 0.0), incidence_deg=60.0), RenderOptions()) == 200


def test_shading_pin_distance_falloff() -> None:
    # Head-on at 2 m and 6 m with d0 = 4 m: gain 0.5 + 0.5 / (1 + d / 4) = 0.8333 and 0.7.
    options = RenderOptions(shading=0.5, shading_falloff_m=4.0)
    near = centre_gray(wall_through((2.0, 0.0), incidence_deg=0.0), options)
    far = centre_gray(wall_through((6.0, 0.0), incidence_deg=0.0), options)
    assert near == pytest.approx(200 * (0.5 + 0.5 / 1.5), abs=1.0)
    assert far == pytest.approx(200 * 0.7, abs=1.0)


def test_shading_of_the_floor_and_of_a_textured_floor() -> None:
    # Row 210 of ROUND sees the floor 1 m ahead (0.3 m below): distance sqrt(1 + 0.09), cos(i)
    # = 0.3 / distance, gain 0.5 + 0.5 cos(i) = 0.6437.
    distance = math.hypot(1.0, 0.3)
    gain = 0.5 + 0.5 * 0.3 / distance
    options = RenderOptions(shading=0.5)
    world = world_with(walls=[{"points": [[20.0, -20.0], [20.0, 20.0]], "texture": uniform(50)}])
    frame = Renderer(world, ROUND, options=options).render(AHEAD)
    assert frame[210, 200] == pytest.approx(FLOOR * gain, abs=1.0)
    # The floor nearer the camera is brighter: the light falls on it more steeply.
    assert frame[290, 200] > frame[210, 200] > frame[160, 200]
    # A textured floor (checker 0.5 m: dark 25 at row 210, light 235 at row 190) is shaded too.
    checker = world_with(
        walls=[{"points": [[20.0, -20.0], [20.0, 20.0]], "texture": uniform(50)}],
        floor={"texture": {"kind": "checker", "cell_m": 0.5}},
        ceiling={"texture": {"kind": "checker", "cell_m": 0.5}, "height_m": 3.0},
        start={"x": 0.25, "y": 0.25},
    )
    pose = Pose2D(0.25, 0.25, 0.0)
    plain = Renderer(checker, ROUND).render(pose)
    shaded = Renderer(checker, ROUND, options=options).render(pose)
    assert (plain[210, 200], plain[190, 200]) == (25, 235)
    assert shaded[210, 200] == pytest.approx(25 * gain, abs=1.0)
    gain_190 = 0.5 + 0.5 * 0.3 / math.hypot(1.5, 0.3)
    assert shaded[190, 200] == pytest.approx(235 * gain_190, abs=1.0)
    # The ceiling (2.7 m above the camera) is shaded by its own geometry.
    assert int(shaded[10, 200]) < int(plain[10, 200])


def test_bad_shading_options() -> None:
    with pytest.raises(ConfigError, match=re.escape("sensor.shading")):
        RenderOptions(shading=2.0)
    with pytest.raises(ConfigError, match=re.escape("sensor.shading_falloff_m")):
        RenderOptions(shading=0.5, shading_falloff_m=-1.0)


# -- the distorting lens -------------------------------------------------------------------------

#: A narrow camera with k1 alone, and ROUND's wide one with a strong barrel (k1 and k2).
NARROW_K1 = CameraConfig(
    width_px=400,
    height_px=300,
    focal_x_px=400.0,
    principal_x_px=200.0,
    principal_y_px=150.0,
    k1=-0.24,
)
WIDE_K1_K2 = CameraConfig(
    width_px=400,
    height_px=300,
    focal_x_px=200.0,
    principal_x_px=200.0,
    principal_y_px=150.0,
    k1=-0.24,
    k2=0.05,
)


def opencv_projection(camera: CameraConfig, points_m: np.ndarray) -> np.ndarray:
    """cv2.projectPoints of world points seen from AHEAD (camera frame: x right, y down)."""
    camera_frame = np.stack(
        [-points_m[:, 1], -(points_m[:, 2] - camera.mount_height_m), points_m[:, 0]], axis=1
    )
    image, _ = cv2.projectPoints(
        camera_frame,
        np.zeros(3),
        np.zeros(3),
        camera.camera_matrix(),
        np.asarray(camera.distortion, dtype=np.float64),
    )
    return np.asarray(image.reshape(-1, 2), dtype=np.float64)


@pytest.mark.parametrize("camera", [NARROW_K1, WIDE_K1_K2])
def test_projection_is_opencvs(camera: CameraConfig) -> None:
    points = np.array([[3.0, 1.0, 1.2], [2.0, -1.5, 0.0], [5.0, 0.5, 0.3], [1.5, 1.2, 0.9]])
    x_px, y_px, _ = project_points(camera, AHEAD, points)
    expected = opencv_projection(camera, points)
    np.testing.assert_allclose(np.stack([x_px, y_px], axis=1), expected, atol=1e-9)
    # undistort_pixels inverts it: back to the pinhole projection of the same points.
    pinhole = CameraConfig(
        width_px=400,
        height_px=300,
        focal_x_px=camera.fx_px,
        principal_x_px=200.0,
        principal_y_px=150.0,
    )
    ideal_x, ideal_y, _ = project_points(pinhole, AHEAD, points)
    back_x, back_y = undistort_pixels(camera, x_px, y_px)
    np.testing.assert_allclose(back_x, ideal_x, atol=1e-9)
    np.testing.assert_allclose(back_y, ideal_y, atol=1e-9)


def pillar_world(y_m: float) -> World:
    """A thin black pillar 2 m ahead, ``y_m`` to the left, before a bright wall at 4 m."""
    return world_with(
        walls=[{"points": [[4.0, -20.0], [4.0, 20.0]], "height_m": 2.5, "texture": uniform(220)}],
        pillars=[{"center": [2.0, y_m], "radius_m": 0.03, "height_m": 2.0, "texture": uniform(0)}],
    )


def dark_centroid(row: np.ndarray) -> float:
    """Column of the centroid of darkness against the 220 background, sub-pixel."""
    weight = np.clip(220.0 - row.astype(np.float64), 0.0, None)
    weight[weight < 2.0] = 0.0  # leave the wall's edge blends out
    return float((weight * np.arange(row.size)).sum() / weight.sum())


@pytest.mark.parametrize("camera", [NARROW_K1, WIDE_K1_K2])
@pytest.mark.parametrize("y_m", [0.0, 0.35, 0.7])
def test_distortion_pin_rendered_point(camera: CameraConfig, y_m: float) -> None:
    # The pillar's axis seen in the distorted frame where cv2.projectPoints puts it, within
    # 0.5 px: on the horizon row (z = camera height, y_n = 0) and on a row 60 px above it.
    # every case is chosen inside the frame: a change that moves one out must fail, not skip
    assert abs(project_points(camera, AHEAD, np.array([[2.0, y_m, 0.3]]))[0][0] - 200) <= 190
    frame = Renderer(pillar_world(y_m), camera).render(AHEAD)
    zs = np.linspace(0.3, 1.9, 4001)
    axis = np.stack([np.full_like(zs, 2.0), np.full_like(zs, y_m), zs], axis=1)
    projected = opencv_projection(camera, axis)
    for row in (150, 90):
        # The axis point imaged exactly on this row (rows fall monotonically with z).
        order = np.argsort(projected[:, 1])
        column = float(np.interp(row, projected[order, 1], projected[order, 0]))
        assert dark_centroid(frame[row]) == pytest.approx(column, abs=0.5)


def test_the_distorted_frame_bends_straight_edges() -> None:
    # The top edge of a frontal wall is one row in a pinhole image (150 - 1.0 * 200 / 2 = 50);
    # a barrel lens pulls it towards the centre, the more the farther out: an arch.
    world = world_with(
        walls=[{"points": [[2.0, -20.0], [2.0, 20.0]], "height_m": 1.3, "texture": uniform(50)}]
    )
    frame = Renderer(world, WIDE_K1_K2).render(AHEAD)
    top = [int(np.flatnonzero(frame[:, col] < 120)[0]) for col in (20, 200, 380)]
    # In the principal column the edge is at normalised radius 0.5, imaged at 0.5 (1 + k1 / 4
    # + k2 / 16) = 0.4716: row 150 - 94.3 = 55.7.
    assert top[1] == math.ceil(150 - 200 * 0.5 * (1 - 0.24 / 4 + 0.05 / 16))
    assert top[0] > top[1] + 10
    assert top[2] > top[1] + 10


def test_ground_truth_of_a_distorted_frame_is_of_its_pixels() -> None:
    world = pillar_world(0.35)
    renderer = Renderer(world, WIDE_K1_K2)
    truth = renderer.ground_truth(AHEAD)
    assert truth.depth_m.shape == (300, 400)
    rows, cols = np.mgrid[0:300:37, 0:400:41]
    points = truth.points_m[rows, cols]
    seen = np.isfinite(points[..., 0])
    x_px, y_px, depth = project_points(WIDE_K1_K2, AHEAD, points[seen])
    # Every pixel's world point projects back onto that pixel, at its depth.
    np.testing.assert_allclose(x_px, cols[seen], atol=1e-6)
    np.testing.assert_allclose(y_px, rows[seen], atol=1e-6)
    np.testing.assert_allclose(depth, truth.depth_m[rows, cols][seen], rtol=1e-9)
    # The pillar is where the frame is dark, and world_point casts the same rays.
    frame = renderer.render(AHEAD)
    column = round(dark_centroid(frame[150]))
    assert renderer.surface_kind(int(truth.surface_id[150, column]))[0].value == "pillar"
    np.testing.assert_allclose(truth.world_point(column, 150), truth.points_m[150, column])
    # k1 alone folds at normalised radius 1.18 (imaged at 0.79): far outside the frame no ray
    # is imaged.
    with pytest.raises(InputError, match="beyond the field"):
        Renderer(world, NARROW_K1).ray_hits(AHEAD, [-5000.0], [150.0])


def test_the_lens_canvas_covers_the_frame() -> None:
    lens = Lens.of(WIDE_K1_K2)
    canvas = lens.canvas
    assert not canvas.has_distortion
    assert (canvas.fx_px, canvas.fy_px) == (WIDE_K1_K2.fx_px, WIDE_K1_K2.fy_px)
    # A barrel lens sees wider than its pinhole: the canvas is larger than the frame.
    assert canvas.width_px > 400
    assert canvas.height_px > 300
    assert lens.map_x.min() >= 1.0
    assert lens.map_x.max() <= canvas.width_px - 2.0
    assert lens.map_y.min() >= 1.0
    assert lens.map_y.max() <= canvas.height_px - 2.0
    # The principal point maps onto itself.
    assert lens.map_x[150, 200] == pytest.approx(canvas.cx_px)
    assert lens.map_y[150, 200] == pytest.approx(canvas.cy_px)
    with pytest.raises(ConfigError, match="no distortion"):
        Lens.of(ROUND)


def test_a_lens_needing_too_large_a_canvas_is_a_config_error(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setattr(camera_module, "_MAX_CANVAS_RATIO", 1.0)
    with pytest.raises(ConfigError, match="ideal render"):
        Renderer(pillar_world(0.0), WIDE_K1_K2)

"""Camera configuration, presets, intrinsics and projection (taunav.sim.camera)."""

from __future__ import annotations

import dataclasses
import math
import re
from typing import Any

import pytest

from taunav.errors import ConfigError
from taunav.sim.camera import CameraConfig, CameraPreset, project_points

from .camera_support import AHEAD, ROUND

# -- configuration ------------------------------------------------------------------------------


def test_default_is_the_mynt_eye_s1030() -> None:
    camera = CameraConfig()
    assert (camera.width_px, camera.height_px, camera.hfov_deg) == (752, 480, 122.0)
    assert (camera.rate_hz, camera.mount_height_m) == (60.0, 0.3)
    # (752 / 2) / tan(61 deg) = 376 / 1.804048 = 208.420 px; square pixels; the image centre
    # in pixel-centre coordinates, ((752 - 1) / 2, (480 - 1) / 2).
    assert camera.fx_px == pytest.approx(208.4202, abs=1e-4)
    assert camera.fy_px == camera.fx_px
    assert (camera.cx_px, camera.cy_px) == (375.5, 239.5)
    assert camera.period_s == pytest.approx(1 / 60)
    assert camera.vfov_deg == pytest.approx(2 * math.degrees(math.atan(240 / camera.fx_px)))
    assert camera.camera_matrix().tolist() == [
        [camera.fx_px, 0.0, 375.5],
        [0.0, camera.fx_px, 239.5],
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


# -- projection ---------------------------------------------------------------------------------


def test_project_points_sign_conventions() -> None:
    # 2 m ahead, 0.5 m to the LEFT (+y), 1.3 m up: col = 200 - 200 * 0.5 / 2 = 150 (image left),
    # row = 150 - 200 * (1.3 - 0.3) / 2 = 50 (image up).
    x_px, y_px, depth = project_points(ROUND, AHEAD, [[2.0, 0.5, 1.3], [-1.0, 0.0, 0.0]])
    assert x_px[0] == pytest.approx(150.0)
    assert y_px[0] == pytest.approx(50.0)
    assert depth.tolist() == [2.0, -1.0]
    assert math.isnan(x_px[1])
    assert math.isnan(y_px[1])

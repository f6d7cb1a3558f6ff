"""Camera intrinsics: CameraInfo, calibration YAML, scaling, undistortion of flow."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import cv2
import numpy as np
import pytest

from taunav import FlowField, InputError
from taunav.ros.core import (
    CameraIntrinsics,
    intrinsics_from_camera_info,
    load_intrinsics_yaml,
    undistort_flow,
)

if TYPE_CHECKING:
    from pathlib import Path

K = [400.0, 0.0, 380.0, 0.0, 410.0, 230.0, 0.0, 0.0, 1.0]
D = [-0.2, 0.05, 0.001, -0.002, 0.0]

# A calibration as camera_calibration's cameracalibrator writes it (ost.yaml).
CALIBRATION = """\
image_width: 752
image_height: 480
camera_name: mynt_left
camera_matrix:
  rows: 3
  cols: 3
  data: [400.0, 0.0, 380.0, 0.0, 410.0, 230.0, 0.0, 0.0, 1.0]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.2, 0.05, 0.001, -0.002, 0.0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
projection_matrix:
  rows: 3
  cols: 4
  data: [400.0, 0.0, 380.0, 0.0, 0.0, 410.0, 230.0, 0.0, 0.0, 0.0, 1.0, 0.0]
"""


def test_camera_info_pin() -> None:
    camera = intrinsics_from_camera_info(480, 752, K, D)
    assert (camera.width, camera.height) == (752, 480)
    assert (camera.fx, camera.fy, camera.cx, camera.cy) == (400.0, 410.0, 380.0, 230.0)
    assert camera.distortion == tuple(D)
    assert camera.has_distortion
    assert camera.principal_point_px(width=752, height=480) == (380.0, 230.0)


def test_hfov_is_the_view_of_the_focal_length() -> None:
    # fx = W / 2: the image edge is as far from the centre as the focal length, 45 degrees
    # each side. The simulator's camera (camera.focal_x_px = (W / 2) / tan(hfov / 2)) gives
    # back its hfov, and the view does not depend on where the principal point is.
    assert CameraIntrinsics(width=752, height=480, fx=376, fy=376, cx=375.5, cy=239.5).hfov_deg == (
        pytest.approx(90.0)
    )
    f = 0.5 * 376 / math.tan(math.radians(61.0))
    camera = CameraIntrinsics(width=376, height=240, fx=f, fy=f, cx=120.0, cy=100.0)
    assert camera.hfov_deg == pytest.approx(122.0, abs=1e-12)
    # Half the image at the same lens: half the width and half the focal length.
    assert camera.scaled_to(width=188, height=120).hfov_deg == pytest.approx(122.0, abs=1e-12)


def test_principal_point_scales_with_the_image() -> None:
    # Half size: cv2.resize maps x -> (x + 0.5) / 2 - 0.5, so cx 380 -> 189.75, cy 230 -> 114.75.
    camera = intrinsics_from_camera_info(480, 752, K, [])
    assert camera.principal_point_px(width=376, height=240) == (189.75, 114.75)
    half = camera.scaled_to(width=376, height=240)
    assert (half.fx, half.fy) == (200.0, 205.0)
    # Round trip back to full size.
    assert half.principal_point_px(width=752, height=480) == pytest.approx((380.0, 230.0))


@pytest.mark.parametrize(
    ("k", "d", "match"),
    [
        ([0.0] * 9, [], "not calibrated"),
        (K[:8], [], "9 numbers"),
        ([float("nan"), *K[1:]], [], "finite"),
        ([-400.0, *K[1:]], [], "fx"),
        (K, [0.1, 0.2, 0.3], "coefficients"),
    ],
)
def test_bad_camera_info(k: list[float], d: list[float], match: str) -> None:
    with pytest.raises(InputError, match=match):
        intrinsics_from_camera_info(480, 752, k, d)


def test_intrinsics_validate_their_size() -> None:
    with pytest.raises(InputError, match="width"):
        CameraIntrinsics(width=0, height=480, fx=1.0, fy=1.0, cx=0.0, cy=0.0)


def test_load_calibration_yaml(tmp_path: Path) -> None:
    path = tmp_path / "ost.yaml"
    path.write_text(CALIBRATION, encoding="utf-8")
    assert load_intrinsics_yaml(path) == intrinsics_from_camera_info(480, 752, K, D)


def test_load_calibration_yaml_without_distortion(tmp_path: Path) -> None:
    path = tmp_path / "ost.yaml"
    text = CALIBRATION.split("distortion_model", maxsplit=1)[0]
    path.write_text(text, encoding="utf-8")
    camera = load_intrinsics_yaml(path)
    assert camera.distortion == ()
    assert not camera.has_distortion


@pytest.mark.parametrize(
    ("old", "new", "match"),
    [
        ("image_width: 752", "image_width: wide", "image_width"),
        ("  rows: 3\n  cols: 3\n  data: [400.0", "  rows: 2\n  cols: 3\n  data: [400.0", "rows"),
        ("cols: 5", "cols: 4", "rows x cols"),
        ("camera_matrix:", "camera_matrx:", "camera_matrix"),
        ("data: [-0.2,", "data: [bad,", "distortion_coefficients"),
    ],
)
def test_bad_calibration_yaml_names_file_and_key(
    tmp_path: Path, old: str, new: str, match: str
) -> None:
    path = tmp_path / "ost.yaml"
    assert old in CALIBRATION
    path.write_text(CALIBRATION.replace(old, new, 1), encoding="utf-8")
    with pytest.raises(InputError, match=match) as info:
        load_intrinsics_yaml(path)
    assert str(path) in str(info.value)


def test_missing_or_broken_calibration_file(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="cannot read"):
        load_intrinsics_yaml(tmp_path / "absent.yaml")
    broken = tmp_path / "broken.yaml"
    broken.write_text("image_width: [1, 2\n", encoding="utf-8")
    with pytest.raises(InputError, match="not valid YAML"):
        load_intrinsics_yaml(broken)


def test_undistort_flow_recovers_the_pinhole_flow() -> None:
    # Ideal (pinhole) points and their motion, distorted with the camera's model, then
    # undistorted: the field must come back to the ideal one (to LM-iteration precision).
    camera = intrinsics_from_camera_info(480, 752, K, D)
    rng = np.random.default_rng(3)
    ideal0 = rng.uniform([150.0, 100.0], [600.0, 380.0], size=(40, 2))
    ideal1 = ideal0 + rng.uniform(-3.0, 3.0, size=(40, 2))
    dt_s = 0.05

    def distort(points: np.ndarray) -> np.ndarray:
        k = camera.camera_matrix()
        normalised = cv2.undistortPoints(points.reshape(-1, 1, 2), k, None).reshape(-1, 2)
        object_points = np.hstack([normalised, np.ones((len(points), 1))])
        image, _ = cv2.projectPoints(object_points, np.zeros(3), np.zeros(3), k, np.array(D))
        return image.reshape(-1, 2)

    seen0, seen1 = distort(ideal0), distort(ideal1)
    velocity = (seen1 - seen0) / dt_s
    seen = FlowField(752, 480, dt_s, seen1[:, 0], seen1[:, 1], velocity[:, 0], velocity[:, 1])
    fixed = undistort_flow(seen, camera)
    np.testing.assert_allclose(np.stack([fixed.x_px, fixed.y_px], axis=1), ideal1, atol=0.02)
    expected_v = (ideal1 - ideal0) / dt_s
    np.testing.assert_allclose(
        np.stack([fixed.vx_pxps, fixed.vy_pxps], axis=1), expected_v, atol=0.02 / dt_s * 2
    )
    # Without distortion nothing changes (the same object comes back).
    plain = intrinsics_from_camera_info(480, 752, K, [0.0] * 5)
    assert undistort_flow(seen, plain) is seen


def test_load_opencv_calibration_yaml(tmp_path: Path) -> None:
    # The format of OpenCV's calibration sample: cv2.FileStorage with !!opencv-matrix nodes.
    path = tmp_path / "opencv.yaml"
    storage = cv2.FileStorage(str(path), cv2.FILE_STORAGE_WRITE)
    storage.write("image_width", 752)
    storage.write("image_height", 480)
    storage.write("camera_matrix", np.array(K, dtype=np.float64).reshape(3, 3))
    storage.write("distortion_coefficients", np.array(D, dtype=np.float64).reshape(1, -1))
    storage.release()
    assert "!!opencv-matrix" in path.read_text(encoding="utf-8")  # OpenCV 4: %YAML:1.0, 5: 1.2
    assert load_intrinsics_yaml(path) == intrinsics_from_camera_info(480, 752, K, D)


def test_load_camera_info_message_yaml(tmp_path: Path) -> None:
    # `ros2 topic echo --once /camera_info` (lower-case k, d) and ROS 1's K, D.
    for k_key, d_key in (("k", "d"), ("K", "D")):
        path = tmp_path / f"info_{k_key}.yaml"
        path.write_text(
            f"header: {{frame_id: cam}}\nheight: 480\nwidth: 752\n"
            f"distortion_model: plumb_bob\n{d_key}: {list(D)}\n{k_key}: {list(K)}\n",
            encoding="utf-8",
        )
        assert load_intrinsics_yaml(path) == intrinsics_from_camera_info(480, 752, K, D)


def test_bad_opencv_calibration_yaml_names_the_key(tmp_path: Path) -> None:
    path = tmp_path / "opencv.yaml"
    path.write_text("%YAML:1.0\n---\nimage_width: 752\nimage_height: 480\n", encoding="utf-8")
    with pytest.raises(InputError, match="camera_matrix") as info:
        load_intrinsics_yaml(path)
    assert str(path) in str(info.value)


def test_calibration_file_refuses_a_duplicate_key(tmp_path: Path) -> None:
    path = tmp_path / "cam.yaml"
    path.write_text("image_width: 640\nimage_height: 480\nimage_width: 752\n", encoding="utf-8")
    with pytest.raises(
        InputError, match=r"cam\.yaml:3:1: key 'image_width' appears twice \(lines 1 and 3\)"
    ):
        load_intrinsics_yaml(path)

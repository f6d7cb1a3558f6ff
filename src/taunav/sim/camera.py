"""The simulated monocular camera: configuration, presets, intrinsics and projection.

Camera frame (DESIGN.md sections 3 and 5): mounted ``mount_height_m`` above the floor at the
robot's centre, level, looking along the robot's heading. A pixel (col, row) in OpenCV
convention (column right, row down, pixel centres at integer coordinates) looks along

    forward + (cx - col) / fx * left + (cy - row) / fy * up,

so image left is the robot's left and image up is world up. Depth is the distance along the
optical axis (the forward component), which makes the geometric time-to-transit of eq. 3.2 of a
pixel's world point exactly ``depth_m / speed_mps``.

The renderer that draws what this camera sees is :mod:`taunav.sim.renderer`; the exact geometry
behind a frame (depth, surface ids, world points, geometric tau) is :mod:`taunav.sim.ground_truth`.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from taunav.config.camera import CameraConfig, CameraPreset
from taunav.errors import InputError

if TYPE_CHECKING:
    from taunav.sim.world import Pose2D

__all__ = ["CameraConfig", "CameraPreset", "points_array", "pose_frame", "project_points"]

FloatArray = npt.NDArray[np.float64]


def pose_frame(pose: Pose2D) -> tuple[FloatArray, FloatArray, FloatArray]:
    """The camera's frame at a robot pose: origin (x, y), unit forward and unit left vectors.

    Args:
        pose: Robot pose; the camera sits at its (x, y) looking along its heading.

    Returns:
        Origin (2,), forward (2,) and left (2,), floor-plan coordinates.
    """
    c, s = math.cos(pose.theta_rad), math.sin(pose.theta_rad)
    return np.array([pose.x_m, pose.y_m]), np.array([c, s]), np.array([-s, c])


def points_array(name: str, value: npt.ArrayLike, *, min_columns: int) -> FloatArray:
    """World points as a float64 (N, k) array, k in min_columns..3; InputError naming ``name``.

    Args:
        name: The argument's name, for the error message.
        value: One point or an (N, k) array-like of them.
        min_columns: Fewest coordinates per point (2 = (x, y) allowed, 3 = (x, y, z) needed).

    Returns:
        Shape (N, k), finite.

    Raises:
        InputError: If value is not numbers of that shape, or not finite.
    """
    try:
        array = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        msg = f"{name}: expected an array of numbers, got {value!r}"
        raise InputError(msg) from exc
    if array.ndim == 1:
        array = array.reshape(1, -1)
    if array.ndim != 2 or not min_columns <= array.shape[1] <= 3:
        msg = f"{name}: expected shape (N, {min_columns}) or (N, 3), got {np.shape(value)}"
        raise InputError(msg)
    if not np.all(np.isfinite(array)):
        msg = f"{name}: expected finite coordinates, found NaN or inf"
        raise InputError(msg)
    return array


def project_points(
    camera: CameraConfig, pose: Pose2D, points_m: npt.ArrayLike
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Project world points into the image of the camera at ``pose``.

    col = cx - fx * left / depth and row = cy - fy * (z - mount_height) / depth, where depth and
    left are the point's forward and leftward offsets from the camera (so a point to the robot's
    left appears left of the principal point).

    Args:
        camera: The camera.
        pose: Robot pose.
        points_m: Shape (N, 3) (x, y, z) or (N, 2) (z = 0, on the floor), metres.

    Returns:
        x_px (N,), y_px (N,) and depth_m (N,); points at or behind the camera (depth <= 0) get
        x_px = y_px = NaN.
    """
    array = points_array("points_m", points_m, min_columns=2)
    origin, forward, left = pose_frame(pose)
    rel = array[:, :2] - origin
    depth = rel @ forward
    lateral = rel @ left
    z = array[:, 2] if array.shape[1] == 3 else np.zeros(len(array))
    up = z - camera.mount_height_m
    ahead = depth > 0.0
    safe = np.where(ahead, depth, 1.0)
    x_px = np.where(ahead, camera.cx_px - camera.fx_px * lateral / safe, np.nan)
    y_px = np.where(ahead, camera.cy_px - camera.fy_px * up / safe, np.nan)
    return x_px, y_px, depth

"""The simulated monocular camera: configuration, presets, intrinsics and projection.

Camera frame (DESIGN.md sections 3 and 5): mounted ``mount_height_m`` above the floor at the
robot's centre, level, looking along the robot's heading. A pixel (col, row) in OpenCV
convention (column right, row down, pixel centres at integer coordinates) looks along

    forward + (cx - col) / fx * left + (cy - row) / fy * up,

so image left is the robot's left and image up is world up. Depth is the distance along the
optical axis (the forward component), which makes the geometric time-to-transit of eq. 3.2 of a
pixel's world point exactly ``depth_m / speed_mps``.

With radial lens distortion (``camera.k1``, ``camera.k2``; OpenCV's model without tangential
terms) a ray at normalised pinhole coordinates (x, y) = ((col - cx) / fx, (row - cy) / fy) of the
ideal camera is imaged at (x, y) (1 + k1 r^2 + k2 r^4), r^2 = x^2 + y^2: :func:`project_points`
then gives the distorted pixel (as ``cv2.projectPoints`` does), :func:`undistort_pixels` maps
pixels of the distorted frame back to the ideal pinhole, and :class:`Lens` is the renderer's
remap from an ideal render to the distorted frame.

The renderer that draws what this camera sees is :mod:`taunav.sim.renderer`; the exact geometry
behind a frame (depth, surface ids, world points, geometric tau) is :mod:`taunav.sim.ground_truth`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Final

import numpy as np
import numpy.typing as npt

from taunav.config.camera import CameraConfig, CameraPreset, radial_fold_radius
from taunav.errors import ConfigError, InputError

if TYPE_CHECKING:
    from taunav.perception.intrinsics import CameraIntrinsics
    from taunav.sim.world import Pose2D

__all__ = [
    "CameraConfig",
    "CameraPreset",
    "Lens",
    "camera_intrinsics",
    "points_array",
    "pose_frame",
    "project_points",
    "undistort_pixels",
]

FloatArray = npt.NDArray[np.float64]
Float32Array = npt.NDArray[np.float32]

#: Extra pixels around the ideal render of a distorted camera, for bilinear sampling.
_CANVAS_MARGIN_PX: Final = 2.0
#: Most pixels the ideal render of a distorted camera may have, as a multiple of the frame's.
_MAX_CANVAS_RATIO: Final = 4.0
#: Samples of the radial model interpolated when undistorting, and the Newton steps after.
_UNDISTORT_TABLE: Final = 4097
_NEWTON_STEPS: Final = 3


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
    if camera.has_distortion:
        # OpenCV's camera frame: x right (= -left), y down (= -up), z forward.
        x_n, y_n = -lateral / safe, -up / safe
        scale = _radial_scale(camera, x_n * x_n + y_n * y_n)
        x_px = np.where(ahead, camera.cx_px + camera.fx_px * x_n * scale, np.nan)
        y_px = np.where(ahead, camera.cy_px + camera.fy_px * y_n * scale, np.nan)
        return x_px, y_px, depth
    x_px = np.where(ahead, camera.cx_px - camera.fx_px * lateral / safe, np.nan)
    y_px = np.where(ahead, camera.cy_px - camera.fy_px * up / safe, np.nan)
    return x_px, y_px, depth


def _radial_scale(camera: CameraConfig, r2: FloatArray) -> FloatArray:
    """1 + k1 r^2 + k2 r^4: how much farther from the centre the lens images a ray."""
    return np.asarray(1.0 + r2 * (camera.k1 + camera.k2 * r2), dtype=np.float64)


def _undistort_radius(camera: CameraConfig, radius: FloatArray) -> FloatArray:
    """Pinhole radius r_u with r_u (1 + k1 r_u^2 + k2 r_u^4) = radius (normalised units).

    On the monotone part of the model (below its fold, see
    :func:`~taunav.config.camera.radial_fold_radius`): interpolated in a table of the model,
    then polished by Newton steps, exact to about 1e-12. A radius the lens never images
    (beyond the fold) gets NaN.
    """
    k1, k2 = camera.k1, camera.k2
    target = np.asarray(radius, dtype=np.float64)
    fold = radial_fold_radius(k1, k2)
    if math.isfinite(fold):
        top = fold
    else:
        top = 1.0
        while top * (1.0 + k1 * top**2 + k2 * top**4) < float(np.max(target, initial=0.0)):
            top *= 2.0
    table_r = np.linspace(0.0, top, _UNDISTORT_TABLE)
    table_d = table_r * _radial_scale(camera, table_r * table_r)
    result = np.interp(target, table_d, table_r)
    for _ in range(_NEWTON_STEPS):
        r2 = result * result
        slope = 1.0 + r2 * (3.0 * k1 + 5.0 * k2 * r2)
        step = (result * _radial_scale(camera, r2) - target) / np.maximum(slope, 1e-12)
        result = np.clip(result - step, 0.0, top)
    return np.where(target <= table_d[-1], result, np.nan)


def undistort_pixels(
    camera: CameraConfig, x_px: npt.ArrayLike, y_px: npt.ArrayLike
) -> tuple[FloatArray, FloatArray]:
    """Where pixels of the (distorted) frame would be in the ideal pinhole camera's image.

    The inverse of the lens of :func:`project_points`, exact (not OpenCV's iterative
    ``undistortPoints``); the identity without distortion.

    Args:
        camera: The camera (its k1, k2).
        x_px: Shape (N,) or scalar, columns of the distorted frame.
        y_px: Same shape, rows.

    Returns:
        Columns and rows of the ideal pinhole image with the same K, float64, shape of the
        input; NaN for a pixel no ray reaches.
    """
    cols = np.asarray(x_px, dtype=np.float64)
    rows = np.asarray(y_px, dtype=np.float64)
    if not camera.has_distortion:
        return cols.copy(), rows.copy()
    x_d = (cols - camera.cx_px) / camera.fx_px
    y_d = (rows - camera.cy_px) / camera.fy_px
    radius = np.hypot(x_d, y_d)
    ideal = _undistort_radius(camera, radius)
    ratio = np.where(radius > 0.0, ideal / np.where(radius > 0.0, radius, 1.0), 1.0)
    return camera.cx_px + camera.fx_px * x_d * ratio, camera.cy_px + camera.fy_px * y_d * ratio


def camera_intrinsics(camera: CameraConfig) -> CameraIntrinsics:
    """The camera's true calibration, for the pipeline (like a calibrated robot's CameraInfo).

    Returns:
        :class:`~taunav.perception.intrinsics.CameraIntrinsics` with K and the distortion
        (k1, k2, 0, 0).
    """
    from taunav.perception.intrinsics import CameraIntrinsics  # noqa: PLC0415 (loads cv2)

    return CameraIntrinsics(
        width=camera.width_px,
        height=camera.height_px,
        fx=camera.fx_px,
        fy=camera.fy_px,
        cx=camera.cx_px,
        cy=camera.cy_px,
        distortion=camera.distortion,
    )


@dataclass(frozen=True)
class Lens:
    """The distorted camera's frame made from an ideal render: the ideal camera and the remap.

    The renderer draws a pinhole image with the camera's focal lengths on a canvas large enough
    for every ray the distorted frame sees (:attr:`canvas`, no distortion: wider than the frame
    for a barrel lens), then ``cv2.remap`` samples it bilinearly at each frame pixel's
    undistorted position (:meth:`apply`). Built once per camera (:meth:`of`).

    Attributes:
        camera: The distorted camera (the frame's).
        canvas: The ideal camera the renderer draws through: same fx, fy, mount and rate, no
            distortion, its own size and principal point.
        map_x: Shape (H, W), canvas column of each frame pixel, float32.
        map_y: Shape (H, W), canvas row of each frame pixel.
    """

    camera: CameraConfig
    canvas: CameraConfig
    map_x: Float32Array
    map_y: Float32Array

    @classmethod
    def of(cls, camera: CameraConfig) -> Lens:
        """The lens of a distorted camera.

        Raises:
            ConfigError: If the camera has no distortion, or the ideal render it needs would
                have more than four times the frame's pixels (a lens too strong for its field).
        """
        if not camera.has_distortion:
            msg = "Lens.of: the camera has no distortion (camera.k1 = camera.k2 = 0)"
            raise ConfigError(msg)
        cols = np.arange(camera.width_px, dtype=np.float64)[None, :]
        rows = np.arange(camera.height_px, dtype=np.float64)[:, None]
        grid_x, grid_y = np.broadcast_arrays(cols, rows)
        ideal_x, ideal_y = undistort_pixels(camera, grid_x, grid_y)
        margin = _CANVAS_MARGIN_PX
        x0, x1 = float(ideal_x.min()) - margin, float(ideal_x.max()) + margin
        y0, y1 = float(ideal_y.min()) - margin, float(ideal_y.max()) + margin
        width, height = math.ceil(x1 - x0) + 1, math.ceil(y1 - y0) + 1
        if width * height > _MAX_CANVAS_RATIO * camera.width_px * camera.height_px:
            msg = (
                f"camera.k1: with k1={camera.k1:g}, k2={camera.k2:g} the frame sees a field that "
                f"needs a {width}x{height} px ideal render, more than {_MAX_CANVAS_RATIO:g} times "
                "the frame's pixels; expected a weaker distortion or a longer focal length"
            )
            raise ConfigError(msg)
        # Whole-pixel offsets keep the canvas's pixel grid on the ideal camera's.
        shift_x, shift_y = math.floor(x0), math.floor(y0)
        canvas = CameraConfig(
            width_px=width,
            height_px=height,
            focal_x_px=camera.fx_px,
            focal_y_px=camera.fy_px,
            principal_x_px=camera.cx_px - shift_x,
            principal_y_px=camera.cy_px - shift_y,
            mount_height_m=camera.mount_height_m,
            rate_hz=camera.rate_hz,
        )
        return cls(
            camera=camera,
            canvas=canvas,
            map_x=np.ascontiguousarray(ideal_x - shift_x, dtype=np.float32),
            map_y=np.ascontiguousarray(ideal_y - shift_y, dtype=np.float32),
        )

"""Camera intrinsics for tau: the principal point from CameraInfo or a calibration YAML.

Tau is measured from the principal point (thesis 5.2; :mod:`taunav.perception.tau`), which
defaults to the image centre. A calibrated camera knows better: sensor_msgs/CameraInfo's K =
[fx 0 cx; 0 fy cy; 0 0 1] (ROS) or the ``camera_calibration`` YAML file (replay) gives (cx, cy),
and optionally distortion coefficients (OpenCV order: k1, k2, p1, p2[, k3, ...]) with which
feature positions can be undistorted before tau (:func:`undistort_flow`).

Images of another size than the calibration's are handled by scaling: a resize by s maps the
pixel-centre coordinate x to ``(x + 0.5) * s - 0.5`` (cv2.resize's mapping), applied to cx, cy,
and fx, fy scale by s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Final

import cv2
import numpy as np

from taunav.errors import InputError
from taunav.types import FlowField
from taunav.yamlio import load_yaml_text, read_text_file

if TYPE_CHECKING:
    import os
    from collections.abc import Sequence

    from taunav.types import FloatArray

__all__ = [
    "CameraIntrinsics",
    "intrinsics_from_camera_info",
    "load_intrinsics_yaml",
    "undistort_flow",
]

#: Distortion vector lengths OpenCV accepts (plumb_bob / rational_polynomial / thin prism / tilt).
_DISTORTION_SIZES: Final = (0, 4, 5, 8, 12, 14)


@dataclass(frozen=True)
class CameraIntrinsics:
    """Pinhole intrinsics of the camera, in pixels of a ``width`` x ``height`` image.

    Attributes:
        width: Image columns of the calibration, > 0.
        height: Image rows of the calibration, > 0.
        fx: Focal length along columns, pixels, > 0.
        fy: Focal length along rows, pixels, > 0.
        cx: Principal point column (OpenCV pixel-centre coordinates), finite.
        cy: Principal point row, finite.
        distortion: OpenCV distortion coefficients (k1, k2, p1, p2[, k3, ...]); empty or all
            zero = none. Length 0, 4, 5, 8, 12 or 14.

    Raises:
        InputError: Naming the field, for a value outside its domain.
    """

    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float
    distortion: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        for name in ("width", "height"):
            value: object = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value <= 0:
                msg = f"CameraIntrinsics.{name}: expected a positive integer, got {value!r}"
                raise InputError(msg)
            object.__setattr__(self, name, int(value))
        for name in ("fx", "fy", "cx", "cy"):
            number = _number(f"CameraIntrinsics.{name}", getattr(self, name))
            if name in ("fx", "fy") and number <= 0.0:
                msg = f"CameraIntrinsics.{name}: expected a focal length > 0 px, got {number}"
                raise InputError(msg)
            object.__setattr__(self, name, number)
        try:
            coefficients = tuple(_number("CameraIntrinsics.distortion", v) for v in self.distortion)
        except TypeError:
            msg = (
                f"CameraIntrinsics.distortion: expected a list of numbers, got {self.distortion!r}"
            )
            raise InputError(msg) from None
        if len(coefficients) not in _DISTORTION_SIZES:
            msg = (
                "CameraIntrinsics.distortion: expected 0, 4, 5, 8, 12 or 14 coefficients, "
                f"got {len(coefficients)}"
            )
            raise InputError(msg)
        object.__setattr__(self, "distortion", coefficients)

    @property
    def hfov_deg(self) -> float:
        """Horizontal field of view, degrees: ``2 atan(width / (2 fx))`` (``camera.hfov_deg``).

        The width of the view a camera with this focal length and image width has; the region
        layout is in fractions of the width, so this is what the controller's gains scale for
        (:func:`taunav.config.control.at_camera`). An off-centre principal point shifts the
        view, it does not widen it.
        """
        return math.degrees(2.0 * math.atan(0.5 * self.width / self.fx))

    @property
    def has_distortion(self) -> bool:
        """Whether any distortion coefficient is non-zero."""
        return any(c != 0.0 for c in self.distortion)

    def scaled_to(self, *, width: int, height: int) -> CameraIntrinsics:
        """The intrinsics of this camera's image resized to ``width`` x ``height`` (see module)."""
        if (width, height) == (self.width, self.height):
            return self
        sx, sy = width / self.width, height / self.height
        return CameraIntrinsics(
            width=width,
            height=height,
            fx=self.fx * sx,
            fy=self.fy * sy,
            cx=(self.cx + 0.5) * sx - 0.5,
            cy=(self.cy + 0.5) * sy - 0.5,
            distortion=self.distortion,
        )

    def principal_point_px(self, *, width: int, height: int) -> tuple[float, float]:
        """(cx, cy) in pixels of an image of ``width`` x ``height`` (scaled if it differs)."""
        scaled = self.scaled_to(width=width, height=height)
        return scaled.cx, scaled.cy

    def camera_matrix(self) -> FloatArray:
        """K, shape (3, 3)."""
        return np.array(
            [[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]], dtype=np.float64
        )


def _number(where: str, value: object) -> float:
    if isinstance(value, bool):
        msg = f"{where}: expected a number, got {value!r}"
        raise InputError(msg)
    try:
        number = float(value)  # type: ignore[arg-type]  # anything number-like from YAML / ROS
    except (TypeError, ValueError):
        msg = f"{where}: expected a number, got {value!r}"
        raise InputError(msg) from None
    if not math.isfinite(number):
        msg = f"{where}: expected a finite number, got {value!r}"
        raise InputError(msg)
    return number


def intrinsics_from_camera_info(
    height: int, width: int, k: Sequence[float], d: Sequence[float]
) -> CameraIntrinsics:
    """Intrinsics from the fields of a sensor_msgs/CameraInfo.

    Args:
        height: ``CameraInfo.height``, rows.
        width: ``CameraInfo.width``, columns.
        k: ``CameraInfo.k`` (ROS 1: ``K``), 9 numbers, row-major [fx 0 cx; 0 fy cy; 0 0 1].
        d: ``CameraInfo.d`` (``D``), the distortion coefficients (plumb_bob: k1 k2 p1 p2 k3).

    Raises:
        InputError: If K is not 9 finite numbers with fx, fy > 0 (an uncalibrated camera
            publishes K = 0), or the size or distortion is invalid.
    """
    values = [_number("CameraInfo.k", v) for v in k]
    if len(values) != 9:
        msg = f"CameraInfo.k: expected 9 numbers (row-major 3x3), got {len(values)}"
        raise InputError(msg)
    if not any(values):
        msg = "CameraInfo.k: all zero (the camera is not calibrated)"
        raise InputError(msg)
    return CameraIntrinsics(
        width=width,
        height=height,
        fx=values[0],
        fy=values[4],
        cx=values[2],
        cy=values[5],
        distortion=tuple(_number("CameraInfo.d", v) for v in d),
    )


def _matrix(file: Path, data: dict[str, Any], key: str, *, rows: int | None) -> list[float]:
    section = data.get(key)
    if not isinstance(section, dict) or "data" not in section:
        msg = f"{file}: {key}: expected a mapping with rows, cols and data"
        raise InputError(msg)
    values = section["data"]
    if not isinstance(values, list):
        msg = f"{file}: {key}.data: expected a list of numbers, got {values!r}"
        raise InputError(msg)
    numbers = [_number(f"{file}: {key}.data", v) for v in values]
    declared_rows, declared_cols = section.get("rows"), section.get("cols")
    if rows is not None and declared_rows != rows:
        msg = f"{file}: {key}.rows: expected {rows}, got {declared_rows!r}"
        raise InputError(msg)
    if (
        isinstance(declared_rows, int)
        and isinstance(declared_cols, int)
        and declared_rows * declared_cols != len(numbers)
    ):
        msg = (
            f"{file}: {key}: rows x cols = {declared_rows} x {declared_cols} does not match "
            f"{len(numbers)} values"
        )
        raise InputError(msg)
    return numbers


def _read_opencv_yaml(file: Path) -> CameraIntrinsics:
    # OpenCV's FileStorage format (``%YAML:1.0``, ``!!opencv-matrix``), as written by its
    # calibration sample and by cv2.FileStorage: PyYAML cannot read the tags, OpenCV can.
    storage = cv2.FileStorage(str(file), cv2.FILE_STORAGE_READ | cv2.FILE_STORAGE_FORMAT_YAML)
    try:
        if not storage.isOpened():
            msg = f"{file}: not a readable OpenCV calibration YAML"
            raise InputError(msg)
        sizes = []
        for key in ("image_width", "image_height"):
            node = storage.getNode(key)
            value = node.real() if node.isReal() or node.isInt() else math.nan
            if not (math.isfinite(value) and value > 0 and value == int(value)):
                msg = f"{file}: {key}: expected a positive integer"
                raise InputError(msg)
            sizes.append(int(value))
        k = storage.getNode("camera_matrix").mat()
        if k is None or np.asarray(k).size != 9:
            msg = f"{file}: camera_matrix: expected a 3x3 !!opencv-matrix"
            raise InputError(msg)
        d_node = storage.getNode("distortion_coefficients")
        d = d_node.mat() if not d_node.empty() else None
    finally:
        storage.release()
    distortion = [] if d is None else np.asarray(d, dtype=np.float64).ravel().tolist()
    try:
        return intrinsics_from_camera_info(
            sizes[1], sizes[0], np.asarray(k, dtype=np.float64).ravel().tolist(), distortion
        )
    except InputError as exc:
        msg = f"{file}: {exc}"
        raise InputError(msg) from None


def _camera_info_fields(file: Path, data: dict[str, Any]) -> CameraIntrinsics:
    # A sensor_msgs/CameraInfo written as YAML (``rostopic echo`` / ``ros2 topic echo``):
    # height, width, K (ROS 1) or k (ROS 2), D or d.
    sizes = []
    for key in ("width", "height"):
        value = data.get(key)
        if isinstance(value, bool) or not isinstance(value, int) or value <= 0:
            msg = f"{file}: {key}: expected a positive integer, got {value!r}"
            raise InputError(msg)
        sizes.append(value)
    k = data.get("k", data.get("K"))
    d = data.get("d", data.get("D")) or []
    if not isinstance(k, list) or not isinstance(d, list):
        msg = f"{file}: k (K) and d (D): expected lists of numbers"
        raise InputError(msg)
    try:
        return intrinsics_from_camera_info(sizes[1], sizes[0], k, d)
    except InputError as exc:
        msg = f"{file}: {exc}"
        raise InputError(msg) from None


def load_intrinsics_yaml(path: str | os.PathLike[str]) -> CameraIntrinsics:
    """Read camera intrinsics (and distortion) from a calibration YAML file.

    Three formats are recognised:

    - ROS ``camera_calibration`` / ``camera_info_manager`` files: ``image_width``,
      ``image_height``, ``camera_matrix: {rows: 3, cols: 3, data}`` and, optionally,
      ``distortion_coefficients: {rows, cols, data}``;
    - a sensor_msgs/CameraInfo message as YAML (``ros2 topic echo --once``): ``width``,
      ``height``, ``k`` (ROS 1: ``K``) and ``d`` (``D``);
    - OpenCV calibration files (``%YAML:1.0`` with ``!!opencv-matrix`` nodes, cv2.FileStorage):
      ``image_width``, ``image_height``, ``camera_matrix``, ``distortion_coefficients``.

    Raises:
        InputError: Naming the file and key, if the file is missing, not YAML, or a key is
            absent or malformed.
    """
    file = Path(path)
    text = read_text_file(file, error=InputError, what="camera calibration")
    if text.lstrip().startswith("%YAML:") or "!!opencv-matrix" in text:
        return _read_opencv_yaml(file)
    data = load_yaml_text(text, source=str(file), error=InputError)
    if not isinstance(data, dict):
        msg = f"{file}: expected a camera calibration mapping, got {type(data).__name__}"
        raise InputError(msg)
    if "camera_matrix" not in data and any(key in data for key in ("k", "K")):
        return _camera_info_fields(file, data)
    sizes = []
    for key in ("image_width", "image_height"):
        value = data.get(key)
        if isinstance(value, bool) or not isinstance(value, int) or value <= 0:
            msg = f"{file}: {key}: expected a positive integer, got {value!r}"
            raise InputError(msg)
        sizes.append(value)
    k = _matrix(file, data, "camera_matrix", rows=3)
    d = (
        _matrix(file, data, "distortion_coefficients", rows=None)
        if data.get("distortion_coefficients") is not None
        else []
    )
    try:
        return intrinsics_from_camera_info(sizes[1], sizes[0], k, d)
    except InputError as exc:
        msg = f"{file}: {exc}"
        raise InputError(msg) from None


def _undistort_points(
    x_px: FloatArray, y_px: FloatArray, intrinsics: CameraIntrinsics
) -> tuple[FloatArray, FloatArray]:
    points = np.stack([x_px, y_px], axis=1).reshape(-1, 1, 2)
    k = intrinsics.camera_matrix()
    d = np.asarray(intrinsics.distortion, dtype=np.float64)
    # P = K: the result stays in pixels of the same camera, only without distortion.
    ideal = cv2.undistortPoints(points, k, d, P=k).reshape(-1, 2).astype(np.float64)
    return ideal[:, 0], ideal[:, 1]


def undistort_flow(field: FlowField, intrinsics: CameraIntrinsics) -> FlowField:
    """The flow field with feature positions undistorted (``cv2.undistortPoints``, P = K).

    Both ends of every flow vector (the current position p and the previous p - v dt) are
    undistorted and the velocity is recomputed from them, so tau = |p| / |p_dot| is that of an
    ideal pinhole camera. The intrinsics are scaled to the field's image size.

    Returns:
        A new FlowField (the same one when there is no distortion or no feature).
    """
    camera = intrinsics.scaled_to(width=field.width_px, height=field.height_px)
    if not camera.has_distortion or field.size == 0:
        return field
    x1, y1 = _undistort_points(field.x_px, field.y_px, camera)
    x0, y0 = _undistort_points(
        field.x_px - field.vx_pxps * field.dt_s, field.y_px - field.vy_pxps * field.dt_s, camera
    )
    return FlowField(
        width_px=field.width_px,
        height_px=field.height_px,
        dt_s=field.dt_s,
        x_px=x1,
        y_px=y1,
        vx_pxps=(x1 - x0) / field.dt_s,
        vy_pxps=(y1 - y0) / field.dt_s,
        stamp_s=field.stamp_s,
    )

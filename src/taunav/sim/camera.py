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
from dataclasses import dataclass
from enum import Enum
from typing import TYPE_CHECKING, Any, Final

import numpy as np
import numpy.typing as npt

from taunav.errors import ConfigError, InputError

if TYPE_CHECKING:
    from taunav.sim.world import Pose2D

__all__ = ["CameraConfig", "CameraPreset", "points_array", "pose_frame", "project_points"]

FloatArray = npt.NDArray[np.float64]


class CameraPreset(Enum):
    """Named cameras (DESIGN.md section 5; thesis tables 9.1 and 9.2)."""

    #: MYNT EYE S1030 (thesis table 9.2, the real robot's camera): 752x480, 122 deg hFOV, 60 Hz.
    MYNT_S1030 = "mynt-s1030"
    #: Intel RealSense D435i RGB (thesis table 9.1): 1920x1080, 64 deg hFOV, 30 Hz.
    REALSENSE_D435I_RGB = "realsense-d435i-rgb"
    #: The default fields, to be overridden one by one.
    CUSTOM = "custom"


_PRESETS: Final[dict[CameraPreset, dict[str, Any]]] = {
    CameraPreset.MYNT_S1030: {
        "width_px": 752,
        "height_px": 480,
        "hfov_deg": 122.0,
        "rate_hz": 60.0,
    },
    CameraPreset.REALSENSE_D435I_RGB: {
        "width_px": 1920,
        "height_px": 1080,
        "hfov_deg": 64.0,
        "rate_hz": 30.0,
    },
    CameraPreset.CUSTOM: {},
}


def _config_number(name: str, value: object, *, low: float, high: float | None = None) -> float:
    """Return value as a float in (low, high), else raise ConfigError naming camera.<name>."""
    number = math.nan
    if not isinstance(value, bool) and isinstance(value, int | float | np.integer | np.floating):
        number = float(value)
    if not math.isfinite(number) or number <= low or (high is not None and number >= high):
        bounds = f"in ({low:g}, {high:g})" if high is not None else f"> {low:g}"
        msg = f"camera.{name}: expected a number {bounds}, got {value!r}"
        raise ConfigError(msg)
    return number


def _config_size(name: str, value: object) -> int:
    number = _config_number(name, value, low=1.0, high=16385.0)
    if number != int(number):
        msg = f"camera.{name}: expected a whole number of pixels >= 2, got {value!r}"
        raise ConfigError(msg)
    return int(number)


@dataclass(frozen=True, kw_only=True)
class CameraConfig:
    """A level pinhole camera on the robot (default: the MYNT EYE S1030 preset).

    The intrinsics follow from ``hfov_deg`` with square pixels and the principal point at the
    image centre ``((width_px - 1) / 2, (height_px - 1) / 2)`` (OpenCV pixel coordinates, pixel
    centres at integers: the default of every tau computation, :mod:`taunav.pipeline.stages`)
    unless overridden; read the resolved
    values from :attr:`fx_px`, :attr:`fy_px`, :attr:`cx_px`, :attr:`cy_px`. The overrides are
    kept as given, so ``dataclasses.replace(camera, hfov_deg=...)`` re-derives the focal length.

    Attributes:
        width_px: Image width, pixels (CLI key ``camera.width_px``).
        height_px: Image height, pixels (``camera.height_px``).
        hfov_deg: Horizontal field of view, degrees, in (0, 180) (``camera.hfov_deg``); not
            used when ``focal_x_px`` is given.
        rate_hz: Frame rate.
        mount_height_m: Height of the optical centre above the floor.
        focal_x_px: Override of the horizontal focal length, pixels; None derives it.
        focal_y_px: Override of the vertical focal length; None means equal to fx (square).
        principal_x_px: Override of the principal point's column; None means the image centre,
            (width_px - 1) / 2.
        principal_y_px: Override of the principal point's row; None means (height_px - 1) / 2.
    """

    width_px: int = 752
    height_px: int = 480
    hfov_deg: float = 122.0
    rate_hz: float = 60.0
    mount_height_m: float = 0.3
    focal_x_px: float | None = None
    focal_y_px: float | None = None
    principal_x_px: float | None = None
    principal_y_px: float | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "width_px", _config_size("width_px", self.width_px))
        object.__setattr__(self, "height_px", _config_size("height_px", self.height_px))
        hfov = _config_number("hfov_deg", self.hfov_deg, low=0.0, high=180.0)
        object.__setattr__(self, "hfov_deg", hfov)
        object.__setattr__(self, "rate_hz", _config_number("rate_hz", self.rate_hz, low=0.0))
        mount = _config_number("mount_height_m", self.mount_height_m, low=0.0)
        object.__setattr__(self, "mount_height_m", mount)
        for name in ("focal_x_px", "focal_y_px"):
            if getattr(self, name) is not None:
                object.__setattr__(self, name, _config_number(name, getattr(self, name), low=0.0))
        for name in ("principal_x_px", "principal_y_px"):
            if getattr(self, name) is not None:
                value = _config_number(name, getattr(self, name), low=-math.inf)
                object.__setattr__(self, name, value)

    @classmethod
    def from_preset(cls, preset: CameraPreset | str, **overrides: Any) -> CameraConfig:
        """A preset's camera with some fields overridden.

        Args:
            preset: A :class:`CameraPreset` or its value (``"mynt-s1030"``, ...).
            **overrides: Field values replacing the preset's.

        Raises:
            ConfigError: On an unknown preset or field, or a bad value.
        """
        if not isinstance(preset, CameraPreset):
            names = [p.value for p in CameraPreset]
            if preset not in names:
                msg = f"camera.preset: expected one of {', '.join(names)}, got {preset!r}"
                raise ConfigError(msg)
            preset = CameraPreset(preset)
        fields = set(cls.__dataclass_fields__)
        unknown = sorted(set(overrides) - fields)
        if unknown:
            msg = f"camera.{unknown[0]}: unknown key; expected one of {', '.join(sorted(fields))}"
            raise ConfigError(msg)
        return cls(**{**_PRESETS[preset], **overrides})

    @property
    def fx_px(self) -> float:
        """Horizontal focal length, pixels: (width / 2) / tan(hfov / 2) unless overridden."""
        if self.focal_x_px is not None:
            return self.focal_x_px
        return 0.5 * self.width_px / math.tan(math.radians(self.hfov_deg) / 2.0)

    @property
    def fy_px(self) -> float:
        """Vertical focal length, pixels (square pixels: fx unless overridden)."""
        return self.fx_px if self.focal_y_px is None else self.focal_y_px

    @property
    def cx_px(self) -> float:
        """Principal point column, pixels ((width - 1) / 2 unless overridden)."""
        return 0.5 * (self.width_px - 1) if self.principal_x_px is None else self.principal_x_px

    @property
    def cy_px(self) -> float:
        """Principal point row, pixels ((height - 1) / 2 unless overridden)."""
        return 0.5 * (self.height_px - 1) if self.principal_y_px is None else self.principal_y_px

    @property
    def vfov_deg(self) -> float:
        """Vertical field of view implied by the intrinsics, degrees (edge to edge).

        The image's top edge is half a pixel above row 0's centre, its bottom edge half a pixel
        below the last row's.
        """
        top = math.atan((self.cy_px + 0.5) / self.fy_px)
        bottom = math.atan((self.height_px - 0.5 - self.cy_px) / self.fy_px)
        return math.degrees(top + bottom)

    @property
    def period_s(self) -> float:
        """Time between frames, 1 / rate_hz."""
        return 1.0 / self.rate_hz

    def camera_matrix(self) -> FloatArray:
        """The 3x3 intrinsic matrix K (OpenCV convention)."""
        return np.array(
            [[self.fx_px, 0.0, self.cx_px], [0.0, self.fy_px, self.cy_px], [0.0, 0.0, 1.0]]
        )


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

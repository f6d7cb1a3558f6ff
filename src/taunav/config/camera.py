"""Camera section of the configuration: the level pinhole camera on the robot (``camera.*``).

The simulator renders through it (:mod:`taunav.sim.camera`), and the pipeline takes its
principal point when no intrinsics are known (:mod:`taunav.pipeline.stages`).
"""

from __future__ import annotations

import math
from enum import Enum
from typing import Annotated, Any, Final

import numpy as np
import numpy.typing as npt
from pydantic import BeforeValidator, Field, ValidationInfo

from taunav.config.section import NumberWords, config_section
from taunav.errors import ConfigError

__all__ = ["CameraConfig", "CameraPreset", "radial_fold_radius"]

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


def _number(value: object) -> object:
    """A NumPy scalar as a Python number (a camera's numbers may come from array arithmetic)."""
    if isinstance(value, np.floating | np.integer):  # np.float64 is a float already
        return float(value)
    return value


def _pixels(value: object, info: ValidationInfo) -> object:
    """A whole number of pixels as an int (752.0 or a NumPy integer too); else as given."""
    if isinstance(value, bool):
        return value  # refused by the strict int check
    if isinstance(value, float | np.floating | np.integer) and math.isfinite(value):
        if value != int(value):
            msg = f"camera.{info.field_name}: expected a whole number of pixels >= 2, got {value!r}"
            raise ConfigError(msg)
        return int(value)
    return value


#: A camera's number: a float (or a NumPy scalar).
Number = Annotated[float, BeforeValidator(_number)]
#: An image size: a whole number of pixels in 2..16384.
Pixels = Annotated[int, BeforeValidator(_pixels), Field(gt=1, lt=16385)]


def radial_fold_radius(k1: float, k2: float) -> float:
    """Undistorted normalised radius where the radial model r (1 + k1 r^2 + k2 r^4) folds over.

    The smallest r > 0 where d/dr [r (1 + k1 r^2 + k2 r^4)] = 1 + 3 k1 r^2 + 5 k2 r^4 reaches 0:
    beyond it the model maps farther rays nearer the centre. inf when it never does.
    """
    if k2 == 0.0:
        return math.inf if k1 >= 0.0 else math.sqrt(-1.0 / (3.0 * k1))
    discriminant = 9.0 * k1 * k1 - 20.0 * k2
    if discriminant < 0.0:
        return math.inf
    root = math.sqrt(discriminant)
    squares = [
        s for s in ((-3.0 * k1 - root) / (10.0 * k2), (-3.0 * k1 + root) / (10.0 * k2)) if s > 0.0
    ]
    return math.sqrt(min(squares)) if squares else math.inf


@config_section(
    prefix="camera", words=NumberWords("a number", "a number", "a number", "a number"), kw_only=True
)
class CameraConfig:
    """A level pinhole camera on the robot (default: the MYNT EYE S1030 preset).

    The intrinsics follow from ``hfov_deg`` with square pixels and the principal point at the
    image centre ``((width_px - 1) / 2, (height_px - 1) / 2)`` (OpenCV pixel coordinates, pixel
    centres at integers: the default of every tau computation, :mod:`taunav.pipeline.stages`)
    unless overridden; read the resolved
    values from :attr:`fx_px`, :attr:`fy_px`, :attr:`cx_px`, :attr:`cy_px`. The overrides are
    kept as given, so ``dataclasses.replace(camera, hfov_deg=...)`` re-derives the focal length.
    """

    width_px: Pixels = 752
    """Image width, pixels (CLI key ``camera.width_px``)."""
    height_px: Pixels = 480
    """Image height, pixels (``camera.height_px``)."""
    hfov_deg: Annotated[Number, Field(gt=0.0, lt=180.0)] = 122.0
    """Horizontal field of view, degrees (``camera.hfov_deg``); not used when
    ``focal_x_px`` is given."""
    rate_hz: Annotated[Number, Field(gt=0.0)] = 60.0
    """Frame rate."""
    mount_height_m: Annotated[Number, Field(gt=0.0)] = 0.3
    """Height of the optical centre above the floor."""
    focal_x_px: Annotated[Number, Field(gt=0.0)] | None = None
    """Override of the horizontal focal length, pixels; None derives it."""
    focal_y_px: Annotated[Number, Field(gt=0.0)] | None = None
    """Override of the vertical focal length; None means equal to fx (square)."""
    principal_x_px: Number | None = None
    """Override of the principal point's column; None means the image centre, (width_px - 1) /
    2."""
    principal_y_px: Number | None = None
    """Override of the principal point's row; None means (height_px - 1) / 2."""
    k1: Number = 0.0
    """Radial lens distortion, second order (OpenCV model, dimensionless): a ray at normalised
    pinhole radius r is imaged at r (1 + k1 r^2 + k2 r^4); 0 = none, < 0 barrel (a wide-angle lens,
    e.g. -0.3), > 0 pincushion. The pinhole intrinsics are then those of the calibration (fx from
    ``hfov_deg`` or ``focal_x_px``), the frames are distorted, and the run's pipeline undistorts
    feature positions with them. The model must not fold over inside the image (a ConfigError says
    when it does)."""
    k2: Number = 0.0
    """Radial lens distortion, fourth order (OpenCV ``k2``); 0 = none."""

    def __post_init__(self) -> None:
        if self.has_distortion:
            self._check_distortion()

    def _check_distortion(self) -> None:
        """ConfigError unless the radial model maps every pixel of the image to one ray."""
        fold = radial_fold_radius(self.k1, self.k2)
        if not math.isfinite(fold):
            return
        reach = fold * (1.0 + self.k1 * fold**2 + self.k2 * fold**4)
        # The image extends half a pixel beyond the outer pixel centres.
        corners_x = (
            (-0.5 - self.cx_px) / self.fx_px,
            (self.width_px - 0.5 - self.cx_px) / self.fx_px,
        )
        corners_y = (
            (-0.5 - self.cy_px) / self.fy_px,
            (self.height_px - 0.5 - self.cy_px) / self.fy_px,
        )
        corner = max(math.hypot(x, y) for x in corners_x for y in corners_y)
        if corner >= reach:
            msg = (
                f"camera.k1: with k1={self.k1:g}, k2={self.k2:g} the lens model folds over at "
                f"normalised radius {fold:.3g} (imaged at {reach:.3g}), inside the image "
                f"(its corners are at {corner:.3g}); expected a lens that maps the whole image: "
                "a smaller |k1|, a k2 > 0, or a longer focal length (hfov_deg, focal_x_px)"
            )
            raise ConfigError(msg)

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
    def has_distortion(self) -> bool:
        """Whether the lens distorts (k1 or k2 non-zero)."""
        return self.k1 != 0.0 or self.k2 != 0.0

    @property
    def distortion(self) -> tuple[float, float, float, float]:
        """OpenCV distortion coefficients (k1, k2, p1, p2): no tangential terms."""
        return (self.k1, self.k2, 0.0, 0.0)

    @property
    def period_s(self) -> float:
        """Time between frames, 1 / rate_hz."""
        return 1.0 / self.rate_hz

    def camera_matrix(self) -> FloatArray:
        """The 3x3 intrinsic matrix K (OpenCV convention)."""
        return np.array(
            [[self.fx_px, 0.0, self.cx_px], [0.0, self.fy_px, self.cy_px], [0.0, 0.0, 1.0]]
        )

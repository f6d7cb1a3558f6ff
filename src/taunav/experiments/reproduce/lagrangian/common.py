"""Pieces shared by the Lagrangian simulations and studies: checks, array types, the robot.

The configuration checks raise :class:`~taunav.errors.ConfigError` naming the owner and field
(configs are built from untyped data too); :func:`ideal_unicycle` is the robot of thesis 3.1;
:func:`median` and :func:`pct` summarise relative errors in the claims.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from taunav.errors import ConfigError
from taunav.perception import TrackerConfig
from taunav.sim import CameraConfig, RobotConfig, RobotModel

__all__ = [
    "BoolArray",
    "FloatArray",
    "IntArray",
    "check_components",
    "check_count",
    "check_fraction",
    "check_number",
    "ideal_unicycle",
    "median",
    "pct",
]

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]
BoolArray = npt.NDArray[np.bool_]


def check_number(
    owner: str, name: str, value: object, *, low: float, low_open: bool = True
) -> float:
    """``value`` as a finite float above ``low`` (or at least ``low`` if not ``low_open``).

    Raises:
        ConfigError: Naming ``owner.name``, for a bool, a non-number or one out of range.
    """
    number = math.nan
    if not isinstance(value, bool) and isinstance(value, int | float | np.integer | np.floating):
        number = float(value)
    ok = math.isfinite(number) and (number > low if low_open else number >= low)
    if not ok:
        bound = f"> {low:g}" if low_open else f">= {low:g}"
        msg = f"{owner}.{name}: expected a finite number {bound}, got {value!r}"
        raise ConfigError(msg)
    return number


def check_count(owner: str, name: str, value: object, *, low: int) -> int:
    """``value`` as an int of at least ``low``.

    Raises:
        ConfigError: Naming ``owner.name``, for a bool, a non-integer or one below ``low``.
    """
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < low:
        msg = f"{owner}.{name}: expected an integer >= {low}, got {value!r}"
        raise ConfigError(msg)
    return int(value)


def check_components(owner: str, camera: object, tracker: object) -> None:
    """Check a config's camera and tracker types.

    Raises:
        ConfigError: Naming ``owner.camera`` or ``owner.tracker``.
    """
    # Typed object: configs are built from untyped data too.
    if not isinstance(camera, CameraConfig):
        msg = f"{owner}.camera: expected a CameraConfig, got {camera!r}"
        raise ConfigError(msg)
    if not isinstance(tracker, TrackerConfig):
        msg = f"{owner}.tracker: expected a TrackerConfig, got {tracker!r}"
        raise ConfigError(msg)


def check_fraction(owner: str, name: str, value: object) -> float:
    """``value`` as a trim fraction in [0, 0.5).

    Raises:
        ConfigError: Naming ``owner.name``.
    """
    number = check_number(owner, name, value, low=0.0, low_open=False)
    if number >= 0.5:
        msg = f"{owner}.{name}: expected a fraction in [0, 0.5), got {value!r}"
        raise ConfigError(msg)
    return number


def ideal_unicycle(speed_mps: float) -> RobotConfig:
    """A unicycle at ``speed_mps`` without acceleration limits (eq. 3.1)."""
    # Eq. 3.1 as the thesis's section 3.1 states it: the commanded (v, u) applies at once, so
    # a sense phase is straight from its first physics step.
    return RobotConfig(
        model=RobotModel.UNICYCLE,
        speed_mps=speed_mps,
        max_accel_mps2=math.inf,
        max_yaw_accel_radps2=math.inf,
    )


def median(values: FloatArray) -> float:
    """The median, NaN for no values."""
    return float(np.median(values)) if values.size else math.nan


def pct(value: float) -> str:
    """A relative value as a percentage with one decimal, ``n/a`` if not finite."""
    return "n/a" if not math.isfinite(value) else f"{100.0 * value:.1f}%"

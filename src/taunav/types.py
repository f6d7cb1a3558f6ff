"""Data that flows between perception, control and the robot (DESIGN.md section 1).

These are values: frozen dataclasses, validated when made, never mutated.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import Enum
from typing import TYPE_CHECKING, Final

import numpy as np
import numpy.typing as npt

from taunav.errors import InputError

if TYPE_CHECKING:
    from collections.abc import Iterator

__all__ = [
    "REGION_NAMES",
    "Command",
    "FloatArray",
    "FlowField",
    "Pose2D",
    "RoiTaus",
    "Side",
    "check_command",
]

FloatArray = npt.NDArray[np.float64]

#: Names of the five regions of interest, left to right (thesis fig. 5.7: fl, l, c, r, fr).
REGION_NAMES: Final = ("far_left", "left", "centre", "right", "far_right")

#: Value of a missing region tau on the wire (TauValues.msg, thesis ch. 5.2).
WIRE_MISSING: Final = -1.0

_NO_SPREAD: Final = (math.nan, math.nan, math.nan, math.nan, math.nan)


def _as_1d_float(name: str, value: npt.ArrayLike) -> FloatArray:
    array = np.asarray(value, dtype=np.float64)
    if array.ndim != 1:
        msg = f"FlowField.{name}: expected a 1-D array, got shape {array.shape}"
        raise InputError(msg)
    array.setflags(write=False)
    return array


@dataclass(frozen=True)
class FlowField:
    """Sparse optical flow between two frames (OpticalFlow.msg, thesis fig. 5.4).

    Points are in OpenCV pixel coordinates of the *current* frame (column right, row down);
    velocities are (current - previous) / dt_s in pixels per second.

    Attributes:
        width_px: Image width.
        height_px: Image height.
        dt_s: Time between the previous and the current frame, > 0.
        x_px: Shape (N,), column of each feature.
        y_px: Shape (N,), row of each feature.
        vx_pxps: Shape (N,), column velocity.
        vy_pxps: Shape (N,), row velocity.
        stamp_s: Stamp of the current frame.
    """

    width_px: int
    height_px: int
    dt_s: float
    x_px: FloatArray
    y_px: FloatArray
    vx_pxps: FloatArray
    vy_pxps: FloatArray
    stamp_s: float = 0.0

    def __post_init__(self) -> None:
        for name in ("x_px", "y_px", "vx_pxps", "vy_pxps"):
            object.__setattr__(self, name, _as_1d_float(name, getattr(self, name)))
        sizes = {self.x_px.size, self.y_px.size, self.vx_pxps.size, self.vy_pxps.size}
        if len(sizes) != 1:
            msg = f"FlowField: x, y, vx, vy must have one length, got {sorted(sizes)}"
            raise InputError(msg)
        if not (math.isfinite(self.dt_s) and self.dt_s > 0.0):
            msg = f"FlowField.dt_s: expected a finite value > 0, got {self.dt_s!r}"
            raise InputError(msg)
        if self.width_px <= 0 or self.height_px <= 0:
            msg = f"FlowField: expected a positive size, got {self.width_px}x{self.height_px}"
            raise InputError(msg)

    @property
    def size(self) -> int:
        """Number of features."""
        return int(self.x_px.size)

    @property
    def n_seen(self) -> int:
        """Features of the frame pair (the same as ``size``; see ``SpaController``)."""
        return int(self.x_px.size)


@dataclass(frozen=True)
class RoiTaus:
    """Mean time-to-transit per region of interest (TauValues.msg, thesis fig. 5.8).

    Attributes:
        far_left: Seconds, NaN when the region has too few features.
        left: Seconds, NaN when missing.
        centre: Seconds, NaN when missing.
        right: Seconds, NaN when missing.
        far_right: Seconds, NaN when missing.
        counts: Features that contributed per region, in REGION_NAMES order (after trimming).
        stamp_s: Stamp of the newest frame that contributed.
        spreads_s: Standard deviation of the samples each region's tau averages (after
            trimming), seconds, REGION_NAMES order, NaN where the region is missing or the
            spread is unknown (a tau from the wire). With ``counts`` the region's confidence:
            its standard error is ``spread / sqrt(count)``.
    """

    far_left: float = math.nan
    left: float = math.nan
    centre: float = math.nan
    right: float = math.nan
    far_right: float = math.nan
    counts: tuple[int, int, int, int, int] = field(default=(0, 0, 0, 0, 0))
    stamp_s: float = 0.0
    spreads_s: tuple[float, float, float, float, float] = field(default=_NO_SPREAD)

    def __post_init__(self) -> None:
        for name in REGION_NAMES:
            value = float(getattr(self, name))
            if math.isinf(value):
                msg = f"RoiTaus.{name}: expected a finite value or NaN, got {value}"
                raise InputError(msg)
            object.__setattr__(self, name, value)
        spreads = tuple(float(v) for v in self.spreads_s)
        if len(spreads) != len(REGION_NAMES) or any(math.isinf(v) or v < 0.0 for v in spreads):
            msg = (
                f"RoiTaus.spreads_s: expected {len(REGION_NAMES)} values >= 0 or NaN, "
                f"got {self.spreads_s!r}"
            )
            raise InputError(msg)
        object.__setattr__(self, "spreads_s", spreads)

    @classmethod
    def missing(cls, *, stamp_s: float = 0.0) -> RoiTaus:
        """All regions missing."""
        return cls(stamp_s=stamp_s)

    @classmethod
    def from_array(
        cls,
        taus_s: npt.ArrayLike,
        *,
        counts: tuple[int, int, int, int, int] = (0, 0, 0, 0, 0),
        stamp_s: float = 0.0,
        spreads_s: npt.ArrayLike | None = None,
    ) -> RoiTaus:
        """Build from a length-5 array in REGION_NAMES order (NaN = missing).

        ``spreads_s``: length 5, REGION_NAMES order, NaN = unknown; None = all unknown.
        """
        values = np.asarray(taus_s, dtype=np.float64).reshape(-1)
        if values.size != len(REGION_NAMES):
            msg = f"RoiTaus: expected {len(REGION_NAMES)} values, got {values.size}"
            raise InputError(msg)
        fl, lt, ce, rt, fr = (float(v) for v in values)
        spreads = _NO_SPREAD
        if spreads_s is not None:
            given = np.asarray(spreads_s, dtype=np.float64).reshape(-1)
            if given.size != len(REGION_NAMES):
                msg = f"RoiTaus: expected {len(REGION_NAMES)} spreads, got {given.size}"
                raise InputError(msg)
            sfl, slt, sce, srt, sfr = (float(v) for v in given)
            spreads = (sfl, slt, sce, srt, sfr)
        return cls(fl, lt, ce, rt, fr, counts=counts, stamp_s=stamp_s, spreads_s=spreads)

    @classmethod
    def from_wire(
        cls,
        *,
        tau_fl: float,
        tau_l: float,
        tau_c: float,
        tau_r: float,
        tau_fr: float,
        stamp_s: float = 0.0,
    ) -> RoiTaus:
        """Build from TauValues.msg fields, where a negative or non-finite value is missing."""

        def clean(value: float) -> float:
            return float(value) if math.isfinite(value) and value >= 0.0 else math.nan

        return cls(
            clean(tau_fl), clean(tau_l), clean(tau_c), clean(tau_r), clean(tau_fr), stamp_s=stamp_s
        )

    def to_wire(self) -> dict[str, float]:
        """TauValues.msg fields, with -1 for a missing region."""

        def wire(value: float) -> float:
            return WIRE_MISSING if math.isnan(value) else value

        return {
            "tau_fl": wire(self.far_left),
            "tau_l": wire(self.left),
            "tau_c": wire(self.centre),
            "tau_r": wire(self.right),
            "tau_fr": wire(self.far_right),
        }

    def as_array(self) -> FloatArray:
        """Shape (5,), REGION_NAMES order, NaN = missing."""
        return np.array([getattr(self, name) for name in REGION_NAMES], dtype=np.float64)

    def valid(self) -> tuple[bool, bool, bool, bool, bool]:
        """Whether each region (REGION_NAMES order) holds a value."""
        fl, lt, ce, rt, fr = (not math.isnan(getattr(self, n)) for n in REGION_NAMES)
        return (fl, lt, ce, rt, fr)


@dataclass(frozen=True)
class Command:
    """Velocity command to the robot (geometry_msgs/Twist linear.x and angular.z).

    Attributes:
        speed_mps: Forward speed along the body x axis.
        yaw_rate_radps: Turning rate u of eq. 3.1; positive turns left (counter-clockwise).
    """

    speed_mps: float = 0.0
    yaw_rate_radps: float = 0.0

    def __post_init__(self) -> None:
        for name in ("speed_mps", "yaw_rate_radps"):
            value = float(getattr(self, name))
            if not math.isfinite(value):
                msg = f"Command.{name}: expected a finite number, got {value}"
                raise InputError(msg)
            object.__setattr__(self, name, value)

    def __iter__(self) -> Iterator[float]:  # so `speed, yaw_rate = command` works
        yield self.speed_mps
        yield self.yaw_rate_radps

    @classmethod
    def stop(cls) -> Command:
        """Zero speed, zero turn."""
        return cls(0.0, 0.0)


def check_command(command: Command | tuple[float, float] | npt.ArrayLike) -> Command:
    """Return a validated :class:`Command` from a Command or a (speed_mps, yaw_rate_radps) pair.

    Raises:
        InputError: If the value is not a pair of finite numbers.
    """
    if isinstance(command, Command):
        return command
    try:
        pair = np.asarray(command, dtype=np.float64).reshape(-1)
    except (TypeError, ValueError) as exc:
        msg = f"command: expected (speed_mps, yaw_rate_radps), got {command!r}"
        raise InputError(msg) from exc
    if pair.size != 2:
        msg = f"command: expected 2 numbers (speed_mps, yaw_rate_radps), got {pair.size}"
        raise InputError(msg)
    return Command(float(pair[0]), float(pair[1]))


class Side(Enum):
    """Side of the robot (image left = robot left)."""

    LEFT = "left"
    RIGHT = "right"

    @property
    def sign(self) -> float:
        """+1 for LEFT, -1 for RIGHT: the sign of a yaw rate that turns towards this side."""
        return 1.0 if self is Side.LEFT else -1.0

    @property
    def other(self) -> Side:
        """The opposite side."""
        return Side.RIGHT if self is Side.LEFT else Side.LEFT


@dataclass(frozen=True)
class Pose2D:
    """Planar pose in the world frame (metres; heading in radians, counter-clockwise from +x).

    Raises:
        InputError: If a value is not a finite number.
    """

    x_m: float
    y_m: float
    theta_rad: float

    def __post_init__(self) -> None:
        for name in ("x_m", "y_m", "theta_rad"):
            value: object = getattr(self, name)
            number = (
                float(value)
                if isinstance(value, (int, float, np.integer, np.floating))
                and not isinstance(value, bool)
                else math.nan
            )
            if not math.isfinite(number):
                msg = f"Pose2D.{name}: expected a finite number, got {value!r}"
                raise InputError(msg)
            object.__setattr__(self, name, number)

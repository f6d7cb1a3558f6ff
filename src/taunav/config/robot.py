"""Robot section of the configuration: kinematic model, limits, footprint (``robot.*``).

``robot.speed_mps`` is the cruising speed the controller commands; the simulator's kinematics
(:mod:`taunav.sim.robot`) use the rest.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum

from taunav.errors import ConfigError

__all__ = ["RobotConfig", "RobotModel"]


class RobotModel(Enum):
    """Kinematic model of the simulated robot."""

    UNICYCLE = "unicycle"
    """Ideal unicycle, eq. 3.1: no lateral motion, only speed / yaw-rate / acceleration limits."""

    SKID_STEER = "skid-steer"
    """Skid-steered mobile robot of appendix B: lateral skid v_y = -x_ICR * omega (eq. B.7) and
    wheel-speed limits through eq. B.6."""


def _check_positive(name: str, value: float, *, allow_inf: bool = False) -> float:
    number = float(value)
    finite_ok = math.isfinite(number) or (allow_inf and number == math.inf)
    if not (finite_ok and number > 0.0):
        what = "a number > 0 (or inf for no limit)" if allow_inf else "a finite number > 0"
        msg = f"RobotConfig.{name}: expected {what}, got {value!r}"
        raise ConfigError(msg)
    return number


@dataclass(frozen=True)
class RobotConfig:
    """Robot model, limits and footprint; defaults are a Clearpath Jackal (DESIGN.md section 5).

    The velocity and acceleration limits are those of the Jackal's stock ROS velocity controller
    (`jackal_control/config/control.yaml`: 2.0 m/s, 4.0 rad/s, 20 m/s^2, 25 rad/s^2), which is
    what the thesis's Gazebo runs drove. The track is the Jackal's wheel separation (0.37559 m,
    `jackal_description`) times the 1.5 separation multiplier that controller uses to account for
    skidding, i.e. the effective 2c of eq. B.6.

    Attributes:
        model: Kinematic model; a string "unicycle" or "skid-steer" is accepted and converted.
        speed_mps: Cruising forward speed the controller commands (thesis ch. 3: 0.5 m/s), in
            [0, max_speed_mps].
        max_speed_mps: Limit on |forward speed|.
        max_yaw_rate_radps: Limit on |yaw rate|.
        max_accel_mps2: Limit on |d speed / dt|; inf disables it.
        max_yaw_accel_radps2: Limit on |d yaw rate / dt|; inf disables it.
        length_m: Footprint length along body x (Jackal-class: 0.51 m).
        width_m: Footprint width along body y (Jackal-class: 0.43 m).
        effective_track_m: SKID_STEER: 2c of eq. B.6, maps (v, omega) to the wheel speeds
            v_L = v - c omega, v_R = v + c omega.
        max_wheel_speed_mps: SKID_STEER: limit on |v_L| and |v_R|.
        x_icr_m: SKID_STEER: body-x coordinate of the instantaneous centre of rotation relative
            to the pose origin (the centre of mass in appendix B); the body skids laterally at
            v_y = -x_icr_m * omega (eq. B.7). With equal lateral friction per unit load the ICR
            sits under the centre of mass at low speed, hence the default 0; positive values
            put it ahead, so the rear swings out in a turn. Must lie within the footprint.
    """

    model: RobotModel = RobotModel.SKID_STEER
    speed_mps: float = 0.5
    max_speed_mps: float = 2.0
    max_yaw_rate_radps: float = 4.0
    max_accel_mps2: float = 20.0
    max_yaw_accel_radps2: float = 25.0
    length_m: float = 0.51
    width_m: float = 0.43
    effective_track_m: float = 0.37559 * 1.5
    max_wheel_speed_mps: float = 2.0
    x_icr_m: float = 0.0

    def __post_init__(self) -> None:
        model: object = self.model
        if isinstance(model, str):
            try:
                model = RobotModel(model)
            except ValueError:
                choices = ", ".join(repr(m.value) for m in RobotModel)
                msg = f"RobotConfig.model: expected one of {choices}, got {self.model!r}"
                raise ConfigError(msg) from None
        if not isinstance(model, RobotModel):
            msg = f"RobotConfig.model: expected a RobotModel, got {self.model!r}"
            raise ConfigError(msg)
        object.__setattr__(self, "model", model)
        for name in (
            "max_speed_mps",
            "max_yaw_rate_radps",
            "length_m",
            "width_m",
            "effective_track_m",
            "max_wheel_speed_mps",
        ):
            object.__setattr__(self, name, _check_positive(name, getattr(self, name)))
        for name in ("max_accel_mps2", "max_yaw_accel_radps2"):
            value = _check_positive(name, getattr(self, name), allow_inf=True)
            object.__setattr__(self, name, value)
        speed = float(self.speed_mps)
        if not (math.isfinite(speed) and 0.0 <= speed <= self.max_speed_mps):
            msg = (
                f"RobotConfig.speed_mps: expected a number in [0, max_speed_mps = "
                f"{self.max_speed_mps}], got {self.speed_mps!r}"
            )
            raise ConfigError(msg)
        object.__setattr__(self, "speed_mps", speed)
        x_icr = float(self.x_icr_m)
        if not (math.isfinite(x_icr) and abs(x_icr) <= self.length_m / 2.0):
            msg = (
                f"RobotConfig.x_icr_m: expected a number in [-length_m/2, length_m/2] = "
                f"[{-self.length_m / 2.0}, {self.length_m / 2.0}], got {self.x_icr_m!r}"
            )
            raise ConfigError(msg)
        object.__setattr__(self, "x_icr_m", x_icr)

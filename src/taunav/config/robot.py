"""Robot section of the configuration: kinematic model, limits, footprint (``robot.*``).

``robot.speed_mps`` is the cruising speed the controller commands; the simulator's kinematics
(:mod:`taunav.sim.robot`) use the rest.
"""

from __future__ import annotations

from enum import Enum
from typing import Annotated

from pydantic import BeforeValidator, Field

from taunav.config.section import config_section
from taunav.errors import ConfigError, did_you_mean

__all__ = ["RobotConfig", "RobotModel"]


class RobotModel(Enum):
    """Kinematic model of the simulated robot."""

    UNICYCLE = "unicycle"
    """Ideal unicycle, eq. 3.1: no lateral motion, only speed / yaw-rate / acceleration limits."""

    SKID_STEER = "skid-steer"
    """Skid-steered mobile robot of appendix B: lateral skid v_y = -x_ICR * omega (eq. B.7) and
    wheel-speed limits through eq. B.6."""


def _model(value: object) -> object:
    """The model's message lists the names as written in a file: 'unicycle', 'skid-steer'."""
    names = [m.value for m in RobotModel]
    if isinstance(value, RobotModel):
        return value
    if value in names:
        return RobotModel(value)
    choices = ", ".join(repr(name) for name in names)
    hint = did_you_mean(value, names) if isinstance(value, str) else ""
    msg = f"RobotConfig.model: expected one of {choices}, got {value!r}{hint}"
    raise ConfigError(msg)


#: A limit: a finite number > 0.
Limit = Annotated[float, Field(gt=0.0)]
#: A limit that inf switches off: a number > 0 or inf.
OptionalLimit = Annotated[float, Field(gt=0.0, allow_inf_nan=True)]


@config_section()
class RobotConfig:
    """Robot model, limits and footprint; defaults are a Clearpath Jackal (DESIGN.md section 5).

    The velocity and acceleration limits are those of the Jackal's stock ROS velocity controller
    (`jackal_control/config/control.yaml`: 2.0 m/s, 4.0 rad/s, 20 m/s^2, 25 rad/s^2), which is
    what the thesis's Gazebo runs drove. The track is the Jackal's wheel separation (0.37559 m,
    `jackal_description`) times the 1.5 separation multiplier that controller uses to account for
    skidding, i.e. the effective 2c of eq. B.6.
    """

    model: Annotated[RobotModel, BeforeValidator(_model)] = RobotModel.SKID_STEER
    """Kinematic model; a string "unicycle" or "skid-steer" is accepted and converted."""
    speed_mps: Annotated[float, Field(ge=0.0)] = 0.5
    """Cruising forward speed the controller commands (thesis ch. 3: 0.5 m/s), in [0,
    max_speed_mps]."""
    max_speed_mps: Limit = 2.0
    """Limit on |forward speed|."""
    max_yaw_rate_radps: Limit = 4.0
    """Limit on |yaw rate|."""
    max_accel_mps2: OptionalLimit = 20.0
    """Limit on |d speed / dt|; inf disables it."""
    max_yaw_accel_radps2: OptionalLimit = 25.0
    """Limit on |d yaw rate / dt|; inf disables it."""
    length_m: Limit = 0.51
    """Footprint length along body x (Jackal-class: 0.51 m)."""
    width_m: Limit = 0.43
    """Footprint width along body y (Jackal-class: 0.43 m)."""
    effective_track_m: Limit = 0.37559 * 1.5
    """SKID_STEER: 2c of eq. B.6, maps (v, omega) to the wheel speeds v_L = v - c omega, v_R = v +
    c omega."""
    max_wheel_speed_mps: Limit = 2.0
    """SKID_STEER: limit on |v_L| and |v_R|."""
    x_icr_m: float = 0.0
    """SKID_STEER: body-x coordinate of the instantaneous centre of rotation relative to the pose
    origin (the centre of mass in appendix B); the body skids laterally at v_y = -x_icr_m * omega
    (eq. B.7). With equal lateral friction per unit load the ICR sits under the centre of mass at
    low speed, hence the default 0; positive values put it ahead, so the rear swings out in a turn.
    Must lie within the footprint."""

    def __post_init__(self) -> None:
        if self.speed_mps > self.max_speed_mps:
            msg = (
                f"RobotConfig.speed_mps: expected a number in [0, max_speed_mps = "
                f"{self.max_speed_mps}], got {self.speed_mps!r}"
            )
            raise ConfigError(msg)
        if abs(self.x_icr_m) > self.length_m / 2.0:
            msg = (
                f"RobotConfig.x_icr_m: expected a number in [-length_m/2, length_m/2] = "
                f"[{-self.length_m / 2.0}, {self.length_m / 2.0}], got {self.x_icr_m!r}"
            )
            raise ConfigError(msg)

"""Robot kinematics of the simulator: ideal unicycle (eq. 3.1) and skid-steer (appendix B).

Frames: the pose is the body frame origin in the world floor plan (x, y in metres, heading theta
counter-clockwise from +x, radians). Body x points forward, body y to the left, a positive yaw
rate turns left (DESIGN.md section 3).

The integration is exact: over one physics step the applied body velocity (v_x, v_y, omega) is
held constant, so the body moves along a circular arc whose end point has a closed form. For the
unicycle this is the exact solution of eq. 3.1; for the skid-steer model it is the exact solution
of q' = S(q) eta (appendix B, with S(q) built from eq. B.1 and the constraint B.7).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from taunav.config.robot import RobotConfig, RobotModel
from taunav.errors import InputError
from taunav.sim.world import Pose2D
from taunav.types import Command, check_command

__all__ = [
    "BodyVelocity",
    "RobotConfig",
    "RobotModel",
    "RobotState",
    "advance_pose",
    "body_velocity",
    "clip_velocity",
    "limit_acceleration",
    "step_pose",
    "step_robot",
    "wrap_angle_rad",
]

#: Below this |omega * dt| the arc is evaluated with its Taylor series: sin(x)/x and
#: (1 - cos x)/x lose all their digits to cancellation near 0.
_SMALL_ANGLE_RAD = 1e-4


@dataclass(frozen=True)
class BodyVelocity:
    """Velocity of the body frame, expressed in the body frame.

    Attributes:
        forward_mps: v_x, along body x.
        lateral_mps: v_y, along body y (left); nonzero only for a skidding skid-steer.
        yaw_rate_radps: omega, counter-clockwise.
    """

    forward_mps: float
    lateral_mps: float
    yaw_rate_radps: float


@dataclass(frozen=True)
class RobotState:
    """Pose and the velocity actually applied during the last physics step.

    Attributes:
        pose: Body frame in the world.
        speed_mps: Applied forward speed (after limits).
        yaw_rate_radps: Applied yaw rate (after limits).
    """

    pose: Pose2D
    speed_mps: float = 0.0
    yaw_rate_radps: float = 0.0

    @property
    def command(self) -> Command:
        """The applied velocity as a Command."""
        return Command(self.speed_mps, self.yaw_rate_radps)


def wrap_angle_rad(angle_rad: float) -> float:
    """Wrap an angle to [-pi, pi] (IEEE remainder, so pi stays pi)."""
    return math.remainder(angle_rad, math.tau)


def _check_dt(dt_s: float) -> float:
    dt = float(dt_s)
    if not (math.isfinite(dt) and dt > 0.0):
        msg = f"dt_s: expected a finite number > 0, got {dt_s!r}"
        raise InputError(msg)
    return dt


def clip_velocity(command: Command | tuple[float, float], *, config: RobotConfig) -> Command:
    """Validate a command and clip it to the velocity limits of the robot.

    Speed and yaw rate are clipped to +-max_speed_mps and +-max_yaw_rate_radps. For SKID_STEER
    the wheel speeds of eq. B.6, v_L = v - c omega and v_R = v + c omega, are then kept within
    +-max_wheel_speed_mps by scaling (v, omega) down together, which keeps the curvature
    omega / v, hence the path, of the command.

    Args:
        command: A Command or a (speed_mps, yaw_rate_radps) pair.
        config: Robot limits.

    Returns:
        The feasible command.

    Raises:
        InputError: If the command is not a pair of finite numbers.
    """
    speed_mps, yaw_rate_radps = check_command(command)
    speed_mps = min(max(speed_mps, -config.max_speed_mps), config.max_speed_mps)
    yaw_rate_radps = min(max(yaw_rate_radps, -config.max_yaw_rate_radps), config.max_yaw_rate_radps)
    if config.model is RobotModel.SKID_STEER:
        half_track_m = config.effective_track_m / 2.0
        fastest_wheel_mps = abs(speed_mps) + half_track_m * abs(yaw_rate_radps)
        if fastest_wheel_mps > config.max_wheel_speed_mps:
            scale = config.max_wheel_speed_mps / fastest_wheel_mps
            speed_mps *= scale
            yaw_rate_radps *= scale
    return Command(speed_mps, yaw_rate_radps)


def limit_acceleration(
    previous: Command, target: Command, dt_s: float, *, config: RobotConfig
) -> Command:
    """Move from the previous applied velocity towards the target within the acceleration limits.

    The step is taken along the straight line from `previous` to `target` in (v, omega), shortened
    until both |dv| <= max_accel_mps2 * dt_s and |d omega| <= max_yaw_accel_radps2 * dt_s. Since
    the set of feasible velocities is convex, a feasible previous and target give a feasible
    result.

    Args:
        previous: Velocity applied during the previous physics step.
        target: Feasible target velocity (see clip_velocity).
        dt_s: Physics step, > 0.
        config: Robot limits.

    Returns:
        The velocity to apply during this physics step.

    Raises:
        InputError: If dt_s is not a finite number > 0.
    """
    dt = _check_dt(dt_s)
    dv = target.speed_mps - previous.speed_mps
    dw = target.yaw_rate_radps - previous.yaw_rate_radps
    fraction = 1.0
    if abs(dv) > config.max_accel_mps2 * dt:
        fraction = min(fraction, config.max_accel_mps2 * dt / abs(dv))
    if abs(dw) > config.max_yaw_accel_radps2 * dt:
        fraction = min(fraction, config.max_yaw_accel_radps2 * dt / abs(dw))
    if fraction == 1.0:
        return target
    return Command(previous.speed_mps + fraction * dv, previous.yaw_rate_radps + fraction * dw)


def body_velocity(command: Command, *, config: RobotConfig) -> BodyVelocity:
    """Body-frame velocity produced by an applied (already feasible) command.

    UNICYCLE: (v, 0, u) (eq. 3.1). SKID_STEER: (v, -x_ICR * omega, omega) (eq. B.7).
    """
    lateral_mps = 0.0
    if config.model is RobotModel.SKID_STEER and config.x_icr_m != 0.0:
        lateral_mps = -config.x_icr_m * command.yaw_rate_radps
    return BodyVelocity(command.speed_mps, lateral_mps, command.yaw_rate_radps)


def advance_pose(pose: Pose2D, velocity: BodyVelocity, dt_s: float) -> Pose2D:
    """Exact pose after moving with a constant body velocity for dt_s seconds.

    With theta(t) = theta0 + omega t, the world velocity is R(theta(t)) (v_x, v_y) (eq. B.1), whose
    integral over [0, dt] is R(theta0) (v_x S - v_y C, v_x C + v_y S) with S = sin(omega dt) / omega
    and C = (1 - cos(omega dt)) / omega. dt_s may be negative (the pose dt_s seconds earlier), which
    the simulator uses to find the poses during a camera exposure.

    Args:
        pose: Start pose.
        velocity: Body velocity, held constant.
        dt_s: Duration, any finite number.

    Returns:
        The end pose, heading wrapped to [-pi, pi].
    """
    dt = float(dt_s)
    angle = velocity.yaw_rate_radps * dt
    if abs(angle) < _SMALL_ANGLE_RAD:
        # Taylor series of sin(a)/a and (1 - cos a)/a, times dt; error O(a^4) ~ 1e-16.
        s_s = dt * (1.0 - angle * angle / 6.0)
        c_s = dt * angle * (0.5 - angle * angle / 24.0)
    else:
        s_s = math.sin(angle) / velocity.yaw_rate_radps
        c_s = (1.0 - math.cos(angle)) / velocity.yaw_rate_radps
    dx_body = velocity.forward_mps * s_s - velocity.lateral_mps * c_s
    dy_body = velocity.forward_mps * c_s + velocity.lateral_mps * s_s
    cos_t, sin_t = math.cos(pose.theta_rad), math.sin(pose.theta_rad)
    return Pose2D(
        pose.x_m + cos_t * dx_body - sin_t * dy_body,
        pose.y_m + sin_t * dx_body + cos_t * dy_body,
        wrap_angle_rad(pose.theta_rad + angle),
    )


def step_pose(
    pose: Pose2D,
    command: Command | tuple[float, float],
    dt_s: float,
    *,
    config: RobotConfig,
) -> Pose2D:
    """Pose after holding a command for dt_s seconds, without acceleration limits.

    The command is validated and clipped to the velocity limits (clip_velocity), then integrated
    exactly (advance_pose): eq. 3.1 for UNICYCLE, q' = S(q) eta of appendix B for SKID_STEER.

    Args:
        pose: Start pose.
        command: A Command or a (speed_mps, yaw_rate_radps) pair.
        dt_s: Duration, > 0.
        config: Robot model and limits.

    Returns:
        The end pose, heading wrapped to [-pi, pi].

    Raises:
        InputError: If the command or dt_s is not finite (or dt_s <= 0).
    """
    dt = _check_dt(dt_s)
    applied = clip_velocity(command, config=config)
    return advance_pose(pose, body_velocity(applied, config=config), dt)


def step_robot(
    state: RobotState,
    command: Command | tuple[float, float],
    dt_s: float,
    *,
    config: RobotConfig,
) -> RobotState:
    """One physics step: validate, clip to limits, limit acceleration, integrate exactly.

    Args:
        state: Pose and the velocity applied during the previous step.
        command: Commanded velocity, a Command or a (speed_mps, yaw_rate_radps) pair.
        dt_s: Physics step, > 0.
        config: Robot model and limits.

    Returns:
        The new state; its speed_mps and yaw_rate_radps are what was applied in this step.

    Raises:
        InputError: If the command or dt_s is not finite (or dt_s <= 0).
    """
    dt = _check_dt(dt_s)
    target = clip_velocity(command, config=config)
    applied = limit_acceleration(state.command, target, dt, config=config)
    pose = advance_pose(state.pose, body_velocity(applied, config=config), dt)
    return RobotState(pose, applied.speed_mps, applied.yaw_rate_radps)

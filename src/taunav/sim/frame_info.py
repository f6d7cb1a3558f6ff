"""The `info` dict of `taunav.sim.env.NavEnv`'s frames, and its lazy ground truth.

Every `reset` and `step` returns one: the robot's pose and velocity, the times, what happened
(collision, goal, drops, faults), the clearances and the gyro, with the ground truth behind a
`GroundTruthAccessor` so a frame costs only its render unless someone asks for depth.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, cast

from taunav.sim.robot import RobotConfig, RobotState, body_velocity

if TYPE_CHECKING:
    from taunav.sim.faults import ActiveFaults
    from taunav.sim.frame_capture import FrameRenderer, TimedFrameRenderer
    from taunav.sim.ground_truth import GroundTruth
    from taunav.sim.world import Pose2D
    from taunav.types import Command

__all__ = ["GroundTruthAccessor", "frame_info"]


class GroundTruthAccessor:
    """Zero-argument callable returning the renderer's ground truth at one pose, computed once.

    The environment puts one in `info["ground_truth"]`, so a frame costs only its render unless
    someone asks for depth or geometric tau.
    """

    def __init__(self, renderer: FrameRenderer, pose: Pose2D, *, t_s: float | None = None) -> None:
        self._renderer = renderer
        self._pose = pose
        self._t_s = t_s  # a world with movers: the frame's time
        self._value: GroundTruth | None = None

    @property
    def pose(self) -> Pose2D:
        """Pose the ground truth is of."""
        return self._pose

    def __call__(self) -> GroundTruth:
        """The ground truth (rendered on the first call, then cached)."""
        if self._value is None:
            if self._t_s is None:
                self._value = self._renderer.ground_truth(self._pose)
            else:
                timed = cast("TimedFrameRenderer", self._renderer)
                self._value = timed.ground_truth(self._pose, t_s=self._t_s)
        return self._value


def frame_info(
    state: RobotState,
    *,
    robot: RobotConfig,
    renderer: FrameRenderer,
    stamp_s: float,
    frame_stamp_s: float,
    frame_index: int,
    dropped: bool,
    collided: bool,
    goal_reached: bool,
    clearance_m: float,
    episode_min_clearance_m: float,
    command: Command | None,
    physics_steps: int,
    faults: ActiveFaults,
    gyro: tuple[float, float],
    timed: bool = False,
) -> dict[str, Any]:
    """The info dict of one frame (its keys: the `NavEnv` class docstring).

    Args:
        state: The robot at the frame.
        robot: The robot's configuration (for the lateral velocity the state's command gives).
        renderer: The renderer the ground truth comes from.
        stamp_s: Simulation time of the frame.
        frame_stamp_s: Stamp of the image returned (older than `stamp_s` after a drop).
        frame_index: Frame number, 0 at reset.
        dropped: Whether the image is the last one again.
        collided: Whether the robot touched a surface.
        goal_reached: Whether the robot's centre is in the goal disc.
        clearance_m: Footprint clearance at the frame.
        episode_min_clearance_m: Smallest clearance over every physics step so far.
        command: The command requested; None at reset.
        physics_steps: Physics steps taken this frame.
        faults: Camera faults active at the frame.
        gyro: (true, measured) mean yaw rate over the frame period.
        timed: Whether the world has movers (the ground truth is then at `stamp_s`).
    """
    velocity = body_velocity(state.command, config=robot)
    pose = state.pose
    return {
        "pose": pose,
        "x_m": pose.x_m,
        "y_m": pose.y_m,
        "theta_rad": pose.theta_rad,
        "stamp_s": stamp_s,
        "frame_stamp_s": frame_stamp_s,
        "frame_index": frame_index,
        "frame_dropped": dropped,
        "collided": collided,
        "goal_reached": goal_reached,
        "min_clearance_m": clearance_m,
        "episode_min_clearance_m": episode_min_clearance_m,
        "speed_mps": state.speed_mps,
        "yaw_rate_radps": state.yaw_rate_radps,
        "lateral_speed_mps": velocity.lateral_mps,
        "command": command,
        "physics_steps": physics_steps,
        "ground_truth": GroundTruthAccessor(renderer, pose, t_s=stamp_s if timed else None),
        "sensor_faults": tuple(kind.value for kind in faults.kinds),
        "true_yaw_rate_radps": gyro[0],
        "gyro_yaw_rate_radps": gyro[1],
    }

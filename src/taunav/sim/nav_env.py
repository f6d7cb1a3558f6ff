"""The navigation environment's stepping: time, physics, collision, goal and the episode.

`NavEnv` is built by `taunav.sim.env.make` (or `make_from_config`) and documented there
(DESIGN.md section 8): `reset(seed=...)` places the robot, `step(command)` advances one camera
frame period in physics steps, checking collision and the goal at each. How a frame's image is
made (renderer, sensor effects, faults) is `taunav.sim.frame_capture`; its info dict is
`taunav.sim.frame_info`.
"""

from __future__ import annotations

import math
import operator
from typing import TYPE_CHECKING, Any

import numpy as np

from taunav.errors import ConfigError, InputError, WorldError
from taunav.sim.camera import CameraConfig
from taunav.sim.frame_capture import (
    FrameCapture,
    FrameRenderer,
    UInt8Image,
    render_options,
    takes_time,
)
from taunav.sim.frame_info import frame_info
from taunav.sim.geometry import (
    CONTACT_TOLERANCE_M,
    Obstacles,
    footprint_clearance_m,
    mover_obstacles,
    obstacles_from_world,
)
from taunav.sim.movers import Mover, mover_max_shift_m
from taunav.sim.renderer import Renderer
from taunav.sim.robot import RobotConfig, RobotState, step_robot, wrap_angle_rad
from taunav.sim.sensor import Gyro, SensorConfig, SensorEffects, resolve_sensor
from taunav.sim.world import Pose2D, World, random_start
from taunav.types import Command, check_command

if TYPE_CHECKING:
    import numpy.typing as npt

__all__ = ["DEFAULT_SEED", "NavEnv"]

#: Seed used by `NavEnv.reset` when none is given: every unseeded reset is the same run.
DEFAULT_SEED = 0

#: Allowance for rounding in the clearance bound of `NavEnv.step` (clearances are exact to
#: ~1e-14 m in worlds of a few hundred metres).
_BOUND_SLACK_M = 1e-9


def _check_movers(world: World, renderer: FrameRenderer) -> tuple[Mover, ...]:
    """The world's movers, once the renderer is known to draw them at a time."""
    if world.movers and not takes_time(renderer):
        msg = (
            f"renderer: world {world.name!r} has movers; expected a renderer whose render "
            f"and ground_truth take t_s (taunav.sim.renderer.Renderer), got "
            f"{type(renderer).__name__}"
        )
        raise ConfigError(msg)
    return world.movers


class NavEnv:
    """A robot with a camera in a world, stepped one camera frame at a time.

    Time: `stamp_s` of frame k is k / camera.rate_hz (frame 0 is the reset frame). Between two
    frames the robot is integrated in n = ceil(physics_hz / rate_hz) equal physics steps (so each
    is at most 1 / physics_hz long and a frame period is covered exactly), each with the exact
    arc of `taunav.sim.robot.step_robot`. The robot starts at rest; commands pass through the
    robot's velocity and acceleration limits.

    Collision: checked after every physics step with the exact footprint test of
    `taunav.sim.geometry`; on contact the robot stops where it touched (clearance 0). The test
    is skipped only at a step before a frame's last where a lower bound proves it moot: the
    clearance one step earlier minus how far any point of the footprint can have moved is
    above both the contact tolerance and the episode's minimum clearance, so neither a contact
    nor `episode_min_clearance_m` can depend on it. Goal: the
    robot's centre inside the goal disc. Either ends the episode (`terminated`); the time limit
    truncates it. Stepping an ended episode raises InputError until `reset`.

    Sensor effects (`SensorConfig`, the ``sensor`` section, or its resolved `SensorEffects`; off
    by default) draw from a child of the episode's Generator. Shading is the renderer's: the
    environment's own renderer gets it from `sensor`; a `Renderer` passed in must have been
    built with the same (`render_options`), else ConfigError.
    A dropped frame returns the last delivered image again with `info["frame_dropped"] = True`;
    `info["stamp_s"]` still advances (simulation time) while `info["frame_stamp_s"]` keeps the
    stamp at which the returned image was taken, so a consumer can skip it.
    Camera faults (``sensor.faults``, `taunav.sim.faults`) act by the frame stamp: during a
    drop_burst every frame is dropped like that; during a freeze the last delivered image comes
    again, not flagged, with `frame_stamp_s` the new stamp (a stuck driver); blackout, occlusion
    and exposure steps change the light before the sensor's noise. `info["sensor_faults"]`
    names the faults active at the frame (their `FaultKind` values, e.g. ``("blackout",)``).

    `info` keys: `pose` (Pose2D), `x_m`, `y_m`, `theta_rad`, `stamp_s`, `frame_stamp_s`,
    `frame_index`, `frame_dropped`, `collided`, `goal_reached`, `min_clearance_m` (footprint to
    the nearest surface at this frame, metres, 0 on contact),
    `episode_min_clearance_m` (smallest over every physics step so far), `speed_mps`,
    `yaw_rate_radps`, `lateral_speed_mps` (the velocity applied during the last physics step),
    `command` (the Command requested; None at reset), `physics_steps` (taken this frame),
    `ground_truth` (GroundTruthAccessor: call it for the renderer's ground truth at `pose`),
    `frame_rendered` (False when `step(..., render=False)` made no new image), `sensor_faults`,
    `true_yaw_rate_radps` (the mean yaw rate over the frame period that ended at this frame,
    wrapped heading change over the period; 0 at reset) and `gyro_yaw_rate_radps` (the gyro's
    reading of it: plus ``sensor.gyro_bias_radps`` and Gaussian noise of
    ``sensor.gyro_noise_radps``, from a child Generator of its own, so the gyro changes no
    camera frame).

    Args:
        world: The world to drive in.
        camera: Camera; default `CameraConfig()` (MYNT EYE S1030: 752x480, 122 deg, 60 Hz).
        robot: Robot; default `RobotConfig()` (Jackal-class skid-steer, 0.5 m/s cruise).
        physics_hz: Physics rate, > 0: each frame period is split into
            ceil(physics_hz / rate_hz) equal steps, so steps are at most 1 / physics_hz long.
        sensor: Sensor effects (a `SensorConfig` section or resolved `SensorEffects`); default
            none.
        time_limit_s: Episode length; default the world's `time_limit_s`.
        renderer: Renderer to use instead of `Renderer(world, camera, options=render_options(
            sensor))` (e.g. a cheaper stand-in).

    Raises:
        ConfigError: If physics_hz, time_limit_s or the sensor exposure is out of range, or a
            `Renderer` passed in shades differently from `sensor`.
    """

    def __init__(
        self,
        world: World,
        *,
        camera: CameraConfig | None = None,
        robot: RobotConfig | None = None,
        physics_hz: float = 100.0,
        sensor: SensorConfig | SensorEffects | None = None,
        time_limit_s: float | None = None,
        renderer: FrameRenderer | None = None,
    ) -> None:
        given: object = world  # typed callers cannot get this wrong; untyped ones can
        if not isinstance(given, World):
            msg = f"NavEnv: expected a World, got {type(given).__name__}"
            raise WorldError(msg)
        self._world = world
        self._camera = CameraConfig() if camera is None else camera
        self._robot = RobotConfig() if robot is None else robot
        self._sensor = resolve_sensor(sensor)
        hz = float(physics_hz)
        if not (math.isfinite(hz) and hz > 0.0):
            msg = f"physics_hz: expected a finite number > 0, got {physics_hz!r}"
            raise ConfigError(msg)
        self._physics_hz = hz
        rate_hz = float(self._camera.rate_hz)
        if not (math.isfinite(rate_hz) and rate_hz > 0.0):
            msg = f"camera.rate_hz: expected a finite number > 0, got {self._camera.rate_hz!r}"
            raise ConfigError(msg)
        self._rate_hz = rate_hz
        limit = world.time_limit_s if time_limit_s is None else float(time_limit_s)
        if not (math.isfinite(limit) and limit > 0.0):
            msg = f"time_limit_s: expected a finite number > 0, got {limit!r}"
            raise ConfigError(msg)
        self._time_limit_s = limit
        # Integer frame counts, so 120 s at 60 Hz is exactly 7200 frames despite rounding.
        self._max_frames = max(1, math.ceil(limit * rate_hz - 1e-9))
        self._substeps = max(1, math.ceil(hz / rate_hz - 1e-9))
        if self._sensor.exposure_s > 1.0 / rate_hz:
            msg = (
                f"sensor.exposure_s: expected at most one frame period "
                f"(1 / camera.rate_hz = {1.0 / rate_hz} s), got {self._sensor.exposure_s}"
            )
            raise ConfigError(msg)
        if isinstance(renderer, Renderer):
            shading = (renderer.options.shading, renderer.options.shading_falloff_m)
            wanted = (self._sensor.shading, self._sensor.shading_falloff_m)
            if shading != wanted:
                msg = (
                    f"sensor.shading: the renderer passed in shades with (shading, "
                    f"shading_falloff_m) = {shading}, the sensor asks for {wanted}; build it "
                    "with options=render_options(sensor)"
                )
                raise ConfigError(msg)
        self._renderer: FrameRenderer = (
            Renderer(world, self._camera, options=render_options(self._sensor))
            if renderer is None
            else renderer
        )
        self._movers = _check_movers(world, self._renderer)
        self._capture = FrameCapture(
            self._renderer,
            sensor=self._sensor,
            camera=self._camera,
            robot=self._robot,
            timed=bool(self._movers),
        )
        self._gyro = Gyro(self._sensor)
        self._obstacles = obstacles_from_world(world)
        # Farthest any point of a mover can move in one physics step (0 without movers): the
        # sub-step bound must allow for an object closing the gap on its own.
        self._mover_shift_m = max(
            (mover_max_shift_m(mover, self.physics_dt_s) for mover in self._movers), default=0.0
        )

        self._state: RobotState | None = None
        self._frame_index = 0
        self._collided = False
        self._goal_reached = False
        self._truncated = False
        self._episode_min_clearance_m = math.inf
        # Lower bound of the clearance at the current state (exact after reset and each step).
        self._clearance_floor_m = math.inf
        # Farthest a footprint point lies from the pose origin: bounds how far it moves.
        self._reach_m = math.hypot(self._robot.length_m / 2.0, self._robot.width_m / 2.0)
        self._seed = DEFAULT_SEED

    # -- read-only properties -------------------------------------------------------------

    @property
    def world(self) -> World:
        """The world."""
        return self._world

    @property
    def camera(self) -> CameraConfig:
        """The camera configuration."""
        return self._camera

    @property
    def robot(self) -> RobotConfig:
        """The robot configuration."""
        return self._robot

    @property
    def sensor(self) -> SensorEffects:
        """The sensor effects (resolved from the section given)."""
        return self._sensor

    @property
    def renderer(self) -> FrameRenderer:
        """The renderer."""
        return self._renderer

    @property
    def obstacles(self) -> Obstacles:
        """Surfaces the footprint is checked against."""
        return self._obstacles

    @property
    def physics_hz(self) -> float:
        """Requested physics rate (the steps actually taken: physics_dt_s)."""
        return self._physics_hz

    @property
    def physics_dt_s(self) -> float:
        """Length of one physics step: frame_period_s / substeps."""
        return 1.0 / (self._rate_hz * self._substeps)

    @property
    def frame_period_s(self) -> float:
        """Simulated time one `step` covers, 1 / camera.rate_hz."""
        return 1.0 / self._rate_hz

    @property
    def time_limit_s(self) -> float:
        """Episode length after which `step` truncates."""
        return self._time_limit_s

    @property
    def seed(self) -> int:
        """Seed of the current episode."""
        return self._seed

    @property
    def state(self) -> RobotState | None:
        """Robot pose and applied velocity; None before the first reset."""
        return self._state

    @property
    def stamp_s(self) -> float:
        """Simulation time of the latest frame."""
        return self._frame_index / self._rate_hz

    @property
    def next_stamp_s(self) -> float:
        """Simulation time the frame of the next `step` will carry."""
        return (self._frame_index + 1) / self._rate_hz

    @property
    def done(self) -> bool:
        """Whether the episode has ended (terminated or truncated)."""
        return self._collided or self._goal_reached or self._truncated

    def clearance_m(self, pose: Pose2D, *, t_s: float | None = None) -> float:
        """Footprint clearance at any pose in this world (metres, 0 on contact).

        Args:
            pose: The footprint's pose.
            t_s: Time the movers are at; None = the latest frame's (`stamp_s`). A world
                without movers has the same clearance at every time.
        """
        size = {"length_m": self._robot.length_m, "width_m": self._robot.width_m}
        clearance = footprint_clearance_m(self._obstacles, pose, **size)
        if not self._movers:
            return clearance
        moving = mover_obstacles(self._movers, self.stamp_s if t_s is None else t_s)
        return min(clearance, footprint_clearance_m(moving, pose, **size))

    def render(self) -> UInt8Image:
        """The frame returned by the latest reset or step (a copy).

        Raises:
            InputError: Before the first reset.
        """
        last = self._capture.last_frame
        if last is None:
            msg = "NavEnv.render: no frame yet; call reset() first"
            raise InputError(msg)
        return last.copy()

    # -- episode --------------------------------------------------------------------------

    def reset(self, *, seed: int | None = None) -> tuple[UInt8Image, dict[str, Any]]:
        """Start an episode: place the robot and return the first frame.

        The start pose is `taunav.sim.world.random_start(world, numpy.random.default_rng(seed))`:
        world.start plus independent uniform offsets within start_noise on x, y and the heading.
        The sensor effects use a child Generator of the same Generator. Same seed, same episode,
        bit for bit. A start already inside the goal disc ends the episode at once.

        Args:
            seed: Non-negative integer; None means DEFAULT_SEED (0), not a fresh random seed.

        Returns:
            The first frame (uint8, shape (H, W)) and the info dict (see the class docstring).

        Raises:
            InputError: If the seed is not a non-negative integer.
            WorldError: If the start pose collides with a surface.
        """
        if seed is None:
            seed = DEFAULT_SEED
        if isinstance(seed, bool):
            msg = f"seed: expected a non-negative integer, got {seed!r}"
            raise InputError(msg)
        try:
            seed = operator.index(seed)
        except TypeError:
            msg = f"seed: expected a non-negative integer, got {seed!r}"
            raise InputError(msg) from None
        if seed < 0:
            msg = f"seed: expected a non-negative integer, got {seed}"
            raise InputError(msg)
        rng = np.random.default_rng(seed)
        start = random_start(self._world, rng)
        pose = Pose2D(start.x_m, start.y_m, wrap_angle_rad(start.theta_rad))
        clearance = self.clearance_m(pose, t_s=0.0)
        if clearance <= CONTACT_TOLERANCE_M:
            where = f" ({self._world.source})" if self._world.source else ""
            msg = (
                f"world {self._world.name!r}{where}: start pose (x={pose.x_m:.3f} m, "
                f"y={pose.y_m:.3f} m, theta={pose.theta_rad:.3f} rad) for seed {seed} collides "
                f"with a surface; expected a start with clearance > 0 for a "
                f"{self._robot.length_m} m x {self._robot.width_m} m footprint"
            )
            raise WorldError(msg)

        self._seed = seed
        # Two children: the first is the camera's as it always was (spawn(2)[0] is spawn(1)[0]).
        sensor_rng, gyro_rng = rng.spawn(2)
        self._capture.start(sensor_rng)
        self._gyro.start(gyro_rng)
        state = RobotState(pose=pose)
        self._state = state
        self._frame_index = 0
        self._collided = False
        self._goal_reached = self._in_goal(pose)
        self._truncated = False
        self._episode_min_clearance_m = clearance
        self._clearance_floor_m = clearance
        frame, dropped = self._capture.capture(state, stamp_s=self.stamp_s, can_drop=False)
        info = self._info(
            state, clearance_m=clearance, dropped=dropped, command=None, physics_steps=0
        )
        info["frame_rendered"] = True
        return frame, info

    def step(
        self, command: Command | tuple[float, float] | npt.ArrayLike, *, render: bool = True
    ) -> tuple[UInt8Image, bool, bool, dict[str, Any]]:
        """Hold `command` for one camera frame period and return the next frame.

        Args:
            command: A Command or a (speed_mps, yaw_rate_radps) pair.
            render: False skips making the image (the costly part of a step): physics,
                collision, goal and time limit are handled exactly as usual, and the sensor
                effects' random draws are still taken, so every later frame is the same as
                without skipping. `obs` is then the last rendered frame again, read-only;
                `info["frame_rendered"]` is False and `info["frame_stamp_s"]` keeps that
                frame's stamp. For a consumer that does not need the frame (e.g. a
                Sense-Perceive-Act controller in its act phase, see
                `taunav.control.SpaController.needs_frame`).

        Returns:
            (obs, terminated, truncated, info): the frame (uint8, shape (H, W)); terminated on a
            collision or on reaching the goal; truncated on reaching the time limit otherwise.

        Raises:
            InputError: If the command is not two finite numbers (nothing is integrated), or
                before reset, or after the episode has ended.
        """
        state = self._state
        if state is None:
            msg = "NavEnv.step: no episode; call reset() first"
            raise InputError(msg)
        if self.done:
            reason = (
                "collided"
                if self._collided
                else "goal reached"
                if self._goal_reached
                else "time limit"
            )
            msg = f"NavEnv.step: the episode has ended ({reason}); call reset() first"
            raise InputError(msg)
        requested = check_command(command)

        dt_s = self.physics_dt_s
        heading_before = state.pose.theta_rad
        clearance = math.inf
        floor_m = self._clearance_floor_m
        steps = 0
        for index in range(self._substeps):
            before = state.pose
            state = step_robot(state, requested, dt_s, config=self._robot)
            steps += 1
            self._goal_reached = self._in_goal(state.pose)
            if not self._goal_reached and index < self._substeps - 1:
                # Clearance changes by at most the farthest any footprint point moves (the
                # footprint is rigid, so the most a corner does): a step that provably cannot
                # touch nor lower the minimum needs no exact test. Its true clearance, being
                # above that minimum, would change nothing that the episode reports.
                # Movers: each surface's distance changes by at most the robot's shift plus
                # that surface's own, so the nearest by at most the robot's plus the largest.
                shift_m = self._max_shift_m(before, state.pose) + self._mover_shift_m
                floor_m -= shift_m + _BOUND_SLACK_M
                if floor_m > CONTACT_TOLERANCE_M and floor_m >= self._episode_min_clearance_m:
                    continue
            clearance = self.clearance_m(state.pose, t_s=self._substep_time_s(index))
            floor_m = clearance
            self._episode_min_clearance_m = min(self._episode_min_clearance_m, clearance)
            self._collided = clearance <= CONTACT_TOLERANCE_M
            if self._collided or self._goal_reached:
                break
        self._clearance_floor_m = floor_m
        self._state = state
        # The mean yaw rate over the frame period (a frame turns far less than pi).
        self._gyro.sample(wrap_angle_rad(state.pose.theta_rad - heading_before) * self._rate_hz)
        self._frame_index += 1
        terminated = self._collided or self._goal_reached
        self._truncated = not terminated and self._frame_index >= self._max_frames
        if render:
            frame, dropped = self._capture.capture(state, stamp_s=self.stamp_s, can_drop=True)
        else:
            frame, dropped = self._capture.skip(stamp_s=self.stamp_s), False
        info = self._info(
            state, clearance_m=clearance, dropped=dropped, command=requested, physics_steps=steps
        )
        info["frame_rendered"] = render
        return frame, terminated, self._truncated, info

    # -- internals ------------------------------------------------------------------------

    def _max_shift_m(self, before: Pose2D, after: Pose2D) -> float:
        """Upper bound of how far any footprint point moves from ``before`` to ``after``.

        A body point p moves by |dt + (R(after) - R(before)) p| <= |dt| + 2 |sin(dtheta / 2)| |p|
        <= |dt| + |dtheta| |p|, and |p| <= the reach (half the footprint's diagonal).
        """
        turn = abs(wrap_angle_rad(after.theta_rad - before.theta_rad))
        shift = math.hypot(after.x_m - before.x_m, after.y_m - before.y_m)
        return shift + turn * self._reach_m

    def _substep_time_s(self, index: int) -> float:
        """Time at the end of physics step `index` of the frame being stepped."""
        return (self._frame_index * self._substeps + index + 1) * self.physics_dt_s

    def _in_goal(self, pose: Pose2D) -> bool:
        goal = self._world.goal
        if goal is None:
            return False
        return math.hypot(pose.x_m - goal.x_m, pose.y_m - goal.y_m) <= goal.radius_m

    def _info(
        self,
        state: RobotState,
        *,
        clearance_m: float,
        dropped: bool,
        command: Command | None,
        physics_steps: int,
    ) -> dict[str, Any]:
        return frame_info(
            state,
            robot=self._robot,
            renderer=self._renderer,
            stamp_s=self.stamp_s,
            frame_stamp_s=self._capture.frame_stamp_s,
            frame_index=self._frame_index,
            dropped=dropped,
            collided=self._collided,
            goal_reached=self._goal_reached,
            clearance_m=clearance_m,
            episode_min_clearance_m=self._episode_min_clearance_m,
            command=command,
            physics_steps=physics_steps,
            faults=self._capture.faults,
            gyro=self._gyro.latest,
            timed=bool(self._movers),
        )

"""`TaunavEnv`: a `gymnasium.Env` over taunav's simulator (`taunav.sim.NavEnv`).

The simulator does the work (rendering, robot, collision, goal, time limit); this module adds
what Gymnasium asks for: spaces, a reward, the 5-tuple `step`, seeding through `np_random`,
picklable `info` and an `rgb_array` render.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, fields
from enum import Enum
from typing import TYPE_CHECKING, Any, SupportsFloat, TypeAlias, cast

import gymnasium
import numpy as np
import numpy.typing as npt
from gymnasium import spaces

from taunav.config import RunConfig, run_config
from taunav.errors import ConfigError, InputError
from taunav.gym.progress import ProgressCoordinate, ProgressReference
from taunav.gym.render import TopDownInset, camera_rgb, inset_side_px
from taunav.sim.env import make
from taunav.sim.renderer import Renderer, RenderOptions
from taunav.sim.world import World, load_world
from taunav.types import Command

if TYPE_CHECKING:
    import os

    from taunav.sim.env import GroundTruthAccessor, NavEnv
    from taunav.sim.ground_truth import GroundTruth
    from taunav.sim.sensor import SensorConfig

__all__ = [
    "ActionArray",
    "Observation",
    "ObservationMode",
    "RenderMode",
    "RewardConfig",
    "TaunavEnv",
    "resolve_run_config",
]

#: What `TaunavEnv.step` takes: float32 [speed_mps, yaw_rate_radps] (any 2 finite numbers work).
ActionArray: TypeAlias = npt.NDArray[np.float32]
#: An image (H, W, 1) uint8, or a dict {"image": that, "imu": float32 [yaw_rate, speed]}.
Observation: TypeAlias = npt.NDArray[np.uint8] | dict[str, npt.NDArray[Any]]

#: NavEnv info entries that are callables (not picklable across vector-env workers).
_DROPPED_INFO_KEYS = ("ground_truth",)


class ObservationMode(Enum):
    """What `TaunavEnv` observes."""

    IMAGE = "image"
    """Box uint8 (H, W, 1): the gray camera frame, channel last."""

    IMAGE_IMU = "image_imu"
    """Dict {"image": Box uint8 (H, W, 1), "imu": Box float32 [yaw_rate_radps, speed_mps]}:
    the frame and the velocity the robot applied during its last physics step (noise-free,
    within the robot's limits)."""


class RenderMode(Enum):
    """Render modes; Gymnasium passes their values (`render_mode="rgb_array"`)."""

    RGB_ARRAY = "rgb_array"
    """(H, W, 3) uint8: the camera view as RGB, with a top-down inset unless disabled."""


def _check_weight(name: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
        msg = f"RewardConfig.{name}: expected a finite number >= 0, got {value!r}"
        raise ConfigError(msg)
    number = float(value)
    if not (math.isfinite(number) and number >= 0.0):
        msg = f"RewardConfig.{name}: expected a finite number >= 0, got {value!r}"
        raise ConfigError(msg)
    return number


@dataclass(frozen=True)
class RewardConfig:
    """Weights of the reward of `TaunavEnv` (see its docstring for the formula).

    Attributes:
        collision_penalty: Subtracted on the step that collides (reward units = metres of
            progress), >= 0.
        goal_bonus: Added on the step that reaches the goal, >= 0.
        time_penalty_per_s: Subtracted per simulated second, i.e. this times the frame period
            on every step, >= 0.
    """

    collision_penalty: float = 10.0
    goal_bonus: float = 10.0
    time_penalty_per_s: float = 0.0

    def __post_init__(self) -> None:
        for item in fields(self):
            object.__setattr__(self, item.name, _check_weight(item.name, getattr(self, item.name)))

    @classmethod
    def from_mapping(cls, values: Mapping[str, Any]) -> RewardConfig:
        """Build from a mapping of field names to values.

        Raises:
            ConfigError: On an unknown name or a bad value.
        """
        known = {item.name for item in fields(cls)}
        unknown = sorted(set(values) - known)
        if unknown:
            msg = f"reward.{unknown[0]}: unknown key; expected one of {', '.join(sorted(known))}"
            raise ConfigError(msg)
        return cls(**dict(values))


def resolve_run_config(config: RunConfig | Mapping[str, Any] | None) -> RunConfig:
    """A RunConfig as given, or the default with dotted ``--set``-style overrides applied.

    Args:
        config: A RunConfig; a mapping such as ``{"camera.width_px": 188}``; None = defaults.

    Raises:
        ConfigError: On an unknown key, a bad value, or a config of another type.
    """
    if config is None:
        return RunConfig()
    given: object = config
    if isinstance(given, RunConfig):
        return given
    if isinstance(given, Mapping):
        return run_config(given)
    msg = (
        f"config: expected a RunConfig or a mapping of dotted keys "
        f"(e.g. {{'camera.width_px': 188}}), got {type(given).__name__}"
    )
    raise ConfigError(msg)


def _observation_mode(value: ObservationMode | str) -> ObservationMode:
    given: object = value
    if isinstance(given, ObservationMode):
        return given
    try:
        return ObservationMode(given)
    except ValueError:
        names = ", ".join(repr(mode.value) for mode in ObservationMode)
        msg = f"observation: expected an ObservationMode or one of {names}, got {value!r}"
        raise ConfigError(msg) from None


def _render_mode(value: str | None) -> RenderMode | None:
    if value is None:
        return None
    try:
        return RenderMode(value)
    except ValueError:
        names = ", ".join(repr(mode.value) for mode in RenderMode)
        msg = f"render_mode: expected None or one of {names}, got {value!r}"
        raise ConfigError(msg) from None


class TaunavEnv(gymnasium.Env[Observation, ActionArray]):
    """A robot with a monocular camera in a taunav world, as a Gymnasium environment.

    One `step` is one camera frame period (1 / camera.rate_hz, 1/60 s by default) of
    `taunav.sim.NavEnv`: the action is held over it, integrated at the physics rate with the
    robot's velocity and acceleration limits, collision and goal checked at every physics step.

    Spaces: the observation is the gray camera frame, Box uint8 (H, W, 1) with (W, H) =
    (camera.width_px, camera.height_px), or with `ObservationMode.IMAGE_IMU` a Dict adding
    "imu" = Box float32 [yaw_rate_radps, speed_mps] within +-the robot's limits. The action is
    Box float32 [speed_mps, yaw_rate_radps] with bounds +-robot.max_speed_mps (the robot can
    reverse) and +-robot.max_yaw_rate_radps.

    Actions: any two finite numbers are accepted; each is clipped to its bound
    (`info["action_clipped"]` says whether that changed it), then the robot's own limits apply
    (a skid-steer scales (v, omega) down together to keep its wheel speeds within
    max_wheel_speed_mps; acceleration limits smooth changes). A NaN or infinite action raises
    InputError before anything is simulated (the episode can go on with a valid action).

    Reward, per step k (units: metres of progress)::

        r_k = (p(x_k) - p(x_{k-1}))
              - collision_penalty  [if the step collided]
              + goal_bonus         [if the step reached the goal]
              - time_penalty_per_s * frame_period_s

    where p is the progress coordinate (`taunav.gym.progress`): the arc length, along the
    world's centreline polyline, of the projection of the robot's position onto it; for a world
    without a centreline minus the straight-line distance to the goal (so the progress term is
    the decrease of that distance), and 0 if there is no goal either. Defaults: 10, 10, 0.

    Termination: `terminated` on a collision or on reaching the goal disc; `truncated` when the
    time limit (`sim.time_limit_s`, 0 = the world's) passes first; never both. `step` after
    either raises InputError until `reset`.

    Seeding: `reset(seed=s)` runs the episode `NavEnv.reset(seed=s)` (the same start pose and
    sensor draws as `taunav run --seed s`), bit for bit. `reset()` without a seed draws the
    episode seed from `np_random`, so a seeded first reset makes the whole sequence of episodes
    reproducible.

    `info`: NavEnv's info (pose, x_m, y_m, theta_rad, stamp_s, frame_index, collided,
    goal_reached, clearances, speed_mps, yaw_rate_radps, command, frame_dropped, ...) without
    the ground-truth callable (not picklable; call `env.unwrapped.ground_truth()`), plus
    `progress_m` (the progress term of the reward), `progress_coordinate_m` (p at this frame),
    `episode_seed` and `action_clipped` (steps only).

    Render: `render_mode="rgb_array"` makes `render()` return the latest camera frame as
    (H, W, 3) uint8 RGB with a top-down inset of the world and the robot in the top-right
    corner (`render_inset=False` leaves the camera view alone). `render_fps` is the camera rate.

    Args:
        world: A bundled world id, a path to a world .yaml file, or a World.
        config: A taunav RunConfig (camera, robot, sim.physics_hz, sim.time_limit_s,
            sim.mip_filter are used here) or a mapping of dotted ``--set`` overrides, e.g.
            ``{"camera.width_px": 188, "camera.height_px": 120}``; None = defaults.
        observation: ObservationMode (or its value).
        render_mode: None or "rgb_array".
        reward: RewardConfig or a mapping of its fields; None = defaults.
        sensor: Sensor effects for NavEnv (noise, blur, dropped frames); None = none.
        render_inset: Draw the top-down inset in `render()`.

    Raises:
        ConfigError: On a bad config, observation mode, render mode or reward weight.
        WorldError: On an unknown world id or a malformed world file.
    """

    metadata: dict[str, Any] = {  # noqa: RUF012 (Gymnasium's class attribute, read-only here)
        "render_modes": [mode.value for mode in RenderMode],
        "render_fps": 60.0,
    }

    def __init__(
        self,
        *,
        world: str | os.PathLike[str] | World,
        config: RunConfig | Mapping[str, Any] | None = None,
        observation: ObservationMode | str = ObservationMode.IMAGE,
        render_mode: str | None = None,
        reward: RewardConfig | Mapping[str, Any] | None = None,
        sensor: SensorConfig | None = None,
        render_inset: bool = True,
    ) -> None:
        self._config = resolve_run_config(config)
        self._mode = _observation_mode(observation)
        self._render_mode = _render_mode(render_mode)
        self.render_mode = None if self._render_mode is None else self._render_mode.value
        given_reward: object = reward
        if given_reward is None:
            self._reward = RewardConfig()
        elif isinstance(given_reward, RewardConfig):
            self._reward = given_reward
        elif isinstance(given_reward, Mapping):
            self._reward = RewardConfig.from_mapping(given_reward)
        else:
            msg = f"reward: expected a RewardConfig or a mapping, got {type(given_reward).__name__}"
            raise ConfigError(msg)
        cfg = self._config
        world_obj = world if isinstance(world, World) else load_world(world)
        renderer = Renderer(
            world_obj, cfg.camera, options=RenderOptions(mip_filter=cfg.sim.mip_filter)
        )
        self._nav = make(
            world_obj,
            camera=cfg.camera,
            robot=cfg.robot,
            physics_hz=cfg.sim.physics_hz,
            sensor=sensor,
            time_limit_s=cfg.sim.time_limit_s or None,
            renderer=renderer,
        )
        self._progress = ProgressCoordinate(world_obj)
        self.metadata = {**type(self).metadata, "render_fps": float(cfg.camera.rate_hz)}

        height, width = cfg.camera.height_px, cfg.camera.width_px
        image_space = spaces.Box(0, 255, shape=(height, width, 1), dtype=np.uint8)
        robot = cfg.robot
        self._action_low = np.array([-robot.max_speed_mps, -robot.max_yaw_rate_radps])
        self._action_high = -self._action_low
        self.action_space = spaces.Box(
            self._action_low.astype(np.float32), self._action_high.astype(np.float32)
        )
        if self._mode is ObservationMode.IMAGE:
            self.observation_space = image_space
        else:
            imu_high = np.array([robot.max_yaw_rate_radps, robot.max_speed_mps], dtype=np.float32)
            imu_space = spaces.Box(-imu_high, imu_high, dtype=np.float32)
            both = spaces.Dict({"image": image_space, "imu": imu_space})
            self.observation_space = cast("spaces.Space[Observation]", both)
        self._inset = (
            TopDownInset(world_obj, side_px=inset_side_px(width, height))
            if render_inset and self._render_mode is not None
            else None
        )
        self._ground_truth: GroundTruthAccessor | None = None
        self._coordinate_m = 0.0
        self._episode_seed: int | None = None

    # -- read-only properties -------------------------------------------------------------

    @property
    def config(self) -> RunConfig:
        """The run configuration (build a `TauPolicy` from the same one)."""
        return self._config

    @property
    def reward_config(self) -> RewardConfig:
        """The reward weights."""
        return self._reward

    @property
    def observation_mode(self) -> ObservationMode:
        """What the environment observes."""
        return self._mode

    @property
    def nav(self) -> NavEnv:
        """The underlying simulator environment (world, robot state, clearances)."""
        return self._nav

    @property
    def world(self) -> World:
        """The world."""
        return self._nav.world

    @property
    def progress_reference(self) -> ProgressReference:
        """What the progress term of the reward measures against."""
        return self._progress.reference

    @property
    def episode_seed(self) -> int | None:
        """Seed of the current episode (None before the first reset)."""
        return self._episode_seed

    def ground_truth(self) -> GroundTruth:
        """The renderer's ground truth (depth, surface ids, points) of the latest frame.

        Raises:
            InputError: Before the first reset.
        """
        if self._ground_truth is None:
            msg = "TaunavEnv.ground_truth: no frame yet; call reset() first"
            raise InputError(msg)
        return self._ground_truth()

    # -- Gymnasium API --------------------------------------------------------------------

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[Observation, dict[str, Any]]:
        """Start an episode (see the class docstring for seeding).

        Args:
            seed: Episode seed, a non-negative integer; None draws one from `np_random`.
            options: None or an empty mapping (no options are defined).

        Returns:
            The first observation and the info dict.

        Raises:
            InputError: If options holds any key.
            WorldError: If the seeded start pose collides with a surface.
        """
        if options:
            msg = (
                f"options: TaunavEnv.reset takes no options; expected None or {{}}, "
                f"got keys {sorted(options)}"
            )
            raise InputError(msg)
        super().reset(seed=seed)
        episode_seed = int(self.np_random.integers(2**31)) if seed is None else int(seed)
        frame, info = self._nav.reset(seed=episode_seed)
        self._episode_seed = episode_seed
        self._coordinate_m = self._progress.coordinate_m(info["x_m"], info["y_m"])
        public = self._public_info(info, progress_m=0.0)
        return self._observation(frame, public), public

    def step(
        self, action: ActionArray | npt.ArrayLike
    ) -> tuple[Observation, SupportsFloat, bool, bool, dict[str, Any]]:
        """Hold the action for one camera frame period.

        Args:
            action: [speed_mps, yaw_rate_radps]; clipped to the action space's bounds.

        Returns:
            (observation, reward, terminated, truncated, info), see the class docstring.

        Raises:
            InputError: If the action is not two finite numbers, or before reset, or after the
                episode has ended.
        """
        command, clipped = self._command(action)
        frame, terminated, truncated, info = self._nav.step(command)
        coordinate_m = self._progress.coordinate_m(info["x_m"], info["y_m"])
        progress_m = coordinate_m - self._coordinate_m
        self._coordinate_m = coordinate_m
        reward = progress_m - self._reward.time_penalty_per_s * self._nav.frame_period_s
        if info["collided"]:
            reward -= self._reward.collision_penalty
        if info["goal_reached"]:
            reward += self._reward.goal_bonus
        public = self._public_info(info, progress_m=progress_m)
        public["action_clipped"] = clipped
        return self._observation(frame, public), float(reward), terminated, truncated, public

    def render(self) -> npt.NDArray[np.uint8] | None:
        """The latest frame as (H, W, 3) uint8 RGB (with the inset); None without a render mode.

        Raises:
            InputError: Before the first reset.
        """
        if self._render_mode is None:
            return None
        rgb = camera_rgb(self._nav.render())
        state = self._nav.state
        if self._inset is not None and state is not None:
            self._inset.overlay(rgb, state.pose, t_s=self._nav.stamp_s)
        return rgb

    # -- internals ------------------------------------------------------------------------

    def _command(self, action: ActionArray | npt.ArrayLike) -> tuple[Command, bool]:
        try:
            pair = np.asarray(action, dtype=np.float64).reshape(-1)
        except (TypeError, ValueError):
            msg = f"action: expected [speed_mps, yaw_rate_radps], got {action!r}"
            raise InputError(msg) from None
        if pair.size != 2:
            msg = f"action: expected 2 numbers [speed_mps, yaw_rate_radps], got {pair.size}"
            raise InputError(msg)
        if not np.all(np.isfinite(pair)):
            msg = (
                f"action: expected finite [speed_mps, yaw_rate_radps], got {pair.tolist()} "
                "(a NaN or inf action is refused; nothing was simulated)"
            )
            raise InputError(msg)
        bounded = np.clip(pair, self._action_low, self._action_high)
        clipped = bool(np.any(bounded != pair))
        return Command(float(bounded[0]), float(bounded[1])), clipped

    def _public_info(self, info: dict[str, Any], *, progress_m: float) -> dict[str, Any]:
        self._ground_truth = info["ground_truth"]
        public = {key: value for key, value in info.items() if key not in _DROPPED_INFO_KEYS}
        public["progress_m"] = progress_m
        public["progress_coordinate_m"] = self._coordinate_m
        public["episode_seed"] = self._episode_seed
        return public

    def _observation(self, frame: npt.NDArray[np.uint8], info: dict[str, Any]) -> Observation:
        image = frame.reshape(*frame.shape, 1)
        if self._mode is ObservationMode.IMAGE:
            return image
        imu = np.array([info["yaw_rate_radps"], info["speed_mps"]], dtype=np.float32)
        return {"image": image, "imu": imu}

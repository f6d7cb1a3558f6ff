"""Gymnasium-style navigation environment: a robot with a monocular camera in a world.

`make(world_or_path, **options)` builds a `NavEnv`; `reset(seed=...)` places the robot at the
world's start plus a seeded uniform perturbation and returns the first camera frame;
`step(command)` advances the simulation by one camera frame period (1 / camera.rate_hz),
integrating the robot at the physics rate in between and checking collision and the goal at every
physics step, and returns the new frame (DESIGN.md section 8).

Unlike Gymnasium there is no reward: `step` returns `(obs, terminated, truncated, info)`.
`terminated` is set on a collision or when the robot's centre enters the goal disc; `truncated`
when the time limit is reached without termination (never both).

The robot carries a gyro (``sensor.gyro_noise_radps``, ``sensor.gyro_bias_radps``,
`taunav.sim.sensor.Gyro`): each frame's `info["gyro_yaw_rate_radps"]` is the mean yaw rate over
the frame period that ended at it, with bias and seeded noise, what an IMU averaged over the
frame interval reports; `info["true_yaw_rate_radps"]` is that mean without them.

The module is the environment's public face: `make` and `make_from_config` build it; the class
is `taunav.sim.nav_env.NavEnv` (stepping, physics, collision and the goal), its frames are made
by `taunav.sim.frame_capture` (renderer, sensor effects, camera faults) and described by
`taunav.sim.frame_info` (the info dict); all are importable from here.
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

from taunav.errors import WorldError
from taunav.sim.frame_capture import FrameRenderer, render_options
from taunav.sim.frame_info import GroundTruthAccessor
from taunav.sim.nav_env import DEFAULT_SEED, NavEnv
from taunav.sim.renderer import Renderer
from taunav.sim.world import World, load_world

if TYPE_CHECKING:
    from taunav.config.run import RunConfig
    from taunav.sim.camera import CameraConfig
    from taunav.sim.robot import RobotConfig
    from taunav.sim.sensor import SensorConfig, SensorEffects

__all__ = [
    "DEFAULT_SEED",
    "FrameRenderer",
    "GroundTruthAccessor",
    "NavEnv",
    "make",
    "make_from_config",
    "render_options",
]


def make(
    world_or_path: str | os.PathLike[str] | World,
    *,
    camera: CameraConfig | None = None,
    robot: RobotConfig | None = None,
    physics_hz: float = 100.0,
    sensor: SensorConfig | SensorEffects | None = None,
    time_limit_s: float | None = None,
    renderer: FrameRenderer | None = None,
) -> NavEnv:
    """Build a navigation environment (DESIGN.md section 8).

    Args:
        world_or_path: A bundled world id (e.g. "corridor"), a path to a world .yaml file, or a
            World.
        camera: Camera; default the MYNT EYE S1030 preset.
        robot: Robot; default Jackal-class skid-steer.
        physics_hz: Physics rate; steps are at most 1 / physics_hz long.
        sensor: Sensor effects (`SensorConfig` section or `SensorEffects`); default none.
        time_limit_s: Overrides the world's time limit.
        renderer: Renderer to use instead of `Renderer(world, camera, options=render_options(
            sensor))`.

    Returns:
        The environment; call `reset(seed=...)` before `step`.

    Raises:
        WorldError: If the world id is unknown (the message lists the bundled ids) or the file is
            malformed.
        ConfigError: If an option is out of range.
    """
    world = _world(world_or_path, what="make")
    return NavEnv(
        world,
        camera=camera,
        robot=robot,
        physics_hz=physics_hz,
        sensor=sensor,
        time_limit_s=time_limit_s,
        renderer=renderer,
    )


def _world(world_or_path: object, *, what: str) -> World:
    if isinstance(world_or_path, World):
        return world_or_path
    if isinstance(world_or_path, str | os.PathLike):
        return load_world(world_or_path)
    msg = (
        f"{what}: expected a bundled world id, a path to a world file or a World, "
        f"got {type(world_or_path).__name__}"
    )
    raise WorldError(msg)


def make_from_config(
    world_or_path: str | os.PathLike[str] | World,
    config: RunConfig,
    *,
    renderer: FrameRenderer | None = None,
) -> NavEnv:
    """The environment of a run: its ``camera``, ``robot``, ``sim`` and ``sensor`` sections.

    What ``taunav run``, the suite and the sweeps drive: the renderer with ``sim.mip_filter``
    and the sensor's shading, the sensor effects of ``sensor`` (profile and overrides), the
    camera's lens (``camera.k1``, ``camera.k2``), ``sim.physics_hz`` and ``sim.time_limit_s``
    (0 = the world's).

    Args:
        world_or_path: A bundled world id, a world file or a World.
        config: The run's configuration.
        renderer: The renderer to use instead of the one described above; a `Renderer` must
            shade as ``sensor`` says (`render_options(config.sensor, mip_filter=...)`).

    Raises:
        WorldError: If the world cannot be loaded.
        ConfigError: If an option is out of range.
    """
    world = _world(world_or_path, what="make_from_config")
    sensor = config.sensor.resolve()
    if renderer is None:
        options = render_options(sensor, mip_filter=config.sim.mip_filter)
        renderer = Renderer(world, config.camera, options=options)
    return NavEnv(
        world,
        camera=config.camera,
        robot=config.robot,
        physics_hz=config.sim.physics_hz,
        sensor=sensor,
        time_limit_s=config.sim.time_limit_s or None,
        renderer=renderer,
    )

"""Options of the ROS adapters and of the simulator node: one table for ROS 1 and ROS 2.

Besides the configuration keys of their cores (:data:`taunav.ros.params.NODE_PARAMETERS`), the
nodes take options of their own. Each option is declared once here, as a field of a frozen
dataclass (default, type, validation, and its description in the Attributes docstring); both
adapters read these tables (:func:`taunav.ros.params.option_table`), so names, defaults and
descriptions cannot drift apart:

- :class:`AdapterOptions`: how the perception nodes talk to the middleware (image transport,
  safety-timer rate, ...). :data:`NODE_OPTIONS` says which of them each node takes, the same in
  both adapters. Every parameter has one dotted name in both adapters, and ROS 1 writes the
  dots as ``/`` under the node's private namespace, as it does for the configuration keys: the
  adapter options are ``ros.<name>`` (ROS 2 ``ros.tick_hz``, ROS 1 ``~ros/tick_hz``). ROS 1's
  old spellings (``~tick_hz``, ``~image_transport``: :data:`DEPRECATED_NAMES`) still work for
  one release, with a warning naming the new key.
- :class:`SimOptions`: the simulator node's options, with the same names in both adapters
  (``world``, ``lockstep``, ...; ROS 1 ``~world``), plus the run-configuration sections it
  reads (:data:`SIM_CONFIG_SECTIONS`: ``camera.*``, ``robot.*``, ``sim.*``, ``sensor.*``).

Nothing here imports the simulator or a middleware: the robot-side nodes read these tables too.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace
from enum import Enum
from types import MappingProxyType
from typing import TYPE_CHECKING, Any, Final, TypeVar

from taunav.config import apply_overrides
from taunav.errors import ConfigError
from taunav.ros.params import ParamSpec, config_specs, option_table

if TYPE_CHECKING:
    from collections.abc import Callable, Collection, Mapping

__all__ = [
    "ADAPTER_OPTIONS",
    "ADAPTER_SECTION",
    "DEPRECATED_NAMES",
    "NODE_OPTIONS",
    "SIM_CONFIG_EXCLUDED",
    "SIM_CONFIG_SECTIONS",
    "SIM_OPTIONS",
    "START_ONLY",
    "AdapterOptions",
    "ImageTransport",
    "SimOnDone",
    "SimOptions",
    "YawRateSource",
    "adapter_option_specs",
    "apply_adapter_options",
    "apply_options",
    "refusal",
    "renamed",
    "sim_config_specs",
]


def _check_bool(options: object, name: str) -> None:
    value = getattr(options, name)
    if not isinstance(value, bool):
        msg = f"{name}: expected true or false, got {value!r}"
        raise ConfigError(msg)


class ImageTransport(Enum):
    """How the image nodes receive frames."""

    RAW = "raw"  # sensor_msgs/Image on the image topic
    COMPRESSED = "compressed"  # sensor_msgs/CompressedImage on <image topic>/compressed


class YawRateSource(Enum):
    """Where the tau-computing nodes read the yaw rate that ``perception.derotation = imu`` uses."""

    IMU = "imu"  # sensor_msgs/Imu angular_velocity.z on the imu topic (/imu/data)
    ODOM = "odom"  # nav_msgs/Odometry twist.twist.angular.z on the odom topic (/odom)


@dataclass(frozen=True)
class AdapterOptions:
    """Options of the perception nodes' adapters (parameters ``ros.<name>``; ROS 1 ``~ros/<name>``).

    Attributes:
        tick_hz: Rate of the safety timer of the controller and combined nodes (it stops the
            robot when perception stops arriving), Hz, in [1, 1000].
        use_camera_info: Take the principal point (tau, combined) and the field of view the
            controller's gains are scaled for (controller, combined) from sensor_msgs/CameraInfo
            when published.
        image_transport: raw (sensor_msgs/Image) or compressed (CompressedImage on
            <image topic>/compressed). Read at start.
        publish_flow: Combined node: also publish OpticalFlow.
        publish_taus: Combined node: also publish the per-frame TauValues.
        publish_debug_image: Combined node: publish annotated frames (bgr8) on the debug topic.
        cmd_vel_stamped: Publish geometry_msgs/TwistStamped instead of Twist (stamped with the
            node's clock, frame base_link), as Clearpath's ROS 2 Jazzy robots take on cmd_vel.
            Read at start.
        yaw_rate_source: With perception.derotation = imu, where the yaw rate comes from: imu
            (sensor_msgs/Imu angular_velocity.z on /imu/data, mounted z up) or odom
            (nav_msgs/Odometry twist.twist.angular.z on /odom); topics remappable. Subscribed
            only while derotation is imu. Read at start.
    """

    tick_hz: float = 10.0
    use_camera_info: bool = True
    image_transport: ImageTransport = ImageTransport.RAW
    publish_flow: bool = False
    publish_taus: bool = False
    publish_debug_image: bool = False
    cmd_vel_stamped: bool = False
    yaw_rate_source: YawRateSource = YawRateSource.IMU

    def __post_init__(self) -> None:
        if not (math.isfinite(self.tick_hz) and 1.0 <= self.tick_hz <= 1000.0):
            msg = f"tick_hz: expected a rate in [1, 1000] Hz, got {self.tick_hz}"
            raise ConfigError(msg)
        for name in ("use_camera_info", "publish_flow", "publish_taus", "publish_debug_image",
                     "cmd_vel_stamped"):  # fmt: skip
            _check_bool(self, name)
        transport: object = self.image_transport  # typed callers cannot get this wrong
        if not isinstance(transport, ImageTransport):
            msg = f"image_transport: expected raw or compressed, got {self.image_transport!r}"
            raise ConfigError(msg)
        source: object = self.yaw_rate_source
        if not isinstance(source, YawRateSource):
            msg = f"yaw_rate_source: expected imu or odom, got {self.yaw_rate_source!r}"
            raise ConfigError(msg)


#: Adapter options read only when a node starts (a change at run time is refused).
START_ONLY: Final = ("image_transport", "cmd_vel_stamped", "yaw_rate_source")

#: Every adapter option by name (bare: each adapter spells it its way).
ADAPTER_OPTIONS: Final = MappingProxyType({s.name: s for s in option_table(AdapterOptions)})

#: Which adapter options each node (a core name of taunav.ros.params.NODE_NAMES) takes, in
#: ROS 1 and ROS 2 alike.
NODE_OPTIONS: Final = MappingProxyType(
    {
        "optical_flow": ("image_transport",),
        "tau_computation": ("use_camera_info", "yaw_rate_source"),
        "controller": ("tick_hz", "use_camera_info", "cmd_vel_stamped"),
        "combined": tuple(f.name for f in fields(AdapterOptions)),
    }
)

#: The section of the adapter options in parameter names: ``ros.tick_hz``.
ADAPTER_SECTION: Final = "ros"

#: Old ROS 1 spellings of adapter options (before ROS 1 and ROS 2 shared ``ros.<name>``) ->
#: the key that replaces them. Taken, with a warning, until the next release.
DEPRECATED_NAMES: Final = MappingProxyType(
    {"tick_hz": "ros.tick_hz", "image_transport": "ros.image_transport"}
)


def adapter_option_specs(node: str) -> tuple[ParamSpec, ...]:
    """The adapter-option parameters of one node (``ros.tick_hz``, ...), in both adapters.

    Args:
        node: A core name of :data:`taunav.ros.params.NODE_NAMES`.
    """
    names = NODE_OPTIONS[node]
    return tuple(replace(ADAPTER_OPTIONS[n], name=f"{ADAPTER_SECTION}.{n}") for n in names)


def renamed(
    values: Mapping[str, Any], *, known: Collection[str], spell: Callable[[str], str] = str
) -> tuple[dict[str, Any], list[str]]:
    """``values`` with deprecated parameter names replaced by their new keys, and the warnings.

    Args:
        values: Parameter name -> value, as given (old and new spellings).
        known: The node's parameter names; an old name whose new key is not one of them stays
            (and is refused as unknown).
        spell: The parameter as the adapter names it (ROS 1 ``~ros/tick_hz``).

    Returns:
        The values under the new names (a value given under both names: the new one's), and
        one line per old name used, naming the new key.
    """
    out = dict(values)
    warnings = []
    for old, new in DEPRECATED_NAMES.items():
        if old not in out or new not in known:
            continue
        value = out.pop(old)
        if new in out:
            warnings.append(f"parameter {spell(old)} ignored: {spell(new)} replaces it and is set")
            continue
        out[new] = value
        warnings.append(
            f"parameter {spell(old)} is deprecated and goes in the next release: use {spell(new)}"
        )
    return out, warnings


class SimOnDone(Enum):
    """What the simulator node does when an episode ends (goal, collision or time limit)."""

    STOP = "stop"  # the robot stays where it is; nothing more is published
    RESET = "reset"  # the next episode starts at once, with seed + 1


@dataclass(frozen=True)
class SimOptions:
    """Options of the simulator node, the same names in ROS 2 (``world``) and ROS 1 (``~world``).

    Read at start. The default paces the simulation in real time, as Gazebo does, so any ROS
    stack can drive it (planners and controllers that answer at their own rate, timers on
    ``/clock``); lock-step is the reproducible mode for tests and evaluation.

    Attributes:
        world: Bundled world id or path to a world .yaml file.
        seed: Episode seed (start-pose noise), >= 0; the next episode after a reset uses seed + 1.
        lockstep: Render the next frame as soon as a cmd_vel answered the last one (or after
            lockstep_timeout_s without one): a run then depends neither on the machine's speed
            nor on the nodes', and every frame is processed. False: real time.
        lockstep_timeout_s: Lock-step: longest wall-clock wait for a cmd_vel after a frame,
            seconds, > 0 (the first frames of the three-node pipeline get no answer: no flow).
        real_time_factor: Not in lock-step: simulated seconds per wall-clock second, > 0.
        cmd_timeout_s: Simulated seconds without a cmd_vel after which the robot stops, as a
            Jackal's base does when its commands stop, > 0 (inf: hold the last one).
        on_done: When an episode ends: stop (publish nothing more), or reset (the next
            episode, seed + 1, its clock one second after the last frame).
        publish_clock: Publish each frame's stamp on /clock (for use_sim_time nodes).
        frame_id: Header frame of the images and camera info.
        cmd_vel_stamped: Take geometry_msgs/TwistStamped on cmd_vel instead of Twist.
    """

    world: str = "corridor"
    seed: int = 0
    lockstep: bool = False
    lockstep_timeout_s: float = 0.5
    real_time_factor: float = 1.0
    cmd_timeout_s: float = 0.5
    on_done: SimOnDone = SimOnDone.STOP
    publish_clock: bool = True
    frame_id: str = "front_camera"
    cmd_vel_stamped: bool = False

    def __post_init__(self) -> None:
        world: object = self.world
        if not isinstance(world, str) or not world:
            msg = f"world: expected a bundled world id or a world file, got {world!r}"
            raise ConfigError(msg)
        seed: object = self.seed
        if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
            msg = f"seed: expected an integer >= 0, got {seed!r}"
            raise ConfigError(msg)
        for name in ("lockstep_timeout_s", "real_time_factor"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                msg = f"{name}: expected a finite number > 0, got {value!r}"
                raise ConfigError(msg)
        if not (self.cmd_timeout_s > 0.0):  # NaN fails too; inf = never
            msg = f"cmd_timeout_s: expected seconds > 0 (inf: never), got {self.cmd_timeout_s!r}"
            raise ConfigError(msg)
        on_done: object = self.on_done
        if not isinstance(on_done, SimOnDone):
            msg = f"on_done: expected stop or reset, got {on_done!r}"
            raise ConfigError(msg)
        for name in ("lockstep", "publish_clock", "cmd_vel_stamped"):
            _check_bool(self, name)
        frame_id: object = self.frame_id  # typed callers cannot get this wrong
        if not isinstance(frame_id, str):
            msg = f"frame_id: expected a string, got {frame_id!r}"
            raise ConfigError(msg)


#: Every simulator-node option by name.
SIM_OPTIONS: Final = MappingProxyType({s.name: s for s in option_table(SimOptions)})

#: Run-configuration sections the simulator node reads (its parameters ``camera.width_px``,
#: ``sensor.profile``, ...), the ones :func:`taunav.sim.env.make_from_config` builds a run's
#: environment from.
SIM_CONFIG_SECTIONS: Final = ("camera", "robot", "sim", "sensor")


#: Keys of those sections that are not parameters: a list of records (``sensor.faults``, camera
#: faults in time) has no ROS parameter type; a run's ``--config`` file sets it.
SIM_CONFIG_EXCLUDED: Final = ("sensor.faults",)


def sim_config_specs() -> tuple[ParamSpec, ...]:
    """The run-configuration parameters of the simulator node (the keys of ``taunav run --set``)."""
    return config_specs(SIM_CONFIG_SECTIONS, exclude=SIM_CONFIG_EXCLUDED)


OptionsT = TypeVar("OptionsT")


def refusal(
    apply: Callable[[Mapping[str, Any]], object],
    values: Mapping[str, Any],
    error: ConfigError,
    *,
    spell: Callable[[str], str] = str,
) -> str:
    """Which of ``values`` made ``apply`` fail, and why: one line naming the parameter.

    Args:
        apply: What failed on ``values`` with ``error``; tried again on each value alone.
        values: Parameter name -> value.
        error: The error of ``apply(values)``.
        spell: The parameter as the adapter names it (ROS 1 ``~tick_hz``, ROS 2 ``ros.tick_hz``).
    """
    for key, value in values.items():
        try:
            apply({key: value})
        except ConfigError as single:
            reason = str(single).removeprefix("config: ")
            return f"parameter {spell(key)} = {value!r} refused: {reason}"
    given = ", ".join(f"{spell(k)} = {v!r}" for k, v in values.items())
    return f"parameters refused together ({given}): {error}"


def apply_adapter_options(
    options: AdapterOptions, values: Mapping[str, Any], *, spell: Callable[[str], str] = str
) -> AdapterOptions:
    """``options`` with adapter-option parameter values (``ros.tick_hz``: ...) applied, all or none.

    Raises:
        ConfigError: Naming the parameter (``spell`` of its name), for an unknown one or a value
            the options reject; ``options`` is unchanged.
    """
    prefix = f"{ADAPTER_SECTION}."
    bare = {k.removeprefix(prefix): v for k, v in values.items()}
    return apply_options(options, bare, spell=lambda n: spell(prefix + n))


def apply_options(
    options: OptionsT, values: Mapping[str, Any], *, spell: Callable[[str], str] = str
) -> OptionsT:
    """``options`` (AdapterOptions or SimOptions) with option values applied, all or none.

    Args:
        options: The options in force.
        values: Option name (the field: ``tick_hz``, ``world``) -> value; strings are coerced
            to the field's type (``"compressed"``, ``"true"``).
        spell: The parameter as the adapter names it, for the message of a refused one.

    Raises:
        ConfigError: Naming the parameter, its value and the reason, for an unknown name or a
            value the options reject; ``options`` is unchanged.
    """
    try:
        return apply_overrides(options, values)
    except ConfigError as exc:
        text = refusal(lambda v: apply_overrides(options, v), values, exc, spell=spell)
        raise ConfigError(text) from None

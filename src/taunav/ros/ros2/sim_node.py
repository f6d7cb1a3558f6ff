"""taunav's simulator as a ROS 2 robot: a thin rclpy shell around :mod:`taunav.ros.sim_core`.

:class:`SimNode` (default name ``sim``) declares the simulator's parameters (read only, read
at start): the options of :class:`~taunav.ros.options.SimOptions` by their names (``world``,
``seed``, ``lockstep``, ...; the ROS 1 node takes the same ones) and the run-configuration keys
of the ``camera``, ``robot``, ``sim`` and ``sensor`` sections (``camera.width_px``,
``sensor.profile``, ...: the environment of ``taunav run``, lens and sensor effects included).
It subscribes to cmd_vel (Twist, or TwistStamped with ``cmd_vel_stamped``) and publishes,
per frame, ``/clock``, ``/front/camera_info``, ``/imu/data`` (sensor_msgs/Imu: the simulated
gyro's yaw rate, ``sensor.gyro_noise_radps`` and ``sensor.gyro_bias_radps``, for
``perception.derotation = imu``; before the image, so a node has it when the frame comes),
``/front/image_raw`` (mono8) and ``/odom`` (nav_msgs/Odometry, ground truth), all at the
frame's simulated stamp, plus a JSON summary of each finished
episode on ``/taunav/sim/episode`` (std_msgs/String, transient local: late subscribers get the
last one). Pacing, command timeout and episode ends are the core's; a
:class:`~taunav.ros.sim_core.SimLoop` thread publishes beside the executor.

This is the only ROS 2 module that imports the simulator; ``taunav.ros.ros2.nodes`` (the
robot-side nodes) does not.
"""

from __future__ import annotations

import importlib
import threading
from typing import TYPE_CHECKING, Any, Final

from taunav.config import RunConfig, apply_overrides
from taunav.errors import ConfigError, TaunavError
from taunav.ros.options import SIM_OPTIONS, SimOptions, apply_options, refusal, sim_config_specs
from taunav.ros.ros2.messages import (
    camera_info_msg,
    clock_msg,
    image_to_msg,
    imu_msg,
    odometry_msg,
    twist_from_msg,
)
from taunav.ros.ros2.nodes import _create_node, _main
from taunav.ros.ros2.parameters import current_value, declare, refuse_undeclared
from taunav.ros.sim_core import SIM_TOPICS, SimCore, SimFrame, SimLoop, SimStatus

if TYPE_CHECKING:
    from collections.abc import Mapping, Sequence

    from taunav.ros.ros2.runtime import Ros2

__all__ = ["ODOM_TOPIC", "SimNode", "sim_main"]

#: Topic of the simulator's ground-truth odometry.
ODOM_TOPIC: Final = SIM_TOPICS["odom"]

_DEPTH: Final = 10
_IMAGE_DEPTH: Final = 5


class SimNode:
    """taunav's simulator as a ROS 2 robot (module docstring).

    Publishing starts once something subscribes to the images (and, in lock-step, publishes
    cmd_vel).

    Args:
        ros: rclpy and the messages (:func:`~taunav.ros.ros2.runtime.load_ros2`).
        name: Node name.
        namespace: Node namespace.
        context: rclpy context; None = the default.
        cli_args: Node-specific ROS arguments.
        parameter_overrides: Initial parameter values by name (``camera.width_px``,
            ``world``, ``lockstep``, ...).

    Raises:
        ConfigError: If a parameter value is invalid (the node is destroyed).
        WorldError: If the world cannot be loaded or its start collides.
    """

    def __init__(
        self,
        ros: Ros2,
        *,
        name: str = "sim",
        namespace: str = "",
        context: Any = None,
        cli_args: Sequence[str] | None = None,
        parameter_overrides: Mapping[str, Any] | None = None,
    ) -> None:
        self._ros = ros
        self._context = context
        self.node: Any = _create_node(
            ros, name, namespace=namespace, context=context, cli_args=cli_args,
            parameter_overrides=parameter_overrides,
        )  # fmt: skip
        self._logger = self.node.get_logger()
        try:
            self._core = SimCore(**self._configuration(ros))
        except (TaunavError, ros.rclpy.exceptions.InvalidParameterTypeException) as exc:
            self.node.destroy_node()
            if isinstance(exc, TaunavError):
                raise
            raise ConfigError(f"node {name}: {exc}") from exc
        options = self._core.options
        string = importlib.import_module("std_msgs.msg").String
        latched = ros.qos.QoSProfile(
            depth=1, durability=ros.qos.DurabilityPolicy.TRANSIENT_LOCAL,
            reliability=ros.qos.ReliabilityPolicy.RELIABLE,
        )  # fmt: skip
        self._string = string
        self._clock = self.node.create_publisher(ros.Clock, SIM_TOPICS["clock"], _DEPTH)
        self._camera_info = self.node.create_publisher(
            ros.CameraInfo, SIM_TOPICS["camera_info"], _IMAGE_DEPTH
        )
        self._imu = self.node.create_publisher(ros.Imu, SIM_TOPICS["imu"], _DEPTH)
        self._images = self.node.create_publisher(ros.Image, SIM_TOPICS["image"], _IMAGE_DEPTH)
        self._odom = self.node.create_publisher(ros.Odometry, SIM_TOPICS["odom"], _DEPTH)
        self._episode = self.node.create_publisher(string, SIM_TOPICS["episode"], latched)
        self._cmd_vel = self.node.create_subscription(
            ros.TwistStamped if options.cmd_vel_stamped else ros.Twist, SIM_TOPICS["cmd_vel"],
            self._on_cmd_vel, _DEPTH,
        )  # fmt: skip
        self._loop = SimLoop(
            self._core, publish=self._publish, ready=self._ready, ok=self._ok,
            log=self._logger.info,
        )  # fmt: skip
        self._thread = threading.Thread(target=self._run, name=f"{name}-frames", daemon=True)
        self._thread.start()

    def _configuration(self, ros: Ros2) -> dict[str, Any]:
        """The SimCore's options and run configuration, from the declared parameters."""
        config = sim_config_specs()
        declare(ros, self.node, SIM_OPTIONS.values(), read_only=True)
        declare(ros, self.node, config, read_only=True)
        refuse_undeclared(self.node, known=[*SIM_OPTIONS, *(spec.name for spec in config)])
        values = {name: current_value(ros, self.node, name) for name in SIM_OPTIONS}
        options = apply_options(SimOptions(), values)
        changed = {}
        for spec in config:
            value = current_value(ros, self.node, spec.name)
            if value != spec.default:
                changed[spec.name] = value
        default = RunConfig()
        try:
            run = apply_overrides(default, changed)
        except ConfigError as exc:
            text = refusal(lambda v: apply_overrides(default, v), changed, exc)
            raise ConfigError(text) from None
        return {"options": options, "run_config": run}

    @property
    def core(self) -> SimCore:
        """The middleware-neutral core (read its state through :meth:`status`)."""
        return self._core

    def status(self) -> SimStatus:
        """The simulation so far."""
        return self._loop.status()

    def destroy(self) -> None:
        """Stop publishing and destroy the rclpy node."""
        self._loop.stop()
        self._thread.join(timeout=5.0)
        self.node.destroy_node()

    def _ok(self) -> bool:
        context = self._context or self._ros.rclpy.utilities.get_default_context()
        return bool(context.ok())

    def _ready(self) -> bool:
        return self._core.ready(
            image_subscribers=self._images.get_subscription_count(),
            cmd_vel_publishers=self.node.count_publishers(self._cmd_vel.topic_name),
        )

    def _run(self) -> None:
        try:
            self._loop.run()
        except Exception as exc:  # noqa: BLE001  # a dead thread would freeze the robot silently
            self._logger.error(f"sim: unexpected {type(exc).__name__}: {exc}")
        if self._core.finished and self._ok():
            self._logger.info("sim: done; the node stays up until shutdown (Ctrl-C)")

    def _on_cmd_vel(self, msg: Any) -> None:
        try:
            twist = twist_from_msg(msg.twist if self._core.options.cmd_vel_stamped else msg)
            self._loop.on_cmd_vel(twist)
        except TaunavError as exc:
            self._logger.warning(f"cmd_vel ignored: {exc}")

    def _publish(self, frame: SimFrame) -> None:
        ros = self._ros
        if frame.clock_s is not None:
            self._clock.publish(clock_msg(ros, frame.clock_s))
        info, pinhole = frame.camera_info, frame.camera_info.intrinsics
        self._camera_info.publish(camera_info_msg(
            ros, stamp_s=info.stamp_s, frame_id=info.frame_id, width=pinhole.width,
            height=pinhole.height, fx=pinhole.fx, fy=pinhole.fy, cx=pinhole.cx, cy=pinhole.cy,
            d=info.d,
        ))  # fmt: skip
        imu = frame.imu
        self._imu.publish(imu_msg(
            ros, stamp_s=imu.stamp_s, yaw_rate_radps=imu.yaw_rate_radps,
            noise_radps=imu.noise_radps, frame_id=imu.frame_id,
        ))  # fmt: skip
        self._images.publish(image_to_msg(ros, frame.image))
        odom = frame.odometry
        self._odom.publish(odometry_msg(
            ros, pose=odom.pose, stamp_s=odom.stamp_s, speed_mps=odom.speed_mps,
            yaw_rate_radps=odom.yaw_rate_radps, frame_id=odom.frame_id,
            child_frame_id=odom.child_frame_id,
        ))  # fmt: skip
        if frame.episode is not None:
            self._episode.publish(self._string(data=frame.episode.to_json()))


def sim_main(argv: Sequence[str] | None = None) -> int:
    """``taunav-ros2-sim [--ros-args -p world:=corridor ...]``: run the simulator node."""
    return _main("taunav-ros2-sim", SimNode, argv)

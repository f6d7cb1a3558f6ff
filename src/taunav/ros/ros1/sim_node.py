"""taunav's simulator as a ROS 1 robot: a thin rospy shell around :mod:`taunav.ros.sim_core`.

The node ``sim`` (rospy name ``taunav_sim``) reads its private parameters at start: the options
of :class:`~taunav.ros.options.SimOptions` by their names (``~world``, ``~seed``,
``~lockstep``, ...; the ROS 2 node takes the same ones) and the run-configuration keys of the
``camera``, ``robot``, ``sim`` and ``sensor`` sections (``~camera/width_px``,
``~sensor/profile``, ...: the environment of ``taunav run``, lens and sensor effects included),
and writes the values it uses back. It subscribes to ``jackal_velocity_controller/cmd_vel``
(Twist, or TwistStamped with ``~cmd_vel_stamped``) and publishes, per frame, ``/clock``,
``front/camera_info``, ``imu/data`` (sensor_msgs/Imu: the simulated gyro's yaw rate, with
``sensor.gyro_noise_radps`` and ``sensor.gyro_bias_radps``, for ``perception.derotation =
imu``; before the image), ``front/image_raw`` (mono8) and ``odom`` (nav_msgs/Odometry, ground
truth), all at the frame's simulated stamp, plus a JSON summary of each finished episode on
``taunav/sim/episode`` (std_msgs/String, latched). Topics are relative to the node's
namespace except ``/clock``. Pacing, command timeout and episode ends are the core's; the
node's main thread runs its :class:`~taunav.ros.sim_core.SimLoop`.

Run it with ``taunav-ros1-sim`` or ``python -m taunav.ros.ros1.nodes sim [ROS arguments]``;
it is the only ROS 1 module that imports the simulator.
"""

from __future__ import annotations

import importlib
import math
import sys
from dataclasses import dataclass
from typing import Any, Final

from taunav.config import RunConfig, apply_overrides, config_to_dict
from taunav.errors import ConfigError, InputError, TaunavError
from taunav.ros.convert import TwistData, split_stamp
from taunav.ros.options import (
    SIM_CONFIG_SECTIONS,
    SIM_OPTIONS,
    SimOptions,
    apply_options,
    refusal,
    sim_config_specs,
)
from taunav.ros.ros1.messages import image_to_ros, set_header
from taunav.ros.ros1.nodes import main
from taunav.ros.ros1.parameters import PrivateParameters, flatten, param_name
from taunav.ros.ros1.runtime import Api, Warner
from taunav.ros.sim_core import SIM_TOPICS, SimCore, SimFrame, SimLoop

__all__ = ["SimNode", "sim_main"]

_QUEUE: Final = 10


def _topic(key: str) -> str:
    """A topic of SIM_TOPICS as ROS 1 uses it: relative to the namespace, except /clock."""
    topic = SIM_TOPICS[key]
    return topic if key == "clock" else topic.lstrip("/")


@dataclass(frozen=True)
class _SimMessages:
    """The message classes only the simulator node uses."""

    clock: Any
    odometry: Any
    string: Any
    imu: Any


def _load_sim_messages() -> _SimMessages:
    try:
        clock = importlib.import_module("rosgraph_msgs.msg").Clock
        odometry = importlib.import_module("nav_msgs.msg").Odometry
        string = importlib.import_module("std_msgs.msg").String
        imu = importlib.import_module("sensor_msgs.msg").Imu
    except ImportError as exc:
        msg = (
            f"the simulator node needs nav_msgs, std_msgs and rosgraph_msgs ({exc}); on Debian "
            "install python3-nav-msgs (scripts/setup_ros1.sh)"
        )
        raise InputError(msg) from exc
    return _SimMessages(clock=clock, odometry=odometry, string=string, imu=imu)


class SimNode:
    """taunav's simulator as a ROS 1 robot (module docstring).

    Nodes should run with ``/use_sim_time`` true so that their clocks (the controller's
    lost-perception timer) follow the frames' stamps. Publishing starts once something
    subscribes to the images (and, in lock-step, publishes cmd_vel).

    Args:
        api: rospy and the common message classes (after ``rospy.init_node``).

    Raises:
        ConfigError: For an unknown private parameter or a value refused (naming it).
        InputError: If nav_msgs or std_msgs cannot be imported.
        WorldError: If the world cannot be loaded or its start collides.
    """

    def __init__(self, api: Api) -> None:
        rospy = api.rospy
        self._api = api
        self._warn = Warner(rospy)
        self._messages = messages = _load_sim_messages()
        config = sim_config_specs()
        keys = {spec.name for spec in config}
        params = PrivateParameters(rospy, options=tuple(SIM_OPTIONS.values()), keys=keys)
        options = apply_options(SimOptions(), params.options, spell=param_name)
        default = RunConfig()
        try:
            run = apply_overrides(default, params.config)
        except ConfigError as exc:
            text = refusal(
                lambda v: apply_overrides(default, v), params.config, exc, spell=param_name
            )
            raise ConfigError(text) from None
        self._core = SimCore(options=options, run_config=run)
        params.publish(config_to_dict(options))
        flat = flatten({s: config_to_dict(getattr(run, s)) for s in SIM_CONFIG_SECTIONS})
        params.publish({k: v for k, v in flat.items() if k in keys})
        self._clock = rospy.Publisher(_topic("clock"), messages.clock, queue_size=_QUEUE)
        self._info = rospy.Publisher(_topic("camera_info"), api.camera_info, queue_size=_QUEUE)
        self._imu = rospy.Publisher(_topic("imu"), messages.imu, queue_size=_QUEUE)
        self._image = rospy.Publisher(_topic("image"), api.image, queue_size=_QUEUE)
        self._odom = rospy.Publisher(_topic("odom"), messages.odometry, queue_size=_QUEUE)
        self._episode = rospy.Publisher(
            _topic("episode"), messages.string, queue_size=1, latch=True
        )
        kind = api.twist_stamped if options.cmd_vel_stamped else api.twist
        self._subscriber = rospy.Subscriber(
            _topic("cmd_vel"), kind, self._on_cmd_vel, queue_size=_QUEUE
        )
        self._loop = SimLoop(
            self._core, publish=self._publish, ready=self._ready,
            ok=lambda: not rospy.is_shutdown(), log=rospy.loginfo,
        )  # fmt: skip

    @property
    def core(self) -> SimCore:
        """The middleware-neutral core."""
        return self._core

    def run(self) -> None:
        """Drive episodes until shutdown (or until the first ends, with ``on_done: stop``)."""
        self._loop.run()

    def _ready(self) -> bool:
        return self._core.ready(
            image_subscribers=self._image.get_num_connections(),
            cmd_vel_publishers=self._subscriber.get_num_connections(),
        )

    def _on_cmd_vel(self, msg: Any) -> None:
        try:
            twist = msg.twist if self._core.options.cmd_vel_stamped else msg
            self._loop.on_cmd_vel(TwistData(float(twist.linear.x), float(twist.angular.z)))
        except (TaunavError, AttributeError, TypeError, ValueError) as exc:
            self._warn(f"cmd_vel ignored: {exc}")

    def _publish(self, frame: SimFrame) -> None:
        api, messages = self._api, self._messages
        if frame.clock_s is not None:
            clock = messages.clock()
            clock.clock = api.rospy.Time(*split_stamp(frame.clock_s))
            self._clock.publish(clock)
        self._info.publish(self._camera_info(frame))
        self._imu.publish(self._imu_msg(frame))
        self._image.publish(image_to_ros(api, frame.image))
        odom = frame.odometry
        msg = messages.odometry()
        set_header(api, msg.header, stamp_s=odom.stamp_s, frame_id=odom.frame_id)
        msg.child_frame_id = odom.child_frame_id
        msg.pose.pose.position.x = odom.pose.x_m
        msg.pose.pose.position.y = odom.pose.y_m
        msg.pose.pose.orientation.z = math.sin(0.5 * odom.pose.theta_rad)
        msg.pose.pose.orientation.w = math.cos(0.5 * odom.pose.theta_rad)
        msg.twist.twist.linear.x = odom.speed_mps
        msg.twist.twist.angular.z = odom.yaw_rate_radps
        self._odom.publish(msg)
        if frame.episode is not None:
            self._episode.publish(messages.string(data=frame.episode.to_json()))

    def _imu_msg(self, frame: SimFrame) -> Any:
        """The gyro as a sensor_msgs/Imu: angular_velocity.z only (the others: -1, unknown)."""
        imu = frame.imu
        msg = self._messages.imu()
        set_header(self._api, msg.header, stamp_s=imu.stamp_s, frame_id=imu.frame_id)
        msg.angular_velocity.z = imu.yaw_rate_radps
        covariance = [0.0] * 9
        covariance[8] = imu.noise_radps**2
        msg.angular_velocity_covariance = covariance
        msg.orientation_covariance = [-1.0] + [0.0] * 8
        msg.linear_acceleration_covariance = [-1.0] + [0.0] * 8
        return msg

    def _camera_info(self, frame: SimFrame) -> Any:
        info = frame.camera_info
        msg = self._api.camera_info()
        set_header(self._api, msg.header, stamp_s=info.stamp_s, frame_id=info.frame_id)
        msg.width, msg.height = info.intrinsics.width, info.intrinsics.height
        msg.distortion_model = info.distortion_model
        msg.D = list(info.d)
        msg.K = list(info.k)
        msg.R = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
        msg.P = list(info.p)
        return msg


def sim_main() -> int:
    """Console entry point ``taunav-ros1-sim``."""
    return main(["sim", *sys.argv[1:]])

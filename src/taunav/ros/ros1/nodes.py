"""ROS 1 (rospy) nodes of taunav: flow, tau, controller, combined and sim.

The thesis's three nodes (ch. 4.2, 5; fig. 4.1), each a thin shell around a middleware-neutral
core of :mod:`taunav.ros.core`: it copies fields between rospy messages and the core's plain
dataclasses (:mod:`taunav.ros.ros1.messages`), reads the core's parameters from the private
namespace (:mod:`taunav.ros.ros1.parameters`), and publishes what the core returns. Every
decision (encodings, missing regions, the SPA cycle, lost perception) is the core's, shared
with the ROS 2 adapter, and so are the parameter names, defaults and topics.

- ``flow`` (rospy name ``taunav_flow``): /front/image_raw (sensor_msgs/Image) ->
  /optical_flow (taunav_msgs/OpticalFlow).
- ``tau`` (``taunav_tau``): /optical_flow and /front/camera_info -> /tau_values
  (taunav_msgs/TauValues, per frame, -1 = missing).
- ``controller`` (``taunav_controller``): /tau_values (+ /front/camera_info, for the field
  of view its gains are scaled for) -> /jackal_velocity_controller/cmd_vel
  (geometry_msgs/Twist, or TwistStamped with ``~ros/cmd_vel_stamped``); a timer stops the
  robot when perception is lost.
- ``combined`` (``taunav_combined``): /front/image_raw and camera_info -> cmd_vel in one
  process; with ``~ros/publish_flow``, ``~ros/publish_taus``, ``~ros/publish_debug_image`` also
  /optical_flow, /tau_values and /taunav/debug_image (annotated bgr8), while subscribed.
- With ``~perception/derotation: imu`` the tau and combined nodes also subscribe to the yaw
  rate: imu/data (sensor_msgs/Imu) or odom (nav_msgs/Odometry), as ``~ros/yaw_rate_source``
  says.
- ``sim`` (``taunav_sim``): taunav's simulator as a robot: cmd_vel -> front/image_raw,
  front/camera_info, /clock, odom (nav_msgs/Odometry) and taunav/sim/episode (std_msgs/String,
  JSON, latched). It lives in :mod:`taunav.ros.ros1.sim_node`, imported only when ``main``
  starts it: this module (the robot side) imports nothing of the simulator.
- ``maps`` (``taunav_maps``): /optical_flow -> taunav/keypoint_map and taunav/flow_histogram
  (sensor_msgs/Image, rgb8; thesis 4.2's extra nodes), in :mod:`taunav.ros.ros1.maps_node`.

Topics are remapped the rospy way (``/front/image_raw:=/camera/image``). Parameters are private
and named after their dotted keys with ``/`` for ``.`` (``~spa/alpha_s``, set on the command
line as ``_spa/alpha_s:=0.4``; the adapter options ``~ros/tick_hz``, ...). A bad value stops
the node at start-up with one log line naming the parameter and what was expected (ROS 1 has no
parameter callbacks; restart the node to change a value).

Bad messages (unknown encodings, step/size mismatch, stamps out of order) are logged with one
warning per kind every few seconds and dropped; the node keeps running, and the controller
commands zero speed while no valid perception arrives (its timer calls ``on_tick``).

Run a node with ``taunav-ros1-flow`` (and ``-tau``, ``-controller``, ``-combined``, ``-sim``,
``-maps``) or ``python -m taunav.ros.ros1.nodes flow [ROS arguments]``. rospy is imported when a
node starts, so ``import taunav`` never needs it.
"""

from __future__ import annotations

import importlib
import sys
import threading
from types import MappingProxyType
from typing import TYPE_CHECKING, Any, Final

from taunav.config.perception import Derotation
from taunav.errors import InputError, TaunavError
from taunav.ros.core import (
    TOPICS,
    CombinedCore,
    CompressedImageData,
    ControllerCore,
    ImageData,
    OpticalFlowCore,
    TauCore,
    TwistData,
)
from taunav.ros.options import AdapterOptions, ImageTransport, YawRateSource
from taunav.ros.ros1.messages import (
    compressed_from_ros,
    flow_from_ros,
    flow_to_ros,
    image_from_ros,
    image_to_ros,
    taus_from_ros,
    taus_to_ros,
    twist_stamped_to_ros,
    twist_to_ros,
    yaw_rate_of_imu,
    yaw_rate_of_odometry,
)
from taunav.ros.ros1.parameters import (
    configured_core,
    core_parameters,
    defaults_yaml,
    param_name,
    param_value,
)
from taunav.ros.ros1.runtime import NODE_NAMES, Api, Node, Warner, load_api, topic

if TYPE_CHECKING:
    from collections.abc import Callable, Sequence

__all__ = [
    "NODE_NAMES",
    "TOPICS",
    "CombinedNode",
    "ControllerNode",
    "FlowNode",
    "ImageTransport",
    "Node",
    "TauNode",
    "combined_main",
    "compressed_from_ros",
    "controller_main",
    "defaults_yaml",
    "flow_from_ros",
    "flow_main",
    "image_from_ros",
    "main",
    "param_name",
    "param_value",
    "tau_main",
    "taus_from_ros",
]

_IMAGE_BUFFER_BYTES: Final = 1 << 24  # rospy's 64 KiB default splits a 752x480 frame: latency
_SENSOR_QUEUE: Final = 1  # only the newest frame matters; older ones would add latency
_DATA_QUEUE: Final = 10
_YAW_RATE_QUEUE: Final = 50  # an IMU at 200 Hz sends 7 samples per frame; each one counts


class _ImageInput:
    """Subscribes to the image topic, raw or compressed, and hands over core messages."""

    def __init__(
        self,
        api: Api,
        transport: ImageTransport,
        callback: Callable[[ImageData | CompressedImageData], None],
        warn: Callable[[str], None],
    ) -> None:
        self._callback = callback
        self._warn = warn
        rospy = api.rospy
        if transport is ImageTransport.COMPRESSED:
            compressed = rospy.resolve_name(topic("image")) + "/compressed"
            self.subscriber = rospy.Subscriber(
                compressed, api.compressed_image, self._on_compressed,
                queue_size=_SENSOR_QUEUE, buff_size=_IMAGE_BUFFER_BYTES,
            )  # fmt: skip
        else:
            self.subscriber = rospy.Subscriber(
                topic("image"), api.image, self._on_raw,
                queue_size=_SENSOR_QUEUE, buff_size=_IMAGE_BUFFER_BYTES,
            )  # fmt: skip

    def _on_raw(self, msg: Any) -> None:
        try:
            data: ImageData | CompressedImageData = image_from_ros(msg)
        except (TaunavError, AttributeError, TypeError, ValueError) as exc:
            self._warn(f"image dropped: cannot read the message ({exc})")
            return
        self._callback(data)

    def _on_compressed(self, msg: Any) -> None:
        try:
            data = compressed_from_ros(msg)
        except (TaunavError, AttributeError, TypeError, ValueError) as exc:
            self._warn(f"compressed image dropped: cannot read the message ({exc})")
            return
        self._callback(data)


class _IntrinsicsInput:
    """Subscribes to camera_info and hands its size, K and D to the core, under the node's lock.

    The core's ``on_camera_info`` (tau, controller, combined) ignores repeats and logs an
    uncalibrated camera.
    """

    def __init__(
        self, api: Api, core: Any, lock: threading.Lock, warn: Callable[[str], None]
    ) -> None:
        self._core = core
        self._lock = lock
        self._warn = warn
        self.subscriber = api.rospy.Subscriber(
            topic("camera_info"), api.camera_info, self._on_info, queue_size=1
        )

    def _on_info(self, msg: Any) -> None:
        try:
            height, width, k, d = int(msg.height), int(msg.width), list(msg.K), list(msg.D)
        except (AttributeError, TypeError, ValueError) as exc:
            self._warn(f"camera_info ignored: cannot read the message ({exc})")
            return
        with self._lock:
            self._core.on_camera_info(height=height, width=width, k=k, d=d)


class _YawRateInput:
    """Subscribes to the yaw rate when the core's ``perception.derotation`` is imu.

    ``ros.yaw_rate_source`` picks imu/data (sensor_msgs/Imu) or odom (nav_msgs/Odometry);
    each sample goes to the core's ``on_yaw_rate`` under the node's lock. Created before the
    image or flow subscriber, so that its callbacks are ready first.
    """

    def __init__(
        self, api: Api, options: AdapterOptions, core: Any, lock: Any, warn: Callable[[str], None]
    ) -> None:
        self._core = core
        self._lock = lock
        self._warn = warn
        self.subscriber: Any = None
        if core.run_config.perception.derotation is not Derotation.IMU:
            return
        rospy = api.rospy
        if options.yaw_rate_source is YawRateSource.IMU:
            kind = importlib.import_module("sensor_msgs.msg").Imu
            name, key, self._read = "sensor_msgs/Imu", "imu", yaw_rate_of_imu
        else:
            try:
                kind = importlib.import_module("nav_msgs.msg").Odometry
            except ImportError as exc:
                msg = f"ros.yaw_rate_source=odom needs nav_msgs ({exc}): install python3-nav-msgs"
                raise InputError(msg) from exc
            name, key, self._read = "nav_msgs/Odometry", "odom", yaw_rate_of_odometry
        self.subscriber = rospy.Subscriber(
            topic(key), kind, self._on_sample, queue_size=_YAW_RATE_QUEUE
        )
        resolved = rospy.resolve_name(topic(key))
        core.yaw_rate_source = f"{resolved} ({name})"
        rospy.loginfo(f"perception.derotation=imu: yaw rate from {name} on {resolved}")

    def _on_sample(self, msg: Any) -> None:
        try:
            stamp_s, rate = self._read(msg)
        except (AttributeError, TypeError, ValueError) as exc:
            self._warn(f"yaw-rate sample dropped: cannot read the message ({exc})")
            return
        with self._lock:
            self._core.on_yaw_rate(stamp_s, rate)


class _ModeLog:
    """Logs the controller's mode when it changes."""

    def __init__(self, rospy: Any) -> None:
        self._rospy = rospy
        self._mode: str | None = None

    def update(self, mode: str) -> None:
        if mode != self._mode:
            self._rospy.loginfo(f"mode: {self._mode or 'start'} -> {mode}")
            self._mode = mode


class _Commander:
    """cmd_vel out (Twist, or TwistStamped on the node's clock) and the safety timer.

    The timer calls the core's ``on_tick`` at ``ros.tick_hz`` with the node's clock and
    publishes the stops it returns.
    """

    def __init__(self, api: Api, options: AdapterOptions, core: Any, lock: Any) -> None:
        rospy = api.rospy
        self._api = api
        self._core = core
        self._lock = lock
        self._stamped = options.cmd_vel_stamped
        kind = api.twist_stamped if self._stamped else api.twist
        self._publisher = rospy.Publisher(topic("cmd_vel"), kind, queue_size=_DATA_QUEUE)
        period = rospy.Duration(1.0 / options.tick_hz)
        self._timer = rospy.Timer(period, self._on_timer, reset=True)

    def publish(self, twist: TwistData) -> None:
        """Send one command."""
        api = self._api
        if self._stamped:
            # Stamped on the node's clock: velocity controllers drop commands that look old.
            stamp_s = float(api.rospy.get_time())
            self._publisher.publish(twist_stamped_to_ros(api, twist, stamp_s=stamp_s))
        else:
            self._publisher.publish(twist_to_ros(api, twist))

    def _on_timer(self, _event: Any) -> None:
        with self._lock:
            twist = self._core.on_tick(self._api.rospy.get_time())
        if twist is not None and not self._api.rospy.is_shutdown():
            self.publish(twist)


# -- the nodes -----------------------------------------------------------------------------


class FlowNode:
    """Optical Flow node: image -> OpticalFlow (thesis 5.1)."""

    def __init__(self, api: Api) -> None:
        rospy = api.rospy
        self._api = api
        self._warn = Warner(rospy)
        params, options = core_parameters(rospy, Node.FLOW)
        self._core = configured_core(params, OpticalFlowCore(log=self._warn))
        self._lock = threading.Lock()
        self._publisher = rospy.Publisher(topic("flow"), api.optical_flow, queue_size=_DATA_QUEUE)
        self._input = _ImageInput(api, options.image_transport, self._on_image, self._warn)

    def _on_image(self, data: ImageData | CompressedImageData) -> None:
        with self._lock:
            flow = self._core.on_image(data)
        if flow is not None:
            self._publisher.publish(flow_to_ros(self._api, flow))


class TauNode:
    """Tau Computation node: OpticalFlow (+ CameraInfo) -> TauValues (thesis 5.2)."""

    def __init__(self, api: Api) -> None:
        rospy = api.rospy
        self._api = api
        self._warn = Warner(rospy)
        params, options = core_parameters(rospy, Node.TAU)
        self._core = configured_core(params, TauCore(log=self._warn))
        self._lock = threading.Lock()
        self._publisher = rospy.Publisher(topic("taus"), api.tau_values, queue_size=_DATA_QUEUE)
        if options.use_camera_info:
            self._info = _IntrinsicsInput(api, self._core, self._lock, self._warn)
        self._yaw_rate = _YawRateInput(api, options, self._core, self._lock, self._warn)
        self._subscriber = rospy.Subscriber(
            topic("flow"), api.optical_flow, self._on_flow, queue_size=_DATA_QUEUE
        )

    def _on_flow(self, msg: Any) -> None:
        try:
            data = flow_from_ros(msg)
        except (TaunavError, AttributeError, TypeError, ValueError) as exc:
            self._warn(f"optical flow dropped: cannot read the message ({exc})")
            return
        with self._lock:
            taus = self._core.on_flow(data)
        if taus is not None:
            self._publisher.publish(taus_to_ros(self._api, taus))


class ControllerNode:
    """Controller node: TauValues -> cmd_vel, stopping when perception is lost (thesis 3.2)."""

    def __init__(self, api: Api) -> None:
        rospy = api.rospy
        self._api = api
        self._warn = Warner(rospy)
        params, options = core_parameters(rospy, Node.CONTROLLER)
        self._core = configured_core(params, ControllerCore(log=self._warn))
        self._lock = threading.Lock()
        self._modes = _ModeLog(rospy)
        self._commands = _Commander(api, options, self._core, self._lock)
        if options.use_camera_info:
            self._info = _IntrinsicsInput(api, self._core, self._lock, self._warn)
        self._subscriber = rospy.Subscriber(
            topic("taus"), api.tau_values, self._on_taus, queue_size=_DATA_QUEUE
        )

    def _on_taus(self, msg: Any) -> None:
        try:
            data = taus_from_ros(msg)
        except (TaunavError, AttributeError, TypeError, ValueError) as exc:
            self._warn(f"tau values dropped: cannot read the message ({exc})")
            return
        with self._lock:
            twist = self._core.on_taus(data)
            mode = str(self._core.mode.value)
        self._modes.update(mode)
        self._commands.publish(twist)


class CombinedNode:
    """All three in one process: image -> cmd_vel with the least latency.

    Flow, taus and the annotated debug image are published when their ``ros.publish_*`` option
    is true, and only while someone subscribes (the work is skipped otherwise).
    """

    def __init__(self, api: Api) -> None:
        rospy = api.rospy
        self._api = api
        self._warn = Warner(rospy)
        params, options = core_parameters(rospy, Node.COMBINED)
        self._options = options
        self._core = configured_core(params, CombinedCore(log=self._warn))
        self._lock = threading.Lock()
        self._modes = _ModeLog(rospy)
        self._commands = _Commander(api, options, self._core, self._lock)
        self._flow = rospy.Publisher(topic("flow"), api.optical_flow, queue_size=_DATA_QUEUE)
        self._taus = rospy.Publisher(topic("taus"), api.tau_values, queue_size=_DATA_QUEUE)
        self._debug = rospy.Publisher(topic("debug_image"), api.image, queue_size=1)
        if options.use_camera_info:
            self._info = _IntrinsicsInput(api, self._core, self._lock, self._warn)
        self._yaw_rate = _YawRateInput(api, options, self._core, self._lock, self._warn)
        self._input = _ImageInput(api, options.image_transport, self._on_image, self._warn)

    def _on_image(self, data: ImageData | CompressedImageData) -> None:
        with self._lock:
            out = self._core.on_image(data)
        api, options = self._api, self._options
        self._commands.publish(out.twist)
        self._modes.update(str(out.mode))
        flow, taus = out.flow, out.taus
        if options.publish_flow and flow is not None and self._flow.get_num_connections() > 0:
            self._flow.publish(flow_to_ros(api, flow))
        if options.publish_taus and taus is not None and self._taus.get_num_connections() > 0:
            self._taus.publish(taus_to_ros(api, taus))
        debug = options.publish_debug_image and self._debug.get_num_connections() > 0
        if debug and flow is not None:
            with self._lock:
                image = self._core.debug_image()
            self._debug.publish(image_to_ros(api, image))


# -- entry points --------------------------------------------------------------------------

_NODE_CLASSES: Final = MappingProxyType(
    {
        Node.FLOW: FlowNode,
        Node.TAU: TauNode,
        Node.CONTROLLER: ControllerNode,
        Node.COMBINED: CombinedNode,
    }
)


def _node_class(node: Node) -> Any:
    """The class of a node; the simulator's module is imported only to run it."""
    if node is Node.SIM:
        return importlib.import_module("taunav.ros.ros1.sim_node").SimNode
    if node is Node.MAPS:
        return importlib.import_module("taunav.ros.ros1.maps_node").MapsNode
    return _NODE_CLASSES[node]


def _fail(text: str) -> int:
    print(f"taunav ros1: error: {text}", file=sys.stderr)  # noqa: T201
    return 2


def main(argv: Sequence[str] | None = None) -> int:
    """Run one node until shutdown: ``main(["flow", "_spa/alpha_s:=0.4", ...])``.

    Args:
        argv: The node (flow, tau, controller, combined, sim, maps) and ROS arguments (remappings
            ``from:=to``, private parameters ``_name:=value``, ``__name:=``, ...); default
            ``sys.argv[1:]``. ``["--defaults"]`` prints :func:`defaults_yaml` instead.

    Returns:
        0 after a clean shutdown; 2 for an unknown node, missing ROS 1, or a bad parameter
        (one line on stderr or in the node's log saying which and why).
    """
    args = list(sys.argv[1:] if argv is None else argv)
    if args == ["--defaults"]:
        print(defaults_yaml(), end="")  # noqa: T201
        return 0
    names = ", ".join(n.value for n in Node)
    plain = [a for a in args if ":=" not in a]
    if len(plain) != 1 or plain[0] not in {n.value for n in Node}:
        return _fail(f"expected one node name ({names}) and ROS arguments, got {args!r}")
    node = Node(plain[0])
    ros_args = [a for a in args if ":=" in a]
    try:
        api = load_api()
    except InputError as exc:
        return _fail(str(exc))
    rospy = api.rospy
    rospy.init_node(NODE_NAMES[node], argv=[f"taunav-ros1-{node.value}", *ros_args],
                    anonymous=False)  # fmt: skip
    try:
        instance = _node_class(node)(api)
        if node is Node.SIM:
            instance.run()
            if not rospy.is_shutdown():
                rospy.loginfo("sim: done; the node stays up until shutdown (Ctrl-C)")
    except TaunavError as exc:  # a bad parameter, world file or start pose
        rospy.logfatal(f"{rospy.get_name()}: {exc}")
        rospy.signal_shutdown("bad configuration")
        return 2
    rospy.spin()
    return 0


def flow_main() -> int:
    """Console entry point ``taunav-ros1-flow``."""
    return main(["flow", *sys.argv[1:]])


def tau_main() -> int:
    """Console entry point ``taunav-ros1-tau``."""
    return main(["tau", *sys.argv[1:]])


def controller_main() -> int:
    """Console entry point ``taunav-ros1-controller``."""
    return main(["controller", *sys.argv[1:]])


def combined_main() -> int:
    """Console entry point ``taunav-ros1-combined``."""
    return main(["combined", *sys.argv[1:]])


if __name__ == "__main__":
    sys.exit(main())

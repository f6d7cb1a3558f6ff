"""ROS 2 (rclpy) nodes of taunav: thin shells around the cores of :mod:`taunav.ros.core`.

Nodes (default names; thesis 4.2 and DESIGN.md section 6 for the topics):

- :class:`FlowNode` ``optical_flow``: sensor_msgs/Image (or CompressedImage on
  ``<image>/compressed``) on ``/front/image_raw`` -> taunav_msgs/OpticalFlow on ``/optical_flow``.
- :class:`TauNode` ``tau_computation``: ``/optical_flow`` (+ sensor_msgs/CameraInfo on
  ``/front/camera_info``) -> taunav_msgs/TauValues on ``/tau_values``, one per frame.
- :class:`ControllerNode` ``controller``: ``/tau_values`` (+ CameraInfo on
  ``/front/camera_info``: the field of view its gains are scaled for) -> geometry_msgs/Twist on
  ``/jackal_velocity_controller/cmd_vel``, plus a safety timer (``ros.tick_hz``) that commands
  zero speed when TauValues stop arriving.
- :class:`CombinedNode` ``combined``: image in, Twist out in one process (lowest latency);
  optionally also OpticalFlow, TauValues and annotated frames on ``/taunav/debug_image``.

With ``perception.derotation = imu`` the tau_computation and combined nodes also subscribe to
the yaw rate, sensor_msgs/Imu on ``/imu/data`` or nav_msgs/Odometry on ``/odom``
(``ros.yaw_rate_source``), and unsubscribe when it is set back to none.

The simulator as a robot is :mod:`taunav.ros.ros2.sim_node`: this module (the robot side)
imports nothing of the simulator.

Topics are absolute and remappable (``--ros-args -r /front/image_raw:=/camera/image_raw``).
Every tunable is a declared parameter named by its dotted configuration key (``spa.alpha_s``;
:mod:`taunav.ros.ros2.parameters`); a change at run time is validated, and a bad one refused
with the reason while the old value stays. Stamps come from the message headers; images use the
sensor-data QoS profile (best effort), the other topics the reliable default.

A callback never lets an exception escape (that would stop the executor): the cores log bad
input and carry on, and anything else is logged as an error. Each node's callbacks share one
mutually exclusive callback group, so a node handles one message at a time even under a
multi-threaded executor.

``import taunav.ros.ros2.nodes`` does not import rclpy; the classes take the :class:`Ros2`
handle of :func:`taunav.ros.ros2.runtime.load_ros2`, and the ``*_main`` functions (the console
entry points, e.g. ``taunav-ros2-combined --ros-args -p spa.alpha_s:=0.3``) load it themselves.
"""

from __future__ import annotations

import sys
import threading
from typing import TYPE_CHECKING, Any, Final

from taunav.config.perception import Derotation
from taunav.errors import ConfigError, TaunavError
from taunav.ros.core import (
    TOPICS,
    CombinedCore,
    ControllerCore,
    OpticalFlowCore,
    TauCore,
    TwistData,
    apply_parameters,
)
from taunav.ros.options import YawRateSource
from taunav.ros.params import NODE_PARAMETERS
from taunav.ros.ros2.messages import (
    compressed_from_msg,
    flow_to_msg,
    image_from_msg,
    image_to_msg,
    taus_from_msg,
    taus_to_msg,
    twist_stamped_to_msg,
    twist_to_msg,
    yaw_rate_of_imu,
    yaw_rate_of_odometry,
)
from taunav.ros.ros2.messages import flow_from_msg as _flow_from_msg
from taunav.ros.ros2.parameters import (
    START_ONLY,
    ImageTransport,
    Ros2Options,
    apply_options,
    changed_values,
    declare,
    option_specs,
    refuse_undeclared,
    ros_value,
)
from taunav.ros.ros2.runtime import MiddlewareUnavailableError, load_ros2

if TYPE_CHECKING:
    from collections.abc import Callable, Mapping, Sequence

    from taunav.ros.ros2.runtime import Ros2

__all__ = [
    "CombinedNode",
    "ControllerNode",
    "FlowNode",
    "TauNode",
    "combined_main",
    "controller_main",
    "flow_main",
    "tau_main",
]

_RELIABLE_DEPTH: Final = 10
#: Queue of the yaw-rate subscription: an IMU at 200 Hz sends 7 samples per frame at 30 Hz,
#: and every one counts in the frame's mean rate.
_YAW_RATE_DEPTH: Final = 50


def _now_s(node: Any) -> float:
    return float(node.get_clock().now().nanoseconds) * 1e-9


def _create_node(
    ros: Ros2,
    name: str,
    *,
    namespace: str,
    context: Any,
    cli_args: Sequence[str] | None,
    parameter_overrides: Mapping[str, Any] | None,
) -> Any:
    """An rclpy node with initial parameter values (tuples as lists, as rclpy takes them)."""
    parameter = ros.parameter.Parameter
    overrides = [
        parameter(key, value=list(value) if isinstance(value, tuple) else value)
        for key, value in (parameter_overrides or {}).items()
    ]
    return ros.rclpy.create_node(
        name, namespace=namespace, context=context,
        cli_args=None if cli_args is None else list(cli_args), parameter_overrides=overrides,
    )  # fmt: skip


class _Shell:
    """An rclpy node holding one core, its parameters and their validation.

    Args:
        ros: rclpy and the messages.
        core_name: Key of the core in NODE_PARAMETERS (and the default node name).
        make_core: Builds the core, given the function it logs problems through.
        name: Node name; None = ``core_name``.
        namespace: Node namespace.
        context: rclpy context; None = the default one.
        cli_args: Node-specific ROS arguments (``["--ros-args", "-r", "a:=b"]``).
        parameter_overrides: Initial parameter values (as ``-p`` would set them).

    Raises:
        ConfigError: If an initial parameter value is invalid (the node is destroyed).
    """

    def __init__(
        self,
        ros: Ros2,
        core_name: str,
        make_core: Callable[[Callable[[str], None]], Any],
        *,
        name: str | None,
        namespace: str,
        context: Any,
        cli_args: Sequence[str] | None,
        parameter_overrides: Mapping[str, Any] | None,
    ) -> None:
        self._ros = ros
        self._lock = threading.RLock()
        self.node: Any = _create_node(
            ros, name or core_name, namespace=namespace, context=context, cli_args=cli_args,
            parameter_overrides=parameter_overrides,
        )  # fmt: skip
        self._logger = self.node.get_logger()
        self._group = self.node.default_callback_group
        self._core = make_core(self._warn)
        self._core_specs = NODE_PARAMETERS[core_name]
        self._option_specs = option_specs(core_name)
        self._names = {s.name for s in (*self._core_specs, *self._option_specs)}
        try:
            declare(ros, self.node, self._core_specs)
            declare(ros, self.node, self._option_specs)
            refuse_undeclared(self.node, known=self._names)
            values = changed_values(ros, self.node, self._core_specs)
            if values:
                apply_parameters(self._core, values)
            self._options = apply_options(
                Ros2Options(), changed_values(ros, self.node, self._option_specs)
            )
        except (ConfigError, ros.rclpy.exceptions.InvalidParameterTypeException) as exc:
            self.node.destroy_node()
            msg = f"node {name or core_name}: {exc}"
            raise ConfigError(msg) from exc
        self.node.add_on_set_parameters_callback(self._on_set_parameters)

    @property
    def core(self) -> Any:
        """The middleware-neutral core (for tests and tools; callbacks use it under a lock)."""
        return self._core

    @property
    def options(self) -> Ros2Options:
        """The adapter options in use."""
        return self._options

    def destroy(self) -> None:
        """Destroy the rclpy node (its publishers, subscriptions and timers)."""
        self.node.destroy_node()

    def _warn(self, text: str) -> None:
        self._logger.warning(text)

    def _guarded(self, what: str, callback: Callable[[Any], None]) -> Callable[[Any], None]:
        def run(msg: Any = None) -> None:
            try:
                with self._lock:
                    callback(msg)
            except TaunavError as exc:
                self._logger.warning(f"{what}: {exc}")
            except Exception as exc:  # noqa: BLE001  # a callback must never stop the executor
                self._logger.error(f"{what}: unexpected {type(exc).__name__}: {exc}")

        return run

    def _subscribe(
        self, msg_type: Any, topic: str, qos: Any, callback: Callable[[Any], None]
    ) -> Any:
        return self.node.create_subscription(
            msg_type, topic, self._guarded(topic, callback), qos, callback_group=self._group
        )

    def _subscribe_camera_info(self) -> None:
        """CameraInfo on the camera-info topic, handed to the core's ``on_camera_info``.

        Read while ``ros.use_camera_info`` is true (the tau, controller and combined nodes).
        """

        def on_camera_info(msg: Any) -> None:
            if self._options.use_camera_info:
                self._core.on_camera_info(height=msg.height, width=msg.width, k=msg.k, d=msg.d)

        sensor = self._ros.qos.qos_profile_sensor_data
        self._subscribe(self._ros.CameraInfo, TOPICS["camera_info"], sensor, on_camera_info)

    def _subscribe_images(self, callback: Callable[[Any], None]) -> None:
        """Images on the image topic, raw or compressed as ``ros.image_transport`` says."""
        sensor = self._ros.qos.qos_profile_sensor_data
        if self._options.image_transport is ImageTransport.COMPRESSED:
            self._subscribe(
                self._ros.CompressedImage, f"{TOPICS['image']}/compressed", sensor,
                lambda msg: callback(compressed_from_msg(msg)),
            )  # fmt: skip
        else:
            self._subscribe(
                self._ros.Image, TOPICS["image"], sensor, lambda msg: callback(image_from_msg(msg))
            )

    def _on_set_parameters(self, parameters: list[Any]) -> Any:
        result = self._ros.SetParametersResult
        core_names = {s.name for s in self._core_specs}
        core_values = {p.name: ros_value(p.value) for p in parameters if p.name in core_names}
        option_values = {
            p.name: ros_value(p.value) for p in parameters if p.name in self._names - core_names
        }
        try:
            with self._lock:
                options = apply_options(self._options, option_values)
                for name in START_ONLY:
                    if getattr(options, name) != getattr(self._options, name):
                        msg = f"ros.{name}: read at start; restart the node to change it"
                        raise ConfigError(msg)
                if core_values:
                    apply_parameters(self._core, core_values)
                previous, self._options = self._options, options
                if options != previous:
                    self._options_changed(previous)
                self._parameters_changed()
        except ConfigError as exc:
            self._logger.warning(f"parameter change refused: {exc}")
            return result(successful=False, reason=str(exc))
        changed = {**core_values, **option_values}
        if changed:
            listed = ", ".join(f"{k}={v!r}" for k, v in changed.items())
            self._logger.info(f"parameters set: {listed}")
        return result(successful=True)

    def _options_changed(self, previous: Ros2Options) -> None:
        """React to new adapter options (e.g. a new timer rate); the default: nothing."""

    def _parameters_changed(self) -> None:
        """React to any accepted parameter change; the default: nothing."""


class _YawRateSubscription:
    """The yaw-rate subscription of a tau-computing node (TauNode, CombinedNode).

    Subscribed while the core's ``perception.derotation`` is imu, to the source of
    ``ros.yaw_rate_source``; every sample goes to the core's ``on_yaw_rate``.
    """

    def __init__(self, shell: _Shell) -> None:
        self._shell = shell
        self._subscription: Any = None

    def sync(self) -> None:
        """Subscribe or unsubscribe as ``perception.derotation`` now says."""
        shell = self._shell
        wanted = shell.core.run_config.perception.derotation is Derotation.IMU
        if wanted == (self._subscription is not None):
            return
        node = shell.node
        if not wanted:
            node.destroy_subscription(self._subscription)
            self._subscription = None
            node.get_logger().info("perception.derotation=none: yaw-rate topic unsubscribed")
            return
        ros = shell._ros  # the shell's own handle
        if shell.options.yaw_rate_source is YawRateSource.IMU:
            kind, name, topic, read = ros.Imu, "sensor_msgs/Imu", TOPICS["imu"], yaw_rate_of_imu
        else:
            kind, name, topic = ros.Odometry, "nav_msgs/Odometry", TOPICS["odom"]
            read = yaw_rate_of_odometry
        qos = ros.qos.QoSProfile(
            depth=_YAW_RATE_DEPTH, reliability=ros.qos.ReliabilityPolicy.BEST_EFFORT
        )  # best effort takes reliable publishers too
        self._subscription = shell._subscribe(
            kind, topic, qos, lambda msg: shell.core.on_yaw_rate(*read(msg))
        )
        resolved = self._subscription.topic_name
        shell.core.yaw_rate_source = f"{resolved} ({name})"
        node.get_logger().info(f"perception.derotation=imu: yaw rate from {name} on {resolved}")


class _TickShell(_Shell):
    """A shell that commands the robot: cmd_vel out, and a safety timer at ``ros.tick_hz``.

    The timer calls the core's ``on_tick`` with the node's clock and publishes the stops it
    returns.
    """

    def _start_commanding(self) -> None:
        kind = self._ros.TwistStamped if self._options.cmd_vel_stamped else self._ros.Twist
        self._cmd = self.node.create_publisher(kind, TOPICS["cmd_vel"], _RELIABLE_DEPTH)
        self._timer = self.node.create_timer(
            1.0 / self._options.tick_hz, self._guarded_tick, callback_group=self._group
        )

    def _publish(self, twist: TwistData) -> None:
        if self._options.cmd_vel_stamped:
            # Stamped on the node's clock: velocity controllers drop commands that look old.
            stamped = twist_stamped_to_msg(self._ros, twist, stamp_s=_now_s(self.node))
            self._cmd.publish(stamped)
        else:
            self._cmd.publish(twist_to_msg(self._ros, twist))

    def _guarded_tick(self) -> None:
        self._guarded("safety timer", lambda _: self._tick())(None)

    def _tick(self) -> None:
        twist = self._core.on_tick(_now_s(self.node))
        if twist is not None:
            self._publish(twist)

    def _options_changed(self, previous: Ros2Options) -> None:
        if self._options.tick_hz != previous.tick_hz:
            self.node.destroy_timer(self._timer)
            self._timer = self.node.create_timer(
                1.0 / self._options.tick_hz, self._guarded_tick, callback_group=self._group
            )


class FlowNode(_Shell):
    """The Optical Flow node: images -> OpticalFlow (module docstring).

    Args:
        ros: rclpy and the messages (:func:`~taunav.ros.ros2.runtime.load_ros2`).
        name: Node name.
        namespace: Node namespace.
        context: rclpy context; None = the default.
        cli_args: Node-specific ROS arguments.
        parameter_overrides: Initial parameter values by name.

    Raises:
        ConfigError: If an initial parameter value is invalid.
    """

    def __init__(
        self,
        ros: Ros2,
        *,
        name: str = "optical_flow",
        namespace: str = "",
        context: Any = None,
        cli_args: Sequence[str] | None = None,
        parameter_overrides: Mapping[str, Any] | None = None,
    ) -> None:
        super().__init__(
            ros, "optical_flow", lambda log: OpticalFlowCore(log=log), name=name,
            namespace=namespace, context=context, cli_args=cli_args,
            parameter_overrides=parameter_overrides,
        )  # fmt: skip
        self._flow = self.node.create_publisher(ros.OpticalFlow, TOPICS["flow"], _RELIABLE_DEPTH)
        self._subscribe_images(self._on_image)

    def _on_image(self, data: Any) -> None:
        flow = self._core.on_image(data)
        if flow is not None:
            self._flow.publish(flow_to_msg(self._ros, flow))


class TauNode(_Shell):
    """The Tau Computation node: OpticalFlow (+ CameraInfo) -> per-frame TauValues.

    Args:
        ros: rclpy and the messages.
        name: Node name.
        namespace: Node namespace.
        context: rclpy context; None = the default.
        cli_args: Node-specific ROS arguments.
        parameter_overrides: Initial parameter values by name.

    Raises:
        ConfigError: If an initial parameter value is invalid.
    """

    def __init__(
        self,
        ros: Ros2,
        *,
        name: str = "tau_computation",
        namespace: str = "",
        context: Any = None,
        cli_args: Sequence[str] | None = None,
        parameter_overrides: Mapping[str, Any] | None = None,
    ) -> None:
        super().__init__(
            ros, "tau_computation", lambda log: TauCore(log=log), name=name,
            namespace=namespace, context=context, cli_args=cli_args,
            parameter_overrides=parameter_overrides,
        )  # fmt: skip
        self._taus = self.node.create_publisher(ros.TauValues, TOPICS["taus"], _RELIABLE_DEPTH)
        # Before the flow: the executor serves a node's subscriptions in creation order, so a
        # sample that came with a frame is taken first.
        self._yaw_rate = _YawRateSubscription(self)
        self._yaw_rate.sync()
        self._subscribe(ros.OpticalFlow, TOPICS["flow"], _RELIABLE_DEPTH, self._on_flow)
        self._subscribe_camera_info()

    def _parameters_changed(self) -> None:
        self._yaw_rate.sync()

    def _on_flow(self, msg: Any) -> None:
        taus = self._core.on_flow(_flow_from_msg(msg))
        if taus is not None:
            self._taus.publish(taus_to_msg(self._ros, taus))


class ControllerNode(_TickShell):
    """The Controller node: per-frame TauValues -> Twist, with a safety timer.

    Args:
        ros: rclpy and the messages.
        name: Node name.
        namespace: Node namespace.
        context: rclpy context; None = the default.
        cli_args: Node-specific ROS arguments.
        parameter_overrides: Initial parameter values by name.

    Raises:
        ConfigError: If an initial parameter value is invalid.
    """

    def __init__(
        self,
        ros: Ros2,
        *,
        name: str = "controller",
        namespace: str = "",
        context: Any = None,
        cli_args: Sequence[str] | None = None,
        parameter_overrides: Mapping[str, Any] | None = None,
    ) -> None:
        super().__init__(
            ros, "controller", lambda log: ControllerCore(log=log), name=name,
            namespace=namespace, context=context, cli_args=cli_args,
            parameter_overrides=parameter_overrides,
        )  # fmt: skip
        self._start_commanding()
        self._subscribe(ros.TauValues, TOPICS["taus"], _RELIABLE_DEPTH, self._on_taus)
        self._subscribe_camera_info()

    def _on_taus(self, msg: Any) -> None:
        self._publish(self._core.on_taus(taus_from_msg(msg)))


class CombinedNode(_TickShell):
    """Image in, Twist out, in one process; optionally flow, taus and a debug image out.

    Args:
        ros: rclpy and the messages.
        name: Node name.
        namespace: Node namespace.
        context: rclpy context; None = the default.
        cli_args: Node-specific ROS arguments.
        parameter_overrides: Initial parameter values by name.

    Raises:
        ConfigError: If an initial parameter value is invalid.
    """

    def __init__(
        self,
        ros: Ros2,
        *,
        name: str = "combined",
        namespace: str = "",
        context: Any = None,
        cli_args: Sequence[str] | None = None,
        parameter_overrides: Mapping[str, Any] | None = None,
    ) -> None:
        super().__init__(
            ros, "combined", lambda log: CombinedCore(log=log), name=name,
            namespace=namespace, context=context, cli_args=cli_args,
            parameter_overrides=parameter_overrides,
        )  # fmt: skip
        sensor = ros.qos.qos_profile_sensor_data
        self._start_commanding()
        self._flow = self.node.create_publisher(ros.OpticalFlow, TOPICS["flow"], _RELIABLE_DEPTH)
        self._taus = self.node.create_publisher(ros.TauValues, TOPICS["taus"], _RELIABLE_DEPTH)
        self._debug = self.node.create_publisher(ros.Image, TOPICS["debug_image"], sensor)
        self._yaw_rate = _YawRateSubscription(self)  # before the images (see TauNode)
        self._yaw_rate.sync()
        self._subscribe_images(self._on_image)
        self._subscribe_camera_info()

    def _parameters_changed(self) -> None:
        self._yaw_rate.sync()

    def _on_image(self, data: Any) -> None:
        out = self._core.on_image(data)
        self._publish(out.twist)
        options = self._options
        if options.publish_flow and out.flow is not None:
            self._flow.publish(flow_to_msg(self._ros, out.flow))
        if options.publish_taus and out.taus is not None:
            self._taus.publish(taus_to_msg(self._ros, out.taus))
        if options.publish_debug_image and out.flow is not None:
            self._debug.publish(image_to_msg(self._ros, self._core.debug_image()))


# -- console entry points ------------------------------------------------------------------


def _main(program: str, factory: Callable[..., Any], argv: Sequence[str] | None) -> int:
    args = list(sys.argv if argv is None else argv)
    try:
        ros = load_ros2()
    except MiddlewareUnavailableError as exc:
        sys.stderr.write(f"{program}: {exc}\n")
        return 2
    rclpy = ros.rclpy
    context = rclpy.context.Context()
    try:
        extra = rclpy.utilities.remove_ros_args(args)[1:]
        if not extra:
            rclpy.init(args=args, context=context)
    except Exception as exc:  # noqa: BLE001  # rclpy's argument errors have no common base
        text = " ".join(str(exc).split())
        sys.stderr.write(f"{program}: bad ROS arguments: {text}\n")
        return 2
    if extra:
        sys.stderr.write(
            f"{program}: unexpected argument(s) {' '.join(extra)}; ROS arguments follow "
            "--ros-args (e.g. --ros-args -p spa.alpha_s:=0.3 -r /front/image_raw:=/cam)\n"
        )
        return 2
    try:
        shell = factory(ros, context=context)
    except TaunavError as exc:
        text = " ".join(str(exc).split())
        sys.stderr.write(f"{program}: {text}\n")
        context.try_shutdown()
        return 2
    executor = ros.executors.SingleThreadedExecutor(context=context)
    executor.add_node(shell.node)
    try:
        executor.spin()
    except (KeyboardInterrupt, ros.executors.ExternalShutdownException):
        pass
    finally:
        executor.shutdown()
        shell.destroy()
        context.try_shutdown()
    return 0


def flow_main(argv: Sequence[str] | None = None) -> int:
    """``taunav-ros2-flow [--ros-args ...]``: run the Optical Flow node; the exit status."""
    return _main("taunav-ros2-flow", FlowNode, argv)


def tau_main(argv: Sequence[str] | None = None) -> int:
    """``taunav-ros2-tau [--ros-args ...]``: run the Tau Computation node."""
    return _main("taunav-ros2-tau", TauNode, argv)


def controller_main(argv: Sequence[str] | None = None) -> int:
    """``taunav-ros2-controller [--ros-args ...]``: run the Controller node."""
    return _main("taunav-ros2-controller", ControllerNode, argv)


def combined_main(argv: Sequence[str] | None = None) -> int:
    """``taunav-ros2-combined [--ros-args ...]``: run the combined image-to-command node."""
    return _main("taunav-ros2-combined", CombinedNode, argv)

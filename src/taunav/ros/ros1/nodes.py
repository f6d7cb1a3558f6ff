"""ROS 1 (rospy) nodes of taunav: flow, tau, controller, combined and sim.

The thesis's three nodes (ch. 4.2, 5; fig. 4.1), each a thin shell around a middleware-neutral
core of :mod:`taunav.ros.core`: it copies fields between rospy messages and the core's plain
dataclasses, reads the core's parameters from the private namespace, and publishes what the core
returns. Every decision (encodings, missing regions, the SPA cycle, lost perception) is the
core's, shared with the ROS 2 adapter.

- ``flow`` (rospy name ``taunav_flow``): /front/image_raw (sensor_msgs/Image) ->
  /optical_flow (taunav_msgs/OpticalFlow).
- ``tau`` (``taunav_tau``): /optical_flow and /front/camera_info -> /tau_values
  (taunav_msgs/TauValues, per frame, -1 = missing).
- ``controller`` (``taunav_controller``): /tau_values -> /jackal_velocity_controller/cmd_vel
  (geometry_msgs/Twist); a timer stops the robot when perception is lost.
- ``combined`` (``taunav_combined``): /front/image_raw and camera_info -> cmd_vel in one
  process; /optical_flow, /tau_values and /taunav/debug_image (annotated bgr8) while subscribed.
- ``sim`` (``taunav_sim``): taunav's simulator as a robot: cmd_vel -> front/image_raw,
  front/camera_info, /clock, odom (nav_msgs/Odometry) and taunav/sim/episode (std_msgs/String,
  JSON, latched). It lives in :mod:`taunav.ros.ros1.sim_node`, imported only when ``main``
  starts it: this module (the robot side) imports nothing of the simulator.

Topics are remapped the rospy way (``/front/image_raw:=/camera/image``). Parameters are private
and named after the configuration keys with ``/`` for ``.`` (``~spa/alpha_s``, set on the command
line as ``_spa/alpha_s:=0.4``); every node writes the values it uses back to the parameter
server, so ``rosparam get /taunav_controller`` shows the full configuration. A bad value stops
the node at start-up with one log line naming the parameter and what was expected (ROS 1 has no
parameter callbacks; restart the node to change a value).

Bad messages (unknown encodings, step/size mismatch, stamps out of order) are logged with one
warning per kind every few seconds and dropped; the node keeps running, and the controller
commands zero speed while no valid perception arrives (its timer calls ``on_tick``).

Run a node with ``taunav-ros1-flow`` (and ``-tau``, ``-controller``, ``-combined``, ``-sim``) or
``python -m taunav.ros.ros1.nodes flow [ROS arguments]``. rospy is imported when a node starts,
so ``import taunav`` never needs it. The adapter options (``~image_transport``, ``~tick_hz``)
and the simulator's are declared once for both adapters, in :mod:`taunav.ros.options`.
"""

from __future__ import annotations

import enum
import importlib
import re
import sys
import threading
import time
from dataclasses import dataclass
from types import MappingProxyType
from typing import TYPE_CHECKING, Any, Final

import numpy as np
import yaml

from taunav.errors import ConfigError, InputError, TaunavError, did_you_mean
from taunav.ros.core import (
    NODE_PARAMETERS,
    TOPICS,
    CombinedCore,
    CompressedImageData,
    ControllerCore,
    ImageData,
    OpticalFlowCore,
    OpticalFlowData,
    TauCore,
    TauValuesData,
    TwistData,
    apply_parameters,
    join_stamp,
    parameter_values,
    split_stamp,
)
from taunav.ros.options import (
    ADAPTER_OPTIONS,
    NODE_OPTIONS,
    SIM_OPTIONS,
    AdapterOptions,
    ImageTransport,
    Middleware,
    apply_options,
    refusal,
    sim_config_specs,
)
from taunav.ros.ros1.msgs import load_messages

if TYPE_CHECKING:
    from collections.abc import Callable, Collection, Mapping, Sequence

__all__ = [
    "NODE_NAMES",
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


class Node(enum.Enum):
    """The ROS 1 nodes of taunav."""

    FLOW = "flow"
    TAU = "tau"
    CONTROLLER = "controller"
    COMBINED = "combined"
    SIM = "sim"


#: rospy node name of each node; its private parameters live under ``/<name>/``.
NODE_NAMES: Final = MappingProxyType(
    {
        Node.FLOW: "taunav_flow",
        Node.TAU: "taunav_tau",
        Node.CONTROLLER: "taunav_controller",
        Node.COMBINED: "taunav_combined",
        Node.SIM: "taunav_sim",
    }
)

# Node -> its core's name (the key of NODE_PARAMETERS).
_CORE_NAMES: Final = MappingProxyType(
    {
        Node.FLOW: "optical_flow",
        Node.TAU: "tau_computation",
        Node.CONTROLLER: "controller",
        Node.COMBINED: "combined",
    }
)


def _options_table(node: Node) -> dict[str, tuple[Any, str]]:
    """The adapter options of a node (taunav.ros.options): name -> (default, description)."""
    names = NODE_OPTIONS[Middleware.ROS1][_CORE_NAMES[node]]
    return {n: (ADAPTER_OPTIONS[n].default, ADAPTER_OPTIONS[n].description) for n in names}


_WARN_PERIOD_S: Final = 5.0
_IMAGE_BUFFER_BYTES: Final = 1 << 24  # rospy's 64 KiB default splits a 752x480 frame: latency
_SENSOR_QUEUE: Final = 1  # only the newest frame matters; older ones would add latency
_DATA_QUEUE: Final = 10


def _topic(key: str) -> str:
    """A default topic of :data:`taunav.ros.core.TOPICS`, relative to the node's namespace.

    ``/front/image_raw`` becomes ``front/image_raw``: the same topic in the root namespace, and
    the robot's own under ``__ns:=/robot1`` or a launch file's ``<group ns>``.
    """
    return TOPICS[key].lstrip("/")


def param_name(key: str) -> str:
    """The private ROS 1 parameter of a dotted key: ``spa.alpha_s`` -> ``~spa/alpha_s``."""
    return "~" + key.replace(".", "/")


def param_value(value: object) -> Any:
    """A configuration value as an XML-RPC parameter value (Enum -> value, tuple -> list).

    Returns None for a value the parameter server cannot hold (None itself).
    """
    if isinstance(value, enum.Enum):
        return param_value(value.value)
    if isinstance(value, (tuple, list)):
        return [param_value(v) for v in value]
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    return str(value)


@dataclass(frozen=True)
class _Api:
    """rospy and the message classes a node uses (all untyped, from the system Python)."""

    rospy: Any
    image: Any
    compressed_image: Any
    camera_info: Any
    twist: Any
    optical_flow: Any
    tau_values: Any


def _load_api() -> _Api:
    """Import rospy and every message class; InputError with a clear reason if absent."""
    try:
        rospy = importlib.import_module("rospy")
        numpy_msg = importlib.import_module("rospy.numpy_msg").numpy_msg
        sensor = importlib.import_module("sensor_msgs.msg")
        geometry = importlib.import_module("geometry_msgs.msg")
    except ImportError as exc:
        msg = (
            f"ROS 1 is not available in this Python ({exc}); run scripts/setup_ros1.sh and use "
            ".venv-ros1 (or source a ROS 1 installation)"
        )
        raise InputError(msg) from exc
    messages = load_messages()
    flow_class = messages.optical_flow
    if messages.python_path is not None:
        # Ours are generated with numpy 2's tobytes(); a catkin build's genpy may still call
        # tostring(), so its classes keep the (slower) plain serialisation.
        flow_class = numpy_msg(flow_class)
    return _Api(
        rospy=rospy,
        image=sensor.Image,
        compressed_image=sensor.CompressedImage,
        camera_info=sensor.CameraInfo,
        twist=geometry.Twist,
        optical_flow=flow_class,
        tau_values=messages.tau_values,
    )


# -- message conversion: field copies between rospy messages and the core's dataclasses -------


def _stamp_s(header: Any) -> float:
    return join_stamp(header.stamp.secs, header.stamp.nsecs)


def _set_header(api: _Api, header: Any, *, stamp_s: float, frame_id: str) -> None:
    secs, nsecs = split_stamp(stamp_s)
    header.stamp = api.rospy.Time(secs, nsecs)
    header.frame_id = frame_id


def image_from_ros(msg: Any) -> ImageData:
    """A sensor_msgs/Image as :class:`~taunav.ros.core.ImageData` (fields copied, unchecked)."""
    return ImageData(
        stamp_s=_stamp_s(msg.header),
        height=msg.height,
        width=msg.width,
        encoding=msg.encoding,
        step=msg.step,
        data=msg.data,
        frame_id=msg.header.frame_id,
        is_bigendian=bool(msg.is_bigendian),
    )


def compressed_from_ros(msg: Any) -> CompressedImageData:
    """A sensor_msgs/CompressedImage as :class:`~taunav.ros.core.CompressedImageData`."""
    return CompressedImageData(
        stamp_s=_stamp_s(msg.header), format=msg.format, data=msg.data,
        frame_id=msg.header.frame_id,
    )  # fmt: skip


def _image_to_ros(api: _Api, data: ImageData) -> Any:
    msg = api.image()
    _set_header(api, msg.header, stamp_s=data.stamp_s, frame_id=data.frame_id)
    msg.height, msg.width, msg.step = data.height, data.width, data.step
    msg.encoding = data.encoding
    msg.is_bigendian = int(data.is_bigendian)
    msg.data = data.data
    return msg


def flow_from_ros(msg: Any) -> OpticalFlowData:
    """A taunav_msgs/OpticalFlow as :class:`~taunav.ros.core.OpticalFlowData`."""
    return OpticalFlowData(
        stamp_s=_stamp_s(msg.header), frame_id=msg.header.frame_id, height=msg.height,
        width=msg.width, dt=msg.dt, x=msg.x, y=msg.y, vx=msg.vx, vy=msg.vy,
    )  # fmt: skip


def _flow_to_ros(api: _Api, data: OpticalFlowData) -> Any:
    msg = api.optical_flow()
    _set_header(api, msg.header, stamp_s=data.stamp_s, frame_id=data.frame_id)
    msg.height, msg.width, msg.dt = data.height, data.width, data.dt
    # A numpy_msg class writes each float32 array with one tobytes(); a plain one packs it.
    msg.x, msg.y = np.asarray(data.x, np.float32), np.asarray(data.y, np.float32)
    msg.vx, msg.vy = np.asarray(data.vx, np.float32), np.asarray(data.vy, np.float32)
    return msg


def taus_from_ros(msg: Any) -> TauValuesData:
    """A taunav_msgs/TauValues as :class:`~taunav.ros.core.TauValuesData` (-1 = missing)."""
    return TauValuesData(
        stamp_s=_stamp_s(msg.header), frame_id=msg.header.frame_id, height=msg.height,
        width=msg.width, tau_fl=msg.tau_fl, tau_fr=msg.tau_fr, tau_l=msg.tau_l,
        tau_r=msg.tau_r, tau_c=msg.tau_c, dt=msg.dt, regions=tuple(msg.regions),
        counts=tuple(msg.counts), samples=msg.samples,
    )  # fmt: skip


def _taus_to_ros(api: _Api, data: TauValuesData) -> Any:
    msg = api.tau_values()
    _set_header(api, msg.header, stamp_s=data.stamp_s, frame_id=data.frame_id)
    msg.height, msg.width = data.height, data.width
    msg.tau_fl, msg.tau_fr, msg.tau_l = data.tau_fl, data.tau_fr, data.tau_l
    msg.tau_r, msg.tau_c = data.tau_r, data.tau_c
    msg.dt, msg.regions, msg.counts = data.dt, list(data.regions), list(data.counts)
    msg.samples = np.asarray(data.samples, np.float32)  # numpy_msg: one tobytes()
    return msg


def _twist_to_ros(api: _Api, data: TwistData) -> Any:
    msg = api.twist()
    msg.linear.x = data.linear_x
    msg.angular.z = data.angular_z
    return msg


# -- node plumbing -------------------------------------------------------------------------


_NUMBERS = re.compile(r"-?\d+(\.\d+)?(e-?\d+)?")


class _Warner:
    """Log warnings at most once per kind every few seconds (kind: the text without numbers).

    rospy.logwarn_throttle keys on the calling line, which is one line for every warning a core
    reports; keying on the text keeps unrelated problems visible.
    """

    def __init__(self, rospy: Any, *, period_s: float = _WARN_PERIOD_S) -> None:
        self._rospy = rospy
        self._period_s = period_s
        self._last: dict[str, float] = {}
        self._suppressed: dict[str, int] = {}
        self._lock = threading.Lock()

    def __call__(self, line: str) -> None:
        kind = _NUMBERS.sub("#", line)
        now = time.monotonic()  # wall clock: simulated time may stand still
        with self._lock:
            last = self._last.get(kind)
            if last is not None and now - last < self._period_s:
                self._suppressed[kind] = self._suppressed.get(kind, 0) + 1
                return
            self._last[kind] = now
            count = self._suppressed.pop(kind, 0)
        more = f" ({count} more like it in the last {self._period_s:g} s)" if count else ""
        self._rospy.logwarn(line + more)


class _Parameters:
    """The private parameters of a node, checked against the names it knows.

    Args:
        rospy: The rospy module (after init_node).
        options: The adapter's own options: name -> (default, description).
        keys: The dotted configuration keys of the node's core (or of the sim's RunConfig).

    Raises:
        ConfigError: For a private parameter the node does not know (with a "did you mean").
    """

    def __init__(
        self, rospy: Any, *, options: Mapping[str, tuple[Any, str]], keys: Collection[str]
    ) -> None:
        self._rospy = rospy
        tree = rospy.get_param("~", {})
        given = _flatten(tree) if isinstance(tree, dict) else {}
        known = sorted({*options, *keys})
        for key in sorted(given):
            if key not in known:
                hint = did_you_mean(param_name(key), [param_name(k) for k in known])
                msg = f"unknown parameter {param_name(key)}{hint}"
                raise ConfigError(msg)
        self.options = {key: given.get(key, default) for key, (default, _) in options.items()}
        self.config = {key: value for key, value in given.items() if key in keys}

    def publish(self, values: Mapping[str, Any]) -> None:
        """Write values in use to the private namespace, so ``rosparam get`` shows them."""
        for key, value in values.items():
            wire = param_value(value)
            if wire is not None:
                self._rospy.set_param(param_name(key), wire)


def _core_parameters(rospy: Any, node: Node) -> tuple[_Parameters, AdapterOptions]:
    """The node's private parameters, and its adapter options validated.

    Raises:
        ConfigError: For an unknown parameter or an option value refused (naming it).
    """
    keys = {spec.name for spec in NODE_PARAMETERS[_CORE_NAMES[node]]}
    params = _Parameters(rospy, options=_options_table(node), keys=keys)
    return params, apply_options(AdapterOptions(), params.options, spell=param_name)


def _configured_core(params: _Parameters, core: Any) -> Any:
    """``core`` with the node's private parameters applied, and the values in use published.

    Raises:
        ConfigError: Naming the parameter (as ``~spa/alpha_s``), its value and the reason.
    """
    try:
        configured = apply_parameters(core, params.config)
    except ConfigError as exc:
        text = refusal(lambda v: apply_parameters(core, v), params.config, exc, spell=param_name)
        raise ConfigError(text) from None
    params.publish(params.options)
    params.publish(parameter_values(configured))
    return configured


class _ImageInput:
    """Subscribes to the image topic, raw or compressed, and hands over core messages."""

    def __init__(
        self,
        api: _Api,
        transport: ImageTransport,
        callback: Callable[[ImageData | CompressedImageData], None],
        warn: Callable[[str], None],
    ) -> None:
        self._callback = callback
        self._warn = warn
        rospy = api.rospy
        if transport is ImageTransport.COMPRESSED:
            topic = rospy.resolve_name(_topic("image")) + "/compressed"
            self.subscriber = rospy.Subscriber(
                topic, api.compressed_image, self._on_compressed,
                queue_size=_SENSOR_QUEUE, buff_size=_IMAGE_BUFFER_BYTES,
            )  # fmt: skip
        else:
            self.subscriber = rospy.Subscriber(
                _topic("image"), api.image, self._on_raw,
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
    """Subscribes to camera_info and hands its size, K and D to ``apply``.

    ``apply`` is the core's ``on_camera_info``, which ignores repeats and logs an uncalibrated
    camera.
    """

    def __init__(self, api: _Api, apply: Callable[..., bool], warn: Callable[[str], None]) -> None:
        self._apply = apply
        self._warn = warn
        self.subscriber = api.rospy.Subscriber(
            _topic("camera_info"), api.camera_info, self._on_info, queue_size=1
        )

    def _on_info(self, msg: Any) -> None:
        try:
            height, width, k, d = int(msg.height), int(msg.width), list(msg.K), list(msg.D)
        except (AttributeError, TypeError, ValueError) as exc:
            self._warn(f"camera_info ignored: cannot read the message ({exc})")
            return
        self._apply(height=height, width=width, k=k, d=d)


class _ModeLog:
    """Logs the controller's mode when it changes."""

    def __init__(self, rospy: Any) -> None:
        self._rospy = rospy
        self._mode: str | None = None

    def update(self, mode: str) -> None:
        if mode != self._mode:
            self._rospy.loginfo(f"mode: {self._mode or 'start'} -> {mode}")
            self._mode = mode


# -- the nodes -----------------------------------------------------------------------------


class FlowNode:
    """Optical Flow node: image -> OpticalFlow (thesis 5.1)."""

    def __init__(self, api: _Api) -> None:
        rospy = api.rospy
        self._api = api
        self._warn = _Warner(rospy)
        params, options = _core_parameters(rospy, Node.FLOW)
        transport = options.image_transport
        self._core = _configured_core(params, OpticalFlowCore(log=self._warn))
        self._lock = threading.Lock()
        self._publisher = rospy.Publisher(_topic("flow"), api.optical_flow, queue_size=_DATA_QUEUE)
        self._input = _ImageInput(api, transport, self._on_image, self._warn)

    def _on_image(self, data: ImageData | CompressedImageData) -> None:
        with self._lock:
            flow = self._core.on_image(data)
        if flow is not None:
            self._publisher.publish(_flow_to_ros(self._api, flow))


class TauNode:
    """Tau Computation node: OpticalFlow (+ CameraInfo) -> TauValues (thesis 5.2)."""

    def __init__(self, api: _Api) -> None:
        rospy = api.rospy
        self._api = api
        self._warn = _Warner(rospy)
        params, _ = _core_parameters(rospy, Node.TAU)
        self._core = _configured_core(params, TauCore(log=self._warn))
        self._lock = threading.Lock()
        self._publisher = rospy.Publisher(_topic("taus"), api.tau_values, queue_size=_DATA_QUEUE)
        self._info = _IntrinsicsInput(api, self._camera_info, self._warn)
        self._subscriber = rospy.Subscriber(
            _topic("flow"), api.optical_flow, self._on_flow, queue_size=_DATA_QUEUE
        )

    def _camera_info(self, *, height: int, width: int, k: list[float], d: list[float]) -> bool:
        with self._lock:
            return bool(self._core.on_camera_info(height=height, width=width, k=k, d=d))

    def _on_flow(self, msg: Any) -> None:
        try:
            data = flow_from_ros(msg)
        except (TaunavError, AttributeError, TypeError, ValueError) as exc:
            self._warn(f"optical flow dropped: cannot read the message ({exc})")
            return
        with self._lock:
            taus = self._core.on_flow(data)
        if taus is not None:
            self._publisher.publish(_taus_to_ros(self._api, taus))


class ControllerNode:
    """Controller node: TauValues -> cmd_vel, stopping when perception is lost (thesis 3.2)."""

    def __init__(self, api: _Api) -> None:
        rospy = api.rospy
        self._api = api
        self._warn = _Warner(rospy)
        params, options = _core_parameters(rospy, Node.CONTROLLER)
        tick_hz = options.tick_hz
        self._core = _configured_core(params, ControllerCore(log=self._warn))
        self._lock = threading.Lock()
        self._modes = _ModeLog(rospy)
        self._publisher = rospy.Publisher(_topic("cmd_vel"), api.twist, queue_size=_DATA_QUEUE)
        self._subscriber = rospy.Subscriber(
            _topic("taus"), api.tau_values, self._on_taus, queue_size=_DATA_QUEUE
        )
        self._timer = rospy.Timer(rospy.Duration(1.0 / tick_hz), self._on_timer, reset=True)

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
        self._publisher.publish(_twist_to_ros(self._api, twist))

    def _on_timer(self, _event: Any) -> None:
        with self._lock:
            twist = self._core.on_tick(self._api.rospy.get_time())
        if twist is not None and not self._api.rospy.is_shutdown():
            self._publisher.publish(_twist_to_ros(self._api, twist))


class CombinedNode:
    """All three in one process: image -> cmd_vel with the least latency.

    Flow, taus and the annotated debug image are published only while someone subscribes.
    """

    def __init__(self, api: _Api) -> None:
        rospy = api.rospy
        self._api = api
        self._warn = _Warner(rospy)
        params, options = _core_parameters(rospy, Node.COMBINED)
        transport, tick_hz = options.image_transport, options.tick_hz
        self._core = _configured_core(params, CombinedCore(log=self._warn))
        self._lock = threading.Lock()
        self._modes = _ModeLog(rospy)
        self._cmd = rospy.Publisher(_topic("cmd_vel"), api.twist, queue_size=_DATA_QUEUE)
        self._flow = rospy.Publisher(_topic("flow"), api.optical_flow, queue_size=_DATA_QUEUE)
        self._taus = rospy.Publisher(_topic("taus"), api.tau_values, queue_size=_DATA_QUEUE)
        self._debug = rospy.Publisher(_topic("debug_image"), api.image, queue_size=1)
        self._info = _IntrinsicsInput(api, self._camera_info, self._warn)
        self._input = _ImageInput(api, transport, self._on_image, self._warn)
        self._timer = rospy.Timer(rospy.Duration(1.0 / tick_hz), self._on_timer, reset=True)

    def _camera_info(self, *, height: int, width: int, k: list[float], d: list[float]) -> bool:
        with self._lock:
            return bool(self._core.on_camera_info(height=height, width=width, k=k, d=d))

    def _on_image(self, data: ImageData | CompressedImageData) -> None:
        with self._lock:
            out = self._core.on_image(data)
        api = self._api
        self._cmd.publish(_twist_to_ros(api, out.twist))
        self._modes.update(str(out.mode))
        flow, taus = out.flow, out.taus
        if flow is not None and self._flow.get_num_connections() > 0:
            self._flow.publish(_flow_to_ros(api, flow))
        if taus is not None and self._taus.get_num_connections() > 0:
            self._taus.publish(_taus_to_ros(api, taus))
        if flow is not None and self._debug.get_num_connections() > 0:
            with self._lock:
                debug = self._core.debug_image()
            self._debug.publish(_image_to_ros(api, debug))

    def _on_timer(self, _event: Any) -> None:
        with self._lock:
            twist = self._core.on_tick(self._api.rospy.get_time())
        if twist is not None and not self._api.rospy.is_shutdown():
            self._cmd.publish(_twist_to_ros(self._api, twist))


def _flatten(tree: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    flat: dict[str, Any] = {}
    for key, value in tree.items():
        if isinstance(value, dict):
            flat.update(_flatten(value, f"{prefix}{key}."))
        else:
            flat[f"{prefix}{key}"] = value
    return flat


# -- defaults file -------------------------------------------------------------------------

_DEFAULTS_HEADER: Final = """\
# Private parameters of the taunav ROS 1 nodes, with their defaults (the launch file loads this;
# copy it, edit, and pass config:=your.yaml). Keys are taunav's configuration keys with "/" for
# "." (spa.alpha_s -> spa/alpha_s); a commented key is unset by default (the mode's default).
# Generated from the code: python -m taunav.ros.ros1.nodes --defaults (a test checks they agree).
"""


def _yaml_scalar(value: object) -> str:
    # A one-element flow list dumps any scalar or list the way YAML reads it back.
    return str(yaml.safe_dump([param_value(value)], default_flow_style=True, width=1000))[1:-2]


def _emit(lines: list[str], entries: Sequence[tuple[str, object, str]]) -> None:
    """Nested YAML (two-space indent under the node) with each description as a comment."""
    opened: list[str] = []
    for key, value, description in entries:
        *sections, leaf = key.split(".")
        common = 0
        while common < min(len(opened), len(sections)) and opened[common] == sections[common]:
            common += 1
        opened = opened[:common]
        for section in sections[common:]:
            lines.append(f"{'  ' * (len(opened) + 1)}{section}:")
            opened.append(section)
        indent = "  " * (len(sections) + 1)
        comment = f"  # {description}" if description else ""
        if value is None:
            lines.append(f"{indent}# {leaf}:{comment}")
        else:
            lines.append(f"{indent}{leaf}: {_yaml_scalar(value)}{comment}")


def defaults_yaml() -> str:
    """The text of ``ros1/taunav_ros1/config/defaults.yaml``: every node's private parameters.

    One top-level section per node (its rospy name), as ``rosparam load`` expects; inside, the
    node's options (:mod:`taunav.ros.options`) and its core's
    :data:`taunav.ros.core.NODE_PARAMETERS`, nested by key; for the simulator node, its
    options and the run-configuration keys it reads.
    """
    lines = [_DEFAULTS_HEADER.rstrip("\n")]
    for node in _CORE_NAMES:
        lines.append(f"{NODE_NAMES[node]}:")
        entries = [(k, v, d) for k, (v, d) in _options_table(node).items()]
        specs = NODE_PARAMETERS[_CORE_NAMES[node]]
        entries += [(spec.name, spec.default, spec.description) for spec in specs]
        _emit(lines, sorted(entries, key=lambda e: (e[0].count(".") > 0, e[0])))
    lines.append(f"{NODE_NAMES[Node.SIM]}:")
    sim = [(spec.name, spec.default, spec.description) for spec in SIM_OPTIONS.values()]
    config = sorted(sim_config_specs(), key=lambda spec: spec.name)
    sim += [(spec.name, spec.default, spec.description) for spec in config]
    _emit(lines, sim)
    return "\n".join(lines) + "\n"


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
    return _NODE_CLASSES[node]


def _fail(text: str) -> int:
    print(f"taunav ros1: error: {text}", file=sys.stderr)  # noqa: T201
    return 2


def main(argv: Sequence[str] | None = None) -> int:
    """Run one node until shutdown: ``main(["flow", "_spa/alpha_s:=0.4", ...])``.

    Args:
        argv: The node (flow, tau, controller, combined, sim) and ROS arguments (remappings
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
        api = _load_api()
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

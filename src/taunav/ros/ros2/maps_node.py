"""The ROS 2 maps node: OpticalFlow in, the keypoint map and the flow histogram out as images.

A thin shell around :class:`~taunav.ros.nodes.maps.MapsCore` (thesis 4.2's extra nodes):
taunav_msgs/OpticalFlow on ``/optical_flow`` (the Optical Flow node's, or the combined node's
with ``ros.publish_flow``) -> sensor_msgs/Image (rgb8) on ``/taunav/keypoint_map`` and
``/taunav/flow_histogram``, at most once per ``maps.period_s`` of the node's clock, and only
while something subscribes to one of them (drawing costs about half a second a pair).

Parameters: ``maps.*``, ``layout``, ``tau.*`` (:func:`~taunav.ros.nodes.maps.maps_specs`, the
table the ROS 1 node reads too), changeable at run time (validated all or none; a refused
change keeps the old values). ``taunav-ros2-maps --ros-args -p maps.period_s:=2.0``, or the
launch file's ``maps:=true``.
"""

from __future__ import annotations

import threading
from typing import TYPE_CHECKING, Any, Final

from taunav.errors import ConfigError, TaunavError
from taunav.ros.core import TOPICS
from taunav.ros.nodes.maps import TICK_PERIOD_S, MapsCore, maps_specs
from taunav.ros.options import refusal
from taunav.ros.ros2.messages import flow_from_msg, image_to_msg
from taunav.ros.ros2.nodes import _create_node, _main
from taunav.ros.ros2.parameters import (
    MAPS_NODE_NAME,
    changed_values,
    declare,
    refuse_undeclared,
    ros_value,
)

if TYPE_CHECKING:
    from collections.abc import Callable, Mapping, Sequence

    from taunav.ros.ros2.runtime import Ros2

__all__ = ["MAPS_NODE_NAME", "MapsNode", "maps_main"]

_DEPTH: Final = 10
_IMAGE_DEPTH: Final = 1  # only the newest map matters


class MapsNode:
    """The maps node (module docstring).

    Args:
        ros: rclpy and the messages (:func:`~taunav.ros.ros2.runtime.load_ros2`).
        name: Node name.
        namespace: Node namespace.
        context: rclpy context; None = the default.
        cli_args: Node-specific ROS arguments.
        parameter_overrides: Initial parameter values by name (``maps.period_s``, ...).

    Raises:
        ConfigError: If an initial parameter value is invalid (the node is destroyed).
    """

    def __init__(
        self,
        ros: Ros2,
        *,
        name: str = MAPS_NODE_NAME,
        namespace: str = "",
        context: Any = None,
        cli_args: Sequence[str] | None = None,
        parameter_overrides: Mapping[str, Any] | None = None,
    ) -> None:
        self._ros = ros
        self._lock = threading.RLock()
        self.node: Any = _create_node(
            ros, name, namespace=namespace, context=context, cli_args=cli_args,
            parameter_overrides=parameter_overrides,
        )  # fmt: skip
        self._logger = self.node.get_logger()
        self._core = MapsCore(log=self._logger.warning)
        specs = maps_specs()
        try:
            declare(ros, self.node, specs)
            refuse_undeclared(self.node, known=[s.name for s in specs])
            values = changed_values(ros, self.node, specs)
            try:
                self._core.apply(values)
            except ConfigError as exc:
                raise ConfigError(refusal(self._core.check, values, exc)) from None
        except (ConfigError, ros.rclpy.exceptions.InvalidParameterTypeException) as exc:
            self.node.destroy_node()
            msg = f"node {name}: {exc}"
            raise ConfigError(msg) from exc
        self.node.add_on_set_parameters_callback(self._on_set_parameters)
        group = self.node.default_callback_group
        self._keypoints = self.node.create_publisher(
            ros.Image, TOPICS["keypoint_map"], _IMAGE_DEPTH
        )
        self._histogram = self.node.create_publisher(
            ros.Image, TOPICS["flow_histogram"], _IMAGE_DEPTH
        )
        self._flow = self.node.create_subscription(
            ros.OpticalFlow, TOPICS["flow"], self._guarded("optical flow", self._on_flow),
            _DEPTH, callback_group=group,
        )  # fmt: skip
        self._timer = self.node.create_timer(
            TICK_PERIOD_S, self._guarded("maps timer", lambda _: self._tick()),
            callback_group=group,
        )  # fmt: skip

    @property
    def core(self) -> MapsCore:
        """The middleware-neutral core (for tests and tools)."""
        return self._core

    def destroy(self) -> None:
        """Destroy the rclpy node (its publishers, subscription and timer)."""
        self.node.destroy_node()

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

    def _on_flow(self, msg: Any) -> None:
        self._core.on_flow(flow_from_msg(msg))

    def _tick(self) -> None:
        watched = (
            self._keypoints.get_subscription_count() + self._histogram.get_subscription_count()
        )
        if not watched:
            return  # nobody looks: no drawing
        now_s = float(self.node.get_clock().now().nanoseconds) * 1e-9
        images = self._core.on_tick(now_s)
        if images is not None:
            self._keypoints.publish(image_to_msg(self._ros, images.keypoint_map))
            self._histogram.publish(image_to_msg(self._ros, images.flow_histogram))

    def _on_set_parameters(self, parameters: list[Any]) -> Any:
        result = self._ros.SetParametersResult
        known = {s.name for s in maps_specs()}
        values = {p.name: ros_value(p.value) for p in parameters if p.name in known}
        try:
            with self._lock:
                self._core.apply(values)
        except ConfigError as exc:
            text = refusal(self._core.check, values, exc)
            self._logger.warning(f"parameter change refused: {text}")
            return result(successful=False, reason=text)
        if values:
            listed = ", ".join(f"{k}={v!r}" for k, v in values.items())
            self._logger.info(f"parameters set: {listed}")
        return result(successful=True)


def maps_main(argv: Sequence[str] | None = None) -> int:
    """``taunav-ros2-maps [--ros-args -p maps.period_s:=2.0 ...]``: run the maps node."""
    return _main("taunav-ros2-maps", MapsNode, argv)

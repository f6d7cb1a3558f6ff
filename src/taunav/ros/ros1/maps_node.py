"""The ROS 1 maps node: OpticalFlow in, the keypoint map and the flow histogram out as images.

A thin shell around :class:`~taunav.ros.nodes.maps.MapsCore` (thesis 4.2's extra nodes), rospy
name ``taunav_maps``: taunav_msgs/OpticalFlow on ``optical_flow`` -> sensor_msgs/Image (rgb8)
on ``taunav/keypoint_map`` and ``taunav/flow_histogram``, at most once per ``~maps/period_s``
of the node's clock, and only while something subscribes to one of them. Private parameters
``~maps/*``, ``~layout``, ``~tau/*`` (the ROS 2 node's, :func:`~taunav.ros.nodes.maps.maps_specs`),
read at start. ``taunav-ros1-maps _maps/period_s:=2.0``, or the launch file's ``maps:=true``.
"""

from __future__ import annotations

import sys
import threading
from typing import Any, Final

from taunav.errors import ConfigError, TaunavError
from taunav.ros.nodes.maps import TICK_PERIOD_S, MapsCore, maps_specs
from taunav.ros.options import refusal
from taunav.ros.ros1.messages import flow_from_ros, image_to_ros
from taunav.ros.ros1.nodes import main
from taunav.ros.ros1.parameters import PrivateParameters, param_name
from taunav.ros.ros1.runtime import Api, Warner, topic

__all__ = ["MapsNode", "maps_main"]

_DATA_QUEUE: Final = 10


class MapsNode:
    """The maps node (module docstring).

    Raises:
        ConfigError: For an unknown private parameter or a value refused (naming it).
    """

    def __init__(self, api: Api) -> None:
        rospy = api.rospy
        self._api = api
        self._warn = Warner(rospy)
        names = {spec.name for spec in maps_specs()}
        params = PrivateParameters(rospy, options=(), keys=names)
        core = MapsCore(log=self._warn)
        try:
            core.apply(params.config)
        except ConfigError as exc:
            text = refusal(core.check, params.config, exc, spell=param_name)
            raise ConfigError(text) from None
        params.publish(core.parameter_values())
        self._core = core
        self._lock = threading.Lock()
        self._keypoints = rospy.Publisher(topic("keypoint_map"), api.image, queue_size=1)
        self._histogram = rospy.Publisher(topic("flow_histogram"), api.image, queue_size=1)
        self._subscriber = rospy.Subscriber(
            topic("flow"), api.optical_flow, self._on_flow, queue_size=_DATA_QUEUE
        )
        self._timer = rospy.Timer(rospy.Duration(TICK_PERIOD_S), self._on_timer)

    @property
    def core(self) -> MapsCore:
        """The middleware-neutral core."""
        return self._core

    def _on_flow(self, msg: Any) -> None:
        try:
            data = flow_from_ros(msg)
        except (TaunavError, AttributeError, TypeError, ValueError) as exc:
            self._warn(f"optical flow dropped: cannot read the message ({exc})")
            return
        with self._lock:
            self._core.on_flow(data)

    def _on_timer(self, _event: Any) -> None:
        rospy = self._api.rospy
        watched = self._keypoints.get_num_connections() + self._histogram.get_num_connections()
        if not watched or rospy.is_shutdown():
            return  # nobody looks: no drawing
        try:
            with self._lock:
                images = self._core.on_tick(float(rospy.get_time()))
        except TaunavError as exc:
            self._warn(f"maps not drawn: {exc}")
            return
        if images is not None:
            self._keypoints.publish(image_to_ros(self._api, images.keypoint_map))
            self._histogram.publish(image_to_ros(self._api, images.flow_histogram))


def maps_main() -> int:
    """Console entry point ``taunav-ros1-maps``."""
    return main(["maps", *sys.argv[1:]])

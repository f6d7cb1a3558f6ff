"""The default topics of the ROS nodes (DESIGN.md section 6)."""

from __future__ import annotations

from types import MappingProxyType
from typing import Final

__all__ = ["TOPICS"]


#: Default topics (DESIGN.md section 6; remappable in both adapters).
TOPICS: Final = MappingProxyType(
    {
        "image": "/front/image_raw",
        "camera_info": "/front/camera_info",
        "flow": "/optical_flow",
        "taus": "/tau_values",
        "cmd_vel": "/jackal_velocity_controller/cmd_vel",
        "debug_image": "/taunav/debug_image",
        # The maps node's images (thesis 4.2's keypoint-map and optical-flow-histogram nodes).
        "keypoint_map": "/taunav/keypoint_map",
        "flow_histogram": "/taunav/flow_histogram",
        # The yaw rate of perception.derotation = imu (ros.yaw_rate_source picks one).
        "imu": "/imu/data",
        "odom": "/odom",
    }
)

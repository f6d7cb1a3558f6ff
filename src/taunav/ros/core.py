"""The middleware-neutral ROS API: node cores, wire conversions, intrinsics and parameters.

Everything the ROS 1 (rospy) and ROS 2 (rclpy) adapters call is importable from here; the code
lives in :mod:`taunav.ros.convert` (messages <-> taunav values), :mod:`taunav.perception.intrinsics`
(CameraInfo / calibration YAML), :mod:`taunav.ros.params` (node parameters) and
:mod:`taunav.ros.nodes` (the node cores).

Example:
    >>> core = CombinedCore(log=print)  # doctest: +SKIP
    >>> out = core.on_image(ImageData(stamp_s, h, w, "mono8", w, data))  # doctest: +SKIP
    >>> publish_twist(out.twist.linear_x, out.twist.angular_z)  # doctest: +SKIP
"""

from __future__ import annotations

from taunav.perception.intrinsics import (
    CameraIntrinsics,
    intrinsics_from_camera_info,
    load_intrinsics_yaml,
    undistort_flow,
)
from taunav.ros.convert import (
    SUPPORTED_ENCODINGS,
    CompressedImageData,
    ImageData,
    OpticalFlowData,
    TauValuesData,
    TwistData,
    array_to_image,
    command_to_twist,
    compressed_to_array,
    flow_from_wire,
    flow_to_wire,
    image_to_array,
    join_stamp,
    split_stamp,
    taus_from_wire,
    taus_to_wire,
)
from taunav.ros.nodes import (
    TOPICS,
    CombinedCore,
    CombinedOutput,
    ControllerCore,
    OpticalFlowCore,
    TauCore,
)
from taunav.ros.params import (
    NODE_NAMES,
    NODE_PARAMETERS,
    NodeOptions,
    ParamSpec,
    ParamType,
    apply_parameters,
    parameter_values,
)

__all__ = [
    "NODE_NAMES",
    "NODE_PARAMETERS",
    "SUPPORTED_ENCODINGS",
    "TOPICS",
    "CameraIntrinsics",
    "CombinedCore",
    "CombinedOutput",
    "CompressedImageData",
    "ControllerCore",
    "ImageData",
    "NodeOptions",
    "OpticalFlowCore",
    "OpticalFlowData",
    "ParamSpec",
    "ParamType",
    "TauCore",
    "TauValuesData",
    "TwistData",
    "apply_parameters",
    "array_to_image",
    "command_to_twist",
    "compressed_to_array",
    "flow_from_wire",
    "flow_to_wire",
    "image_to_array",
    "intrinsics_from_camera_info",
    "join_stamp",
    "load_intrinsics_yaml",
    "parameter_values",
    "split_stamp",
    "taus_from_wire",
    "taus_to_wire",
    "undistort_flow",
]

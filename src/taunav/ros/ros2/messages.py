"""rclpy messages <-> the middleware-neutral mirrors of :mod:`taunav.ros.convert`.

Field copies only: every decision about encodings, padding, missing values and units is made
once, in :mod:`taunav.ros.convert`, for both adapters. Arrays cross as ``array.array`` (what
rclpy stores for ``uint8[]`` and ``float32[]``), which it accepts without a per-element check,
so a 752x480 frame costs one copy, not a Python loop.

Messages are typed ``Any``: rclpy ships no type stubs.
"""

from __future__ import annotations

import array
import math
from typing import TYPE_CHECKING, Any

import numpy as np

from taunav.perception.intrinsics import CameraIntrinsics, intrinsics_from_camera_info
from taunav.ros.convert import (
    CompressedImageData,
    ImageData,
    OpticalFlowData,
    TauValuesData,
    TwistData,
    join_stamp,
    split_stamp,
)

if TYPE_CHECKING:
    from collections.abc import Sequence

    import numpy.typing as npt

    from taunav.ros.ros2.runtime import Ros2
    from taunav.types import Pose2D

__all__ = [
    "camera_info_from_msg",
    "camera_info_msg",
    "clock_msg",
    "compressed_from_msg",
    "flow_from_msg",
    "flow_to_msg",
    "image_from_msg",
    "image_to_msg",
    "imu_msg",
    "odometry_msg",
    "stamp_of",
    "taus_from_msg",
    "taus_to_msg",
    "twist_from_msg",
    "twist_stamped_to_msg",
    "twist_to_msg",
    "yaw_rate_of_imu",
    "yaw_rate_of_odometry",
]


def stamp_of(msg: Any) -> float:
    """Seconds of a message's ``header.stamp`` (its clock: ROS time of the sender)."""
    stamp = msg.header.stamp
    return join_stamp(stamp.sec, stamp.nanosec)


def _fill_header(msg: Any, stamp_s: float, frame_id: str) -> None:
    sec, nanosec = split_stamp(stamp_s)
    msg.header.stamp.sec = sec
    msg.header.stamp.nanosec = nanosec
    msg.header.frame_id = frame_id


def _float32s(values: npt.ArrayLike) -> array.array[float]:
    out = array.array("f")
    out.frombytes(np.ascontiguousarray(values, dtype=np.float32).tobytes())
    return out


def image_from_msg(msg: Any) -> ImageData:
    """A sensor_msgs/Image as :class:`~taunav.ros.convert.ImageData` (nothing checked yet)."""
    return ImageData(
        stamp_s=stamp_of(msg),
        height=msg.height,
        width=msg.width,
        encoding=msg.encoding,
        step=msg.step,
        data=msg.data,
        frame_id=msg.header.frame_id,
        is_bigendian=bool(msg.is_bigendian),
    )


def image_to_msg(ros: Ros2, data: ImageData) -> Any:
    """A sensor_msgs/Image of :class:`~taunav.ros.convert.ImageData`."""
    msg = ros.Image()
    _fill_header(msg, data.stamp_s, data.frame_id)
    msg.height = data.height
    msg.width = data.width
    msg.encoding = data.encoding
    msg.is_bigendian = int(data.is_bigendian)
    msg.step = data.step
    msg.data = array.array("B", data.data)
    return msg


def compressed_from_msg(msg: Any) -> CompressedImageData:
    """A sensor_msgs/CompressedImage as :class:`~taunav.ros.convert.CompressedImageData`."""
    return CompressedImageData(
        stamp_s=stamp_of(msg), format=msg.format, data=msg.data, frame_id=msg.header.frame_id
    )


def flow_to_msg(ros: Ros2, data: OpticalFlowData) -> Any:
    """A taunav_msgs/OpticalFlow of :class:`~taunav.ros.convert.OpticalFlowData`."""
    msg = ros.OpticalFlow()
    _fill_header(msg, data.stamp_s, data.frame_id)
    msg.height = data.height
    msg.width = data.width
    msg.dt = float(data.dt)
    msg.x = _float32s(data.x)
    msg.y = _float32s(data.y)
    msg.vx = _float32s(data.vx)
    msg.vy = _float32s(data.vy)
    return msg


def flow_from_msg(msg: Any) -> OpticalFlowData:
    """A taunav_msgs/OpticalFlow as :class:`~taunav.ros.convert.OpticalFlowData`."""
    return OpticalFlowData(
        stamp_s=stamp_of(msg),
        frame_id=msg.header.frame_id,
        height=msg.height,
        width=msg.width,
        dt=msg.dt,
        x=np.frombuffer(msg.x, dtype=np.float32),
        y=np.frombuffer(msg.y, dtype=np.float32),
        vx=np.frombuffer(msg.vx, dtype=np.float32),
        vy=np.frombuffer(msg.vy, dtype=np.float32),
    )


_TAU_FIELDS = ("tau_fl", "tau_fr", "tau_l", "tau_r", "tau_c")


def taus_to_msg(ros: Ros2, data: TauValuesData) -> Any:
    """A taunav_msgs/TauValues of :class:`~taunav.ros.convert.TauValuesData` (-1 = missing)."""
    msg = ros.TauValues()
    _fill_header(msg, data.stamp_s, data.frame_id)
    msg.height = data.height
    msg.width = data.width
    for name in _TAU_FIELDS:
        value = float(getattr(data, name))
        # float32 on the wire: a value past its range or NaN would arrive as inf / NaN.
        setattr(msg, name, value if math.isfinite(value) and abs(value) < 3.0e38 else -1.0)
    msg.dt = float(data.dt)
    msg.regions = list(data.regions)
    msg.counts = array.array("I", data.counts)
    msg.samples = _float32s(data.samples)
    msg.unmeasured = data.unmeasured
    msg.approaching = array.array("I", data.approaching)
    return msg


def taus_from_msg(msg: Any) -> TauValuesData:
    """A taunav_msgs/TauValues as :class:`~taunav.ros.convert.TauValuesData`."""
    return TauValuesData(
        stamp_s=stamp_of(msg),
        frame_id=msg.header.frame_id,
        height=msg.height,
        width=msg.width,
        **{name: getattr(msg, name) for name in _TAU_FIELDS},
        dt=msg.dt,
        regions=tuple(msg.regions),
        counts=tuple(msg.counts),
        samples=np.frombuffer(msg.samples, dtype=np.float32),
        unmeasured=msg.unmeasured,
        approaching=tuple(msg.approaching),
    )


def twist_to_msg(ros: Ros2, data: TwistData) -> Any:
    """A geometry_msgs/Twist: ``linear.x`` = speed, ``angular.z`` = yaw rate, others zero."""
    msg = ros.Twist()
    msg.linear.x = float(data.linear_x)
    msg.angular.z = float(data.angular_z)
    return msg


def twist_stamped_to_msg(
    ros: Ros2, data: TwistData, *, stamp_s: float, frame_id: str = "base_link"
) -> Any:
    """A geometry_msgs/TwistStamped of a command issued at ``stamp_s`` (the sender's clock)."""
    msg = ros.TwistStamped()
    _fill_header(msg, stamp_s, frame_id)
    msg.twist.linear.x = float(data.linear_x)
    msg.twist.angular.z = float(data.angular_z)
    return msg


def twist_from_msg(msg: Any) -> TwistData:
    """The two used fields of a geometry_msgs/Twist.

    Raises:
        InputError: If either is not finite.
    """
    return TwistData(linear_x=msg.linear.x, angular_z=msg.angular.z)


def camera_info_from_msg(msg: Any) -> CameraIntrinsics:
    """The intrinsics of a sensor_msgs/CameraInfo (``k``, ``d``, ``width``, ``height``).

    Raises:
        InputError: If K or the distortion is unusable (e.g. an uncalibrated all-zero K).
    """
    return intrinsics_from_camera_info(
        height=int(msg.height), width=int(msg.width), k=list(msg.k), d=list(msg.d)
    )


def camera_info_msg(
    ros: Ros2,
    *,
    stamp_s: float,
    frame_id: str,
    width: int,
    height: int,
    fx: float,
    fy: float,
    cx: float,
    cy: float,
    d: Sequence[float] = (0.0, 0.0, 0.0, 0.0, 0.0),
) -> Any:
    """A sensor_msgs/CameraInfo of a pinhole camera, plumb_bob ``d`` = (k1, k2, p1, p2, k3).

    The default ``d`` is an ideal lens (no distortion).
    """
    msg = ros.CameraInfo()
    _fill_header(msg, stamp_s, frame_id)
    msg.width, msg.height = int(width), int(height)
    msg.distortion_model = "plumb_bob"
    msg.d = [float(v) for v in d]
    msg.k = [float(fx), 0.0, float(cx), 0.0, float(fy), float(cy), 0.0, 0.0, 1.0]
    msg.r = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
    msg.p = [float(fx), 0.0, float(cx), 0.0, 0.0, float(fy), float(cy), 0.0, 0.0, 0.0, 1.0, 0.0]
    return msg


def odometry_msg(
    ros: Ros2,
    *,
    pose: Pose2D,
    stamp_s: float,
    speed_mps: float,
    yaw_rate_radps: float,
    frame_id: str = "odom",
    child_frame_id: str = "base_link",
) -> Any:
    """A nav_msgs/Odometry of a floor-plan pose (z = 0, yaw as a quaternion) and body twist."""
    msg = ros.Odometry()
    _fill_header(msg, stamp_s, frame_id)
    msg.child_frame_id = child_frame_id
    msg.pose.pose.position.x = float(pose.x_m)
    msg.pose.pose.position.y = float(pose.y_m)
    msg.pose.pose.orientation.z = math.sin(0.5 * pose.theta_rad)
    msg.pose.pose.orientation.w = math.cos(0.5 * pose.theta_rad)
    msg.twist.twist.linear.x = float(speed_mps)
    msg.twist.twist.angular.z = float(yaw_rate_radps)
    return msg


def imu_msg(
    ros: Ros2, *, stamp_s: float, yaw_rate_radps: float, noise_radps: float, frame_id: str
) -> Any:
    """A sensor_msgs/Imu of a yaw-rate gyro: angular_velocity.z and its variance only.

    Orientation and linear acceleration are not measured: their covariances' first element is
    -1, as sensor_msgs/Imu says; the angular velocity's covariance is ``noise_radps**2`` on z
    and unknown (0) elsewhere.
    """
    msg = ros.Imu()
    _fill_header(msg, stamp_s, frame_id)
    msg.angular_velocity.z = float(yaw_rate_radps)
    msg.orientation_covariance[0] = -1.0
    msg.linear_acceleration_covariance[0] = -1.0
    msg.angular_velocity_covariance[8] = float(noise_radps) ** 2
    return msg


def yaw_rate_of_imu(msg: Any) -> tuple[float, float]:
    """(stamp_s, yaw rate rad/s) of a sensor_msgs/Imu: ``angular_velocity.z`` (z up)."""
    return stamp_of(msg), float(msg.angular_velocity.z)


def yaw_rate_of_odometry(msg: Any) -> tuple[float, float]:
    """(stamp_s, yaw rate rad/s) of a nav_msgs/Odometry: ``twist.twist.angular.z``."""
    return stamp_of(msg), float(msg.twist.twist.angular.z)


def clock_msg(ros: Ros2, stamp_s: float) -> Any:
    """A rosgraph_msgs/Clock at ``stamp_s`` (what ``use_sim_time`` nodes follow)."""
    msg = ros.Clock()
    sec, nanosec = split_stamp(stamp_s)
    msg.clock.sec = sec
    msg.clock.nanosec = nanosec
    return msg

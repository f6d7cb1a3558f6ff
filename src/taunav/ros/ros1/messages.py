"""ROS 1 message conversion: field copies between rospy messages and the cores' dataclasses.

The ``*_from_ros`` functions read a received message into the core's plain value
(:mod:`taunav.ros.convert`; the core checks it), the ``*_to_ros`` ones fill a message of the
classes of :class:`~taunav.ros.ros1.runtime.Api`. Mirrors :mod:`taunav.ros.ros2.messages`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from taunav.ros.core import (
    CompressedImageData,
    ImageData,
    OpticalFlowData,
    TauValuesData,
    TwistData,
    join_stamp,
    split_stamp,
)

if TYPE_CHECKING:
    from taunav.ros.ros1.runtime import Api

__all__ = [
    "compressed_from_ros",
    "flow_from_ros",
    "flow_to_ros",
    "image_from_ros",
    "image_to_ros",
    "set_header",
    "taus_from_ros",
    "taus_to_ros",
    "twist_stamped_to_ros",
    "twist_to_ros",
    "yaw_rate_of_imu",
    "yaw_rate_of_odometry",
]


def _stamp_s(header: Any) -> float:
    return join_stamp(header.stamp.secs, header.stamp.nsecs)


def set_header(api: Api, header: Any, *, stamp_s: float, frame_id: str) -> None:
    """A std_msgs/Header's stamp (rospy.Time of ``stamp_s``) and frame."""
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


def image_to_ros(api: Api, data: ImageData) -> Any:
    """A sensor_msgs/Image of an :class:`~taunav.ros.core.ImageData`."""
    msg = api.image()
    set_header(api, msg.header, stamp_s=data.stamp_s, frame_id=data.frame_id)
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


def flow_to_ros(api: Api, data: OpticalFlowData) -> Any:
    """A taunav_msgs/OpticalFlow of an :class:`~taunav.ros.core.OpticalFlowData`."""
    msg = api.optical_flow()
    set_header(api, msg.header, stamp_s=data.stamp_s, frame_id=data.frame_id)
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
        counts=tuple(msg.counts), samples=msg.samples, unmeasured=msg.unmeasured,
        approaching=tuple(msg.approaching),
    )  # fmt: skip


def taus_to_ros(api: Api, data: TauValuesData) -> Any:
    """A taunav_msgs/TauValues of a :class:`~taunav.ros.core.TauValuesData`."""
    msg = api.tau_values()
    set_header(api, msg.header, stamp_s=data.stamp_s, frame_id=data.frame_id)
    msg.height, msg.width = data.height, data.width
    msg.tau_fl, msg.tau_fr, msg.tau_l = data.tau_fl, data.tau_fr, data.tau_l
    msg.tau_r, msg.tau_c = data.tau_r, data.tau_c
    msg.dt, msg.regions, msg.counts = data.dt, list(data.regions), list(data.counts)
    msg.samples = np.asarray(data.samples, np.float32)  # numpy_msg: one tobytes()
    msg.unmeasured = data.unmeasured
    msg.approaching = list(data.approaching)
    return msg


def twist_to_ros(api: Api, data: TwistData) -> Any:
    """A geometry_msgs/Twist of a command (linear.x, angular.z; the rest zero)."""
    msg = api.twist()
    msg.linear.x = data.linear_x
    msg.angular.z = data.angular_z
    return msg


def twist_stamped_to_ros(api: Api, data: TwistData, *, stamp_s: float) -> Any:
    """A geometry_msgs/TwistStamped of a command issued at ``stamp_s`` (frame base_link)."""
    msg = api.twist_stamped()
    set_header(api, msg.header, stamp_s=stamp_s, frame_id="base_link")
    msg.twist.linear.x = data.linear_x
    msg.twist.angular.z = data.angular_z
    return msg


def yaw_rate_of_imu(msg: Any) -> tuple[float, float]:
    """(stamp_s, yaw rate rad/s) of a sensor_msgs/Imu: ``angular_velocity.z`` (z up)."""
    return _stamp_s(msg.header), float(msg.angular_velocity.z)


def yaw_rate_of_odometry(msg: Any) -> tuple[float, float]:
    """(stamp_s, yaw rate rad/s) of a nav_msgs/Odometry: ``twist.twist.angular.z``."""
    return _stamp_s(msg.header), float(msg.twist.twist.angular.z)

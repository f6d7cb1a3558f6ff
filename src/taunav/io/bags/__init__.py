"""ROS bags in and out: episodes recorded as ROS 2 (MCAP) or ROS 1 bags, camera frames read back.

Writing (:class:`BagWriter`, :func:`write_ros2_bag`, :func:`write_ros1_bag`) stores, per
:class:`BagSample`:

* the camera frame as ``sensor_msgs/Image`` (``mono8``, ``header.frame_id`` "front_camera",
  ``header.stamp`` = the sample's simulation time) on ``/front/image_raw`` (DESIGN.md section 6);
* the ground-truth pose as ``nav_msgs/Odometry`` on ``/odom`` (``frame_id`` "odom",
  ``child_frame_id`` "base_link"; position (x, y, 0), yaw as the quaternion (0, 0, sin(theta/2),
  cos(theta/2)); twist and covariances are zero: the velocity is not part of a sample);
* the command as ``geometry_msgs/Twist`` on ``/jackal_velocity_controller/cmd_vel``
  (``linear.x`` = speed_mps, ``angular.z`` = yaw_rate_radps).

Every message is stamped in the bag with the sample's time (nanoseconds; stamps round to the
nearest nanosecond). A ROS 2 bag is a rosbag2 directory holding one MCAP file, or a bare
``.mcap`` file when the path ends in ``.mcap``; a ROS 1 bag is a ``.bag`` file. Writes are atomic:
the bag is built beside its destination under a temporary name and renamed into place when it is
complete, so an interrupted recording leaves nothing behind. Messages are ROS 2 Kilted's or ROS 1
Noetic's (:func:`typestore_for`, the one type-store policy; ROS 2 bags carry their definitions),
and every bag, ``taunav replay``'s output too, is written by :class:`MessageBagWriter`.

Reading (:func:`iter_bag_images`, :func:`bag_image_topics`) accepts ROS 1 ``.bag`` files,
rosbag2 directories, ``.mcap`` and ``.db3`` files, and ``sensor_msgs/Image`` (mono8, mono16,
bgr8, rgb8, bgra8, rgba8, 8UC1, 8UC3, 16UC1; rows may be padded: ``step`` > width x bytes per
pixel) or ``sensor_msgs/CompressedImage`` (decoded with OpenCV). Frames are decoded by
:mod:`taunav.io.images`, the decoder live ROS messages go through too: 8-bit gray, shape (H, W),
which is what perception tracks; colour is converted with OpenCV's BGR/RGB to gray weights,
16-bit values are scaled by 255 / 65535 (a fixed scale, never per frame, so brightness does not
flicker between frames); a message whose data is not ``step * height`` bytes is refused.

The modules:

* :mod:`~taunav.io.bags.writer` — the type-store policy and the one atomic bag writer;
* :mod:`~taunav.io.bags.samples` — episode samples and their messages, written through it;
* :mod:`~taunav.io.bags.reader` — camera frames and image topics read back from any bag.
"""

from __future__ import annotations

from taunav.io.bags.reader import IMAGE_MSGTYPES, bag_image_topics, iter_bag_images
from taunav.io.bags.samples import (
    BagSample,
    BagTopics,
    BagWriter,
    write_ros1_bag,
    write_ros2_bag,
)
from taunav.io.bags.writer import BagFormat, MessageBagWriter, typestore_for

__all__ = [
    "IMAGE_MSGTYPES",
    "BagFormat",
    "BagSample",
    "BagTopics",
    "BagWriter",
    "MessageBagWriter",
    "bag_image_topics",
    "iter_bag_images",
    "typestore_for",
    "write_ros1_bag",
    "write_ros2_bag",
]

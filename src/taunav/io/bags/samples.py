"""Episodes as bags: a :class:`BagSample` per camera frame, its messages, :class:`BagWriter`.

A sample becomes an image, an odometry and a command message (their fields are listed in
:mod:`taunav.io.bags`), written through :class:`~taunav.io.bags.writer.MessageBagWriter`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Final, Self

import numpy as np
import numpy.typing as npt

from taunav.errors import InputError
from taunav.io.bags.writer import BagFormat, MessageBagWriter
from taunav.types import Command, Pose2D, check_command

if TYPE_CHECKING:
    import os
    from collections.abc import Iterable, Mapping
    from types import TracebackType

__all__ = ["BagSample", "BagTopics", "BagWriter", "write_ros1_bag", "write_ros2_bag"]


UInt8Image = npt.NDArray[np.uint8]

_IMAGE: Final = "sensor_msgs/msg/Image"
_ODOMETRY: Final = "nav_msgs/msg/Odometry"
_TWIST: Final = "geometry_msgs/msg/Twist"
_NS_PER_S: Final = 1_000_000_000


@dataclass(frozen=True)
class BagTopics:
    """Topic and frame names of a written bag (defaults: DESIGN.md section 6 and the Jackal's).

    Attributes:
        image: Camera frames (sensor_msgs/Image).
        odom: Ground-truth pose (nav_msgs/Odometry).
        cmd_vel: Commands (geometry_msgs/Twist).
        camera_frame: ``header.frame_id`` of the images.
        odom_frame: ``header.frame_id`` of the odometry.
        base_frame: ``child_frame_id`` of the odometry.
    """

    image: str = "/front/image_raw"
    odom: str = "/odom"
    cmd_vel: str = "/jackal_velocity_controller/cmd_vel"
    camera_frame: str = "front_camera"
    odom_frame: str = "odom"
    base_frame: str = "base_link"

    def __post_init__(self) -> None:
        topics = (self.image, self.odom, self.cmd_vel)
        for name, topic in zip(("image", "odom", "cmd_vel"), topics, strict=True):
            if not isinstance(topic, str) or not topic.startswith("/") or topic.strip() != topic:
                msg = f"BagTopics.{name}: expected a topic name starting with '/', got {topic!r}"
                raise InputError(msg)
        if len(set(topics)) != len(topics):
            msg = f"BagTopics: expected three distinct topics, got {topics}"
            raise InputError(msg)


def _frozen_image(image: object) -> UInt8Image:
    array = np.asarray(image)
    if array.dtype != np.uint8 or array.ndim != 2 or array.size == 0:
        msg = (
            "BagSample.image: expected a non-empty uint8 (H, W) frame, "
            f"got {array.dtype} shape {array.shape}"
        )
        raise InputError(msg)
    frozen = np.array(array, dtype=np.uint8, copy=True)
    frozen.setflags(write=False)
    return frozen


@dataclass(frozen=True)
class BagSample:
    """One camera frame of an episode, with what is known at its stamp.

    Attributes:
        stamp_s: Simulation time of the frame, seconds, finite and >= 0.
        image: The frame, uint8 shape (H, W) (a read-only copy is kept).
        pose: Ground-truth pose at the stamp (world frame), or None.
        command: Command issued at the stamp (held until the next frame), or None.
    """

    stamp_s: float
    image: UInt8Image
    pose: Pose2D | None = None
    command: Command | None = None

    def __post_init__(self) -> None:
        stamp = float(self.stamp_s)
        if not (math.isfinite(stamp) and stamp >= 0.0):
            msg = f"BagSample.stamp_s: expected a finite time >= 0, got {self.stamp_s!r}"
            raise InputError(msg)
        object.__setattr__(self, "stamp_s", stamp)
        object.__setattr__(self, "image", _frozen_image(self.image))
        pose: object = self.pose
        if pose is not None and not isinstance(pose, Pose2D):
            msg = f"BagSample.pose: expected a Pose2D or None, got {type(pose).__name__}"
            raise InputError(msg)
        if self.command is not None:
            object.__setattr__(self, "command", check_command(self.command))


def _stamp_ns(stamp_s: float) -> int:
    return round(stamp_s * _NS_PER_S)


class _Messages:
    """Builds the messages of a :class:`BagSample` from a bag's message classes."""

    def __init__(self, *, ros1: bool, topics: BagTopics, types: Mapping[str, Any]) -> None:
        self.ros1 = ros1
        self.topics = topics
        self._types = types
        self._seq = 0

    def _type(self, name: str) -> Any:
        return self._types[name]

    def header(self, stamp_ns: int, frame_id: str) -> object:
        time = self._type("builtin_interfaces/msg/Time")(
            sec=stamp_ns // _NS_PER_S, nanosec=stamp_ns % _NS_PER_S
        )
        header_type = self._type("std_msgs/msg/Header")
        if self.ros1:
            self._seq += 1
            return header_type(seq=self._seq - 1, stamp=time, frame_id=frame_id)
        return header_type(stamp=time, frame_id=frame_id)

    def image(self, stamp_ns: int, image: UInt8Image) -> object:
        height, width = image.shape
        return self._type(_IMAGE)(
            header=self.header(stamp_ns, self.topics.camera_frame),
            height=height,
            width=width,
            encoding="mono8",
            is_bigendian=0,
            step=width,
            data=np.ascontiguousarray(image).reshape(-1),
        )

    def odometry(self, stamp_ns: int, pose: Pose2D) -> object:
        vector3 = self._type("geometry_msgs/msg/Vector3")
        point = self._type("geometry_msgs/msg/Point")(x=pose.x_m, y=pose.y_m, z=0.0)
        half = pose.theta_rad / 2.0
        orientation = self._type("geometry_msgs/msg/Quaternion")(
            x=0.0, y=0.0, z=math.sin(half), w=math.cos(half)
        )
        covariance = np.zeros(36, dtype=np.float64)
        pose_cov = self._type("geometry_msgs/msg/PoseWithCovariance")(
            pose=self._type("geometry_msgs/msg/Pose")(position=point, orientation=orientation),
            covariance=covariance,
        )
        twist = self._type("geometry_msgs/msg/Twist")(
            linear=vector3(x=0.0, y=0.0, z=0.0), angular=vector3(x=0.0, y=0.0, z=0.0)
        )
        twist_cov = self._type("geometry_msgs/msg/TwistWithCovariance")(
            twist=twist, covariance=covariance.copy()
        )
        return self._type(_ODOMETRY)(
            header=self.header(stamp_ns, self.topics.odom_frame),
            child_frame_id=self.topics.base_frame,
            pose=pose_cov,
            twist=twist_cov,
        )

    def twist(self, command: Command) -> object:
        vector3 = self._type("geometry_msgs/msg/Vector3")
        return self._type(_TWIST)(
            linear=vector3(x=command.speed_mps, y=0.0, z=0.0),
            angular=vector3(x=0.0, y=0.0, z=command.yaw_rate_radps),
        )


class BagWriter:
    """Streams :class:`BagSample` values into a ROS 2 (MCAP) or ROS 1 bag, atomically.

    Use as a context manager; the bag appears at ``path`` only when the block ends without an
    exception (and :meth:`close` is reached). Stamps must not decrease. The messages are built
    here and written by a :class:`MessageBagWriter`.

    Args:
        path: Destination: a directory (rosbag2), a ``.mcap`` file or a ``.bag`` file.
        bag_format: Container; default from the path (``.bag`` -> ROS 1, else ROS 2 MCAP).
        topics: Topic and frame names.
        overwrite: Replace an existing bag at ``path`` (else that is an error).

    Raises:
        InputError: If ``path`` exists and ``overwrite`` is False, or its parent cannot be
            created, or a ROS 1 bag is asked for at a path not ending in ``.bag``.
    """

    def __init__(
        self,
        path: str | os.PathLike[str],
        *,
        bag_format: BagFormat | None = None,
        topics: BagTopics | None = None,
        overwrite: bool = False,
    ) -> None:
        self.topics = BagTopics() if topics is None else topics
        self._bag = MessageBagWriter(path, bag_format=bag_format, overwrite=overwrite)
        self.path = self._bag.path
        self.bag_format = self._bag.bag_format
        self._messages = _Messages(ros1=self._bag.ros1, topics=self.topics, types=self._bag.types)
        self._last_stamp_ns = -1
        self.samples_written = 0

    def write(self, sample: BagSample) -> None:
        """Append one sample (its image, and its pose and command when given).

        Raises:
            InputError: If the writer is closed, the value is not a BagSample, or its stamp is
                earlier than the previous sample's.
        """
        if self._bag.closed:
            msg = f"{self.path}: the bag writer is closed"
            raise InputError(msg)
        value: object = sample
        if not isinstance(value, BagSample):
            msg = f"BagWriter.write: expected a BagSample, got {type(value).__name__}"
            raise InputError(msg)
        stamp_ns = _stamp_ns(sample.stamp_s)
        if stamp_ns < self._last_stamp_ns:
            msg = (
                f"BagWriter.write: stamp {sample.stamp_s} s is earlier than the previous "
                f"sample's {self._last_stamp_ns / _NS_PER_S} s; expected non-decreasing stamps"
            )
            raise InputError(msg)
        self._last_stamp_ns = stamp_ns
        topics, bag = self.topics, self._bag
        bag.write(topics.image, _IMAGE, stamp_ns, self._messages.image(stamp_ns, sample.image))
        if sample.pose is not None:
            message = self._messages.odometry(stamp_ns, sample.pose)
            bag.write(topics.odom, _ODOMETRY, stamp_ns, message)
        if sample.command is not None:
            bag.write(topics.cmd_vel, _TWIST, stamp_ns, self._messages.twist(sample.command))
        self.samples_written += 1

    def close(self, *, keep: bool = True) -> None:
        """Finish the bag and move it to ``path`` (if ``keep``), or discard it."""
        self._bag.close(keep=keep)

    def __enter__(self) -> Self:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close(keep=exc_type is None)


def _write(
    path: str | os.PathLike[str],
    samples: Iterable[BagSample],
    *,
    bag_format: BagFormat,
    topics: BagTopics | None,
    overwrite: bool,
) -> int:
    with BagWriter(path, bag_format=bag_format, topics=topics, overwrite=overwrite) as writer:
        for sample in samples:
            writer.write(sample)
        return writer.samples_written


def write_ros2_bag(
    path: str | os.PathLike[str],
    samples: Iterable[BagSample],
    *,
    topics: BagTopics | None = None,
    overwrite: bool = False,
) -> int:
    """Write samples as a ROS 2 bag with MCAP storage (a rosbag2 directory, or a ``.mcap`` file).

    Args:
        path: Destination directory, or a file ending in ``.mcap`` for a bare MCAP file.
        samples: Frames in time order.
        topics: Topic and frame names; default ``/front/image_raw``, ``/odom``,
            ``/jackal_velocity_controller/cmd_vel``.
        overwrite: Replace an existing bag.

    Returns:
        The number of samples written.

    Raises:
        InputError: See :class:`BagWriter`.
    """
    return _write(path, samples, bag_format=BagFormat.ROS2_MCAP, topics=topics, overwrite=overwrite)


def write_ros1_bag(
    path: str | os.PathLike[str],
    samples: Iterable[BagSample],
    *,
    topics: BagTopics | None = None,
    overwrite: bool = False,
) -> int:
    """Write samples as a ROS 1 ``.bag`` file (same topics and messages in ROS 1 types).

    Args:
        path: Destination file ending in ``.bag``.
        samples: Frames in time order.
        topics: Topic and frame names.
        overwrite: Replace an existing bag.

    Returns:
        The number of samples written.

    Raises:
        InputError: See :class:`BagWriter`.
    """
    return _write(path, samples, bag_format=BagFormat.ROS1, topics=topics, overwrite=overwrite)

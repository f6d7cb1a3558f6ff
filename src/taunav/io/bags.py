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
"""

from __future__ import annotations

import contextlib
import math
import shutil
import struct
import tempfile
from dataclasses import dataclass
from enum import Enum
from pathlib import Path
from typing import TYPE_CHECKING, Any, Final, Self

import numpy as np
import numpy.typing as npt

from taunav.errors import InputError
from taunav.io.images import decode_compressed, decode_image
from taunav.types import Command, Pose2D, check_command

if TYPE_CHECKING:
    import os
    from collections.abc import Iterable, Iterator, Mapping
    from types import TracebackType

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

UInt8Image = npt.NDArray[np.uint8]

_IMAGE: Final = "sensor_msgs/msg/Image"
_COMPRESSED: Final = "sensor_msgs/msg/CompressedImage"
_ODOMETRY: Final = "nav_msgs/msg/Odometry"
_TWIST: Final = "geometry_msgs/msg/Twist"
_NS_PER_S: Final = 1_000_000_000

#: Message types read as camera frames (rosbags names ROS 1 types the same way).
IMAGE_MSGTYPES: Final = frozenset({_IMAGE, _COMPRESSED})


class BagFormat(Enum):
    """Container of a written bag."""

    ROS2_MCAP = "ros2-mcap"  # rosbag2 directory with one MCAP file, or a bare .mcap file
    ROS1 = "ros1"  # ROS 1 .bag file

    @classmethod
    def from_path(cls, path: str | os.PathLike[str]) -> BagFormat:
        """ROS1 for a ``.bag`` path, ROS2_MCAP otherwise (a directory or ``.mcap`` file)."""
        return cls.ROS1 if Path(path).suffix.lower() == ".bag" else cls.ROS2_MCAP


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


# -- writing ------------------------------------------------------------------------------------


def typestore_for(*, ros1: bool) -> Any:
    """The type store of taunav's bags: the one policy for every bag written or read.

    ROS 1 bags use Noetic's message definitions; ROS 2 bags Kilted's, the distribution the
    project's ROS 2 nodes run on (``scripts/setup_ros2.sh``). Written ROS 2 bags carry their
    definitions (MCAP schemas), so other distributions read them; reading, this store only
    serves bags that carry none (older rosbag2 ``.db3``), whose standard messages are laid out
    alike from Humble to Kilted.

    Args:
        ros1: ROS 1 (Noetic) rather than ROS 2 (Kilted).

    Returns:
        A new rosbags ``Typestore``: register extra types on it freely.
    """
    from rosbags.typesys import Stores, get_typestore  # noqa: PLC0415 -- heavy, optional

    return get_typestore(Stores.ROS1_NOETIC if ros1 else Stores.ROS2_KILTED)


class MessageBagWriter:
    """Streams ROS messages (rosbags message objects) into one bag, atomically.

    The one bag writer of taunav: :class:`BagWriter` (episodes) and ``taunav replay``'s output
    both write through it. Messages are built from :attr:`types` (the store of
    :func:`typestore_for`); the bag is built under a temporary name in ``staging_dir`` and
    renamed onto ``path`` by :meth:`close`, so an interrupted write leaves nothing behind. Use
    as a context manager (the bag is kept only if the block ends without an exception).

    Args:
        path: Destination: a directory (rosbag2), a ``.mcap`` file or a ``.bag`` file.
        bag_format: Container; default from the path (``.bag`` -> ROS 1, else ROS 2 MCAP).
        overwrite: Replace an existing bag at ``path`` (else that is an error).
        types: Extra message definitions to register (rosbags ``get_types_from_msg`` output,
            e.g. taunav_msgs).
        staging_dir: Folder the temporary bag is built in: ``path``'s folder (default) or one of
            its ancestors, whose missing sub-folders down to ``path`` then appear only with the
            finished bag.

    Raises:
        InputError: If ``path`` exists and ``overwrite`` is False, ``staging_dir`` cannot be
            created or is not an ancestor of ``path``, or a ROS 1 bag is asked for at a path not
            ending in ``.bag``.
    """

    def __init__(
        self,
        path: str | os.PathLike[str],
        *,
        bag_format: BagFormat | None = None,
        overwrite: bool = False,
        types: Mapping[str, Any] | None = None,
        staging_dir: str | os.PathLike[str] | None = None,
    ) -> None:
        self.path = Path(path)
        chosen: object = BagFormat.from_path(self.path) if bag_format is None else bag_format
        if not isinstance(chosen, BagFormat):
            msg = f"bag_format: expected a BagFormat, got {bag_format!r}"
            raise InputError(msg)
        self.bag_format = chosen
        self.ros1 = self.bag_format is BagFormat.ROS1
        if self.ros1 and self.path.suffix.lower() != ".bag":
            msg = f"{self.path}: a ROS 1 bag must be a file ending in .bag"
            raise InputError(msg)
        self._overwrite = overwrite
        if self.path.exists() and not overwrite:
            msg = f"{self.path}: exists already; pass overwrite=True to replace it"
            raise InputError(msg)
        staging = self.path.parent if staging_dir is None else Path(staging_dir)
        if staging != self.path.parent and staging not in self.path.parents:
            msg = f"staging_dir {staging}: expected a folder that holds {self.path}"
            raise InputError(msg)
        # Named after the first new name below the staging folder, where the bag will appear.
        first = self.path.relative_to(staging).parts[0]
        try:
            staging.mkdir(parents=True, exist_ok=True)
            self._tmp_dir = Path(tempfile.mkdtemp(prefix=f".{first}.", dir=staging))
        except OSError as exc:
            msg = f"{self.path}: cannot create the bag ({exc.strerror or exc})"
            raise InputError(msg) from None
        self.store = typestore_for(ros1=self.ros1)
        if types:
            self.store.register(types)
        #: Message classes by type name (``sensor_msgs/msg/Image``, ...).
        self.types: Mapping[str, Any] = self.store.types
        self._connections: dict[str, Any] = {}
        self.closed = False
        try:
            self._writer: Any = self._open()
        except Exception:
            shutil.rmtree(self._tmp_dir, ignore_errors=True)
            raise

    def _open(self) -> Any:
        if self.ros1:
            from rosbags.rosbag1 import Writer as Writer1  # noqa: PLC0415

            writer1 = Writer1(self._tmp_dir / self.path.name)
            writer1.open()
            return writer1
        from rosbags.rosbag2 import StoragePlugin  # noqa: PLC0415
        from rosbags.rosbag2 import Writer as Writer2  # noqa: PLC0415

        # rosbag2 names its storage file after its directory: build it under the final name.
        stem = self.path.stem if self.path.suffix.lower() == ".mcap" else self.path.name
        writer2 = Writer2(self._tmp_dir / stem, version=9, storage_plugin=StoragePlugin.MCAP)
        writer2.open()
        return writer2

    def connect(self, topic: str, msgtype: str) -> None:
        """Declare ``topic`` (of ``msgtype``) now, so the bag lists it even without messages."""
        if topic not in self._connections:
            self._connections[topic] = self._writer.add_connection(
                topic, msgtype, typestore=self.store
            )

    def write(self, topic: str, msgtype: str, stamp_ns: int, message: object) -> None:
        """Append ``message`` (of ``msgtype``) on ``topic`` at bag time ``stamp_ns``.

        Raises:
            InputError: If the writer is closed.
        """
        if self.closed:
            msg = f"{self.path}: the bag writer is closed"
            raise InputError(msg)
        self.connect(topic, msgtype)
        if self.ros1:
            data = bytes(self.store.serialize_ros1(message, msgtype))
        else:
            data = bytes(self.store.serialize_cdr(message, msgtype))
        self._writer.write(self._connections[topic], stamp_ns, data)

    def close(self, *, keep: bool = True) -> None:
        """Finish the bag and move it to ``path`` (if ``keep``), or discard it."""
        if self.closed:
            return
        self.closed = True
        try:
            self._writer.close()
            if keep:
                self._publish()
        finally:
            shutil.rmtree(self._tmp_dir, ignore_errors=True)

    def _publish(self) -> None:
        built = self._tmp_dir / (self.path.name if self.ros1 else self._writer.path.name)
        if self.bag_format is BagFormat.ROS2_MCAP and self.path.suffix.lower() == ".mcap":
            built = next(built.glob("*.mcap"))
        self.path.parent.mkdir(parents=True, exist_ok=True)
        if self.path.exists():
            if not self._overwrite:  # appeared while we were writing
                msg = f"{self.path}: exists already; pass overwrite=True to replace it"
                raise InputError(msg)
            trash = self._tmp_dir / ".replaced"
            self.path.replace(trash)
        built.replace(self.path)

    def __enter__(self) -> Self:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close(keep=exc_type is None)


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


# -- reading ------------------------------------------------------------------------------------


def _read_errors() -> tuple[type[BaseException], ...]:
    from rosbags.highlevel import AnyReaderError  # noqa: PLC0415
    from rosbags.rosbag1 import ReaderError as ReaderError1  # noqa: PLC0415
    from rosbags.rosbag2 import ReaderError as ReaderError2  # noqa: PLC0415
    from rosbags.serde import SerdeError  # noqa: PLC0415
    from rosbags.typesys import TypesysError  # noqa: PLC0415

    # What a damaged file raises from inside the readers and decompressors besides their own
    # errors: short reads, bad lengths, bad indices.
    return (
        AnyReaderError,
        ReaderError1,
        ReaderError2,
        SerdeError,
        TypesysError,
        OSError,
        EOFError,
        struct.error,
        ValueError,
        KeyError,
        IndexError,
        AssertionError,
    )


@contextlib.contextmanager
def _open_reader(path: Path) -> Iterator[Any]:
    from rosbags.highlevel import AnyReader  # noqa: PLC0415

    if not path.exists():
        msg = f"{path}: no such bag (expected a .bag, .mcap or .db3 file or a rosbag2 folder)"
        raise InputError(msg)
    if path.is_file() and path.suffix.lower() not in {".bag", ".mcap", ".db3"}:
        msg = f"{path}: not a bag (expected a .bag, .mcap or .db3 file or a rosbag2 folder)"
        raise InputError(msg)
    errors = _read_errors()
    try:
        reader = AnyReader([path], default_typestore=typestore_for(ros1=False))
        reader.open()
    except InputError:
        raise
    except errors as exc:
        msg = f"{path}: cannot read the bag (truncated or corrupt?): {_reason(exc)}"
        raise InputError(msg) from None
    try:
        yield reader
    finally:
        with contextlib.suppress(*errors):
            reader.close()


def _reason(exc: BaseException) -> str:
    text = str(exc).strip().splitlines()
    return f"{type(exc).__name__}: {text[0]}" if text else type(exc).__name__


def _image_topics(reader: Any) -> dict[str, str]:
    return {
        connection.topic: connection.msgtype
        for connection in reader.connections
        if connection.msgtype in IMAGE_MSGTYPES
    }


def bag_image_topics(path: str | os.PathLike[str]) -> list[str]:
    """Topics of a bag that carry camera images (sensor_msgs Image or CompressedImage), sorted.

    Args:
        path: A ``.bag``, ``.mcap`` or ``.db3`` file or a rosbag2 directory.

    Raises:
        InputError: If the bag is missing, truncated or unreadable.
    """
    with _open_reader(Path(path)) as reader:
        return sorted(_image_topics(reader))


def _choose_topic(path: Path, topics: dict[str, str], topic: str | None) -> str:
    listing = ", ".join(sorted(topics)) or "none"
    if topic is not None:
        if topic not in topics:
            msg = f"{path}: no image topic {topic!r}; the bag's image topics: {listing}"
            raise InputError(msg)
        return topic
    default = BagTopics().image
    if default in topics:
        return default
    if len(topics) == 1:
        return next(iter(topics))
    if not topics:
        msg = f"{path}: the bag holds no sensor_msgs Image or CompressedImage topic"
        raise InputError(msg)
    msg = f"{path}: several image topics ({listing}); choose one (--image-topic / topic=)"
    raise InputError(msg)


def _stamp_s(message: Any, bag_ns: int) -> float:
    stamp = message.header.stamp
    stamp_ns = int(stamp.sec) * _NS_PER_S + int(stamp.nanosec)
    # A zero header stamp means the publisher did not stamp: the bag's receive time is all there is.
    return (stamp_ns if stamp_ns > 0 else bag_ns) / _NS_PER_S


def iter_bag_images(
    path: str | os.PathLike[str], *, topic: str | None = None
) -> Iterator[tuple[float, UInt8Image]]:
    """Camera frames of a bag, in recording order, as ``(stamp_s, frame)``.

    The topic is checked when this is called (not at the first ``next``).

    Args:
        path: A ROS 1 ``.bag``, a rosbag2 directory, or a ``.mcap`` / ``.db3`` file.
        topic: Image topic; default ``/front/image_raw`` if present, else the bag's only image
            topic.

    Returns:
        An iterator of (stamp in seconds: the header stamp, or the bag time where the header is
        unstamped; frame: uint8 gray, shape (H, W)).

    Raises:
        InputError: If the bag is missing, truncated or unreadable (also while iterating), if the
            topic is absent (the message lists the bag's image topics) or not given while several
            exist, or if a frame has an unsupported encoding or inconsistent size.
    """
    source = Path(path)
    with _open_reader(source) as reader:
        chosen = _choose_topic(source, _image_topics(reader), topic)
    return _iter_frames(source, chosen)


def _iter_frames(source: Path, topic: str) -> Iterator[tuple[float, UInt8Image]]:
    errors = _read_errors()
    with _open_reader(source) as reader:
        connections = [c for c in reader.connections if c.topic == topic]
        index = 0
        try:
            for connection, bag_ns, raw in reader.messages(connections=connections):
                where = f"{source}: {topic} message {index}"
                message = reader.deserialize(raw, connection.msgtype)
                if connection.msgtype == _COMPRESSED:
                    frame = decode_compressed(message, where=where)
                else:
                    frame = decode_image(message, where=where)
                yield _stamp_s(message, bag_ns), frame
                index += 1
        except InputError:
            raise
        except errors as exc:
            msg = (
                f"{source}: cannot read message {index} of {topic} (truncated or corrupt?): "
                f"{_reason(exc)}"
            )
            raise InputError(msg) from None

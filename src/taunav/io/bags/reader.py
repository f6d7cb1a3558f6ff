"""Camera frames read back from ROS bags (:func:`iter_bag_images`), and their image topics.

The containers, message types and encodings accepted are listed in :mod:`taunav.io.bags`;
frames are decoded by :mod:`taunav.io.images`.
"""

from __future__ import annotations

import contextlib
import struct
from pathlib import Path
from typing import TYPE_CHECKING, Any, Final

from taunav.errors import InputError
from taunav.io.bags.samples import _IMAGE, _NS_PER_S, BagTopics, UInt8Image
from taunav.io.bags.writer import typestore_for
from taunav.io.images import decode_compressed, decode_image

if TYPE_CHECKING:
    import os
    from collections.abc import Iterator

__all__ = ["IMAGE_MSGTYPES", "bag_image_topics", "iter_bag_images"]


_COMPRESSED: Final = "sensor_msgs/msg/CompressedImage"

#: Message types read as camera frames (rosbags names ROS 1 types the same way).
IMAGE_MSGTYPES: Final = frozenset({_IMAGE, _COMPRESSED})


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
        # A corrupt length field (an MCAP record claiming exabytes) makes the reader ask for
        # that much memory at once: refused at once (nothing was allocated), so it is the
        # file's fault, not the machine's; from 2**63 bytes on, read() cannot even be asked.
        MemoryError,
        OverflowError,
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

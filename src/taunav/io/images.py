"""The one decoder of camera frames from sensor_msgs Image and CompressedImage fields.

Live ROS messages (:func:`taunav.ros.convert.image_to_array`) and messages read from bags
(:func:`taunav.io.bags.iter_bag_images`) both come here, so a frame decodes the same and a
malformed message is refused the same, wherever it came from. Frames become 8-bit gray
(H, W), which is what perception tracks: colour with OpenCV's gray weights, 16-bit values
scaled by 255 / 65535 with rounding (a fixed scale, never per frame, so brightness does not
flicker between frames); row padding (``step`` larger than a row) is skipped. ``data`` must
hold exactly ``step * height`` bytes (what sensor_msgs/Image defines and cv_bridge requires):
short data is an :class:`~taunav.errors.InputError`, never zero-padded.

This module imports nothing of taunav but :mod:`taunav.errors`, so :mod:`taunav.ros` may use
it without :mod:`taunav.io` ever importing :mod:`taunav.ros`.

Why not ``rosbags-image`` (its ``image_to_cvimage`` / ``compressed_image_to_cvimage``, 0.10):
it knows every encoding decoded here (and yuv422 and bayer besides), but it builds the array
as ``np.ndarray(shape=(height, width, ...), buffer=data)`` and so ignores ``step``: padded
rows come out sheared; short data fails with numpy's untyped ``TypeError`` and undecodable
compressed data with an ``assert``; its 16 to 8 bit conversion truncates where this one
rounds; and it is one more dependency for about twenty lines of numpy and OpenCV.
"""

from __future__ import annotations

from typing import Final, Protocol

import cv2
import numpy as np
import numpy.typing as npt

from taunav.errors import InputError

__all__ = [
    "SUPPORTED_ENCODINGS",
    "CompressedFields",
    "ImageFields",
    "decode_compressed",
    "decode_image",
]

UInt8Image = npt.NDArray[np.uint8]

# encoding (lower case) -> (channels, bytes per channel, OpenCV conversion to gray or None).
_ENCODINGS: Final = {
    "mono8": (1, 1, None),
    "8uc1": (1, 1, None),
    "mono16": (1, 2, None),
    "16uc1": (1, 2, None),
    "bgr8": (3, 1, cv2.COLOR_BGR2GRAY),
    "8uc3": (3, 1, cv2.COLOR_BGR2GRAY),
    "rgb8": (3, 1, cv2.COLOR_RGB2GRAY),
    "bgra8": (4, 1, cv2.COLOR_BGRA2GRAY),
    "rgba8": (4, 1, cv2.COLOR_RGBA2GRAY),
}

#: sensor_msgs/Image encodings :func:`decode_image` reads (sensor_msgs/image_encodings names,
#: matched without regard to case).
SUPPORTED_ENCODINGS: Final = ("mono8", "mono16", "bgr8", "rgb8", "bgra8", "rgba8", "8UC1", "8UC3",
                              "16UC1")  # fmt: skip


class ImageFields(Protocol):
    """The fields of a sensor_msgs/Image: a live message's copy or a bag's deserialized one."""

    @property
    def height(self) -> int:
        """Rows."""

    @property
    def width(self) -> int:
        """Columns."""

    @property
    def encoding(self) -> str:
        """sensor_msgs encoding name."""

    @property
    def step(self) -> int:
        """Bytes per row."""

    @property
    def is_bigendian(self) -> bool | int:
        """Byte order of 16-bit encodings."""

    @property
    def data(self) -> bytes | npt.NDArray[np.generic]:
        """``step * height`` bytes, row-major."""


class CompressedFields(Protocol):
    """The fields of a sensor_msgs/CompressedImage."""

    @property
    def format(self) -> str:
        """Compression, e.g. ``jpeg`` or ``png``."""

    @property
    def data(self) -> bytes | npt.NDArray[np.generic]:
        """The compressed bytes."""


def _bytes_of(data: bytes | npt.NDArray[np.generic]) -> npt.NDArray[np.uint8]:
    if isinstance(data, np.ndarray):  # rosbags deserializes uint8[] as a numpy array
        return np.ascontiguousarray(data, dtype=np.uint8).reshape(-1)
    return np.frombuffer(data, dtype=np.uint8)


def decode_image(msg: ImageFields, *, where: str) -> UInt8Image:
    """The frame of a sensor_msgs/Image as 8-bit gray.

    Args:
        msg: The message (any object with its fields): ``data`` holds ``step * height`` bytes,
            row-major; ``encoding`` is one of :data:`SUPPORTED_ENCODINGS` (any case); ``step``
            is at least ``width`` x bytes per pixel; ``is_bigendian`` is the byte order of
            16-bit encodings.
        where: What to name in errors: the topic and message, or the message type.

    Returns:
        Shape (H, W), uint8 (a read-only view of ``data`` for unpadded mono8 bytes).

    Raises:
        InputError: For an unknown encoding, a size that is not positive, a step shorter than
            a row, or data that is not exactly ``step * height`` bytes (expected and actual
            byte counts named).
    """
    encoding = str(msg.encoding)
    height, width, step = int(msg.height), int(msg.width), int(msg.step)
    key = encoding.strip().lower()
    if key not in _ENCODINGS:
        text = (
            f"{where}: image encoding {encoding!r} is not supported; expected one of "
            f"{', '.join(SUPPORTED_ENCODINGS)}"
        )
        raise InputError(text)
    channels, depth, code = _ENCODINGS[key]
    row_bytes = width * channels * depth
    image = f"{where}: image {width}x{height} {encoding}"
    if height <= 0 or width <= 0:
        text = f"{image}: expected a positive size"
        raise InputError(text)
    if step < row_bytes:
        text = f"{image}: step: expected >= {row_bytes} bytes (one row), got {step}"
        raise InputError(text)
    raw = _bytes_of(msg.data)
    if raw.size != step * height:
        text = (
            f"{image}: data: expected step x height = {step} x {height} = {step * height} "
            f"bytes, got {raw.size}"
        )
        raise InputError(text)
    rows = raw.reshape(height, step)[:, :row_bytes]
    if depth == 2:
        order = ">" if msg.is_bigendian else "<"
        values = np.ascontiguousarray(rows).view(f"{order}u2").reshape(height, width)
        scaled = (values.astype(np.uint32) * 255 + 32767) // 65535  # rounded, fixed scale
        return scaled.astype(np.uint8)
    pixels = rows.reshape(height, width, channels) if channels > 1 else rows
    if code is None:
        return pixels if step == row_bytes else np.ascontiguousarray(pixels)
    return np.asarray(cv2.cvtColor(np.ascontiguousarray(pixels), code), dtype=np.uint8)


def decode_compressed(msg: CompressedFields, *, where: str) -> UInt8Image:
    """The frame of a sensor_msgs/CompressedImage (JPEG, PNG, ...) as 8-bit gray.

    Args:
        msg: The message (any object with its ``format`` and ``data`` fields; OpenCV reads the
            data's own signature, ``format`` is only named in errors).
        where: What to name in errors: the topic and message, or the message type.

    Returns:
        Shape (H, W), uint8.

    Raises:
        InputError: If OpenCV cannot decode the data.
    """
    raw = _bytes_of(msg.data)
    frame = cv2.imdecode(raw, cv2.IMREAD_GRAYSCALE) if raw.size else None
    if frame is None:
        msg_text = (
            f"{where}: compressed image ({msg.format!r}, {raw.size} bytes): cannot be decoded"
        )
        raise InputError(msg_text)
    return np.asarray(frame, dtype=np.uint8)

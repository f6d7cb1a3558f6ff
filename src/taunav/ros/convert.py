"""Conversions between wire messages and taunav values, shared by the ROS 1 and ROS 2 adapters.

The wire messages are mirrored by plain frozen dataclasses (:class:`ImageData`,
:class:`CompressedImageData`, :class:`OpticalFlowData`, :class:`TauValuesData`,
:class:`TwistData`), so an adapter only copies fields between its middleware's message and
these; every decision about encodings, padding, missing values and units is made here, once.

Stamps are float seconds on the clock of the message header (:func:`join_stamp`,
:func:`split_stamp` convert to and from ``sec`` / ``nanosec``). Image frames become 8-bit gray
(H, W), which is what perception tracks.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field
from typing import Any, Final

import cv2
import numpy as np
import numpy.typing as npt

from taunav.errors import InputError
from taunav.io.images import SUPPORTED_ENCODINGS, decode_compressed, decode_image
from taunav.perception.accumulate import FrameSamples
from taunav.perception.flow import check_frame
from taunav.types import Command, FlowField, RoiTaus

__all__ = [
    "SUPPORTED_ENCODINGS",
    "CompressedImageData",
    "ImageData",
    "OpticalFlowData",
    "TauValuesData",
    "TwistData",
    "array_to_image",
    "command_to_twist",
    "compressed_to_array",
    "flow_from_wire",
    "flow_to_wire",
    "image_to_array",
    "join_stamp",
    "samples_from_wire",
    "split_stamp",
    "taus_from_wire",
    "taus_to_wire",
]

UInt8Image = npt.NDArray[np.uint8]
Float32Array = npt.NDArray[np.float32]

_NS_PER_S: Final = 1_000_000_000

#: Largest value of a uint32 message field.
_UINT32_MAX: Final = 2**32 - 1

#: Encodings :func:`array_to_image` writes.
_WRITE_ENCODINGS: Final = ("mono8", "bgr8", "rgb8", "mono16")


def join_stamp(sec: int, nanosec: int) -> float:
    """Seconds from a header stamp's ``sec`` and ``nanosec`` (ROS 1: ``secs``, ``nsecs``)."""
    return int(sec) + int(nanosec) / _NS_PER_S


def split_stamp(stamp_s: float) -> tuple[int, int]:
    """(sec, nanosec) of a stamp in seconds, rounded to the nearest nanosecond.

    Raises:
        InputError: If the stamp is not a finite number >= 0.
    """
    try:
        stamp = float(stamp_s)
    except (TypeError, ValueError, OverflowError):
        stamp = math.nan
    if not (math.isfinite(stamp) and stamp >= 0.0):
        msg = f"stamp_s: expected a finite time >= 0 s, got {stamp_s!r}"
        raise InputError(msg)
    # Split before scaling: stamp * 1e9 of a wall-clock time (~1.7e18) has no nanosecond left.
    sec = math.floor(stamp)
    nanosec = round((stamp - sec) * _NS_PER_S)
    if nanosec == _NS_PER_S:
        sec, nanosec = sec + 1, 0
    return int(sec), int(nanosec)


def _as_int(owner: str, name: str, value: object) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        try:
            number = float(value)  # type: ignore[arg-type]  # checked below
        except (TypeError, ValueError, OverflowError):
            number = math.nan
        if not (math.isfinite(number) and number == int(number)):
            msg = f"{owner}.{name}: expected an integer, got {value!r}"
            raise InputError(msg)
        return int(number)
    return int(value)


def _as_float(owner: str, name: str, value: object) -> float:
    try:
        return float(value)  # type: ignore[arg-type]  # any number-like field of a message
    except (TypeError, ValueError, OverflowError):  # OverflowError: an int beyond float range
        msg = f"{owner}.{name}: expected a number, got {value!r}"
        raise InputError(msg) from None


def _as_bytes(owner: str, value: object) -> bytes:
    if isinstance(value, bytes):
        return value
    if isinstance(value, int | float | np.number):
        # bytes(n) of an integer is n zero bytes: a corrupt field must not allocate gigabytes.
        msg = f"{owner}.data: expected bytes, got {type(value).__name__} {value!r}"
        raise InputError(msg)
    try:
        # bytearray, memoryview, array.array('B') (rclpy), numpy uint8 arrays, lists of ints.
        data: bytes = bytes(value)  # type: ignore[call-overload]  # any buffer or int iterable
        return data
    except (TypeError, ValueError):
        msg = f"{owner}.data: expected bytes, got {type(value).__name__}"
        raise InputError(msg) from None


@dataclass(frozen=True)
class ImageData:
    """A sensor_msgs/Image as received (field for field).

    Nothing about the pixels is checked here (an adapter copies whatever arrived);
    :func:`image_to_array` validates.

    Attributes:
        stamp_s: Header stamp, seconds.
        height: Rows.
        width: Columns.
        encoding: sensor_msgs encoding name (``mono8``, ``bgr8``, ``rgb8``, ``mono16``, ...).
        step: Bytes per row, >= width x bytes per pixel (more when rows are padded).
        data: ``step * height`` bytes, row-major.
        frame_id: Header frame.
        is_bigendian: Byte order of 16-bit encodings.
    """

    stamp_s: float
    height: int
    width: int
    encoding: str
    step: int
    data: bytes
    frame_id: str = ""
    is_bigendian: bool = False

    def __post_init__(self) -> None:
        object.__setattr__(self, "stamp_s", _as_float("ImageData", "stamp_s", self.stamp_s))
        for name in ("height", "width", "step"):
            object.__setattr__(self, name, _as_int("ImageData", name, getattr(self, name)))
        object.__setattr__(self, "encoding", str(self.encoding))
        object.__setattr__(self, "data", _as_bytes("ImageData", self.data))
        object.__setattr__(self, "frame_id", str(self.frame_id))
        object.__setattr__(self, "is_bigendian", bool(self.is_bigendian))


@dataclass(frozen=True)
class CompressedImageData:
    """A sensor_msgs/CompressedImage as received.

    Attributes:
        stamp_s: Header stamp, seconds.
        format: Compression, e.g. ``jpeg`` or ``png`` (``bgr8; jpeg compressed bgr8``).
        data: The compressed bytes.
        frame_id: Header frame.
    """

    stamp_s: float
    format: str
    data: bytes
    frame_id: str = ""

    def __post_init__(self) -> None:
        stamp_s = _as_float("CompressedImageData", "stamp_s", self.stamp_s)
        object.__setattr__(self, "stamp_s", stamp_s)
        object.__setattr__(self, "format", str(self.format))
        object.__setattr__(self, "data", _as_bytes("CompressedImageData", self.data))
        object.__setattr__(self, "frame_id", str(self.frame_id))


def image_to_array(msg: ImageData, *, where: str = "sensor_msgs/Image") -> UInt8Image:
    """The frame of a sensor_msgs/Image as 8-bit gray (:func:`taunav.io.images.decode_image`).

    Colour is converted with OpenCV's gray weights; 16-bit values are scaled by 255 / 65535 (a
    fixed scale, so brightness does not flicker between frames); row padding (``step`` larger
    than a row) is skipped. A bag's messages decode the same (:func:`taunav.io.iter_bag_images`).

    Args:
        msg: The message's fields.
        where: What errors name (e.g. the topic).

    Returns:
        Shape (H, W), uint8 (read-only when it is a view of ``msg.data``).

    Raises:
        InputError: For an unknown encoding, or a size, step and data length that disagree
            (data must hold exactly ``step * height`` bytes, as cv_bridge requires).
    """
    given: object = msg
    if not isinstance(given, ImageData):
        msg_text = f"image_to_array: expected an ImageData, got {type(given).__name__}"
        raise InputError(msg_text)
    return decode_image(msg, where=where)


def compressed_to_array(
    msg: CompressedImageData, *, where: str = "sensor_msgs/CompressedImage"
) -> UInt8Image:
    """The frame of a sensor_msgs/CompressedImage (JPEG, PNG, ...) as 8-bit gray.

    Args:
        msg: The message's fields.
        where: What errors name (e.g. the topic).

    Returns:
        Shape (H, W), uint8.

    Raises:
        InputError: If OpenCV cannot decode the data.
    """
    given: object = msg
    if not isinstance(given, CompressedImageData):
        text = f"compressed_to_array: expected a CompressedImageData, got {type(given).__name__}"
        raise InputError(text)
    return decode_compressed(msg, where=where)


def array_to_image(
    frame: npt.NDArray[np.generic],
    *,
    stamp_s: float,
    frame_id: str = "",
    encoding: str = "mono8",
    step: int | None = None,
) -> ImageData:
    """A frame as a sensor_msgs/Image.

    Args:
        frame: uint8 (or uint16) image, gray (H, W) or BGR (H, W, 3) (see
            :func:`taunav.perception.check_frame`); converted to the encoding.
        stamp_s: Header stamp, seconds.
        frame_id: Header frame.
        encoding: ``mono8`` (default), ``bgr8``, ``rgb8`` or ``mono16`` (little-endian).
        step: Bytes per row; None = unpadded. Larger values pad every row with zeros.

    Raises:
        InputError: For an unsupported frame or encoding, or a step shorter than a row.
    """
    if encoding not in _WRITE_ENCODINGS:
        text = f"array_to_image encoding: expected one of {', '.join(_WRITE_ENCODINGS)}, got "
        raise InputError(f"{text}{encoding!r}")
    gray = check_frame(frame)
    pixels: npt.NDArray[np.generic]
    if encoding == "mono8":
        pixels = gray
    elif encoding == "mono16":
        pixels = (gray.astype(np.uint16) * 257).astype("<u2")  # 255 -> 65535: full scale
    else:
        colour = frame.ndim == 3 and frame.shape[2] == 3 and frame.dtype == np.uint8
        bgr = np.asarray(frame) if colour else cv2.cvtColor(gray, cv2.COLOR_GRAY2BGR)
        pixels = bgr if encoding == "bgr8" else cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)
    height, width = gray.shape
    raw = np.ascontiguousarray(pixels).view(np.uint8).reshape(height, -1)
    row_bytes = raw.shape[1]
    row_step = row_bytes if step is None else int(step)
    if row_step < row_bytes:
        text = f"array_to_image step: expected >= {row_bytes} bytes per row, got {step}"
        raise InputError(text)
    if row_step > row_bytes:
        padded = np.zeros((height, row_step), dtype=np.uint8)
        padded[:, :row_bytes] = raw
        raw = padded
    return ImageData(
        stamp_s=float(stamp_s),
        height=int(height),
        width=int(width),
        encoding=encoding,
        step=row_step,
        data=raw.tobytes(),
        frame_id=frame_id,
    )


def _as_float32(owner: str, name: str, value: object) -> Float32Array:
    try:
        # A value beyond float32 becomes inf, which flow_from_wire drops: no warning needed.
        with np.errstate(over="ignore"):
            array = np.array(value, dtype=np.float32).reshape(-1)
    except (TypeError, ValueError, OverflowError):  # OverflowError: an int beyond float range
        msg = f"{owner}.{name}: expected a sequence of numbers, got {type(value).__name__}"
        raise InputError(msg) from None
    array.setflags(write=False)
    return array


@dataclass(frozen=True, eq=False)
class OpticalFlowData:
    """A taunav_msgs/OpticalFlow (OpticalFlow.msg, thesis fig. 5.4).

    Attributes:
        stamp_s: Header stamp: the current frame's, seconds.
        frame_id: Header frame (the camera's).
        height: Image rows.
        width: Image columns.
        dt: Seconds between the previous and the current frame.
        x: Shape (N,) float32, column of each feature in the current frame, pixels.
        y: Shape (N,) float32, row, pixels (down).
        vx: Shape (N,) float32, column velocity, pixels per second.
        vy: Shape (N,) float32, row velocity, pixels per second.
    """

    stamp_s: float
    frame_id: str
    height: int
    width: int
    dt: float
    x: Float32Array
    y: Float32Array
    vx: Float32Array
    vy: Float32Array

    def __post_init__(self) -> None:
        object.__setattr__(self, "stamp_s", _as_float("OpticalFlowData", "stamp_s", self.stamp_s))
        object.__setattr__(self, "frame_id", str(self.frame_id))
        for name in ("height", "width"):
            object.__setattr__(self, name, _as_int("OpticalFlowData", name, getattr(self, name)))
        object.__setattr__(self, "dt", _as_float("OpticalFlowData", "dt", self.dt))
        for name in ("x", "y", "vx", "vy"):
            object.__setattr__(
                self, name, _as_float32("OpticalFlowData", name, getattr(self, name))
            )


def flow_to_wire(field: FlowField, *, frame_id: str = "") -> OpticalFlowData:
    """A FlowField as an OpticalFlow message (float32 arrays; stamp = the field's)."""
    # A value beyond float32 becomes inf, which flow_from_wire drops: no warning needed.
    with np.errstate(over="ignore"):
        x, y = field.x_px.astype(np.float32), field.y_px.astype(np.float32)
        vx, vy = field.vx_pxps.astype(np.float32), field.vy_pxps.astype(np.float32)
    return OpticalFlowData(
        stamp_s=field.stamp_s,
        frame_id=frame_id,
        height=field.height_px,
        width=field.width_px,
        dt=field.dt_s,
        x=x,
        y=y,
        vx=vx,
        vy=vy,
    )


def flow_from_wire(msg: OpticalFlowData) -> FlowField:
    """An OpticalFlow message as a FlowField; features with a non-finite value are dropped.

    Raises:
        InputError: If the stamp is not finite, the size not positive, ``dt`` not a finite
            number > 0, or x, y, vx, vy differ in length.
    """
    given: object = msg
    if not isinstance(given, OpticalFlowData):
        text = f"flow_from_wire: expected an OpticalFlowData, got {type(given).__name__}"
        raise InputError(text)
    if not math.isfinite(msg.stamp_s):
        text = f"OpticalFlow header stamp: expected a finite time, got {msg.stamp_s}"
        raise InputError(text)
    if msg.width <= 0 or msg.height <= 0:
        text = f"OpticalFlow: expected a positive image size, got {msg.width}x{msg.height}"
        raise InputError(text)
    if not (math.isfinite(msg.dt) and msg.dt > 0.0):
        text = f"OpticalFlow.dt: expected a finite number of seconds > 0, got {msg.dt}"
        raise InputError(text)
    sizes = {msg.x.size, msg.y.size, msg.vx.size, msg.vy.size}
    if len(sizes) != 1:
        lengths = f"x {msg.x.size}, y {msg.y.size}, vx {msg.vx.size}, vy {msg.vy.size}"
        text = f"OpticalFlow: x, y, vx, vy must have one length, got {lengths}"
        raise InputError(text)
    columns = np.stack([msg.x, msg.y, msg.vx, msg.vy]).astype(np.float64)
    finite = np.isfinite(columns).all(axis=0)
    if not finite.all():
        columns = columns[:, finite]
    return FlowField(
        width_px=msg.width,
        height_px=msg.height,
        dt_s=float(msg.dt),
        x_px=columns[0],
        y_px=columns[1],
        vx_pxps=columns[2],
        vy_pxps=columns[3],
        stamp_s=msg.stamp_s,
    )


@dataclass(frozen=True)
class TauValuesData:
    """A taunav_msgs/TauValues (TauValues.msg, thesis fig. 5.8); -1.0 marks a missing region.

    Attributes:
        stamp_s: Header stamp: the frame's, seconds.
        frame_id: Header frame.
        height: Image rows.
        width: Image columns.
        tau_fl: Far-left region tau, seconds.
        tau_fr: Far-right region tau, seconds.
        tau_l: Left region tau, seconds.
        tau_r: Right region tau, seconds.
        tau_c: Centre region tau, seconds.
        dt: The interval the samples measured, seconds (the OpticalFlow's ``dt``); 0 when the
            message carries no samples.
        regions: Region names of ``counts``, layout order (taunav's addition).
        counts: Per region, how many of ``samples`` are its (same length as ``regions``).
        samples: Shape (sum(counts),) float32, the frame's per-feature taus, seconds, region
            after region: what a Controller pools over its sense phase.
        unmeasured: The frame's features without a sample (tau undefined, as of zero flow,
            or outside every region), integer in [0, 2**32 - 1] (uint32): with
            ``sum(counts)`` the features the camera saw, so a controller tells a still view
            (features, no taus) from a blind camera (no feature at all).
        approaching: Per region (order of ``regions``), the frame's features flowing towards
            the principal point (``FrameSamples.approaching``); empty = not measured.
    """

    stamp_s: float
    frame_id: str
    height: int
    width: int
    tau_fl: float
    tau_fr: float
    tau_l: float
    tau_r: float
    tau_c: float
    dt: float = 0.0
    regions: tuple[str, ...] = ()
    counts: tuple[int, ...] = ()
    samples: Float32Array = field(default_factory=lambda: np.zeros(0, dtype=np.float32))
    unmeasured: int = 0
    approaching: tuple[int, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "stamp_s", _as_float("TauValuesData", "stamp_s", self.stamp_s))
        object.__setattr__(self, "frame_id", str(self.frame_id))
        for name in ("height", "width"):
            object.__setattr__(self, name, _as_int("TauValuesData", name, getattr(self, name)))
        for name in ("tau_fl", "tau_fr", "tau_l", "tau_r", "tau_c", "dt"):
            object.__setattr__(self, name, _as_float("TauValuesData", name, getattr(self, name)))
        regions: object = self.regions
        if isinstance(regions, str) or not isinstance(regions, (list, tuple)):
            msg = f"TauValuesData.regions: expected a list of names, got {regions!r}"
            raise InputError(msg)
        object.__setattr__(self, "regions", tuple(str(name) for name in regions))
        counts: object = self.counts
        if not isinstance(counts, (list, tuple, np.ndarray)):
            msg = f"TauValuesData.counts: expected a list of integers, got {counts!r}"
            raise InputError(msg)
        object.__setattr__(
            self,
            "counts",
            tuple(_as_int("TauValuesData", "counts", value) for value in counts),
        )
        object.__setattr__(self, "samples", _as_float32("TauValuesData", "samples", self.samples))
        unmeasured = _as_int("TauValuesData", "unmeasured", self.unmeasured)
        if not 0 <= unmeasured <= _UINT32_MAX:
            msg = (
                f"TauValuesData.unmeasured: expected a count of features in [0, {_UINT32_MAX}] "
                f"(uint32), got {self.unmeasured!r}"
            )
            raise InputError(msg)
        object.__setattr__(self, "unmeasured", unmeasured)
        approaching: object = self.approaching
        if not isinstance(approaching, (list, tuple, np.ndarray)):
            msg = f"TauValuesData.approaching: expected a list of integers, got {approaching!r}"
            raise InputError(msg)
        object.__setattr__(
            self,
            "approaching",
            tuple(_as_int("TauValuesData", "approaching", value) for value in approaching),
        )


def taus_to_wire(
    taus: RoiTaus,
    *,
    height: int,
    width: int,
    frame_id: str = "",
    samples: FrameSamples | None = None,
) -> TauValuesData:
    """Region taus as a TauValues message (-1 for a missing region; stamp = the taus').

    Args:
        taus: The frame's region taus (the contract fields).
        height: Image rows.
        width: Image columns.
        frame_id: Header frame.
        samples: The frame's per-feature taus by region (taunav's additional fields; its
            ``n_dropped + n_outside`` features without a tau are ``unmeasured``; its
            ``approaching`` counts are ``approaching``); None = none (``dt`` 0, empty
            ``regions``, ``counts``, ``samples`` and ``approaching``, ``unmeasured`` 0).

    Raises:
        InputError: If the samples' features without a tau exceed uint32.
    """
    wire = taus.to_wire()
    extra: dict[str, Any] = {}
    if samples is not None:
        with np.errstate(over="ignore"):
            values = (
                np.concatenate(samples.taus_s).astype(np.float32)
                if samples.taus_s
                else np.zeros(0, dtype=np.float32)
            )
        extra = {
            "dt": samples.dt_s,
            "regions": samples.names,
            "counts": samples.counts,
            "samples": values,
            "unmeasured": samples.n_dropped + samples.n_outside,
            "approaching": samples.approaching,
        }
    return TauValuesData(
        stamp_s=taus.stamp_s,
        frame_id=frame_id,
        height=height,
        width=width,
        tau_fl=wire["tau_fl"],
        tau_fr=wire["tau_fr"],
        tau_l=wire["tau_l"],
        tau_r=wire["tau_r"],
        tau_c=wire["tau_c"],
        **extra,
    )


def samples_from_wire(msg: TauValuesData) -> FrameSamples | None:
    """The per-feature samples a TauValues message carries, or None when it carries none.

    The message's ``unmeasured`` features become the samples' ``n_dropped`` (``n_outside`` 0):
    the wire carries their sum only, which is all a consumer needs (``n_seen``, the features
    the camera saw, is the sender's), and one field keeps the message small.

    Raises:
        InputError: If ``counts`` and ``regions`` differ in length, the counts do not add up to
            the samples, a sample is negative or not finite, ``dt`` is not > 0, or
            ``approaching`` is neither empty nor one count per region.
    """
    if not msg.regions and not msg.counts and msg.samples.size == 0:
        return None
    if len(msg.regions) != len(msg.counts):
        text = (
            f"TauValues: {len(msg.regions)} regions but {len(msg.counts)} counts "
            "(expected one count per region)"
        )
        raise InputError(text)
    if sum(msg.counts) != msg.samples.size:
        text = f"TauValues: counts add up to {sum(msg.counts)}, samples hold {msg.samples.size}"
        raise InputError(text)
    if not (math.isfinite(msg.dt) and msg.dt > 0.0):
        text = f"TauValues.dt: expected a finite number of seconds > 0, got {msg.dt}"
        raise InputError(text)
    values = msg.samples.astype(np.float64)
    if not (np.isfinite(values).all() and (values >= 0.0).all()):
        text = "TauValues.samples: expected finite taus >= 0"
        raise InputError(text)
    if msg.approaching and len(msg.approaching) != len(msg.regions):
        text = (
            f"TauValues: {len(msg.regions)} regions but {len(msg.approaching)} approaching "
            "counts (expected one per region, or none)"
        )
        raise InputError(text)
    edges = np.cumsum((0, *msg.counts))
    per_region = tuple(values[a:b] for a, b in itertools.pairwise(edges))
    return FrameSamples(
        msg.regions,
        per_region,
        stamp_s=msg.stamp_s,
        dt_s=msg.dt,
        n_dropped=msg.unmeasured,
        approaching=msg.approaching,
    )


def taus_from_wire(msg: TauValuesData) -> RoiTaus:
    """A TauValues message as RoiTaus: a negative or non-finite value is missing (NaN).

    Counts do not cross the wire: they are zero.
    """
    return RoiTaus.from_wire(
        tau_fl=msg.tau_fl,
        tau_l=msg.tau_l,
        tau_c=msg.tau_c,
        tau_r=msg.tau_r,
        tau_fr=msg.tau_fr,
        stamp_s=msg.stamp_s,
    )


@dataclass(frozen=True)
class TwistData:
    """The two used fields of a geometry_msgs/Twist (all others are zero).

    Attributes:
        linear_x: Forward speed, m/s (``Command.speed_mps``).
        angular_z: Yaw rate, rad/s, positive = left (``Command.yaw_rate_radps``).
    """

    linear_x: float = 0.0
    angular_z: float = 0.0

    def __post_init__(self) -> None:
        for name in ("linear_x", "angular_z"):
            value = _as_float("TwistData", name, getattr(self, name))
            if not math.isfinite(value):
                msg = f"TwistData.{name}: expected a finite number, got {value}"
                raise InputError(msg)
            object.__setattr__(self, name, value)

    @classmethod
    def stop(cls) -> TwistData:
        """Zero speed, zero turn."""
        return cls(0.0, 0.0)

    @property
    def is_stop(self) -> bool:
        """Whether both fields are zero."""
        return self.linear_x == 0.0 and self.angular_z == 0.0


def command_to_twist(command: Command) -> TwistData:
    """A Command as a Twist: ``linear.x`` = speed_mps, ``angular.z`` = yaw_rate_radps."""
    return TwistData(linear_x=command.speed_mps, angular_z=command.yaw_rate_radps)

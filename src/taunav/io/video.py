"""Video files and image folders in (OpenCV's FFmpeg backend), H.264 MP4 out (PyAV).

Written videos are H.264 (High profile, yuv420p) in an MP4 with its index at the front
("faststart"): what browsers, Foxglove, VS Code and ordinary players show without a plug-in.
OpenCV's own MP4 writer only offers MPEG-4 Part 2 (``mp4v``), which browsers do not play.
"""

from __future__ import annotations

import math
from fractions import Fraction
from pathlib import Path
from typing import TYPE_CHECKING, Self

import av
import cv2
import numpy as np
import numpy.typing as npt

from taunav.errors import InputError
from taunav.io.atomic import new_temp_beside

if TYPE_CHECKING:
    import os
    from collections.abc import Iterator
    from types import TracebackType

__all__ = [
    "IMAGE_SUFFIXES",
    "VIDEO_CODEC",
    "VideoWriter",
    "iter_frames",
    "video_codec",
    "video_fps",
]

#: The codec every written video uses (FFmpeg's name).
VIDEO_CODEC = "h264"

#: File endings read as frames of an image folder, in name order.
IMAGE_SUFFIXES = frozenset({".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".pgm", ".ppm"})


def video_fps(path: str | os.PathLike[str]) -> float | None:
    """Frame rate a video file declares, or None when it declares none usable."""
    capture = cv2.VideoCapture(str(path))
    try:
        fps = float(capture.get(cv2.CAP_PROP_FPS)) if capture.isOpened() else 0.0
    finally:
        capture.release()
    return fps if math.isfinite(fps) and fps > 0.0 else None


def video_codec(path: str | os.PathLike[str]) -> str:
    """FFmpeg's name of the codec of a video file's first video stream (e.g. ``h264``).

    Raises:
        InputError: If the file cannot be opened or holds no video stream.
    """
    try:
        with av.open(str(path)) as container:
            streams = container.streams.video
            if not streams:
                msg = f"{path}: holds no video stream"
                raise InputError(msg)
            return str(streams[0].codec_context.name)
    except (OSError, av.FFmpegError) as exc:
        msg = f"{path}: cannot open as a video ({exc})"
        raise InputError(msg) from exc


def _image_files(folder: Path) -> list[Path]:
    return sorted(p for p in folder.iterdir() if p.suffix.lower() in IMAGE_SUFFIXES)


def iter_frames(
    path: str | os.PathLike[str], *, fps: float | None = None
) -> Iterator[tuple[npt.NDArray[np.generic], float]]:
    """Yield ``(frame, stamp_s)`` from a video file or a folder of images.

    Frames come as read (uint8 BGR or gray; uint16 for 16-bit images). Stamps are
    ``index / fps``: the rate is ``fps`` when given, else the video's own rate.

    Args:
        path: A video file (anything FFmpeg reads) or a folder of images (sorted by name).
        fps: Frame rate; required for an image folder, overrides a video's own rate.

    Raises:
        InputError: If the input is missing or unreadable, a folder holds no images or has no
            ``fps``, or ``fps`` is not a positive number.
    """
    source = Path(path)
    if fps is not None and not (math.isfinite(fps) and fps > 0.0):
        msg = f"--fps: expected a positive frame rate, got {fps}"
        raise InputError(msg)
    if not source.exists():
        msg = f"{source}: no such file or folder"
        raise InputError(msg)
    if source.is_dir():
        yield from _iter_folder(source, fps=fps)
    else:
        yield from _iter_video(source, fps=fps)


def _iter_folder(
    source: Path, *, fps: float | None
) -> Iterator[tuple[npt.NDArray[np.generic], float]]:
    files = _image_files(source)
    if not files:
        msg = f"{source}: folder holds no images ({', '.join(sorted(IMAGE_SUFFIXES))})"
        raise InputError(msg)
    if fps is None:
        msg = f"{source}: an image folder needs a frame rate (--fps)"
        raise InputError(msg)
    for index, file in enumerate(files):
        frame = cv2.imread(str(file), cv2.IMREAD_UNCHANGED)
        if frame is None:
            msg = f"{file}: cannot read as an image"
            raise InputError(msg)
        yield np.asarray(frame), index / fps


def _iter_video(
    source: Path, *, fps: float | None
) -> Iterator[tuple[npt.NDArray[np.generic], float]]:
    rate = fps if fps is not None else video_fps(source)
    capture = cv2.VideoCapture(str(source))
    if not capture.isOpened():
        capture.release()
        msg = f"{source}: cannot open as a video"
        raise InputError(msg)
    if rate is None:
        capture.release()
        msg = f"{source}: the video declares no frame rate; give one with --fps"
        raise InputError(msg)
    index = 0
    try:
        while True:
            ok, frame = capture.read()
            if not ok:
                break
            yield np.asarray(frame), index / rate
            index += 1
    finally:
        capture.release()
    if index == 0:
        msg = f"{source}: no frame could be decoded"
        raise InputError(msg)


class VideoWriter:
    """H.264 MP4 writer (PyAV's libx264) that leaves either a whole file or nothing.

    Frames go to a temporary file beside ``path``; closing without an exception renames it
    onto ``path``. Gray frames are written as gray (the encoder stores yuv420p). Every frame
    must have ``size_px``; an odd width or height is padded by one black column or row,
    because yuv420p halves both for its colour planes.

    Args:
        path: Destination ``.mp4``.
        fps: Frame rate of the file.
        size_px: (width, height) of every frame.
        crf: x264's constant rate factor: 0 lossless, 23 its default, 51 worst.
    """

    def __init__(
        self,
        path: str | os.PathLike[str],
        *,
        fps: float,
        size_px: tuple[int, int],
        crf: int = 23,
    ) -> None:
        if not (math.isfinite(fps) and fps > 0.0):
            msg = f"VideoWriter fps: expected a positive frame rate, got {fps}"
            raise InputError(msg)
        width, height = size_px
        if width <= 0 or height <= 0:
            msg = f"VideoWriter size_px: expected positive (width, height), got {size_px}"
            raise InputError(msg)
        if not 0 <= crf <= 51:
            msg = f"VideoWriter crf: expected 0..51, got {crf}"
            raise InputError(msg)
        self.path = Path(path)
        self.size_px = (int(width), int(height))
        self._tmp = new_temp_beside(self.path, suffix=".mp4")
        # Container time base from the rate; 1001 covers the NTSC rates (29.97 = 30000/1001).
        rate = Fraction(fps).limit_denominator(1001)
        try:
            self._container = av.open(
                str(self._tmp), mode="w", format="mp4", options={"movflags": "+faststart"}
            )
            stream = self._container.add_stream("libx264", rate=rate)
            stream.width = self.size_px[0] + self.size_px[0] % 2
            stream.height = self.size_px[1] + self.size_px[1] % 2
            stream.pix_fmt = "yuv420p"
            stream.options = {"crf": str(crf), "preset": "veryfast"}
        except (OSError, av.FFmpegError) as exc:
            self._tmp.unlink(missing_ok=True)
            msg = f"{self.path}: cannot open an H.264 MP4 writer ({exc})"
            raise InputError(msg) from exc
        self._stream = stream
        self._frame_period = 1 / rate
        self.frames_written = 0

    def write(self, frame: npt.NDArray[np.uint8]) -> None:
        """Append one uint8 frame, gray (H, W) or BGR (H, W, 3)."""
        image: npt.NDArray[np.uint8] = np.asarray(frame)
        if image.dtype != np.uint8:
            msg = f"VideoWriter.write: expected uint8 frames, got {image.dtype}"
            raise InputError(msg)
        if image.ndim not in (2, 3) or (image.ndim == 3 and image.shape[2] != 3):
            msg = f"VideoWriter.write: expected (H, W) or (H, W, 3), got {image.shape}"
            raise InputError(msg)
        if (image.shape[1], image.shape[0]) != self.size_px:
            msg = (
                f"VideoWriter.write: frame is {image.shape[1]}x{image.shape[0]}, "
                f"the video is {self.size_px[0]}x{self.size_px[1]}"
            )
            raise InputError(msg)
        pad_x = self._stream.width - image.shape[1]
        pad_y = self._stream.height - image.shape[0]
        if pad_x or pad_y:
            image = np.asarray(cv2.copyMakeBorder(image, 0, pad_y, 0, pad_x, cv2.BORDER_CONSTANT))
        pixel_format = "gray" if image.ndim == 2 else "bgr24"
        video_frame = av.VideoFrame.from_ndarray(np.ascontiguousarray(image), format=pixel_format)
        video_frame.pts = self.frames_written
        video_frame.time_base = self._frame_period
        for packet in self._stream.encode(video_frame):
            self._container.mux(packet)
        self.frames_written += 1

    def close(self, *, keep: bool = True) -> None:
        """Finish the file; rename it onto ``path`` if ``keep`` and frames were written.

        The temporary file is removed in every other case, also when flushing fails.
        """
        try:
            try:
                if keep and self.frames_written > 0:
                    for packet in self._stream.encode(None):  # flush the delayed frames
                        self._container.mux(packet)
            finally:
                self._container.close()
            if keep and self.frames_written > 0:
                self._tmp.replace(self.path)
        finally:
            self._tmp.unlink(missing_ok=True)

    def __enter__(self) -> Self:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close(keep=exc_type is None)

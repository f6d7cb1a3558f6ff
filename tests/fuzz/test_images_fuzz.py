"""Fuzzing the frame decoders: sensor_msgs/Image fields and CompressedImage bytes.

:mod:`taunav.io.images` decodes what live ROS messages and bags carry; whatever the fields
say, the answer is a uint8 (H, W) frame of the stated size or an InputError.
"""

from __future__ import annotations

from types import SimpleNamespace
from typing import Any

import cv2
import numpy as np
import pytest
from hypothesis import strategies as st

from taunav.errors import InputError, TaunavError
from taunav.io.images import SUPPORTED_ENCODINGS, decode_compressed, decode_image
from tests.fuzz.support import fuzz

_BYTES_PER_PIXEL = {"mono8": 1, "8uc1": 1, "mono16": 2, "16uc1": 2, "bgr8": 3, "8uc3": 3,
                    "rgb8": 3, "bgra8": 4, "rgba8": 4}  # fmt: skip


@st.composite
def image_fields(draw: st.DrawFn) -> SimpleNamespace:
    """Image fields that mostly agree (so decoding is reached) and sometimes do not."""
    encoding = draw(st.sampled_from([*SUPPORTED_ENCODINGS, "MONO8", " bgr8", "yuv422", ""]))
    height = draw(st.integers(-2, 9))
    width = draw(st.integers(-2, 9))
    pixel = _BYTES_PER_PIXEL.get(encoding.strip().lower(), 1)
    step = max(0, width) * pixel + draw(st.sampled_from([0, 0, 0, 1, 3, -1]))
    size = max(0, step) * max(0, height) + draw(st.sampled_from([0, 0, 0, -1, 1, 7]))
    data = draw(st.binary(min_size=max(0, size), max_size=max(0, size)))
    as_array = draw(st.booleans())
    return SimpleNamespace(
        height=height, width=width, encoding=encoding, step=step,
        is_bigendian=draw(st.booleans()),
        data=np.frombuffer(data, dtype=np.uint8) if as_array else data,
    )  # fmt: skip


def _decode(fields: Any) -> None:
    try:
        frame = decode_image(fields, where="fuzz")
    except TaunavError:
        return
    assert frame.dtype == np.uint8
    assert frame.shape == (fields.height, fields.width)


test_image_fields, test_image_fields_deep = fuzz(image_fields())(_decode)


def _png(data: bytes) -> bytes:
    ok, encoded = cv2.imencode(".png", np.frombuffer(data.ljust(12, b"\0"), np.uint8).reshape(3, 4))
    assert ok
    return encoded.tobytes()


@st.composite
def compressed_bytes(draw: st.DrawFn) -> bytes:
    """Random bytes, and real PNG/JPEG files truncated or with bytes flipped."""
    kind = draw(st.sampled_from(["random", "png", "jpeg"]))
    if kind == "random":
        return draw(st.binary(max_size=200))
    pixels = np.frombuffer(draw(st.binary(min_size=48, max_size=48)), np.uint8).reshape(6, 8)
    ok, encoded = cv2.imencode(f".{kind}", pixels)
    assert ok
    blob = bytearray(encoded.tobytes())
    for _ in range(draw(st.integers(0, 4))):
        index = draw(st.integers(0, len(blob) - 1))
        blob[index] = draw(st.integers(0, 255))
    return bytes(blob[: draw(st.integers(0, len(blob)))])


def _decode_compressed(blob: bytes) -> None:
    try:
        frame = decode_compressed(SimpleNamespace(format="png", data=blob), where="fuzz")
    except TaunavError:
        return
    assert frame.dtype == np.uint8
    assert frame.ndim == 2


test_compressed, test_compressed_deep = fuzz(compressed_bytes())(_decode_compressed)


def test_short_data_is_refused_with_the_byte_counts() -> None:
    # 2x2 mono8, step 2: 4 bytes expected, 3 given.
    fields = SimpleNamespace(height=2, width=2, encoding="mono8", step=2, is_bigendian=False,
                             data=b"\0\0\0")  # fmt: skip
    with pytest.raises(InputError, match=r"expected step x height = 2 x 2 = 4 bytes, got 3"):
        decode_image(fields, where="fuzz")


def test_a_png_decodes_to_its_pixels() -> None:
    # The fuzzer's seed case: a real PNG round-trips, so the strategy reaches the decoder.
    blob = _png(bytes(range(12)))
    frame = decode_compressed(SimpleNamespace(format="png", data=blob), where="fuzz")
    assert frame.tolist() == [[0, 1, 2, 3], [4, 5, 6, 7], [8, 9, 10, 11]]

"""Wire conversions of taunav.ros.convert: images, OpticalFlow, TauValues, Twist, stamps."""

from __future__ import annotations

import array
import math
from dataclasses import replace

import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from taunav import Command, FlowField, InputError, RoiTaus
from taunav.perception import FrameSamples
from taunav.ros.convert import samples_from_wire
from taunav.ros.core import (
    CompressedImageData,
    ImageData,
    OpticalFlowData,
    TauValuesData,
    TwistData,
    array_to_image,
    command_to_twist,
    compressed_to_array,
    flow_from_wire,
    flow_to_wire,
    image_to_array,
    join_stamp,
    split_stamp,
    taus_from_wire,
    taus_to_wire,
)

NAN = math.nan


def gray(height: int = 6, width: int = 5) -> np.ndarray:
    return (np.arange(height * width, dtype=np.uint8) * 7).reshape(height, width)


# -- images ----------------------------------------------------------------------------------


def test_mono8_pin_and_zero_copy() -> None:
    # 2 x 3 mono8, unpadded: the pixels are the bytes, row-major.
    msg = ImageData(1.0, 2, 3, "mono8", 3, bytes([1, 2, 3, 4, 5, 6]))
    frame = image_to_array(msg)
    assert frame.dtype == np.uint8
    assert frame.tolist() == [[1, 2, 3], [4, 5, 6]]


def test_padded_rows_are_skipped() -> None:
    # step 5 > width 3: two padding bytes (99) end every row and never reach the frame.
    data = bytes([1, 2, 3, 99, 99, 4, 5, 6, 99, 99])
    frame = image_to_array(ImageData(0.0, 2, 3, "mono8", 5, data))
    assert frame.tolist() == [[1, 2, 3], [4, 5, 6]]
    assert frame.flags.c_contiguous


def test_colour_encodings_use_opencv_gray_weights() -> None:
    rng = np.random.default_rng(1)
    bgr = rng.integers(0, 256, size=(4, 7, 3), dtype=np.uint8)
    expected = cv2.cvtColor(bgr, cv2.COLOR_BGR2GRAY)
    as_bgr = ImageData(0.0, 4, 7, "bgr8", 21, bgr.tobytes())
    as_rgb = ImageData(0.0, 4, 7, "rgb8", 21, bgr[:, :, ::-1].tobytes())
    np.testing.assert_array_equal(image_to_array(as_bgr), expected)
    np.testing.assert_array_equal(image_to_array(as_rgb), expected)


def test_mono16_pin_little_and_big_endian() -> None:
    # Fixed scale 255 / 65535: 0 -> 0, 257 k -> k exactly, 65535 -> 255.
    values = np.array([[0, 257, 257 * 100, 65535]], dtype=np.uint16)
    little = ImageData(0.0, 1, 4, "mono16", 8, values.astype("<u2").tobytes())
    big = ImageData(0.0, 1, 4, "mono16", 8, values.astype(">u2").tobytes(), is_bigendian=True)
    assert image_to_array(little).tolist() == [[0, 1, 100, 255]]
    assert image_to_array(big).tolist() == [[0, 1, 100, 255]]


def test_mono16_with_padding() -> None:
    values = np.array([[257, 514], [771, 1028]], dtype="<u2")
    padded = np.zeros((2, 6), dtype=np.uint8)  # 4 bytes of pixels + 2 of padding per row
    padded[:, :4] = values.view(np.uint8).reshape(2, 4)
    frame = image_to_array(ImageData(0.0, 2, 2, "mono16", 6, padded.tobytes()))
    assert frame.tolist() == [[1, 2], [3, 4]]


def test_rclpy_and_rospy_data_types_are_accepted() -> None:
    # rclpy gives uint8[] as array.array('B'), rospy as bytes; numpy arrays work too.
    for data in (array.array("B", [1, 2, 3, 4]), bytearray([1, 2, 3, 4]), np.arange(1, 5)):
        msg = ImageData(
            0.0, 2, 2, "mono8", 2, data.astype(np.uint8) if isinstance(data, np.ndarray) else data
        )
        assert image_to_array(msg).tolist() == [[1, 2], [3, 4]]


@pytest.mark.parametrize("encoding", ["yuv422", "bayer_rggb8", "32FC1", ""])
def test_unknown_encoding_is_named(encoding: str) -> None:
    with pytest.raises(InputError, match="encoding") as info:
        image_to_array(ImageData(0.0, 2, 2, encoding, 2, bytes(4)))
    assert repr(encoding) in str(info.value)
    assert "mono8" in str(info.value)  # says what is expected


@pytest.mark.parametrize(
    ("height", "width", "step", "size"),
    [(2, 3, 2, 6), (2, 3, 3, 5), (2, 3, 3, 7), (0, 3, 3, 0), (2, 0, 0, 0), (2, 3, 4, 6)],
)
def test_step_and_size_must_agree(height: int, width: int, step: int, size: int) -> None:
    with pytest.raises(InputError, match=r"step|size"):
        image_to_array(ImageData(0.0, height, width, "mono8", step, bytes(size)))


@settings(max_examples=60, deadline=None)
@given(
    height=st.integers(1, 9),
    width=st.integers(1, 9),
    pad=st.integers(0, 5),
    encoding=st.sampled_from(["mono8", "bgr8", "rgb8", "mono16"]),
    seed=st.integers(0, 2**16),
)
def test_array_to_image_round_trip(
    height: int, width: int, pad: int, encoding: str, seed: int
) -> None:
    frame = np.random.default_rng(seed).integers(0, 256, size=(height, width), dtype=np.uint8)
    bytes_per_pixel = {"mono8": 1, "bgr8": 3, "rgb8": 3, "mono16": 2}[encoding]
    msg = array_to_image(
        frame, stamp_s=2.5, frame_id="cam", encoding=encoding, step=width * bytes_per_pixel + pad
    )
    assert (msg.height, msg.width, msg.encoding, msg.frame_id) == (height, width, encoding, "cam")
    assert len(msg.data) == msg.step * height
    # gray -> any encoding -> gray is exact (equal channels convert back to themselves).
    np.testing.assert_array_equal(image_to_array(msg), frame)


def test_array_to_image_keeps_colour_for_bgr8() -> None:
    bgr = np.zeros((2, 2, 3), dtype=np.uint8)
    bgr[..., 2] = 200  # pure red
    msg = array_to_image(bgr, stamp_s=0.0, encoding="bgr8")
    assert np.frombuffer(msg.data, dtype=np.uint8).reshape(2, 2, 3)[0, 0].tolist() == [0, 0, 200]
    with pytest.raises(InputError, match="encoding"):
        array_to_image(bgr, stamp_s=0.0, encoding="yuv422")
    with pytest.raises(InputError, match="step"):
        array_to_image(bgr, stamp_s=0.0, encoding="bgr8", step=5)


def test_compressed_png_round_trip_and_garbage() -> None:
    frame = gray(12, 10)
    ok, png = cv2.imencode(".png", frame)
    assert ok
    np.testing.assert_array_equal(
        compressed_to_array(CompressedImageData(0.0, "png", png.tobytes())), frame
    )
    with pytest.raises(InputError, match="cannot be decoded"):
        compressed_to_array(CompressedImageData(0.0, "jpeg", b"not a jpeg"))
    with pytest.raises(InputError, match="cannot be decoded"):
        compressed_to_array(CompressedImageData(0.0, "jpeg", b""))


# -- OpticalFlow -----------------------------------------------------------------------------


def field(n: int = 4) -> FlowField:
    x = np.linspace(10.0, 700.0, n)
    return FlowField(752, 480, 1 / 60, x, x / 2, x - 376, x / 4 - 100, stamp_s=12.5)


def test_flow_round_trip_at_float32_precision() -> None:
    original = field()
    wire = flow_to_wire(original, frame_id="front_camera")
    assert wire.x.dtype == np.float32
    assert (wire.height, wire.width, wire.frame_id, wire.stamp_s) == (
        480,
        752,
        "front_camera",
        12.5,
    )
    back = flow_from_wire(wire)
    assert back.dt_s == pytest.approx(1 / 60, rel=1e-7)
    for name in ("x_px", "y_px", "vx_pxps", "vy_pxps"):
        np.testing.assert_allclose(getattr(back, name), getattr(original, name), rtol=1e-6)


def test_flow_from_wire_drops_non_finite_features() -> None:
    wire = OpticalFlowData(
        1.0, "", 10, 10, 0.1, [1, NAN, 3], [1, 2, 3], [1, 1, math.inf], [0, 0, 0]
    )
    back = flow_from_wire(wire)
    assert back.x_px.tolist() == [1.0]


@pytest.mark.parametrize(
    ("changes", "match"),
    [
        ({"x": [1.0, 2.0]}, "one length"),
        ({"dt": 0.0}, "dt"),
        ({"dt": NAN}, "dt"),
        ({"width": 0}, "size"),
        ({"stamp_s": NAN}, "stamp"),
    ],
)
def test_flow_from_wire_rejects_bad_messages(changes: dict[str, object], match: str) -> None:
    fields = dict(stamp_s=1.0, frame_id="", height=10, width=10, dt=0.1, x=[1.0], y=[1.0],
                  vx=[1.0], vy=[1.0])  # fmt: skip
    fields.update(changes)
    with pytest.raises(InputError, match=match):
        flow_from_wire(OpticalFlowData(**fields))  # type: ignore[arg-type]


# -- TauValues, Twist, stamps ----------------------------------------------------------------


def test_taus_to_wire_marks_missing_with_minus_one() -> None:
    taus = RoiTaus(far_left=1.0, left=NAN, centre=3.0, right=4.0, far_right=5.0, stamp_s=7.0)
    wire = taus_to_wire(taus, height=480, width=752, frame_id="cam")
    assert (wire.tau_fl, wire.tau_l, wire.tau_c, wire.tau_r, wire.tau_fr) == (
        1.0,
        -1.0,
        3.0,
        4.0,
        5.0,
    )
    assert (wire.stamp_s, wire.height, wire.width, wire.frame_id) == (7.0, 480, 752, "cam")
    back = taus_from_wire(wire)
    np.testing.assert_array_equal(back.as_array(), taus.as_array())
    assert back.stamp_s == 7.0


def test_taus_from_wire_treats_negative_and_non_finite_as_missing() -> None:
    wire = TauValuesData(
        0.0, "", 1, 1, tau_fl=-1.0, tau_fr=math.inf, tau_l=NAN, tau_r=-0.5, tau_c=2.0
    )
    assert taus_from_wire(wire).valid() == (False, False, True, False, False)


def test_command_to_twist_and_twist_validation() -> None:
    assert command_to_twist(Command(0.5, -0.25)) == TwistData(linear_x=0.5, angular_z=-0.25)
    assert TwistData.stop().is_stop
    with pytest.raises(InputError, match="finite"):
        TwistData(NAN, 0.0)


def test_stamps_split_and_join() -> None:
    # 1.5 s = 1 s + 500 000 000 ns; a ROS wall-clock stamp keeps sub-microsecond precision.
    assert split_stamp(1.5) == (1, 500_000_000)
    assert join_stamp(1, 500_000_000) == 1.5
    sec, nanosec = split_stamp(join_stamp(1_700_000_000, 123_456_789))
    assert sec == 1_700_000_000
    assert abs(nanosec - 123_456_789) < 500
    with pytest.raises(InputError, match="stamp"):
        split_stamp(-1.0)


def test_message_fields_are_coerced_or_rejected_clearly() -> None:
    msg = ImageData(np.float64(1.0), np.int64(2), 2.0, "mono8", 2, bytes(4))  # type: ignore[arg-type]
    assert (msg.width, type(msg.width)) == (2, int)
    with pytest.raises(InputError, match=r"ImageData\.height"):
        ImageData(0.0, 2.5, 2, "mono8", 2, bytes(4))  # type: ignore[arg-type]
    with pytest.raises(InputError, match=r"ImageData\.data"):
        ImageData(0.0, 2, 2, "mono8", 2, 1.5)  # type: ignore[arg-type]


# -- TauValues: the features without a sample (unmeasured) -----------------------------------


def test_approaching_counts_must_match_the_regions() -> None:
    # Two regions, three approaching counts: the receiver cannot tell whose they are.
    wire = TauValuesData(stamp_s=1.0, frame_id="", height=120, width=188, tau_fl=-1.0,
                         tau_fr=-1.0, tau_l=-1.0, tau_r=-1.0, tau_c=-1.0, dt=0.05,
                         regions=("left", "right"), counts=(1, 0),
                         samples=np.array([2.0], np.float32), approaching=(1, 0, 0))  # fmt: skip
    with pytest.raises(InputError, match="2 regions but 3 approaching"):
        samples_from_wire(wire)
    # None at all (an older sender): not measured, the controller sees no cue.
    older = replace(wire, approaching=())
    back = samples_from_wire(older)
    assert back is not None
    assert back.approaching == ()


REFERENCE_NAMES = ("far_left", "left", "centre", "right", "far_right")


def test_samples_round_trip_keeps_the_features_the_camera_saw() -> None:
    # 3 + 0 + 2 + 1 + 0 = 6 taus, 4 features of zero flow and 2 outside every region: the
    # wire says unmeasured = 4 + 2 = 6, and the receiver sees n_seen = 6 + 6 = 12 as sent.
    taus = tuple(np.asarray(v, dtype=np.float64) for v in
                 ([1.0, 2.0, 3.0], [], [0.5, 4.0], [2.5], []))  # fmt: skip
    sent = FrameSamples(REFERENCE_NAMES, taus, stamp_s=5.0, dt_s=0.0625, n_dropped=4, n_outside=2,
                        approaching=(0, 2, 1, 0, 0))  # fmt: skip
    wire = taus_to_wire(RoiTaus.missing(stamp_s=5.0), height=120, width=188, samples=sent)
    assert (wire.counts, wire.unmeasured) == ((3, 0, 2, 1, 0), 6)
    assert wire.approaching == (0, 2, 1, 0, 0)
    back = samples_from_wire(wire)
    assert back is not None
    assert back.n_seen == sent.n_seen == 12
    assert back.approaching == (0, 2, 1, 0, 0)  # the movers' cue crosses the wire as sent
    # One field carries the sum: the receiver counts all of them as undefined taus.
    assert (back.n_dropped, back.n_outside) == (6, 0)
    assert back.counts == sent.counts
    for got, want in zip(back.taus_s, sent.taus_s, strict=True):
        np.testing.assert_array_equal(got, want)


def test_a_still_view_is_seen_on_the_wire_not_blind() -> None:
    # Every feature still (zero flow: no tau): no sample, but 7 features seen.
    still = FrameSamples(REFERENCE_NAMES, tuple(np.zeros(0) for _ in REFERENCE_NAMES),
                         stamp_s=1.0, dt_s=1 / 30, n_dropped=7)  # fmt: skip
    back = samples_from_wire(taus_to_wire(RoiTaus.missing(stamp_s=1.0), height=120, width=188,
                                          samples=still))  # fmt: skip
    assert back is not None
    assert (sum(back.counts), back.n_seen) == (0, 7)
    # Without samples the field is 0, and a message with none decodes to none.
    bare = taus_to_wire(RoiTaus.missing(stamp_s=1.0), height=120, width=188)
    assert bare.unmeasured == 0
    assert samples_from_wire(bare) is None


@pytest.mark.parametrize("value", [-1, 2**32, 2.5, "many", None, math.nan])
def test_unmeasured_must_be_a_uint32_count(value: object) -> None:
    with pytest.raises(InputError, match=r"TauValuesData\.unmeasured"):
        TauValuesData(0.0, "", 1, 1, tau_fl=-1.0, tau_fr=-1.0, tau_l=-1.0, tau_r=-1.0,
                      tau_c=-1.0, unmeasured=value)  # type: ignore[arg-type]  # fmt: skip


@pytest.mark.parametrize(
    ("value", "expected"), [(np.uint32(5), 5), (3.0, 3), (2**32 - 1, 2**32 - 1)]
)
def test_unmeasured_is_coerced_to_int(value: object, expected: int) -> None:
    msg = TauValuesData(0.0, "", 1, 1, tau_fl=-1.0, tau_fr=-1.0, tau_l=-1.0, tau_r=-1.0,
                        tau_c=-1.0, unmeasured=value)  # type: ignore[arg-type]  # fmt: skip
    assert (msg.unmeasured, type(msg.unmeasured)) == (expected, int)

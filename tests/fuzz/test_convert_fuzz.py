"""Fuzzing the ROS message conversions (taunav.ros.convert): pure functions, no middleware.

Whatever an adapter copies out of a message (any field may hold any value a middleware or a
corrupt bag could put there), building the ``*Data`` record and converting it gives a valid,
NaN-free result or an InputError.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest
from hypothesis import strategies as st

from taunav.errors import InputError, TaunavError
from taunav.ros.convert import (
    CompressedImageData,
    ImageData,
    OpticalFlowData,
    TauValuesData,
    TwistData,
    compressed_to_array,
    flow_from_wire,
    image_to_array,
    join_stamp,
    samples_from_wire,
    split_stamp,
    taus_from_wire,
)
from tests.fuzz.support import fuzz, no_nan, scalars

numbers = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(min_value=-(2**1100), max_value=2**1100),  # beyond float's range too
    st.sampled_from([True, "1.5", "x", None, np.float32(2.5), np.int64(-3)]),
)
number_lists = st.one_of(
    st.lists(numbers, max_size=6),
    st.lists(st.floats(width=32, allow_nan=True), max_size=6).map(
        lambda values: np.array(values, dtype=np.float32)
    ),
    scalars,
)


def _twist(linear: Any, angular: Any) -> None:
    try:
        twist = TwistData(linear, angular)
    except TaunavError:
        return
    assert math.isfinite(twist.linear_x)
    assert math.isfinite(twist.angular_z)


test_twist, test_twist_deep = fuzz(numbers, numbers)(_twist)


def _stamps(stamp: Any) -> None:
    try:
        sec, nanosec = split_stamp(stamp)
    except TaunavError:
        return
    assert 0 <= nanosec < 1_000_000_000
    assert sec >= 0
    assert abs(join_stamp(sec, nanosec) - float(stamp)) <= max(1e-9, abs(float(stamp)) * 1e-15)


test_stamps, test_stamps_deep = fuzz(numbers)(_stamps)


def _image(height: Any, width: Any, step: Any, encoding: str, data: Any) -> None:
    try:
        frame = image_to_array(ImageData(stamp_s=1.0, height=height, width=width,
                                         encoding=encoding, step=step, data=data))  # fmt: skip
    except TaunavError:
        return
    assert frame.dtype == np.uint8


test_image, test_image_deep = fuzz(
    st.one_of(st.integers(-1, 4), numbers), st.one_of(st.integers(-1, 4), numbers),
    st.one_of(st.integers(-1, 12), numbers),
    st.sampled_from(["mono8", "bgr8", "mono16", "rgba8", "bayer_rggb8"]),
    st.one_of(st.binary(max_size=40), st.lists(st.integers(-1, 300), max_size=8), scalars),
)(_image)  # fmt: skip


def _compressed(data: Any) -> None:
    try:
        frame = compressed_to_array(CompressedImageData(stamp_s=0.0, format="jpeg", data=data))
    except TaunavError:
        return
    assert frame.dtype == np.uint8


test_compressed, test_compressed_deep = fuzz(
    st.one_of(st.binary(max_size=64), st.lists(st.integers(-1, 300), max_size=8), scalars)
)(_compressed)


def _flow(stamp: Any, height: Any, width: Any, dt: Any, x: Any, y: Any, vx: Any,
          vy: Any) -> None:  # fmt: skip
    try:
        field = flow_from_wire(
            OpticalFlowData(
                stamp_s=stamp,
                frame_id="cam",
                height=height,
                width=width,
                dt=dt,
                x=x,
                y=y,
                vx=vx,
                vy=vy,
            )
        )
    except TaunavError:
        return
    for array in (field.x_px, field.y_px, field.vx_pxps, field.vy_pxps):
        assert np.isfinite(array).all()
    assert math.isfinite(field.dt_s)
    assert field.dt_s > 0


test_flow, test_flow_deep = fuzz(
    numbers, st.one_of(st.integers(-1, 500), numbers), st.one_of(st.integers(-1, 500), numbers),
    numbers, number_lists, number_lists, number_lists, number_lists,
)(_flow)  # fmt: skip


def _taus(values: list[Any], dt: Any, regions: Any, counts: Any, samples: Any) -> None:
    try:
        fl, fr, left, right, centre = values
        msg = TauValuesData(1.0, "cam", 120, 188, tau_fl=fl, tau_fr=fr, tau_l=left, tau_r=right,
                            tau_c=centre, dt=dt, regions=regions, counts=counts,
                            samples=samples)  # fmt: skip
    except TaunavError:
        return
    taus = taus_from_wire(msg)
    assert all(math.isnan(v) or v >= 0.0 for v in taus.as_array())  # NaN = missing, by design
    try:
        frame = samples_from_wire(msg)
    except TaunavError:
        return
    if frame is not None:
        no_nan(list(frame.taus_s))
        assert sum(len(t) for t in frame.taus_s) == msg.samples.size


test_taus, test_taus_deep = fuzz(
    st.lists(numbers, min_size=5, max_size=5), numbers,
    st.one_of(st.lists(st.sampled_from(["far_left", "left", "centre", "right", "far_right",
                                        "x"]), max_size=5), scalars),
    st.one_of(st.lists(st.one_of(st.integers(-3, 4), numbers), max_size=5), scalars),
    number_lists,
)(_taus)  # fmt: skip


# -- found by the fuzzers ------------------------------------------------------------------


def test_a_number_beyond_float_range_is_an_input_error() -> None:
    # float(10**400) raises OverflowError, which the field check did not catch.
    with pytest.raises(InputError, match=r"TwistData.linear_x: expected a number"):
        TwistData(10**400, 0.0)


@pytest.mark.parametrize("stamp", [None, "x", 10**400])
def test_a_stamp_that_is_no_number_is_an_input_error(stamp: Any) -> None:
    # float() of these raised TypeError, ValueError and OverflowError out of split_stamp.
    with pytest.raises(InputError, match=r"stamp_s: expected a finite time >= 0 s"):
        split_stamp(stamp)


@pytest.mark.parametrize("data", [2**40, 7, 1.5, np.int64(3)])
def test_a_number_in_the_data_field_is_refused_not_allocated(data: Any) -> None:
    # bytes(2**40) is a terabyte of zeros: the fuzzer's first such case was killed by the OOM
    # killer at 23 GB. A number is no byte buffer.
    with pytest.raises(InputError, match=r"ImageData.data: expected bytes, got"):
        ImageData(stamp_s=0.0, height=1, width=1, encoding="mono8", step=1, data=data)


def test_a_list_of_byte_values_is_still_data() -> None:
    image = ImageData(stamp_s=0.0, height=1, width=2, encoding="mono8", step=2, data=[7, 9])  # type: ignore[arg-type]  # what an adapter may copy
    assert image_to_array(image).tolist() == [[7, 9]]

"""The ROS 1 adapter's field copies, with rospy's real message classes (no master needed)."""

from __future__ import annotations

import io
import math
from typing import Any

import numpy as np
import pytest

pytest.importorskip(
    "rospy",
    reason="ROS 1 (rospy) is not importable in this Python; run scripts/setup_ros1.sh and "
    "use .venv-ros1/bin/pytest",
)

from taunav.ros.core import (  # only after the rospy check
    ImageData,
    OpticalFlowData,
    TauValuesData,
    TwistData,
    array_to_image,
    image_to_array,
    taus_from_wire,
)
from taunav.ros.ros1 import messages, nodes, runtime

pytestmark = pytest.mark.ros1


@pytest.fixture(scope="module")
def api(tmp_path_factory: pytest.TempPathFactory) -> Any:
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("TAUNAV_ROS1_MSG_CACHE", str(tmp_path_factory.mktemp("msg-cache")))
        return runtime.load_api()


def _wire(msg: Any, cls: Any) -> Any:
    """``msg`` after a trip through its serialised bytes, as a subscriber would get it."""
    buffer = io.BytesIO()
    msg.serialize(buffer)
    return cls().deserialize(buffer.getvalue())


def test_a_padded_image_survives_the_wire_pixel_for_pixel(api: Any) -> None:
    rng = np.random.default_rng(1)
    frame = rng.integers(0, 256, size=(6, 5), dtype=np.uint8)
    # 5 pixels a row padded to 8 bytes: what a camera driver with 8-byte row alignment sends.
    data = array_to_image(frame, stamp_s=1234.25, frame_id="cam", step=8)
    msg = _wire(messages.image_to_ros(api, data), api.image)
    assert (msg.width, msg.height, msg.step, len(msg.data)) == (5, 6, 8, 48)
    back = nodes.image_from_ros(msg)
    assert back == data
    np.testing.assert_array_equal(image_to_array(back), frame)


def test_stamps_cross_the_wire_to_the_nanosecond(api: Any) -> None:
    # 1234 s + 1 ns: float seconds hold it (2^-52 * 1234 ~ 3e-13 s), so does (secs, nsecs).
    data = TauValuesData(1234.000000001, "cam", 120, 188, 1.0, 2.0, 3.0, 4.0, 5.0)
    msg = _wire(messages.taus_to_ros(api, data), api.tau_values)
    assert (msg.header.stamp.secs, msg.header.stamp.nsecs) == (1234, 1)
    assert nodes.taus_from_ros(msg).stamp_s == 1234.000000001


def test_flow_round_trip_keeps_float32_arrays_exactly(api: Any) -> None:
    rng = np.random.default_rng(2)
    x, y, vx, vy = (rng.normal(100.0, 30.0, size=11).astype(np.float32) for _ in range(4))
    data = OpticalFlowData(5.5, "cam", 480, 752, 1 / 60, x, y, vx, vy)
    msg = _wire(messages.flow_to_ros(api, data), api.optical_flow)
    back = nodes.flow_from_ros(msg)
    assert (back.stamp_s, back.frame_id, back.height, back.width) == (5.5, "cam", 480, 752)
    assert back.dt == pytest.approx(1 / 60, rel=1e-7)  # a float32 on the wire
    for name in ("x", "y", "vx", "vy"):
        np.testing.assert_array_equal(getattr(back, name), getattr(data, name))


def test_missing_regions_stay_minus_one_on_the_wire_and_nan_after(api: Any) -> None:
    data = TauValuesData(1.0, "", 120, 188, tau_fl=-1.0, tau_fr=2.5, tau_l=-1.0, tau_r=1.25,
                         tau_c=-1.0)  # fmt: skip
    msg = _wire(messages.taus_to_ros(api, data), api.tau_values)
    assert (msg.tau_fl, msg.tau_l, msg.tau_c) == (-1.0, -1.0, -1.0)
    taus = taus_from_wire(nodes.taus_from_ros(msg))
    assert math.isnan(taus.far_left)
    assert math.isnan(taus.centre)
    assert (taus.far_right, taus.right) == (2.5, 1.25)  # exact in float32


def test_twist_carries_speed_and_yaw_rate_and_nothing_else(api: Any) -> None:
    msg = _wire(messages.twist_to_ros(api, TwistData(0.5, -0.25)), api.twist)
    assert (msg.linear.x, msg.angular.z) == (0.5, -0.25)
    assert (msg.linear.y, msg.linear.z, msg.angular.x, msg.angular.y) == (0.0, 0.0, 0.0, 0.0)


def test_compressed_image_fields_are_copied(api: Any) -> None:
    msg = api.compressed_image(format="jpeg", data=b"\xff\xd8\xff")
    msg.header.stamp = api.rospy.Time(3, 0)
    data = nodes.compressed_from_ros(msg)
    assert (data.stamp_s, data.format, data.data) == (3.0, "jpeg", b"\xff\xd8\xff")


def test_an_image_with_a_broken_field_is_a_clean_error_not_a_crash(api: Any) -> None:
    msg = messages.image_to_ros(api, array_to_image(np.zeros((2, 2), np.uint8), stamp_s=1.0))
    msg.height = "two"
    with pytest.raises(nodes.InputError, match=r"ImageData\.height"):
        nodes.image_from_ros(msg)


def test_the_image_input_drops_an_unreadable_message_with_one_warning(api: Any) -> None:
    warnings: list[str] = []
    received: list[ImageData] = []

    class Subscriber:
        def __init__(self, *args: Any, **kwargs: Any) -> None:
            pass

    class Api:
        rospy = type("R", (), {"Subscriber": Subscriber, "resolve_name": staticmethod(str)})
        image = compressed_image = None

    source = nodes._ImageInput(Api(), nodes.ImageTransport.RAW, received.append, warnings.append)
    broken = messages.image_to_ros(api, array_to_image(np.zeros((2, 2), np.uint8), stamp_s=1.0))
    broken.step = None
    source._on_raw(broken)
    source._on_raw(messages.image_to_ros(api, array_to_image(np.ones((2, 2), np.uint8), stamp_s=2)))
    assert len(warnings) == 1
    assert "image dropped" in warnings[0]
    assert [d.stamp_s for d in received] == [2.0]

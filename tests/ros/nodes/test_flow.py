"""The Optical Flow core (taunav.ros.nodes.flow): pins, bad input, stamps, restarts."""

from __future__ import annotations

import cv2
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from taunav.ros.core import (
    CombinedCore,
    CombinedOutput,
    CompressedImageData,
    ImageData,
    OpticalFlowCore,
    OpticalFlowData,
    TwistData,
)

from .support import HZ, Log, image, shifted, texture


def test_optical_flow_of_a_pan_pin() -> None:
    # The scene moves 1 px per frame at 30 Hz: vx = 30 px/s, vy = 0 (LK is good to ~0.05 px).
    log = Log()
    core = OpticalFlowCore(log=log)
    scene = texture()
    assert core.on_image(image(shifted(scene, 0), 0)) is None  # first frame: nothing to track
    flow = core.on_image(image(shifted(scene, 1), 1))
    assert isinstance(flow, OpticalFlowData)
    assert flow.stamp_s == pytest.approx(100.0 + 1 / HZ)
    assert flow.dt == pytest.approx(1 / HZ, rel=1e-6)
    assert (flow.width, flow.height, flow.frame_id) == (188, 120, "front_camera")
    assert flow.x.size > 50
    assert float(np.median(flow.vx)) == pytest.approx(30.0, abs=1.5)
    assert float(np.median(np.abs(flow.vy))) < 1.5
    assert log == []


def test_optical_flow_bad_images_are_logged_once_per_burst() -> None:
    log = Log()
    core = OpticalFlowCore(log=log)
    scene = texture()
    core.on_image(image(shifted(scene, 0), 0))
    for k in range(1, 6):
        bad = ImageData(100.0 + k / HZ, 120, 188, "yuv422", 376, bytes(376 * 120))
        assert core.on_image(bad) is None
    assert len(log) == 1
    assert "yuv422" in log[0]
    assert core.on_image(image(shifted(scene, 6), 6)) is not None
    assert len(log) == 2
    assert "4 more" in log[1]


def test_optical_flow_ignores_repeated_and_old_stamps() -> None:
    log = Log()
    core = OpticalFlowCore(log=log)
    scene = texture()
    core.on_image(image(shifted(scene, 0), 0))
    assert core.on_image(image(shifted(scene, 1), 1)) is not None
    assert core.on_image(image(shifted(scene, 2), 1)) is None  # repeated stamp
    assert core.on_image(image(shifted(scene, 2), 0)) is None  # out of order
    assert len(log) == 1
    assert "not after the previous" in log[0]
    flow = core.on_image(image(shifted(scene, 2), 2))
    assert flow is not None
    assert float(np.median(flow.vx)) == pytest.approx(30.0, abs=1.5)


def test_optical_flow_restarts_on_a_clock_reset_and_a_size_change() -> None:
    log = Log()
    core = OpticalFlowCore(log=log)
    scene = texture(160, 240)
    core.on_image(image(shifted(scene, 0), 60))
    core.on_image(image(shifted(scene, 1), 61))
    # Two seconds back (> safety.clock_reset_s = 1 s): a bag looping, a simulator reset.
    assert core.on_image(image(shifted(scene, 0), 0)) is None
    assert "jumped back" in log[-1]
    assert core.on_image(image(shifted(scene, 1), 1)) is not None
    big = shifted(scene, 2, height=150, width=230)
    assert core.on_image(image(big, 2)) is None
    assert "size changed from 188x120 to 230x150" in log[-1]
    assert core.on_image(image(shifted(scene, 3, height=150, width=230), 3)) is not None


def test_optical_flow_takes_compressed_images() -> None:
    core = OpticalFlowCore()
    scene = texture()
    for k in range(2):
        ok, png = cv2.imencode(".png", shifted(scene, k))
        assert ok
        flow = core.on_image(CompressedImageData(100.0 + k / HZ, "png", png.tobytes(), "cam"))
    assert flow is not None
    assert flow.frame_id == "cam"


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    encoding=st.sampled_from(["mono8", "bgr8", "rgb8", "mono16", "bgra8", "nv12", "", "MONO8"]),
    height=st.integers(-2, 12),
    width=st.integers(-2, 12),
    step=st.integers(-4, 40),
    size=st.integers(0, 500),
    stamp_s=st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.just(1.0)),
)
def test_cores_never_raise_on_any_image(
    encoding: str, height: int, width: int, step: int, size: int, stamp_s: float
) -> None:
    msg = ImageData(stamp_s, height, width, encoding, step, bytes(size))
    assert OpticalFlowCore(log=Log()).on_image(msg) is None
    out = CombinedCore(log=Log()).on_image(msg)
    assert isinstance(out, CombinedOutput)
    assert out.twist == TwistData.stop()


# -- TauCore ---------------------------------------------------------------------------------

"""The Controller core (taunav.ros.nodes.controller): cycle, safety timer, pooling, parameters."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from taunav import RoiTaus
from taunav.config.control import ControllerConfig
from taunav.control.scene import Scene
from taunav.control.spa import Phase
from taunav.perception import FrameSamples, LayoutPreset, RoiLayout
from taunav.ros.core import (
    ControllerCore,
    TauValuesData,
    TwistData,
    apply_parameters,
    taus_to_wire,
)

from .support import CORRIDOR, HZ, NAN, H, Log, W, finite_or_not, taus_msg


def test_controller_cycle_pin() -> None:
    # 30 Hz TauValues of a robot 0.5 m from the right wall: straight at 0.5 m/s for alpha =
    # 0.4 s (frames 0..11), the perceive step at frame 12 turns at Tau Balancing's 0.2 rad/s for
    # beta = 0.25 s (frames 12..19), then straight again.
    core = ControllerCore()
    twists = [core.on_taus(taus_msg(k / HZ)) for k in range(25)]
    assert all(t.linear_x == 0.5 for t in twists)
    yaw = [t.angular_z for t in twists]
    assert yaw[:12] == [0.0] * 12
    assert yaw[12:20] == pytest.approx([0.2] * 8)
    assert yaw[20:] == [0.0] * 5
    assert core.mode is Scene.CORRIDOR
    assert core.phase is Phase.SENSE


def test_controller_stops_while_perception_is_missing() -> None:
    # All regions missing for longer than safety.lost_timeout_s (1.5 s): the scene is lost
    # and the controller stops the robot.
    core = ControllerCore()
    twists = [core.on_taus(taus_msg(k / HZ, RoiTaus.missing())) for k in range(90)]
    assert twists[0].linear_x == 0.5
    assert twists[-1] == TwistData.stop()
    assert core.mode is Scene.LOST


def test_controller_bad_stamps() -> None:
    log = Log()
    core = ControllerCore(log=log)
    for k in range(13):
        core.on_taus(taus_msg(k / HZ))
    turning = core.on_taus(taus_msg(13 / HZ))
    assert turning.angular_z == pytest.approx(0.2)
    # Repeated, out of order and NaN stamps: the command in force, one log line for the burst.
    assert core.on_taus(taus_msg(13 / HZ)) == turning
    assert core.on_taus(taus_msg(5 / HZ)) == turning
    assert core.on_taus(taus_msg(NAN)) == turning
    assert len(log) == 1
    core.on_taus(taus_msg(14 / HZ))
    assert "2 more" in log[-1]
    # A clock restart: the cycle starts over with a sense phase (straight).
    restarted = core.on_taus(taus_msg(-10.0))
    assert "jumped back" in log[-1]
    assert restarted == TwistData(0.5, 0.0)


def test_controller_safety_timer() -> None:
    log = Log()
    core = ControllerCore(log=log)
    assert core.on_tick(0.0) == TwistData.stop()  # nothing received yet
    for k in range(6):
        core.on_taus(taus_msg(k / HZ))
        assert core.on_tick(k / HZ) is None
    # The stream stops; the timer (10 Hz, same clock) stops the robot after 1.5 s.
    ticks = {round(0.2 + 0.1 * i, 1): core.on_tick(0.2 + 0.1 * i) for i in range(20)}
    assert all(t is None for s, t in ticks.items() if s < 0.2 + 1.5 - 0.05)
    assert all(t == TwistData.stop() for s, t in ticks.items() if s > 0.2 + 1.5 + 0.05)
    assert sum("no valid perception" in line for line in log) == 1
    # A late message of the old stream would drive again: perception is back, a fresh cycle.
    twist = core.on_taus(taus_msg(3.0))
    assert "valid perception again" in log[-1]
    assert twist == TwistData(0.5, 0.0)
    for k in range(1, 12):
        assert core.on_taus(taus_msg(3.0 + k / HZ)).angular_z == 0.0  # a full sense phase
    assert core.on_taus(taus_msg(3.0 + 12 / HZ)).angular_z == pytest.approx(0.2)
    assert core.on_tick(math.nan) is None  # a bad clock is logged, the command stands
    assert "not a finite time" in log[-1]


@pytest.mark.parametrize(("left_features", "left_valid"), [(12, True), (9, False)])
def test_controller_pools_features_not_frames(left_features: int, left_valid: bool) -> None:
    # The left region has features in 1 of the 12 pooled frames. The pool counts features:
    # 12 leave 10 after the 15 % trim (>= tau.min_count = 10), so the left tau counts and the
    # perceive step balances both pairs (0.2 rad/s); 9 leave 9: the left tau is missing and
    # the outer pair alone steers: 0.2 (0.75 - 0.25) = 0.1 rad/s.
    core = ControllerCore()
    sparse = dataclasses.replace(CORRIDOR, left=NAN)
    twists = []
    for k in range(13):
        if k == 5:
            left = taus_msg(k / HZ, per_region=left_features)
            twists.append(core.on_taus(left))
        else:
            twists.append(core.on_taus(taus_msg(k / HZ, sparse)))
    output = core.last_output
    assert output is not None
    assert output.roi_taus is not None
    assert math.isnan(output.roi_taus.left) is not left_valid
    assert twists[12].angular_z == pytest.approx(0.2 if left_valid else 0.1)


def test_controller_drops_samples_of_another_layout() -> None:
    log = Log()
    core = ControllerCore(log=log)
    eight = RoiLayout.preset(LayoutPreset.EIGHT)
    samples = FrameSamples(eight.names, tuple(np.full(12, 1.0) for _ in eight.names), 0.0, 0.1)
    message = taus_to_wire(RoiTaus.missing(), height=H, width=W, samples=samples)
    core.on_taus(message)
    assert "set the same layout on both nodes" in log[-1]


def test_controller_parameter_change_at_run_time() -> None:
    core = ControllerCore()
    for k in range(5):
        core.on_taus(taus_msg(k / HZ))
    apply_parameters(core, {"spa.alpha_s": 1.0})
    # A fresh cycle from the next message (5): perceive 1 s later, at frame 35.
    yaw = [core.on_taus(taus_msg(k / HZ)).angular_z for k in range(5, 37)]
    assert yaw[:30] == [0.0] * 30
    assert yaw[30] == pytest.approx(0.2)


def test_camera_info_scales_the_gains_for_the_field_of_view() -> None:
    # fx = W / 2 is a 90 degree camera: the gains on side taus scale by
    # r = tan(45 deg) / tan(61 deg) = 0.5543 (laws.reference_hfov_deg 122; at_camera), so the
    # turn of test_controller_cycle_pin, 0.2 rad/s, becomes 0.2 r = 0.1109 rad/s.
    log = Log()
    core = ControllerCore(log=log)
    assert core.camera_hfov_deg is None
    assert core.on_camera_info(height=H, width=W, k=[0.0] * 9, d=[]) is False  # uncalibrated
    assert any("CameraInfo ignored" in line for line in log)
    assert core.camera_hfov_deg is None
    k = [W / 2, 0.0, (W - 1) / 2, 0.0, W / 2, (H - 1) / 2, 0.0, 0.0, 1.0]
    assert core.on_camera_info(height=H, width=W, k=k, d=[]) is True
    assert core.camera_hfov_deg == pytest.approx(90.0)
    assert core.config.camera_hfov_deg == pytest.approx(90.0)
    lines = [line for line in log if "field of view 90.0 deg" in line]
    assert len(lines) == 1
    assert core.on_camera_info(height=H, width=W, k=k, d=[]) is True  # CameraInfo repeats
    assert len([line for line in log if "field of view" in line]) == 1
    yaw = [core.on_taus(taus_msg(n / HZ)).angular_z for n in range(20)]
    r = math.tan(math.radians(45.0)) / math.tan(math.radians(61.0))
    assert yaw[:12] == [0.0] * 12
    assert yaw[12:20] == pytest.approx([0.2 * r] * 8)
    # A new parameter set keeps the camera's scaling.
    apply_parameters(core, {"spa.alpha_s": 0.3})
    assert core.effective_config.camera_hfov_deg == pytest.approx(90.0)
    assert core.effective_config.laws.kf == pytest.approx(0.2 * r)


# -- CombinedCore ----------------------------------------------------------------------------


def test_controller_core_config_type() -> None:
    core = ControllerCore(config=ControllerConfig())
    assert core.config == ControllerConfig()
    assert core.speed_mps == 0.5


@settings(max_examples=60, deadline=None)
@given(
    stamps=st.lists(finite_or_not, min_size=1, max_size=12),
    values=st.lists(st.lists(finite_or_not, min_size=5, max_size=5), min_size=12, max_size=12),
    ticks=st.lists(finite_or_not, max_size=4),
)
def test_controller_never_raises_and_commands_finite_values(
    stamps: list[float], values: list[list[float]], ticks: list[float]
) -> None:
    core = ControllerCore(log=Log())
    for stamp_s, taus in zip(stamps, values, strict=False):
        fl, fr, lt, rt, ce = taus
        twist = core.on_taus(TauValuesData(stamp_s, "", H, W, fl, fr, lt, rt, ce))
        assert math.isfinite(twist.linear_x)
        assert math.isfinite(twist.angular_z)
    for now_s in ticks:
        out = core.on_tick(now_s)
        assert out is None or out == TwistData.stop()

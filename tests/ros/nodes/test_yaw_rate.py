"""The yaw-rate input of the tau-computing cores (perception.derotation = imu on ROS).

The cores take IMU / odometry samples with :meth:`on_yaw_rate`, average them over each frame
interval with the pipeline's accumulator, and derotate the frame's flow; a frame without a
usable sample is used as measured, with a throttled warning.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from taunav.config import RunConfig, apply_overrides
from taunav.config.perception import Derotation
from taunav.perception.intrinsics import CameraIntrinsics
from taunav.ros.core import CombinedCore, NodeOptions, OpticalFlowData, TauCore
from taunav.ros.nodes.common import YawRateStatus
from tests.ros.nodes.support import Log, image, shifted, texture

# A 200x100 camera: fx = 100 px, principal point (99.5, 49.5), no distortion.
W, H, FX, CX, CY = 200, 100, 100.0, 99.5, 49.5
DT_S = 0.05  # 20 Hz frames
OMEGA = 0.8  # rad/s, a left turn
TAU_S = 2.0  # the time to transit of every feature once the rotation is out
# Feature columns' offsets from cx: 2 px apart, 4 to 96 px either side (every region's share).
OFFSETS = np.concatenate([-np.arange(4.0, 97.0, 2.0), np.arange(4.0, 97.0, 2.0)])

pytestmark = pytest.mark.filterwarnings("ignore:TauStage:UserWarning")  # the stage's own, once


def intrinsics() -> CameraIntrinsics:
    return CameraIntrinsics(width=W, height=H, fx=FX, fy=FX, cx=CX, cy=CY)


def turning_flow(stamp_s: float, *, omega: float = OMEGA) -> OpticalFlowData:
    """Features on the row through the principal point: looming at TAU_S plus a turn at omega.

    Derivation: a feature now at offset x (from cx) looms at x / TAU_S px/s, so without the
    turn it was at x' = x - (x / TAU_S) dt. The camera turned left by d = omega dt since the
    previous frame; derotate_flow maps the previous position p0 to the current frame with the
    pure-rotation homography a -> (a cos d + sin d) / (cos d - a sin d) (a = offset / fx), so
    the p0 that lands on x' is its inverse, a0 = (a' cos d - sin d) / (cos d + a' sin d). The
    measured flow is (x - fx a0) / dt; derotating it with omega gives back x / TAU_S, so every
    feature's tau is TAU_S (the row offset is 0, so the rows' flow stays 0).
    """
    d = omega * DT_S
    a_prime = (OFFSETS - OFFSETS / TAU_S * DT_S) / FX
    a0 = (a_prime * math.cos(d) - math.sin(d)) / (math.cos(d) + a_prime * math.sin(d))
    vx = (OFFSETS - FX * a0) / DT_S
    n = OFFSETS.size
    return OpticalFlowData(
        stamp_s=stamp_s, frame_id="cam", height=H, width=W, dt=DT_S,
        x=(CX + OFFSETS).astype(np.float32), y=np.full(n, CY, np.float32),
        vx=vx.astype(np.float32), vy=np.zeros(n, np.float32),
    )  # fmt: skip


def region_taus(msg: object) -> list[float]:
    names = ("tau_fl", "tau_l", "tau_c", "tau_r", "tau_fr")
    return [float(getattr(msg, name)) for name in names]


def measured(msg: object) -> list[float]:
    return [t for t in region_taus(msg) if t != -1.0]


def tau_core(log: Log) -> TauCore:
    core = TauCore(derotation=Derotation.IMU, log=log)
    core.set_intrinsics(intrinsics())
    return core


def test_a_known_yaw_rate_and_intrinsics_give_the_derotated_tau() -> None:
    log = Log()
    core = tau_core(log)
    # The first field has no previous one to average from: it takes the latest sample.
    assert core.on_yaw_rate(10.0, OMEGA)
    assert core.on_flow(turning_flow(10.0)) is not None
    assert core.yaw_rate_stats["held"] == 1
    # Samples at 100 Hz over the next frame interval, each the mean rate since the one before:
    # their mean is OMEGA, so the flow is derotated by exactly the turn it was made with.
    for k in range(1, 6):
        assert core.on_yaw_rate(10.0 + k * 0.01, OMEGA)
    out = core.on_flow(turning_flow(10.05))
    assert out is not None
    # The four regions the row crosses (the centre region starts below it).
    assert measured(out) == pytest.approx([TAU_S] * 4, rel=1e-4)  # float32 on the wire
    assert core.derotation_stats["applied"] == 2
    assert core.yaw_rate_stats["measured"] == 1
    assert not [line for line in log if "yaw-rate" in line]

    # Without derotation the rotation stays in the flow: the same field gives other taus.
    plain = TauCore()
    plain.set_intrinsics(intrinsics())
    rotated = plain.on_flow(turning_flow(10.05))
    assert rotated is not None
    assert region_taus(rotated) != region_taus(out)


def test_the_mean_over_the_interval_is_used() -> None:
    core = tau_core(Log())
    # Two samples after the first frame: 0.4 rad/s over 0.02 s
    # and 1.0 rad/s over 0.03 s average to (0.4 * 0.02 + 1.0 * 0.03) / 0.05 = 0.76 rad/s, not
    # OMEGA: the taus come out other than TAU_S; with two samples of OMEGA they are TAU_S.
    core.on_yaw_rate(10.0, 0.0)
    core.on_flow(turning_flow(10.0))
    core.on_yaw_rate(10.02, 0.4)
    core.on_yaw_rate(10.05, 1.0)
    off = core.on_flow(turning_flow(10.05))
    core.on_yaw_rate(10.07, OMEGA)
    core.on_yaw_rate(10.10, OMEGA)
    on = core.on_flow(turning_flow(10.10))
    assert off is not None
    assert on is not None
    assert core.yaw_rate_stats["measured"] == 2
    assert measured(on) == pytest.approx([TAU_S] * 4, rel=1e-4)
    assert len(measured(off)) == 4
    assert all(abs(t - TAU_S) > 0.01 for t in measured(off))


def test_a_frame_without_a_sample_is_used_as_measured_and_warned_about() -> None:
    log = Log()
    core = tau_core(log)
    out = core.on_flow(turning_flow(10.05))
    assert out is not None  # processed, not dropped
    assert core.yaw_rate_stats["missing"] == 1
    assert core.derotation_stats["no_yaw_rate"] == 1
    assert any("no yaw-rate sample has arrived" in line for line in log)
    plain = TauCore()
    plain.set_intrinsics(intrinsics())
    rotated = plain.on_flow(turning_flow(10.05))
    assert rotated is not None
    assert region_taus(out) == region_taus(rotated)  # the flow as measured


def test_a_stale_sample_is_not_used_and_a_recent_one_is_held() -> None:
    log = Log()
    core = tau_core(log)
    core.on_yaw_rate(9.99, OMEGA)
    core.on_yaw_rate(10.0, OMEGA)
    # No sample in (10.0, 10.05]; the latest is 0.05 s old (<= 0.2 s): held.
    held = core.on_flow(turning_flow(10.05))
    assert held is not None
    assert core.yaw_rate_stats["held"] == 1
    assert measured(held) == pytest.approx([TAU_S] * 4, rel=1e-4)
    # 0.5 s later with nothing new: stale (0.55 s > node.yaw_rate_max_age_s = 0.2 s).
    core.on_flow(turning_flow(10.55))
    assert core.yaw_rate_stats["stale"] == 1
    assert any("older than the frame" in line and "0.2 s" in line for line in log)
    # The bound is a parameter.
    core.reconfigure(core.run_config, NodeOptions(yaw_rate_max_age_s=1.0))
    core.on_flow(turning_flow(10.60))
    assert core.yaw_rate_stats["held"] == 2


def test_the_missing_warning_is_throttled() -> None:
    log = Log()
    core = tau_core(log)
    for k in range(1, 31):
        core.on_flow(turning_flow(10.0 + k * DT_S))
    # 30 frames within the 5 s throttle window: one line.
    assert len([line for line in log if "yaw-rate" in line]) == 1
    assert core.yaw_rate_stats["missing"] == 30


def test_bad_samples_are_ignored() -> None:
    log = Log()
    core = tau_core(log)
    assert not core.on_yaw_rate(10.0, math.nan)
    assert not core.on_yaw_rate(math.inf, 0.1)
    assert core.on_yaw_rate(10.0, 0.1)
    assert not core.on_yaw_rate(10.0, 0.2)  # repeated stamp
    assert core.on_yaw_rate(10.01, 0.1)
    assert len(log) >= 2


def test_without_derotation_samples_change_nothing() -> None:
    core = TauCore()
    core.set_intrinsics(intrinsics())
    core.on_yaw_rate(10.0, OMEGA)
    core.on_yaw_rate(10.05, OMEGA)
    out = core.on_flow(turning_flow(10.05))
    plain = TauCore()
    plain.set_intrinsics(intrinsics())
    assert out is not None
    assert region_taus(out) == region_taus(plain.on_flow(turning_flow(10.05)))
    assert core.yaw_rate_stats == {status.value: 0 for status in YawRateStatus}


# -- the combined core ---------------------------------------------------------------------


def combined(derotation: str, log: Log) -> CombinedCore:
    # Flow per frame in all three: with derotation=imu the tracker never averages over a
    # span (perception.flow_span_s), so "missing" is compared with "off" on equal terms.
    run = apply_overrides(
        RunConfig(), {"perception.derotation": derotation, "perception.flow_span_s": 0.0}
    )
    core = CombinedCore(run_config=run, log=log)
    core.set_intrinsics(CameraIntrinsics(width=188, height=120, fx=90.0, fy=90.0, cx=93.5,
                                         cy=59.5))  # fmt: skip
    return core


def test_the_combined_core_derotates_with_the_samples_and_says_when_they_are_missing() -> None:
    frame = texture()
    log_on, log_missing, log_off = Log(), Log(), Log()
    on, missing = combined("imu", log_on), combined("imu", log_missing)
    off = combined("none", log_off)
    outs: dict[str, list[object]] = {"on": [], "missing": [], "off": []}
    for k in range(8):
        msg = image(shifted(frame, k), k)
        # The camera pans 1 px per frame to the right: a turn to the left at 1 px / fx per
        # frame period; an IMU at 120 Hz reports it.
        for j in range(4):
            on.on_yaw_rate(msg.stamp_s - (3 - j) / 120.0, (1.0 / 90.0) * 30.0)
        outs["on"].append(on.on_image(msg))
        outs["missing"].append(missing.on_image(msg))
        outs["off"].append(off.on_image(msg))
    with_flow = [o for o in outs["on"] if o.taus is not None]  # type: ignore[attr-defined]
    assert with_flow
    assert all(o.yaw_rate == "measured" for o in outs["on"][1:])  # type: ignore[attr-defined]
    assert all(o.derotation == "applied" for o in with_flow)  # type: ignore[attr-defined]
    assert all(o.yaw_rate == "missing" for o in outs["missing"])  # type: ignore[attr-defined]
    assert all(o.yaw_rate == "off" for o in outs["off"])  # type: ignore[attr-defined]
    assert any("no yaw-rate sample has arrived" in line for line in log_missing)
    assert not any("yaw-rate" in line for line in log_on + log_off)
    # Derotated flow differs from the flow as measured; missing samples = as measured.
    flows_on = [o.flow for o in outs["on"]]  # type: ignore[attr-defined]
    flows_missing = [o.flow for o in outs["missing"]]  # type: ignore[attr-defined]
    taus_on = [o.taus for o in outs["on"]]  # type: ignore[attr-defined]
    taus_off = [o.taus for o in outs["off"]]  # type: ignore[attr-defined]
    taus_missing = [o.taus for o in outs["missing"]]  # type: ignore[attr-defined]
    assert [t is None for t in taus_on] == [t is None for t in taus_off]
    assert [t and region_taus(t) for t in taus_missing] == [t and region_taus(t) for t in taus_off]
    assert [t and region_taus(t) for t in taus_on] != [t and region_taus(t) for t in taus_off]
    assert flows_on[1] is not None
    assert flows_missing[1] is not None
    # Commands are finite either way.
    for each in outs.values():
        for o in each:
            twist = o.twist  # type: ignore[attr-defined]
            assert math.isfinite(twist.linear_x)
            assert math.isfinite(twist.angular_z)

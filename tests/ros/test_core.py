"""The node cores of taunav.ros.core: pins, bad input, safety timer, parameters, closed loop."""

from __future__ import annotations

import dataclasses
import math

import cv2
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import taunav.sim
from taunav import InputError, RoiTaus
from taunav.config.control import ControllerConfig
from taunav.control.scene import Scene
from taunav.control.spa import Phase
from taunav.experiments.episode import run_config
from taunav.perception import FrameSamples, LayoutPreset, RoiLayout
from taunav.pipeline import Pipeline
from taunav.ros.core import (
    TOPICS,
    CameraIntrinsics,
    CombinedCore,
    CombinedOutput,
    CompressedImageData,
    ControllerCore,
    ImageData,
    OpticalFlowCore,
    OpticalFlowData,
    TauCore,
    TauValuesData,
    TwistData,
    apply_parameters,
    array_to_image,
    taus_to_wire,
)
from taunav.sim.camera import CameraConfig
from taunav.types import REGION_NAMES

NAN = math.nan
HZ = 30.0
W, H = 752, 480
# Robot 0.5 m from the right wall of a 2 m corridor (tests/control/test_laws): u = 0.2 rad/s.
CORRIDOR = RoiTaus(far_left=0.75, left=1.5, centre=NAN, right=0.5, far_right=0.25)


class Log(list[str]):
    """Collects what a core logs."""

    def __call__(self, text: str) -> None:
        self.append(text)


def texture(height: int = 120, width: int = 188, *, seed: int = 0) -> np.ndarray:
    noise = np.random.default_rng(seed).integers(0, 256, size=(height + 40, width + 40))
    return cv2.GaussianBlur(noise.astype(np.uint8), (5, 5), 1.5)


def shifted(frame: np.ndarray, k: int, *, height: int = 120, width: int = 188) -> np.ndarray:
    # The camera pans: the scene moves k px to the right.
    return np.ascontiguousarray(frame[20 : 20 + height, 20 - k : 20 - k + width])


def image(frame: np.ndarray, k: int, *, hz: float = HZ) -> ImageData:
    return array_to_image(frame, stamp_s=100.0 + k / hz, frame_id="front_camera")


def taus_msg(
    stamp_s: float, taus: RoiTaus = CORRIDOR, *, per_region: int = 12, dt_s: float = 1 / HZ
) -> TauValuesData:
    # Each valid region carries `per_region` features all of its tau: after the 15 % trim
    # (int(0.15 * 12) = 1 at each end) 10 remain, so the frame's own taus are exact, and so is
    # the trimmed mean pooled over any number of such frames.
    names = RoiLayout.reference().names
    values = dict(zip(REGION_NAMES, taus.as_array(), strict=True))
    samples = FrameSamples(
        names,
        tuple(np.full(0 if math.isnan(values[n]) else per_region, values[n]) for n in names),
        stamp_s=stamp_s,
        dt_s=dt_s,
    )
    return taus_to_wire(
        dataclasses.replace(taus, stamp_s=stamp_s), height=H, width=W, samples=samples
    )


def test_topics_are_the_contract() -> None:
    assert TOPICS["image"] == "/front/image_raw"
    assert TOPICS["flow"] == "/optical_flow"
    assert TOPICS["taus"] == "/tau_values"
    assert TOPICS["cmd_vel"] == "/jackal_velocity_controller/cmd_vel"
    with pytest.raises(TypeError):
        TOPICS["image"] = "/x"  # type: ignore[index]


# -- OpticalFlowCore -------------------------------------------------------------------------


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


def looming_flow(
    taus_s: dict[str, float], *, principal_point: tuple[float, float], per_region: int = 20
) -> OpticalFlowData:
    """Features inside each reference region moving radially with |p| / |p_dot| = its tau."""
    rng = np.random.default_rng(5)
    cx, cy = principal_point
    columns: list[np.ndarray] = []
    for region in RoiLayout.reference().regions:
        if region.name not in taus_s:
            continue
        left, top, right, bottom = region.corners_px(width_px=W, height_px=H)
        x = rng.uniform(left + 3, right - 3, per_region)
        y = rng.uniform(top + 3, bottom - 3, per_region)
        tau_s = taus_s[region.name]
        columns.append(np.stack([x, y, (x - cx) / tau_s, (y - cy) / tau_s]))
    x, y, vx, vy = np.concatenate(columns, axis=1)
    return OpticalFlowData(7.0, "front_camera", H, W, 1 / 60, x, y, vx, vy)


def test_tau_values_pin() -> None:
    # Every feature of a region moves away from the principal point with |p| / |p_dot| equal
    # to the region's tau (a looming pattern): each region's trimmed mean is exactly that tau.
    # No centre features: it is missing (-1 on the wire).
    taus = {"far_left": 1.0, "left": 2.0, "right": 4.0, "far_right": 5.0}
    core = TauCore()
    out = core.on_flow(looming_flow(taus, principal_point=((W - 1) / 2, (H - 1) / 2)))
    assert isinstance(out, TauValuesData)
    assert (out.stamp_s, out.frame_id, out.height, out.width) == (7.0, "front_camera", H, W)
    got = (out.tau_fl, out.tau_l, out.tau_c, out.tau_r, out.tau_fr)
    assert got == pytest.approx((1.0, 2.0, -1.0, 4.0, 5.0), rel=1e-5)


def test_tau_uses_the_camera_principal_point() -> None:
    # The pattern looms from (300, 200), not the image centre: only with the camera's
    # intrinsics are the taus exact; CameraInfo at half size is scaled (and logged once).
    taus = {"far_left": 1.0, "left": 2.0, "right": 4.0, "far_right": 5.0}
    flow = looming_flow(taus, principal_point=(300.0, 200.0))
    log = Log()
    core = TauCore(log=log)
    off = core.on_flow(flow)
    assert off is not None
    assert off.tau_l != pytest.approx(2.0, rel=1e-3)
    half_k = [200.0, 0.0, 149.75, 0.0, 200.0, 99.75, 0.0, 0.0, 1.0]  # (300, 200) at half size
    assert core.on_camera_info(height=240, width=376, k=half_k, d=[])
    assert core.on_camera_info(height=240, width=376, k=half_k, d=[])  # repeats: no new log
    out = core.on_flow(dataclasses.replace(flow, stamp_s=8.0))
    assert out is not None
    assert (out.tau_fl, out.tau_l, out.tau_r, out.tau_fr) == pytest.approx((1, 2, 4, 5), rel=1e-5)
    assert core.principal_point_px(width=W, height=H) == pytest.approx((300.0, 200.0))
    assert len(log) == 2
    assert "principal point" in log[0]
    assert "scaled" in log[1]


def test_tau_core_bad_messages() -> None:
    log = Log()
    core = TauCore(log=log)
    good = looming_flow({"left": 2.0}, principal_point=((W - 1) / 2, (H - 1) / 2))
    assert core.on_flow(dataclasses.replace(good, dt=0.0)) is None
    assert core.on_flow(dataclasses.replace(good, x=good.x[:-1])) is None
    assert len(log) == 1  # one burst of bad flow
    assert core.on_flow(good) is not None
    assert core.on_flow(good) is None  # repeated stamp
    assert core.on_camera_info(height=H, width=W, k=[0.0] * 9, d=[]) is False
    assert "not calibrated" in log[-1]
    assert core.principal_point_px(width=W, height=H) == ((W - 1) / 2, (H - 1) / 2)  # centre


def test_tau_core_fixed_principal_point() -> None:
    flow = looming_flow({"right": 4.0}, principal_point=(300.0, 200.0))
    out = TauCore(principal_point_px=(300.0, 200.0)).on_flow(flow)
    assert out is not None
    assert out.tau_r == pytest.approx(4.0, rel=1e-5)
    with pytest.raises(InputError, match="principal_point_px"):
        TauCore(principal_point_px=(NAN, 1.0))


# -- ControllerCore --------------------------------------------------------------------------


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


# -- CombinedCore ----------------------------------------------------------------------------

SMALL = CameraConfig(width_px=188, height_px=120, rate_hz=30.0)


def test_combined_matches_the_episode_pipeline_in_closed_loop() -> None:
    # The combined node drives the simulated corridor; the same frames through the pipeline
    # that taunav run drives (taunav.pipeline.Pipeline) give the same commands, except the
    # first: the node does not move before it has flow.
    config = run_config({"camera.width_px": 188, "camera.height_px": 120, "camera.rate_hz": 30})
    env = taunav.sim.make("corridor", camera=SMALL)
    obs, info = env.reset(seed=0)
    start_y_m = float(info["pose"].y_m)
    core = CombinedCore(run_config=config)
    reference = Pipeline(config.pipeline())
    modes = set()
    for k in range(240):  # 8 s
        stamp_s = float(info["stamp_s"])
        out = core.on_image(array_to_image(obs, stamp_s=stamp_s))
        expected = reference.step(obs, stamp_s).output.command
        if k == 0:
            assert out.twist == TwistData.stop()
            assert out.flow is None
        else:
            assert (out.twist.linear_x, out.twist.angular_z) == tuple(expected)
            assert out.flow is not None
            assert out.taus is not None
        modes.add(out.mode)
        obs, terminated, _, info = env.step((out.twist.linear_x, out.twist.angular_z))
        assert not info["collided"]
        if terminated:
            break
    assert "corridor" in modes
    assert float(info["pose"].y_m) - start_y_m > 2.0  # it drove on up the corridor


def test_combined_debug_image_and_intrinsics() -> None:
    log = Log()
    core = CombinedCore(log=log)
    with pytest.raises(InputError, match="no frame"):
        core.debug_image()
    scene = texture()
    for k in range(3):
        core.on_image(image(shifted(scene, k), k))
    debug = core.debug_image()
    assert (debug.encoding, debug.width, debug.height, debug.frame_id) == (
        "bgr8",
        188,
        120,
        "front_camera",
    )
    assert debug.stamp_s == pytest.approx(100.0 + 2 / HZ)
    assert len(debug.data) == 188 * 120 * 3
    # The image centre ((W - 1) / 2, (H - 1) / 2) until intrinsics are known, then theirs.
    assert core.principal_point_px(width=188, height=120) == (93.5, 59.5)
    core.set_intrinsics(CameraIntrinsics(width=188, height=120, fx=90, fy=90, cx=80.0, cy=50.0))
    assert core.principal_point_px(width=188, height=120) == (80.0, 50.0)
    assert core.on_image(image(shifted(scene, 3), 3)).accepted
    assert core.on_camera_info(height=120, width=188, k=[1.0] * 8, d=[]) is False
    with pytest.raises(InputError, match="CameraIntrinsics"):
        core.set_intrinsics((80.0, 50.0))  # type: ignore[arg-type]


def test_combined_safety_timer_and_parameters() -> None:
    log = Log()
    core = CombinedCore(log=log)
    scene = texture()
    for k in range(4):
        out = core.on_image(image(shifted(scene, k), k))
        # Stopped until the first flow (frame 1), then the timer leaves the command alone.
        assert core.on_tick(100.0 + k / HZ) == (TwistData.stop() if k == 0 else None)
    assert out.twist == TwistData(0.5, 0.0)
    assert core.on_tick(100.0 + 2.0) == TwistData.stop()  # camera silent for ~1.9 s
    apply_parameters(core, {"spa.alpha_s": 0.2, "perception.max_features": [80, 40, 80]})
    assert core.run_config.spa.alpha_s == 0.2
    assert core.run_config.perception.max_features == (80, 40, 80)
    # A new tracker: the first frame has no flow, so still stopped; the next one drives.
    assert core.on_image(image(shifted(scene, 4), 70)).twist == TwistData.stop()
    assert core.on_image(image(shifted(scene, 5), 71)).twist == TwistData(0.5, 0.0)


def test_combined_ignores_bad_frames_with_the_command_in_force() -> None:
    log = Log()
    core = CombinedCore(log=log)
    scene = texture()
    for k in range(3):
        core.on_image(image(shifted(scene, k), k))
    bad = core.on_image(ImageData(100.0 + 3 / HZ, 120, 188, "mono8", 188, bytes(100)))
    assert not bad.accepted
    assert bad.twist == TwistData(0.5, 0.0)
    assert bad.flow is None
    assert "step" in log[-1]
    assert core.on_image(image(shifted(scene, 1), 1)).accepted is False  # old stamp


def test_controller_core_config_type() -> None:
    core = ControllerCore(config=ControllerConfig())
    assert core.config == ControllerConfig()
    assert core.speed_mps == 0.5


finite_or_not = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.just(1.0))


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


@settings(max_examples=60, deadline=None)
@given(
    n=st.integers(0, 30),
    extra=st.integers(0, 2),
    dt=finite_or_not,
    size=st.tuples(st.integers(-1, 800), st.integers(-1, 500)),
    coordinate=finite_or_not,
)
def test_tau_core_never_raises(
    n: int, extra: int, dt: float, size: tuple[int, int], coordinate: float
) -> None:
    rng = np.random.default_rng(n)
    x = np.append(rng.uniform(0, 752, n), [coordinate] * min(extra, 1))
    msg = OpticalFlowData(1.0, "", size[1], size[0], dt, x, rng.uniform(0, 480, x.size + extra),
                          rng.normal(0, 50, x.size), rng.normal(0, 50, x.size))  # fmt: skip
    out = TauCore(log=Log()).on_flow(msg)
    if out is not None:
        values = [out.tau_fl, out.tau_fr, out.tau_l, out.tau_r, out.tau_c]
        assert all(math.isfinite(v) and (v == -1.0 or v >= 0.0) for v in values)

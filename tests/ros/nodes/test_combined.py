"""The combined core (taunav.ros.nodes.combined): closed loop, debug image, safety, bad frames."""

from __future__ import annotations

import math

import pytest

import taunav.sim
from taunav import InputError
from taunav.experiments.episode import run_config
from taunav.pipeline import Pipeline
from taunav.ros.core import (
    CameraIntrinsics,
    CombinedCore,
    ImageData,
    TwistData,
    apply_parameters,
    array_to_image,
)
from taunav.sim.camera import CameraConfig

from .support import HZ, Log, image, shifted, texture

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


def test_combined_scales_the_gains_for_the_camera_of_the_intrinsics() -> None:
    # The gains hold for a 122 degree camera (laws.reference_hfov_deg); intrinsics with
    # fx = W / 2 are a 90 degree camera, whose side taus read tan(61 deg) / tan(45 deg) = 1.80
    # times larger for the same walls: kf scales by tan(45 deg) / tan(61 deg) (at_camera).
    log = Log()
    core = CombinedCore(log=log)
    assert core.camera_hfov_deg == 122.0  # camera.hfov_deg of the run: the gains as given
    kf = core.effective_config.laws.kf
    k = [94.0, 0.0, 93.5, 0.0, 94.0, 59.5, 0.0, 0.0, 1.0]
    assert core.on_camera_info(height=120, width=188, k=k, d=[])
    assert core.camera_hfov_deg == pytest.approx(90.0)
    r = math.tan(math.radians(45.0)) / math.tan(math.radians(61.0))
    assert core.effective_config.laws.kf == pytest.approx(kf * r)
    assert len([line for line in log if "field of view 90.0 deg" in line]) == 1
    # The same intrinsics again (CameraInfo comes with every frame): nothing starts over.
    core.on_camera_info(height=120, width=188, k=k, d=[])
    assert len([line for line in log if "field of view" in line]) == 1
    # A new parameter set keeps the camera's scaling.
    apply_parameters(core, {"robot.speed_mps": 0.4})
    assert core.effective_config.camera_hfov_deg == pytest.approx(90.0)
    assert core.effective_config.laws.kf == pytest.approx(kf * r * 0.4 / 0.5)  # at_speed too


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

"""Derotation in the pipeline: a rendered pure rotation derotates to ~0, readings over gaps."""

from __future__ import annotations

import dataclasses
import math
import warnings

import numpy as np
import pytest

from taunav.config import run_config
from taunav.config.perception import Derotation, TrackerConfig
from taunav.errors import ConfigError, InputError
from taunav.perception import RoiLayout, TauFilterConfig
from taunav.pipeline import Pipeline, PipelineConfig, TauStage
from taunav.pipeline.stages import DerotationStatus
from taunav.sim.camera import CameraConfig, camera_intrinsics
from taunav.sim.renderer import Renderer
from taunav.sim.world import Pose2D, load_world
from taunav.types import FlowField

CAMERA = CameraConfig(width_px=376, height_px=240)
RATE_HZ = 60.0
OMEGA_RADPS = 0.6


def rotation_frames(n: int) -> list[np.ndarray]:
    """The corridor seen from its start while turning left in place at OMEGA_RADPS."""
    world = load_world("corridor")
    renderer = Renderer(world, CAMERA)
    start = world.start
    return [
        renderer.render(Pose2D(start.x_m, start.y_m, start.theta_rad + OMEGA_RADPS * k / RATE_HZ))
        for k in range(n)
    ]


def pipeline(derotation: Derotation) -> Pipeline:
    config = PipelineConfig(perception=TrackerConfig(derotation=derotation))
    return Pipeline(config, intrinsics=camera_intrinsics(CAMERA))


def median_speed(field: FlowField) -> float:
    return float(np.median(np.hypot(field.vx_pxps, field.vy_pxps)))


def test_rendered_pure_rotation_derotates_to_about_zero_even_across_a_gap() -> None:
    # In place the flow is all rotation: about omega fx = 0.6 x 104 = 62 px/s at the centre,
    # more towards the edges (median ~95 px/s). Derotated with the gyro's exact rate, what is
    # left is the tracker's error: about 0.04 px a frame (2.5 px/s), unbiased. Frame 4 is
    # dropped: the step without a frame still carries its reading, and the flow 3 -> 5 (two
    # frame periods) is derotated by the integral of both: readings 0.2 and 1.0 rad/s average
    # to the true 0.6 (the last reading alone would leave 0.4 rad/s, ~40 px/s, in the flow).
    frames = rotation_frames(9)
    pipe = pipeline(Derotation.IMU)
    readings = {4: 0.2, 5: 1.0}
    raw, derotated, mean_vx, statuses = [], [], [], []
    for k, frame in enumerate(frames):
        rate = readings.get(k, OMEGA_RADPS)
        step = pipe.step(None if k == 4 else frame, k / RATE_HZ, yaw_rate_radps=rate)
        if step.taus is not None and step.flow is not None:
            raw.append(median_speed(step.flow))
            derotated.append(median_speed(step.taus.field))
            mean_vx.append(float(np.mean(step.taus.field.vx_pxps)))
            statuses.append(step.taus.derotation)
    assert len(raw) == 7  # frames 1, 2, 3, 5 (over the gap), 6, 7, 8
    assert statuses == [DerotationStatus.APPLIED] * 7
    assert min(raw) > 80.0
    assert max(derotated) < 4.0  # < 5 % of the rotation's flow
    assert max(abs(v) for v in mean_vx) < 1.0  # no rotation left: the residue is unbiased
    assert pipe.tau_stage.derotation_stats["applied"] == 7


def test_without_derotation_the_rotation_stays_in_the_flow() -> None:
    frames = rotation_frames(3)
    pipe = pipeline(Derotation.NONE)
    steps = [pipe.step(f, k / RATE_HZ, yaw_rate_radps=OMEGA_RADPS) for k, f in enumerate(frames)]
    taus = steps[-1].taus
    assert taus is not None
    assert steps[-1].flow is not None
    assert taus.derotation is DerotationStatus.OFF
    assert median_speed(taus.field) == median_speed(steps[-1].flow)  # ignored the reading


def test_missing_yaw_rate_warns_once_and_is_not_derotated_by_zero() -> None:
    frames = rotation_frames(4)
    pipe = pipeline(Derotation.IMU)
    with pytest.warns(UserWarning, match="without a yaw rate") as caught:
        steps = [pipe.step(f, k / RATE_HZ) for k, f in enumerate(frames)]
    assert len([w for w in caught if "yaw rate" in str(w.message)]) == 1
    for step in steps[1:]:
        assert step.taus is not None
        assert step.flow is not None
        assert step.taus.derotation is DerotationStatus.NO_YAW_RATE
        assert median_speed(step.taus.field) == median_speed(step.flow)
    assert pipe.tau_stage.derotation_stats["no_yaw_rate"] == 3


def test_a_gap_in_the_readings_leaves_that_field_underived() -> None:
    # Readings at every step but the one that ends at frame 2: the flow 1 -> 2 has no
    # complete reading (NO_YAW_RATE), the flow 2 -> 3 has one again.
    frames = rotation_frames(4)
    pipe = pipeline(Derotation.IMU)
    statuses = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        for k, frame in enumerate(frames):
            rate = None if k == 2 else OMEGA_RADPS
            step = pipe.step(frame, k / RATE_HZ, yaw_rate_radps=rate)
            statuses.append(None if step.taus is None else step.taus.derotation)
    assert statuses == [None, DerotationStatus.APPLIED, DerotationStatus.NO_YAW_RATE,
                        DerotationStatus.APPLIED]  # fmt: skip


def test_tau_stage_without_intrinsics_says_so() -> None:
    stage = TauStage(layout=RoiLayout.reference(), config=TauFilterConfig(),
                     derotation=Derotation.IMU)  # fmt: skip
    xy, v = np.array([[10.0, 300.0], [20.0, 200.0]]), np.array([[5.0, -5.0], [1.0, 1.0]])
    field = FlowField(376, 240, 1 / 60, xy[0], xy[1], v[0], v[1])
    with pytest.warns(UserWarning, match="intrinsics"):
        out = stage.update(field, yaw_rate_radps=0.5)
    assert out.derotation is DerotationStatus.NO_INTRINSICS
    assert out.field.vx_pxps.tolist() == [5.0, -5.0]
    stage.set_intrinsics(camera_intrinsics(CAMERA))
    out = stage.update(field, yaw_rate_radps=0.5)
    assert out.derotation is DerotationStatus.APPLIED
    assert out.field.vx_pxps[0] < 5.0 - 0.5 * CAMERA.fx_px / 2  # at least omega fx removed


def test_bad_yaw_rates_and_modes_are_refused() -> None:
    pipe = pipeline(Derotation.IMU)
    with pytest.raises(InputError, match="yaw_rate_radps"):
        pipe.step(None, 0.0, yaw_rate_radps=math.nan)
    with pytest.raises(InputError, match="derotation"):
        TauStage(layout=RoiLayout.reference(), config=TauFilterConfig(),
                 derotation="imu")  # type: ignore[arg-type]  # fmt: skip


def test_derotation_key_is_validated() -> None:
    assert run_config({"perception.derotation": "imu"}).perception.derotation is Derotation.IMU
    assert run_config().perception.derotation is Derotation.NONE
    with pytest.raises(ConfigError, match=r"perception\.derotation.*did you mean 'imu'"):
        run_config({"perception.derotation": "imux"})
    with pytest.raises(ConfigError, match=r"perception\.derotation"):
        dataclasses.replace(TrackerConfig(), derotation="gyro")  # type: ignore[arg-type]

"""The navigation pipeline: seams at wire precision, one pooling rule, one principal point."""

from __future__ import annotations

import math

import numpy as np
import pytest

from taunav.errors import ConfigError, InputError
from taunav.perception import FrameSamples, LayoutPreset, RoiLayout, TauFilterConfig
from taunav.perception.intrinsics import CameraIntrinsics
from taunav.pipeline import (
    ControlStage,
    FlowStage,
    Pipeline,
    PipelineConfig,
    TauStage,
    flow_at_wire_precision,
)
from taunav.ros.convert import flow_from_wire, flow_to_wire, samples_from_wire, taus_to_wire
from taunav.types import FlowField

from ..perception.synth import texture, zoom

W, H = 320, 240
HZ = 30.0
SCALE = 1.02  # zoom per frame: every static point has tau = s dt / (s - 1) (see below)


def zoom_frames(n: int) -> list[np.ndarray]:
    base = texture(np.random.default_rng(3), width_px=W, height_px=H)
    return [zoom(base, SCALE**k) for k in range(n)]


def random_flow(rng: np.random.Generator, n: int = 200) -> FlowField:
    return FlowField(
        width_px=W, height_px=H, dt_s=1 / HZ, x_px=rng.uniform(0, W, n),
        y_px=rng.uniform(0, H, n), vx_pxps=rng.normal(0, 40, n), vy_pxps=rng.normal(0, 40, n),
        stamp_s=2.0,
    )  # fmt: skip


def test_flow_seam_is_the_wire() -> None:
    # What FlowStage hands on equals what a Tau node decodes from the OpticalFlow message.
    field = flow_at_wire_precision(random_flow(np.random.default_rng(0)))
    back = flow_from_wire(flow_to_wire(field))
    for name in ("x_px", "y_px", "vx_pxps", "vy_pxps"):
        assert np.array_equal(getattr(back, name), getattr(field, name))
    assert flow_at_wire_precision(field).x_px.tolist() == field.x_px.tolist()  # idempotent


def test_samples_seam_is_the_wire() -> None:
    # What TauStage hands on equals what a Controller node decodes from the TauValues message.
    stage = TauStage(layout=RoiLayout.reference(), config=TauFilterConfig())
    out = stage.update(flow_at_wire_precision(random_flow(np.random.default_rng(1))))
    message = taus_to_wire(out.frame_taus.to_roi_taus(), height=H, width=W, samples=out.samples)
    back = samples_from_wire(message)
    assert back is not None
    assert back.names == out.samples.names
    assert back.dt_s == pytest.approx(out.samples.dt_s, abs=2e-9)  # float32 dt on the wire
    for a, b in zip(back.taus_s, out.samples.taus_s, strict=True):
        assert np.array_equal(a, b)
    assert sum(back.counts) > 0


def test_pipeline_zoom_pin() -> None:
    # A zoom by s per frame about the image centre: a point at p moves to s p, so its tau
    # |p| / |p'| = s dt / (s - 1) (measured in the current frame) = 1.02 / 30 / 0.02 = 1.7 s,
    # the same in every region. One sense phase (alpha = 0.4 s = 12 frames at 30 Hz) pools it.
    pipeline = Pipeline()
    frames = zoom_frames(14)
    steps = [pipeline.step(frame, k / HZ) for k, frame in enumerate(frames)]
    perceived = [s.output.roi_taus for s in steps if s.output.roi_taus is not None]
    assert len(perceived) == 1
    taus = perceived[0]
    for name in ("far_left", "left", "right", "far_right"):
        assert getattr(taus, name) == pytest.approx(SCALE / HZ / (SCALE - 1), rel=0.03)
    # the per-frame taus of one frame agree with the pool
    frame_taus = steps[5].taus
    assert frame_taus is not None
    assert frame_taus.frame_taus["far_left"] == pytest.approx(1.7, rel=0.05)


def test_three_stages_over_the_wire_equal_the_pipeline() -> None:
    # The three-node chain in one process: each seam through its wire message.
    frames = zoom_frames(40)
    pipeline = Pipeline()
    flow_stage = FlowStage()
    layout = RoiLayout.reference()
    tau_stage = TauStage(layout=layout, config=TauFilterConfig())
    control = ControlStage(
        layout=layout, tau=TauFilterConfig(), controller=pipeline.config.controller
    )
    for k, frame in enumerate(frames):
        stamp_s = k / HZ
        expected = pipeline.step(frame, stamp_s).output
        flow = flow_stage.update(frame, stamp_s)
        samples = None
        if flow is not None:
            out = tau_stage.update(flow_from_wire(flow_to_wire(flow)))
            wire = taus_to_wire(out.frame_taus.to_roi_taus(), height=H, width=W,
                                samples=out.samples)  # fmt: skip
            samples = samples_from_wire(wire)
        got = control.step(samples, stamp_s)
        assert got.command == expected.command
        assert got.mode is expected.mode
        assert got.phase is expected.phase


def test_principal_point_rule() -> None:
    # intrinsics, else the configured point (per axis), else ((W - 1) / 2, (H - 1) / 2)
    stage = TauStage(layout=RoiLayout.reference(), config=TauFilterConfig())
    assert stage.principal_point_px(width=752, height=480) == (375.5, 239.5)
    half = TauStage(
        layout=RoiLayout.reference(), config=TauFilterConfig(), principal_point_px=(370.0, None)
    )
    assert half.principal_point_px(width=752, height=480) == (370.0, 239.5)
    camera = CameraIntrinsics(width=752, height=480, fx=400, fy=400, cx=380.0, cy=230.0)
    half.set_intrinsics(camera)
    assert half.principal_point_px(width=752, height=480) == (380.0, 230.0)
    # scaled to another image size (cv2.resize's pixel-centre mapping)
    assert half.principal_point_px(width=376, height=240) == (189.75, 114.75)
    with pytest.raises(ConfigError, match="principal_point_px"):
        PipelineConfig(principal_point_px=(math.nan, 1.0))


def test_control_stage_refuses_another_layout() -> None:
    control = ControlStage(
        layout=RoiLayout.reference(),
        tau=TauFilterConfig(),
        controller=PipelineConfig().controller,
    )
    eight = RoiLayout.preset(LayoutPreset.EIGHT)
    samples = FrameSamples(eight.names, tuple(np.ones(3) for _ in eight.names), 0.0, 0.1)
    with pytest.raises(InputError, match="layout"):
        control.step(samples, 0.1)
    with pytest.raises(InputError, match="finite"):
        control.step(None, math.nan)


def test_missing_frames_and_gaps() -> None:
    # A dropped frame: the next one is tracked from the last one given (dt = 2 frames); after
    # reset_tracks (a gap of skipped frames) the next frame starts new tracks: no flow.
    pipeline = Pipeline()
    frames = zoom_frames(6)
    assert pipeline.step(frames[0], 0.0).flow is None
    assert pipeline.step(frames[1], 1 / HZ).flow is not None
    assert pipeline.step(None, 2 / HZ).flow is None
    across = pipeline.step(frames[3], 3 / HZ).flow
    assert across is not None
    assert across.dt_s == pytest.approx(2 / HZ)
    pipeline.reset_tracks()
    assert pipeline.step(frames[4], 4 / HZ).flow is None
    assert pipeline.step(frames[5], 5 / HZ).flow is not None

"""Pins of the moving-object cue and the yield machine (taunav.control.yielding)."""

from __future__ import annotations

import math

import numpy as np

from taunav.config.control import ControllerConfig, MoversConfig
from taunav.control import Scene, SpaController
from taunav.control.yielding import (
    YieldOutcome,
    YieldState,
    path_approaching,
    start_yield,
    step_yield,
)
from taunav.perception import FrameSamples, TauAccumulator
from taunav.perception.accumulate import approaching_features, frame_samples
from taunav.perception.roi import RoiLayout
from taunav.types import FlowField

NAMES = ("far_left", "left", "centre", "right", "far_right")


def test_inward_flow_is_approaching_outward_is_not() -> None:
    # p = (+100, 0) px from the centre (100, 50): v = (-50, 0) px/s points at the centre,
    # inward component 50 >= 3 px/s and = |v|; v = (+50, 0) flows away (a static surface).
    field = FlowField(201, 101, 1 / 30, np.array([200.0, 200.0]), np.array([50.0, 50.0]),
                      np.array([-50.0, 50.0]), np.array([0.0, 0.0]))  # fmt: skip
    mask = approaching_features(field, principal_point_px=(100.0, 50.0))
    assert mask.tolist() == [True, False]
    # Sideways flow: p = (+100, 0), v = (-2.5, 50): inward 2.5 px/s < 3 and 5 % of |v|.
    sideways = FlowField(201, 101, 1 / 30, np.array([200.0]), np.array([50.0]),
                         np.array([-2.5]), np.array([50.0]))  # fmt: skip
    assert not approaching_features(sideways, principal_point_px=(100.0, 50.0)).any()


def test_frame_samples_count_approaching_features_per_region() -> None:
    # 120 x 60 image, centre (59.5, 29.5); reference regions: left x in [30, 50), right
    # [70, 90), rows [5, 35). One feature in each of left / right flowing inward, one in
    # right flowing outward: approaching = (0, 1, 0, 1, 0).
    field = FlowField(120, 60, 0.05, np.array([40.0, 80.0, 85.0]), np.array([20.0, 20.0, 20.0]),
                      np.array([20.0, -20.0, 20.0]), np.zeros(3))  # fmt: skip
    samples = frame_samples(field, layout=RoiLayout.reference())
    assert samples.approaching == (0, 1, 0, 1, 0)
    assert path_approaching(samples) == 2
    assert samples.as_float32().approaching == (0, 1, 0, 1, 0)


def test_path_regions_only_and_no_cue_without_counts() -> None:
    empty = tuple(np.zeros(0) for _ in NAMES)
    far = FrameSamples(NAMES, empty, 1.0, 0.05, approaching=(9, 0, 0, 0, 9))
    assert path_approaching(far) == 0  # the far regions see the walls beside the robot
    assert path_approaching(FrameSamples(NAMES, empty, 1.0, 0.05)) is None


CONFIG = MoversConfig(
    enabled=True, min_features=4, rest_min_features=2, clear_s=0.3, max_wait_s=2.0, cooldown_s=1.0
)


def test_wait_resumes_after_clear_s_without_the_cue() -> None:
    state = start_yield(YieldState(), stamp_s=10.0)
    state, outcome = step_yield(state, stamp_s=10.1, approaching=5, config=CONFIG)
    assert outcome is YieldOutcome.WAIT
    # 1 < rest_min_features: clear from 10.2; at 10.4 only 0.2 s clear, at 10.5 0.3 s.
    state, outcome = step_yield(state, stamp_s=10.2, approaching=1, config=CONFIG)
    state, outcome = step_yield(state, stamp_s=10.4, approaching=None, config=CONFIG)
    assert (outcome, state.clear_since_s) == (YieldOutcome.WAIT, 10.2)
    state, outcome = step_yield(state, stamp_s=10.5, approaching=0, config=CONFIG)
    assert outcome is YieldOutcome.RESUME
    assert not state.active


def test_the_cue_again_restarts_the_clear_time_and_max_wait_gives_up() -> None:
    state = start_yield(YieldState(), stamp_s=0.0)
    state, _ = step_yield(state, stamp_s=0.1, approaching=0, config=CONFIG)
    state, _ = step_yield(state, stamp_s=0.2, approaching=3, config=CONFIG)
    assert math.isnan(state.clear_since_s)
    state, outcome = step_yield(state, stamp_s=2.0, approaching=3, config=CONFIG)
    assert outcome is YieldOutcome.GIVE_UP
    assert state.ignore_until_s == 3.0  # 2.0 + cooldown_s


def _samples(stamp_s: float, approaching: int) -> FrameSamples:
    # Walls at tau 2 s in the outer regions (a corridor), a far centre; ``approaching``
    # features in the centre region.
    taus = (np.full(20, 2.0), np.full(20, 3.0), np.full(20, 20.0), np.full(20, 3.0),
            np.full(20, 2.0))  # fmt: skip
    return FrameSamples(NAMES, taus, stamp_s, 1 / 30, approaching=(0, 0, approaching, 0, 0))


def _run(controller: SpaController, frames: list[tuple[float, int]]) -> list[Scene]:
    return [controller.step(_samples(t, n), t).mode for t, n in frames]


def test_controller_stops_on_the_cue_and_resumes_after_it_clears() -> None:
    config = ControllerConfig(movers=CONFIG)
    controller = SpaController(config, accumulator=TauAccumulator())
    dt = 1 / 30
    # Sense phase 0.4 s: 13 frames with 1 approaching feature each (12 pooled after
    # settle_s, >= min_features 4) -> the perceive step at 0.4 s waits (zero command).
    frames = [(k * dt, 1) for k in range(13)]
    modes = _run(controller, frames)
    assert modes[-1] is Scene.YIELD
    out = controller.step(_samples(13 * dt, 3), 13 * dt)
    assert (out.mode, out.command.speed_mps, out.stopped) == (Scene.YIELD, 0.0, False)
    assert controller.needs_frame(14 * dt)
    # The object goes by: 0.3 s (9 frames) without the cue from frame 14 resumes at frame 23.
    resumed = [controller.step(_samples(k * dt, 0), k * dt) for k in range(14, 24)]
    assert [o.mode is Scene.YIELD for o in resumed] == [True] * 9 + [False]
    assert resumed[-1].command.speed_mps > 0.0
    assert controller.yield_state.waits == 1


def test_static_world_never_yields_and_disabled_ignores_the_cue() -> None:
    dt = 1 / 30
    frames = [(k * dt, 0) for k in range(60)]
    assert Scene.YIELD not in _run(SpaController(ControllerConfig(), accumulator=TauAccumulator()),
                                   frames)  # fmt: skip
    off = ControllerConfig(movers=MoversConfig(enabled=False, min_features=1))
    busy = [(k * dt, 50) for k in range(60)]
    assert Scene.YIELD not in _run(SpaController(off, accumulator=TauAccumulator()), busy)

"""Confusion, event delays and threshold sweeps of the scene study (pure, synthetic steps)."""

from __future__ import annotations

import math

import pytest

from taunav.config.control import SceneConfig
from taunav.control.scene import Scene
from taunav.experiments.scene_score import (
    SceneStep,
    confusion,
    effective_scene_config,
    macro_recall,
    scene_events,
    sweep_thresholds,
)
from taunav.sim.scene_truth import TruthScene
from taunav.types import RoiTaus

T = TruthScene
CORRIDOR_TAUS = RoiTaus(far_left=3.0, left=5.0, centre=math.nan, right=5.0, far_right=3.0)


def step(t_s: float, truth: TruthScene, classified: Scene, mode: Scene | None = None,
         taus: RoiTaus = CORRIDOR_TAUS) -> SceneStep:  # fmt: skip
    return SceneStep(t_s, truth, classified, classified if mode is None else mode, taus)


def test_confusion_and_macro_recall() -> None:
    steps = [
        step(0.0, T.CORRIDOR, Scene.CORRIDOR),
        step(0.5, T.CORRIDOR, Scene.CORRIDOR),
        step(1.0, T.CORRIDOR, Scene.TURN_LEFT, Scene.CORRIDOR),
        step(1.5, T.TURN_LEFT, Scene.TURN_LEFT),
        step(2.0, T.DEAD_END, Scene.CORRIDOR),
    ]
    table = confusion(steps)
    assert table["corridor"]["corridor"] == 2
    assert table["corridor"]["turn_left"] == 1
    assert sum(sum(row.values()) for row in table.values()) == 5
    assert set(table) == {t.value for t in TruthScene}
    assert set(table["open"]) == {s.value for s in Scene}
    # Corridor 2/3, turn_left 1/1; dead_end has no scene and is not scored: (2/3 + 1) / 2.
    assert macro_recall(table) == pytest.approx(5 / 6)
    assert macro_recall(confusion(steps, decided="mode")) == pytest.approx(1.0)
    assert macro_recall(confusion([step(0.0, T.OPEN, Scene.LOST)])) == 0.0
    with pytest.raises(ValueError, match="decided"):
        confusion(steps, decided="truth")


def test_event_delays() -> None:
    # Truth: corridor until 2.0, turn_left from 2.0 to 3.0, corridor again, an obstacle at 4.0.
    # The raw decision says turn_left at 2.5 (delay 0.5), the mode at 3.0 (delay 1.0); the
    # obstacle is decided 0.5 s before the geometry says so (-0.5) by the raw decision only.
    steps = [
        step(1.0, T.CORRIDOR, Scene.CORRIDOR),
        step(2.0, T.TURN_LEFT, Scene.CORRIDOR),
        step(2.5, T.TURN_LEFT, Scene.TURN_LEFT, Scene.CORRIDOR),
        step(3.0, T.TURN_LEFT, Scene.TURN_LEFT),
        step(3.5, T.CORRIDOR, Scene.OBSTACLE, Scene.CORRIDOR),
        step(4.0, T.OBSTACLE, Scene.CORRIDOR),
        step(4.5, T.CORRIDOR, Scene.CORRIDOR),
    ]
    events = scene_events(steps)
    assert [(e.scene, e.start_s, e.end_s) for e in events] == [
        (T.TURN_LEFT, 2.0, 3.0), (T.OBSTACLE, 4.0, 4.0)
    ]  # fmt: skip
    assert events[0].classified_delay_s == pytest.approx(0.5)
    assert events[0].mode_delay_s == pytest.approx(1.0)
    assert events[1].classified_delay_s == pytest.approx(-0.5)
    assert events[1].mode_delay_s is None
    # With no look-back the early decision does not count: missed.
    assert scene_events(steps, early_s=0.0)[1].classified_delay_s is None


def test_sweep_finds_the_threshold_that_separates_the_steps() -> None:
    # Two corridor steps (centre 8 s, far pair balanced) and two turn steps (centre 4 s, far
    # imbalance 3 - 1.5 = 1.5 s >= turn_imbalance_s 1 s). At laws.reference_speed_mps (0.5 m/s)
    # the thresholds are in effect as given.
    # The reference's 3 s threshold (the default is 6 s), so the sweep has a better one to find.
    scene = SceneConfig(turn_centre_tau_s=3.0)
    v_ref = 0.5
    assert effective_scene_config(scene, speed_mps=v_ref) == scene
    turn = RoiTaus(far_left=3.0, left=5.0, centre=4.0, right=3.0, far_right=1.5)
    corridor = RoiTaus(far_left=3.0, left=5.0, centre=8.0, right=5.0, far_right=3.0)
    steps = [step(0, T.CORRIDOR, Scene.CORRIDOR, taus=corridor),
             step(1, T.CORRIDOR, Scene.CORRIDOR, taus=corridor),
             step(2, T.TURN_LEFT, Scene.CORRIDOR, taus=turn),
             step(3, T.TURN_LEFT, Scene.CORRIDOR, taus=turn)]  # fmt: skip
    grids = {"turn_centre_tau_s": (3.0, 5.0, 9.0)}
    (result,) = sweep_thresholds(steps, scene=scene, speed_mps=v_ref, grids=grids)
    # 3 s: the 4 s centre is no turn (recall corridor 1, turn 0 -> 0.5); 5 s: both right (1.0);
    # 9 s: the corridor's 8 s centre qualifies but its sides are balanced (imbalance 0 < 1 s),
    # so it stays a corridor: 1.0. On the tie the value nearest the default 3 s wins: 5 s.
    assert result.values == (3.0, 5.0, 9.0)
    assert result.scores == pytest.approx((0.5, 1.0, 1.0))
    assert (result.default, result.default_score) == (3.0, 0.5)
    assert (result.best, result.best_score) == (5.0, 1.0)


def test_sweep_skips_values_that_break_the_order_checks() -> None:
    grids = {"obstacle_balance_s": (0.5, 2.0)}  # 2.0 > turn_imbalance_s = 1.0: refused
    (result,) = sweep_thresholds([step(0, T.CORRIDOR, Scene.CORRIDOR)], scene=SceneConfig(),
                                 speed_mps=1.0, grids=grids)  # fmt: skip
    assert result.values == (0.5,)

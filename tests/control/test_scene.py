"""Scene classification on crafted region taus, and its hysteresis."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest
from hypothesis import given
from hypothesis import strategies as st

from taunav.config.control import SceneConfig
from taunav.control.laws import Side
from taunav.control.scene import (
    Scene,
    SceneState,
    classify_scene,
    scene_applicable,
    side_imbalance_s,
    update_scene,
)
from taunav.types import RoiTaus

NAN = math.nan
# Turn: centre <= 3 s with |imbalance| >= 1 s; obstacle: centre <= 2 s with |imbalance| < 0.5 s.
CFG = SceneConfig(
    turn_centre_tau_s=3.0,
    turn_imbalance_s=1.0,
    obstacle_centre_tau_s=2.0,
    obstacle_balance_s=0.5,
    urgent_centre_tau_s=1.0,
    confirm_count=2,
    obstacle_confirm_count=2,
)

CORRIDOR = RoiTaus(far_left=2.0, left=4.0, centre=NAN, right=4.2, far_right=2.1)
TURN_LEFT = RoiTaus(far_left=6.0, left=5.0, centre=2.5, right=3.0, far_right=2.0)
TURN_RIGHT = RoiTaus(far_left=2.0, left=3.0, centre=2.5, right=5.0, far_right=6.0)
OBSTACLE = RoiTaus(far_left=2.0, left=3.0, centre=1.5, right=3.1, far_right=2.2)
WALL_RIGHT = RoiTaus(far_left=NAN, left=NAN, centre=NAN, right=3.0, far_right=1.5)
WALL_LEFT = RoiTaus(far_left=1.5, left=NAN, centre=8.0, right=NAN, far_right=NAN)
LOST = RoiTaus.missing()


@pytest.mark.parametrize(
    ("taus", "scene"),
    [
        (CORRIDOR, Scene.CORRIDOR),
        (TURN_LEFT, Scene.TURN_LEFT),  # fl - fr = 4 >= 1, centre 2.5 <= 3
        (TURN_RIGHT, Scene.TURN_RIGHT),
        (OBSTACLE, Scene.OBSTACLE),  # centre 1.5 <= 2, |fl - fr| = 0.2 < 0.5
        (WALL_RIGHT, Scene.SINGLE_WALL_RIGHT),
        (WALL_LEFT, Scene.SINGLE_WALL_LEFT),
        (LOST, Scene.LOST),
        (RoiTaus(centre=5.0), Scene.LOST),  # no side, nothing close ahead
        (RoiTaus(centre=1.0), Scene.OBSTACLE),  # no side, something close ahead
        # Balanced but centre between the obstacle (2 s) and turn (3 s) thresholds: corridor.
        (RoiTaus(2.0, 3.0, 2.5, 3.0, 2.0), Scene.CORRIDOR),
        # Small centre, imbalance between 0.5 and 1 s: neither obstacle nor turn.
        (RoiTaus(2.7, 3.0, 1.5, 3.0, 2.0), Scene.CORRIDOR),
        # Both sides but only a cross pair: single wall on the side of the far region.
        (RoiTaus(far_left=2.0, right=1.0), Scene.SINGLE_WALL_LEFT),
        (RoiTaus(left=2.0, far_right=1.0), Scene.SINGLE_WALL_RIGHT),
        # A wall ahead (centre 2.5 <= 3 s) and one side without regions: the opening of a
        # turn on that side, not a single wall to follow into the end wall.
        (replace(WALL_RIGHT, centre=2.5), Scene.TURN_LEFT),
        (replace(WALL_LEFT, centre=2.5), Scene.TURN_RIGHT),
        # Only a cross pair, wall ahead: towards the side with more room, by the largest valid
        # tau of each side (3.47 - 1.09 = 2.38 >= 1 s; the l-turn under indoor noise) ...
        (RoiTaus(left=3.47, centre=2.27, far_right=1.09), Scene.TURN_LEFT),
        # ... but a single wall as before when the room differs by less than 1 s.
        (RoiTaus(left=2.0, centre=2.27, far_right=1.5), Scene.SINGLE_WALL_RIGHT),
    ],
)
def test_classify(taus: RoiTaus, scene: Scene) -> None:
    assert classify_scene(taus, config=CFG) is scene


def test_scene_values_are_the_file_names() -> None:
    assert [s.value for s in Scene] == [
        "corridor",
        "turn_left",
        "turn_right",
        "single_wall_left",
        "single_wall_right",
        "obstacle",
        "lost",
        "yield",
    ]
    assert Scene.TURN_LEFT.side is Side.LEFT
    assert Scene.SINGLE_WALL_RIGHT.side is Side.RIGHT
    assert Scene.CORRIDOR.side is None


def test_imbalance_prefers_outer_pair() -> None:
    assert side_imbalance_s(TURN_LEFT) == pytest.approx(4.0)
    assert side_imbalance_s(RoiTaus(left=5.0, right=2.0)) == pytest.approx(3.0)
    assert side_imbalance_s(RoiTaus(far_left=5.0, right=2.0)) is None


def test_thresholds_are_parameters() -> None:
    # With a 2 s turn threshold the centre at 2.5 s is no longer a turn.
    assert classify_scene(TURN_LEFT, config=replace(CFG, turn_centre_tau_s=2.0)) is Scene.CORRIDOR
    assert (
        classify_scene(OBSTACLE, config=replace(CFG, obstacle_centre_tau_s=1.0)) is Scene.CORRIDOR
    )


def test_applicability() -> None:
    assert scene_applicable(Scene.CORRIDOR, CORRIDOR)
    assert not scene_applicable(Scene.CORRIDOR, WALL_RIGHT)
    assert scene_applicable(Scene.SINGLE_WALL_RIGHT, WALL_RIGHT)
    assert not scene_applicable(Scene.SINGLE_WALL_LEFT, WALL_RIGHT)
    assert scene_applicable(Scene.OBSTACLE, LOST)
    assert scene_applicable(Scene.LOST, LOST)
    # A turn can always act: without a complete pair it turns at the saturated rate.
    assert scene_applicable(Scene.TURN_LEFT, WALL_RIGHT)
    assert scene_applicable(Scene.TURN_RIGHT, LOST)


def run(sequence: list[RoiTaus], *, config: SceneConfig = CFG) -> list[Scene]:
    state = SceneState()
    modes = []
    for taus in sequence:
        state = update_scene(state, taus, config=config)
        modes.append(state.mode)
    return modes


def test_first_perception_leaves_lost_at_once() -> None:
    assert run([CORRIDOR]) == [Scene.CORRIDOR]


def test_hysteresis_holds_against_a_single_glitch() -> None:
    # One noisy sense phase that looks like a right turn does not flip the corridor mode.
    modes = run([CORRIDOR, CORRIDOR, TURN_RIGHT, CORRIDOR, CORRIDOR])
    assert modes == [Scene.CORRIDOR] * 5


def test_switches_after_the_required_count() -> None:
    modes = run([CORRIDOR, TURN_LEFT, TURN_LEFT, TURN_LEFT])
    assert modes == [Scene.CORRIDOR, Scene.CORRIDOR, Scene.TURN_LEFT, Scene.TURN_LEFT]
    modes = run([CORRIDOR] + [TURN_LEFT] * 3, config=replace(CFG, confirm_count=3))
    assert modes == [Scene.CORRIDOR, Scene.CORRIDOR, Scene.CORRIDOR, Scene.TURN_LEFT]
    assert run([CORRIDOR, TURN_LEFT], config=replace(CFG, confirm_count=1))[-1] is Scene.TURN_LEFT


def test_alternating_candidates_restart_the_count() -> None:
    modes = run([CORRIDOR, TURN_LEFT, TURN_RIGHT, TURN_LEFT, TURN_RIGHT])
    assert modes == [Scene.CORRIDOR] * 5


def test_switch_is_immediate_when_the_mode_law_cannot_run() -> None:
    # Corridor needs a left/right pair; a single-wall view has none, so no waiting.
    assert run([CORRIDOR, WALL_RIGHT]) == [Scene.CORRIDOR, Scene.SINGLE_WALL_RIGHT]
    # ... and no valid region at all: lost at once.
    assert run([CORRIDOR, LOST]) == [Scene.CORRIDOR, Scene.LOST]
    # A single wall can still run on a corridor view: the switch back waits for confirmation.
    assert run([WALL_RIGHT, CORRIDOR, CORRIDOR]) == [
        Scene.SINGLE_WALL_RIGHT,
        Scene.SINGLE_WALL_RIGHT,
        Scene.CORRIDOR,
    ]


def test_urgent_obstacle_skips_hysteresis() -> None:
    urgent = RoiTaus(far_left=2.0, left=3.0, centre=0.9, right=3.0, far_right=2.0)
    assert run([CORRIDOR, urgent]) == [Scene.CORRIDOR, Scene.OBSTACLE]
    assert run([CORRIDOR, OBSTACLE]) == [Scene.CORRIDOR, Scene.CORRIDOR]  # 1.5 s: not urgent


def test_obstacles_can_need_fewer_confirmations() -> None:
    quick = replace(CFG, obstacle_confirm_count=1)
    assert run([CORRIDOR, OBSTACLE], config=quick) == [Scene.CORRIDOR, Scene.OBSTACLE]
    # ... but leaving the obstacle still needs confirm_count = 2.
    assert run([OBSTACLE, CORRIDOR, CORRIDOR], config=quick) == [
        Scene.OBSTACLE,
        Scene.OBSTACLE,
        Scene.CORRIDOR,
    ]
    assert run([CORRIDOR, TURN_LEFT], config=quick) == [Scene.CORRIDOR, Scene.CORRIDOR]


def test_raw_scene_is_reported() -> None:
    state = update_scene(SceneState(), CORRIDOR, config=CFG)
    state = update_scene(state, TURN_RIGHT, config=CFG)
    assert (state.mode, state.raw, state.count) == (Scene.CORRIDOR, Scene.TURN_RIGHT, 1)


tau_or_nan = st.one_of(st.just(NAN), st.floats(min_value=-1e6, max_value=1e6, allow_nan=False))
roi = st.builds(RoiTaus, tau_or_nan, tau_or_nan, tau_or_nan, tau_or_nan, tau_or_nan)


@given(sequence=st.lists(roi, min_size=1, max_size=20))
def test_hysteresis_mode_is_always_applicable(sequence: list[RoiTaus]) -> None:
    # Whatever the taus, the mode the controller acts on can be evaluated on them.
    state = SceneState()
    for taus in sequence:
        state = update_scene(state, taus, config=CFG)
        assert scene_applicable(state.mode, taus)


def test_an_obstacle_must_look_nearer_than_the_view_beside_it() -> None:
    # The end wall of a left bend seen before its opening (752x480, 1 m/s): the outer pair is
    # balanced (0.92 vs 0.98) and the centre small (3.4 s), but the right inner region sees
    # that same wall nearer (1.9 s): a wall across the view, not an object with room beside
    # it. 3.4 > 0.85 x 1.9: no obstacle.
    end_wall = RoiTaus(far_left=0.92, left=3.3, centre=3.4, right=1.93, far_right=0.98)
    assert classify_scene(end_wall, config=SceneConfig()) is not Scene.OBSTACLE
    # The 0.6 m box of central-obstacle 1.4 m ahead: the inner regions see past it (3.9 s):
    # 3.07 <= 0.85 x 3.9 = 3.3.
    box = RoiTaus(far_left=2.64, left=3.90, centre=3.07, right=3.95, far_right=2.36)
    assert classify_scene(box, config=SceneConfig()) is Scene.OBSTACLE
    # A 0.9 m box 2.3 m ahead fills the inner regions too (centre 2.55 s, inner 2.08 and
    # 2.16 s at 1 m/s): not nearer than the view beside it, so not an obstacle (a known miss;
    # the noisy centre of a narrow corridor looks the same).
    wide = RoiTaus(far_left=1.30, left=2.08, centre=2.55, right=2.16, far_right=1.39)
    assert classify_scene(wide, config=SceneConfig()) is not Scene.OBSTACLE
    # Without a valid inner region the test cannot be made, and is not.
    assert classify_scene(replace(end_wall, left=NAN, right=NAN), config=SceneConfig()) is (
        Scene.OBSTACLE
    )
    # A ratio of 1000 or more switches it off.
    off = replace(SceneConfig(), obstacle_inner_ratio=1000.0)
    assert classify_scene(end_wall, config=off) is Scene.OBSTACLE

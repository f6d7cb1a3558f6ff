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
    opened_side,
    scene_applicable,
    side_imbalance_s,
    update_scene,
)
from taunav.errors import InputError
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


# The l-turn under sensor fault occlude_right (188x120, seed 2): the step before the fault saw
# all four sides, the left roomier by 9.09 - 4.32 = 4.77 s; then the right half went dark.
BEFORE_COVER = RoiTaus(far_left=9.09, left=7.32, centre=5.89, right=5.34, far_right=4.32)
COVERED_RIGHT = RoiTaus(far_left=NAN, left=7.83, centre=2.5, right=NAN, far_right=NAN)


def test_a_side_that_vanishes_is_not_an_opening() -> None:
    # Without the previous step, the empty right side with a wall ahead is a turn's opening.
    assert classify_scene(COVERED_RIGHT, config=CFG) is Scene.TURN_RIGHT
    # Both right regions were valid one perceive step ago: they went out of view. The turn
    # follows the imbalance seen then (left roomier by 4.77 s >= 1 s).
    assert classify_scene(COVERED_RIGHT, config=CFG, previous=BEFORE_COVER) is Scene.TURN_LEFT
    # Balanced before (|4.6 - 4.32| < 1 s): no direction to go by, so the wall still seen is
    # followed (thesis 8.3) rather than a guess turned into.
    balanced = replace(BEFORE_COVER, far_left=4.6)
    assert classify_scene(COVERED_RIGHT, config=CFG, previous=balanced) is Scene.SINGLE_WALL_LEFT
    # An opening empties its side region by region: one region left the step before is not a
    # vanished side, and the rule turns into the opening as before.
    opening = replace(BEFORE_COVER, far_right=NAN)
    assert classify_scene(COVERED_RIGHT, config=CFG, previous=opening) is Scene.TURN_RIGHT
    # Covering the side that was roomier (the opening side of the turn) turns into it.
    covered_left = RoiTaus(far_left=NAN, left=NAN, centre=2.5, right=5.0, far_right=4.0)
    assert classify_scene(covered_left, config=CFG, previous=BEFORE_COVER) is Scene.TURN_LEFT


def test_update_scene_remembers_the_previous_taus() -> None:
    state = update_scene(SceneState(), BEFORE_COVER, config=CFG)
    assert state.taus is BEFORE_COVER
    # The vanished side is judged against the remembered step: no turn into the dark side.
    state = update_scene(state, COVERED_RIGHT, config=CFG)
    assert state.raw is Scene.TURN_LEFT
    with pytest.raises(InputError, match=r"SceneState\.taus: expected RoiTaus or None"):
        SceneState(taus=(1.0, 2.0))  # type: ignore[arg-type]
    with pytest.raises(InputError, match=r"SceneState\.opened: expected a Side or None"):
        SceneState(opened="left")  # type: ignore[arg-type]
    with pytest.raises(InputError, match=r"expected a finite opened_s and a bool remembered"):
        SceneState(opened_s=math.nan)
    with pytest.raises(InputError, match=r"expected a finite opened_s and a bool remembered"):
        SceneState(remembered=1)  # type: ignore[arg-type]


# The 105 degree bend (2.2 m, 90 degree camera, seed 1): the inner wall ends at 21.77 s and the
# far-left tau jumps from 2.61 to 6.20 s (+3.59 >= the 2 s opening_jump_s); 5.3 s later the
# whole view is the wall beyond the corner, balanced (fl - fr = -0.97 s, below the 1 s turn
# threshold) and every side within 1.6 x of the centre's 3.04 s, either way.
BEFORE_OPEN = RoiTaus(
    far_left=2.61, left=7.68, centre=9.00, right=7.14, far_right=4.18, stamp_s=21.10
)
OPENED = RoiTaus(far_left=6.20, left=7.77, centre=8.34, right=6.20, far_right=3.71, stamp_s=21.77)
WALL_ACROSS = RoiTaus(
    far_left=2.53, left=2.70, centre=3.04, right=3.38, far_right=3.50, stamp_s=27.10
)
MEMORY = replace(CFG, opening_memory_s=8.0, corner_centre_tau_s=3.5, turn_centre_tau_s=6.0)


def test_opened_side() -> None:
    assert opened_side((BEFORE_OPEN,), OPENED, jump_s=2.0) is Side.LEFT
    assert opened_side((BEFORE_OPEN,), OPENED, jump_s=4.0) is None  # a 3.59 s rise only
    # A far region lost counts as opened; both sides opening at once tells nothing.
    assert opened_side((BEFORE_OPEN,), replace(OPENED, far_left=NAN), jump_s=2.0) is Side.LEFT
    assert opened_side((BEFORE_OPEN,), replace(OPENED, far_right=7.0), jump_s=2.0) is None
    assert opened_side((replace(BEFORE_OPEN, far_right=NAN),), OPENED, jump_s=2.0) is Side.LEFT


def test_a_wall_across_turns_towards_the_remembered_opening() -> None:
    assert classify_scene(WALL_ACROSS, config=MEMORY) is Scene.CORRIDOR  # no memory: ch. 8
    assert classify_scene(WALL_ACROSS, config=MEMORY, opened=Side.LEFT) is Scene.TURN_LEFT
    assert classify_scene(WALL_ACROSS, config=MEMORY, opened=Side.RIGHT) is Scene.TURN_RIGHT
    # Not yet near (centre 3.6 s > 3.5 s), or a side farther than 1.6 x the centre: corridor.
    far = replace(WALL_ACROSS, centre=3.6)
    assert classify_scene(far, config=MEMORY, opened=Side.LEFT) is Scene.CORRIDOR
    room = replace(WALL_ACROSS, right=5.0)  # 5.0 > 1.6 x 3.04 = 4.86
    assert classify_scene(room, config=MEMORY, opened=Side.LEFT) is Scene.CORRIDOR
    # Walls beside much nearer than a (phantom) centre: a corridor, not a facing wall
    # (1.8 x 1.6 = 2.88 < 3.04).
    beside = replace(WALL_ACROSS, left=1.8)
    assert classify_scene(beside, config=MEMORY, opened=Side.LEFT) is Scene.CORRIDOR
    # The centre lost, the sides within 3.5 s and within 1.6 x of each other (2.53 to 3.50):
    # still a wall across; with a side at 1.5 s (3.50 / 1.5 = 2.3) they are walls beside.
    blind_centre = replace(WALL_ACROSS, centre=NAN)
    assert classify_scene(blind_centre, config=MEMORY, opened=Side.LEFT) is Scene.TURN_LEFT
    corridor = replace(blind_centre, far_left=1.5)
    assert classify_scene(corridor, config=MEMORY, opened=Side.LEFT) is Scene.CORRIDOR


def test_update_scene_remembers_an_opening_for_opening_memory_s() -> None:
    state = SceneState(mode=Scene.CORRIDOR)
    for taus in (BEFORE_OPEN, OPENED):
        state = update_scene(state, taus, config=MEMORY)
    assert (state.opened, state.opened_s, state.mode) == (Side.LEFT, 21.77, Scene.CORRIDOR)
    # 5.33 s later (within 8 s) the wall across: the turn at once, no hysteresis, remembered.
    turned = update_scene(state, WALL_ACROSS, config=MEMORY)
    assert (turned.mode, turned.remembered) == (Scene.TURN_LEFT, True)
    # Forgotten after 8 s; and with the memory off nothing is remembered at all.
    late = update_scene(state, replace(WALL_ACROSS, stamp_s=30.0), config=MEMORY)
    assert (late.mode, late.remembered) == (Scene.CORRIDOR, False)
    off = replace(MEMORY, opening_memory_s=0.0)  # the memory's default is 8 s
    state = SceneState(mode=Scene.CORRIDOR)
    for taus in (BEFORE_OPEN, OPENED, WALL_ACROSS):
        state = update_scene(state, taus, config=off)
    assert (state.opened, state.mode, state.remembered) == (None, Scene.CORRIDOR, False)

"""The pure pieces of the perceive step: the Single Wall set-point at a switch and the centre
reading judged by its track (control.choose, control.centre.read_centre)."""

from __future__ import annotations

import math

import pytest

from taunav.config.control import LawsConfig, RecoveryConfig, SceneConfig, SingleWallSetpoint
from taunav.control.centre import CentreTrack, read_centre, update_centre_track
from taunav.control.choose import choose_yaw_rate, single_wall_setpoint
from taunav.control.scene import Scene
from taunav.types import RoiTaus

ADAPTIVE = LawsConfig(c_mode=SingleWallSetpoint.TAU_AT_SWITCH)  # clamps 0.3 s .. 20 s


@pytest.mark.parametrize(
    ("mode", "taus", "expected_s"),
    [
        # the far region is read when valid (ch. 8.3)
        (Scene.SINGLE_WALL_LEFT, RoiTaus(far_left=2.5, left=4.0), 2.5),
        (Scene.SINGLE_WALL_RIGHT, RoiTaus(far_right=7.0, right=1.0, far_left=3.0), 7.0),
        # far missing: the inner one, clamped up to c_min_s
        (Scene.SINGLE_WALL_LEFT, RoiTaus(left=0.1), 0.3),
        # clamped down to c_max_s
        (Scene.SINGLE_WALL_RIGHT, RoiTaus(far_right=50.0), 20.0),
        # negative taus (receding wall) clamp to c_min_s too
        (Scene.SINGLE_WALL_RIGHT, RoiTaus(far_right=-3.0), 0.3),
        # no region on the wall's side, or a mode without a side: the fixed set-point (2 s)
        (Scene.SINGLE_WALL_LEFT, RoiTaus(far_right=5.0, right=5.0), 2.0),
        (Scene.CORRIDOR, RoiTaus(far_left=5.0, far_right=5.0), 2.0),
    ],
)
def test_single_wall_setpoint_at_switch(mode: Scene, taus: RoiTaus, expected_s: float) -> None:
    assert single_wall_setpoint(mode, taus, laws=ADAPTIVE) == expected_s


def test_single_wall_setpoint_fixed_ignores_the_taus() -> None:
    laws = LawsConfig(c_single_wall_s=1.25)
    assert single_wall_setpoint(Scene.SINGLE_WALL_LEFT, RoiTaus(far_left=9.0), laws=laws) == 1.25


RECOVERY = RecoveryConfig()  # confirm_count 2, track_memory 2, tolerance 0.3 s / 25 %
SCENE = SceneConfig()
SPEED_MPS = 0.5


def _track(*taus_s: float, step_m: float) -> CentreTrack:
    track = CentreTrack()
    for i, tau_s in enumerate(taus_s):
        track = update_centre_track(
            track,
            tau_s=tau_s,
            speed_mps=SPEED_MPS,
            travelled_m=step_m if i else 0.0,
            turned_rad=0.0,
            config=RECOVERY,
        )
    return track


def test_read_centre_drops_a_lone_centre_that_would_be_an_obstacle() -> None:
    # One reading (support 1 < confirm_count 2); centre 1 s <= 3.5 s, sides balanced, 1 <=
    # 0.85 x 6: an obstacle scene if the centre stayed. Inner 6 > 1.25 x far 4: side walls,
    # not a surface across the path.
    taus = RoiTaus(far_left=4.0, left=6.0, centre=1.0, right=6.0, far_right=4.0)
    reading = read_centre(
        _track(1.0, step_m=0.0),
        taus,
        speed_mps=SPEED_MPS,
        cruise_mps=SPEED_MPS,
        recovery=RECOVERY,
        scene=SCENE,
    )
    assert math.isnan(reading.taus.centre)
    assert reading.taus.left == 6.0
    assert math.isnan(reading.centre_s)
    assert math.isnan(reading.ahead_s)


def test_read_centre_confirms_then_stops_for_an_approached_surface() -> None:
    # Readings 2 s, 1.5 s, 1 s at 0.5 m/s with 0.25 m driven between: 1.0 m, 0.75 m, 0.5 m,
    # each as predicted. Two agree: confirmed (centre kept); three: stop for it (extra 1).
    taus = RoiTaus(far_left=4.0, left=6.0, centre=1.5, right=6.0, far_right=4.0)
    two = read_centre(
        _track(2.0, 1.5, step_m=0.25),
        taus,
        speed_mps=SPEED_MPS,
        cruise_mps=SPEED_MPS,
        recovery=RECOVERY,
        scene=SCENE,
    )
    assert two.taus.centre == 1.5
    assert two.centre_s == 1.5
    assert math.isnan(two.ahead_s)
    three = read_centre(
        _track(2.0, 1.5, 1.0, step_m=0.25),
        RoiTaus(far_left=4.0, left=6.0, centre=1.0, right=6.0, far_right=4.0),
        speed_mps=SPEED_MPS,
        cruise_mps=SPEED_MPS,
        recovery=RECOVERY,
        scene=SCENE,
    )
    assert three.centre_s == 1.0
    assert three.ahead_s == 1.0


def test_read_centre_scales_to_the_cruising_speed_and_sees_a_wall() -> None:
    # Sensed creeping at 0.12 m/s: every tau times 0.12 / 0.5. No centre; inner 2 s <= 1.25 x
    # far 1.8 s on both sides: a surface across the path at the larger inner tau.
    taus = RoiTaus(far_left=1.8, left=2.0, right=1.9, far_right=1.8)
    reading = read_centre(
        CentreTrack(),
        taus,
        speed_mps=0.12,
        cruise_mps=SPEED_MPS,
        recovery=RECOVERY,
        scene=SCENE,
    )
    factor = 0.12 / SPEED_MPS
    assert reading.taus.far_left == 1.8 * factor
    assert reading.taus.right == 1.9 * factor
    assert reading.ahead_s == 2.0 * factor
    assert math.isnan(reading.centre_s)


def test_a_remembered_turn_is_made_at_the_saturated_rate() -> None:
    laws = LawsConfig()  # k'f = 1.3 rad/s per s, saturation 1 rad/s
    wall = RoiTaus(far_left=2.53, left=2.70, centre=3.04, right=3.38, far_right=3.50)
    # The turn law on a balanced wall: 1.3 x (2.53 - 3.50) = -1.26, saturated to -1: it would
    # turn right, away from the opening remembered on the left.
    assert choose_yaw_rate(Scene.TURN_LEFT, wall, laws=laws) == -1.0
    assert choose_yaw_rate(Scene.TURN_LEFT, wall, laws=laws, remembered=True) == 1.0
    assert choose_yaw_rate(Scene.TURN_RIGHT, wall, laws=laws, remembered=True) == -1.0

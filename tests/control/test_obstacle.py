"""The obstacle manoeuvre's state machine on scripted perceive steps."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

from taunav.config.control import ObstacleConfig, ObstacleOffset
from taunav.control.laws import Side
from taunav.control.obstacle import (
    ObstacleAction,
    ObstaclePhase,
    ObstacleState,
    arc_lateral_m,
    choose_free_side,
    step_obstacle,
)
from taunav.control.scene import Scene
from taunav.types import RoiTaus

NAN = math.nan
# Obstacle 1.5 s ahead, sides balanced, a little more room on the right (3.2 vs 3.0 inner).
AHEAD = RoiTaus(far_left=2.0, left=3.0, centre=1.5, right=3.2, far_right=2.1)
CLEAR = RoiTaus(far_left=2.0, left=3.0, centre=NAN, right=1.0, far_right=0.8)
# 0.8 rad/s offset until 0.35 rad turned, interleaved with sense phases; pass 2 s; 2 attempts;
# no S-curve (offset_lateral_m = 0: pass right after the offset). The S-curve has its own tests.
CFG = ObstacleConfig(
    offset_yaw_rate_radps=0.8,
    offset_heading_rad=0.35,
    offset_lateral_m=0.0,
    hold_offset=False,
    offset_timeout_s=2.0,
    pass_s=2.0,
    max_attempts=2,
    emergency_centre_tau_s=0.6,
)


def step(
    state: ObstacleState,
    *,
    scene: Scene,
    raw: Scene | None = None,
    taus: RoiTaus = AHEAD,
    stamp_s: float,
    turned_rad: float = 0.0,
    shifted_m: float = 0.0,
    config: ObstacleConfig = CFG,
):
    return step_obstacle(
        state,
        scene=scene,
        raw=scene if raw is None else raw,
        taus=taus,
        stamp_s=stamp_s,
        turned_rad=turned_rad,
        shifted_m=shifted_m,
        speed_mps=0.5,
        straight_s=0.4,
        config=config,
    )


def test_free_side() -> None:
    # Right mean (3.2 + 2.1) / 2 = 2.65 > left (3.0 + 2.0) / 2 = 2.5: more room on the right.
    assert choose_free_side(AHEAD, default=Side.LEFT) is Side.RIGHT
    assert choose_free_side(RoiTaus(2.0, 3.0, 1.0, 3.0, 2.0), default=Side.RIGHT) is Side.RIGHT
    assert choose_free_side(RoiTaus(centre=1.0), default=Side.LEFT) is Side.LEFT
    # The inner pair decides before the means: an object a little right of the centre line,
    # far regions on the walls (left mean (1.237 + 2.532) / 2 = 1.88 < right (2.454 + 1.372)
    # / 2 = 1.91), inner left 2.532 > right 2.454: left.
    off_right = RoiTaus(far_left=1.237, left=2.532, centre=3.3, right=2.454, far_right=1.372)
    assert choose_free_side(off_right, default=Side.RIGHT) is Side.LEFT
    # Without the inner pair, the means.
    assert choose_free_side(replace(off_right, left=NAN), default=Side.LEFT) is Side.RIGHT


def test_idle_ignores_other_scenes() -> None:
    decision = step(ObstacleState(), scene=Scene.CORRIDOR, taus=CLEAR, stamp_s=1.0)
    assert decision.action is ObstacleAction.NONE
    assert decision.state.phase is ObstaclePhase.IDLE


def test_scripted_offset_pass_idle() -> None:
    # t = 0: obstacle -> offset to the right (more room) at -0.8 rad/s.
    d = step(ObstacleState(), scene=Scene.OBSTACLE, stamp_s=0.0)
    assert d.action is ObstacleAction.OFFSET
    assert d.state.side is Side.RIGHT
    assert d.yaw_rate_radps == pytest.approx(-0.8)
    # t = 0.65: one act phase of 0.25 s at -0.8 turned -0.2 rad; 0.2 < 0.35: keep offsetting.
    d = step(d.state, scene=Scene.OBSTACLE, stamp_s=0.65, turned_rad=-0.2)
    assert d.action is ObstacleAction.OFFSET
    assert d.state.turned_rad == pytest.approx(-0.2)
    # t = 1.3: -0.4 rad turned >= 0.35: the offset is done; the object is off-centre now.
    d = step(
        d.state, scene=Scene.CORRIDOR, raw=Scene.CORRIDOR, taus=CLEAR, stamp_s=1.3, turned_rad=-0.2
    )
    assert d.action is ObstacleAction.PASS
    assert d.state.phase is ObstaclePhase.PASS
    # During pass (2 s) the controller balances around the object.
    d = step(d.state, scene=Scene.CORRIDOR, taus=CLEAR, stamp_s=2.6)
    assert d.action is ObstacleAction.PASS
    # t = 3.3 = 1.3 + 2: back to idle.
    d = step(d.state, scene=Scene.CORRIDOR, taus=CLEAR, stamp_s=3.3)
    assert d.action is ObstacleAction.NONE
    assert d.state == ObstacleState()


def test_turning_the_wrong_way_does_not_count() -> None:
    d = step(ObstacleState(), scene=Scene.OBSTACLE, stamp_s=0.0)
    assert d.state.side is Side.RIGHT
    d = step(d.state, scene=Scene.OBSTACLE, stamp_s=0.5, turned_rad=+1.0)  # a left turn
    assert d.action is ObstacleAction.OFFSET


def test_offset_timeout() -> None:
    d = step(ObstacleState(), scene=Scene.OBSTACLE, stamp_s=0.0)
    d = step(d.state, scene=Scene.OBSTACLE, stamp_s=2.0)  # nothing turned, offset_timeout_s = 2
    assert d.state.phase is ObstaclePhase.PASS


def test_obstacle_again_in_pass_retries_then_stops() -> None:
    d = step(ObstacleState(), scene=Scene.OBSTACLE, stamp_s=0.0)
    d = step(d.state, scene=Scene.OBSTACLE, stamp_s=1.0, turned_rad=-0.4)
    assert d.state.phase is ObstaclePhase.PASS
    d = step(d.state, scene=Scene.CORRIDOR, raw=Scene.OBSTACLE, stamp_s=1.65)
    assert d.action is ObstacleAction.OFFSET  # second attempt; AHEAD still favours the right
    assert (d.state.attempts, d.state.side) == (2, Side.RIGHT)
    d = step(d.state, scene=Scene.OBSTACLE, stamp_s=2.3, turned_rad=-0.4)
    assert d.state.phase is ObstaclePhase.PASS
    d = step(d.state, scene=Scene.OBSTACLE, stamp_s=2.95)  # still dead ahead: give up
    assert d.action is ObstacleAction.STOP
    assert d.state.phase is ObstaclePhase.STOPPED
    # Latched: a clear view does not release it.
    d = step(d.state, scene=Scene.CORRIDOR, taus=CLEAR, stamp_s=10.0)
    assert d.action is ObstacleAction.STOP


def test_a_renewed_obstacle_in_pass_chooses_the_free_side_again() -> None:
    # First offset to the right (AHEAD has more room on the right). Having turned right, the
    # robot now faces the right wall, which looks like an obstacle with the right side the
    # nearer one: left mean (3.0 + 2.5) / 2 = 2.75 > right (1.2 + 1.0) / 2 = 1.1. Keeping
    # the first side would steer into that wall; the retry must go left.
    d = step(ObstacleState(), scene=Scene.OBSTACLE, stamp_s=0.0)
    assert d.state.side is Side.RIGHT
    d = step(d.state, scene=Scene.OBSTACLE, stamp_s=1.0, turned_rad=-0.4)
    assert d.state.phase is ObstaclePhase.PASS
    facing_wall = RoiTaus(far_left=2.5, left=3.0, centre=1.5, right=1.2, far_right=1.0)
    d = step(d.state, scene=Scene.CORRIDOR, raw=Scene.OBSTACLE, taus=facing_wall, stamp_s=1.65)
    assert d.action is ObstacleAction.OFFSET
    assert (d.state.attempts, d.state.side) == (2, Side.LEFT)
    assert d.yaw_rate_radps > 0.0  # left


def test_emergency_stops_at_once() -> None:
    close = RoiTaus(far_left=2.0, left=3.0, centre=0.5, right=3.0, far_right=2.0)  # 0.5 <= 0.6
    d = step(ObstacleState(), scene=Scene.OBSTACLE, taus=close, stamp_s=0.0)
    assert d.action is ObstacleAction.STOP
    d = step(ObstacleState(), scene=Scene.OBSTACLE, stamp_s=0.0)
    d = step(d.state, scene=Scene.OBSTACLE, taus=close, stamp_s=0.65, turned_rad=-0.1)
    assert d.action is ObstacleAction.STOP


def test_single_wall_offset_keeps_the_other_wall_farther() -> None:
    cfg = replace(CFG, offset=ObstacleOffset.SINGLE_WALL, k_offset=1.0, offset_tau_delta_s=1.0)
    d = step(ObstacleState(), scene=Scene.OBSTACLE, stamp_s=0.0, config=cfg)
    # Offset right, so the LEFT wall is the reference: c = tau_fl(t0) + 1 = 3.0 s. Single Wall
    # left: u = k (tau_fl - c) = 1 (2.0 - 3.0) = -1.0, saturated to the offset rate 0.8: -0.8.
    assert d.state.side is Side.RIGHT
    assert d.state.c_offset_s == pytest.approx(3.0)
    assert d.yaw_rate_radps == pytest.approx(-0.8)
    # Later the left wall is at tau 2.6: u = 2.6 - 3.0 = -0.4 (still right, unsaturated).
    later = RoiTaus(far_left=2.6, left=3.0, centre=1.8, right=2.0, far_right=1.5)
    d = step(d.state, scene=Scene.OBSTACLE, taus=later, stamp_s=0.65, turned_rad=-0.2, config=cfg)
    assert d.yaw_rate_radps == pytest.approx(-0.4)
    # Past the set-point the law would turn back left, into the object: clipped to 0.
    past = RoiTaus(far_left=3.5, left=3.0, centre=1.8, right=2.0, far_right=1.5)
    d = step(d.state, scene=Scene.OBSTACLE, taus=past, stamp_s=1.3, turned_rad=-0.1, config=cfg)
    assert d.yaw_rate_radps == 0.0


def test_disabled_manoeuvre_balances_but_still_stops_in_emergency() -> None:
    cfg = replace(CFG, enabled=False)
    d = step(ObstacleState(), scene=Scene.OBSTACLE, stamp_s=0.0, config=cfg)
    assert (d.action, d.state.phase) == (ObstacleAction.PASS, ObstaclePhase.IDLE)
    close = RoiTaus(far_left=2.0, left=3.0, centre=0.3, right=3.0, far_right=2.0)
    d = step(ObstacleState(), scene=Scene.OBSTACLE, taus=close, stamp_s=0.0, config=cfg)
    assert d.action is ObstacleAction.STOP


def test_held_offset_asks_for_the_whole_turn() -> None:
    cfg = replace(CFG, hold_offset=True)
    d = step(ObstacleState(), scene=Scene.OBSTACLE, stamp_s=0.0, config=cfg)
    # 0.35 rad at 0.8 rad/s: hold for 0.4375 s.
    assert d.hold_s == pytest.approx(0.35 / 0.8)
    # Already turned -0.3 of -0.35 rad: 0.05 rad left, 0.0625 s.
    d = step(d.state, scene=Scene.OBSTACLE, stamp_s=0.5, turned_rad=-0.3, config=cfg)
    assert d.hold_s == pytest.approx(0.05 / 0.8)
    # Capped by what is left of the 2 s timeout.
    slow = replace(cfg, offset_yaw_rate_radps=0.1)
    d = step(ObstacleState(), scene=Scene.OBSTACLE, stamp_s=0.0, config=slow)
    assert d.hold_s == pytest.approx(2.0)
    # Closed-loop (SINGLE_WALL) offsets are never held.
    sw = replace(cfg, offset=ObstacleOffset.SINGLE_WALL)
    assert step(ObstacleState(), scene=Scene.OBSTACLE, stamp_s=0.0, config=sw).hold_s == 0.0


def test_arc_lateral_pins() -> None:
    # Straight across the reference heading (psi = 90 deg): all of v t is lateral.
    assert arc_lateral_m(
        speed_mps=0.5, yaw_rate_radps=0.0, heading_rad=math.pi / 2, duration_s=2.0
    ) == pytest.approx(1.0)
    # A quarter circle to the left from heading 0 at v = 0.5, w = 1: radius 0.5 m, it ends
    # 0.5 m to the left; to the right (w = -1) 0.5 m to the right.
    quarter = {"speed_mps": 0.5, "heading_rad": 0.0, "duration_s": math.pi / 2}
    assert arc_lateral_m(yaw_rate_radps=1.0, **quarter) == pytest.approx(0.5)
    assert arc_lateral_m(yaw_rate_radps=-1.0, **quarter) == pytest.approx(-0.5)
    # A tiny yaw rate tends to the straight formula: v t sin(psi) with psi ~ 0.3.
    assert arc_lateral_m(
        speed_mps=1.0, yaw_rate_radps=1e-12, heading_rad=0.3, duration_s=1.0
    ) == pytest.approx(math.sin(0.3))


# S-curve: 1 rad/s to 0.5 rad, lateral target 0.5 m, at 0.5 m/s with 0.4 s sense phases.
S_CFG = replace(CFG, offset_yaw_rate_radps=1.0, offset_heading_rad=0.5, offset_lateral_m=0.5)


def test_s_curve_offset_shift_return_pass() -> None:
    d = step(ObstacleState(), scene=Scene.OBSTACLE, stamp_s=0.0, config=S_CFG)
    assert (d.state.phase, d.state.side, d.yaw_rate_radps) == (
        ObstaclePhase.OFFSET,
        Side.RIGHT,
        -1.0,
    )
    # The offset turned -0.5 rad (held 0.5 s: an arc of radius 0.5 m, 0.5 (1 - cos 0.5) =
    # 0.0612 m to the right), then a 0.4 s sense phase at heading -0.5: 0.2 sin 0.5 = 0.0959 m.
    arc_m = 0.5 * (1.0 - math.cos(0.5))
    sense_m = 0.2 * math.sin(0.5)
    d = step(d.state, scene=Scene.OBSTACLE, stamp_s=0.9, turned_rad=-0.5,
             shifted_m=-(arc_m + sense_m), config=S_CFG)  # fmt: skip
    # The return arc adds arc_m again: 0.5 - (2 arc_m + sense_m) = 0.2817 m remain, at a drift
    # of 0.5 sin 0.5 = 0.2397 m/s: 1.175 s of straight, of which the next sense phase is 0.4 s.
    assert (d.state.phase, d.action, d.yaw_rate_radps) == (
        ObstaclePhase.SHIFT, ObstacleAction.OFFSET, 0.0
    )  # fmt: skip
    drift = 0.5 * math.sin(0.5)
    remaining = 0.5 - (2 * arc_m + sense_m)
    assert d.hold_s == pytest.approx(remaining / drift - 0.4)
    # The object still looks dead ahead during SHIFT: that is expected, not a retry.
    d = step(d.state, scene=Scene.OBSTACLE, stamp_s=2.075, shifted_m=-remaining, config=S_CFG)
    # Target in reach of the return turn: turn back left for 0.5 rad / 1 rad/s.
    assert (d.state.phase, d.yaw_rate_radps, d.state.attempts) == (ObstaclePhase.RETURN, 1.0, 1)
    assert d.hold_s == pytest.approx(0.5)
    assert d.state.lateral_m == pytest.approx(-(arc_m + 0.5 - 2 * arc_m))
    d = step(d.state, scene=Scene.OBSTACLE, stamp_s=2.975, turned_rad=0.5, shifted_m=-arc_m,
             config=S_CFG)  # fmt: skip
    assert (d.state.phase, d.action) == (ObstaclePhase.PASS, ObstacleAction.PASS)


def test_s_curve_short_remainder_turns_back_at_once() -> None:
    # After the offset and its sense phase, 0.03 m remain: 0.125 s of straight < half of the
    # 0.4 s sense phase that would follow a straight act: return now.
    d = step(ObstacleState(), scene=Scene.OBSTACLE, stamp_s=0.0, config=S_CFG)
    arc_m = 0.5 * (1.0 - math.cos(0.5))
    shifted = 0.5 - arc_m - 0.03  # the return arc adds arc_m
    d = step(d.state, scene=Scene.OBSTACLE, stamp_s=0.9, turned_rad=-0.5, shifted_m=-shifted,
             config=S_CFG)  # fmt: skip
    assert d.state.phase is ObstaclePhase.RETURN
    assert d.yaw_rate_radps == 1.0


def test_s_curve_emergency_stops() -> None:
    close = RoiTaus(far_left=2.0, left=3.0, centre=0.5, right=3.0, far_right=2.0)
    d = step(ObstacleState(), scene=Scene.OBSTACLE, stamp_s=0.0, config=S_CFG)
    d = step(d.state, scene=Scene.OBSTACLE, stamp_s=0.9, turned_rad=-0.5, config=S_CFG)
    assert d.state.phase is ObstaclePhase.SHIFT
    d = step(d.state, scene=Scene.OBSTACLE, taus=close, stamp_s=1.5, config=S_CFG)
    assert d.action is ObstacleAction.STOP

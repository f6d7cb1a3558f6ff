"""The Sense-Perceive-Act controller on a fake clock with a scripted tau accumulator."""

from __future__ import annotations

import itertools
import math
from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from taunav.config.control import (
    ControllerConfig,
    LawsConfig,
    ObstacleConfig,
    RecoveryConfig,
    SafetyConfig,
    SingleWallSetpoint,
    SpaConfig,
)
from taunav.control.obstacle import ObstaclePhase, arc_lateral_m
from taunav.control.scene import Scene
from taunav.control.spa import ControlOutput, Phase, SpaController, TauPool, choose_yaw_rate
from taunav.errors import ConfigError, InputError
from taunav.perception.accumulate import TauAccumulator
from taunav.types import FlowField, RoiTaus

if TYPE_CHECKING:
    from collections.abc import Callable, Sequence

NAN = math.nan
HZ = 60.0
# Robot 0.5 m from the right wall of a 2 m corridor (see test_laws): u = 0.2 rad/s.
CORRIDOR = RoiTaus(far_left=0.75, left=1.5, centre=NAN, right=0.5, far_right=0.25)
CORRIDOR_YAW = 0.2
OBSTACLE = RoiTaus(far_left=2.0, left=3.0, centre=1.5, right=3.2, far_right=2.1)
# The normal cycle alone: a stop holds, every centre reading counts (scripted taus need not
# follow the distance driven). The recovery and the plausibility test: tests/control/
# test_recovery.py.
LEGACY = ControllerConfig(recovery=RecoveryConfig(enabled=False, confirm_count=1))


class FakePool:
    """Counts what the controller pools; result() returns scripted taus, one per call."""

    def __init__(self, script: Callable[[int], RoiTaus] | RoiTaus) -> None:
        self._script = script
        self._n = 0
        self.added: list[float] = []  # stamp of every pooled field
        self.n_at_result: list[int] = []
        self.resets = 0

    def add(self, field: FlowField) -> None:
        self._n += 1
        self.added.append(field.stamp_s)

    def result(self) -> RoiTaus:
        self.n_at_result.append(self._n)
        call = len(self.n_at_result) - 1
        return self._script(call) if callable(self._script) else self._script

    def reset(self) -> None:
        self._n = 0
        self.resets += 1

    @property
    def n_frames(self) -> int:
        return self._n


def flow(stamp_s: float, *, dt_s: float = 1.0 / HZ) -> FlowField:
    return FlowField(752, 480, dt_s, [], [], [], [], stamp_s=stamp_s)


def stamps(n: int, *, hz: float = HZ, start_s: float = 0.0) -> list[float]:
    return [start_s + k / hz for k in range(n)]


def drive(
    ctrl: SpaController, times: Sequence[float], *, fields: bool = True
) -> list[ControlOutput]:
    return [ctrl.step(flow(t) if fields else None, t) for t in times]


def runs(outputs: Sequence[ControlOutput]) -> list[tuple[Phase, int]]:
    return [(p, len(list(g))) for p, g in itertools.groupby(o.phase for o in outputs)]


def make(
    script: Callable[[int], RoiTaus] | RoiTaus = CORRIDOR,
    config: ControllerConfig | None = None,
    **kwargs: float,
) -> tuple[SpaController, FakePool]:
    pool = FakePool(script)
    ctrl = SpaController(config or ControllerConfig(), accumulator=pool, **kwargs)
    return ctrl, pool


def test_fake_pool_satisfies_the_protocol() -> None:
    pool: TauPool = FakePool(CORRIDOR)
    assert pool.n_frames == 0


def test_phase_lengths_at_60_hz() -> None:
    # alpha = 0.4 s = 24 frames of sense, beta = 0.25 s = 15 frames of act at 60 Hz.
    ctrl, _ = make()
    out = drive(ctrl, stamps(39 * 3 + 5))
    assert runs(out)[:6] == [(Phase.SENSE, 24), (Phase.ACT, 15)] * 3
    assert [o.command.yaw_rate_radps for o in out if o.phase is Phase.SENSE] == [0.0] * 77
    assert all(o.command.speed_mps == 0.5 for o in out)


def test_perceive_once_per_cycle_and_action_held_for_the_act_phase() -> None:
    # Each perceive step gets different taus (the right wall closer and closer).
    def script(call: int) -> RoiTaus:
        return replace(CORRIDOR, right=0.5 - 0.1 * call)

    ctrl, pool = make(script)
    out = drive(ctrl, stamps(39 * 3))
    perceived = [i for i, o in enumerate(out) if o.perceived]
    assert perceived == [24, 63, 102]  # the first frame of each act phase
    assert len(pool.n_at_result) == 3
    for n, start in enumerate(perceived):
        act = out[start : start + 15]
        assert {o.phase for o in act} == {Phase.ACT}
        yaws = {o.command.yaw_rate_radps for o in act}
        # u = 0.2 (0.75 - 0.25) + 0.1 (1.5 - (0.5 - 0.1 n)) = 0.2 + 0.01 n.
        assert len(yaws) == 1
        assert yaws.pop() == pytest.approx(CORRIDOR_YAW + 0.01 * n)
        assert out[start].roi_taus == script(n)
        assert all(o.roi_taus is None for o in act[1:])
        assert {o.mode for o in act} == {Scene.CORRIDOR}


def test_pooling_only_during_sense_and_reset_between_phases() -> None:
    ctrl, pool = make()
    times = stamps(39 * 3)
    out = drive(ctrl, times)
    # The field on a sense phase's first frame measured motion under the act command:
    # dropped. So are the fields of the default settle time, 0.05 s: a field at t is pooled
    # when t - 1/60 >= t_sense + 0.05, i.e. from the sense phase's fourth frame on. Of the
    # 24 sense frames and the perceive frame 21 are pooled.
    assert pool.n_at_result == [21, 21, 21]
    sense_or_perceive = {
        t for t, o in zip(times, out, strict=True) if o.phase is Phase.SENSE or o.perceived
    }
    assert set(pool.added) <= sense_or_perceive
    first_of_sense = {times[0], times[39], times[78]}
    assert not first_of_sense & set(pool.added)
    assert pool.n_frames == 0  # nothing pooled during act; reset at the sense start


def test_settle_time_drops_early_sense_frames() -> None:
    config = ControllerConfig(spa=SpaConfig(settle_s=0.1))
    ctrl, pool = make(config=config)
    drive(ctrl, stamps(39 * 2))
    # Pooled only if the flow interval (t - 1/60, t] starts >= 0.1 s into the sense phase:
    # frames 7..24 of it (7/60 - 1/60 = 0.1): 18 fields.
    assert pool.n_at_result == [18, 18]


def test_min_frames_treats_a_thin_window_as_lost() -> None:
    config = ControllerConfig(spa=SpaConfig(min_frames=30))  # 24 pooled per sense phase
    ctrl, pool = make(config=config)
    out = drive(ctrl, stamps(30))
    assert pool.n_at_result == []  # never even asked
    assert out[24].mode is Scene.LOST
    assert out[24].roi_taus == RoiTaus.missing(stamp_s=0.4)


def test_other_alpha_beta() -> None:
    config = ControllerConfig(spa=SpaConfig(alpha_s=0.1, beta_s=0.2))
    ctrl, _ = make(config=config)
    assert runs(drive(ctrl, stamps(36)))[:4] == [(Phase.SENSE, 6), (Phase.ACT, 12)] * 2


def test_continuous_mode_perceives_every_frame_on_a_sliding_window() -> None:
    config = ControllerConfig(spa=SpaConfig(enabled=False, continuous_window_s=0.1))
    ctrl, pool = make(config=config)
    out = drive(ctrl, stamps(20))
    assert {o.phase for o in out} == {Phase.CONTINUOUS}
    assert all(o.perceived for o in out)
    # 0.1 s at 60 Hz: the newest 6 fields (ages 0 .. 5/60 s).
    assert pool.n_at_result == [1, 2, 3, 4, 5, 6] + [6] * 14
    assert out[0].command.yaw_rate_radps == pytest.approx(CORRIDOR_YAW)
    held = ctrl.step(None, 20 / HZ)
    assert not held.perceived
    assert held.command == out[-1].command


def test_lost_perception_stops_within_the_timeout() -> None:
    ctrl, _ = make(RoiTaus.missing(), LEGACY)
    timeout_s = ctrl.config.safety.lost_timeout_s
    times = stamps(200)
    out = drive(ctrl, times, fields=False)
    for t, o in zip(times, out, strict=True):
        if t >= timeout_s - 1e-9:
            assert tuple(o.command) == (0.0, 0.0), t
            assert o.stopped, t
        else:
            assert o.command.speed_mps == 0.5, t
            assert not o.stopped, t
    assert {o.mode for o in out if o.perceived} == {Scene.LOST}


def test_lost_after_good_perception_stops_and_recovers() -> None:
    good_calls = {0, 5}

    def script(call: int) -> RoiTaus:
        return CORRIDOR if call in good_calls else RoiTaus.missing()

    ctrl, _ = make(script, LEGACY)
    times = stamps(39 * 7)
    out = drive(ctrl, times)
    last_good_s = times[24]  # first perceive
    for t, o in zip(times, out, strict=True):
        if last_good_s + 1.5 <= t < times[24 + 5 * 39]:
            assert o.stopped, t
            assert o.command.speed_mps == 0.0, t
    assert not out[24 + 5 * 39].stopped  # perception came back: drive again
    assert out[24 + 5 * 39].command.yaw_rate_radps == pytest.approx(CORRIDOR_YAW)


def test_perception_that_keeps_working_never_times_out() -> None:
    config = ControllerConfig(
        spa=SpaConfig(alpha_s=1.0, beta_s=1.0), safety=SafetyConfig(lost_timeout_s=0.5)
    )
    ctrl, _ = make(config=config)
    assert not any(o.stopped for o in drive(ctrl, stamps(400)))


def test_repeated_and_backward_stamps_are_ignored() -> None:
    ctrl, pool = make()
    out = drive(ctrl, stamps(30))
    n_added = len(pool.added)
    again = ctrl.step(flow(29 / HZ), 29 / HZ)
    assert not again.perceived
    assert again.command == out[-1].command
    assert again.phase is out[-1].phase
    back = ctrl.step(flow(28.5 / HZ), 28.5 / HZ)
    assert back.command == out[-1].command
    assert len(pool.added) == n_added  # neither frame was pooled
    # Timing continues from the newest stamp: the act phase that began at frame 24 still
    # ends at frame 39.
    rest = drive(ctrl, stamps(20, start_s=30 / HZ))
    assert runs(rest)[:2] == [(Phase.ACT, 9), (Phase.SENSE, 11)]


def test_big_backward_jump_restarts_the_controller() -> None:
    ctrl, pool = make()
    drive(ctrl, stamps(100, start_s=10.0))
    restarted = ctrl.step(flow(2.0), 2.0)  # 8 s back >= clock_reset_s = 1 s
    assert restarted.phase is Phase.SENSE
    assert restarted.mode is Scene.LOST
    assert pool.n_frames == 0
    assert runs(drive(ctrl, stamps(40, start_s=2.0 + 1 / HZ)))[0] == (Phase.SENSE, 23)


@pytest.mark.parametrize("stamp", [NAN, math.inf])
def test_non_finite_stamp_is_a_typed_error(stamp: float) -> None:
    ctrl, _ = make()
    with pytest.raises(InputError, match="stamp_s"):
        ctrl.step(None, stamp)


def test_speed_override_and_saturation() -> None:
    assert make(speed_mps=1.2)[0].step(None, 0.0).command.speed_mps == 1.2
    assert make(speed_mps=5.0)[0].speed_mps == 2.0  # laws.speed_max_mps
    with pytest.raises(ConfigError, match="speed_mps"):
        make(speed_mps=-1.0)
    with pytest.raises(ConfigError, match="speed_mps"):
        make(speed_mps=NAN)


def test_reset_starts_over_and_runs_are_deterministic() -> None:
    def script(call: int) -> RoiTaus:
        return OBSTACLE if call % 3 == 1 else CORRIDOR

    times = stamps(300)
    ctrl, _ = make(script)
    first = drive(ctrl, times)
    ctrl.reset()
    ctrl2, _ = make(script)
    assert drive(ctrl2, times) == first
    assert ctrl.step(None, 0.0).mode is Scene.LOST


def test_single_wall_setpoint_tau_at_switch() -> None:
    # Corridor, then only the right wall: far_right = 2.0 at the switch, then 1.0.
    def script(call: int) -> RoiTaus:
        if call == 0:
            return CORRIDOR
        return RoiTaus(far_right=2.0 if call == 1 else 1.0, right=3.0)

    laws = LawsConfig(
        k_single_wall=0.5, c_single_wall_s=1.5, c_mode=SingleWallSetpoint.TAU_AT_SWITCH
    )
    ctrl, _ = make(script, ControllerConfig(laws=laws))
    perceived = [o for o in drive(ctrl, stamps(39 * 3)) if o.perceived]
    assert [o.mode for o in perceived] == [Scene.CORRIDOR] + [Scene.SINGLE_WALL_RIGHT] * 2
    # c = tau_fr(t0) = 2.0: at t0 u = 0; then u = -0.5 (1.0 - 2.0) = +0.5 (left, away).
    assert perceived[1].command.yaw_rate_radps == 0.0
    assert perceived[2].command.yaw_rate_radps == pytest.approx(0.5)
    # With c fixed at 1.5 s: u = -0.5 (1.0 - 1.5) = 0.25.
    ctrl, _ = make(script, ControllerConfig(laws=replace(laws, c_mode=SingleWallSetpoint.FIXED)))
    perceived = [o for o in drive(ctrl, stamps(39 * 3)) if o.perceived]
    assert perceived[2].command.yaw_rate_radps == pytest.approx(0.25)


def obstacle_script(call: int) -> RoiTaus:
    # Corridor, an obstacle ahead (adopted at once: obstacle_confirm_count = 1), then the
    # object is off-centre in the right regions: the view of a robot that swerved left.
    if call == 0:
        return CORRIDOR
    if call == 1:
        return replace(OBSTACLE, far_left=2.2, left=3.4)
    return RoiTaus(far_left=2.0, left=3.0, centre=NAN, right=1.0, far_right=0.8)


def test_obstacle_manoeuvre_interleaved_with_sensing() -> None:
    obstacle = ObstacleConfig(
        offset_yaw_rate_radps=0.8, offset_heading_rad=0.35, hold_offset=False, offset_lateral_m=0.0
    )
    ctrl, _ = make(obstacle_script, replace(LEGACY, obstacle=obstacle))
    out = drive(ctrl, stamps(39 * 9))
    perceived = [o for o in out if o.perceived]
    assert perceived[0].mode is Scene.CORRIDOR
    # Offset towards the side with more room (left: (2.2 + 3.4) / 2 > (3.2 + 2.1) / 2).
    assert perceived[1].mode is Scene.OBSTACLE
    assert perceived[1].obstacle_phase is ObstaclePhase.OFFSET
    assert perceived[1].command.yaw_rate_radps == pytest.approx(0.8)
    # One act phase turned 0.8 * 0.25 = 0.2 rad < 0.35: offset again; then 0.4 rad: pass.
    assert perceived[2].obstacle_phase is ObstaclePhase.OFFSET
    assert perceived[2].command.yaw_rate_radps == pytest.approx(0.8)
    assert perceived[3].obstacle_phase is ObstaclePhase.PASS
    # Pass balances around the object: u = 0.2 (2.0 - 0.8) + 0.1 (3.0 - 1.0) = 0.44.
    assert perceived[3].command.yaw_rate_radps == pytest.approx(0.44)
    assert perceived[3].mode is Scene.OBSTACLE
    # Pass started at perceive 3 (t = 0.4 + 3 * 0.65 = 2.35 s) and lasts 2 s: at 4.3 s still
    # passing, idle at 4.95 s.
    assert perceived[6].obstacle_phase is ObstaclePhase.PASS
    assert perceived[7].obstacle_phase is ObstaclePhase.IDLE
    assert perceived[7].mode is Scene.CORRIDOR


def test_held_obstacle_offset_lengthens_one_act_phase() -> None:
    obstacle = ObstacleConfig(
        offset_yaw_rate_radps=1.0, offset_heading_rad=0.6, hold_offset=True, offset_lateral_m=0.0
    )
    ctrl, _ = make(obstacle_script, replace(LEGACY, obstacle=obstacle))
    out = drive(ctrl, stamps(39 * 4))
    # The offset chosen at perceive 1 is held 0.6 rad / 1 rad/s = 0.6 s = 36 frames; the
    # other act phases last beta = 15 frames.
    assert runs(out)[:6] == [
        (Phase.SENSE, 24),
        (Phase.ACT, 15),
        (Phase.SENSE, 24),
        (Phase.ACT, 36),
        (Phase.SENSE, 24),
        (Phase.ACT, 15),
    ]
    perceived = [o for o in out if o.perceived]
    assert perceived[1].obstacle_phase is ObstaclePhase.OFFSET
    assert perceived[1].command.yaw_rate_radps == 1.0
    assert perceived[2].obstacle_phase is ObstaclePhase.PASS  # 0.6 rad turned in one go


def test_obstacle_s_curve_ends_parallel_and_offset_by_the_lateral_target() -> None:
    # Defaults: 1 rad/s offset to 0.8 rad (held), shift, return, at 0.5 m/s; the obstacle is
    # still "ahead" all along (it is ignored until PASS). Integrate the commands as the robot
    # would (unicycle, exact per frame): the S-curve must end at heading 0 and about
    # offset_lateral_m = 0.75 m towards the side with more room.
    ctrl, _ = make(lambda call: CORRIDOR if call == 0 else OBSTACLE, LEGACY)
    times = stamps(39 * 12)
    out = drive(ctrl, times)
    heading = lateral = 0.0  # relative to the pose at the detection (the first OFFSET)
    phases = []
    started = False
    for k, o in enumerate(out[:-1]):
        if o.perceived:
            phases.append(o.obstacle_phase)
            if o.obstacle_phase is ObstaclePhase.PASS:
                break
            started = started or o.obstacle_phase is ObstaclePhase.OFFSET
        if started:
            dt = times[k + 1] - times[k]
            v, w = o.command
            lateral += arc_lateral_m(
                speed_mps=v, yaw_rate_radps=w, heading_rad=heading, duration_s=dt
            )
            heading += w * dt
    # OBSTACLE has more room on the right ((3.2 + 2.1) / 2 > (3.0 + 2.0) / 2): negative side.
    assert phases[:2] == [ObstaclePhase.IDLE, ObstaclePhase.OFFSET]
    assert ObstaclePhase.RETURN in phases
    assert phases[-1] is ObstaclePhase.PASS
    assert heading == pytest.approx(0.0, abs=1.0 / HZ)  # within one frame of the 1 rad/s turn
    # Within one sense phase of drift (0.4 s x 0.5 m/s x sin 0.8 = 0.14 m) of the target.
    assert -lateral == pytest.approx(0.75, abs=0.5 * 0.4 * 0.5 * math.sin(0.8) + 0.02)


def test_unresolved_obstacle_stops() -> None:
    ctrl, _ = make(OBSTACLE, LEGACY)
    out = drive(ctrl, stamps(39 * 25))
    assert out[-1].stopped
    assert tuple(out[-1].command) == (0.0, 0.0)
    assert out[-1].mode is Scene.OBSTACLE
    assert out[-1].obstacle_phase is ObstaclePhase.STOPPED


def test_choose_yaw_rate_saturates_and_skips_missing_regions() -> None:
    laws = LawsConfig()
    turn = RoiTaus(far_left=6.0, left=1.0, centre=2.5, right=1.0, far_right=2.0)
    assert choose_yaw_rate(Scene.TURN_LEFT, turn, laws=laws) == 1.0  # 1.3 * 4 -> 1 rad/s
    assert choose_yaw_rate(Scene.CORRIDOR, RoiTaus(far_left=1.0), laws=laws) == 0.0
    assert choose_yaw_rate(Scene.LOST, turn, laws=laws) == 0.0


def test_a_turn_without_a_complete_pair_turns_at_the_saturated_rate() -> None:
    # The open side of the turn has no regions: k'f (tau_open - tau_wall) with an unbounded
    # tau_open saturates at yaw_rate_max_radps, towards the turn's side.
    laws = LawsConfig(yaw_rate_max_radps=0.8)
    open_left = RoiTaus(centre=2.5, right=3.0, far_right=1.5)
    assert choose_yaw_rate(Scene.TURN_LEFT, open_left, laws=laws) == 0.8
    assert choose_yaw_rate(Scene.TURN_RIGHT, RoiTaus(far_left=1.5, centre=2.0), laws=laws) == -0.8


tau_or_nan = st.one_of(
    st.just(NAN),
    st.floats(min_value=-1e300, max_value=1e300, allow_nan=False),
    st.floats(min_value=0.0, max_value=20.0),
)
roi = st.builds(RoiTaus, tau_or_nan, tau_or_nan, tau_or_nan, tau_or_nan, tau_or_nan)


@settings(max_examples=200, deadline=None)
@given(
    script=st.lists(roi, min_size=1, max_size=12),
    steps_s=st.lists(
        st.one_of(st.floats(min_value=-0.5, max_value=0.2), st.just(1.0 / HZ), st.just(0.0)),
        min_size=1,
        max_size=150,
    ),
    enabled=st.booleans(),
    with_field=st.lists(st.booleans(), min_size=1, max_size=7),
)
def test_commands_are_always_finite_and_saturated(
    script: list[RoiTaus], steps_s: list[float], enabled: bool, with_field: list[bool]
) -> None:
    config = ControllerConfig(spa=SpaConfig(enabled=enabled))
    ctrl, _ = make(lambda call: script[call % len(script)], config)
    laws = config.laws
    t = 0.0
    for i, dt in enumerate(steps_s):
        t += dt
        out = ctrl.step(flow(t) if with_field[i % len(with_field)] else None, t)
        speed, yaw = out.command
        assert math.isfinite(speed)
        assert math.isfinite(yaw)
        assert 0.0 <= speed <= laws.speed_max_mps
        assert abs(yaw) <= laws.yaw_rate_max_radps


def test_with_the_real_accumulator() -> None:
    # A flow field of pure expansion about the principal point with v = p / tau per region
    # gives |p| / |v| = tau exactly for every feature of the region.
    w, h = 752, 480
    cx, cy = (w - 1) / 2, (h - 1) / 2
    regions = {  # reference rectangles (DESIGN.md section 3), fractions of W and H, and tau
        "far_left": ((0.0, 3 / 12, 0.0, 7.5 / 12), 0.75),
        "left": ((3 / 12, 5 / 12, 1 / 12, 7 / 12), 1.5),
        "centre": ((5.5 / 12, 6.5 / 12, 3 / 12, 6 / 12), 10.0),
        "right": ((7 / 12, 9 / 12, 1 / 12, 7 / 12), 0.5),
        "far_right": ((9 / 12, 1.0, 0.0, 7.5 / 12), 0.25),
    }
    xs, ys, vxs, vys = [], [], [], []
    for (x0, x1, y0, y1), tau_s in regions.values():
        gx, gy = np.meshgrid(np.linspace(x0, x1, 8)[1:-1] * w, np.linspace(y0, y1, 8)[1:-1] * h)
        px, py = gx.ravel(), gy.ravel()
        xs.append(px)
        ys.append(py)
        vxs.append((px - cx) / tau_s)
        vys.append((py - cy) / tau_s)

    def field(t: float) -> FlowField:
        return FlowField(
            w,
            h,
            1 / HZ,
            np.concatenate(xs),
            np.concatenate(ys),
            np.concatenate(vxs),
            np.concatenate(vys),
            stamp_s=t,
        )

    ctrl = SpaController(ControllerConfig(), accumulator=TauAccumulator())
    out = [ctrl.step(field(t), t) for t in stamps(40)]
    taus = out[24].roi_taus
    assert taus is not None
    for name, (_, tau_s) in regions.items():
        assert getattr(taus, name) == pytest.approx(tau_s, rel=1e-9)
    # Same corridor as CORRIDOR (centre 10 s > 3 s): u = 0.2 rad/s, held for the act phase.
    assert out[24].mode is Scene.CORRIDOR
    yaws = {o.command.yaw_rate_radps for o in out[24:39]}
    assert len(yaws) == 1
    assert yaws.pop() == pytest.approx(CORRIDOR_YAW)


def test_gains_apply_at_the_commanded_speed() -> None:
    # CORRIDOR gives u = 0.2 at the reference 0.5 m/s; at 1 m/s the gains double (the same
    # taus mean twice the distance imbalance): 0.4; at 0.25 m/s they halve: 0.1.
    for speed, yaw in ((0.5, CORRIDOR_YAW), (1.0, 2 * CORRIDOR_YAW), (0.25, CORRIDOR_YAW / 2)):
        ctrl, _ = make(CORRIDOR, speed_mps=speed)
        perceived = [o for o in drive(ctrl, stamps(39 * 2)) if o.perceived]
        assert perceived[0].command.yaw_rate_radps == pytest.approx(yaw)
        assert perceived[0].command.speed_mps == pytest.approx(speed)
    assert make(CORRIDOR, speed_mps=1.0)[0].effective_config.laws.kf == pytest.approx(0.4)

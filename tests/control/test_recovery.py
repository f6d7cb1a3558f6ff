"""The recovery from a stop and the centre plausibility test, on a fake clock.

Every transition of taunav.control.recovery is pinned through the controller at exact stamps
(60 Hz, default configuration: alpha 0.4 s, beta 0.25 s, lost timeout 1.5 s, wait 0.5 s, creep
0.12 m/s for 0.3 m, back off 0.3 m, turn 0.785 rad at 0.5 rad/s, 3 attempts), then the pure
functions, then a dead end and a box in the ray-cast world of test_closed_loop.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import TYPE_CHECKING

import pytest

from taunav.config.control import ControllerConfig, RecoveryConfig
from taunav.control.centre import (
    MAX_TRACK_TURN_RAD,
    CentreTrack,
    centre_confirmed,
    scaled_taus,
    update_centre_track,
)
from taunav.control.obstacle import ObstaclePhase
from taunav.control.recovery import (
    MAX_HEADING_RAD,
    RecoveryPhase,
    RecoveryState,
    StopReason,
    advance_recovery,
    attempt_s,
    recovery_perceived,
    start_recovery,
    step_recovery,
    worst_case_s,
)
from taunav.control.scene import Scene
from taunav.control.spa import Phase, SpaController
from taunav.errors import InputError
from taunav.types import Command, FlowField, RoiTaus, Side

from .test_closed_loop import HZ as RAY_HZ
from .test_closed_loop import SEEN, RayCastPool, walls

if TYPE_CHECKING:
    from collections.abc import Callable

    from taunav.control.spa import ControlOutput

NAN = math.nan
HZ = 60.0
FRAME_S = 1.0 / HZ
CONFIG = ControllerConfig()
RECOVERY = CONFIG.recovery
CORRIDOR = RoiTaus(far_left=2.5, left=5.0, centre=NAN, right=5.0, far_right=2.5)


class ScriptPool:
    """result() returns script(call), one call per perceive step."""

    def __init__(self, script: Callable[[int], RoiTaus]) -> None:
        self._script = script
        self._n = 0
        self.calls = 0

    def add(self, field: FlowField) -> None:
        self._n += 1

    def result(self) -> RoiTaus:
        self.calls += 1
        return self._script(self.calls - 1)

    def reset(self) -> None:
        self._n = 0

    @property
    def n_frames(self) -> int:
        return self._n


def run(
    script: Callable[[int], RoiTaus], duration_s: float, config: ControllerConfig = CONFIG
) -> list[tuple[float, ControlOutput]]:
    ctrl = SpaController(config, accumulator=ScriptPool(script), speed_mps=0.5)
    times = [k * FRAME_S for k in range(round(duration_s * HZ))]
    return [(t, ctrl.step(FlowField(752, 480, FRAME_S, *SEEN, stamp_s=t), t)) for t in times]


def entered(outputs: list[tuple[float, ControlOutput]]) -> list[tuple[RecoveryPhase, float]]:
    """(phase, stamp) each time the recovery phase changes."""
    changes = []
    previous = None
    for t, out in outputs:
        if out.recovery is not previous:
            changes.append((out.recovery, t))
            previous = out.recovery
    return changes


def check_entered(
    outputs: list[tuple[float, ControlOutput]], expected: list[tuple[RecoveryPhase, float]]
) -> list[tuple[RecoveryPhase, float]]:
    """The phases entered after IDLE are ``expected``, each at its stamp or one frame per phase
    later (a phase ends at the first frame past its bound)."""
    got = entered(outputs)
    assert got[0][0] is RecoveryPhase.IDLE
    assert [phase for phase, _ in got[1:]] == [phase for phase, _ in expected]
    for k, ((_, t), (_, want)) in enumerate(zip(got[1:], expected, strict=True)):
        assert want - 1e-9 <= t <= want + (k + 1) * FRAME_S + 1e-9
    return got


def held(outputs: list[tuple[float, ControlOutput]], phase: RecoveryPhase) -> set[Command]:
    return {out.command for _, out in outputs if out.recovery is phase}


def distance_m(outputs: list[tuple[float, ControlOutput]], phase: RecoveryPhase) -> float:
    return sum(out.command.speed_mps * FRAME_S for _, out in outputs if out.recovery is phase)


def wall_ahead(tau_s: float) -> RoiTaus:
    """A wall across the path: every region reads the same tau (not an obstacle: no room)."""
    return RoiTaus(far_left=tau_s, left=tau_s, centre=tau_s, right=tau_s, far_right=tau_s)


# -- the machine, through the controller ---------------------------------------------------------


def test_lost_stop_waits_creeps_backs_off_turns_and_declares_blocked() -> None:
    # Perception never works: the first perceive (0.4 s) fails, the lost timeout stops the
    # robot at 1.5 s. Then three attempts of wait 0.5 s, creep 2.5 s (0.3 m at 0.12 m/s),
    # back off 2.5 s, turn 1.57 s (0.785 rad at 0.5 rad/s); the last back-off ends in BLOCKED.
    outputs = run(lambda call: RoiTaus.missing(), 30.0)
    attempt = [
        (RecoveryPhase.WAIT, 0.0),
        (RecoveryPhase.CREEP, 0.5),
        (RecoveryPhase.BACK_OFF, 3.0),
        (RecoveryPhase.TURN, 5.5),
    ]
    stop_s = 1.5
    expected = [(RecoveryPhase.IDLE, 0.0)]
    for k in range(3):
        expected += [(phase, stop_s + k * attempt_s(RECOVERY) + at) for phase, at in attempt]
    expected = [*expected[:-1], (RecoveryPhase.BLOCKED, stop_s + worst_case_s(RECOVERY))]
    got = entered(outputs)
    assert [phase for phase, _ in got] == [phase for phase, _ in expected]
    # Each phase ends at the first frame past its bound: at most one frame late per phase.
    for k, ((_, t), (_, want)) in enumerate(zip(got, expected, strict=True)):
        assert want - 1e-9 <= t <= want + k * FRAME_S + 1e-9
    # The commands of each state, all dead-reckoned to their bounds.
    assert held(outputs, RecoveryPhase.WAIT) == {Command(0.0, 0.0)}
    assert held(outputs, RecoveryPhase.CREEP) == {Command(0.12, 0.0)}
    assert held(outputs, RecoveryPhase.BACK_OFF) == {Command(-0.12, 0.0)}
    assert held(outputs, RecoveryPhase.TURN) == {Command(0.0, 0.5)}
    assert distance_m(outputs, RecoveryPhase.CREEP) == pytest.approx(3 * 0.3, abs=3 * 0.002)
    assert distance_m(outputs, RecoveryPhase.BACK_OFF) == pytest.approx(-3 * 0.3, abs=3 * 0.002)
    # Blocked for good: zero speed, declared, from there on.
    t_blocked = got[-1][1]
    after = [out for t, out in outputs if t >= t_blocked]
    assert all(out.blocked and out.stopped and out.command == Command() for out in after)
    assert not any(out.blocked for t, out in outputs if t < t_blocked)
    assert t_blocked - stop_s <= worst_case_s(RECOVERY) + 4 * FRAME_S


def test_wait_and_creep_speed_follow_the_configuration() -> None:
    config = replace(CONFIG, recovery=replace(RECOVERY, wait_s=1.0, creep_speed_mps=0.1))
    outputs = run(lambda call: RoiTaus.missing(), 5.0, config)
    got = dict(entered(outputs)[::-1])  # first stamp of each phase
    assert got[RecoveryPhase.WAIT] == pytest.approx(1.5, abs=FRAME_S)
    assert got[RecoveryPhase.CREEP] == pytest.approx(2.5, abs=FRAME_S)
    assert held(outputs, RecoveryPhase.CREEP) == {Command(0.1, 0.0)}


def test_creep_hands_back_once_a_usable_clear_scene_comes_back() -> None:
    # Lost at first (stop at 1.5 s); from the first creep window on the corridor is seen again.
    # The creep senses in 0.4 s windows and hands back after confirm_count = 2 of them: at
    # 2.0 + 0.8 s the normal cycle restarts with a sense phase at the cruising speed.
    outputs = run(lambda call: RoiTaus.missing() if call < 2 else CORRIDOR, 6.0)
    got = entered(outputs)
    assert [phase for phase, _ in got] == [
        RecoveryPhase.IDLE,
        RecoveryPhase.WAIT,
        RecoveryPhase.CREEP,
        RecoveryPhase.IDLE,
    ]
    assert got[3][1] == pytest.approx(2.0 + 2 * 0.4, abs=FRAME_S)
    back = [out for t, out in outputs if t >= got[3][1]]
    assert back[0].phase is Phase.SENSE
    assert back[0].command == Command(0.5, 0.0)
    assert not any(out.stopped for out in back)
    # The creep windows' taus are scaled to the cruising speed: 0.12 / 0.5 of what they read.
    creep_taus = [
        out.roi_taus for _, out in outputs if out.perceived and out.recovery is RecoveryPhase.CREEP
    ]
    assert creep_taus
    assert creep_taus[0].left == pytest.approx(5.0 * 0.12 / 0.5)


def test_creep_keeps_going_while_a_surface_is_confirmed_within_the_clear_distance() -> None:
    # After the stop the creep sees a wall 2.5 s away (cruising-speed taus; a consistent track
    # as it creeps closer): usable but not clear (3.5 s), so no hand-back: the full creep, then
    # the back-off.
    def script(call: int) -> RoiTaus:
        if call < 2:
            return RoiTaus.missing()
        # Creeping 0.048 m per window: at creep speed the tau shrinks 0.4 s a window.
        return wall_ahead((2.5 * 0.5 - 0.048 * (call - 2)) / 0.12)

    outputs = run(script, 6.0)
    phases = [phase for phase, _ in entered(outputs)]
    assert phases[:4] == [
        RecoveryPhase.IDLE,
        RecoveryPhase.WAIT,
        RecoveryPhase.CREEP,
        RecoveryPhase.BACK_OFF,
    ]


def test_a_wall_ahead_stops_and_the_creep_backs_off_when_it_is_still_there() -> None:
    # A wall across the path approached at 0.5 m/s: each perceive step (0.65 s apart) reads
    # 0.65 s less. At 1.4 s (<= stop_centre_tau_s = 1.6 s) the robot stops (perceive 4,
    # t = 0.4 + 4 x 0.65 = 3.0 s). Not within the emergency distance (0.6 s): after the wait it
    # creeps; the first creep window (0.048 m nearer) still shows the wall within the stop
    # distance, so it backs off 0.3 m, turns, and the next creep finds the corridor.
    def script(call: int) -> RoiTaus:
        if call < 5:
            return wall_ahead(4.0 - 0.65 * call)
        if call == 5:
            return wall_ahead((1.4 * 0.5 - 0.12 * 0.4) / 0.12)  # read while creeping
        return CORRIDOR

    outputs = run(script, 12.0)
    check_entered(outputs, [
        (RecoveryPhase.WAIT, 3.0), (RecoveryPhase.CREEP, 3.5), (RecoveryPhase.BACK_OFF, 3.9),
        (RecoveryPhase.TURN, 6.4), (RecoveryPhase.WAIT, 7.97), (RecoveryPhase.CREEP, 8.47),
        (RecoveryPhase.IDLE, 9.27),
    ])  # fmt: skip
    stopping = next(out for t, out in outputs if out.recovery is RecoveryPhase.WAIT)
    assert stopping.stopped
    assert stopping.command == Command()
    assert stopping.mode is Scene.CORRIDOR  # a wall across is no obstacle scene
    assert distance_m(outputs, RecoveryPhase.BACK_OFF) == pytest.approx(-0.3, abs=0.002)


def test_a_wall_within_the_emergency_distance_backs_off_without_creeping() -> None:
    # A wall appears at 0.5 s (<= obstacle.emergency_centre_tau_s = 0.6 s) at perceive 3
    # (2.35 s): stop, and after the wait straight to the back-off: no creep towards it.
    def script(call: int) -> RoiTaus:
        return wall_ahead(0.5) if call == 3 else CORRIDOR

    outputs = run(script, 10.0)
    got = check_entered(outputs, [
        (RecoveryPhase.WAIT, 2.35), (RecoveryPhase.BACK_OFF, 2.85), (RecoveryPhase.TURN, 5.35),
        (RecoveryPhase.WAIT, 6.92), (RecoveryPhase.CREEP, 7.42), (RecoveryPhase.IDLE, 8.22),
    ])  # fmt: skip
    before_back_off = [out for t, out in outputs if t < got[2][1]]
    assert all(out.command.speed_mps >= 0.0 for out in before_back_off)
    assert not any(out.recovery is RecoveryPhase.CREEP for out in before_back_off)


def test_the_turn_goes_to_the_freer_side() -> None:
    # Far-left tau larger at the stop: the left has more room; the turn is to the left (+).
    def script(call: int) -> RoiTaus:
        tau = 4.0 - 0.65 * call
        return replace(wall_ahead(tau), far_left=tau + 0.4, left=tau + 0.1)

    outputs = run(script, 8.0)
    assert held(outputs, RecoveryPhase.TURN) == {Command(0.0, 0.5)}
    mirrored = run(
        lambda call: replace(
            wall_ahead(4.0 - 0.65 * call), far_right=4.4 - 0.65 * call, right=4.1 - 0.65 * call
        ),
        8.0,
    )
    assert held(mirrored, RecoveryPhase.TURN) == {Command(0.0, -0.5)}


def test_recovery_disabled_keeps_the_old_stop() -> None:
    config = replace(CONFIG, recovery=replace(RECOVERY, enabled=False))
    outputs = run(lambda call: RoiTaus.missing(), 10.0, config)
    assert all(out.recovery is RecoveryPhase.IDLE for _, out in outputs)
    assert all(out.stopped and out.command == Command() for t, out in outputs if t >= 1.5)


def test_needs_frame_in_recovery() -> None:
    ctrl = SpaController(CONFIG, accumulator=ScriptPool(lambda call: RoiTaus.missing()))
    for k in range(round(3.0 * HZ)):
        ctrl.step(FlowField(752, 480, FRAME_S, *SEEN, stamp_s=k * FRAME_S), k * FRAME_S)
    assert ctrl.needs_frame(3.0)  # every frame may be a creep window's


# -- phantom centre taus -------------------------------------------------------------------------


def test_centre_taus_that_jump_make_no_obstacle_and_no_stop() -> None:
    # Features found in sensor noise: centre taus jumping between 0.3 and 3 s (or missing) in
    # a corridor, none agreeing with a reading one or two perceive steps before it less the
    # 0.325 m driven per cycle. None is a surface ahead: no obstacle, no stop, no manoeuvre.
    values = [0.3, 2.9, 1.1, 2.5, 0.6, 3.0, NAN, 0.9, 2.2, 2.7]
    outputs = run(lambda call: replace(CORRIDOR, centre=values[call % len(values)]), 40.0)
    assert not any(out.stopped for _, out in outputs)
    assert {out.mode for _, out in outputs if out.perceived} == {Scene.CORRIDOR}
    assert {out.obstacle_phase for _, out in outputs} == {ObstaclePhase.IDLE}
    assert all(out.command.speed_mps == 0.5 for _, out in outputs[1:])
    # Without the test (confirm_count 1) the same taus make obstacles and stop the robot.
    legacy = replace(CONFIG, recovery=replace(RECOVERY, confirm_count=1))
    unfiltered = run(
        lambda call: replace(CORRIDOR, centre=values[call % len(values)]), 40.0, legacy
    )
    assert any(out.mode is Scene.OBSTACLE for _, out in unfiltered)
    assert any(out.stopped for _, out in unfiltered)


def test_an_object_approached_is_an_obstacle_once_its_track_is_confirmed() -> None:
    # An object with room beside it, its centre tau 0.65 s less each perceive step from 4.6 s:
    # the track is confirmed from its second reading (3.95 s, not yet an obstacle), so the
    # obstacle scene starts at the first reading at or below 3.5 s, as without the test.
    def script(call: int) -> RoiTaus:
        return replace(CORRIDOR, centre=4.6 - 0.65 * call)

    outputs = run(script, 2.0)
    perceived = [out for _, out in outputs if out.perceived]
    assert perceived[1].mode is Scene.CORRIDOR  # 3.95 s: not yet an obstacle
    assert perceived[2].mode is Scene.OBSTACLE  # 3.3 s, consistent with 3.95 and 4.6
    assert perceived[2].obstacle_phase is ObstaclePhase.OFFSET


def test_a_sudden_close_reading_is_not_trusted_alone() -> None:
    # One centre tau of 0.3 s out of nowhere (the phantom of the noisy corridor): no stop.
    phantom = run(lambda call: replace(CORRIDOR, centre=0.3 if call == 3 else NAN), 4.0)
    assert not any(out.stopped for _, out in phantom)
    # An object that appears at 1.9 s and is read again nearer by the distance driven (here
    # with the manoeuvre off, so the robot keeps straight): the second reading (1.25 s) makes
    # it an obstacle, the third (0.6 s) agrees with both and stops the robot (perceive 5,
    # 3.65 s: the manoeuvre's emergency and the stop ahead at once); the recovery starts.
    no_offset = replace(CONFIG, obstacle=replace(CONFIG.obstacle, enabled=False))

    def appears(call: int) -> RoiTaus:
        return replace(CORRIDOR, centre=NAN if call < 3 else 1.9 - 0.65 * (call - 3))

    real = run(appears, 4.0, no_offset)
    stops = [t for t, out in real if out.stopped]
    assert stops
    assert stops[0] == pytest.approx(0.4 + 5 * 0.65, abs=FRAME_S)
    assert next(out for _, out in real if out.stopped).recovery is RecoveryPhase.WAIT


# -- pure functions ------------------------------------------------------------------------------


def test_centre_track_counts_readings_that_agree_with_the_distance_driven() -> None:
    config = RecoveryConfig()  # confirm 2, memory 2, tolerance max(0.3 s x v, 25 %)

    def add(track: CentreTrack, tau_s: float, *, speed: float = 0.5, moved: float = 0.3,
            turned: float = 0.0) -> CentreTrack:  # fmt: skip
        return update_centre_track(
            track, tau_s=tau_s, speed_mps=speed, travelled_m=moved, turned_rad=turned,
            config=config,
        )  # fmt: skip

    track = add(CentreTrack(), 4.0)
    assert (track.distance_m, track.support) == (2.0, 1)
    assert not centre_confirmed(track, config)
    track = add(track, 3.4)  # 1.7 m = 2.0 m - 0.3 m driven
    assert (track.distance_m, track.support) == (pytest.approx(1.7), 2)
    assert centre_confirmed(track, config)
    # One reading pulled off by noise: no support, but the next real one agrees with the
    # reading before it (carried along by both steps' distance).
    noisy = add(track, 0.5)
    assert noisy.support == 1
    assert noisy.recent_m == (pytest.approx(1.4), pytest.approx(1.4))  # both carried along
    back = add(noisy, 2.2)  # 1.1 m = 1.7 m - 0.6 m: the reading before the noise agrees
    assert back.support == 2
    # Turning more than the centre region is wide forgets the readings; a missing centre or
    # a reading sensed standing still is no reading (but the earlier ones are kept).
    assert add(track, 2.8, turned=MAX_TRACK_TURN_RAD + 0.01).support == 1
    assert add(track, NAN).support == 0
    assert add(track, 1.0, speed=0.0).support == 0
    # Reversing makes the surface farther: still agrees.
    assert add(track, (1.7 + 0.3) / 0.12, speed=0.12, moved=-0.3).support == 3
    # A prediction past the surface never agrees.
    assert add(CentreTrack(distance_m=0.2, support=1), 0.1, moved=0.3).support == 1
    # Memory 2: a third reading back is forgotten.
    assert len(add(add(add(track, 3.0), 3.0), 3.0).recent_m) == 2


def test_confirm_count_one_switches_the_test_off() -> None:
    single = CentreTrack(distance_m=1.0, support=1)
    assert not centre_confirmed(single, RecoveryConfig())
    assert centre_confirmed(single, RecoveryConfig(confirm_count=1))
    assert not centre_confirmed(CentreTrack(), RecoveryConfig(confirm_count=1))
    with pytest.raises(InputError, match=r"CentreTrack\.support"):
        CentreTrack(support=-1)


def test_scaled_taus() -> None:
    taus = RoiTaus(far_left=1.0, left=2.0, centre=NAN, right=4.0, far_right=8.0)
    assert scaled_taus(taus, 1.0) is taus
    half = scaled_taus(taus, 0.5)
    assert (half.far_left, half.left, half.right, half.far_right) == (0.5, 1.0, 2.0, 4.0)
    assert math.isnan(half.centre)


def test_the_turns_never_face_back() -> None:
    # Turning left by 0.785 rad twice reaches pi / 2, where a turn ends; the next goes right.
    config = RecoveryConfig(max_attempts=5)
    state = start_recovery(
        RecoveryState(), stamp_s=0.0, reason=StopReason.AHEAD, near=True, side=Side.LEFT,
        config=config,
    )  # fmt: skip
    sides = []
    for k in range(3):
        assert state.phase is RecoveryPhase.WAIT
        assert state.attempts == k + 1
        sides.append(state.side)
        state = replace(state, phase=RecoveryPhase.TURN)
        steps = 0
        while state.phase is RecoveryPhase.TURN:  # 0.02 rad a step, as a turn at 0.5 rad/s
            state = advance_recovery(
                state, moved_m=0.0, turned_rad=state.side.sign * 0.02, config=config
            )
            state = step_recovery(state, stamp_s=1.0 + k, config=config).state
            steps += 1
        assert abs(state.heading_rad) <= MAX_HEADING_RAD + 0.02
    assert sides == [Side.LEFT, Side.LEFT, Side.RIGHT]


def test_progress_past_the_first_stop_ends_the_series() -> None:
    config = RecoveryConfig()
    state = start_recovery(
        RecoveryState(), stamp_s=0.0, reason=StopReason.LOST, near=False, side=None, config=config
    )
    state = replace(state, phase=RecoveryPhase.IDLE)  # handed back
    # Driving back the way it came never counts (heading pi: along the first heading, -).
    back = advance_recovery(
        replace(state, heading_rad=math.pi), moved_m=5.0, turned_rad=0.0, config=config
    )
    assert back.attempts == 1
    assert back.along_m < 0.0
    ahead = advance_recovery(state, moved_m=0.6, turned_rad=0.0, config=config)
    assert ahead.attempts == 1
    ahead = advance_recovery(ahead, moved_m=0.4, turned_rad=0.0, config=config)
    assert ahead.attempts == 0  # 1 m past the stop: the next stop starts a new series


def test_recovery_perceived_outside_creep_changes_nothing() -> None:
    config = RecoveryConfig()
    state = RecoveryState(phase=RecoveryPhase.WAIT, attempts=1)
    assert (
        recovery_perceived(
            state, stamp_s=1.0, usable=True, near=False, clear=True, side=None, config=config
        )
        is state
    )
    with pytest.raises(InputError, match=r"RecoveryState\.attempts"):
        RecoveryState(attempts=-1)


def test_worst_case_bound() -> None:
    config = RecoveryConfig()
    assert attempt_s(config) == pytest.approx(0.5 + 0.3 / 0.12 + 0.3 / 0.12 + 0.785 / 0.5)
    assert worst_case_s(config) == pytest.approx(3 * attempt_s(config) - 0.785 / 0.5)


# -- closed loop in the ray-cast world -----------------------------------------------------------


class MovingRayCastPool(RayCastPool):
    """The ray-cast taus at the speed the robot is commanded (the parent assumes 0.5 m/s)."""

    speed_mps: float = 0.5

    def result(self) -> RoiTaus:
        speed = abs(self.speed_mps)
        taus = super().result()
        return scaled_taus(taus, 0.5 / speed) if speed > 0.0 else RoiTaus.missing()


def drive(
    segments: list[tuple[float, float, float, float]], duration_s: float
) -> tuple[list[tuple[float, float, float]], list[ControlOutput]]:
    pool = MovingRayCastPool(segments, pose=[0.0, 0.0, 0.0])
    ctrl = SpaController(CONFIG, accumulator=pool, speed_mps=0.5)
    dt = 1.0 / RAY_HZ
    poses, outputs = [], []
    for k in range(int(duration_s * RAY_HZ)):
        out = ctrl.step(FlowField(752, 480, dt, *SEEN), k * dt)
        speed, yaw = out.command
        pool.speed_mps = speed
        x, y, theta = pool.pose
        pool.pose[:] = [x + speed * math.cos(theta) * dt, y + speed * math.sin(theta) * dt,
                        theta + yaw * dt]  # fmt: skip
        poses.append(tuple(pool.pose))
        outputs.append(out)
        if out.blocked:
            break
    return poses, outputs


def test_a_dead_end_is_declared_blocked_without_touching_a_wall() -> None:
    # A 3 m corridor closed 6 m ahead. The robot stops 0.6 to 0.8 m before the end wall, backs
    # off and turns, finds no way past, and declares the way blocked: well within the bound.
    end_x = 6.0
    segments = [*walls(1.5, -1.5), (end_x, -1.5, end_x, 1.5)]
    poses, outputs = drive(segments, 60.0)
    assert outputs[-1].blocked
    # The Jackal's front is 0.255 m ahead of the pose, its half width 0.215 m.
    assert max(x for x, _, _ in poses) < end_x - 0.255 - 0.1
    assert all(abs(y) < 1.5 - 0.215 for _, y, _ in poses)
    first_stop = next(k for k, out in enumerate(outputs) if out.stopped) / RAY_HZ
    assert (
        len(outputs) / RAY_HZ - first_stop
        < worst_case_s(RECOVERY) + 2 * RECOVERY.confirm_count * 0.4 + 5.0
    )


def test_a_blind_camera_holds_the_stop_and_the_recovery_goes_on_when_it_sees() -> None:
    # Perception lost (every region missing) with a camera that sees no feature at all (black,
    # covered): the robot stops after safety.lost_timeout_s (1.5 s) and never creeps or backs
    # off blind. Once frames with features come back (t >= 6 s) the recovery goes on from
    # WAIT, which it had not left: its first creep comes 0.5 s (wait_s) later at the latest.
    ctrl = SpaController(CONFIG, accumulator=ScriptPool(lambda _: RoiTaus.missing()), speed_mps=0.5)
    outputs = []
    for k in range(round(8.0 * HZ)):
        t = k * FRAME_S
        features = SEEN if t >= 6.0 else ([], [], [], [])
        outputs.append((t, ctrl.step(FlowField(752, 480, FRAME_S, *features, stamp_s=t), t)))
    blind = [(t, out) for t, out in outputs if 1.6 <= t < 6.0]
    assert all(out.command.speed_mps == 0.0 for _, out in blind)
    assert all(out.recovery is RecoveryPhase.WAIT for _, out in blind)
    creeping = [t for t, out in outputs if out.recovery is RecoveryPhase.CREEP]
    assert creeping
    assert 6.0 <= creeping[0] <= 6.0 + RECOVERY.wait_s + 3 * FRAME_S

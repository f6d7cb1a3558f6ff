"""The Sense-Perceive-Act controller (thesis 3.2, Algorithm 1).

The controller is driven by an explicit clock: each :meth:`SpaController.step` gets the flow
field of one frame (or None) and that frame's stamp (simulation or ROS time, never wall time).

Sense-Perceive-Act (``spa.enabled``): sense = drive straight for ``alpha_s`` while the flow
fields are pooled in a tau accumulator; perceive = the pooled region taus are classified
(:mod:`taunav.control.scene`) and one action is chosen (:mod:`taunav.control.choose`, the
obstacle manoeuvre); act = that action is held for ``beta_s``; then the accumulator is reset
and the next sense phase starts. Continuous mode: every frame is perceived on a sliding window
of the latest ``continuous_window_s`` of flow, and the action is applied at once. What goes in
and out (:class:`ControlOutput`, :class:`Phase`, the :class:`TauPool` protocol) is defined in
:mod:`taunav.control.outputs` and re-exported here.

Timing, at a stamp ``t``:

- A sense phase that started at ``t_s`` commands straight while ``t - t_s < alpha_s``; the first
  step with ``t - t_s >= alpha_s`` pools its field, perceives, starts the act phase at ``t`` and
  returns the chosen action (Algorithm 1 lines 14-18 and 26-28 on one frame).
- A field is pooled only if its whole flow interval ``(t - dt_s, t]`` lies in the sense phase
  after ``settle_s``: the field that arrives on the first step of a sense phase measured motion
  under the act command and is dropped.
- An act phase that started at ``t_a`` holds the action while ``t - t_a < beta_s``; the first step
  with ``t - t_a >= beta_s`` starts the next sense phase and commands straight. (A held obstacle
  offset, ``obstacle.hold_offset``, lengthens that one act phase to complete its turn.)
- A stamp equal to or earlier than the previous one (by less than ``safety.clock_reset_s``) is
  ignored: the previous output is repeated with ``perceived = False`` and the field is dropped.
  A jump back by ``clock_reset_s`` or more is a clock restart: the controller resets.

Centre plausibility (:mod:`taunav.control.centre`): the centre tau counts as something close
ahead (an obstacle scene, the manoeuvre's emergency stop, a stop ahead) only once
``recovery.confirm_count`` consecutive perceive steps agree with the distance driven; an
unconfirmed small centre tau is left out of the obstacle test (the scene is classified without
it). Sensor noise in a uniform far view gives random centre taus, a surface approached gives
a track.

Safety: the command is zero speed once the last usable perceive step (scene not LOST) is
``safety.lost_timeout_s`` old and a later perceive step has failed, when the obstacle manoeuvre
stops (STOPPED), and when a confirmed centre tau at or below ``recovery.stop_centre_tau_s``
shows a surface across the path outside an obstacle offset. A stop is never final: it starts the
recovery (:mod:`taunav.control.recovery`: wait, creep forward sensing, back off, turn in
place), which hands back to the normal cycle (obstacle manoeuvre reset, a fresh sense phase) or,
after ``recovery.max_attempts``, declares the way blocked (``ControlOutput.blocked``: zero speed
for good). With ``recovery.enabled = false`` a stop holds as before (lost until perception
comes back, STOPPED until :meth:`SpaController.reset`). Every command passes through the laws'
saturation and :class:`~taunav.types.Command` (reverse only while backing off), and no law is
applied to a missing region, so the output is always finite.

Moving objects (``movers.*``, :mod:`taunav.control.yielding`): the frames a sense phase pools
also tally the features flowing towards the principal point in the path regions (the tau
stage's ``approaching`` counts of a :class:`~taunav.control.yielding.ApproachSample`; a plain
FlowField carries none). A tally of ``movers.min_features`` at the perceive step makes the
robot wait at rest instead of acting (mode YIELD, zero command, not a stop: no recovery); every
frame of the wait is looked at, and the wait ends in a fresh sense phase once the object has
gone by, or after ``movers.max_wait_s``. A static world has no such features, so there the
controller runs exactly as without this.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import replace
from typing import TYPE_CHECKING, Final

from taunav.config.control import ControllerConfig, at_camera, at_speed
from taunav.config.run import DEFAULT_SPEED_MPS
from taunav.control.centre import CentreTrack, read_centre, update_centre_track
from taunav.control.choose import choose_yaw_rate, single_wall_setpoint
from taunav.control.laws import saturate_speed, saturate_yaw_rate
from taunav.control.obstacle import (
    ObstacleAction,
    ObstaclePhase,
    ObstacleState,
    arc_lateral_m,
    roomier_side,
    step_obstacle,
)
from taunav.control.outputs import ControlOutput, Phase, PooledSample, TauPool
from taunav.control.recovery import (
    RecoveryPhase,
    RecoveryState,
    StopReason,
    advance_recovery,
    recovery_perceived,
    start_recovery,
    step_recovery,
)
from taunav.control.scene import (
    Scene,
    SceneState,
    classify_scene,
    scene_applicable,
    update_scene,
)
from taunav.control.yielding import (
    YieldOutcome,
    YieldState,
    path_approaching,
    should_yield,
    start_yield,
    step_yield,
)
from taunav.errors import ConfigError, InputError
from taunav.types import Command, RoiTaus, Side

if TYPE_CHECKING:
    from taunav.types import FlowField

__all__ = [
    "BLIND_FRAMES",
    "DEFAULT_SPEED_MPS",
    "ControlOutput",
    "Phase",
    "PooledSample",
    "SpaController",
    "TauPool",
    "choose_yaw_rate",
]


#: Frames without a single feature after which the camera counts as blind: the recovery from a
#: stop then holds still (a frame or two of a blank view is a glitch, not blindness). A step
#: without a field (no frame, or a repeated one) counts as such a frame while the robot moves:
#: a moving camera must deliver new views, a still one may repeat its view.
BLIND_FRAMES: Final = 3

#: Stamps are floats (k / 60 is not exact) and a flow interval crosses the wire as float32
#: (OpticalFlow.dt: up to ~2e-9 s off at 30 Hz): a phase ends, and a field counts as inside
#: it, this close to its bound. Frames are milliseconds apart, so nothing else is this close.
_TIME_EPS_S: Final = 1.0e-6

#: Obstacle phases whose decisions use the dead-reckoned heading and lateral displacement.
_DEAD_RECKONED: Final = frozenset({ObstaclePhase.OFFSET, ObstaclePhase.SHIFT, ObstaclePhase.RETURN})


class SpaController:
    """Sense-Perceive-Act controller over a tau accumulator (Algorithm 1).

    Args:
        config: Controller configuration.
        accumulator: Pools flow fields into region taus; the controller resets it between
            phases and owns its content (``taunav.perception.TauAccumulator`` fits).
        speed_mps: Forward speed in every phase, m/s, >= 0 (``robot.speed_mps``); None =
            ``DEFAULT_SPEED_MPS`` (0.5 m/s, thesis 3.2.1). Saturated to
            ``config.laws.speed_max_mps``.

    Raises:
        ConfigError: If ``config`` is not a ControllerConfig or ``speed_mps`` is negative or not
            finite.
    """

    def __init__(
        self,
        config: ControllerConfig,
        *,
        accumulator: TauPool,
        speed_mps: float | None = None,
    ) -> None:
        given: object = config
        if not isinstance(given, ControllerConfig):
            msg = f"SpaController config: expected a ControllerConfig, got {type(config).__name__}"
            raise ConfigError(msg)
        speed = DEFAULT_SPEED_MPS if speed_mps is None else speed_mps
        if isinstance(speed, bool) or not isinstance(speed, (int, float)):
            msg = f"SpaController speed_mps: expected a number, got {speed_mps!r}"
            raise ConfigError(msg)
        if not (math.isfinite(speed) and speed >= 0.0):
            msg = f"SpaController speed_mps: expected a finite value >= 0, got {speed_mps!r}"
            raise ConfigError(msg)
        self._config = config
        self._pool = accumulator
        self._speed_mps = saturate_speed(float(speed), max_mps=config.laws.speed_max_mps)
        # Gains and saturations as they apply with this camera (laws.reference_hfov_deg) and at
        # this speed (laws.reference_speed_mps).
        self._effective = at_speed(at_camera(config), self._speed_mps)
        self._window: deque[tuple[float, PooledSample]] = deque()
        self.reset()

    @property
    def config(self) -> ControllerConfig:
        """The configuration."""
        return self._config

    @property
    def effective_config(self) -> ControllerConfig:
        """The configuration in effect at :attr:`speed_mps` (see ``config.at_speed``)."""
        return self._effective

    @property
    def speed_mps(self) -> float:
        """The forward speed commanded while driving, m/s."""
        return self._speed_mps

    @property
    def mode(self) -> Scene:
        """The scene currently acted on."""
        return self._mode

    @property
    def yield_state(self) -> YieldState:
        """The wait for a moving object (``waits`` counts the waits since the reset)."""
        return self._yield

    def reset(self) -> None:
        """Forget everything: the next step starts a fresh sense phase at its stamp."""
        self._pool.reset()
        self._window.clear()
        self._last_stamp_s: float | None = None
        self._last_output: ControlOutput | None = None
        self._phase = Phase.SENSE if self._config.spa.enabled else Phase.CONTINUOUS
        self._phase_start_s = 0.0
        self._act_s = self._config.spa.beta_s
        self._action = Command(self._speed_mps, 0.0)
        self._scene = SceneState()
        self._mode = Scene.LOST
        self._obstacle = ObstacleState()
        self._c_single_wall_s = self._effective.laws.c_single_wall_s
        self._last_good_s = 0.0
        self._seen_s = 0.0  # stamp of the latest field in which the camera saw any feature
        self._last_perceive_ok = True
        self._turned_rad = 0.0
        self._shifted_m = 0.0
        self._travelled_m = 0.0
        self._track = CentreTrack()
        self._centre_s = math.nan  # last confirmed centre tau, at the cruising speed
        self._ahead_s = math.nan  # a surface across the path to stop for: centre or both inner
        self._free_side: Side | None = None  # the freer side of the last usable perceive step
        self._halt: StopReason | None = None
        self._recovery = RecoveryState()
        self._blind_frames = 0
        self._yield = YieldState()
        self._approach_tally = 0  # approaching path features pooled in this sense phase

    def needs_frame(self, stamp_s: float) -> bool:
        """Whether a step at ``stamp_s`` could use that frame's flow, now or as a reference.

        A pure query on the phase schedule (nothing changes): a caller may skip rendering and
        tracking a frame for which this is False and pass None to :meth:`step` instead, and
        the controller decides exactly as if it had got the flow. In SPA mode the flow of an
        act-phase frame is never pooled (nor is the flow of the step that starts a sense phase,
        which measured motion under the act command); the one frame of an act phase that
        matters is the one at which the next sense phase starts, since the first flow the
        sense phase pools is measured from it. So this is False exactly at act-phase stamps
        before the act phase ends; True in a sense phase, in continuous mode, before the
        first step and on a clock restart.

        A tracker that skipped frames must not track across the gap: reset it before the next
        frame it sees (its first flow is then None, which that step ignores anyway).

        Args:
            stamp_s: Stamp of the next frame, seconds, on the clock given to :meth:`step`.

        Returns:
            False when the step at ``stamp_s`` will ignore its flow; True otherwise.
        """
        stamp = float(stamp_s)
        last = self._last_stamp_s
        if not self._config.spa.enabled or last is None or not math.isfinite(stamp):
            return True
        if self._recovery.active or self._yield.active:
            return True
        if stamp < last - self._config.safety.clock_reset_s or self._phase is not Phase.ACT:
            return True
        return self._elapsed(stamp, self._act_s)

    def step(self, field: FlowField | PooledSample | None, stamp_s: float) -> ControlOutput:
        """Advance the controller to ``stamp_s`` with this frame's flow.

        Args:
            field: Flow between the previous and this frame (or any sample the accumulator
                pools, e.g. the :class:`~taunav.perception.FrameSamples` of a TauValues); None
                when there is none (first frame, a frame the tracker could not use).
            stamp_s: Stamp of this frame, seconds, on the clock of the robot (sim or ROS time).

        Returns:
            The command for the interval until the next step, and what was decided.

        Raises:
            InputError: If ``stamp_s`` is not a finite number.
        """
        stamp = float(stamp_s)
        if not math.isfinite(stamp):
            msg = f"SpaController.step stamp_s: expected a finite number, got {stamp_s!r}"
            raise InputError(msg)
        last = self._last_stamp_s
        if last is not None and stamp < last - self._config.safety.clock_reset_s:
            self.reset()
            last = None
        if last is not None and stamp <= last and self._last_output is not None:
            return replace(self._last_output, roi_taus=None, perceived=False)
        held = self._last_output.command if self._last_output is not None else None
        if last is None:
            self._start_phase(self._phase, stamp)
            self._last_good_s = stamp
            self._seen_s = stamp
        elif held is not None:
            # The previous command was held over (last, stamp]: dead-reckon it for the offset.
            # Only a manoeuvre in progress uses it (IDLE starts from zero; PASS ignores it).
            self._dead_reckon(held, stamp - last)
        self._last_stamp_s = stamp
        moving = held is not None and (held.speed_mps != 0.0 or held.yaw_rate_radps != 0.0)
        if field is not None and field.n_seen > 0:
            self._blind_frames = 0
            self._seen_s = stamp
        elif field is not None or moving:
            # A camera that sees no feature at all (black, covered, blinded), or delivers no
            # new frame while the robot moves (frozen, dropping every frame), cannot tell what
            # is ahead: the recovery must not creep or back off blind (see _step_recovery).
            self._blind_frames += 1
        if self._recovery.active:
            output = self._step_recovery(field, stamp)
        elif self._yield.active:
            output = self._step_yield(field, stamp)
        elif self._config.spa.enabled:
            output = self._step_spa(field, stamp)
        else:
            output = self._step_continuous(field, stamp)
        if output.stopped and not self._recovery.active and self._config.recovery.enabled:
            output = self._begin_recovery(output, stamp)
        self._last_output = output
        return output

    def _dead_reckon(self, held: Command, duration_s: float) -> None:
        """Integrate the command held over ``duration_s``: heading, lateral offset, distance."""
        # Only a manoeuvre in progress uses the lateral offset (IDLE starts from zero; PASS
        # ignores it).
        if self._obstacle.phase in _DEAD_RECKONED:
            self._shifted_m += arc_lateral_m(
                speed_mps=held.speed_mps,
                yaw_rate_radps=held.yaw_rate_radps,
                heading_rad=self._obstacle.turned_rad + self._turned_rad,
                duration_s=duration_s,
            )
        moved_m = held.speed_mps * duration_s
        turned_rad = held.yaw_rate_radps * duration_s
        self._turned_rad += turned_rad
        self._travelled_m += moved_m
        self._recovery = advance_recovery(
            self._recovery, moved_m=moved_m, turned_rad=turned_rad, config=self._config.recovery
        )

    # -- cycle -------------------------------------------------------------------------------

    def _start_phase(self, phase: Phase, stamp_s: float) -> None:
        self._phase = phase
        self._phase_start_s = stamp_s
        if phase is Phase.SENSE:
            self._pool.reset()
            self._approach_tally = 0

    def _elapsed(self, stamp_s: float, length_s: float) -> bool:
        return stamp_s - self._phase_start_s >= length_s - _TIME_EPS_S

    def _pool_field(self, field: PooledSample | None, stamp_s: float) -> None:
        if field is None:
            return
        settled_s = self._phase_start_s + self._config.spa.settle_s
        if stamp_s - field.dt_s >= settled_s - _TIME_EPS_S:
            self._pool.add(field)
            self._approach_tally += path_approaching(field) or 0

    def _step_spa(self, field: PooledSample | None, stamp_s: float) -> ControlOutput:
        spa = self._config.spa
        if self._phase is Phase.ACT and self._elapsed(stamp_s, self._act_s):
            self._start_phase(Phase.SENSE, stamp_s)
            return self._output(Command(self._speed_mps, 0.0))
        if self._phase is Phase.ACT:
            return self._output(self._action)
        self._pool_field(field, stamp_s)
        if not self._elapsed(stamp_s, spa.alpha_s):
            return self._output(Command(self._speed_mps, 0.0))
        if should_yield(
            self._yield, stamp_s=stamp_s, tally=self._approach_tally, config=self._config.movers
        ):
            return self._begin_yield(stamp_s)
        enough = self._pool.n_frames >= spa.min_frames
        taus = self._pool.result() if enough else RoiTaus.missing(stamp_s=stamp_s)
        self._pool.reset()
        self._action, hold_s = self._perceive(taus, stamp_s)
        self._act_s = max(spa.beta_s, hold_s)
        self._start_phase(Phase.ACT, stamp_s)
        return self._output(self._action, taus=taus)

    def _step_continuous(self, field: PooledSample | None, stamp_s: float) -> ControlOutput:
        if field is None:
            self._last_perceive_ok = False
            return self._output(self._action)
        self._window.append((stamp_s, field))
        horizon_s = self._config.spa.continuous_window_s
        while len(self._window) > 1 and stamp_s - self._window[0][0] >= horizon_s - _TIME_EPS_S:
            self._window.popleft()
        self._pool.reset()
        for _, pooled in self._window:
            self._pool.add(pooled)
        taus = self._pool.result()
        self._pool.reset()
        self._action, _ = self._perceive(taus, stamp_s)
        return self._output(self._action, taus=taus)

    # -- perceive ----------------------------------------------------------------------------

    def _track_centre(self, taus: RoiTaus, speed_mps: float) -> RoiTaus:
        """Add the centre to its track; the taus at the cruising speed, phantom centre left out.

        Taus sensed at ``speed_mps`` are scaled to the cruising speed (thresholds are set for
        it). An unconfirmed centre that would make the scene an obstacle is dropped (NaN).
        """
        recovery = self._config.recovery
        self._track = update_centre_track(
            self._track,
            tau_s=taus.centre,
            speed_mps=speed_mps,
            travelled_m=self._travelled_m,
            turned_rad=self._turned_rad,
            config=recovery,
        )
        self._travelled_m = 0.0
        reading = read_centre(
            self._track,
            taus,
            speed_mps=speed_mps,
            cruise_mps=self._speed_mps,
            recovery=recovery,
            scene=self._effective.scene,
        )
        self._centre_s = reading.centre_s
        self._ahead_s = reading.ahead_s
        return reading.taus

    def _near_ahead(self, limit_s: float) -> bool:
        """Whether a surface ahead is confirmed at or below ``limit_s`` (cruising speed)."""
        return not math.isnan(self._ahead_s) and self._ahead_s <= limit_s

    def _stops_ahead(self, action: ObstacleAction) -> bool:
        """A surface across the path at the stop tau, outside an obstacle offset."""
        recovery = self._config.recovery
        return (
            recovery.enabled
            and action in (ObstacleAction.NONE, ObstacleAction.PASS)
            and not math.isnan(self._ahead_s)
            and self._ahead_s <= recovery.stop_centre_tau_s
        )

    def _perceive(self, taus: RoiTaus, stamp_s: float) -> tuple[Command, float]:
        """Classify, run the obstacle machine, choose the action and how long to hold it."""
        laws = self._effective.laws
        taus = self._track_centre(taus, self._speed_mps)
        previous_mode = self._scene.mode
        self._scene = update_scene(self._scene, taus, config=self._effective.scene)
        mode, raw = self._scene.mode, self._scene.raw
        self._last_perceive_ok = mode is not Scene.LOST
        if self._last_perceive_ok:
            # The scene is as recent as the latest frame that saw anything: a sense phase that
            # went blind half-way is usable, but the lost timeout runs from when sight ended.
            self._last_good_s = min(stamp_s, self._seen_s)
            self._free_side = roomier_side(taus, default=self._recovery.side)
        if mode is not previous_mode and mode in (Scene.SINGLE_WALL_LEFT, Scene.SINGLE_WALL_RIGHT):
            self._c_single_wall_s = single_wall_setpoint(mode, taus, laws=laws)
        decision = step_obstacle(
            self._obstacle,
            scene=mode,
            raw=raw,
            taus=taus,
            stamp_s=stamp_s,
            turned_rad=self._turned_rad,
            config=self._effective.obstacle,
            shifted_m=self._shifted_m,
            speed_mps=self._speed_mps,
            straight_s=self._config.spa.alpha_s if self._config.spa.enabled else 0.0,
        )
        self._turned_rad = 0.0
        self._shifted_m = 0.0
        self._obstacle = decision.state
        action = decision.action
        self._mode = Scene.OBSTACLE if action is not ObstacleAction.NONE else mode
        if action is ObstacleAction.STOP:
            return Command.stop(), 0.0
        if self._stops_ahead(action):
            self._halt = StopReason.AHEAD
            return Command.stop(), 0.0
        if action is ObstacleAction.OFFSET:
            yaw = saturate_yaw_rate(decision.yaw_rate_radps, max_radps=laws.yaw_rate_max_radps)
        elif action is ObstacleAction.PASS:
            steer = Scene.CORRIDOR if scene_applicable(Scene.CORRIDOR, taus) else raw
            yaw = choose_yaw_rate(steer, taus, laws=laws, c_single_wall_s=self._c_single_wall_s)
        else:
            yaw = choose_yaw_rate(
                mode,
                taus,
                laws=laws,
                c_single_wall_s=self._c_single_wall_s,
                remembered=self._scene.remembered,
            )
            if self._scene.remembered and yaw != 0.0:
                # A corner turn: corner_turn_rad in place, in one act phase. Turning while
                # driving (a 0.5 m radius at saturation) cuts the inner corner when started
                # early and meets the wall beyond it when started late; in place it does
                # neither, and the next sense phase looks along the new heading.
                return Command(0.0, yaw), self._effective.scene.corner_turn_rad / abs(yaw)
        return Command(self._speed_mps, yaw), decision.hold_s

    # -- moving objects ----------------------------------------------------------------------

    def _begin_yield(self, stamp_s: float) -> ControlOutput:
        """A sense phase saw something coming into the path: stand still and watch it."""
        self._pool.reset()
        self._approach_tally = 0
        self._yield = start_yield(self._yield, stamp_s=stamp_s)
        return self._yield_output()

    def _step_yield(self, field: PooledSample | None, stamp_s: float) -> ControlOutput:
        """One frame of the wait; at its end the normal cycle resumes with a sense phase."""
        decision = step_yield(
            self._yield,
            stamp_s=stamp_s,
            approaching=None if field is None else path_approaching(field),
            config=self._config.movers,
        )
        self._yield = decision.state
        if decision.outcome is YieldOutcome.WAIT:
            return self._yield_output()
        # The robot stood still: what the scene was still holds, but a manoeuvre's timing
        # does not (its offset may have timed out while waiting); it starts afresh.
        self._obstacle = ObstacleState()
        self._last_good_s = stamp_s
        self._last_perceive_ok = True
        self._turned_rad = 0.0
        self._shifted_m = 0.0
        self._mode = self._scene.mode
        self._act_s = self._config.spa.beta_s
        self._action = Command(self._speed_mps, 0.0)
        self._start_phase(Phase.SENSE, stamp_s)
        return self._output(self._action)

    def _yield_output(self) -> ControlOutput:
        self._mode = Scene.YIELD
        return ControlOutput(
            command=Command(0.0, 0.0),
            phase=Phase.ACT,
            mode=Scene.YIELD,
            obstacle_phase=self._obstacle.phase,
        )

    # -- recovery ----------------------------------------------------------------------------

    def _begin_recovery(self, output: ControlOutput, stamp_s: float) -> ControlOutput:
        """The normal cycle stopped the robot: hand the stop to the recovery machine."""
        if self._halt is not None:
            reason = self._halt
        elif self._obstacle.phase is ObstaclePhase.STOPPED:
            reason = StopReason.OBSTACLE
        else:
            reason = StopReason.LOST
        self._halt = None
        self._recovery = start_recovery(
            self._recovery,
            stamp_s=stamp_s,
            reason=reason,
            # Never creep towards a surface within the emergency distance.
            near=self._near_ahead(self._effective.obstacle.emergency_centre_tau_s),
            side=self._free_side,
            config=self._config.recovery,
        )
        phase = self._recovery.phase
        return replace(output, recovery=phase, blocked=phase is RecoveryPhase.BLOCKED)

    def _step_recovery(self, field: PooledSample | None, stamp_s: float) -> ControlOutput:
        """One step of the recovery: its command, and in CREEP the sense windows.

        While the camera is blind (its last BLIND_FRAMES frames showed no feature at all) the
        machine holds where it is with a stop: it neither creeps nor backs off without sight,
        and goes on where it was when the camera sees again.
        """
        if self._blind_frames >= BLIND_FRAMES:
            return self._recovery_output(Command(0.0, 0.0), taus=None)
        config = self._config.recovery
        was_creeping = self._recovery.phase is RecoveryPhase.CREEP
        decision = step_recovery(self._recovery, stamp_s=stamp_s, config=config)
        self._recovery = decision.state
        taus: RoiTaus | None = None
        if decision.sense and not was_creeping:
            self._start_phase(Phase.SENSE, stamp_s)  # the first window starts here
        elif decision.sense:
            self._pool_field(field, stamp_s)
            if self._elapsed(stamp_s, self._config.spa.alpha_s):
                taus = self._perceive_creep(stamp_s)
        if self._recovery.phase is RecoveryPhase.IDLE:
            return self._hand_back(stamp_s, taus)
        command = decision.command
        if self._recovery is not decision.state:  # the window sent it on (BACK_OFF)
            again = step_recovery(self._recovery, stamp_s=stamp_s, config=config)
            self._recovery, command = again.state, again.command
        return self._recovery_output(command, taus=taus)

    def _perceive_creep(self, stamp_s: float) -> RoiTaus:
        """The end of a creep sense window: what it shows, told to the recovery machine."""
        spa = self._config.spa
        enough = self._pool.n_frames >= spa.min_frames
        pooled = self._pool.result() if enough else RoiTaus.missing(stamp_s=stamp_s)
        taus = self._track_centre(pooled, self._config.recovery.creep_speed_mps)
        self._turned_rad = 0.0
        usable = classify_scene(taus, config=self._effective.scene) is not Scene.LOST
        side = roomier_side(taus, default=self._recovery.side) if usable else None
        clear_s = self._config.recovery.clear_centre_tau_s
        self._recovery = recovery_perceived(
            self._recovery,
            stamp_s=stamp_s,
            usable=usable,
            near=self._near_ahead(self._config.recovery.stop_centre_tau_s),
            clear=math.isnan(self._centre_s) or self._centre_s > clear_s,
            side=side,
            config=self._config.recovery,
        )
        self._start_phase(Phase.SENSE, stamp_s)  # the next window
        return taus

    def _hand_back(self, stamp_s: float, taus: RoiTaus | None) -> ControlOutput:
        """The creep found a usable scene: the normal cycle starts afresh with a sense phase."""
        self._obstacle = ObstacleState()
        self._scene = SceneState()
        if taus is not None:
            self._scene = update_scene(self._scene, taus, config=self._effective.scene)
        self._mode = self._scene.mode
        self._last_good_s = stamp_s
        self._last_perceive_ok = True
        self._turned_rad = 0.0
        self._shifted_m = 0.0
        self._window.clear()
        self._act_s = self._config.spa.beta_s
        self._action = Command(self._speed_mps, 0.0)
        self._start_phase(Phase.SENSE if self._config.spa.enabled else Phase.CONTINUOUS, stamp_s)
        return self._output(self._action, taus=taus)

    def _recovery_output(self, command: Command, *, taus: RoiTaus | None) -> ControlOutput:
        phase = self._recovery.phase
        limit_mps = self._config.laws.speed_max_mps
        speed = max(-limit_mps, min(limit_mps, command.speed_mps))
        yaw = saturate_yaw_rate(
            command.yaw_rate_radps, max_radps=self._effective.laws.yaw_rate_max_radps
        )
        return ControlOutput(
            command=Command(speed, yaw),
            phase=Phase.SENSE if phase is RecoveryPhase.CREEP else Phase.ACT,
            mode=self._mode,
            roi_taus=taus,
            perceived=taus is not None,
            stopped=phase in (RecoveryPhase.WAIT, RecoveryPhase.BLOCKED),
            obstacle_phase=self._obstacle.phase,
            recovery=phase,
            blocked=phase is RecoveryPhase.BLOCKED,
        )

    # -- output ------------------------------------------------------------------------------

    def _output(self, command: Command, *, taus: RoiTaus | None = None) -> ControlOutput:
        stamp_s = self._last_stamp_s if self._last_stamp_s is not None else 0.0
        lost_s = stamp_s - self._last_good_s
        lost = not self._last_perceive_ok and lost_s >= self._config.safety.lost_timeout_s
        blocked = self._obstacle.phase is ObstaclePhase.STOPPED
        stopped = lost or blocked or self._halt is not None
        safe = (
            Command.stop()
            if stopped
            else Command(
                saturate_speed(command.speed_mps, max_mps=self._config.laws.speed_max_mps),
                saturate_yaw_rate(
                    command.yaw_rate_radps, max_radps=self._effective.laws.yaw_rate_max_radps
                ),
            )
        )
        return ControlOutput(
            command=safe,
            phase=self._phase,
            mode=self._mode,
            roi_taus=taus,
            perceived=taus is not None,
            stopped=stopped,
            obstacle_phase=self._obstacle.phase,
        )

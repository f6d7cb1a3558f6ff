"""Recovery from a stop: a small explicit state machine, so a stop is never final.

A robot standing still sees no flow, so it cannot find out that the way is clear by waiting. The
controller (:class:`~taunav.control.spa.SpaController`) therefore hands every stop to this
machine: perception lost for ``safety.lost_timeout_s``, the obstacle manoeuvre STOPPED (an
emergency centre tau, or too many offsets), or a confirmed surface across the path at
``recovery.stop_centre_tau_s`` (a dead end). States:

``IDLE --stop--> WAIT --wait_s--> CREEP --clear--> IDLE``

``CREEP --near, or creep_m driven--> BACK_OFF --back_off_m--> TURN --turn_rad--> WAIT`` (the
next attempt); the last attempt's ``BACK_OFF --back_off_m--> BLOCKED``.

- WAIT: zero speed for ``wait_s``; then CREEP, or BACK_OFF straight away when a surface was
  confirmed within the emergency distance (``obstacle.emergency_centre_tau_s``) when it
  stopped: the robot never creeps towards a surface it has seen that close.
- CREEP: straight at ``creep_speed_mps`` while the controller senses in windows of
  ``spa.alpha_s`` (taus scaled to the cruising speed). A window that shows a usable scene
  (not lost) and the way clear (no confirmed centre tau at or below ``clear_centre_tau_s``),
  after at least ``confirm_count`` windows (time for a real surface to be confirmed), hands
  back to the normal cycle (IDLE). A confirmed surface near ahead (``stop_centre_tau_s``), or
  ``creep_m`` driven, goes to BACK_OFF.
- BACK_OFF: reverse at ``creep_speed_mps`` for ``back_off_m`` (blind: there is no rear camera,
  so never farther).
- TURN: in place at ``turn_rate_radps`` by ``turn_rad``, towards the side that last looked
  freer (:func:`~taunav.control.obstacle.choose_free_side`), else the side of the previous
  turn, but never beyond :data:`MAX_HEADING_RAD` from the heading of the first stop (the
  robot looks for a way past what stopped it, it does not turn back): a turn ends there, and
  one that would start there goes the other way; then the next attempt starts (WAIT). The
  last of ``max_attempts`` attempts does not turn: its back-off ends in BLOCKED.
- BLOCKED: zero speed for good; the controller declares the way blocked
  (``ControlOutput.blocked``) and an episode ends there with outcome ``blocked``.

Attempts count every stop since the first one until the robot has got ``progress_m`` past the
place of that stop, along the heading it had then (dead-reckoned): a stop soon after a
hand-back continues the count, and so does driving back the way it came, so a dead end ends in
BLOCKED rather than in a loop of recoveries.

Bounds (every distance and angle dead-reckoned from the commands held, so each phase ends at
the first step past its bound: add one frame period per phase): one attempt takes at most
``wait_s + creep_m / creep_speed_mps + back_off_m / creep_speed_mps + turn_rad /
turn_rate_radps`` (:func:`attempt_s`: 7.07 s with the defaults), so a robot that never gets
clear declares the way blocked within ``max_attempts`` attempts less the last turn
(:func:`worst_case_s`: 19.6 s).
Between attempts the robot may drive in the normal cycle after a hand-back; it then either
gets ``progress_m`` past the first stop (the count starts again) or stops again (the next
attempt).

Pure: :class:`RecoveryState` is frozen and passed in and returned; the clock is the stamp passed
in; the controller senses and perceives, this machine only decides.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from enum import Enum
from typing import TYPE_CHECKING, Final

from taunav.errors import InputError
from taunav.types import Command, Side

if TYPE_CHECKING:
    from taunav.config.control import RecoveryConfig

__all__ = [
    "MAX_HEADING_RAD",
    "RecoveryDecision",
    "RecoveryPhase",
    "RecoveryState",
    "StopReason",
    "advance_recovery",
    "attempt_s",
    "recovery_perceived",
    "start_recovery",
    "step_recovery",
    "worst_case_s",
]

#: Stamps are floats: a wait ends this close to its length.
_TIME_EPS_S: Final = 1.0e-9

#: Distances and angles integrated over float stamps land within this of their bound.
_DEAD_RECKONING_EPS: Final = 1.0e-9

#: The recovery never turns the robot farther than this from its heading at the first stop of
#: a series, radians: it looks for a way past, to either side, not for the way back.
MAX_HEADING_RAD: Final = math.pi / 2.0


class RecoveryPhase(Enum):
    """States of the recovery; ``.value`` is the name logged."""

    IDLE = "idle"
    WAIT = "wait"
    CREEP = "creep"
    BACK_OFF = "back_off"
    TURN = "turn"
    BLOCKED = "blocked"


class StopReason(Enum):
    """Why the controller stopped the robot."""

    LOST = "lost"  # no usable perception for safety.lost_timeout_s
    OBSTACLE = "obstacle"  # the obstacle manoeuvre stopped (emergency or too many offsets)
    AHEAD = "ahead"  # a confirmed surface across the path (recovery.stop_centre_tau_s)


@dataclass(frozen=True)
class RecoveryState:
    """Memory of the recovery.

    Attributes:
        phase: Current state.
        started_s: Stamp at which the current phase started, seconds.
        moved_m: Forward distance commanded in the current phase, metres, signed.
        turned_rad: Heading change commanded in the current phase, radians, signed.
        attempts: Attempts started since the first stop of the series, >= 0 (0 = none).
        along_m: Displacement since the first stop of the series along the heading the robot
            had then, metres, dead-reckoned (0 when no series).
        heading_rad: Heading change since the first stop of the series, radians, signed.
        windows: Creep sense windows perceived in the current creep, >= 0.
        near: The centre was confirmed near ahead when the robot stopped: no creep.
        side: The side the next turn goes to.
        reason: Why the robot stopped last; None before any stop.
    """

    phase: RecoveryPhase = RecoveryPhase.IDLE
    started_s: float = 0.0
    moved_m: float = 0.0
    turned_rad: float = 0.0
    attempts: int = 0
    along_m: float = 0.0
    heading_rad: float = 0.0
    windows: int = 0
    near: bool = False
    side: Side = Side.LEFT
    reason: StopReason | None = None

    def __post_init__(self) -> None:
        for name in ("started_s", "moved_m", "turned_rad", "along_m", "heading_rad"):
            if not math.isfinite(getattr(self, name)):
                msg = f"RecoveryState.{name}: expected a finite number, got {getattr(self, name)}"
                raise InputError(msg)
        for name in ("attempts", "windows"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < 0:
                msg = f"RecoveryState.{name}: expected an integer >= 0, got {value!r}"
                raise InputError(msg)

    @property
    def active(self) -> bool:
        """Whether the recovery, not the normal cycle, commands the robot."""
        return self.phase is not RecoveryPhase.IDLE


@dataclass(frozen=True)
class RecoveryDecision:
    """What the recovery commands at one step.

    Attributes:
        state: The new state.
        command: The command (zero in WAIT and BLOCKED; reverse in BACK_OFF).
        sense: Whether the controller should pool this step's flow (CREEP only).
    """

    state: RecoveryState
    command: Command
    sense: bool = False


def attempt_s(config: RecoveryConfig) -> float:
    """Longest attempt (wait, creep, back off, turn), seconds, without the frame rounding."""
    speed = config.creep_speed_mps
    return (
        config.wait_s
        + config.creep_m / speed
        + config.back_off_m / speed
        + config.turn_rad / config.turn_rate_radps
    )


def worst_case_s(config: RecoveryConfig) -> float:
    """Longest time from a stop to BLOCKED when no attempt gets clear, seconds.

    ``max_attempts`` attempts, the last without its turn, without the frame rounding.
    """
    return config.max_attempts * attempt_s(config) - config.turn_rad / config.turn_rate_radps


def _enter(state: RecoveryState, phase: RecoveryPhase, stamp_s: float) -> RecoveryState:
    return replace(state, phase=phase, started_s=stamp_s, moved_m=0.0, turned_rad=0.0, windows=0)


def _at_bound(state: RecoveryState, side: Side) -> bool:
    """Whether the heading has reached MAX_HEADING_RAD towards ``side``."""
    return side.sign * state.heading_rad >= MAX_HEADING_RAD - _DEAD_RECKONING_EPS


def _turn_side(state: RecoveryState, preferred: Side) -> Side:
    """``preferred``, unless the heading is already at MAX_HEADING_RAD on that side."""
    return preferred.other if _at_bound(state, preferred) else preferred


def start_recovery(
    state: RecoveryState,
    *,
    stamp_s: float,
    reason: StopReason,
    near: bool,
    side: Side | None,
    config: RecoveryConfig,
) -> RecoveryState:
    """The controller stopped the robot: start an attempt (WAIT), or BLOCKED after the last.

    Args:
        state: The state so far (IDLE).
        stamp_s: Stamp of the stop, seconds.
        reason: Why the robot stopped.
        near: The centre is confirmed near ahead: back off without creeping.
        side: The side that last looked freer; None = the side of the previous turn.
        config: Recovery parameters.
    """
    if state.attempts >= config.max_attempts:
        return replace(_enter(state, RecoveryPhase.BLOCKED, stamp_s), reason=reason)
    if state.attempts == 0:  # the first stop of a series: its place and heading are the anchor
        state = replace(state, along_m=0.0, heading_rad=0.0)
    preferred = state.side if side is None else side
    return replace(
        _enter(state, RecoveryPhase.WAIT, stamp_s),
        attempts=state.attempts + 1,
        near=near,
        side=_turn_side(state, preferred),
        reason=reason,
    )


def advance_recovery(
    state: RecoveryState, *, moved_m: float, turned_rad: float, config: RecoveryConfig
) -> RecoveryState:
    """Dead-reckon one held command (the controller calls this at every step).

    While a series of attempts runs, the displacement along the heading of its first stop and
    the heading change since accumulate (at the mid-step heading); once the robot is
    ``progress_m`` past that stop in the normal cycle, the series is over (attempts 0). In the
    recovery's own states the distance and turn also count towards the current phase.
    """
    if state.attempts == 0:
        return state
    moved, turned = float(moved_m), float(turned_rad)
    along_m = state.along_m + moved * math.cos(state.heading_rad + 0.5 * turned)
    advanced = replace(state, along_m=along_m, heading_rad=state.heading_rad + turned)
    if state.phase is RecoveryPhase.IDLE:
        if along_m >= config.progress_m - _DEAD_RECKONING_EPS:
            return replace(advanced, attempts=0, along_m=0.0, heading_rad=0.0)
        return advanced
    return replace(advanced, moved_m=state.moved_m + moved, turned_rad=state.turned_rad + turned)


def _after_turn(state: RecoveryState, stamp_s: float) -> RecoveryState:
    next_attempt = _enter(state, RecoveryPhase.WAIT, stamp_s)
    side = _turn_side(state, state.side)
    return replace(next_attempt, attempts=state.attempts + 1, near=False, side=side)


def step_recovery(
    state: RecoveryState, *, stamp_s: float, config: RecoveryConfig
) -> RecoveryDecision:
    """The command at ``stamp_s`` and the transitions that time and distance make.

    Call :func:`advance_recovery` with the command held since the previous step first.
    """
    creep = config.creep_speed_mps
    phase = state.phase
    if phase is RecoveryPhase.WAIT and stamp_s - state.started_s >= config.wait_s - _TIME_EPS_S:
        creeps = config.creep_m > 0.0 and not state.near
        state = _enter(state, RecoveryPhase.CREEP if creeps else RecoveryPhase.BACK_OFF, stamp_s)
    elif phase is RecoveryPhase.CREEP and state.moved_m >= config.creep_m - _DEAD_RECKONING_EPS:
        state = _enter(state, RecoveryPhase.BACK_OFF, stamp_s)
    if (
        state.phase is RecoveryPhase.BACK_OFF
        and -state.moved_m >= config.back_off_m - _DEAD_RECKONING_EPS
    ):
        # The last attempt has nothing left to turn for.
        last = state.attempts >= config.max_attempts
        state = _enter(state, RecoveryPhase.BLOCKED if last else RecoveryPhase.TURN, stamp_s)
    if state.phase is RecoveryPhase.TURN and (
        abs(state.turned_rad) >= config.turn_rad - _DEAD_RECKONING_EPS
        or _at_bound(state, state.side)
    ):
        state = _after_turn(state, stamp_s)
    if state.phase is RecoveryPhase.CREEP:
        return RecoveryDecision(state, Command(creep, 0.0), sense=True)
    if state.phase is RecoveryPhase.BACK_OFF:
        return RecoveryDecision(state, Command(-creep, 0.0))
    if state.phase is RecoveryPhase.TURN:
        return RecoveryDecision(state, Command(0.0, state.side.sign * config.turn_rate_radps))
    return RecoveryDecision(state, Command.stop())


def recovery_perceived(
    state: RecoveryState,
    *,
    stamp_s: float,
    usable: bool,
    near: bool,
    clear: bool,
    side: Side | None,
    config: RecoveryConfig,
) -> RecoveryState:
    """A creep sense window was perceived: hand back, back off, or keep creeping.

    Args:
        state: The state (CREEP; any other state is returned unchanged).
        stamp_s: Stamp of the perceive step, seconds.
        usable: The window showed a usable scene (not lost).
        near: A confirmed surface is near ahead (within ``stop_centre_tau_s``).
        clear: No confirmed surface within ``clear_centre_tau_s`` ahead.
        side: The side that looked freer in this window; None = unknown.
        config: Recovery parameters.

    Returns:
        IDLE (the normal cycle takes over) when the scene is usable, the way clear and at
        least ``confirm_count`` windows were perceived; BACK_OFF when something is near;
        otherwise CREEP with the window counted.
    """
    if state.phase is not RecoveryPhase.CREEP:
        return state
    counted = replace(state, windows=state.windows + 1, side=state.side if side is None else side)
    if near:
        return _enter(counted, RecoveryPhase.BACK_OFF, stamp_s)
    if usable and clear and counted.windows >= config.confirm_count:
        return replace(_enter(counted, RecoveryPhase.IDLE, stamp_s), near=False)
    return counted

"""Obstacle-ahead manoeuvre: a small explicit state machine (thesis 8.4, fig. 8.16).

The thesis leaves an obstacle in the centre region as future work: Tau Balancing alone cannot
leave the centre line when the object is dead ahead and the sides are balanced. Following
fig. 8.16, the manoeuvre makes a deliberate lateral offset towards the side with more room, an
S-curve that leaves the robot parallel to its old heading and ``offset_lateral_m`` to that
side, so that the object has moved into a side region; then Tau Balancing steers around it:

``IDLE --obstacle--> OFFSET --heading turned--> SHIFT --lateral reached--> RETURN --heading
back--> PASS --pass_s--> IDLE``

OFFSET turns towards the chosen side until ``offset_heading_rad`` of heading change; SHIFT
drives straight until the lateral displacement, with what the return turn will still add,
reaches ``offset_lateral_m``; RETURN turns back to the heading the manoeuvre started with. The
heading and the lateral displacement are dead-reckoned from the commands the controller held
(it has no other odometry), so the offset is a distance whatever the speed. With
``offset_lateral_m = 0`` the machine goes from OFFSET straight to PASS (the robot keeps the
offset heading and Tau Balancing straightens it).

In PASS an obstacle seen again (centre small, sides balanced) restarts the offset, up to
``max_attempts``; after that, or whenever an obstacle shows a centre tau at or below
``emergency_centre_tau_s``, the machine goes to STOPPED, which holds until reset: the
controller then hands the stop to its recovery (:mod:`taunav.control.recovery`), which resets
this machine when it gives the robot back to the normal cycle.

:func:`step_obstacle` is pure: the state is a frozen :class:`ObstacleState` passed in and
returned, the clock is the stamp passed in.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from enum import Enum
from typing import TYPE_CHECKING, Final

from taunav.config.control import ObstacleOffset
from taunav.control.laws import Side, saturate_yaw_rate, single_wall, single_wall_region
from taunav.control.scene import Scene
from taunav.errors import InputError

if TYPE_CHECKING:
    from taunav.config.control import ObstacleConfig
    from taunav.types import RoiTaus

__all__ = [
    "ObstacleAction",
    "ObstacleDecision",
    "ObstaclePhase",
    "ObstacleState",
    "arc_lateral_m",
    "choose_free_side",
    "roomier_side",
    "step_obstacle",
]

#: Stamps are floats (1.3 + 2.0 - 1.3 < 2.0): a phase ends this close to its length.
_TIME_EPS_S: Final = 1.0e-9

#: A heading integrated over float stamps lands within this of its target.
_ANGLE_EPS_RAD: Final = 1.0e-9


class ObstaclePhase(Enum):
    """States of the obstacle manoeuvre."""

    IDLE = "idle"
    OFFSET = "offset"
    SHIFT = "shift"
    RETURN = "return"
    PASS = "pass"  # noqa: S105  # a state name, not a password
    STOPPED = "stopped"


class ObstacleAction(Enum):
    """What the controller should do after a step of the machine."""

    NONE = "none"  # the manoeuvre is not active: use the law of the scene
    OFFSET = "offset"  # command ObstacleDecision.yaw_rate_radps (OFFSET, SHIFT and RETURN)
    PASS = "pass"  # noqa: S105  # steer around the object: Tau Balancing if it can be evaluated
    STOP = "stop"  # zero speed


@dataclass(frozen=True)
class ObstacleState:
    """Memory of the obstacle manoeuvre.

    Attributes:
        phase: Current state.
        side: Side the offset goes to (meaningful in OFFSET and PASS).
        started_s: Stamp at which the current phase started, seconds.
        turned_rad: Commanded heading change since the offset started, radians, signed
            (positive = left).
        lateral_m: Dead-reckoned displacement since the offset started, perpendicular to the
            heading the offset started from, metres, signed (positive = left).
        attempts: Offsets started for the current obstacle, >= 0.
        c_offset_s: SINGLE_WALL offset set-point, seconds; NaN when not used.
    """

    phase: ObstaclePhase = ObstaclePhase.IDLE
    side: Side = Side.LEFT
    started_s: float = 0.0
    turned_rad: float = 0.0
    lateral_m: float = 0.0
    attempts: int = 0
    c_offset_s: float = math.nan

    def __post_init__(self) -> None:
        for name in ("started_s", "turned_rad", "lateral_m"):
            if not math.isfinite(getattr(self, name)):
                msg = f"ObstacleState.{name}: expected a finite number, got {getattr(self, name)}"
                raise InputError(msg)
        if self.attempts < 0:
            msg = f"ObstacleState.attempts: expected >= 0, got {self.attempts}"
            raise InputError(msg)


@dataclass(frozen=True)
class ObstacleDecision:
    """Result of one step of the machine.

    Attributes:
        state: The new state.
        action: What to command.
        yaw_rate_radps: For OFFSET, the yaw rate (positive = left); 0 otherwise.
        hold_s: How long the controller should hold the command, seconds, 0 = its usual act
            phase: for a held FIXED_YAW_RATE offset, the time to complete the heading change
            (capped by the offset timeout); in SHIFT, the straight driving still needed beyond
            the straight that follows anyway; in RETURN, the time to turn back.
    """

    state: ObstacleState
    action: ObstacleAction
    yaw_rate_radps: float = 0.0
    hold_s: float = 0.0


def arc_lateral_m(
    *, speed_mps: float, yaw_rate_radps: float, heading_rad: float, duration_s: float
) -> float:
    """Lateral displacement of a unicycle holding one command, metres, positive = left.

    Displacement perpendicular to the reference heading (heading 0) of a robot that starts at
    ``heading_rad`` and holds ``speed_mps`` and ``yaw_rate_radps`` for ``duration_s``: the
    integral of ``v sin(psi0 + w t)`` over the interval, ``(v / w) (cos psi0 - cos psi1)``,
    and ``v T sin psi0`` for a straight command.
    """
    v, w, psi0, t = speed_mps, yaw_rate_radps, heading_rad, duration_s
    if abs(w * t) < 1.0e-9:
        return v * t * math.sin(psi0 + 0.5 * w * t)
    return (v / w) * (math.cos(psi0) - math.cos(psi0 + w * t))


def _side_room_s(taus: RoiTaus, side: Side) -> float | None:
    names = ("far_left", "left") if side is Side.LEFT else ("far_right", "right")
    values = [getattr(taus, n) for n in names if not math.isnan(getattr(taus, n))]
    return sum(values) / len(values) if values else None


def roomier_side(taus: RoiTaus, *, default: Side) -> Side:
    """The side whose valid far and inner taus are larger on average (the wider view).

    What the recovery turns towards: unlike :func:`choose_free_side` it does not look past an
    object first, it asks where the walls are farther. ``default`` when a side has no valid
    region or the means are equal.
    """
    left = _side_room_s(taus, Side.LEFT)
    right = _side_room_s(taus, Side.RIGHT)
    if left is None or right is None or left == right:
        return default
    return Side.LEFT if left > right else Side.RIGHT


def choose_free_side(taus: RoiTaus, *, default: Side) -> Side:
    """The side with more room beside the object ahead.

    The inner pair first: the inner regions flank the centre, so they see past the object on
    the side where it leaves more room (with the object 0.35 m right of the centre line and
    3 m ahead, the far regions still see the walls at equal taus, the inner ones 2.53 s vs
    2.45 s). Without a complete, unequal inner pair, the larger mean of each side's valid far
    and inner taus; ``default`` when a side has no valid region or the means are equal.
    """
    if not (math.isnan(taus.left) or math.isnan(taus.right)) and taus.left != taus.right:
        return Side.LEFT if taus.left > taus.right else Side.RIGHT
    return roomier_side(taus, default=default)


def _is_emergency(scene: Scene, taus: RoiTaus, config: ObstacleConfig) -> bool:
    return (
        scene is Scene.OBSTACLE
        and not math.isnan(taus.centre)
        and taus.centre <= config.emergency_centre_tau_s
    )


def _start_offset(
    taus: RoiTaus, *, stamp_s: float, attempts: int, side: Side | None, config: ObstacleConfig
) -> ObstacleState:
    chosen = choose_free_side(taus, default=config.default_side) if side is None else side
    c_offset_s = math.nan
    if config.offset is ObstacleOffset.SINGLE_WALL:
        # Keep the wall on the other side at a larger tau than now: that moves us off-centre.
        region = single_wall_region(taus, chosen.other)
        if region is not None:
            c_offset_s = float(getattr(taus, region)) + config.offset_tau_delta_s
    return ObstacleState(
        phase=ObstaclePhase.OFFSET,
        side=chosen,
        started_s=stamp_s,
        turned_rad=0.0,
        attempts=attempts,
        c_offset_s=c_offset_s,
    )


def _offset_yaw_rate(state: ObstacleState, taus: RoiTaus, config: ObstacleConfig) -> float:
    rate = config.offset_yaw_rate_radps
    reference = state.side.other
    if (
        config.offset is ObstacleOffset.SINGLE_WALL
        and not math.isnan(state.c_offset_s)
        and single_wall_region(taus, reference) is not None
    ):
        u = single_wall(taus, side=reference, k=config.k_offset, c_s=state.c_offset_s)
        # Only ever towards the chosen side: the offset must not swing back into the object.
        towards = max(0.0, state.side.sign * saturate_yaw_rate(u, max_radps=rate))
        return state.side.sign * towards
    return state.side.sign * rate


def _offset_decision(
    state: ObstacleState, taus: RoiTaus, stamp_s: float, config: ObstacleConfig
) -> ObstacleDecision:
    yaw = _offset_yaw_rate(state, taus, config)
    hold_s = 0.0
    if config.hold_offset and config.offset is ObstacleOffset.FIXED_YAW_RATE and yaw != 0.0:
        remaining_rad = config.offset_heading_rad - state.side.sign * state.turned_rad
        timeout_s = config.offset_timeout_s - (stamp_s - state.started_s)
        hold_s = max(0.0, min(remaining_rad / abs(yaw), timeout_s))
    return ObstacleDecision(state, ObstacleAction.OFFSET, yaw, hold_s)


def _stop(state: ObstacleState, stamp_s: float) -> ObstacleDecision:
    stopped = ObstacleState(phase=ObstaclePhase.STOPPED, side=state.side, started_s=stamp_s)
    return ObstacleDecision(stopped, ObstacleAction.STOP)


@dataclass(frozen=True)
class _Motion:
    """What the controller did and will do between perceive steps (dead reckoning, timing)."""

    speed_mps: float
    straight_s: float


def _step_idle(
    state: ObstacleState, scene: Scene, taus: RoiTaus, stamp_s: float, config: ObstacleConfig
) -> ObstacleDecision:
    if scene is not Scene.OBSTACLE:
        return ObstacleDecision(state, ObstacleAction.NONE)
    if _is_emergency(scene, taus, config):
        return _stop(state, stamp_s)
    if not config.enabled:
        return ObstacleDecision(state, ObstacleAction.PASS)
    new = _start_offset(taus, stamp_s=stamp_s, attempts=1, side=None, config=config)
    return _offset_decision(new, taus, stamp_s, config)


def _start_pass(state: ObstacleState, stamp_s: float) -> ObstacleDecision:
    passing = ObstacleState(
        phase=ObstaclePhase.PASS, side=state.side, started_s=stamp_s, attempts=state.attempts
    )
    return ObstacleDecision(passing, ObstacleAction.PASS)


def _return_decision(
    state: ObstacleState, stamp_s: float, config: ObstacleConfig
) -> ObstacleDecision:
    back_rad = state.side.sign * state.turned_rad
    if back_rad <= _ANGLE_EPS_RAD:
        return _start_pass(state, stamp_s)
    rate = config.offset_yaw_rate_radps
    returning = replace(state, phase=ObstaclePhase.RETURN, started_s=stamp_s)
    yaw = -state.side.sign * rate
    return ObstacleDecision(returning, ObstacleAction.OFFSET, yaw, back_rad / rate)


def _shift_decision(
    state: ObstacleState, stamp_s: float, motion: _Motion, config: ObstacleConfig
) -> ObstacleDecision:
    """SHIFT (straight) while the lateral target is out of reach of the return turn; else RETURN."""
    heading_rad = state.side.sign * state.turned_rad  # towards the chosen side, > 0 here
    rate = config.offset_yaw_rate_radps
    v = motion.speed_mps
    # The return turn is an arc of radius v / w back through heading_rad: it adds
    # (v / w) (1 - cos heading) towards the side.
    after_return_m = state.side.sign * state.lateral_m + (v / rate) * (1.0 - math.cos(heading_rad))
    remaining_m = config.offset_lateral_m - after_return_m
    drift_mps = v * math.sin(heading_rad)
    if remaining_m > 0.0 and drift_mps > 0.0:
        straight_s = remaining_m / drift_mps
        # The straight the controller drives after any act phase (a sense phase) counts too;
        # turn back now when that alone would overshoot by more than stopping here undershoots.
        if straight_s > 0.5 * motion.straight_s:
            shifting = (
                state
                if state.phase is ObstaclePhase.SHIFT
                else replace(state, phase=ObstaclePhase.SHIFT, started_s=stamp_s)
            )
            hold_s = max(0.0, straight_s - motion.straight_s)
            return ObstacleDecision(shifting, ObstacleAction.OFFSET, 0.0, hold_s)
    return _return_decision(state, stamp_s, config)


def _step_offset(
    state: ObstacleState, taus: RoiTaus, stamp_s: float, motion: _Motion, config: ObstacleConfig
) -> ObstacleDecision:
    done = (
        state.side.sign * state.turned_rad >= config.offset_heading_rad - _ANGLE_EPS_RAD
        or stamp_s - state.started_s >= config.offset_timeout_s - _TIME_EPS_S
    )
    if not done:
        return _offset_decision(state, taus, stamp_s, config)
    if config.offset_lateral_m <= 0.0:
        return _start_pass(state, stamp_s)
    return _shift_decision(state, stamp_s, motion, config)


def _step_pass(
    state: ObstacleState, raw: Scene, taus: RoiTaus, stamp_s: float, config: ObstacleConfig
) -> ObstacleDecision:
    if raw is Scene.OBSTACLE:
        if _is_emergency(raw, taus, config) or state.attempts >= config.max_attempts:
            return _stop(state, stamp_s)
        # Choose the side again: after an offset the robot may face a wall, which then looks
        # like an obstacle; keeping the first side would steer straight into that wall.
        new = _start_offset(
            taus, stamp_s=stamp_s, attempts=state.attempts + 1, side=None, config=config
        )
        return _offset_decision(new, taus, stamp_s, config)
    if stamp_s - state.started_s >= config.pass_s - _TIME_EPS_S:
        return ObstacleDecision(ObstacleState(), ObstacleAction.NONE)
    return ObstacleDecision(state, ObstacleAction.PASS)


def step_obstacle(
    state: ObstacleState,
    *,
    scene: Scene,
    raw: Scene,
    taus: RoiTaus,
    stamp_s: float,
    turned_rad: float,
    config: ObstacleConfig,
    shifted_m: float = 0.0,
    speed_mps: float = 0.0,
    straight_s: float = 0.0,
) -> ObstacleDecision:
    """Advance the obstacle manoeuvre by one perceive step.

    Args:
        state: The state returned by the previous call (``ObstacleState()`` to start).
        scene: The mode after hysteresis (:func:`~taunav.control.scene.update_scene`); an
            OBSTACLE mode starts the manoeuvre.
        raw: This perceive step's unfiltered scene; an OBSTACLE during PASS means the object
            is still dead ahead.
        taus: Region taus of this perceive step, seconds.
        stamp_s: Stamp of this perceive step, seconds.
        turned_rad: Heading change commanded since the previous call, radians (yaw rate
            integrated over the stamps the controller held it).
        config: Manoeuvre parameters.
        shifted_m: Lateral displacement commanded since the previous call, perpendicular to
            the heading the offset started from (``state.turned_rad`` = 0), metres, positive =
            left (:func:`arc_lateral_m` summed over the held commands).
        speed_mps: Forward speed the controller commands, m/s, >= 0 (plans SHIFT; at 0 the
            manoeuvre turns back at once).
        straight_s: Straight driving that follows any act phase before the next perceive
            step, seconds (the sense phase, ``spa.alpha_s``; 0 in continuous mode).

    Returns:
        The new state and what to command.
    """
    if state.phase is ObstaclePhase.STOPPED:
        return ObstacleDecision(state, ObstacleAction.STOP)
    if state.phase is ObstaclePhase.IDLE:
        return _step_idle(state, scene, taus, stamp_s, config)
    if state.phase is ObstaclePhase.PASS:
        return _step_pass(state, raw, taus, stamp_s, config)
    if _is_emergency(raw, taus, config):
        return _stop(state, stamp_s)
    motion = _Motion(speed_mps=max(0.0, float(speed_mps)), straight_s=max(0.0, float(straight_s)))
    return _step_manoeuvre(
        state, taus=taus, stamp_s=stamp_s, turned_rad=turned_rad, shifted_m=shifted_m,
        motion=motion, config=config,
    )  # fmt: skip


def _step_manoeuvre(
    state: ObstacleState,
    *,
    taus: RoiTaus,
    stamp_s: float,
    turned_rad: float,
    shifted_m: float,
    motion: _Motion,
    config: ObstacleConfig,
) -> ObstacleDecision:
    """OFFSET, SHIFT and RETURN: dead-reckon the held commands, then decide."""
    moved = replace(
        state,
        turned_rad=state.turned_rad + float(turned_rad),
        lateral_m=state.lateral_m + float(shifted_m),
    )
    if state.phase is ObstaclePhase.OFFSET:
        return _step_offset(moved, taus, stamp_s, motion, config)
    if state.phase is ObstaclePhase.SHIFT:
        return _shift_decision(moved, stamp_s, motion, config)
    # RETURN: back once the heading has come back (within a hold's rounding); else keep turning.
    return _return_decision(moved, stamp_s, config)

"""Configuration of the controller: one tree of frozen, validated dataclasses.

``ControllerConfig(spa, laws, scene, safety, obstacle, recovery, movers)``; every leaf is a
float, int, bool or Enum with its unit in its name, so the generic YAML / ``--set key=value`` layer
(:mod:`taunav.config`) can address it as ``spa.alpha_s``, ``laws.kf``, ... Each section is a
:func:`~taunav.config.section.config_section`: ranges on the fields, a
:class:`~taunav.errors.ConfigError` naming the field, the expected range and the value it got.
"""

from __future__ import annotations

import math
from dataclasses import field, replace
from enum import Enum
from typing import Annotated, Final

from pydantic import Field

from taunav.config.section import NumberWords, config_section
from taunav.errors import ConfigError
from taunav.types import Side

__all__ = [
    "NO_INNER_TEST",
    "ControllerConfig",
    "LawsConfig",
    "MoversConfig",
    "ObstacleConfig",
    "ObstacleOffset",
    "RecoveryConfig",
    "SafetyConfig",
    "SceneConfig",
    "SingleWallSetpoint",
    "SpaConfig",
    "at_camera",
    "at_speed",
]

#: How the controller's messages say it: ``SpaConfig.alpha_s: expected a value in (0, 60]``.
_WORDS: Final = NumberWords("a number", "a finite number", "a value")


class SingleWallSetpoint(Enum):
    """How the Single Wall set-point c is chosen (thesis 7.3)."""

    FIXED = "fixed"  # c fixed a priori (the thesis's choice for the real robot)
    TAU_AT_SWITCH = "tau_at_switch"  # c = tau(t0) when the Single Wall law takes over


class ObstacleOffset(Enum):
    """How the obstacle manoeuvre makes its lateral offset (thesis 8.4, fig. 8.16)."""

    FIXED_YAW_RATE = "fixed_yaw_rate"  # turn at a fixed rate towards the free side
    SINGLE_WALL = "single_wall"  # Single Wall on the other side with a larger set-point


def _check_order(obj: object, small: str, large: str) -> None:
    a, b = getattr(obj, small), getattr(obj, large)
    if a > b:
        owner = type(obj).__name__
        msg = f"{owner}.{small}: expected <= {large} ({b:g}), got {a:g}"
        raise ConfigError(msg)


@config_section(words=_WORDS)
class SpaConfig:
    """Sense-Perceive-Act cycle (thesis 3.2, Algorithm 1)."""

    alpha_s: Annotated[float, Field(gt=0.0, le=60.0)] = 0.4
    """Sense phase length alpha, seconds (thesis 3.2.1: 0.4 s; alpha/beta ~ 1.5 worked best).
    The robot drives straight while taus are pooled."""
    beta_s: Annotated[float, Field(gt=0.0, le=60.0)] = 0.25
    """Act phase length beta, seconds (thesis: 0.25 s). The action chosen at the perceive step
    is held for this long."""
    enabled: bool = True
    """True = Sense-Perceive-Act; False = continuous mode (perceive every frame on a sliding window
    and act at once), for comparison."""
    settle_s: Annotated[float, Field(ge=0.0, le=60.0)] = 0.05
    """Seconds at the start of each sense phase whose flow is not pooled, < alpha_s:
    residual rotation after the act phase corrupts the first taus (5.2). A frame whose flow
    interval reaches back into the act phase is never pooled. Default 0.05 s: a robot limited to 25
    rad/s^2 (``robot.max_yaw_accel_radps2``) still turns for 0.04 s after a 1 rad/s act phase, and
    a frame exposed while it turns is blurred too. Its flow (100 px/s of rotation at the centre of
    the default camera after a 0.7 rad/s act phase) read as centre taus of 0.07-0.7 s; under image
    noise, with the far view's own flow within the noise, those were all the centre had, and bridge
    turned off its path at phantom obstacles. 0 = pool from the first field inside the sense phase,
    as before."""
    min_frames: Annotated[int, Field(ge=1, le=100_000)] = 1
    """Fewest pooled flow fields for a perceive step to trust its taus; fewer and every region
    counts as missing."""
    continuous_window_s: Annotated[float, Field(gt=0.0, le=60.0)] = 0.1
    """Continuous mode: length of the sliding window of flow fields pooled for each frame's
    perception, seconds."""

    def __post_init__(self) -> None:
        if self.settle_s >= self.alpha_s:
            msg = f"SpaConfig.settle_s: expected < alpha_s ({self.alpha_s:g}), got {self.settle_s}"
            raise ConfigError(msg)


@config_section(words=_WORDS)
class LawsConfig:
    """Gains, set-points and saturation of the motion primitives (thesis ch. 6, 7, 8).

    Gains are rad/s of yaw rate per second of tau difference, applied at the commanded speed.
    Defaults follow the reference implementation (THESIS-GUIDE), which ran at 1 m/s: Tau
    Balancing 0.2 outer / 0.1 inner, turn 1.3 outer / 1.0 inner, Single Wall gain 1 with c = 1,
    yaw rate saturated at 1 rad/s. At speed v a tau is distance / v, so a law
    ``u = k (tau_a - tau_b)`` turns with path curvature ``(k / v^2) (d_a - d_b)``: the same k
    is 4x stiffer per metre at 0.5 m/s than at 1 m/s. Scale by ``(v / v_ref)^2`` to keep a
    tuned path shape when changing speed.

    The thesis's gain conditions are for v = 1 and unit-normalised geometry (walls at x = +-R,
    features at image coordinate +-1, ``f = tan(phi)``); redone at speed v, read k as k / v^2 and
    c as c v (metres):

    - eq. 6.1, ``u = k (tau_l - tau_r)``: linearisation ``[[0, -1], [2fk, -2f^2 k (1+R)]]``,
      real (non-oscillating) eigenvalues iff ``k > 2 / (f^3 (1+R)^2)`` (printed with "B").
    - eq. 6.4: the linearisation is ``[[0, -1], [2 S1, -2 (1+R) S2]]`` with
      ``S1 = f_f k_f + f_m k_m``, ``S2 = f_f^2 k_f + f_m^2 k_m``. Its eigenvalues are
      ``-(1+R) S2 +- sqrt((1+R)^2 S2^2 - 2 S1)``, so they are real iff
      ``(1+R)^2 S2^2 > 2 S1``. The printed condition ``(f_f^3 k_f + f_m^3 k_m) > 2/(1+R)^2``
      does not follow from the matrix (S1 S3 >= S2^2, equal only if f_f = f_m): it promises
      no oscillation too early. Example: f_f = 0.7, f_m = 1.7, R = 1 and the defaults
      (k_f = 0.2, k_m = 0.1) meet the printed condition (2.24 > 2) but not the true one
      (0.60 < 0.62): mildly oscillatory.
    - ch. 7, eqs. 7.3 / 7.6: linearisation ``[[0, -1], [fk, -kfc]]``, eigenvalues eq. 7.5,
      real iff ``k > 4 / (f c^2)`` (printed once with "t" for "f"). The reference's k = 1,
      c = 1 with f ~ 0.7 is below 4 / 0.7 = 5.7: oscillatory, as its Single Wall runs were.
    """

    kf: Annotated[float, Field(ge=0.0, le=100.0)] = 0.2
    """Tau Balancing gain of the outer pair (far_left - far_right), eq. 6.4."""
    km: Annotated[float, Field(ge=0.0, le=100.0)] = 0.1
    """Tau Balancing gain of the inner pair (left - right), eq. 6.4."""
    kf_turn: Annotated[float, Field(ge=0.0, le=100.0)] = 1.3
    """Turn gain k'f of the outer pair, ch. 8.2 (k'f > kf balances faster)."""
    km_turn: Annotated[float, Field(ge=0.0, le=100.0)] = 1.0
    """Turn gain of the inner pair, used only when the outer pair is missing."""
    k_single_wall: Annotated[float, Field(ge=0.0, le=100.0)] = 0.5
    """Single Wall gain k of eqs. 7.3 / 7.6. Tuned in the simulator with ``c_single_wall_s``:
    k = 0.5 with c = 2.0 s succeeded in 10 of 10 episodes of single-wall and lab-single-wall (seeds
    0-4, 376x240) with a minimum clearance of 0.51 m, where k = 1.0 with c = 1.5 s succeeded in 7
    of 10 and touched the wall: with the SPA delay a high gain turns one noisy far tau into a swing
    into the wall, so the linear no-oscillation bound below is optimistic here."""
    c_single_wall_s: Annotated[float, Field(gt=0.0, le=1000.0)] = 2.0
    """Single Wall set-point c, seconds, when ``c_mode`` is FIXED. The default 2.0 s is about
    1.35 m from the wall through the far region of the default 122 degree camera at 0.5 m/s (tau ~
    0.74 d / v)."""
    c_mode: Annotated[SingleWallSetpoint, Field(strict=False)] = SingleWallSetpoint.FIXED
    """FIXED (c = c_single_wall_s, the thesis's choice) or TAU_AT_SWITCH (c = tau(t0) when the
    Single Wall law takes over, thesis 7.3)."""
    c_min_s: Annotated[float, Field(gt=0.0, le=1000.0)] = 0.3
    """Lower clamp of a TAU_AT_SWITCH set-point, seconds."""
    c_max_s: Annotated[float, Field(gt=0.0, le=1000.0)] = 20.0
    """Upper clamp of a TAU_AT_SWITCH set-point, seconds, >= c_min_s."""
    yaw_rate_max_radps: Annotated[float, Field(gt=0.0, le=100.0)] = 1.0
    """Yaw rate saturation, rad/s (reference: 1 rad/s)."""
    speed_max_mps: Annotated[float, Field(ge=0.0, le=10.0)] = 2.0
    """Forward speed saturation, m/s (Jackal: 2 m/s)."""
    reference_speed_mps: Annotated[float, Field(ge=0.0, le=10.0)] = 0.5
    """Speed the gains, the yaw-rate saturation and the set-point are given for, m/s; 0 = use
    them as given at any speed. At a commanded speed v, :func:`at_speed` multiplies kf, km,
    kf_turn, km_turn, k_single_wall, yaw_rate_max_radps (and the obstacle offset's rate and gain)
    by ``v / v_ref`` and divides c_single_wall_s and the scene's imbalance thresholds by it. Why
    linear in v: a tau difference is a distance difference over v, so ``u = k (tau_a - tau_b)``
    turns ``k / v`` per metre of imbalance; with alpha and beta fixed in seconds, the heading
    correction each Sense-Perceive-Act cycle makes for a given heading error is then the same at
    every speed, and so are the turning radius at saturation (0.5 m) and the Single Wall distance.
    Without it the default gains limit-cycled at 0.3 m/s (saturated +-1 rad/s on alternate cycles)
    and turned too late at 1 m/s."""

    reference_hfov_deg: Annotated[float, Field(ge=0.0, lt=180.0)] = 122.0
    """Horizontal field of view the gains and the side-tau thresholds are given for, degrees
    (the MYNT S1030's, thesis table 9.1); 0 = use them as given with any camera. A side region
    sees a wall at d metres beside the path at tau = d / (v tan(theta)), and with the region a
    fixed share of the image tan(theta) scales with tan(hfov / 2): a 64 degree camera reads 2.9
    times the taus of the 122 degree one for the same wall, so the same gains are 2.9 times as
    strong (the corridor law limit-cycled at +-1 rad/s). :func:`at_camera` scales kf, km,
    kf_turn, km_turn, k_single_wall and the obstacle offset's gain by
    ``tan(hfov / 2) / tan(reference_hfov_deg / 2)``, and divides the Single Wall set-point,
    the side-imbalance thresholds and the obstacle offset's set-point change by it."""

    def __post_init__(self) -> None:
        _check_order(self, "c_min_s", "c_max_s")


@config_section(words=_WORDS)
class SceneConfig:
    """Scene classification from region taus (thesis ch. 8) and its hysteresis.

    A scene is what the five taus look like: corridor (both sides, centre missing or large),
    turn (small centre tau and a side imbalance), single wall (one side without valid regions),
    obstacle (small centre tau with balanced sides), lost (no side region valid). The imbalance
    is ``tau_far_left - tau_far_right`` (outer pair) or, without it, ``tau_left - tau_right``.
    The two imbalance thresholds hold at ``laws.reference_speed_mps`` and scale with the
    commanded speed (:func:`at_speed`); the centre thresholds are times, kept at any speed.
    """

    turn_centre_tau_s: Annotated[float, Field(gt=0.0, le=1000.0)] = 6.0
    """Centre tau at or below which a turn can be declared, seconds. The reference's 3 s ("of
    the order of some seconds", ch. 8.2) at its 1 m/s is 3 m of corridor left; at taunav's
    0.5 m/s that is 6 s. Measured (docs/scenes.md): the centre tau is an unbiased time to the
    wall ahead, and at 3 s no geometric turn of the ideal runs was classified as one (macro
    recall 0.61; 0.90 at 6 s), and under a covered half image the turn came too late to make."""
    turn_imbalance_s: Annotated[float, Field(ge=0.0, le=1000.0)] = 1.0
    """Smallest |imbalance| that makes a small centre tau a turn, seconds, >=
    obstacle_balance_s."""
    obstacle_centre_tau_s: Annotated[float, Field(gt=0.0, le=1000.0)] = 3.5
    """Centre tau at or below which balanced sides mean an obstacle ahead, seconds. The
    reference used 2 s at 1 m/s; at 0.5 m/s that is 1 m, too late to swerve round a 0.5 m object
    with 1 rad/s, hence 3.5 s (1.75 m) here. It may exceed turn_centre_tau_s: an obstacle needs
    balanced sides, a turn not."""
    obstacle_balance_s: Annotated[float, Field(ge=0.0, le=1000.0)] = 0.5
    """|imbalance| below which the sides count as balanced, seconds (reference: 0.5 s)."""
    obstacle_inner_ratio: Annotated[float, Field(gt=0.0, le=1.0e6)] = 0.85
    """An obstacle must look nearer than the view beside it: centre tau at most this fraction of
    the smaller valid inner tau. A wall across the view (the end of a bend seen before its
    opening) has inner taus about equal to or below the centre's, an object with room beside it
    larger ones: at 0.85 the 0.6 m box of central-obstacle is found (ratio about 0.8 at 1.4 m) and
    the end wall is not. An object wide enough to fill the inner regions too (0.9 m in a 3 m
    corridor) is missed; accepting a balanced inner pair instead found it but also took the noisy
    centre of a 2 m corridor at 1 m/s for an obstacle, and the S-curve then hit the wall. Not
    applied without a valid inner region; >= 1000 switches the test off."""
    urgent_centre_tau_s: Annotated[float, Field(ge=0.0, le=1000.0)] = 1.0
    """A turn or obstacle with a centre tau at or below this is adopted at once, skipping the
    hysteresis, seconds."""
    confirm_count: Annotated[int, Field(ge=1, le=1000)] = 2
    """Consecutive perceive steps a new scene must be seen before the mode switches to it (1 = no
    hysteresis). A switch is immediate when the current mode's law cannot be evaluated
    on the new taus (its regions are missing) and when leaving ``lost``."""
    obstacle_confirm_count: Annotated[int, Field(ge=1, le=1000)] = 1
    """The same for switching to ``obstacle``. Lower than confirm_count by default: a
    late obstacle is worse than a needless swerve."""

    opening_memory_s: Annotated[float, Field(ge=0.0, le=1000.0)] = 8.0
    """How long a side seen to open is remembered, seconds of frame stamps at
    ``laws.reference_speed_mps`` (4 m at 0.5 m/s; it scales with the speed like the imbalance
    thresholds, so it is a distance); 0 = no memory. A wall across the whole view turns
    towards the side that opened within this time (rule 6 of ``classify_scene``;
    docs/control.md, "Corners seen as a wall"): a bend sharper than the camera's view shows
    no opening at its corner, only the wall beyond it. Measured on the hard-geometry sweep
    (2.2 m bends at 105 and 120 degrees, 90 degree camera): 0 of 24 without, 24 of 24 with."""
    opening_jump_s: Annotated[float, Field(gt=0.0, le=1000.0)] = 2.0
    """Rise of a side's far-region tau over its smallest value in the last three perceive
    steps (or the far region lost) that counts as the side opening, seconds; scales with the
    speed as the imbalance thresholds do, but not with the camera: the jump is from the wall
    beside the robot to what lies beyond its end."""
    corner_centre_tau_s: Annotated[float, Field(gt=0.0, le=1000.0)] = 4.0
    """Centre tau at or below which a wall across the view turns towards a remembered
    opening, seconds (2 m at 0.5 m/s). The turn is made in place (``corner_turn_rad`` per act
    phase): turning while driving, at the saturated 0.5 m radius, cut the inner corner when
    started early and met the wall beyond it when started late."""
    corner_turn_rad: Annotated[float, Field(gt=0.0, le=math.pi)] = 0.785
    """How far one corner turn turns in place, radians, in one act phase lengthened to it at
    the saturated yaw rate (45 degrees at 1 rad/s: 0.79 s). The next sense phase looks along
    the new heading; if the wall is still across it, the next perceive step turns again."""
    wall_across_ratio: Annotated[float, Field(gt=1.0, le=1000.0)] = 1.6
    """A view is a wall across the path when every valid side region's tau is within this
    factor of the centre's, either way (a facing surface has one tau everywhere; a bend's
    outer wall seen obliquely read 1.3 x the centre in the 120 degree bend)."""

    def __post_init__(self) -> None:
        _check_order(self, "obstacle_balance_s", "turn_imbalance_s")


@config_section(words=_WORDS)
class SafetyConfig:
    """When the controller stops the robot, and how it treats its clock."""

    lost_timeout_s: Annotated[float, Field(gt=0.0, le=3600.0)] = 1.5
    """Seconds since the last perceive step that saw a usable scene (not ``lost``) after which,
    once a later perceive step has failed (or, in continuous mode, a frame came without flow), the
    command is zero speed and the recovery takes over (``recovery.*``). Perception that keeps
    succeeding never stops the robot, however long a cycle is."""
    clock_reset_s: Annotated[float, Field(gt=0.0, le=3600.0)] = 1.0
    """A stamp this many seconds or more before the previous one is a clock restart (replay loop,
    simulator reset): the controller resets and starts over. Smaller backward steps and repeated
    stamps are ignored. Seconds."""


@config_section(words=_WORDS)
class ObstacleConfig:
    """Obstacle-ahead manoeuvre (thesis 8.4 future work; the combination of fig. 8.16).

    States: idle -> offset (turn away towards the freer side until ``offset_heading_rad``
    of commanded heading change, or ``offset_timeout_s``) -> shift (straight until the
    lateral displacement, with what the return turn adds, reaches ``offset_lateral_m``) ->
    return (turn back to the heading of the detection) -> pass (the normal laws, Tau
    Balancing first, steer around the object now seen in a side region, for ``pass_s``) ->
    idle. Heading and lateral displacement are dead-reckoned from the held commands.
    An obstacle seen again during pass restarts the offset, up to ``max_attempts``;
    beyond that, or with a centre tau at or below ``emergency_centre_tau_s``, it stops.
    """

    enabled: bool = True
    """False = no manoeuvre: an obstacle scene is handled by Tau Balancing alone (the thesis's
    behaviour), still stopping below the emergency tau."""
    offset: Annotated[ObstacleOffset, Field(strict=False)] = ObstacleOffset.FIXED_YAW_RATE
    """FIXED_YAW_RATE or SINGLE_WALL (Single Wall on the side away from the chosen one, with
    set-point tau(t0) + offset_tau_delta_s, so the robot moves off-centre)."""
    offset_yaw_rate_radps: Annotated[float, Field(gt=0.0, le=100.0)] = 1.0
    """Yaw rate of the offset, rad/s (also the SINGLE_WALL offset's saturation)."""
    offset_heading_rad: Annotated[float, Field(gt=0.0, le=2.0 * math.pi)] = 0.8
    """Commanded heading change that ends the offset, radians."""
    hold_offset: bool = True
    """Sense-Perceive-Act: hold a FIXED_YAW_RATE offset through one act phase long enough to
    complete the heading change (as the reference tripled its act phase), instead of interleaving
    sense phases; the offset is open-loop anyway."""
    offset_timeout_s: Annotated[float, Field(gt=0.0, le=600.0)] = 2.0
    """Longest offset, seconds."""
    offset_lateral_m: Annotated[float, Field(ge=0.0, le=100.0)] = 0.75
    """Lateral displacement the S-curve (offset, shift, return) aims for, metres: half the
    object's width, half the robot's, and a margin. 0 = no shift and no return: pass right after
    the offset, at the offset heading."""
    offset_tau_delta_s: Annotated[float, Field(gt=0.0, le=1000.0)] = 1.0
    """SINGLE_WALL offset: set-point increase over tau(t0), seconds."""
    k_offset: Annotated[float, Field(ge=0.0, le=100.0)] = 1.0
    """SINGLE_WALL offset gain, rad/s per s."""
    pass_s: Annotated[float, Field(ge=0.0, le=600.0)] = 2.0
    """Length of the pass state, seconds."""
    max_attempts: Annotated[int, Field(ge=1, le=100)] = 2
    """Offsets tried for one obstacle before stopping."""
    emergency_centre_tau_s: Annotated[float, Field(ge=0.0, le=1000.0)] = 0.6
    """Obstacle with a centre tau at or below this: stop, and the recovery takes over
    (``recovery.*``; latched until reset when it is off); the robot never creeps towards a surface
    this close, seconds."""
    default_side: Annotated[Side, Field(strict=False)] = Side.LEFT
    """Side to offset to when the side taus do not tell which has more room."""


@config_section(words=_WORDS)
class RecoveryConfig:
    """Leaving a stop, telling noise from an object ahead, and declaring the way blocked.

    A robot that stands still sees no flow, so a stop must never be final
    (:mod:`taunav.control.recovery` has the state machine and its worst-case time, docs/control.md
    the whole story): after ``wait_s`` the robot creeps forward sensing, backs off and turns
    in place, at most ``max_attempts`` times, then declares the way blocked. Every distance is
    dead-reckoned from the commands held.

    The centre region's tau must also pass a plausibility test before it counts as something
    close ahead (an obstacle scene, its emergency stop, a stop ahead): a real surface
    approached at a known speed comes nearer by the distance driven, perceive step after
    perceive step, while taus of features found in sensor noise (a uniform far view) jump at
    random (:mod:`taunav.control.centre`).
    """

    enabled: bool = True
    """False = the old behaviour: a stop holds until reset (perception lost) or for good (obstacle
    stopped), the robot waits for the time limit."""
    wait_s: Annotated[float, Field(ge=0.0, le=600.0)] = 0.5
    """Standing still after a stop before recovering, seconds."""
    creep_speed_mps: Annotated[float, Field(gt=0.0, le=0.5)] = 0.12
    """Forward speed while creeping and reverse speed while backing off, m/s. Slow
    enough that a sense window (``spa.alpha_s``) moves the robot a few centimetres; taus sensed at
    this speed are scaled to the cruising speed before any threshold applies."""
    creep_m: Annotated[float, Field(ge=0.0, le=10.0)] = 0.3
    """Longest forward creep per attempt, metres (0 = never creep)."""
    back_off_m: Annotated[float, Field(ge=0.0, le=1.0)] = 0.3
    """Reverse distance per attempt, metres: there is no rear camera, so the robot
    reverses blind, never farther than this."""
    turn_rad: Annotated[float, Field(gt=0.0, le=math.pi)] = 0.785
    """Turn in place per attempt, radians, towards the side that last looked freer
    (else the side of the previous turn), never beyond a right angle from the heading of the first
    stop: 0.785 (45 degrees) looks ahead, half left and left (or right)."""
    turn_rate_radps: Annotated[float, Field(gt=0.0, le=10.0)] = 0.5
    """Yaw rate of the turn in place, rad/s."""
    max_attempts: Annotated[int, Field(ge=1, le=100)] = 3
    """Recoveries (wait, creep, back off, turn) tried before the controller declares the way
    blocked. Attempts count from the first stop until the robot has got
    ``progress_m`` past it."""
    progress_m: Annotated[float, Field(gt=0.0, le=100.0)] = 1.0
    """Displacement past the place of the first stop, along the heading the robot had there
    (dead-reckoned), that proves a recovery worked: the attempt count starts again from zero,
    metres. Driving back the way it came never counts."""
    stop_centre_tau_s: Annotated[float, Field(ge=0.0, le=1000.0)] = 1.6
    """A surface across the path at or below this tau (scaled to the cruising speed) outside an
    obstacle offset stops the robot (a dead end): a centre tau confirmed by one more reading than
    ``confirm_count``, or both inner taus when each is at most 1.25 times the far one beside it (a
    frontal wall reads about one tau everywhere), seconds (0 = no stop ahead). A creep that
    sees such a surface backs off. The default 1.6 s is 0.8 m at 0.5 m/s from the middle of the
    sense phase: the front (0.26 m ahead of the camera) stays about 0.2 m clear after one more
    Sense-Perceive-Act cycle of 0.33 m. (The robot never creeps when a surface was within
    ``obstacle.emergency_centre_tau_s`` at the stop.)"""
    clear_centre_tau_s: Annotated[float, Field(ge=0.0, le=1000.0)] = 3.5
    """A creep hands back to the normal cycle only when no confirmed centre tau (scaled to the
    cruising speed) is at or below this, seconds, >= stop_centre_tau_s: at 3.5 s (1.75 m at 0.5
    m/s), as far as the obstacle scene looks, the normal cycle has room to act."""
    confirm_count: Annotated[int, Field(ge=1, le=100)] = 2
    """Centre readings (the latest and the ``track_memory`` before it) that must agree with the
    distance driven for the centre to count as a surface close ahead (1 = every
    reading counts: no plausibility test)."""
    track_memory: Annotated[int, Field(ge=1, le=10)] = 2
    """Readings before the latest that the test compares it with (2: one
    reading pulled off by noise does not hide a real surface)."""
    track_tolerance_s: Annotated[float, Field(ge=0.0, le=100.0)] = 0.3
    """Absolute tolerance of the consistency test, seconds of tau at the speed held while sensing
    (0.15 m at 0.5 m/s, 0.036 m while creeping)."""
    track_tolerance_fraction: Annotated[float, Field(ge=0.0, le=10.0)] = 0.25
    """Relative tolerance of the consistency test, a fraction of the predicted distance (far
    readings are noisier)."""

    def __post_init__(self) -> None:
        _check_order(self, "stop_centre_tau_s", "clear_centre_tau_s")


@config_section(words=_WORDS)
class MoversConfig:
    """Yielding to an object that moves into the path (docs/control.md, "Moving objects").

    The cue is the tau stage's count of features whose flow points towards the principal point
    (``tau.approach_min_pxps``, ``tau.approach_fraction``): no static surface does that while
    the camera drives straight, so in a static world the cue is silent and this section changes
    nothing. Only the path regions count (``left``, ``centre``, ``right``; of the eight-column
    layout ``left`` to ``right``), only frames the sense phase pools (straight, settled), and
    only in Sense-Perceive-Act mode (continuous mode turns while it senses).
    """

    enabled: bool = False
    """True = wait for an object moving into the path. Off by default: the cue assumes straight
    sense phases, and a recording whose robot turns while the controller senses (open loop,
    tests/ros/same_commands.py) reads the rotation as an object coming."""
    min_features: Annotated[int, Field(ge=1, le=100_000)] = 40
    """Approaching features in the path regions, summed over the frames of one sense phase, at
    which the robot stops and waits (the YIELD mode: zero command, no safety stop, no recovery).
    """
    rest_min_features: Annotated[int, Field(ge=1, le=100_000)] = 2
    """While waiting at rest (the static world then has no flow), a frame with at least this many
    approaching features in the path regions shows the object still coming (2: single features
    at the edges of an object moving away, dragged by the occlusion, do not hold the wait)."""
    clear_s: Annotated[float, Field(ge=0.0, le=600.0)] = 0.3
    """Frames without the object coming (fewer than ``rest_min_features``) for this long end the
    wait, seconds: the robot starts a fresh sense phase (one that sees the object coming again
    waits again)."""
    max_wait_s: Annotated[float, Field(gt=0.0, le=3600.0)] = 15.0
    """Longest wait, seconds: then the robot falls back to the normal cycle (the obstacle
    manoeuvre handles what is ahead) and ignores the cue for ``cooldown_s``."""
    cooldown_s: Annotated[float, Field(ge=0.0, le=3600.0)] = 5.0
    """After a wait that ran out, seconds during which the cue is ignored (no endless waiting
    for something that keeps moving in front of the robot)."""


@config_section(words=_WORDS)
class ControllerConfig:
    """Everything the Sense-Perceive-Act controller is tuned by."""

    spa: SpaConfig = field(default_factory=SpaConfig)
    """Sense-Perceive-Act timing and speed."""
    laws: LawsConfig = field(default_factory=LawsConfig)
    """Gains, set-points and saturation of the motion primitives."""
    scene: SceneConfig = field(default_factory=SceneConfig)
    """Scene classification thresholds and hysteresis."""
    safety: SafetyConfig = field(default_factory=SafetyConfig)
    """Stop conditions and clock handling."""
    obstacle: ObstacleConfig = field(default_factory=ObstacleConfig)
    """Obstacle-ahead manoeuvre."""
    recovery: RecoveryConfig = field(default_factory=RecoveryConfig)
    """Leaving a stop, phantom centre readings, declaring the way blocked."""
    movers: MoversConfig = field(default_factory=MoversConfig)
    """Yielding to an object that moves into the path."""
    camera_hfov_deg: Annotated[float | None, Field(gt=0.0, lt=180.0)] = None
    """Horizontal field of view of the camera whose taus the controller reads, degrees (what
    :func:`at_camera` scales for); None = ``laws.reference_hfov_deg``, the gains as given.
    ``RunConfig.controller()`` sets it from ``camera.hfov_deg``."""


#: ``scene.obstacle_inner_ratio`` at or above this switches the inner-region test off.
NO_INNER_TEST: Final = 1000.0


def at_camera(config: ControllerConfig) -> ControllerConfig:
    """The configuration in effect for the camera of ``config.camera_hfov_deg``.

    Gains on side-region taus scale by ``r = tan(hfov / 2) / tan(reference / 2)``, tau
    set-points and thresholds on side taus by ``1 / r`` (``laws.reference_hfov_deg``); the
    centre's thresholds are times to the surface ahead, the same with any camera, and so are
    the yaw-rate limits. Unchanged without a camera field of view, with the reference at 0, or
    at the reference itself.

    Args:
        config: Configuration with gains for ``laws.reference_hfov_deg``.

    Returns:
        A new configuration (``config`` itself when nothing scales).
    """
    hfov_deg, ref_deg = config.camera_hfov_deg, config.laws.reference_hfov_deg
    # A field of view computed from a focal length (CameraInfo) lands within rounding of the
    # reference; the gains stay bit for bit the ones given.
    if hfov_deg is None or ref_deg <= 0.0 or math.isclose(hfov_deg, ref_deg, rel_tol=1e-9):
        return config
    ratio = math.tan(math.radians(hfov_deg) / 2.0) / math.tan(math.radians(ref_deg) / 2.0)
    laws = config.laws
    scaled_laws = replace(
        laws,
        kf=min(100.0, laws.kf * ratio),
        km=min(100.0, laws.km * ratio),
        kf_turn=min(100.0, laws.kf_turn * ratio),
        km_turn=min(100.0, laws.km_turn * ratio),
        k_single_wall=min(100.0, laws.k_single_wall * ratio),
        c_single_wall_s=min(1000.0, laws.c_single_wall_s / ratio),
    )
    obstacle = replace(
        config.obstacle,
        k_offset=min(100.0, config.obstacle.k_offset * ratio),
        offset_tau_delta_s=min(1000.0, config.obstacle.offset_tau_delta_s / ratio),
    )
    # The obstacle's inner-region test compares the centre (a time to what is ahead) with the
    # inner taus (walls beside, read through the camera's scale).
    inner = config.scene.obstacle_inner_ratio
    scene = replace(
        config.scene,
        turn_imbalance_s=min(1000.0, config.scene.turn_imbalance_s / ratio),
        obstacle_balance_s=min(1000.0, config.scene.obstacle_balance_s / ratio),
        obstacle_inner_ratio=inner if inner >= NO_INNER_TEST else inner * ratio,
    )
    return replace(config, laws=scaled_laws, scene=scene, obstacle=obstacle)


def at_speed(config: ControllerConfig, speed_mps: float) -> ControllerConfig:
    """The configuration in effect at a commanded speed (``laws.reference_speed_mps``).

    Gains, yaw-rate saturations and the obstacle offset's rate scale by ``v / v_ref``; the
    fixed Single Wall set-point and the scene's side-imbalance thresholds
    (``turn_imbalance_s``, ``obstacle_balance_s``: tau differences, so distance differences
    over v) by ``v_ref / v``. Unchanged when the reference speed is 0, or at speed 0
    (nothing moves, so nothing is steered).

    Args:
        config: Configuration with gains for ``laws.reference_speed_mps``.
        speed_mps: Commanded forward speed, m/s, >= 0.

    Returns:
        A new configuration (``config`` itself when nothing scales).
    """
    v_ref = config.laws.reference_speed_mps
    if v_ref <= 0.0 or speed_mps <= 0.0 or speed_mps == v_ref:
        return config
    ratio = speed_mps / v_ref
    laws = config.laws
    scaled_laws = replace(
        laws,
        kf=laws.kf * ratio,
        km=laws.km * ratio,
        kf_turn=laws.kf_turn * ratio,
        km_turn=laws.km_turn * ratio,
        k_single_wall=laws.k_single_wall * ratio,
        c_single_wall_s=min(1000.0, laws.c_single_wall_s / ratio),
        yaw_rate_max_radps=laws.yaw_rate_max_radps * ratio,
    )
    obstacle = replace(
        config.obstacle,
        offset_yaw_rate_radps=config.obstacle.offset_yaw_rate_radps * ratio,
        k_offset=config.obstacle.k_offset * ratio,
    )
    # Side imbalances are distance differences over v: the same geometry at twice the speed
    # shows half the imbalance. The centre thresholds stay in seconds (reaction time).
    scene = replace(
        config.scene,
        turn_imbalance_s=min(1000.0, config.scene.turn_imbalance_s / ratio),
        obstacle_balance_s=min(1000.0, config.scene.obstacle_balance_s / ratio),
        opening_jump_s=min(1000.0, config.scene.opening_jump_s / ratio),
        opening_memory_s=min(1000.0, config.scene.opening_memory_s / ratio),
    )
    return replace(config, laws=scaled_laws, scene=scene, obstacle=obstacle)

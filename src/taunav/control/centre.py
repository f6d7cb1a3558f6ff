"""Is the centre tau a surface ahead, or noise? A track of consistent readings.

A surface ahead of a robot that drives at a known speed comes nearer by the distance driven:
read as a distance (tau times the speed held while sensing), the centre region's tau of
perceive step k is that of an earlier step less the distance the controller commanded in
between. Features found in sensor noise (a uniform far view: sky, a bare floor) are tracked as
random motion, and their taus jump from one perceive step to the next. :class:`CentreTrack`
keeps the last ``recovery.track_memory`` readings carried along by the distance driven, and
counts those that agree with the new one; the controller lets the centre count as something
close ahead (an obstacle scene, its emergency stop, a stop ahead) only when
``recovery.confirm_count`` readings agree (:func:`centre_confirmed`). Remembering more than the
last reading keeps a real surface confirmed through one reading that noise pulled off; a
thing that appears suddenly close ahead is confirmed one perceive step later.

Agree: ``|d_k - (d_j - s_jk)| <= max(track_tolerance_s * v_k, track_tolerance_fraction *
(d_j - s_jk))`` with ``d`` the readings in metres, ``s_jk`` the forward distance commanded
between readings j and k, and ``v_k`` the speed held while sensing reading k (the absolute
tolerance is a time, so it shrinks with the speed as the distances do); a prediction within
the tolerance of zero (the surface would have been reached) never agrees. A turn of more than
:data:`MAX_TRACK_TURN_RAD` between two perceive steps (the centre looks elsewhere) forgets the
earlier readings; a missing centre, or a reading sensed standing still, is no reading. Pure:
the state is a frozen dataclass passed in and returned.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Final

from taunav.control.scene import Scene, classify_scene
from taunav.errors import InputError
from taunav.types import RoiTaus

if TYPE_CHECKING:
    from taunav.config.control import RecoveryConfig, SceneConfig

__all__ = [
    "MAX_TRACK_TURN_RAD",
    "CentreReading",
    "CentreTrack",
    "centre_confirmed",
    "read_centre",
    "scaled_taus",
    "update_centre_track",
]

#: A heading change above this between two perceive steps restarts the track, radians: the
#: centre region of the default camera is about 0.3 rad wide (1/12 of a 122 degree view).
MAX_TRACK_TURN_RAD: Final = 0.3

#: An inner tau at most this times the far tau on its side (both sides) reads as a surface
#: across the path: about 1 for a frontal wall; side walls of a corridor read about 2.
_WALL_RATIO: Final = 1.25


@dataclass(frozen=True)
class CentreTrack:
    """The latest centre readings, as distances carried along by the distance driven since.

    Attributes:
        distance_m: The latest centre reading as a distance, metres (tau times the speed held
            while sensing); NaN when that perceive step had none.
        support: Readings that agree with the latest (itself included, so 1 when it stands
            alone; 0 when there is no reading), >= 0.
        recent_m: The readings before the latest, newest first, each carried along to the
            latest perceive step (less the distance driven since it), metres; NaN = none.
    """

    distance_m: float = math.nan
    support: int = 0
    recent_m: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        value = self.support
        if isinstance(value, bool) or not isinstance(value, int) or value < 0:
            msg = f"CentreTrack.support: expected an integer >= 0, got {value!r}"
            raise InputError(msg)
        if value > 0 and not math.isfinite(self.distance_m):
            msg = f"CentreTrack.distance_m: expected a finite distance, got {self.distance_m}"
            raise InputError(msg)


def update_centre_track(
    track: CentreTrack,
    *,
    tau_s: float,
    speed_mps: float,
    travelled_m: float,
    turned_rad: float,
    config: RecoveryConfig,
) -> CentreTrack:
    """Add one perceive step's centre reading to the track.

    Args:
        track: The track after the previous perceive step (``CentreTrack()`` to start).
        tau_s: This perceive step's centre tau, seconds, as measured; NaN = missing.
        speed_mps: Forward speed held while the reading was sensed, m/s; at 0 the reading
            says nothing (standing still, only noise moves).
        travelled_m: Forward distance commanded since the previous perceive step, metres,
            signed (negative while reversing).
        turned_rad: Heading change commanded since the previous perceive step, radians; more
            than :data:`MAX_TRACK_TURN_RAD` forgets the earlier readings.
        config: ``track_memory`` and the tolerances.

    Returns:
        The new track: this reading, how many of the remembered ones agree with it, and the
        remembered ones carried along.
    """
    previous = (track.distance_m, *track.recent_m)
    if abs(turned_rad) > MAX_TRACK_TURN_RAD:
        previous = ()
    carried = tuple(r - float(travelled_m) for r in previous)[: config.track_memory]
    if math.isnan(tau_s) or not speed_mps > 0.0:
        return CentreTrack(recent_m=carried)
    distance_m = float(tau_s) * float(speed_mps)
    agree = 0
    for predicted_m in carried:
        tolerance_m = _tolerance_m(predicted_m, speed_mps, config)
        # A prediction within the tolerance of zero is a surface reached: no reading agrees.
        if predicted_m > tolerance_m and abs(distance_m - predicted_m) <= tolerance_m:
            agree += 1
    return CentreTrack(distance_m=distance_m, support=1 + agree, recent_m=carried)


def _tolerance_m(predicted_m: float, speed_mps: float, config: RecoveryConfig) -> float:
    return max(
        config.track_tolerance_s * float(speed_mps),
        config.track_tolerance_fraction * max(predicted_m, 0.0),
    )


def centre_confirmed(track: CentreTrack, config: RecoveryConfig, *, extra: int = 0) -> bool:
    """Whether the latest centre reading counts as a surface ahead.

    At least ``confirm_count + extra`` readings agree (itself and the others of the
    ``track_memory`` before it); ``confirm_count`` 1 switches the test off: every reading
    counts. The controller asks one more agreeing reading (``extra`` 1) before it stops the
    robot for the centre alone than before it starts an obstacle manoeuvre.
    """
    if config.confirm_count == 1:
        return track.support >= 1
    return track.support >= min(config.confirm_count + extra, config.track_memory + 1)


def scaled_taus(taus: RoiTaus, factor: float) -> RoiTaus:
    """Region taus sensed at one speed, as they would read at another (``factor`` = v1 / v2).

    A tau is distance over speed: taus sensed while creeping at v1 read as taus at the
    cruising speed v2 once multiplied by v1 / v2, so the thresholds (set for the cruising
    speed) keep meaning the same distances. ``factor`` 1 returns ``taus`` itself.
    """
    if factor == 1.0:
        return taus
    return replace(
        taus,
        far_left=taus.far_left * factor,
        left=taus.left * factor,
        centre=taus.centre * factor,
        right=taus.right * factor,
        far_right=taus.far_right * factor,
    )


@dataclass(frozen=True)
class CentreReading:
    """What one perceive step shows ahead, its centre reading judged by the track.

    Attributes:
        taus: The region taus at the cruising speed; an unconfirmed centre that would make the
            scene an obstacle is left out (NaN).
        centre_s: The confirmed centre tau at the cruising speed, seconds; NaN = unconfirmed.
        ahead_s: A surface across the path to stop for, seconds at the cruising speed: the
            centre confirmed with one more agreeing reading, or the larger inner tau once each
            inner tau is at most 1.25 times the far tau on its side (a wall; close up, the
            centre region alone may see too few features), whichever is smaller; NaN = none.
    """

    taus: RoiTaus
    centre_s: float
    ahead_s: float


def read_centre(
    track: CentreTrack,
    taus: RoiTaus,
    *,
    speed_mps: float,
    cruise_mps: float,
    recovery: RecoveryConfig,
    scene: SceneConfig,
) -> CentreReading:
    """Judge one perceive step's taus by the centre track that already holds their reading.

    Args:
        track: The track after :func:`update_centre_track` with this step's centre.
        taus: This step's region taus as sensed, seconds; NaN = missing.
        speed_mps: Forward speed held while sensing, m/s; the taus are scaled to
            ``cruise_mps`` (the thresholds are set for it) unless that is 0.
        cruise_mps: The cruising speed, m/s, >= 0.
        recovery: ``confirm_count`` and ``track_memory`` (:func:`centre_confirmed`).
        scene: Thresholds of the scene classification (is the centre an obstacle?).

    Returns:
        The taus to classify, the confirmed centre and the surface ahead.
    """
    if speed_mps != cruise_mps and cruise_mps > 0.0:
        taus = scaled_taus(taus, speed_mps / cruise_mps)
    confirmed = centre_confirmed(track, recovery)
    centre_s = taus.centre if confirmed else math.nan
    # Stopping for the centre alone takes one more agreeing reading than an obstacle.
    stop_s = taus.centre if centre_confirmed(track, recovery, extra=1) else math.nan
    # A surface across the whole path: a frontal plane reads about the same tau in every
    # region, while side walls read smaller taus the farther out the region.
    across = taus.left <= _WALL_RATIO * taus.far_left and taus.right <= _WALL_RATIO * taus.far_right
    inner_s = max(taus.left, taus.right) if across else math.nan
    ahead_s = min((t for t in (stop_s, inner_s) if not math.isnan(t)), default=math.nan)
    if (
        not confirmed
        and not math.isnan(taus.centre)
        and classify_scene(taus, config=scene) is Scene.OBSTACLE
    ):
        fl, lt, _, rt, fr = taus.spreads_s
        taus = replace(taus, centre=math.nan, spreads_s=(fl, lt, math.nan, rt, fr))
    return CentreReading(taus=taus, centre_s=centre_s, ahead_s=ahead_s)

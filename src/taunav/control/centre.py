"""Is the centre tau a surface ahead, or noise? A track of consistent readings.

A surface ahead of a robot that drives at a known speed comes nearer by the distance driven:
read as a distance (tau times the speed held while sensing), the centre region's tau of
perceive step k is that of step k-1 less the distance the controller commanded in between.
Features found in sensor noise (a uniform far view: sky, a bare floor) are tracked as random
motion, and their taus jump from one perceive step to the next. :class:`CentreTrack` counts the
consecutive readings that each match the previous one; the controller lets the centre count as
something close ahead (an obstacle scene, its emergency stop, a stop ahead) only once
``recovery.confirm_count`` readings agree (:func:`centre_confirmed`). A reading of a thing
approached from afar is confirmed long before it matters (the box of ``central-obstacle`` gives
a consistent track from about 8 s of tau down, clean and with sensor noise); one that appears
suddenly close ahead is confirmed ``confirm_count - 1`` perceive steps later.

Match: ``|d_k - (d_{k-1} - s)| <= max(track_tolerance_s * v_k, track_tolerance_fraction *
(d_{k-1} - s))`` with ``d`` the readings in metres, ``s`` the forward distance commanded
between them and ``v_k`` the speed held while sensing reading k (the absolute tolerance is a
time, so it shrinks with the speed as the distances do). A prediction at or below zero (the
surface would have been reached), a turn of more than :data:`MAX_TRACK_TURN_RAD` in between
(the centre looks elsewhere), a missing centre, or sensing while standing still restart the
track. Pure: the state is a frozen dataclass passed in and returned.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Final

from taunav.errors import InputError

if TYPE_CHECKING:
    from taunav.config.control import RecoveryConfig
    from taunav.types import RoiTaus

__all__ = [
    "MAX_TRACK_TURN_RAD",
    "CentreTrack",
    "centre_confirmed",
    "scaled_taus",
    "update_centre_track",
]

#: A heading change above this between two perceive steps restarts the track, radians: the
#: centre region of the default camera is about 0.3 rad wide (1/12 of a 122 degree view).
MAX_TRACK_TURN_RAD: Final = 0.3


@dataclass(frozen=True)
class CentreTrack:
    """Consecutive centre readings that agree with the distance driven.

    Attributes:
        distance_m: The latest centre reading as a distance, metres (tau times the speed held
            while sensing); NaN when there is none.
        count: Consecutive consistent readings ending with the latest, >= 0 (0 = none).
        prior_m: The reading just before the track started, carried along by the distance
            driven since, metres; NaN when that perceive step had no centre reading.
    """

    distance_m: float = math.nan
    count: int = 0
    prior_m: float = math.nan

    def __post_init__(self) -> None:
        if isinstance(self.count, bool) or not isinstance(self.count, int) or self.count < 0:
            msg = f"CentreTrack.count: expected an integer >= 0, got {self.count!r}"
            raise InputError(msg)
        if self.count > 0 and not math.isfinite(self.distance_m):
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
        speed_mps: Forward speed held while the reading was sensed, m/s.
        travelled_m: Forward distance commanded since the previous perceive step, metres,
            signed (negative while reversing).
        turned_rad: Heading change commanded since the previous perceive step, radians.
        config: Tolerances.

    Returns:
        The new track: count + 1 when the reading matches the previous one, else a track of
        this reading alone (count 1), or the empty track when there is nothing to track.
    """
    if math.isnan(tau_s) or not speed_mps > 0.0:
        return CentreTrack()
    distance_m = float(tau_s) * float(speed_mps)
    predicted_m = track.distance_m - float(travelled_m)
    if track.count == 0 or abs(turned_rad) > MAX_TRACK_TURN_RAD:
        return CentreTrack(distance_m=distance_m, count=1)
    tolerance_m = _tolerance_m(predicted_m, speed_mps, config)
    if predicted_m > 0.0 and abs(distance_m - predicted_m) <= tolerance_m:
        prior_m = track.prior_m - float(travelled_m)
        return CentreTrack(distance_m=distance_m, count=track.count + 1, prior_m=prior_m)
    return CentreTrack(distance_m=distance_m, count=1, prior_m=predicted_m)


def _tolerance_m(predicted_m: float, speed_mps: float, config: RecoveryConfig) -> float:
    return max(
        config.track_tolerance_s * float(speed_mps),
        config.track_tolerance_fraction * max(predicted_m, 0.0),
    )


def centre_confirmed(track: CentreTrack, config: RecoveryConfig, *, speed_mps: float) -> bool:
    """Whether the latest centre reading counts as a surface ahead.

    ``confirm_count`` consecutive consistent readings, and one more when the reading just
    before them, carried along by the distance driven, was nearer than the track by more than
    the tolerance: a surface does not recede, noise does (a reading farther than the track just
    before it is the usual way an object shows up: at first the centre region sees it mixed
    with the background beyond).

    Args:
        track: The track after the latest perceive step.
        config: ``confirm_count`` and the tolerances.
        speed_mps: Forward speed held while the latest reading was sensed, m/s.
    """
    if track.count >= config.confirm_count + 1:
        return True
    if track.count < config.confirm_count:
        return False
    tolerance_m = _tolerance_m(track.distance_m, speed_mps, config)
    return math.isnan(track.prior_m) or track.prior_m >= track.distance_m - tolerance_m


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

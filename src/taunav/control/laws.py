"""Motion primitives: steering laws from region taus (thesis ch. 6, 7 and 8).

Every law maps region taus (seconds, :class:`~taunav.types.RoiTaus`) and gains to a yaw rate
``u`` in rad/s, positive = turn left (counter-clockwise, eq. 3.1). The laws never see a NaN: each
one reads only the regions it needs and raises :class:`~taunav.errors.InputError` when one of
them is missing, so the caller decides *before* applying a law which law can be applied
(:func:`balancing_form`, :func:`single_wall_region`).

Sign conventions, checked by hand:

- Tau Balancing (eq. 6.4): near the RIGHT wall, the right regions see the wall closer, so
  ``tau_r < tau_l`` and ``tau_fr < tau_fl``; both differences are > 0, ``u > 0``, the robot turns
  left, away from the wall.
- Single Wall right (eq. 7.3), ``u = -k (tau_r - c)``: too close to a right wall, ``tau_r < c``,
  ``u > 0``: turn left, away. Too far, ``u < 0``: turn right, towards it.
- Single Wall left (eq. 7.6), ``u = k (tau_l - c)``: too close to a left wall, ``tau_l < c``,
  ``u < 0``: turn right, away. (The thesis prints ``tau_r`` in the subsystem below eq. 7.6;
  the left law reads the left region.)

Gains are in rad/s per second of tau difference. Input taus are clamped to +-``TAU_LIMIT_S`` so
that no combination of finite inputs and finite gains can overflow into inf or NaN.
"""

from __future__ import annotations

import math
from enum import Enum
from typing import TYPE_CHECKING, Final

from taunav.errors import InputError
from taunav.types import Side

if TYPE_CHECKING:
    from taunav.types import RoiTaus

__all__ = [
    "TAU_LIMIT_S",
    "BalancingForm",
    "Side",
    "balancing_form",
    "saturate_speed",
    "saturate_yaw_rate",
    "single_wall",
    "single_wall_left",
    "single_wall_region",
    "single_wall_right",
    "tau_balancing",
    "turn_balancing",
]

#: Taus beyond this magnitude carry no steering information; clamping keeps sums finite.
TAU_LIMIT_S: Final = 1.0e6

#: Gains above this are certainly a mistake (1 s of tau difference -> 1e6 rad/s).
_GAIN_LIMIT: Final = 1.0e6


class BalancingForm(Enum):
    """Which form of Tau Balancing the valid regions allow (thesis 6.1 and 8.1)."""

    FOUR_REGION = "four_region"  # eq. 6.4: both the outer and the inner pair
    OUTER = "outer"  # u = kf (tau_fl - tau_fr), ch. 8.1
    INNER = "inner"  # u = km (tau_l - tau_r), ch. 8.1
    NONE = "none"  # no complete left/right pair


def _check_gain(name: str, value: float) -> float:
    gain = float(value)
    if not (math.isfinite(gain) and 0.0 <= gain <= _GAIN_LIMIT):
        msg = f"{name}: expected a finite gain in [0, {_GAIN_LIMIT:g}], got {value!r}"
        raise InputError(msg)
    return gain


def _tau(name: str, value: float) -> float:
    tau = float(value)
    if math.isnan(tau):
        msg = f"{name}: region tau is missing (NaN); check the valid regions before the law"
        raise InputError(msg)
    return max(-TAU_LIMIT_S, min(TAU_LIMIT_S, tau))


def balancing_form(taus: RoiTaus) -> BalancingForm:
    """The Tau Balancing form the valid regions of ``taus`` allow.

    The four-region form (eq. 6.4) needs far_left, far_right, left and right; the two-region
    forms (ch. 8.1) need one complete pair. The centre region never balances.
    """
    fl, lt, _, rt, fr = taus.valid()
    outer = fl and fr
    inner = lt and rt
    if outer and inner:
        return BalancingForm.FOUR_REGION
    if outer:
        return BalancingForm.OUTER
    if inner:
        return BalancingForm.INNER
    return BalancingForm.NONE


def tau_balancing(taus: RoiTaus, *, kf: float, km: float) -> float:
    """Tau Balancing yaw rate, eq. 6.4 (= 8.1) or its two-region forms of ch. 8.1.

    ``u = kf (tau_fl - tau_fr) + km (tau_l - tau_r)`` when all four side regions are valid;
    ``u = kf (tau_fl - tau_fr)`` when only the outer pair is; ``u = km (tau_l - tau_r)`` when
    only the inner pair is.

    Args:
        taus: Region taus, seconds.
        kf: Gain of the outer (far) pair, rad/s per s, >= 0.
        km: Gain of the inner (middle) pair, rad/s per s, >= 0.

    Returns:
        Unsaturated yaw rate, rad/s, positive = left (away from the closer right wall).

    Raises:
        InputError: If no complete left/right pair is valid, or a gain is negative.
    """
    kf = _check_gain("tau_balancing kf", kf)
    km = _check_gain("tau_balancing km", km)
    form = balancing_form(taus)
    if form is BalancingForm.NONE:
        msg = f"tau_balancing: needs far_left+far_right or left+right, valid = {taus.valid()}"
        raise InputError(msg)
    u = 0.0
    if form in (BalancingForm.FOUR_REGION, BalancingForm.OUTER):
        u += kf * (_tau("far_left", taus.far_left) - _tau("far_right", taus.far_right))
    if form in (BalancingForm.FOUR_REGION, BalancingForm.INNER):
        u += km * (_tau("left", taus.left) - _tau("right", taus.right))
    return u


def turn_balancing(taus: RoiTaus, *, kf_turn: float, km_turn: float) -> float:
    """Turn primitive of ch. 8.2: ``u = k'f (tau_fl - tau_fr)`` with the higher gain k'f > kf.

    The outer pair is used whenever it is valid (the thesis's form). Without it, the inner pair
    steers with ``u = k'm (tau_l - tau_r)`` (the reference implementation's fallback).

    Args:
        taus: Region taus, seconds.
        kf_turn: Outer-pair turn gain k'f, rad/s per s, >= 0.
        km_turn: Inner-pair turn gain, rad/s per s, >= 0; used only without the outer pair.

    Returns:
        Unsaturated yaw rate, rad/s, positive = left (towards the side with larger taus).

    Raises:
        InputError: If neither pair is complete, or a gain is negative.
    """
    kf_turn = _check_gain("turn_balancing kf_turn", kf_turn)
    km_turn = _check_gain("turn_balancing km_turn", km_turn)
    form = balancing_form(taus)
    if form in (BalancingForm.FOUR_REGION, BalancingForm.OUTER):
        return kf_turn * (_tau("far_left", taus.far_left) - _tau("far_right", taus.far_right))
    if form is BalancingForm.INNER:
        return km_turn * (_tau("left", taus.left) - _tau("right", taus.right))
    msg = f"turn_balancing: needs far_left+far_right or left+right, valid = {taus.valid()}"
    raise InputError(msg)


def single_wall_right(tau_right_s: float, *, k: float, c_s: float) -> float:
    """Single Wall with the wall on the right, eq. 7.3: ``u = -k (tau_r - c)``.

    Args:
        tau_right_s: Tau of the right region used (far_right preferred, ch. 8.3), seconds.
        k: Gain, rad/s per s, >= 0.
        c_s: Set-point tau c, seconds; its rest point is the line where ``tau_r = c``.

    Returns:
        Unsaturated yaw rate, rad/s: > 0 (left, away) when the wall is closer than ``c``.

    Raises:
        InputError: If the tau is NaN or the gain is negative.
    """
    k = _check_gain("single_wall_right k", k)
    return -k * (_tau("tau_right_s", tau_right_s) - _tau("c_s", c_s))


def single_wall_left(tau_left_s: float, *, k: float, c_s: float) -> float:
    """Single Wall with the wall on the left, eq. 7.6: ``u = k (tau_l - c)``.

    Args:
        tau_left_s: Tau of the left region used (far_left preferred, ch. 8.3), seconds.
        k: Gain, rad/s per s, >= 0.
        c_s: Set-point tau c, seconds.

    Returns:
        Unsaturated yaw rate, rad/s: < 0 (right, away) when the wall is closer than ``c``.

    Raises:
        InputError: If the tau is NaN or the gain is negative.
    """
    k = _check_gain("single_wall_left k", k)
    return k * (_tau("tau_left_s", tau_left_s) - _tau("c_s", c_s))


def single_wall_region(taus: RoiTaus, side: Side) -> str | None:
    """Name of the region the Single Wall law reads on ``side`` (ch. 8.3), or None.

    The far region is preferred (its pixel motion is larger, so its tau is more accurate);
    the inner region is used when the far one is missing.
    """
    far, inner = ("far_left", "left") if side is Side.LEFT else ("far_right", "right")
    if not math.isnan(getattr(taus, far)):
        return far
    if not math.isnan(getattr(taus, inner)):
        return inner
    return None


def single_wall(taus: RoiTaus, *, side: Side, k: float, c_s: float) -> float:
    """Single Wall yaw rate on ``side`` (eq. 7.3 right, eq. 7.6 left), region per ch. 8.3.

    Args:
        taus: Region taus, seconds.
        side: Where the wall is.
        k: Gain, rad/s per s, >= 0.
        c_s: Set-point tau c, seconds.

    Returns:
        Unsaturated yaw rate, rad/s, positive = left.

    Raises:
        InputError: If neither region on ``side`` is valid, or the gain is negative.
    """
    region = single_wall_region(taus, side)
    if region is None:
        msg = f"single_wall: no valid region on the {side.value}, valid = {taus.valid()}"
        raise InputError(msg)
    tau_s = float(getattr(taus, region))
    if side is Side.RIGHT:
        return single_wall_right(tau_s, k=k, c_s=c_s)
    return single_wall_left(tau_s, k=k, c_s=c_s)


def saturate_yaw_rate(u_radps: float, *, max_radps: float) -> float:
    """Clip a yaw rate to ``[-max_radps, max_radps]``; NaN (never expected) maps to 0.

    Raises:
        InputError: If ``max_radps`` is not finite and >= 0.
    """
    limit = float(max_radps)
    if not (math.isfinite(limit) and limit >= 0.0):
        msg = f"saturate_yaw_rate max_radps: expected a finite value >= 0, got {max_radps!r}"
        raise InputError(msg)
    u = float(u_radps)
    if math.isnan(u):
        return 0.0
    return max(-limit, min(limit, u))


def saturate_speed(speed_mps: float, *, max_mps: float) -> float:
    """Clip a forward speed to ``[0, max_mps]`` (the controller never reverses); NaN maps to 0.

    Raises:
        InputError: If ``max_mps`` is not finite and >= 0.
    """
    limit = float(max_mps)
    if not (math.isfinite(limit) and limit >= 0.0):
        msg = f"saturate_speed max_mps: expected a finite value >= 0, got {max_mps!r}"
        raise InputError(msg)
    speed = float(speed_mps)
    if math.isnan(speed):
        return 0.0
    return max(0.0, min(limit, speed))

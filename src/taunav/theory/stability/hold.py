"""The sample-and-hold map g of ch. 7.4 (eq. 7.7) and the gain range that makes it a contraction.

Single Wall steering with the turn rate held over a sampling interval h: the heading one step
later is g of the heading now, with the lateral position x held fixed over the step.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import optimize

from taunav.theory.corridor import WallSide, _tau_left, _tau_right
from taunav.theory.domain import TheoryDomainError, check_open_interval, check_positive

__all__ = [
    "contraction_gain_limit",
    "hold_map",
    "hold_map_derivative",
    "hold_map_derivative_printed",
    "hold_map_lipschitz",
]


@dataclass(frozen=True)
class _HoldParams:
    x: float
    gain: float
    period: float
    setpoint: float
    radius: float
    focal: float
    sign: float
    speed: float


def _hold_params(
    *,
    x_m: float,
    gain: float,
    period_s: float,
    setpoint_s: float,
    wall_distance_m: float,
    focal: float,
    side: WallSide,
    speed_mps: float,
) -> _HoldParams:
    radius = check_positive("wall_distance_m", wall_distance_m)
    if side is WallSide.RIGHT:
        x = check_open_interval("x_m", x_m, -math.inf, radius)
    else:
        x = check_open_interval("x_m", x_m, -radius, math.inf)
    return _HoldParams(
        x=x,
        gain=check_positive("gain", gain),
        period=check_positive("period_s", period_s),
        setpoint=check_positive("setpoint_s", setpoint_s),
        radius=radius,
        focal=check_positive("focal", focal),
        sign=1.0 if side is WallSide.RIGHT else -1.0,
        speed=check_positive("speed_mps", speed_mps),
    )


def _hold_phi_interval(focal: float, sign: float) -> tuple[float, float]:
    # phi = theta - pi/2; the right feature is visible for theta in (-atan f, pi - atan f).
    phi_c = math.atan(focal)
    if sign > 0:
        return (-math.pi / 2.0 - phi_c, math.pi / 2.0 - phi_c)
    return (phi_c - math.pi / 2.0, math.pi / 2.0 + phi_c)


def _hold_tau(phi: float, p: _HoldParams) -> float:
    theta = phi + math.pi / 2.0
    if p.sign > 0:
        return _tau_right(p.x, theta, p.focal, p.radius, p.speed)
    return _tau_left(p.x, theta, p.focal, p.radius, p.speed)


def _hold_slope(phi: float, p: _HoldParams) -> float:
    # q = -/+ d tau / d phi > 0, so that g' = 1 - h k q; derived from the closed forms:
    # right: f (f + (R - x)(sin phi + f cos phi)) / (v (cos phi - f sin phi)^2)
    # left:  f (f + (R + x)(f cos phi - sin phi)) / (v (cos phi + f sin phi)^2)
    f, s, c = p.focal, math.sin(phi), math.cos(phi)
    if p.sign > 0:
        return f * (f + (p.radius - p.x) * (s + f * c)) / (p.speed * (c - f * s) ** 2)
    return f * (f + (p.radius + p.x) * (f * c - s)) / (p.speed * (c + f * s) ** 2)


def hold_map(
    phi_rad: float,
    *,
    x_m: float,
    gain: float,
    period_s: float,
    setpoint_s: float,
    wall_distance_m: float,
    focal: float = 1.0,
    side: WallSide = WallSide.RIGHT,
    speed_mps: float = 1.0,
) -> float:
    """The x-dependent sample-and-hold map g of ch. 7.4 (eq. 7.7): phi_{i+1} = g(phi_i).

    g(phi) = phi - h k (tau_r(x, phi + pi/2) - c) for the right wall and
    g(phi) = phi + h k (tau_l(x, phi + pi/2) - c) for the left, with phi = theta - pi/2 and x
    held fixed over the step; with f = v = 1 it is the thesis's
    phi - h k ((R - x + cos phi) / (cos phi - sin phi) - c).

    Raises:
        TheoryDomainError: If a parameter is outside its domain or the feature is not visible.
    """
    p = _hold_params(
        x_m=x_m, gain=gain, period_s=period_s, setpoint_s=setpoint_s,
        wall_distance_m=wall_distance_m, focal=focal, side=side, speed_mps=speed_mps,
    )  # fmt: skip
    low, high = _hold_phi_interval(p.focal, p.sign)
    phi = check_open_interval("phi_rad", phi_rad, low, high)
    return phi - p.sign * p.period * p.gain * (_hold_tau(phi, p) - p.setpoint)


def hold_map_derivative(
    phi_rad: float,
    *,
    x_m: float,
    gain: float,
    period_s: float,
    wall_distance_m: float,
    focal: float = 1.0,
    side: WallSide = WallSide.RIGHT,
    speed_mps: float = 1.0,
) -> float:
    """g'(phi) = 1 - h k q(phi), q > 0 the derivative of the held tau term (derived, any f, v).

    Raises:
        TheoryDomainError: If a parameter is outside its domain or the feature is not visible.
    """
    p = _hold_params(
        x_m=x_m, gain=gain, period_s=period_s, setpoint_s=1.0, wall_distance_m=wall_distance_m,
        focal=focal, side=side, speed_mps=speed_mps,
    )  # fmt: skip
    low, high = _hold_phi_interval(p.focal, p.sign)
    phi = check_open_interval("phi_rad", phi_rad, low, high)
    return 1.0 - p.period * p.gain * _hold_slope(phi, p)


def hold_map_derivative_printed(
    phi_rad: float,
    *,
    x_m: float,
    gain: float,
    period_s: float,
    wall_distance_m: float,
    side: WallSide = WallSide.RIGHT,
) -> float:
    """g'(phi) exactly as printed in ch. 7.4 (f = v = 1), for any phi where it is finite.

    Right: 1 - h k (1 + (R - x)(cos phi + sin phi)) / (cos phi - sin phi)^2.
    Left:  1 - h k (1 + (R + x)(cos phi - sin phi)) / (cos phi + sin phi)^2.
    """
    h = check_positive("period_s", period_s) * check_positive("gain", gain)
    radius = check_positive("wall_distance_m", wall_distance_m)
    s, c = math.sin(phi_rad), math.cos(phi_rad)
    if side is WallSide.RIGHT:
        numerator, root = 1.0 + (radius - x_m) * (c + s), c - s
    else:
        numerator, root = 1.0 + (radius + x_m) * (c - s), c + s
    if abs(root) < 1e-12:
        msg = f"phi_rad = {phi_rad:.6g}: the printed g' is singular here (the feature leaves view)"
        raise TheoryDomainError(msg)
    return 1.0 - h * numerator / (root * root)


def _slope_extremes(p: _HoldParams, interval: tuple[float, float]) -> tuple[float, float]:
    grid = np.linspace(interval[0], interval[1], 2001)
    values = np.array([_hold_slope(float(phi), p) for phi in grid])

    def polish(index: int, sign: float) -> float:
        # A bounded search around the best grid point, so the extreme is not off by the spacing.
        lo = float(grid[max(index - 1, 0)])
        hi = float(grid[min(index + 1, grid.size - 1)])
        res = optimize.minimize_scalar(
            lambda phi: sign * _hold_slope(float(phi), p),
            bounds=(lo, hi),
            method="bounded",
            options={"xatol": 1e-12},
        )
        return sign * min(sign * float(values[index]), float(res.fun))

    return (polish(int(np.argmin(values)), 1.0), polish(int(np.argmax(values)), -1.0))


def _check_hold_interval(
    p: _HoldParams, phi_interval_rad: tuple[float, float]
) -> tuple[float, float]:
    # The analysis needs q > 0 on the interval: a closed sub-interval of the printed U, i.e.
    # (-phi_c, pi/2 - phi_c) on the right and (phi_c - pi/2, phi_c) on the left (phi_c = atan f).
    phi_c = math.atan(p.focal)
    low, high = (-phi_c, math.pi / 2.0 - phi_c) if p.sign > 0 else (phi_c - math.pi / 2.0, phi_c)
    a = check_open_interval("phi_interval_rad[0]", phi_interval_rad[0], low, high)
    b = check_open_interval("phi_interval_rad[1]", phi_interval_rad[1], low, high)
    if not a < b:
        msg = f"phi_interval_rad: expected low < high, got ({a:.6g}, {b:.6g})"
        raise TheoryDomainError(msg)
    return (a, b)


def contraction_gain_limit(
    *,
    x_m: float,
    period_s: float,
    wall_distance_m: float,
    phi_interval_rad: tuple[float, float],
    focal: float = 1.0,
    side: WallSide = WallSide.RIGHT,
    speed_mps: float = 1.0,
) -> float:
    """Largest gain for which g contracts a closed heading interval: it does iff 0 < k < limit.

    Since g' = 1 - h k q with q > 0 on the interval, |g'| < 1 everywhere on it iff
    h k max q < 2, so the limit is 2 / (h max q). The interval must be a closed sub-interval of
    (-phi_c, pi/2 - phi_c) (right wall; phi_c = atan f), where q > 0 and the feature is visible;
    the thesis's (-pi/4, 3pi/4) (f = 1) contains phi = pi/4, where tau_r and q are unbounded.

    Args:
        x_m: Lateral position held over the step.
        period_s: Sampling interval h.
        wall_distance_m: R.
        phi_interval_rad: (low, high) of phi = theta - pi/2.
        focal: f.
        side: The wall seen.
        speed_mps: v.

    Returns:
        The gain limit, rad/s per second.

    Raises:
        TheoryDomainError: If the interval leaves the domain, or a parameter is invalid.
    """
    p = _hold_params(
        x_m=x_m, gain=1.0, period_s=period_s, setpoint_s=1.0, wall_distance_m=wall_distance_m,
        focal=focal, side=side, speed_mps=speed_mps,
    )  # fmt: skip
    interval = _check_hold_interval(p, phi_interval_rad)
    _, q_max = _slope_extremes(p, interval)
    return 2.0 / (p.period * q_max)


def hold_map_lipschitz(
    *,
    x_m: float,
    gain: float,
    period_s: float,
    wall_distance_m: float,
    phi_interval_rad: tuple[float, float],
    focal: float = 1.0,
    side: WallSide = WallSide.RIGHT,
    speed_mps: float = 1.0,
) -> float:
    """Maximum of |g'| over a closed heading interval: g is a contraction there iff this is < 1.

    Raises:
        TheoryDomainError: As :func:`contraction_gain_limit`.
    """
    p = _hold_params(
        x_m=x_m, gain=gain, period_s=period_s, setpoint_s=1.0, wall_distance_m=wall_distance_m,
        focal=focal, side=side, speed_mps=speed_mps,
    )  # fmt: skip
    interval = _check_hold_interval(p, phi_interval_rad)
    q_min, q_max = _slope_extremes(p, interval)
    hk = p.period * p.gain
    return max(abs(1.0 - hk * q_min), abs(1.0 - hk * q_max))

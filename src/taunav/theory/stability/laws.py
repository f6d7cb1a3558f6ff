"""The three closed-loop subsystems of the thesis, with their linearisations and gain conditions.

:class:`TauBalancing` (6.3), :class:`TwoPairTauBalancing` (6.5) and :class:`SingleWall` (7.4),
each with its linearisation as printed (``*_printed``) and as derived for any v; the laws and
the errata are described in :mod:`taunav.theory.stability`.
"""

from __future__ import annotations

import cmath
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from taunav.theory.corridor import WallSide, _tau_left, _tau_right, detectable_heading_interval
from taunav.theory.domain import TheoryDomainError, check_open_interval, check_positive
from taunav.theory.stability.planar import _sorted_pair, eigenvalues_of

if TYPE_CHECKING:
    from taunav.theory.stability.planar import ComplexPair
    from taunav.types import FloatArray

__all__ = ["SingleWall", "TauBalancing", "TwoPairTauBalancing"]


def _check_gain(name: str, value: float) -> float:
    return check_positive(name, value)


@dataclass(frozen=True)
class TauBalancing:
    """Tau Balancing with one pair of features, u = k (tau_l - tau_r), eq. (6.1) and (6.3).

    Attributes:
        gain: k > 0, rad/s per second of tau difference.
        focal: f = tan(phi) of the eye (retina coordinate 1).
        half_width_m: R, the corridor's half-width.
        speed_mps: v > 0 (the thesis takes 1).
    """

    gain: float
    focal: float
    half_width_m: float
    speed_mps: float = 1.0

    def __post_init__(self) -> None:
        _check_gain("gain", self.gain)
        check_positive("focal", self.focal)
        check_positive("half_width_m", self.half_width_m)
        check_positive("speed_mps", self.speed_mps)

    def turn_rate_radps(self, x_m: float, theta_rad: float) -> float:
        """Turn rate u = k (tau_l - tau_r), eq. (6.1)."""
        f, radius, v = self.focal, self.half_width_m, self.speed_mps
        return self.gain * (
            _tau_left(x_m, theta_rad, f, radius, v) - _tau_right(x_m, theta_rad, f, radius, v)
        )

    def domain(self) -> tuple[tuple[float, float], tuple[float, float]]:
        """(-R, R) x (phi, pi - phi)."""
        heading = detectable_heading_interval(focal=self.focal)
        return ((-self.half_width_m, self.half_width_m), heading)

    def rest_point(self) -> tuple[float, float]:
        """(0, pi/2): the centre line."""
        return (0.0, math.pi / 2.0)

    def jacobian(self) -> FloatArray:
        """Linearisation at the rest point, derived for any v.

        [[0, -v], [2 f k / v, -2 f^2 k (1 + R) / v]]; equals the printed matrix at v = 1.
        """
        f, k, radius, v = self.focal, self.gain, self.half_width_m, self.speed_mps
        return np.array([[0.0, -v], [2.0 * f * k / v, -2.0 * f * f * k * (1.0 + radius) / v]])

    def jacobian_printed(self) -> FloatArray:
        """The matrix printed after (6.3): [[0, -1], [2 f k, -2 (k f^2 + k R f^2)]] (v = 1)."""
        f, k, radius = self.focal, self.gain, self.half_width_m
        return np.array([[0.0, -1.0], [2.0 * f * k, -2.0 * (k * f * f + k * radius * f * f)]])

    def eigenvalues(self) -> ComplexPair:
        """Eigenvalues of :meth:`jacobian`, sorted."""
        return eigenvalues_of(self.jacobian())

    def eigenvalues_printed(self) -> ComplexPair:
        """Eigenvalues -f^2 k (1 + R) +- sqrt(f k [f^3 k (1 + R)^2 - 2]) as printed (v = 1)."""
        f, k, radius = self.focal, self.gain, self.half_width_m
        real = -f * f * k * (1.0 + radius)
        root = cmath.sqrt(f * k * (f**3 * k * (1.0 + radius) ** 2 - 2.0))
        return _sorted_pair(real + root, real - root)

    def critical_gain(self) -> float:
        """k* = 2 v^2 / (f^3 (1 + R)^2): real eigenvalues (no oscillation) exactly for k > k*."""
        f, radius, v = self.focal, self.half_width_m, self.speed_mps
        return 2.0 * v * v / (f**3 * (1.0 + radius) ** 2)

    def critical_gain_printed(self) -> float:
        """Gain bound 2 / (f^3 (1 + B)^2) as printed in 6.1, with the typo B read as R (v = 1)."""
        return 2.0 / (self.focal**3 * (1.0 + self.half_width_m) ** 2)

    def no_oscillation(self) -> bool:
        """Whether the linearisation has real eigenvalues: k > :meth:`critical_gain`."""
        return self.gain > self.critical_gain()

    def no_oscillation_printed(self) -> bool:
        """The printed condition k > 2 / (f^3 (1 + R)^2)."""
        return self.gain > self.critical_gain_printed()


@dataclass(frozen=True)
class TwoPairTauBalancing:
    """Tau Balancing on four regions, u = k_f (tau_fl - tau_fr) + k_m (tau_l - tau_r), eq. (6.4).

    The far regions are seen by an eye of focal f_f = tan(phi_1), the inner ones by an eye of focal
    f_m = tan(phi_2) (fig. 6.3); both need their features visible, so the heading domain is
    (phi_max, pi - phi_max) with phi_max = atan(max(f_f, f_m)).

    Attributes:
        gain_far: k_f > 0.
        gain_mid: k_m > 0.
        focal_far: f_f > 0.
        focal_mid: f_m > 0.
        half_width_m: R > 0.
        speed_mps: v > 0.
    """

    gain_far: float
    gain_mid: float
    focal_far: float
    focal_mid: float
    half_width_m: float
    speed_mps: float = 1.0

    def __post_init__(self) -> None:
        _check_gain("gain_far", self.gain_far)
        _check_gain("gain_mid", self.gain_mid)
        check_positive("focal_far", self.focal_far)
        check_positive("focal_mid", self.focal_mid)
        check_positive("half_width_m", self.half_width_m)
        check_positive("speed_mps", self.speed_mps)

    def turn_rate_radps(self, x_m: float, theta_rad: float) -> float:
        """Turn rate u = k_f (tau_fl - tau_fr) + k_m (tau_l - tau_r), eq. (6.4)."""
        radius, v = self.half_width_m, self.speed_mps
        far = _tau_left(x_m, theta_rad, self.focal_far, radius, v) - _tau_right(
            x_m, theta_rad, self.focal_far, radius, v
        )
        mid = _tau_left(x_m, theta_rad, self.focal_mid, radius, v) - _tau_right(
            x_m, theta_rad, self.focal_mid, radius, v
        )
        return self.gain_far * far + self.gain_mid * mid

    def domain(self) -> tuple[tuple[float, float], tuple[float, float]]:
        """(-R, R) x (phi_max, pi - phi_max)."""
        focal = max(self.focal_far, self.focal_mid)
        return ((-self.half_width_m, self.half_width_m), detectable_heading_interval(focal=focal))

    def rest_point(self) -> tuple[float, float]:
        """(0, pi/2)."""
        return (0.0, math.pi / 2.0)

    def _weighted(self, power: int) -> float:
        return self.gain_far * self.focal_far**power + self.gain_mid * self.focal_mid**power

    def jacobian(self) -> FloatArray:
        """[[0, -v], [2 (f_f k_f + f_m k_m) / v, -2 (1 + R)(k_f f_f^2 + k_m f_m^2) / v]]."""
        radius, v = self.half_width_m, self.speed_mps
        return np.array(
            [
                [0.0, -v],
                [2.0 * self._weighted(1) / v, -2.0 * (1.0 + radius) * self._weighted(2) / v],
            ]
        )

    def jacobian_printed(self) -> FloatArray:
        """The matrix printed after (6.5) (v = 1); it agrees with the derived one at v = 1."""
        kf, km, ff, fm, radius = (
            self.gain_far, self.gain_mid, self.focal_far, self.focal_mid, self.half_width_m
        )  # fmt: skip
        lower_right = -2.0 * (kf * ff**2 + km * fm**2 + kf * radius * ff**2 + km * radius * fm**2)
        return np.array([[0.0, -1.0], [2.0 * (ff * kf + fm * km), lower_right]])

    def eigenvalues(self) -> ComplexPair:
        """Eigenvalues of :meth:`jacobian`, sorted (the correct ones)."""
        return eigenvalues_of(self.jacobian())

    def eigenvalues_printed(self) -> ComplexPair:
        """The eigenvalues as printed after (6.5) (v = 1); they do not follow from its matrix.

        -(f_f^2 k_f + f_m^2 k_f)(1 + R)
        +- sqrt((f_f k_f + f_m k_m)[(f_f^3 k_f + f_m^3 k_m)(1 + R)^2 - 2])
        """
        kf, km, ff, fm, radius = (
            self.gain_far, self.gain_mid, self.focal_far, self.focal_mid, self.half_width_m
        )  # fmt: skip
        real = -(ff**2 * kf + fm**2 * kf) * (1.0 + radius)
        bracket = (ff**3 * kf + fm**3 * km) * (1.0 + radius) ** 2 - 2.0
        root = cmath.sqrt((ff * kf + fm * km) * bracket)
        return _sorted_pair(real + root, real - root)

    def discriminant(self) -> float:
        """T^2/4 - D of :meth:`jacobian`: (1+R)^2 S_2^2 / v^2 - 2 S_1, with S_p = sum k f^p."""
        radius, v = self.half_width_m, self.speed_mps
        return (1.0 + radius) ** 2 * self._weighted(2) ** 2 / (v * v) - 2.0 * self._weighted(1)

    def no_oscillation(self) -> bool:
        """Real eigenvalues: (1 + R)^2 (k_f f_f^2 + k_m f_m^2)^2 > 2 v^2 (k_f f_f + k_m f_m).

        By Cauchy-Schwarz (sum k f^2)^2 <= (sum k f)(sum k f^3), so this implies the printed
        condition but not conversely; they coincide only when f_f = f_m.
        """
        return self.discriminant() > 0.0

    def no_oscillation_printed(self) -> bool:
        """The printed condition f_f^3 k_f + f_m^3 k_m > 2 / (1 + R)^2 (v = 1)."""
        return self._weighted(3) > 2.0 / (1.0 + self.half_width_m) ** 2


@dataclass(frozen=True)
class SingleWall:
    """Single Wall steering, u = -k (tau_r - c) (7.3) or u = k (tau_l - c) (7.6); subsystem (7.4).

    The wall is x = +wall_distance_m on the right or x = -wall_distance_m on the left. The rest
    point x* = +-(R + 1 - c v / f) lies on the vehicle's side of the wall only when c > f / v,
    which the thesis assumes without stating it; smaller set-points are refused.

    Attributes:
        gain: k > 0.
        setpoint_s: c > f / v, seconds.
        focal: f = tan(phi).
        wall_distance_m: R > 0.
        side: Which wall is seen.
        speed_mps: v > 0.
    """

    gain: float
    setpoint_s: float
    focal: float
    wall_distance_m: float
    side: WallSide = WallSide.RIGHT
    speed_mps: float = 1.0

    def __post_init__(self) -> None:
        _check_gain("gain", self.gain)
        check_positive("focal", self.focal)
        check_positive("wall_distance_m", self.wall_distance_m)
        check_positive("speed_mps", self.speed_mps)
        side: object = self.side  # callers may pass a bare string despite the annotation
        if not isinstance(side, WallSide):
            msg = f"side: expected a WallSide, got {side!r}"
            raise TheoryDomainError(msg)
        check_open_interval("setpoint_s", self.setpoint_s, self.focal / self.speed_mps, math.inf)

    @property
    def _sign(self) -> float:
        return 1.0 if self.side is WallSide.RIGHT else -1.0

    def tau_s(self, x_m: float, theta_rad: float) -> float:
        """Time-to-transit of the seen feature, s (unchecked closed form)."""
        f, radius, v = self.focal, self.wall_distance_m, self.speed_mps
        if self.side is WallSide.RIGHT:
            return _tau_right(x_m, theta_rad, f, radius, v)
        return _tau_left(x_m, theta_rad, f, radius, v)

    def turn_rate_radps(self, x_m: float, theta_rad: float) -> float:
        """Turn rate u = -k (tau_r - c) for the right wall, k (tau_l - c) for the left."""
        return -self._sign * self.gain * (self.tau_s(x_m, theta_rad) - self.setpoint_s)

    def domain(self) -> tuple[tuple[float, float], tuple[float, float]]:
        """Lateral x < R (right) or x > -R (left); theta in the detectable interval of that wall."""
        radius = self.wall_distance_m
        x_interval = (-math.inf, radius) if self.side is WallSide.RIGHT else (-radius, math.inf)
        return (x_interval, detectable_heading_interval(focal=self.focal, side=self.side))

    def domain_printed(self) -> tuple[float, float]:
        """Printed U headings: (pi/2 - phi, pi - phi) right; (phi, pi/2 + phi) left."""
        phi = math.atan(self.focal)
        if self.side is WallSide.RIGHT:
            return (math.pi / 2.0 - phi, math.pi - phi)
        return (phi, math.pi / 2.0 + phi)

    def rest_point(self) -> tuple[float, float]:
        """x* = (f + f R - c v) / f (right) or (c v - f R - f) / f (left), theta = pi/2."""
        f, radius, v = self.focal, self.wall_distance_m, self.speed_mps
        return (self._sign * (f + f * radius - self.setpoint_s * v) / f, math.pi / 2.0)

    def rest_point_printed(self) -> tuple[float, float]:
        """((f + f R - c) / f, pi/2) or ((c - f R - f) / f, pi/2) as printed (v = 1)."""
        f, radius, c = self.focal, self.wall_distance_m, self.setpoint_s
        if self.side is WallSide.RIGHT:
            return ((f + f * radius - c) / f, math.pi / 2.0)
        return ((c - f * radius - f) / f, math.pi / 2.0)

    def jacobian(self) -> FloatArray:
        """[[0, -v], [k f / v, -k f c]] for either side (derived)."""
        f, k, c, v = self.focal, self.gain, self.setpoint_s, self.speed_mps
        return np.array([[0.0, -v], [k * f / v, -k * f * c]])

    def jacobian_printed(self) -> FloatArray:
        """[[0, -1], [f k, -k f c]] as printed after (7.4) and for the left wall (v = 1)."""
        f, k, c = self.focal, self.gain, self.setpoint_s
        return np.array([[0.0, -1.0], [f * k, -k * f * c]])

    def eigenvalues(self) -> ComplexPair:
        """Eigenvalues of :meth:`jacobian`, sorted; they do not depend on v."""
        return eigenvalues_of(self.jacobian())

    def eigenvalues_printed(self) -> ComplexPair:
        """Eq. (7.5): -k f c / 2 +- sqrt(k f (k f c^2 - 4)) / 2."""
        f, k, c = self.focal, self.gain, self.setpoint_s
        root = cmath.sqrt(k * f * (k * f * c * c - 4.0)) / 2.0
        return _sorted_pair(-k * f * c / 2.0 + root, -k * f * c / 2.0 - root)

    def critical_gain(self) -> float:
        """k* = 4 / (f c^2), for any v: real eigenvalues exactly for k > k*."""
        return 4.0 / (self.focal * self.setpoint_s**2)

    def critical_gain_printed(self) -> float:
        """Gain bound 4 / (f c^2) as printed in 7.2 (and in 7.3 with the typo "t" read as f)."""
        return 4.0 / (self.focal * self.setpoint_s**2)

    def no_oscillation(self) -> bool:
        """Whether k > :meth:`critical_gain` (real eigenvalues)."""
        return self.gain > self.critical_gain()

    def no_oscillation_printed(self) -> bool:
        """The printed condition k > 4 / (f c^2)."""
        return self.gain > self.critical_gain_printed()

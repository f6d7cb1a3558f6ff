"""The (x, theta) subsystem of a steering law: its field, rest points, Jacobian and eigenvalues.

A law closes the loop of the unicycle (3.1) in the (x, theta) plane (:class:`PlanarLaw`);
:func:`jacobian_numeric` differentiates its field (:func:`subsystem_field`) so that the
linearisations of :mod:`taunav.theory.stability.laws` can be checked against the field itself.
"""

from __future__ import annotations

import cmath
import math
from typing import TYPE_CHECKING, Protocol

import numpy as np
from scipy import optimize

from taunav.theory.domain import check_positive

if TYPE_CHECKING:
    from collections.abc import Callable

    from taunav.types import FloatArray

__all__ = [
    "ComplexPair",
    "PlanarLaw",
    "eigenvalues_of",
    "find_rest_points",
    "jacobian_numeric",
    "subsystem_field",
]


#: A pair of eigenvalues, sorted by (real part, imaginary part).
ComplexPair = tuple[complex, complex]


class PlanarLaw(Protocol):
    """A steering law closing the loop of the (x, theta) subsystem x' = v cos theta, theta' = u."""

    @property
    def speed_mps(self) -> float:
        """Forward speed v, m/s."""
        ...

    def turn_rate_radps(self, x_m: float, theta_rad: float) -> float:
        """u(x, theta) in rad/s, unchecked (callers keep the state inside :meth:`domain`)."""
        ...

    def domain(self) -> tuple[tuple[float, float], tuple[float, float]]:
        """((x_low, x_high), (theta_low, theta_high)), open, where the law is defined."""
        ...

    def rest_point(self) -> tuple[float, float]:
        """(x_m, theta_rad) of the rest point in the domain."""
        ...


def _sorted_pair(a: complex, b: complex) -> ComplexPair:
    first, second = sorted((complex(a), complex(b)), key=lambda z: (z.real, z.imag))
    return (first, second)


def eigenvalues_of(matrix: FloatArray) -> ComplexPair:
    """Eigenvalues of a 2x2 real matrix from its trace and determinant, sorted.

    lambda = T/2 +- sqrt(T^2/4 - D); a negative discriminant gives a complex-conjugate pair.
    """
    trace = float(matrix[0, 0] + matrix[1, 1])
    det = float(matrix[0, 0] * matrix[1, 1] - matrix[0, 1] * matrix[1, 0])
    root = cmath.sqrt(trace * trace / 4.0 - det)
    return _sorted_pair(trace / 2.0 + root, trace / 2.0 - root)


def subsystem_field(law: PlanarLaw) -> Callable[[float, float], tuple[float, float]]:
    """The closed-loop vector field (x', theta') = (v cos theta, u(x, theta)) of a law."""

    def field(x_m: float, theta_rad: float) -> tuple[float, float]:
        return (law.speed_mps * math.cos(theta_rad), law.turn_rate_radps(x_m, theta_rad))

    return field


def jacobian_numeric(
    field: Callable[[float, float], tuple[float, float]],
    point: tuple[float, float],
    *,
    step: float = 1e-4,
) -> FloatArray:
    """Jacobian of a planar field at a point by central differences with Richardson extrapolation.

    Two central differences (steps h and h/2) combined as (4 D(h/2) - D(h)) / 3 cancel the h^2
    term, leaving an O(h^4) truncation error (about 1e-13 here) so that eigenvalues can be
    compared to 1e-6 even near a double root.

    Args:
        field: (x, theta) -> (x', theta').
        point: Where to differentiate, (x_m, theta_rad).
        step: h, in the units of each coordinate.

    Returns:
        Shape (2, 2): [[dx'/dx, dx'/dtheta], [dtheta'/dx, dtheta'/dtheta]].
    """
    h = check_positive("step", step)
    base = np.asarray(point, dtype=np.float64)
    jac = np.empty((2, 2), dtype=np.float64)

    def central(axis: int, delta: float) -> FloatArray:
        offset = np.zeros(2)
        offset[axis] = delta
        plus = np.asarray(field(*(base + offset)), dtype=np.float64)
        minus = np.asarray(field(*(base - offset)), dtype=np.float64)
        return (plus - minus) / (2.0 * delta)

    for axis in range(2):
        jac[:, axis] = (4.0 * central(axis, h / 2.0) - central(axis, h)) / 3.0
    return jac


def find_rest_points(
    law: PlanarLaw, *, x_range_m: tuple[float, float], n_seeds: int = 12
) -> list[tuple[float, float]]:
    """All rest points of a law's subsystem in a box of its domain, by root finding from a grid.

    Args:
        law: The closed-loop law.
        x_range_m: (low, high) lateral range searched, inside the law's domain.
        n_seeds: Seeds per axis.

    Returns:
        Distinct rest points (x_m, theta_rad), sorted by x.
    """
    (x_low, x_high), (t_low, t_high) = law.domain()
    x_low, x_high = max(x_low, x_range_m[0]), min(x_high, x_range_m[1])
    field = subsystem_field(law)
    found: list[tuple[float, float]] = []
    margin = 1e-3
    for x0 in np.linspace(x_low + margin, x_high - margin, n_seeds):
        for t0 in np.linspace(t_low + margin, t_high - margin, n_seeds):

            def residual(z: FloatArray) -> FloatArray:
                x, t = float(z[0]), float(z[1])
                if not (x_low < x < x_high and t_low < t < t_high):
                    return np.array([1e3, 1e3])  # keep the solver inside the domain
                return np.asarray(field(x, t), dtype=np.float64)

            sol = optimize.root(residual, np.array([x0, t0]), method="hybr", tol=1e-13)
            if not sol.success or float(np.max(np.abs(residual(sol.x)))) > 1e-9:
                continue
            point = (float(sol.x[0]), float(sol.x[1]))
            if all(math.dist(point, known) > 1e-6 for known in found):
                found.append(point)
    return sorted(found)

"""The spread of the measured region tau error against N, and its power law.

The spread is fitted with a power law over the N the pipeline reports a region tau for
(N >= 12 by default, :func:`pipeline_min_features`) and compared with the printed 1/N and the
corrected 1/sqrt(N) (ERRATA.md E9).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from taunav.errors import ConfigError
from taunav.experiments.reproduce.lagrangian.common import FloatArray, IntArray, check_count

if TYPE_CHECKING:
    import numpy.typing as npt

    from taunav.experiments.reproduce.lagrangian.density import DensitySamples
    from taunav.perception import TauFilterConfig

__all__ = [
    "PowerLawFit",
    "SizeSpread",
    "fit_power_law",
    "pipeline_min_features",
    "spread_by_size",
]


@dataclass(frozen=True)
class SizeSpread:
    """Spread of the region tau error per (density, n): the rows of :func:`spread_by_size`.

    Attributes:
        density: Shape (S,).
        n_features: Shape (S,).
        spread: Shape (S,), root mean square of the error about its mean per region (so the
            systematic part of each region is not counted), relative.
        rms: Shape (S,), root mean square of the error itself, relative.
        robust: Shape (S,), half the central 68.27 % range of the error about each region's
            median: the standard deviation for normal errors, blind to rare outliers.
        samples: Shape (S,), rows behind each value.
    """

    density: FloatArray
    n_features: IntArray
    spread: FloatArray
    rms: FloatArray
    robust: FloatArray
    samples: IntArray


def spread_by_size(samples: DensitySamples, *, min_samples: int = 20) -> SizeSpread:
    """Spread of the region tau error for each density and subset size n (subsets only).

    Rows that use a region's full feature set are left out unless n is one of the subset
    sizes, so every n is a fixed count, not a mixture.

    Args:
        samples: From :func:`measure_density`.
        min_samples: (density, n) groups with fewer rows are dropped.

    Returns:
        One row per kept group, ordered by density then n.
    """
    count = check_count("spread_by_size", "min_samples", min_samples, low=2)
    out: list[tuple[float, int, float, float, float, int]] = []
    sizes = np.unique(samples.n_features[~samples.full])
    use = ~samples.full | np.isin(samples.n_features, sizes)
    for p in samples.densities:
        for n in sizes:
            group = use & (samples.density == p) & (samples.n_features == n)
            if np.count_nonzero(group) < count:
                continue
            errors = samples.error[group]
            regions = samples.region[group]
            centred = errors.copy()
            about_median = errors.copy()
            for region in np.unique(regions):
                mine = regions == region
                centred[mine] -= np.mean(errors[mine])
                about_median[mine] -= np.median(errors[mine])
            low, high = np.percentile(about_median, [15.865, 84.135])
            out.append(
                (
                    float(p),
                    int(n),
                    float(np.sqrt(np.mean(centred**2))),
                    float(np.sqrt(np.mean(errors**2))),
                    float(high - low) / 2.0,
                    int(errors.size),
                )
            )
    table: list[tuple[Any, ...]] = list(zip(*out, strict=True)) if out else [()] * 6
    return SizeSpread(
        density=np.asarray(table[0], dtype=np.float64),
        n_features=np.asarray(table[1], dtype=np.int64),
        spread=np.asarray(table[2], dtype=np.float64),
        rms=np.asarray(table[3], dtype=np.float64),
        robust=np.asarray(table[4], dtype=np.float64),
        samples=np.asarray(table[5], dtype=np.int64),
    )


@dataclass(frozen=True)
class PowerLawFit:
    """log y = a_g + m log n, least squares with one intercept per group.

    Attributes:
        slope: m.
        slope_stderr: Standard error of m (0 when the fit is exact or has no residual dof).
        intercepts: Shape (G,), a_g per group, in the order of ``groups``.
        groups: Shape (G,), the distinct group labels.
    """

    slope: float
    slope_stderr: float
    intercepts: FloatArray
    groups: FloatArray

    def predict(self, n: npt.ArrayLike, group: float) -> FloatArray:
        """exp(a_group) n^m."""
        where = np.flatnonzero(self.groups == group)
        if where.size == 0:
            msg = f"PowerLawFit.predict: unknown group {group!r}; fitted: {self.groups.tolist()}"
            raise ConfigError(msg)
        counts = np.asarray(n, dtype=np.float64)
        return np.asarray(np.exp(self.intercepts[where[0]]) * counts**self.slope)


def fit_power_law(
    n: npt.ArrayLike, y: npt.ArrayLike, *, groups: npt.ArrayLike | None = None
) -> PowerLawFit:
    """Fit y = c_g n^m on log-log axes, a common exponent m and one scale per group.

    Args:
        n: Shape (K,), positive.
        y: Shape (K,), positive.
        groups: Shape (K,) labels (e.g. the density); None = one group.

    Returns:
        The fit.

    Raises:
        ConfigError: If shapes differ, a value is not positive and finite, or there are fewer
            points than parameters.
    """
    x = np.asarray(n, dtype=np.float64).reshape(-1)
    values = np.asarray(y, dtype=np.float64).reshape(-1)
    labels = np.zeros_like(x) if groups is None else np.asarray(groups, dtype=np.float64)
    labels = labels.reshape(-1)
    if not x.shape == values.shape == labels.shape:
        msg = (
            f"fit_power_law: n, y, groups shapes differ: {x.shape}, {values.shape}, {labels.shape}"
        )
        raise ConfigError(msg)
    good = np.isfinite(x) & np.isfinite(values) & (x > 0.0) & (values > 0.0)
    if not bool(np.all(good)):
        msg = "fit_power_law: expected positive finite n and y"
        raise ConfigError(msg)
    distinct = np.unique(labels)
    if x.size < distinct.size + 1 or np.unique(x).size < 2:
        msg = (
            f"fit_power_law: {x.size} points and {np.unique(x).size} distinct n cannot fit a "
            f"slope and {distinct.size} intercepts"
        )
        raise ConfigError(msg)
    design = np.column_stack([np.log(x)] + [(labels == g).astype(np.float64) for g in distinct])
    target = np.log(values)
    coef, _res, _rank, _sv = np.linalg.lstsq(design, target, rcond=None)
    dof = x.size - design.shape[1]
    stderr = 0.0
    if dof > 0:
        residual = target - design @ coef
        sigma2 = float(residual @ residual) / dof
        covariance = sigma2 * np.linalg.pinv(design.T @ design)
        stderr = math.sqrt(max(float(covariance[0, 0]), 0.0))
    return PowerLawFit(
        slope=float(coef[0]),
        slope_stderr=stderr,
        intercepts=np.asarray(coef[1:], dtype=np.float64),
        groups=distinct,
    )


def pipeline_min_features(config: TauFilterConfig) -> int:
    """Smallest n from which on every region of n features gets a tau (thesis 5.2).

    A region needs ``min_count`` samples left after trimming ``int(f n)`` at each end; the
    count n - 2 int(f n) is not monotonic in n, so this is the n from which it never drops
    below ``min_count`` again (12 for the defaults f = 0.15, min_count = 10).
    """

    def kept(n: int) -> int:
        return n - 2 * int(config.trim_fraction * n)

    # From n >= min_count / (1 - 2 f) on, n - 2 int(f n) >= n (1 - 2 f) >= min_count.
    n = math.ceil(config.min_count / (1.0 - 2.0 * config.trim_fraction))
    while n > 1 and kept(n - 1) >= config.min_count:
        n -= 1
    return n

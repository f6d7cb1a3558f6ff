"""Pooling the perceived taus of a TTT run, and their errors against the geometric tau.

As :mod:`taunav.control.spa` does, a flow field is pooled only if its whole flow interval lies
in a sense phase (the field arriving on a sense phase's first frame measured the act's motion and
is dropped), and the perceived taus of a sense phase are pooled with the pipeline's trimmed mean
(thesis 5.2). The error of a pooled value is taken against the mean geometric tau over the same
frames. Errors are relative: |tau_perceived - tau_geometric| / tau_geometric; studies report
medians.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Final

import numpy as np

from taunav.errors import ConfigError
from taunav.experiments.reproduce.lagrangian.common import (
    FloatArray,
    IntArray,
    check_count,
    check_fraction,
)

if TYPE_CHECKING:
    import numpy.typing as npt

    from taunav.experiments.reproduce.lagrangian.ttt import TttRun

__all__ = ["PooledTaus", "held_errors", "pool_sense_phases", "pool_windows", "relative_error"]

#: Below this many samples a sense phase (or window) gives no pooled value.
_MIN_POOLED: Final = 3


@dataclass(frozen=True)
class PooledTaus:
    """One pooled perceived tau per sense phase (or window) of a run.

    Attributes:
        t_start_s: Shape (P,), stamp of the first pooled field.
        t_end_s: Shape (P,), stamp of the last pooled field (the perceive step).
        perceived_tau_s: Shape (P,), trimmed mean of the perceived taus, seconds.
        geometric_tau_s: Shape (P,), mean geometric tau over the same fields, seconds.
        geometric_end_tau_s: Shape (P,), geometric tau at the perceive step, seconds.
        samples: Shape (P,), perceived taus pooled.
    """

    t_start_s: FloatArray
    t_end_s: FloatArray
    perceived_tau_s: FloatArray
    geometric_tau_s: FloatArray
    geometric_end_tau_s: FloatArray
    samples: IntArray

    @property
    def size(self) -> int:
        """Number of pooled values P."""
        return int(self.t_end_s.size)


def _pool(run: TttRun, labels: IntArray, *, trim_fraction: float, min_samples: int) -> PooledTaus:
    columns: list[list[float]] = [[], [], [], [], [], []]
    finite = np.isfinite(run.perceived_tau_s)
    for label in np.unique(labels[labels >= 0]):
        members = np.flatnonzero(labels == label)
        good = members[finite[members]]
        if good.size < min_samples:
            continue
        order = good[np.argsort(run.perceived_tau_s[good], kind="stable")]
        jump = int(trim_fraction * order.size)  # thesis Listing 5.1: int(f n) at each end
        kept = order[jump : order.size - jump]
        values = (
            run.t_s[members[0]],
            run.t_s[members[-1]],
            float(np.mean(run.perceived_tau_s[kept])),
            float(np.mean(run.geometric_tau_s[kept])),
            run.geometric_tau_s[members[-1]],
            float(kept.size),
        )
        for column, value in zip(columns, values, strict=True):
            column.append(float(value))
    arrays = [np.asarray(c, dtype=np.float64) for c in columns]
    return PooledTaus(
        t_start_s=arrays[0],
        t_end_s=arrays[1],
        perceived_tau_s=arrays[2],
        geometric_tau_s=arrays[3],
        geometric_end_tau_s=arrays[4],
        samples=arrays[5].astype(np.int64),
    )


def pool_sense_phases(
    run: TttRun, *, trim_fraction: float = 0.15, min_samples: int = _MIN_POOLED
) -> PooledTaus:
    """Pool each sense phase's perceived taus as Algorithm 1 does (``all_TTT``, thesis 5.2).

    The trimmed mean drops ``int(trim_fraction * n)`` samples at each end of the sorted taus;
    the geometric reference is the mean of eq. 3.2 over the fields that were kept.

    Args:
        run: A run with SPA (a continuous run has no sense phases and gives none).
        trim_fraction: In [0, 0.5).
        min_samples: Phases with fewer tracked samples give no value.

    Returns:
        One value per sense phase with enough samples, in time order.
    """
    fraction = check_fraction("pool_sense_phases", "trim_fraction", trim_fraction)
    count = check_count("pool_sense_phases", "min_samples", min_samples, low=1)
    return _pool(run, run.sense_index, trim_fraction=fraction, min_samples=count)


def pool_windows(
    run: TttRun,
    *,
    window_fields: int,
    trim_fraction: float = 0.15,
    min_samples: int = _MIN_POOLED,
) -> PooledTaus:
    """Pool consecutive windows of ``window_fields`` fields regardless of the motion.

    The control for :func:`pool_sense_phases`: the same averaging without the cycle, which
    separates what pooling alone gains from what sensing only on straight segments gains.
    """
    window = check_count("pool_windows", "window_fields", window_fields, low=1)
    fraction = check_fraction("pool_windows", "trim_fraction", trim_fraction)
    count = check_count("pool_windows", "min_samples", min_samples, low=1)
    labels = np.arange(run.size, dtype=np.int64) // window
    return _pool(run, labels, trim_fraction=fraction, min_samples=count)


def relative_error(perceived_s: npt.ArrayLike, geometric_s: npt.ArrayLike) -> FloatArray:
    """|tau_perceived - tau_geometric| / tau_geometric where both are finite and tau_g > 0.

    Returns:
        Shape (M,), the errors of the valid pairs only (never NaN or inf).
    """
    perceived = np.asarray(perceived_s, dtype=np.float64).reshape(-1)
    geometric = np.asarray(geometric_s, dtype=np.float64).reshape(-1)
    if perceived.shape != geometric.shape:
        msg = f"relative_error: shapes differ: {perceived.shape} and {geometric.shape}"
        raise ConfigError(msg)
    ok = np.isfinite(perceived) & np.isfinite(geometric) & (geometric > 0.0)
    with np.errstate(over="ignore"):  # a huge difference overflows; it is dropped below
        out = np.abs(perceived[ok] - geometric[ok]) / geometric[ok]
    return np.asarray(out[np.isfinite(out)], dtype=np.float64)


def held_errors(run: TttRun, pooled: PooledTaus) -> FloatArray:
    """Error of the latest pooled value (what the controller acts on) at every later field."""
    if pooled.size == 0:
        return np.empty(0)
    latest = np.searchsorted(pooled.t_end_s, run.t_s, side="right") - 1
    ok = latest >= 0
    return relative_error(pooled.perceived_tau_s[latest[ok]], run.geometric_tau_s[ok])

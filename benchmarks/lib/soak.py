"""Soak statistics: resident memory over time, gaps between commands, laps round a ring.

Pure functions of the samples (plus :func:`rss_mb`, which reads a process's memory), so that
``benchmarks/soak.py`` measures and this module only summarises; tests/benchmarks/test_soak.py
pins the summaries.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    import numpy.typing as npt

#: The issue's limits: resident memory grows less than this over the run (after the warm-up) ...
MEMORY_GROWTH_LIMIT_PCT = 10.0
#: ... and no command comes later than this many frame periods after the planned one.
GAP_LIMIT_PERIODS = 2.0


def rss_mb(pid: int | None = None) -> float:
    """Resident memory of a process (default this one) now, MB (2**20 bytes).

    psutil when it is installed, else Linux's ``/proc/<pid>/status`` (``VmRSS``, in kB).
    ``resource.getrusage`` only knows the peak of this process and its children, so it cannot
    show memory that grows and then falls, nor another process's.
    """
    try:
        import psutil  # type: ignore[import-untyped]  # noqa: PLC0415  # optional, no stubs
    except ImportError:
        path = Path("/proc") / ("self" if pid is None else str(pid)) / "status"
        for line in path.read_text(encoding="utf-8").splitlines():
            if line.startswith("VmRSS:"):
                return float(line.split()[1]) / 1024.0
        msg = f"{path}: no VmRSS line"
        raise OSError(msg) from None
    return float(psutil.Process(pid).memory_info().rss) / 2.0**20


def memory_summary(
    times_s: npt.ArrayLike, rss: npt.ArrayLike, *, warmup_s: float
) -> dict[str, Any]:
    """Growth of resident memory after a warm-up.

    The start is the first sample at or after ``warmup_s`` (the first sample if none is): the
    first seconds allocate the tracker's buffers, import lazily and fill caches, which is no
    leak. ``growth_pct`` compares the last sample with the start, ``max_growth_pct`` the
    largest; ``slope_mb_per_h`` is the least-squares slope over the samples from the start
    (0 with fewer than two), a short run's forecast of a long one.

    Args:
        times_s: Sample times, seconds, increasing.
        rss: Resident memory at those times, MB.
        warmup_s: Seconds not counted at the beginning.

    Returns:
        first_mb (the first sample, before the warm-up), start_mb, max_mb, end_mb, growth_pct,
        max_growth_pct, slope_mb_per_h, samples (from the start), start_t_s, within_limit
        (growth_pct below MEMORY_GROWTH_LIMIT_PCT).
    """
    t = np.asarray(times_s, dtype=np.float64)
    m = np.asarray(rss, dtype=np.float64)
    if t.shape != m.shape or t.size == 0:
        msg = f"memory_summary: expected equal non-empty samples, got {t.size} times, {m.size} MB"
        raise ValueError(msg)
    first_mb = float(m[0])
    after = np.flatnonzero(t >= warmup_s)
    first = int(after[0]) if after.size else 0
    t, m = t[first:], m[first:]
    start, end, peak = float(m[0]), float(m[-1]), float(m.max())
    slope = 0.0
    if t.size >= 2 and float(np.ptp(t)) > 0.0:
        slope = float(np.polyfit(t, m, 1)[0]) * 3600.0
    growth = 100.0 * (end - start) / start
    return {
        "first_mb": first_mb,
        "start_mb": start,
        "max_mb": peak,
        "end_mb": end,
        "growth_pct": growth,
        "max_growth_pct": 100.0 * (peak - start) / start,
        "slope_mb_per_h": slope,
        "samples": int(t.size),
        "start_t_s": float(t[0]),
        "within_limit": growth < MEMORY_GROWTH_LIMIT_PCT,
    }


def gap_summary(times_s: npt.ArrayLike, *, period_s: float) -> dict[str, Any]:
    """The intervals between consecutive commands, against the frame period.

    The Sense-Perceive-Act cycle answers every frame with a command (in a sense phase the last
    command stands, re-sent), so the planned interval is one frame period; a gap is how much
    longer than that an interval is. ``over_limit`` counts the intervals longer than the plan
    plus GAP_LIMIT_PERIODS periods (the issue's limit).

    Args:
        times_s: Times of the commands, seconds, in order (arrival or stamp).
        period_s: Frame period, seconds, > 0.

    Returns:
        count (of commands), period_s, median_s, p99_s, longest_s, longest_gap_periods (the
        longest interval minus the plan, in periods), over_limit, within_limit; None for the
        statistics with fewer than two commands.
    """
    t = np.asarray(times_s, dtype=np.float64)
    if not (math.isfinite(period_s) and period_s > 0.0):
        msg = f"gap_summary: period_s: expected seconds > 0, got {period_s!r}"
        raise ValueError(msg)
    out: dict[str, Any] = {"count": int(t.size), "period_s": period_s}
    if t.size < 2:
        return {**out, "median_s": None, "p99_s": None, "longest_s": None,
                "longest_gap_periods": None, "over_limit": 0, "within_limit": True}  # fmt: skip
    intervals = np.diff(t)
    longest = float(intervals.max())
    over = int(np.count_nonzero(intervals > period_s * (1.0 + GAP_LIMIT_PERIODS)))
    return {
        **out,
        "median_s": float(np.median(intervals)),
        "p99_s": float(np.percentile(intervals, 99)),
        "longest_s": longest,
        "longest_gap_periods": (longest - period_s) / period_s,
        "over_limit": over,
        "within_limit": over == 0,
    }


class LapCounter:
    """Laps round a centre point, from positions in order (counter-clockwise positive).

    Each step adds the change of the position's angle about the centre, wrapped to (-pi, pi]:
    exact as long as no step turns the angle by half a turn or more, which a robot on a ring
    at frame rate never does.

    Args:
        centre_xy_m: The ring's centre.
    """

    def __init__(self, centre_xy_m: tuple[float, float] = (0.0, 0.0)) -> None:
        self._cx, self._cy = centre_xy_m
        self._last: float | None = None
        self._last_xy: tuple[float, float] | None = None
        self.turned_rad = 0.0
        self.distance_m = 0.0

    def add(self, x_m: float, y_m: float) -> None:
        """One position."""
        angle = math.atan2(y_m - self._cy, x_m - self._cx)
        if self._last is not None and self._last_xy is not None:
            self.turned_rad += math.remainder(angle - self._last, math.tau)
            self.distance_m += math.hypot(x_m - self._last_xy[0], y_m - self._last_xy[1])
        self._last, self._last_xy = angle, (x_m, y_m)

    @property
    def laps(self) -> float:
        """Turns round the centre so far."""
        return self.turned_rad / math.tau


def nonfinite_count(values: npt.ArrayLike) -> int:
    """How many values are NaN or infinite."""
    return int(np.count_nonzero(~np.isfinite(np.asarray(values, dtype=np.float64))))

"""The pure summaries of benchmarks/soak.py (benchmarks/lib/soak.py): memory growth, gaps, laps.

The benchmark itself is measured, not tested; these pin the arithmetic its verdicts rest on.
"""

from __future__ import annotations

import importlib.util
import math
import os
import sys
from pathlib import Path
from typing import TYPE_CHECKING

import pytest

if TYPE_CHECKING:
    from types import ModuleType

PATH = Path(__file__).resolve().parents[2] / "benchmarks" / "lib" / "soak.py"


def _load() -> ModuleType:
    # benchmarks/ is not a package of the project: load the file itself.
    spec = importlib.util.spec_from_file_location("benchmarks_lib_soak", PATH)
    assert spec is not None
    assert spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


soak = _load()


def test_memory_growth_counts_from_the_first_sample_after_the_warm_up() -> None:
    # Warm-up 60 s: the start is the sample at t = 60 (200 MB), not the 100 MB of t = 0.
    # End 220 MB: growth (220 - 200) / 200 = 10 %, which is not below the 10 % limit.
    # Least squares through (60, 200), (90, 210), (120, 220): 1/3 MB/s = 1200 MB/h.
    out = soak.memory_summary([0, 30, 60, 90, 120], [100, 150, 200, 210, 220], warmup_s=60.0)
    assert out["first_mb"] == 100.0
    assert out["start_mb"] == 200.0
    assert out["end_mb"] == out["max_mb"] == 220.0
    assert out["growth_pct"] == pytest.approx(10.0)
    assert out["max_growth_pct"] == pytest.approx(10.0)
    assert out["slope_mb_per_h"] == pytest.approx(1200.0)
    assert (out["samples"], out["start_t_s"]) == (3, 60.0)
    assert out["within_limit"] is False


def test_memory_that_falls_back_is_within_the_limit_though_its_peak_was_not() -> None:
    # 100 -> peak 130 (+30 %) -> 105 (+5 %): the verdict is on the end, the peak is reported.
    out = soak.memory_summary([0, 10, 20], [100, 130, 105], warmup_s=0.0)
    assert out["growth_pct"] == pytest.approx(5.0)
    assert out["max_growth_pct"] == pytest.approx(30.0)
    assert out["within_limit"] is True


def test_a_run_shorter_than_the_warm_up_starts_at_its_first_sample() -> None:
    out = soak.memory_summary([0, 10], [100, 101], warmup_s=60.0)
    assert (out["start_mb"], out["samples"], out["start_t_s"]) == (100.0, 2, 0.0)
    single = soak.memory_summary([5], [80], warmup_s=0.0)
    assert (single["growth_pct"], single["slope_mb_per_h"]) == (0.0, 0.0)
    with pytest.raises(ValueError, match="2 times, 1 MB"):
        soak.memory_summary([0, 1], [1], warmup_s=0.0)


def test_gaps_are_intervals_beyond_one_frame_period() -> None:
    # Period 0.25 s (exact in binary): intervals 0.25, 0.25, 0.75, 0.25, 1.0. The longest,
    # 1.0 s, is 3 periods beyond the planned one; the limit is the plan plus 2 periods
    # (0.75 s): 0.75 is at it, not over, so only the 1.0 s interval counts.
    out = soak.gap_summary([0.0, 0.25, 0.5, 1.25, 1.5, 2.5], period_s=0.25)
    assert out["count"] == 6
    assert out["median_s"] == 0.25
    assert out["longest_s"] == 1.0
    assert out["longest_gap_periods"] == 3.0
    assert out["over_limit"] == 1
    assert out["within_limit"] is False
    steady = soak.gap_summary([0.0, 0.25, 0.5, 0.75], period_s=0.25)
    assert (steady["longest_gap_periods"], steady["over_limit"]) == (0.0, 0)
    assert steady["within_limit"] is True


def test_gaps_of_fewer_than_two_commands_and_a_bad_period() -> None:
    out = soak.gap_summary([1.0], period_s=0.25)
    assert (out["count"], out["longest_s"], out["over_limit"]) == (1, None, 0)
    with pytest.raises(ValueError, match="period_s"):
        soak.gap_summary([0.0, 1.0], period_s=0.0)


def test_laps_and_distance_round_a_square() -> None:
    # The corners of a 2 m square centred on (1, 1), counter-clockwise twice round: each step
    # turns the angle about the centre by +90 deg, so 8 steps are 2 laps, and 8 sides of 2 m.
    counter = soak.LapCounter((1.0, 1.0))
    corners = [(2.0, 0.0), (2.0, 2.0), (0.0, 2.0), (0.0, 0.0)]
    for x, y in [*corners, *corners, corners[0]]:
        counter.add(x, y)
    assert counter.laps == pytest.approx(2.0)
    assert counter.distance_m == pytest.approx(16.0)
    backwards = soak.LapCounter((1.0, 1.0))
    for x, y in [*reversed(corners), corners[-1]]:
        backwards.add(x, y)
    assert backwards.laps == pytest.approx(-1.0)  # clockwise


def test_nonfinite_count() -> None:
    assert soak.nonfinite_count([1.0, math.nan, math.inf, -math.inf, 0.0]) == 3
    assert soak.nonfinite_count([]) == 0


@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="Linux /proc")
def test_rss_from_proc_agrees_with_psutil(monkeypatch: pytest.MonkeyPatch) -> None:
    with_psutil = soak.rss_mb(os.getpid())
    monkeypatch.setitem(sys.modules, "psutil", None)  # import psutil now raises ImportError
    from_proc = soak.rss_mb(os.getpid())
    assert from_proc > 10.0  # a Python process with numpy imported
    assert from_proc == pytest.approx(with_psutil, rel=0.1)

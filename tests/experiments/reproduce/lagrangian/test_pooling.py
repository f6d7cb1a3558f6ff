"""Pooling a run's perceived taus per sense phase or window, and the relative errors."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from taunav.errors import ConfigError
from taunav.experiments.reproduce.lagrangian.pooling import (
    pool_sense_phases,
    pool_windows,
    relative_error,
)
from taunav.experiments.reproduce.lagrangian.ttt import SpaTiming, TttPath, TttRun


def _synthetic_run(perceived: list[float], geometric: list[float], labels: list[int]) -> TttRun:
    n = len(perceived)
    zeros = np.zeros(n)
    return TttRun(
        path=TttPath.STRAIGHT,
        spa=SpaTiming(),
        t_s=np.arange(1, n + 1) / 10.0,
        x_m=zeros,
        y_m=zeros,
        theta_rad=zeros,
        yaw_rate_radps=zeros,
        geometric_tau_s=np.asarray(geometric, dtype=np.float64),
        perceived_tau_s=np.asarray(perceived, dtype=np.float64),
        sense_index=np.asarray(labels, dtype=np.int64),
        offset_px=zeros,
    )


def test_pooling_pins() -> None:
    # Phase 0 holds 7 tracked samples: int(0.15 * 7) = 1 is trimmed at each end (Listing 5.1),
    # so 100 and 0.5 go and the mean of 1..5 is 3; the geometric reference is the mean over
    # the same kept fields: (10 + 20 + 30 + 40 + 50) / 5 = 30. Phase 1 has one NaN and 3
    # samples (no trim): mean 2, geometric (1 + 2 + 3) / 3 = 2. Phase 2 has 2 samples: dropped.
    run = _synthetic_run(
        [1, 2, 100, 3, 4, 0.5, 5, math.nan, 9, 2, 3, 1, 7, 7, 8],
        [10, 20, 99, 30, 40, 77, 50, 5, 8, 2, 3, 1, 6, 6, 6],
        [0, 0, 0, 0, 0, 0, 0, -1, -1, 1, 1, 1, 1, 2, 2],
    )
    run = dataclasses.replace(run, perceived_tau_s=run.perceived_tau_s.copy())
    run.perceived_tau_s[12] = math.nan
    pooled = pool_sense_phases(run)
    assert pooled.size == 2
    np.testing.assert_allclose(pooled.perceived_tau_s, [3.0, 2.0])
    np.testing.assert_allclose(pooled.geometric_tau_s, [30.0, 2.0])
    np.testing.assert_allclose(pooled.geometric_end_tau_s, [50.0, 6.0])
    np.testing.assert_allclose(pooled.t_start_s, [0.1, 1.0])
    np.testing.assert_allclose(pooled.t_end_s, [0.7, 1.3])
    assert pooled.samples.tolist() == [5, 3]
    # Windows of 5 fields regardless of labels: [1, 2, 100, 3, 4] (no trim) -> 22, and so on.
    windows = pool_windows(run, window_fields=5)
    assert windows.perceived_tau_s[0] == pytest.approx(22.0)
    with pytest.raises(ConfigError, match="window_fields"):
        pool_windows(run, window_fields=0)


def test_relative_error_pin_and_filtering() -> None:
    # |3 - 2| / 2 = 0.5; NaN perceived, inf and non-positive geometric are left out.
    out = relative_error([3.0, math.nan, 1.0, 1.0, 4.0], [2.0, 1.0, math.inf, 0.0, 4.0])
    np.testing.assert_allclose(out, [0.5, 0.0])
    # (1e308 + 1e308) / 1e-10 overflows: dropped, not returned as inf.
    assert relative_error([-1e308, 1.0], [1e308, 1.0]).tolist() == [0.0]
    with pytest.raises(ConfigError, match="shapes differ"):
        relative_error([1.0], [1.0, 2.0])


@given(
    st.lists(
        st.tuples(
            st.floats(allow_nan=True, allow_infinity=True),
            st.floats(allow_nan=True, allow_infinity=True),
        ),
        max_size=30,
    )
)
def test_relative_error_is_always_finite(pairs: list[tuple[float, float]]) -> None:
    perceived = [p for p, _ in pairs]
    geometric = [g for _, g in pairs]
    out = relative_error(perceived, geometric)
    assert out.shape[0] <= len(pairs)
    assert np.all(np.isfinite(out))
    assert np.all(out >= 0.0)

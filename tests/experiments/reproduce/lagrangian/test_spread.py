"""The spread of the region tau error per N, its power law, and the pipeline's smallest N."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from taunav.errors import ConfigError
from taunav.experiments.reproduce.lagrangian.density import DensitySamples
from taunav.experiments.reproduce.lagrangian.spread import (
    fit_power_law,
    pipeline_min_features,
    spread_by_size,
)
from taunav.perception import TauFilterConfig


def test_power_law_pin() -> None:
    # y = 3 n^-1/2 (group 1) and y = 5 n^-1/2 (group 2): slope -1/2, scales 3 and 5, exact.
    n = np.array([1.0, 4.0, 16.0, 1.0, 4.0, 64.0])
    group = np.array([1.0, 1.0, 1.0, 2.0, 2.0, 2.0])
    y = np.where(group == 1.0, 3.0, 5.0) / np.sqrt(n)
    fit = fit_power_law(n, y, groups=group)
    assert fit.slope == pytest.approx(-0.5, abs=1e-12)
    assert fit.slope_stderr == pytest.approx(0.0, abs=1e-9)
    np.testing.assert_allclose(np.exp(fit.intercepts), [3.0, 5.0], rtol=1e-12)
    assert fit.predict(100.0, 2.0) == pytest.approx(0.5)
    with pytest.raises(ConfigError, match="unknown group"):
        fit.predict(1.0, 3.0)
    with pytest.raises(ConfigError, match="positive finite"):
        fit_power_law([1.0, 2.0], [1.0, -1.0])
    with pytest.raises(ConfigError, match="cannot fit"):
        fit_power_law([2.0, 2.0, 2.0], [1.0, 2.0, 3.0])


@settings(max_examples=40, deadline=None)
@given(
    st.floats(min_value=-2.0, max_value=1.0),
    st.lists(st.floats(min_value=-3.0, max_value=3.0), min_size=1, max_size=4),
)
def test_power_law_recovers_any_exponent(slope: float, scales: list[float]) -> None:
    n = np.tile(np.array([1.0, 2.0, 8.0, 32.0]), len(scales))
    group = np.repeat(np.arange(len(scales), dtype=np.float64), 4)
    y = np.exp(np.asarray(scales)[group.astype(int)]) * n**slope
    assert fit_power_law(n, y, groups=group).slope == pytest.approx(slope, abs=1e-9)


def _samples(rows: list[tuple[float, int, int, float, bool]]) -> DensitySamples:
    density, region, n, error, full = (np.asarray(c) for c in zip(*rows, strict=True))
    return DensitySamples(
        density=density.astype(np.float64),
        region=region.astype(np.int64),
        field=np.arange(len(rows), dtype=np.int64),
        n_features=n.astype(np.int64),
        n_region=np.full(len(rows), 50, dtype=np.int64),
        error=error.astype(np.float64),
        full=full.astype(np.bool_),
        region_names=("left", "right"),
        densities=np.unique(density).astype(np.float64),
        wrong_match_fraction=np.zeros(1),
        features_per_field=np.zeros(1),
        feature_error_median=np.zeros(1),
    )


def test_spread_removes_each_regions_bias() -> None:
    # n = 1: region 0 errors 0.1 +- 0.2, region 1 errors -0.3 +- 0.2: spread 0.2 about each
    # region's mean; the RMS keeps the bias: sqrt(mean of 0.3^2, 0.1^2, 0.1^2, 0.5^2) = sqrt(0.09).
    rows = [(0.05, 0, 1, 0.3, False), (0.05, 0, 1, -0.1, False)] * 10
    rows += [(0.05, 1, 1, -0.1, False), (0.05, 1, 1, -0.5, False)] * 10
    rows += [(0.05, 1, 50, 9.0, True)] * 30  # a full set whose n is no subset size: left out
    spread = spread_by_size(_samples(rows))
    assert spread.n_features.tolist() == [1]
    assert spread.spread[0] == pytest.approx(0.2)
    assert spread.rms[0] == pytest.approx(math.sqrt(0.09))
    assert spread.samples.tolist() == [40]


def test_pipeline_min_features() -> None:
    # Defaults (trim 0.15, min_count 10): n = 12 keeps 12 - 2 int(1.8) = 10; n = 11 keeps 9.
    assert pipeline_min_features(TauFilterConfig()) == 12
    assert pipeline_min_features(TauFilterConfig(trim_fraction=0.0, min_count=10)) == 10
    assert pipeline_min_features(TauFilterConfig(min_count=1)) == 1
    # trim 0.3, min 5: kept(n) = n - 2 int(0.3 n) is 5 at n = 9 but 4 at n = 10, then 5, 6, 5,
    # ... >= 5 from n = 11 on: the threshold is 11, not the first n that passes.
    assert pipeline_min_features(TauFilterConfig(trim_fraction=0.3, min_count=5)) == 11

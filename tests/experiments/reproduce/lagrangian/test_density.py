"""The measured appendix A: configuration, the Bernoulli corridor, the measured rows."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from taunav.errors import ConfigError
from taunav.experiments.reproduce.lagrangian.density import (
    DensityConfig,
    bernoulli_corridor,
    measure_density,
)
from taunav.sim import CameraConfig


def test_density_config_names_the_bad_field() -> None:
    with pytest.raises(ConfigError, match=r"DensityConfig\.densities"):
        DensityConfig(densities=(0.05, 1.5))
    with pytest.raises(ConfigError, match=r"DensityConfig\.lateral_offset_m"):
        DensityConfig(lateral_offset_m=1.5)
    with pytest.raises(ConfigError, match=r"DensityConfig\.subset_sizes"):
        DensityConfig(subset_sizes=(4, 2))
    with pytest.raises(ConfigError, match=r"DensityConfig\.regions.*'centre'"):
        DensityConfig(regions=("middle",))


TINY = DensityConfig(
    densities=(0.05,),
    frames=4,
    camera=CameraConfig(width_px=188, height_px=120),
    subset_sizes=(1, 2, 4),
)


def test_bernoulli_corridor_geometry() -> None:
    world = bernoulli_corridor(0.03, half_width_m=1.5, length_m=10.0, lateral_offset_m=0.4)
    xs = sorted(point[0] for wall in world.walls for point in wall.points)
    assert xs == [-1.5, -1.5, 1.5, 1.5]
    assert {wall.texture.p for wall in world.walls} == {0.03}
    assert (world.start.x_m, world.start.y_m) == (0.4, -4.0)
    assert world.goal is None


def test_measure_density_rows_are_consistent_and_deterministic() -> None:
    a = measure_density(TINY)
    b = measure_density(TINY)
    np.testing.assert_array_equal(a.error, b.error)
    assert a.error.size > 0
    assert np.all(np.isfinite(a.error))
    assert np.all(a.n_features <= a.n_region)
    np.testing.assert_array_equal(a.full, a.n_features == a.n_region)
    assert set(a.region.tolist()) <= set(range(len(TINY.regions)))
    assert a.features_per_field[0] > 10
    assert 0.0 <= a.wrong_match_fraction[0] < 0.05
    # A different seed draws other subsets (and textures).
    c = measure_density(dataclasses.replace(TINY, seed=1))
    assert c.error.size != a.error.size or not np.array_equal(c.error, a.error)

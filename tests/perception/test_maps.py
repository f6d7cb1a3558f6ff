"""FlowMaps: region statistics, heat-map cells, keypoint decimation and histograms, pinned."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from taunav.errors import ConfigError, InputError
from taunav.perception.maps import FlowMaps, MapConfig
from taunav.perception.roi import Region, RoiLayout, TauFilterConfig
from taunav.types import FlowField

HALVES = RoiLayout((Region("left", 0.0, 0.0, 0.5, 1.0), Region("right", 0.5, 0.0, 1.0, 1.0)))
NO_TRIM = TauFilterConfig(trim_fraction=0.0, min_count=1)


def field(xy: list[tuple[float, float]], v: list[tuple[float, float]], stamp_s: float = 1.0
          ) -> FlowField:  # fmt: skip
    x, y = np.array(xy, dtype=np.float64).T
    vx, vy = np.array(v, dtype=np.float64).T
    return FlowField(width_px=100, height_px=100, dt_s=0.1, x_px=x, y_px=y, vx_pxps=vx,
                     vy_pxps=vy, stamp_s=stamp_s)  # fmt: skip


XY = [(10.0, 20.0), (20.0, 30.0), (80.0, 40.0)]
V = [(-10.0, 0.0), (-20.0, 0.0), (30.0, 40.0)]


def test_region_stats_pinned() -> None:
    maps = FlowMaps(HALVES, tau=NO_TRIM, config=MapConfig(grid_cols=2, grid_rows=2))
    maps.add(field(XY, V))
    maps.add(field(XY, V, stamp_s=2.0))
    result = maps.result()
    left, right = result.regions
    assert result.frames == 2
    assert result.principal_point_px == (49.5, 49.5)  # ((W - 1) / 2, (H - 1) / 2)
    # Left: two features per frame with |v| 10 and 20 -> mean 15, mean vector (-15, 0).
    assert (left.features, left.features_per_frame) == (4, 2.0)
    assert left.flow_mean_pxps == pytest.approx(15.0)
    assert left.flow_vector_pxps == pytest.approx((-15.0, 0.0))
    # Right: |(30, 40)| = 50.
    assert right.flow_mean_pxps == pytest.approx(50.0)
    # tau = |p - c| / |v|: hypot(-39.5, -29.5) / 10 and hypot(-29.5, -19.5) / 20, twice each.
    taus = [math.hypot(39.5, 29.5) / 10.0, math.hypot(29.5, 19.5) / 20.0]
    assert left.tau_mean_s == pytest.approx(sum(taus) / 2.0)
    assert left.tau_spread_s == pytest.approx(abs(taus[0] - taus[1]) / 2.0)
    assert (left.tau_samples, left.tau_count) == (4, 4)
    assert right.tau_mean_s == pytest.approx(math.hypot(30.5, 9.5) / 50.0)
    # Cells of 50 x 50 px: (10, 20) and (20, 30) in the top-left, (80, 40) in the top-right.
    assert result.cell_px == (50.0, 50.0)
    np.testing.assert_array_equal(result.density, [[2.0, 1.0], [0.0, 0.0]])
    assert result.cell_flow_pxps[0, 0] == pytest.approx(15.0)
    assert np.isnan(result.cell_flow_pxps[1, 0])
    # Histograms: every |v| and tau inside the default edges, counted once per feature.
    assert result.flow_hist.sum(axis=1).tolist() == [4.0, 2.0]
    assert result.tau_hist.sum(axis=1).tolist() == [4.0, 2.0]
    assert result.flow_outside.sum() == 0.0


def test_missing_values_are_null_in_json() -> None:
    maps = FlowMaps(HALVES, tau=TauFilterConfig(min_count=10))
    maps.add(field(XY, V))
    document = maps.result().to_json()
    text = json.dumps(document, allow_nan=False)  # raises on a NaN
    left = json.loads(text)["regions"][0]
    # 2 samples < min_count 10: no mean, no spread; the median of the 2 is still defined.
    assert left["tau_mean_s"] is None
    assert left["tau_spread_s"] is None
    assert left["tau_median_s"] is not None
    assert json.loads(text)["heatmap"]["flow_mean_pxps"][-1][0] is None


def test_empty_input_gives_zero_counts() -> None:
    result = FlowMaps(HALVES).result()
    assert result.frames == 0
    assert all(r.features == 0 and math.isnan(r.flow_mean_pxps) for r in result.regions)
    json.dumps(result.to_json(), allow_nan=False)


def test_keypoints_decimate_to_every_2k_th_feature_however_they_arrive() -> None:
    xy = [(float(10 + i), 50.0) for i in range(8)]
    v = [(-1.0, 0.0)] * 8
    config = MapConfig(max_keypoints=3)
    one = FlowMaps(HALVES, config=config)
    one.add(field(xy, v))
    split = FlowMaps(HALVES, config=config)
    split.add(field(xy[:5], v[:5]))
    split.add(field(xy[5:], v[5:]))
    # 8 features > 3: stride 2 keeps indices 0, 2, 4, 6 (still > 3), stride 4 keeps 0 and 4.
    for maps in (one, split):
        result = maps.result()
        assert result.keypoint_stride == 4
        assert result.keypoints[:, 0].tolist() == [10.0, 14.0]


def test_bad_input_and_config() -> None:
    maps = FlowMaps(HALVES)
    maps.add(field(XY, V))
    other = FlowField(width_px=50, height_px=100, dt_s=0.1, x_px=np.zeros(1), y_px=np.zeros(1),
                      vx_pxps=np.ones(1), vy_pxps=np.zeros(1), stamp_s=2.0)  # fmt: skip
    with pytest.raises(InputError, match="50x100 flow field after 100x100"):
        maps.add(other)
    with pytest.raises(InputError, match="expected a FlowField"):
        maps.add("field")  # type: ignore[arg-type]
    with pytest.raises(ConfigError, match=r"MapConfig\.grid_cols"):
        MapConfig(grid_cols=0)
    with pytest.raises(ConfigError, match="flow_min_pxps < flow_max_pxps"):
        MapConfig(flow_min_pxps=10.0, flow_max_pxps=1.0)
    with pytest.raises(InputError, match="no region 'centre'"):
        maps.result().region("centre")

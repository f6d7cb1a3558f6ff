"""The maps node's core (taunav.ros.nodes.maps): window, rate, pins of density and histogram."""

from __future__ import annotations

import math

import numpy as np
import pytest

from taunav.errors import ConfigError
from taunav.perception.roi import LayoutPreset
from taunav.ros.convert import OpticalFlowData, image_to_array
from taunav.ros.nodes.maps import MapsCore, MapsOptions, maps_specs
from tests.ros.nodes.support import Log

# 240x150 px on the default 24x15 grid: every cell is 10x10 px.
W, H = 240, 150


def flow(stamp_s: float, points: list[tuple[float, float, float, float]]) -> OpticalFlowData:
    """An OpticalFlow of (x, y, vx, vy) features."""
    x, y, vx, vy = (np.array(c, dtype=np.float32) for c in zip(*points, strict=True))
    return OpticalFlowData(stamp_s=stamp_s, frame_id="cam", height=H, width=W, dt=1 / 30,
                           x=x, y=y, vx=vx, vy=vy)  # fmt: skip


def test_features_at_known_positions_give_their_density_in_their_cells() -> None:
    core = MapsCore(log=Log())
    # Cells use pixel centres: column floor((x + 0.5) / 10), row floor((y + 0.5) / 10).
    # (14.5, 24.5) -> row 2, column 1, three features a frame; (4.5, 4.5) -> row 0, column 0,
    # one a frame. Two frames: density = features / frames = 3 and 1, zero elsewhere.
    points = [(14.5, 24.5, 1.0, 0.0)] * 3 + [(4.5, 4.5, 1.0, 0.0)]
    core.on_flow(flow(10.0, points))
    core.on_flow(flow(10.1, points))
    result = core.maps()
    assert result.frames == 2
    assert result.density[2, 1] == 3.0
    assert result.density[0, 0] == 1.0
    assert result.density.sum() == 4.0


def test_a_flow_field_of_known_magnitudes_gives_known_histogram_counts() -> None:
    core = MapsCore(log=Log())
    # Edges: 50 log bins over [0.1, 1e4] px/s, ten a decade: bin k spans 10^(k/10 - 1).
    # |v| = 1.5 (0.9, 1.2): log10 1.5 = 0.176 -> bin floor(11.76) = 11; |v| = 150 (90, 120):
    # log10 150 = 2.176 -> bin 31. All at (120, 60), inside the centre region only
    # (x/W = 0.50 in [0.458, 0.542], y/H = 0.40 in [0.25, 0.5]).
    points = [(120.0, 60.0, 0.9, 1.2)] * 4 + [(120.0, 60.0, 90.0, 120.0)] * 2
    core.on_flow(flow(10.0, points))
    result = core.maps()
    centre = [r.name for r in result.regions].index("centre")
    counts = result.flow_hist[centre]
    assert counts[11] == 4.0
    assert counts[31] == 2.0
    assert counts.sum() == 6.0
    others = np.delete(result.flow_hist, centre, axis=0)
    assert others.sum() == 0.0


def test_the_window_keeps_the_last_window_s_seconds_of_stamps() -> None:
    core = MapsCore(options=MapsOptions(window_s=1.0), log=Log())
    for k in range(30):
        core.on_flow(flow(10.0 + 0.1 * k, [(50.0, 50.0, 1.0, 0.0)]))
    # Newest 12.9 s: fields with stamps > 11.9 s stay, 12.0 ... 12.9: ten of them.
    assert core.maps().frames == 10


def test_images_come_at_most_once_a_period_and_only_after_new_flow() -> None:
    core = MapsCore(options=MapsOptions(period_s=1.0, width_px=320), log=Log())
    assert core.on_tick(0.0) is None  # nothing received yet
    core.on_flow(flow(10.0, [(50.0, 50.0, 5.0, 0.0)]))
    first = core.on_tick(0.0)
    assert first is not None
    core.on_flow(flow(10.1, [(150.0, 100.0, 50.0, 20.0)] * 20))
    assert core.on_tick(0.99) is None  # within the period
    second = core.on_tick(1.0)
    assert second is not None
    assert core.on_tick(5.0) is None  # no new flow since
    for images in (first, second):
        for image in (images.keypoint_map, images.flow_histogram):
            assert image.encoding == "rgb8"
            assert image.width == 320
            assert image.step == 3 * image.width
            assert len(image.data) == image.height * image.step
            assert image.frame_id == "cam"
    assert first.keypoint_map.stamp_s == 10.0
    assert second.keypoint_map.stamp_s == pytest.approx(10.1)
    # New features elsewhere, with other magnitudes: both pictures change.
    assert first.keypoint_map.data != second.keypoint_map.data
    assert first.flow_histogram.data != second.flow_histogram.data
    # In colour: the regions are drawn in matplotlib's cycle (not gray).
    rgb = np.frombuffer(second.keypoint_map.data, np.uint8).reshape(-1, 320, 3).astype(int)
    assert np.abs(rgb[..., 0] - rgb[..., 2]).max() > 100
    assert image_to_array(second.flow_histogram).shape[:2] == (second.flow_histogram.height, 320)


def test_a_clock_that_went_back_starts_a_new_period_and_bad_ticks_are_logged() -> None:
    log = Log()
    core = MapsCore(options=MapsOptions(width_px=320), log=log)
    core.on_flow(flow(10.0, [(50.0, 50.0, 5.0, 0.0)]))
    assert core.on_tick(100.0) is not None
    core.on_flow(flow(10.1, [(50.0, 50.0, 5.0, 0.0)]))
    assert core.on_tick(math.nan) is None
    assert any("not a finite time" in line for line in log)
    assert core.on_tick(3.0) is not None  # a simulator reset: time 3 after 100


def test_bad_stamps_sizes_and_restarts() -> None:
    log = Log()
    core = MapsCore(log=log)
    core.on_flow(flow(10.0, [(50.0, 50.0, 5.0, 0.0)]))
    core.on_flow(flow(10.0, [(50.0, 50.0, 5.0, 0.0)]))  # repeated stamp: ignored
    assert core.frames == 1
    assert any("not after the previous" in line for line in log)
    one = np.ones(1, dtype=np.float32)
    other = OpticalFlowData(stamp_s=10.2, frame_id="cam", height=60, width=80, dt=0.1,
                            x=one, y=one, vx=one, vy=0 * one)  # fmt: skip
    core.on_flow(other)  # another image size: the maps start over
    assert core.frames == 1
    assert core.maps().width_px == 80
    core.on_flow(flow(1.0, [(50.0, 50.0, 5.0, 0.0)]))  # 9 s back: a clock restart
    assert (core.frames, core.maps().width_px) == (1, W)
    assert any("start over" in line for line in log)


def test_parameters_apply_all_or_none_and_name_the_key() -> None:
    core = MapsCore(log=Log())
    core.apply({"maps.period_s": 0.5, "layout": "eight", "tau.min_count": 3})
    assert core.options.period_s == 0.5
    assert core.run_config.layout is LayoutPreset.EIGHT
    assert len(core.maps().regions) == 8
    with pytest.raises(ConfigError, match=r"maps\.period_s"):
        core.apply({"maps.period_s": 0.01, "layout": "reference"})
    with pytest.raises(ConfigError, match=r"maps\.grid_cols"):
        core.apply({"maps.grid_cols": 0})
    with pytest.raises(ConfigError, match=r"did you mean 'maps\.window_s'"):
        core.apply({"maps.window": 2.0})
    with pytest.raises(ConfigError, match=r"unknown parameter 'spa\.alpha_s'"):
        core.apply({"spa.alpha_s": 0.3})  # a controller key: not this node's
    assert (core.options.period_s, core.run_config.layout) == (0.5, LayoutPreset.EIGHT)
    values = core.parameter_values()
    assert set(values) == {s.name for s in maps_specs()}
    assert values["maps.period_s"] == 0.5


def test_the_specs_are_the_options_then_layout_and_tau() -> None:
    names = [s.name for s in maps_specs()]
    assert names[:7] == ["maps.period_s", "maps.window_s", "maps.width_px", "maps.grid_cols",
                         "maps.grid_rows", "maps.bins", "maps.max_keypoints"]  # fmt: skip
    assert names[7] == "layout"
    assert all(n.startswith("tau.") for n in names[8:])
    specs = {s.name: s for s in maps_specs()}
    assert specs["maps.period_s"].default == 1.0
    assert "seconds" in specs["maps.period_s"].description

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from taunav.errors import InputError
from taunav.perception import (
    LayoutPreset,
    RoiLayout,
    TauAccumulator,
    TauFilterConfig,
    region_taus_from_flow,
    roi_taus_from_flow,
)
from taunav.types import FlowField

from .synth import expansion_field

WIDTH, HEIGHT = 752, 480
CX, CY = (WIDTH - 1) / 2, (HEIGHT - 1) / 2


def left_field(taus_s, *, stamp_s: float) -> FlowField:
    """Features in the left region with |tau| exactly ``taus_s``: |p| = 100 px, |v| = 100 / tau.

    Column CX - 100 = 275.5 has x + 0.5 in [188, 313.3) (left: 3/12 to 5/12 of 752) and row CY =
    239.5 has y + 0.5 in [40, 280) (1/12 to 7/12 of 480).
    """
    taus = np.asarray(taus_s, dtype=np.float64)
    return FlowField(
        width_px=WIDTH,
        height_px=HEIGHT,
        dt_s=0.02,
        x_px=np.full(taus.size, CX - 100.0),  # column 275.5: far_left is x + 0.5 < 188
        y_px=np.full(taus.size, CY),
        vx_pxps=-100.0 / taus,
        vy_pxps=np.zeros(taus.size),
        stamp_s=stamp_s,
    )


def test_pools_samples_over_frames_before_trimming():
    # Frame 1: ten taus of 1.0; frame 2: ten of 3.0. Pooled: 20 samples, trim 3 per end -> seven
    # 1.0 and seven 3.0 remain -> mean 2.0, count 14. Each frame alone would trim 1 per end.
    acc = TauAccumulator()
    acc.add(left_field([1.0] * 10, stamp_s=0.1))
    acc.add(left_field([3.0] * 10, stamp_s=0.2))
    assert acc.n_frames == 2
    result = acc.result()
    assert result.left == pytest.approx(2.0)
    assert result.counts == (0, 14, 0, 0, 0)
    assert result.stamp_s == 0.2


def test_early_window_gets_its_own_harsher_trim():
    # early_window_s = 0.15: frames stamped 0.0 and 0.1 are early (< 0.15 after the first),
    # the frame at 0.2 is not. Early samples: 10 x 1.0 + 10 x 9.0 (20 values), trim 0.3 ->
    # int(6.0) = 6 dropped per end: 4 x 1.0 and 4 x 9.0 remain. Late: 10 x 2.0, trim 0.15 ->
    # int(1.5) = 1 per end: 8 x 2.0 remain.
    # Pooled 16 values: (4 * 1 + 4 * 9 + 8 * 2) / 16 = 56 / 16 = 3.5.
    config = TauFilterConfig(early_window_s=0.15, early_trim_fraction=0.3)
    acc = TauAccumulator(config=config)
    acc.add(left_field([1.0] * 10, stamp_s=0.0))
    acc.add(left_field([9.0] * 10, stamp_s=0.1))
    acc.add(left_field([2.0] * 10, stamp_s=0.2))
    regions = acc.result_regions()
    assert regions["left"] == pytest.approx(3.5)
    assert regions.count("left") == 16
    assert regions.n_samples[1] == 30
    # Without the early window all 30 are trimmed together: int(4.5) = 4 per end ->
    # 6 x 1.0, 10 x 2.0, 6 x 9.0 remain -> (6 + 20 + 54) / 22.
    plain = TauAccumulator()
    for taus, stamp in (([1.0] * 10, 0.0), ([9.0] * 10, 0.1), ([2.0] * 10, 0.2)):
        plain.add(left_field(taus, stamp_s=stamp))
    assert plain.result().left == pytest.approx(80.0 / 22.0)


def test_reset_and_empty_window():
    acc = TauAccumulator()
    empty = acc.result()
    assert np.isnan(empty.as_array()).all()
    assert empty.counts == (0, 0, 0, 0, 0)
    acc.add(left_field([1.0] * 20, stamp_s=1.0))
    acc.reset()
    assert acc.n_frames == 0
    assert np.isnan(acc.result().as_array()).all()


def test_single_frame_function_equals_a_one_frame_window():
    rng = np.random.default_rng(7)
    x, y = rng.uniform(0, WIDTH - 1, 800), rng.uniform(0, HEIGHT - 1, 800)
    field = expansion_field(x, y, tau_s=2.5, width_px=WIDTH, height_px=HEIGHT)
    acc = TauAccumulator(RoiLayout.preset(LayoutPreset.STRIPS), principal_point_px=(CX, CY))
    acc.add(field)
    direct = roi_taus_from_flow(
        field, layout=RoiLayout.preset("strips"), principal_point_px=(CX, CY)
    )
    assert acc.result() == direct
    np.testing.assert_allclose(direct.as_array(), 2.5)


def test_add_rejects_what_is_not_a_flow_field():
    with pytest.raises(InputError, match="FlowField"):
        TauAccumulator().add({"x": [1.0]})  # type: ignore[arg-type]
    with pytest.raises(InputError, match="principal_point_px"):
        TauAccumulator(principal_point_px=(math.nan, 0.0))


finite_or_not = st.floats(allow_nan=True, allow_infinity=True, width=64)
positions = st.floats(-50.0, 150.0)


@settings(max_examples=120, deadline=None)
@given(n_frames=st.integers(1, 3), data=st.data())
def test_property_no_nan_inf_and_counts_add_up(n_frames, data):
    width, height = 96, 72
    acc = TauAccumulator(config=TauFilterConfig(min_count=3, early_window_s=0.05))
    total = 0
    for k in range(n_frames):
        n = data.draw(st.integers(0, 60))
        x = data.draw(hnp.arrays(np.float64, n, elements=positions))
        y = data.draw(hnp.arrays(np.float64, n, elements=positions))
        vx = data.draw(hnp.arrays(np.float64, n, elements=finite_or_not))
        vy = data.draw(hnp.arrays(np.float64, n, elements=finite_or_not))
        field = FlowField(
            width_px=width, height_px=height, dt_s=0.04, x_px=x, y_px=y, vx_pxps=vx,
            vy_pxps=vy, stamp_s=0.04 * k,
        )  # fmt: skip
        acc.add(field)
        total += n
        single = region_taus_from_flow(field)
        # The reference regions are disjoint: every feature is dropped, outside, or in one.
        assert sum(single.n_samples) + single.n_outside + single.n_dropped == n
        for count, n_in in zip(single.counts, single.n_samples, strict=True):
            assert count == n_in - 2 * int(0.15 * n_in)
    regions = acc.result_regions()
    assert sum(regions.n_samples) + regions.n_outside + regions.n_dropped == total
    assert not np.isinf(regions.tau_s).any()
    finite = regions.tau_s[~np.isnan(regions.tau_s)]
    assert (finite >= 0).all()
    for tau, count in zip(regions.tau_s, regions.counts, strict=True):
        assert math.isnan(tau) == (count < 3)
    roi = acc.result()
    assert not np.isinf(roi.as_array()).any()


def test_spread_is_the_std_of_the_samples_the_tau_averages():
    # Twenty taus 1, 2, ..., 20 s; the default 15 % trim drops int(0.15 * 20) = 3 per end, so
    # 4..17 remain: mean 10.5 s and population std sqrt((14**2 - 1) / 12) = sqrt(16.25) s.
    # Regions without samples have no spread.
    result = roi_taus_from_flow(left_field(np.arange(1.0, 21.0), stamp_s=0.1))
    assert result.left == pytest.approx(10.5)
    assert result.counts[1] == 14
    assert result.spreads_s[1] == pytest.approx(math.sqrt(16.25))
    assert all(math.isnan(result.spreads_s[i]) for i in (0, 2, 3, 4))


def test_spread_of_a_region_below_the_count_is_missing_like_its_tau():
    # Five samples are below min_count (10): the tau is missing, so is its spread.
    result = roi_taus_from_flow(left_field([1.0, 2.0, 3.0, 4.0, 5.0], stamp_s=0.1))
    assert math.isnan(result.left)
    assert math.isnan(result.spreads_s[1])

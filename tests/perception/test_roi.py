from __future__ import annotations

import math

import numpy as np
import pytest

from taunav.errors import ConfigError, InputError
from taunav.perception import (
    LayoutPreset,
    Region,
    RegionTaus,
    RoiLayout,
    TauFilterConfig,
    region_taus_from_flow,
    roi_taus_from_flow,
    trim_sorted,
    trimmed_mean,
)
from taunav.types import REGION_NAMES, FlowField, RoiTaus

from .synth import expansion_field


def test_reference_layout_is_the_design_rectangles():
    layout = RoiLayout.reference()
    assert layout.names == REGION_NAMES
    edges = {r.name: (r.x0, r.y0, r.x1, r.y1) for r in layout.regions}
    assert edges["far_left"] == pytest.approx((0.0, 0.0, 0.25, 0.625))
    assert edges["left"] == pytest.approx((0.25, 1 / 12, 5 / 12, 7 / 12))
    assert edges["centre"] == pytest.approx((5.5 / 12, 0.25, 6.5 / 12, 0.5))
    assert edges["right"] == pytest.approx((7 / 12, 1 / 12, 0.75, 7 / 12))
    assert edges["far_right"] == pytest.approx((0.75, 0.0, 1.0, 0.625))


def test_features_on_boundaries_follow_the_half_open_pixel_centre_rule():
    # W = H = 1200. far_left holds x + 0.5 in [0, 300), left holds [300, 500) (5/12 W); rows of
    # left: y + 0.5 in [100, 700). So x = 299.5 sits exactly on the far_left|left edge and goes
    # to left; x = 299.49 stays in far_left. The right image edge x + 0.5 = 1200 belongs to
    # far_right (closed at 1), x + 0.5 just beyond it to nothing.
    layout = RoiLayout.reference()
    x = np.array([299.5, 299.49, 1199.5, 1199.6, -0.5, -0.6, 299.5, 299.5])
    y = np.array([99.5, 99.5, 10.0, 10.0, 10.0, 10.0, 699.5, 699.49])
    member = layout.membership(x, y, width_px=1200, height_px=1200)
    holds = [tuple(n for n, m in zip(layout.names, col, strict=True) if m) for col in member.T]
    assert holds == [
        ("left",),  # on the left edge of left, on its top edge
        ("far_left",),
        ("far_right",),  # right image edge
        (),  # outside the image
        ("far_left",),  # left image edge, x + 0.5 = 0
        (),
        (),  # y + 0.5 = 700 is left's open bottom edge, and x + 0.5 = 300 is past far_left
        ("left",),
    ]


def test_left_of_the_image_is_far_left():
    # Image columns grow to the right and image left is the robot's left: a feature in the
    # leftmost column is far_left, the rightmost far_right.
    field = expansion_field(
        [5.0] * 12 + [746.0] * 12, [100.0] * 24, tau_s=1.0, width_px=752, height_px=480
    )
    taus = roi_taus_from_flow(field)
    assert taus.counts[0] > 0
    assert taus.counts[4] > 0
    assert taus.counts[1:4] == (0, 0, 0)


def test_expansion_field_gives_its_tau_in_every_region_exactly():
    # v = p / tau about the centre means |p| / |v| = tau for every feature, so every region's
    # trimmed mean is tau (up to rounding).
    rng = np.random.default_rng(3)
    width, height = 752, 480
    x = rng.uniform(0, width - 1, 4000)
    y = rng.uniform(0, height - 1, 4000)
    taus = roi_taus_from_flow(expansion_field(x, y, tau_s=1.7, width_px=width, height_px=height))
    np.testing.assert_allclose(taus.as_array(), 1.7, rtol=1e-12)
    assert all(c >= 10 for c in taus.counts)
    assert taus.stamp_s == 1.0


def test_trim_keeps_the_middle_and_divides_by_what_remains():
    # 20 values: 17 x 2.0 and outliers 0.01, 0.02, 500. int(0.15 * 20) = 3 dropped at each end:
    # the low end drops 0.01, 0.02, 2.0; the high end drops 500, 2.0, 2.0; 14 x 2.0 remain, so
    # the mean is 2.0 and the count 14. (The reference divides the trimmed sum 28 by the
    # untrimmed count 20 and reports 1.4.)
    values = np.array([2.0] * 17 + [0.01, 500.0, 0.02])
    kept = trim_sorted(values, fraction=0.15)
    assert kept.tolist() == [2.0] * 14
    assert trimmed_mean(values, fraction=0.15, min_count=10) == (2.0, 14)


def test_trim_of_an_ascending_ramp():
    # 1..20: drop 1, 2, 3 and 18, 19, 20 -> 4..17, mean 10.5.
    mean, count = trimmed_mean(np.arange(20.0, 0.0, -1.0), fraction=0.15, min_count=1)
    assert (mean, count) == (10.5, 14)


def test_min_count_applies_to_what_remains_after_trimming():
    # 11 samples: int(1.65) = 1 dropped per end -> 9 remain < 10 -> missing; 12 samples:
    # int(1.8) = 1 per end -> 10 remain -> valid.
    assert math.isnan(trimmed_mean(np.ones(11), fraction=0.15, min_count=10)[0])
    assert trimmed_mean(np.ones(11), fraction=0.15, min_count=10)[1] == 9
    assert trimmed_mean(np.ones(12), fraction=0.15, min_count=10) == (1.0, 10)
    assert trimmed_mean(np.empty(0), fraction=0.15, min_count=1)[1] == 0


def test_region_with_too_few_features_is_missing_and_reports_its_count():
    # 11 features in far_left only: 9 remain after trimming, fewer than 10.
    field = expansion_field([20.0] * 11, [50.0] * 11, tau_s=2.0, width_px=752, height_px=480)
    taus = roi_taus_from_flow(field)
    assert math.isnan(taus.far_left)
    assert taus.counts == (9, 0, 0, 0, 0)
    config = TauFilterConfig(min_count=9)
    assert roi_taus_from_flow(field, config=config).far_left == pytest.approx(2.0)


def test_eight_and_strip_presets():
    eight = RoiLayout.preset(LayoutPreset.EIGHT)
    assert len(eight.regions) == 8
    assert eight.names[0] == "far_left"
    assert eight.names[-1] == "far_right"
    assert "centre" not in eight.names
    assert [r.x0 for r in eight.regions] == pytest.approx([i / 8 for i in range(8)])
    strips = RoiLayout.preset("strips")
    assert strips.names == REGION_NAMES
    assert all(r.y0 == 0.0 and r.y1 == 1.0 for r in strips.regions)
    # A feature in the bottom row counts in the strips layout but not in the reference one.
    field = expansion_field([10.0] * 20, [470.0] * 20, tau_s=1.0, width_px=752, height_px=480)
    assert roi_taus_from_flow(field, layout=strips).counts[0] == 14
    assert roi_taus_from_flow(field).counts[0] == 0


def test_eight_region_results_by_name_and_pooled_centre():
    rng = np.random.default_rng(0)
    x, y = rng.uniform(0, 751, 3000), rng.uniform(0, 299, 3000)
    field = expansion_field(x, y, tau_s=0.8, width_px=752, height_px=480)
    regions = region_taus_from_flow(field, layout=RoiLayout.preset("eight"))
    assert regions["centre_left"] == pytest.approx(0.8)
    roi = regions.to_roi_taus()
    # The centre is played by centre_left + centre_right, so it is no longer missing.
    assert roi.centre == pytest.approx(0.8)
    assert roi.counts[2] == regions.count("centre_left") + regions.count("centre_right")
    assert roi.far_left == pytest.approx(0.8)
    with pytest.raises(InputError, match="no region named"):
        regions["nowhere"]


EIGHT = RoiLayout.preset("eight").names


def test_eight_as_five_pins_the_count_weighted_pooling() -> None:
    # far_left = (2 s x 10 + 4 s x 30) / 40 = 3.5 s, count 40; left = left; centre: centre_left
    # is missing (NaN), so only centre_right counts: 6 s, 20; right = right; far_right: both
    # parts missing -> missing, count 0 (mid_right's 4 samples were too few, as its NaN says).
    taus = np.array([2.0, 4.0, 3.0, math.nan, 6.0, 5.0, math.nan, math.nan])
    regions = RegionTaus(EIGHT, taus, (10, 30, 12, 3, 20, 15, 4, 0), (10, 30, 12, 3, 20, 15, 4, 0),
                         stamp_s=1.5)  # fmt: skip
    roi = regions.to_roi_taus()
    assert roi.far_left == pytest.approx(3.5)
    assert (roi.left, roi.centre, roi.right) == (3.0, 6.0, 5.0)
    assert math.isnan(roi.far_right)
    assert roi.counts == (40, 12, 20, 15, 0)
    assert roi.stamp_s == 1.5


def test_eight_as_five_pools_the_spread_of_the_union() -> None:
    # far_left = far_left (2 s, spread 1 s, 10 samples) + mid_left (4 s, spread 0, 30 samples):
    # pooled mean 3.5 s; variance (10 (1 + 1.5**2) + 30 (0 + 0.5**2)) / 40 = (32.5 + 7.5) / 40
    # = 1, so the spread is 1 s. A region with one valid part keeps that part's spread.
    taus = np.array([2.0, 4.0, 3.0, math.nan, 6.0, 5.0, math.nan, math.nan])
    spreads = np.array([1.0, 0.0, 0.25, math.nan, 0.5, 0.75, math.nan, math.nan])
    regions = RegionTaus(EIGHT, taus, (10, 30, 12, 3, 20, 15, 4, 0), (10, 30, 12, 3, 20, 15, 4, 0),
                         spread_s=spreads)  # fmt: skip
    roi = regions.to_roi_taus()
    assert roi.spreads_s[0] == pytest.approx(1.0)
    assert roi.spreads_s[1:4] == (0.25, 0.5, 0.75)
    assert math.isnan(roi.spreads_s[4])


def test_spread_must_be_finite_and_not_negative() -> None:
    with pytest.raises(InputError, match="spread_s"):
        RegionTaus(("a",), np.array([1.0]), (10,), (10,), spread_s=np.array([-1.0]))
    with pytest.raises(InputError, match="spreads_s"):
        RoiTaus(spreads_s=(math.inf, 0.0, 0.0, 0.0, 0.0))


def test_eight_as_five_only_for_the_eight_columns_in_order() -> None:
    # The same names in another order are a custom layout: regions by name, no centre.
    names = tuple(reversed(EIGHT))
    taus = np.arange(1.0, 9.0)
    roi = RegionTaus(names, taus, (20,) * 8, (20,) * 8).to_roi_taus()
    assert math.isnan(roi.centre)
    assert (roi.far_left, roi.left, roi.right, roi.far_right) == (8.0, 6.0, 3.0, 1.0)


def test_user_layout_from_a_mapping():
    layout = RoiLayout.from_mapping(
        {"left": [0.0, 0.0, 0.5, 1.0], "right": {"x0": 0.5, "y0": 0.0, "x1": 1.0, "y1": 1.0}}
    )
    assert layout.names == ("left", "right")
    assert layout.regions[1] == Region("right", 0.5, 0.0, 1.0, 1.0)


@pytest.mark.parametrize(
    ("mapping", "message"),
    [
        ({}, "non-empty mapping"),
        ({"a": [0.0, 0.0, 1.0]}, r"expected \[x0, y0, x1, y1\]"),
        ({"a": [0.5, 0.0, 0.2, 1.0]}, "x0 < x1"),
        ({"a": [0.0, 0.7, 1.0, 0.7]}, "y0 < y1"),
        ({"a": [0.0, 0.0, 1.5, 1.0]}, r"a.x1: expected a fraction in \[0, 1\]"),
        ({"a": [0.0, "x", 1.0, 1.0]}, "y0"),
        ({"a": {"x0": 0, "y0": 0, "x1": 1, "y2": 1}}, "did you mean 'y1'"),
        ({"a": {"x0": 0, "y0": 0, "x1": 1}}, "missing key"),
        ({"not a name": [0, 0, 1, 1]}, "identifier"),
    ],
)
def test_bad_user_layouts_are_config_errors_naming_the_problem(mapping, message):
    with pytest.raises(ConfigError, match=message):
        RoiLayout.from_mapping(mapping, source="roi.layout")


def test_duplicate_names_and_unknown_preset():
    with pytest.raises(ConfigError, match="unique"):
        RoiLayout((Region("a", 0, 0, 1, 1), Region("a", 0, 0, 0.5, 0.5)))
    with pytest.raises(ConfigError, match="expected one of"):
        RoiLayout.preset("nine")


@pytest.mark.parametrize(
    "kwargs",
    [
        {"trim_fraction": 0.5},
        {"trim_fraction": -0.1},
        {"min_count": 0},
        {"min_count": 2.5},
        {"early_window_s": -1.0},
        {"early_window_s": math.inf},
        {"early_trim_fraction": 0.6},
        {"feature_position": "current"},
    ],
)
def test_bad_filter_config_is_a_config_error(kwargs):
    with pytest.raises(ConfigError, match="TauFilterConfig"):
        TauFilterConfig(**kwargs)


def test_region_taus_rejects_infinite_values():
    with pytest.raises(InputError, match="finite"):
        RegionTaus(("a",), np.array([np.inf]), (1,), (1,))


def test_field_outside_every_region_gives_all_missing():
    field = FlowField(
        width_px=100, height_px=100, dt_s=0.1, x_px=[], y_px=[], vx_pxps=[], vy_pxps=[]
    )
    taus = roi_taus_from_flow(field)
    assert np.isnan(taus.as_array()).all()
    assert taus.counts == (0, 0, 0, 0, 0)

"""Sweep figures: aggregation, the eq. (6.4) no-oscillation boundaries, and the PNGs."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from taunav.errors import InputError
from taunav.experiments.episode import run_config
from taunav.experiments.sweep.plot import (
    GainBoundary,
    aggregate,
    corridor_half_width_m,
    gain_boundary_for_row,
    plot_sweep,
    swept_columns,
)
from taunav.sim.world import load_world
from taunav.theory import TwoPairTauBalancing

if TYPE_CHECKING:
    from pathlib import Path

PNG = b"\x89PNG\r\n\x1a\n"


def test_half_width_of_the_bundled_corridors() -> None:
    # corridor: walls at x = +-1.85; l-turn: walls at x = 5.806 and 8.506 around x = 7.156.
    assert corridor_half_width_m(load_world("corridor")) == pytest.approx(1.85)
    assert corridor_half_width_m(load_world("l-turn")) == pytest.approx(1.35)


@pytest.fixture(scope="module")
def default_boundary() -> GainBoundary:
    return GainBoundary.from_config(run_config(), load_world("corridor"))


def test_boundary_of_the_default_camera(default_boundary: GainBoundary) -> None:
    # 122 deg hFOV, far regions centred at 3/4 of the half-width, inner at 1/3 (ERRATA.md):
    # f = 1 / (a tan 61 deg) = 0.739 and 1.663.
    assert default_boundary.focal_far == pytest.approx(1 / (0.75 * math.tan(math.radians(61))))
    assert default_boundary.focal_mid == pytest.approx(1 / (math.tan(math.radians(61)) / 3))
    assert default_boundary.half_width_m == pytest.approx(1.85)
    assert default_boundary.speed_mps == 0.5


def test_both_boundaries_meet_on_the_axes(default_boundary: GainBoundary) -> None:
    # With one pair the two conditions coincide: k* = 2 v^2 / ((1+R)^2 f^3).
    b = default_boundary
    kf_star = 2 * b.speed_mps**2 / ((1 + b.half_width_m) ** 2 * b.focal_far**3)
    km_star = 2 * b.speed_mps**2 / ((1 + b.half_width_m) ** 2 * b.focal_mid**3)
    assert kf_star == pytest.approx(0.1525, abs=1e-3)
    assert km_star == pytest.approx(0.01338, abs=1e-4)
    tiny = 1e-12
    assert b.printed_margin(kf_star, 0.0) == pytest.approx(0.0, abs=1e-12)
    assert abs(b.derived_margin(kf_star, tiny)) < 1e-9
    assert abs(b.derived_margin(tiny, km_star)) < 1e-9
    assert b.derived_margin(1.1 * kf_star, tiny) > 0 > b.derived_margin(0.9 * kf_star, tiny)


def test_between_the_boundaries_the_printed_one_promises_too_much(
    default_boundary: GainBoundary,
) -> None:
    # kf = 0.1, km = 0.005: f_f^3 kf + f_m^3 km = 0.0634 > 2 v^2/(1+R)^2 = 0.0616, yet
    # (1+R)^2 S2^2 / v^2 - 2 S1 < 0: complex eigenvalues (ERRATA.md E3).
    assert default_boundary.printed_margin(0.1, 0.005) > 0
    assert default_boundary.derived_margin(0.1, 0.005) < 0


@given(
    kf=st.floats(0.01, 3.0), km=st.floats(0.01, 3.0), ff=st.floats(0.2, 2.0),
    fm=st.floats(0.2, 3.0), radius=st.floats(0.2, 3.0),
)  # fmt: skip
def test_margins_agree_with_the_theory_at_unit_speed(kf, km, ff, fm, radius) -> None:
    boundary = GainBoundary(focal_far=ff, focal_mid=fm, half_width_m=radius, speed_mps=1.0)
    law = TwoPairTauBalancing(gain_far=kf, gain_mid=km, focal_far=ff, focal_mid=fm,
                              half_width_m=radius)  # fmt: skip
    printed = boundary.printed_margin(kf, km)
    derived = boundary.derived_margin(kf, km)
    if abs(printed) > 1e-9:
        assert (printed > 0) == law.no_oscillation_printed()
    if abs(derived) > 1e-9:
        assert (derived > 0) == law.no_oscillation()
    # Cauchy-Schwarz: where the derived condition holds, the printed one holds too.
    if derived > 1e-9:
        assert printed > -1e-9


def test_aggregate_rates_and_means() -> None:
    rate = aggregate([True, False, True, True, None])
    assert rate is not None
    assert (rate.mean, rate.runs) == (0.75, 4)
    assert 0.0 < rate.low < 0.75 < rate.high < 1.0
    mean = aggregate([1.0, 2.0, 3.0])
    assert mean is not None
    assert mean.mean == 2.0
    assert mean.high - 2.0 == pytest.approx(2.4841, abs=1e-4)  # t(0.975, 2) / sqrt(3)
    assert aggregate([None, None]) is None


def _gain_rows() -> list[dict]:
    return [
        {"task_key": f"{world}{kf}{km}{seed}", "world": world, "seed": seed, "laws.kf": kf,
         "laws.km": km, "success": seed != 0, "centreline_rms_m": 0.1 + kf + 0.01 * seed,
         "centreline_crossings": int(kf < 0.15)}
        for world in ("corridor", "l-turn")
        for kf in (0.05, 0.1, 0.2)
        for km in (0.0, 0.01, 0.05)
        for seed in range(3)
    ]  # fmt: skip


def test_plots_a_heatmap_with_boundaries(tmp_path: Path, default_boundary) -> None:
    rows = _gain_rows()
    assert swept_columns(rows, list(rows[0])) == [
        "laws.kf",
        "laws.km",
        "success",
        "centreline_rms_m",
        "centreline_crossings",
    ]
    panels: list[str] = []

    def boundary(members):
        panels.append(members[0]["world"])
        return default_boundary

    path = plot_sweep(
        rows, tmp_path / "gains.png", x="laws.kf", y="laws.km",
        metrics=("centreline_crossings", "success"), columns=["laws.kf", "laws.km"],
        boundary=boundary,
    )  # fmt: skip
    assert path.read_bytes()[:8] == PNG
    assert sorted(set(panels)) == ["corridor", "l-turn"]


def test_plots_lines_per_world(tmp_path: Path) -> None:
    rows = [r for r in _gain_rows() if r["laws.km"] == 0.01]
    path = plot_sweep(rows, tmp_path / "lines.png", x="laws.kf", columns=["laws.kf"])
    assert path.read_bytes()[:8] == PNG
    with pytest.raises(InputError, match=r"--x 'laws\.kx' is not a column"):
        plot_sweep(rows, tmp_path / "x.png", x="laws.kx")
    with pytest.raises(InputError, match="no rows"):
        plot_sweep([], tmp_path / "x.png", x="laws.kf")


def test_boundary_from_a_sweep_row_uses_its_config() -> None:
    meta = {
        "spec": {"config": {"robot.speed_mps": 1.0},
                 "worlds": [{"label": "family:corridor", "family": "corridor", "params": {}}]},
        "world_refs": {"family:corridor": None},
        "columns": ["task_key", "world", "seed", "world.width_m", "camera.hfov_deg", "laws.kf",
                    "laws.km"],
    }  # fmt: skip
    row = {"world": "family:corridor", "world.width_m": 3.0, "camera.hfov_deg": 90.0,
           "laws.kf": 0.1, "laws.km": 0.01}  # fmt: skip
    boundary = gain_boundary_for_row(meta, row)
    assert boundary.speed_mps == 1.0
    assert boundary.half_width_m == pytest.approx(1.5)
    # hfov 90 deg: tan 45 = 1, so f_f = 1 / 0.75
    assert boundary.focal_far == pytest.approx(4 / 3)
    assert np.isfinite(boundary.derived_margin(0.1, 0.01))

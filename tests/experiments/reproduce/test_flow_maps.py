"""Figs. 5.6, 8.1, 8.4, 8.11, 8.15: the measured checks and the studies at reduced resolution."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
import pytest

from taunav.experiments.reproduce import flow_maps
from taunav.experiments.reproduce.catalogue import default_registry, map_studies
from taunav.experiments.reproduce.registry import Claim, Verdict
from taunav.perception.maps import RegionStats
from taunav.perception.roi import RoiLayout

if TYPE_CHECKING:
    from pathlib import Path

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
IDS = ("fig5.6", "fig8.1", "fig8.4", "fig8.11", "fig8.15")


def stats(name: str, rect: tuple[float, float, float, float], per_frame: float) -> RegionStats:
    return RegionStats(name, rect, int(per_frame), per_frame, 1.0, (0.0, 0.0), 1.0, 0.1, 1.0,
                       (0.9, 1.1), 1, 1)  # fmt: skip


def test_pair_imbalance_pins() -> None:
    assert flow_maps.pair_imbalance(3.0, 1.0) == 0.5  # |3 - 1| / (3 + 1)
    assert flow_maps.pair_imbalance(2.0, 2.0) == 0.0
    assert flow_maps.pair_imbalance(1.0, 0.0) == 1.0
    assert math.isnan(flow_maps.pair_imbalance(math.nan, 1.0))


def test_mirror_pairs_and_empty_side_on_the_presets() -> None:
    eight = RoiLayout.preset("eight")
    regions = [stats(r.name, (r.x0, r.y0, r.x1, r.y1), 10.0 if r.x1 <= 0.5 else 0.5)
               for r in eight.regions]  # fmt: skip
    pairs = [(a.name, b.name) for a, b in flow_maps.mirror_pairs(regions)]
    assert pairs == [("far_left", "far_right"), ("mid_left", "mid_right"), ("left", "right"),
                     ("centre_left", "centre_right")]  # fmt: skip
    # Four regions per side: 4 x 0.5 on the right against 4 x 10 on the left.
    assert flow_maps.empty_side(regions) == ("right", 2.0, 40.0)
    five = RoiLayout.reference()
    regions = [stats(r.name, (r.x0, r.y0, r.x1, r.y1), 1.0) for r in five.regions]
    # The centre region straddles the centre line: in no pair and on no side.
    assert [(a.name, b.name) for a, b in flow_maps.mirror_pairs(regions)] == [
        ("far_left", "far_right"), ("left", "right")]  # fmt: skip
    assert flow_maps.empty_side(regions) == ("right", 2.0, 2.0)


def test_spearman_pins() -> None:
    a = np.array([1.0, 2.0, 3.0, 4.0])
    assert flow_maps.spearman(a, a**3) == pytest.approx(1.0)  # monotone: ranks equal
    assert flow_maps.spearman(a, -a) == pytest.approx(-1.0)
    assert math.isnan(flow_maps.spearman(a[:2], a[:2]))


def test_registered() -> None:
    ids = default_registry().ids()
    assert all(i in ids for i in IDS)
    assert tuple(s.study_id for s in map_studies()) == IDS


def test_fast_studies_agree_with_the_thesis(tmp_path: Path) -> None:
    # One memo for the five studies: each straight drive runs once.
    claims: dict[str, Claim] = {}
    for study in map_studies():
        for claim in study.run(tmp_path, fast=True):
            claims[claim.claim_id] = claim
        for name in study.figures:
            assert (tmp_path / name).read_bytes().startswith(PNG_MAGIC), name
    assert sorted(claims) == sorted([
        "fig5.6-proxy", "fig8.1-balance", "fig8.1-centre", "fig8.4-imbalance", "fig8.4-centre",
        "fig8.11-empty-side", "fig8.15-centre", "fig8.15-symmetric",
    ])  # fmt: skip
    for claim in claims.values():
        assert claim.verdict is Verdict.AGREE, (claim.claim_id, claim.measured)
    # The verdicts come from numbers printed in the measurement.
    assert "Spearman rank correlation" in claims["fig5.6-proxy"].measured
    assert "slower on the opening's side: True" in claims["fig8.4-imbalance"].measured

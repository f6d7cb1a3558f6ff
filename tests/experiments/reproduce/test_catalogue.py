"""The built-in studies: the Lagrangian ones (figs. 3.4-3.6, ``ttt-alpha-beta``, ``figA.meas``)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import pytest

from taunav.experiments.reproduce.catalogue import default_registry, lagrangian_studies
from taunav.experiments.reproduce.registry import Claim, Verdict

if TYPE_CHECKING:
    from pathlib import Path

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
IDS = ("fig3.4", "fig3.5", "fig3.6", "ttt-alpha-beta", "figA.meas")


def test_registered_in_the_default_registry() -> None:
    ids = default_registry().ids()
    for study_id in IDS:
        assert study_id in ids
    assert tuple(s.study_id for s in lagrangian_studies()) == IDS


def test_fast_studies(tmp_path: Path) -> None:
    # One test, not a shared fixture: under pytest-xdist a fixture would run once per worker.
    claims: dict[str, Claim] = {}
    studies = lagrangian_studies()  # one memo: the simulations are shared between the studies
    for study in studies:
        for claim in study.run(tmp_path, fast=True):
            assert claim.claim_id not in claims
            claims[claim.claim_id] = claim
        for name in study.figures:
            assert (tmp_path / name).read_bytes().startswith(PNG_MAGIC), name
    assert len(claims) == 10
    spa = claims["ttt-spa"]
    # The report states plainly whether the cycle reduces the error, and by how much.
    assert spa.measured.startswith("SPA reduces the median perceived-vs-geometric tau error")
    assert spa.verdict is Verdict.AGREE
    for agreeing in ("ttt-straight-similar", "ttt-right-geometric-faster", "ttt-right-differs"):
        assert claims[agreeing].verdict is Verdict.AGREE, agreeing
    slope = claims["figA.meas-slope"]
    # E9: the measured error falls as 1/sqrt(N), not as the printed 1/N.
    assert slope.verdict is Verdict.DISAGREE
    assert slope.corrected_verdict is Verdict.AGREE
    assert slope.erratum == "E9"
    assert "Mann-Whitney" in claims["ttt-alpha-beta-best"].measured


@pytest.mark.slow
def test_full_studies(tmp_path: Path) -> None:
    # About 90 s of CPU: deselected by default (addopts -m "not slow"); run with -m slow.
    claims = {c.claim_id: c for s in lagrangian_studies() for c in s.run(tmp_path, fast=False)}
    assert claims["ttt-spa"].verdict is Verdict.AGREE
    assert claims["figA.meas-slope"].corrected_verdict is Verdict.AGREE

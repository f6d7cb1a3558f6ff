"""The ``claims`` study: the claims of ch. 6-8 without figures, as printed and after errata."""

from __future__ import annotations

from typing import TYPE_CHECKING

from taunav.experiments.reproduce.catalogue import default_registry
from taunav.experiments.reproduce.registry import Verdict
from taunav.experiments.reproduce.runner import run_studies

if TYPE_CHECKING:
    from pathlib import Path


def test_claims_agree_after_errata(tmp_path: Path) -> None:
    (result,) = run_studies(default_registry().resolve(["claims"]), out_dir=tmp_path, fast=True)
    claims = {c.claim_id: c for c in result.claims}
    assert all(c.final_verdict is Verdict.AGREE for c in result.claims), [
        c.claim_id for c in result.claims if c.final_verdict is not Verdict.AGREE
    ]
    # the printed eigenvalues of (6.5) disagree with its own matrix; the derived ones agree
    assert claims["eig-6.5"].verdict is Verdict.DISAGREE
    assert claims["eig-6.5"].corrected_verdict is Verdict.AGREE
    assert claims["condition-6.5"].verdict is Verdict.DISAGREE
    for agreeing in ("eig-6.3", "eig-7.4", "condition-6.3", "condition-7.4", "turn-bound"):
        assert claims[agreeing].verdict is Verdict.AGREE
    assert claims["hold-map-contraction"].corrected_verdict is Verdict.AGREE

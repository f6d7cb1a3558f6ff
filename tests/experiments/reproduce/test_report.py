"""REPORT.md: the tables of claims."""

from __future__ import annotations

from taunav.experiments.reproduce.registry import Claim, Study, StudyResult, Verdict
from taunav.experiments.reproduce.report import render_report


def test_report_escapes_pipes() -> None:
    study = Study("x", "X", lambda out_dir, *, fast: [])
    claim = Claim("c", "s", "|g'| < 1", "max |g'| = 0.5", Verdict.AGREE)

    text = render_report([StudyResult(study=study, claims=(claim,))], fast=True)
    assert "\\|g'\\| < 1" in text

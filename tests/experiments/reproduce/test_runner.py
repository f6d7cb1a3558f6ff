"""Running a selection of studies: a study plugs in; a fast subset writes figures and REPORT.md."""

from __future__ import annotations

from typing import TYPE_CHECKING

import pytest

from taunav.errors import ConfigError
from taunav.experiments.reproduce.catalogue import default_registry
from taunav.experiments.reproduce.registry import Claim, Study, Verdict
from taunav.experiments.reproduce.runner import reproduce

if TYPE_CHECKING:
    from pathlib import Path

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def test_a_later_study_plugs_in(tmp_path: Path) -> None:
    def lagrangian(out_dir: Path, *, fast: bool) -> list[Claim]:
        (out_dir / "figX.1.png").write_bytes(PNG_MAGIC)
        return [Claim("ttt", "ch. 3.2, fig. 3.4", "a statement", f"fast={fast}", Verdict.AGREE)]

    registry = default_registry().with_study(
        Study("figX.1", "Thesis fig. 3.4: TTT study", lagrangian, ("figX.1.png",))
    )
    with pytest.raises(ConfigError, match="duplicate"):
        registry.with_study(Study("figX.1", "again", lagrangian))
    results = reproduce(["figX.1"], out_dir=tmp_path, fast=True, registry=registry)
    assert [c.measured for c in results[0].claims] == ["fast=True"]
    assert results[0].files == (tmp_path / "figX.1.png",)
    assert "`ttt`" in (tmp_path / "REPORT.md").read_text()


def test_fast_subset_writes_figures_and_report(tmp_path: Path) -> None:
    results = reproduce(["fig6.4", "fig7.4", "figA.5"], out_dir=tmp_path, fast=True)
    for name in ("fig6.4.png", "fig7.4.png", "figA.5.png"):
        assert (tmp_path / name).read_bytes().startswith(PNG_MAGIC)
    report = (tmp_path / "REPORT.md").read_text()
    assert "![fig6.4](fig6.4.png)" in report
    assert "`fig7.4-right`" in report
    assert "`figA.5-worst-case`" in report
    assert "| **disagree** |" in report  # the printed worst case of app. A
    assert all(c.final_verdict is Verdict.AGREE for r in results for c in r.claims)
    assert not list(tmp_path.glob(".*")), "a temporary file was left behind"

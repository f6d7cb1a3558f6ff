"""Run a selection of studies and write their figures and REPORT.md: :func:`reproduce`."""

from __future__ import annotations

from typing import TYPE_CHECKING

from taunav.experiments.reproduce.catalogue import default_registry
from taunav.experiments.reproduce.registry import Registry, Study, StudyResult
from taunav.experiments.reproduce.report import write_report

if TYPE_CHECKING:
    from collections.abc import Sequence
    from pathlib import Path

__all__ = ["reproduce", "run_studies"]


def run_studies(
    studies: Sequence[Study], *, out_dir: Path, fast: bool = False
) -> list[StudyResult]:
    """Run studies in order, each writing into ``out_dir``.

    Returns:
        One result per study.
    """
    out_dir.mkdir(parents=True, exist_ok=True)
    results = []
    for study in studies:
        claims = tuple(study.run(out_dir, fast=fast))
        files = tuple(out_dir / name for name in study.figures if (out_dir / name).exists())
        results.append(StudyResult(study=study, claims=claims, files=files))
    return results


def reproduce(
    selection: Sequence[str],
    *,
    out_dir: Path,
    fast: bool = False,
    registry: Registry | None = None,
) -> list[StudyResult]:
    """Run the selected studies (``all`` or ids) and write their figures and REPORT.md.

    Raises:
        ConfigError: For an unknown id (listing the valid ones).
    """
    chosen = (registry or default_registry()).resolve(selection)
    results = run_studies(chosen, out_dir=out_dir, fast=fast)
    write_report(results, out_dir=out_dir, fast=fast)
    return results

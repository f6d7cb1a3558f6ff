"""REPORT.md of ``taunav reproduce``: for every claim, what the thesis states and what was measured.

One table per study: the claim, where the thesis states it, the statement as printed, the
measurement, the verdict as printed and after the errata of ``ERRATA.md``; a summary first.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from taunav.experiments.reproduce.params import PARAMS_TEXT, R_CORRIDOR_M, R_WALL_M, TURN
from taunav.experiments.reproduce.registry import StudyResult, Verdict
from taunav.io.atomic import write_bytes_atomic

if TYPE_CHECKING:
    from collections.abc import Sequence
    from pathlib import Path

__all__ = ["render_report", "write_report"]


def _cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def render_report(results: Sequence[StudyResult], *, fast: bool) -> str:
    """REPORT.md as a string: a summary, then one table of claims per study."""
    claims = [c for r in results for c in r.claims]
    printed_agree = sum(c.verdict is Verdict.AGREE for c in claims)
    final_agree = sum(c.final_verdict is Verdict.AGREE for c in claims)
    lines = [
        "# taunav reproduce: the thesis's figures and claims",
        "",
        (
            f"Mode: {'fast (fewer samples, coarser grids)' if fast else 'full'}. "
            'Thesis: "Dictionary of motion primitives for vision-based navigation using Optical '
            "Flow\" (master's thesis, Politecnico di Torino / Boston University); errata: "
            "`ERRATA.md`."
        ),
        "",
        (
            f"Chosen where the thesis prints no value: {PARAMS_TEXT}; corridor half-width "
            f"R = {R_CORRIDOR_M:g} m (ch. 6), wall at R = {R_WALL_M:g} m (ch. 7), L turn of "
            f"width {TURN.width_m:g} m (ch. 8). Figure captions repeat them."
        ),
        "",
        "## Summary",
        "",
        (
            f"- {len(claims)} claims checked; {printed_agree} agree as printed, "
            f"{len(claims) - printed_agree} disagree as printed."
        ),
        f"- After errata: {final_agree} agree, {len(claims) - final_agree} disagree.",
    ]
    disagreements = [c for c in claims if c.verdict is Verdict.DISAGREE]
    if disagreements:
        lines.append("- Disagreements as printed: " + ", ".join(
            f"`{c.claim_id}`" + (f" ({c.erratum})" if c.erratum else "") for c in disagreements
        ) + ".")  # fmt: skip
    for result in results:
        lines += ["", f"## {result.study.study_id}: {result.study.title}", ""]
        for path in result.files:
            lines += [f"![{path.stem}]({path.name})", ""]
        if not result.claims:
            lines.append("No claims.")
            continue
        lines += [
            "| claim | thesis (source) | thesis states | measured | verdict | after errata |",
            "|---|---|---|---|---|---|",
        ]
        for c in result.claims:
            after = (
                f"{c.corrected} -> **{c.corrected_verdict.value}**"
                if c.corrected_verdict is not None
                else "-"
            )
            if c.erratum:
                after += f" ({c.erratum})"
            lines.append(
                f"| `{c.claim_id}` | {_cell(c.source)} | {_cell(c.statement)} | "
                f"{_cell(c.measured)} | **{c.verdict.value}** | {_cell(after)} |"
            )
    return "\n".join(lines) + "\n"


def write_report(results: Sequence[StudyResult], *, out_dir: Path, fast: bool) -> Path:
    """Write REPORT.md atomically into ``out_dir``; return its path."""
    path = out_dir / "REPORT.md"
    write_bytes_atomic(path, render_report(results, fast=fast).encode("utf-8"))
    return path

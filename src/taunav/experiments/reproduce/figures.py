"""Shared plotting helpers of ``taunav reproduce``: a titled, captioned figure and its PNG file.

Figures are drawn with matplotlib's object API on the Agg canvas (no pyplot state; matplotlib
is imported only when a figure is drawn), and every PNG is written to a temporary file beside
its target and moved into place (:mod:`taunav.io.atomic`), without the "Software" metadata, so
the same figure gives the same bytes.
"""

from __future__ import annotations

import io
from typing import TYPE_CHECKING, Any, Final

from taunav.io.atomic import write_bytes_atomic

if TYPE_CHECKING:
    from pathlib import Path

__all__ = ["LAGRANGIAN_HEIGHT_IN", "LAGRANGIAN_WIDTH_IN", "new_figure", "save_figure"]

#: Panel size of the Lagrangian studies (ch. 3.2.1, measured appendix A), inches.
LAGRANGIAN_WIDTH_IN: Final = 5.0
LAGRANGIAN_HEIGHT_IN: Final = 4.4


def new_figure(
    ncols: int, *, title: str, caption: str, width_in: float = 5.2, height_in: float = 4.6
) -> Any:
    """A constrained-layout figure ``ncols`` panels wide with a title and a wrapped caption.

    Args:
        ncols: Panels side by side (the caller adds them with ``fig.subplots``).
        title: Suptitle.
        caption: Text below the panels (the chosen parameters).
        width_in: Width of one panel, inches.
        height_in: Height of the figure, inches.

    Returns:
        A ``matplotlib.figure.Figure``.
    """
    from matplotlib.figure import Figure  # noqa: PLC0415  (heavy; only when drawing)

    fig = Figure(figsize=(width_in * ncols, height_in), layout="constrained")
    fig.suptitle(title, fontsize=12)
    fig.supxlabel(caption, fontsize=8, wrap=True)
    return fig


def save_figure(fig: Any, path: Path, *, tight: bool = True) -> None:
    """Write ``fig`` as a 110 dpi PNG to ``path`` atomically.

    Args:
        fig: A matplotlib figure.
        path: Destination; its folder is created if missing.
        tight: Crop to the drawn area (``bbox_inches="tight"``), as the Eulerian figures are.
    """
    buffer = io.BytesIO()
    options: dict[str, Any] = {"bbox_inches": "tight"} if tight else {}
    fig.savefig(buffer, format="png", dpi=110, metadata={"Software": None}, **options)
    write_bytes_atomic(path, buffer.getvalue())

"""The PNG files of the flow and tau maps: ``taunav maps``'s four figures, written atomically.

The drawing lives in :mod:`taunav.io.map_figures` (shared with the ROS maps node, which
publishes the keypoint map and the histogram as images); its names are re-exported here for
the thesis figures of ``taunav reproduce`` (figs. 5.6, 8.1, 8.4, 8.11, 8.15). Each PNG is
written atomically without the "Software" metadata, so the same maps give the same bytes.
"""

from __future__ import annotations

import io
from typing import TYPE_CHECKING

from taunav.io.atomic import write_bytes_atomic
from taunav.io.map_figures import (
    draw_flow_field,
    draw_heatmap,
    draw_histograms,
    draw_keypoints,
    draw_region_bars,
    draw_regions,
    histogram_figure,
    keypoint_map_figure,
    new_figure,
)

if TYPE_CHECKING:
    from pathlib import Path

    from matplotlib.figure import Figure

    from taunav.perception.maps import FlowMapsResult
    from taunav.perception.roi import RoiLayout

__all__ = [
    "FIGURE_NAMES",
    "draw_flow_field",
    "draw_heatmap",
    "draw_histograms",
    "draw_keypoints",
    "draw_region_bars",
    "draw_regions",
    "new_figure",
    "save_png",
    "write_map_figures",
]

#: Names of the map PNGs ``taunav maps`` writes, in order.
FIGURE_NAMES = ("regions.png", "heatmap.png", "keypoints.png", "histogram.png")


def save_png(fig: Figure, path: Path) -> None:
    """Write ``fig`` as a 110 dpi PNG atomically (same figure, same bytes)."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=110, metadata={"Software": None})
    write_bytes_atomic(path, buffer.getvalue())


def write_map_figures(
    out_dir: Path, result: FlowMapsResult, layout: RoiLayout, *, title: str
) -> list[Path]:
    """Write regions.png, heatmap.png, keypoints.png and histogram.png into ``out_dir``.

    Returns:
        The paths written, in :data:`FIGURE_NAMES` order.
    """
    out_dir.mkdir(parents=True, exist_ok=True)
    caption = f"{title}: {result.frames} flow fields, {result.width_px}x{result.height_px} px"
    paths = [out_dir / name for name in FIGURE_NAMES]
    fig = new_figure(12.0, 4.4, title=f"averaged flow field per region, {caption}")
    left, right = fig.subplots(1, 2, width_ratios=[1.4, 1.0])
    draw_flow_field(left, result, layout)
    draw_region_bars(right, result)
    save_png(fig, paths[0])
    fig = new_figure(12.0, 4.0, title=f"heat maps, {caption}")
    left, right = fig.subplots(1, 2)
    draw_heatmap(left, fig, result, layout, what="density")
    draw_heatmap(right, fig, result, layout, what="flow")
    save_png(fig, paths[1])
    # The two figures the ROS maps node publishes (taunav.ros.nodes.maps), the same code.
    save_png(keypoint_map_figure(result, layout, caption=caption), paths[2])
    save_png(histogram_figure(result, caption=caption), paths[3])
    return paths

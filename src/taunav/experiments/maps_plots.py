"""Figures of the flow and tau maps (:mod:`taunav.perception.maps`): regions drawn, units on axes.

Axis-level drawing functions (the image plane with the regions and the averaged flow field,
per-region bars, the heat maps, the keypoint map, the histograms) that ``taunav maps`` and the
thesis figures of ``taunav reproduce`` (figs. 5.6, 8.1, 8.4, 8.11, 8.15) compose, and
:func:`write_map_figures`, the four PNGs of ``taunav maps``. matplotlib's object API on the Agg
canvas (no pyplot state); each PNG is written atomically without the "Software" metadata, so
the same maps give the same bytes.
"""

from __future__ import annotations

import io
import math
from typing import TYPE_CHECKING, Any

import numpy as np

from taunav.io.atomic import write_bytes_atomic

if TYPE_CHECKING:
    from pathlib import Path

    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from taunav.perception.maps import FlowMapsResult
    from taunav.perception.roi import RoiLayout

__all__ = [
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


def new_figure(width_in: float, height_in: float, *, title: str) -> Figure:
    """A constrained-layout Agg figure with a suptitle."""
    from matplotlib.figure import Figure  # noqa: PLC0415  (heavy; only when drawing)

    fig = Figure(figsize=(width_in, height_in), layout="constrained")
    fig.suptitle(title, fontsize=11)
    return fig


def save_png(fig: Figure, path: Path) -> None:
    """Write ``fig`` as a 110 dpi PNG atomically (same figure, same bytes)."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=110, metadata={"Software": None})
    write_bytes_atomic(path, buffer.getvalue())


def _image_axes(ax: Axes, result: FlowMapsResult) -> None:
    ax.set_xlim(0.0, max(result.width_px, 1))
    ax.set_ylim(max(result.height_px, 1), 0.0)  # image rows grow downwards
    ax.set_aspect("equal")
    ax.set_xlabel("image x [px]")
    ax.set_ylabel("image y [px]")


def draw_regions(
    ax: Axes, layout: RoiLayout, *, width_px: int, height_px: int, labels: bool = True
) -> None:
    """Outline the layout's regions on image axes (pixels), each labelled with its name."""
    from matplotlib.patches import Rectangle  # noqa: PLC0415

    for index, region in enumerate(layout.regions):
        colour = f"C{index % 10}"
        x0, y0 = region.x0 * width_px, region.y0 * height_px
        ax.add_patch(Rectangle(
            (x0, y0), (region.x1 - region.x0) * width_px, (region.y1 - region.y0) * height_px,
            fill=False, edgecolor=colour, linewidth=1.4,
        ))  # fmt: skip
        if labels:
            ax.text(x0 + 3, y0 + 3, region.name.replace("_", " "), color=colour, fontsize=6,
                    va="top", ha="left")  # fmt: skip


def _fmt(value: float, unit: str) -> str:
    return "-" if not math.isfinite(value) else f"{value:.3g} {unit}"


def draw_flow_field(ax: Axes, result: FlowMapsResult, layout: RoiLayout) -> None:
    """The averaged flow field: each cell's mean flow vector, the regions and their numbers.

    Arrows are the mean (vx, vy) of the features in a cell (drawn at their true direction,
    scaled so the longest spans about a cell and a half); each region is labelled with its mean
    |v| (px/s) and its tau (trimmed mean, s).
    """
    _image_axes(ax, result)
    rows, cols = result.density.shape
    cw, ch = result.cell_px
    xs = (np.arange(cols) + 0.5) * cw
    ys = (np.arange(rows) + 0.5) * ch
    gx, gy = np.meshgrid(xs, ys)
    u = result.cell_vector_pxps[..., 0]
    v = result.cell_vector_pxps[..., 1]
    shown = np.isfinite(u) & np.isfinite(v)
    if shown.any():
        longest = float(np.max(np.hypot(u[shown], v[shown])))
        scale = longest / (1.5 * max(cw, ch)) if longest > 0 else 1.0
        ax.quiver(gx[shown], gy[shown], u[shown], v[shown], angles="xy", scale_units="xy",
                  scale=scale, color="0.15", width=0.004)  # fmt: skip
    draw_regions(ax, layout, width_px=result.width_px, height_px=result.height_px, labels=False)
    for index, stats in enumerate(result.regions):
        x0, _y0, x1, y1 = stats.rect
        ax.text(
            (x0 + x1) / 2 * result.width_px, y1 * result.height_px + 4,
            f"{stats.name.replace('_', ' ')}\n|v| {_fmt(stats.flow_mean_pxps, 'px/s')}\n"
            f"tau {_fmt(stats.tau_mean_s, 's')}",
            color=f"C{index % 10}", fontsize=5.5, ha="center", va="top",
        )  # fmt: skip
    ax.plot(*result.principal_point_px, marker="+", color="red", markersize=8)


def draw_region_bars(ax: Axes, result: FlowMapsResult, *, tau_max_s: float = 30.0) -> None:
    """Per region: mean |v| (bars, left axis, px/s) and tau mean +- spread (points, right, s).

    A missing tau (too few samples) is drawn as an empty marker at the bottom; taus above
    ``tau_max_s`` are drawn at the top with an arrow.
    """
    names = [r.name.replace("_", "\n") for r in result.regions]
    index = np.arange(len(names))
    flow = np.array([r.flow_mean_pxps for r in result.regions])
    ax.bar(index, np.nan_to_num(flow, nan=0.0), color="tab:blue", alpha=0.7, label="mean |v|")
    ax.set_xticks(index, names, fontsize=6)
    ax.set_ylabel("mean flow magnitude |v| [px/s]", color="tab:blue")
    twin = ax.twinx()
    tau = np.array([r.tau_mean_s for r in result.regions])
    spread = np.array([r.tau_spread_s for r in result.regions])
    ok = np.isfinite(tau)
    clipped = np.minimum(tau, tau_max_s)
    twin.errorbar(index[ok], clipped[ok], yerr=np.nan_to_num(spread[ok]), fmt="o",
                  color="tab:red", capsize=3, label="tau mean +- spread")  # fmt: skip
    twin.plot(index[~ok], np.zeros(int(np.count_nonzero(~ok))), "o", mfc="none",
              color="tab:red", label="tau missing")  # fmt: skip
    for i in index[ok & (tau > tau_max_s)]:
        twin.annotate(f"{tau[i]:.0f}", (i, tau_max_s), fontsize=6, color="tab:red", ha="center",
                      va="bottom")  # fmt: skip
    twin.set_ylim(0.0, tau_max_s * 1.08)
    twin.set_ylabel("tau, trimmed mean +- std [s]", color="tab:red")
    counts = [r.features_per_frame for r in result.regions]
    for i, n in zip(index, counts, strict=True):
        ax.text(float(i), 0.0, f"{n:.0f}/fr" if math.isfinite(n) else "-", fontsize=5.5,
                ha="center", va="bottom", color="white")  # fmt: skip


def draw_heatmap(
    ax: Axes, fig: Figure, result: FlowMapsResult, layout: RoiLayout, *, what: str
) -> None:
    """A heat map over the image, the regions drawn on top.

    ``what`` is ``density`` (features per frame per cell) or ``flow`` (mean |v| per cell, px/s).
    """
    _image_axes(ax, result)
    values = result.density if what == "density" else result.cell_flow_pxps
    cw, ch = result.cell_px
    label = (
        f"features per frame per {cw:.0f}x{ch:.0f} px cell"
        if what == "density"
        else "mean flow magnitude |v| [px/s]"
    )
    shown = np.where(np.isfinite(values), values, np.nan)
    mesh = ax.imshow(shown, extent=(0, result.width_px, result.height_px, 0), cmap="magma",
                     interpolation="nearest", aspect="equal")  # fmt: skip
    fig.colorbar(mesh, ax=ax, label=label, shrink=0.8)
    draw_regions(ax, layout, width_px=result.width_px, height_px=result.height_px)
    ax.set_title("feature density" if what == "density" else "mean flow magnitude", fontsize=9)


def draw_keypoints(ax: Axes, fig: Figure, result: FlowMapsResult, layout: RoiLayout) -> None:
    """The keypoint map (thesis fig. 5.6): features at their positions, coloured by tau.

    Log colour scale, red = small tau (near) to white = large; the regions drawn.
    """
    from matplotlib.colors import LogNorm  # noqa: PLC0415

    _image_axes(ax, result)
    ax.set_facecolor("0.35")
    points = result.keypoints
    if points.shape[0]:
        tau = np.clip(points[:, 2], 0.1, 100.0)
        order = np.argsort(-tau)  # small taus (near) on top
        dots = ax.scatter(points[order, 0], points[order, 1], c=tau[order], s=3, cmap="Reds_r",
                          norm=LogNorm(vmin=0.3, vmax=60.0), linewidths=0)  # fmt: skip
        fig.colorbar(dots, ax=ax, label="feature tau [s] (log)", shrink=0.8)
    draw_regions(ax, layout, width_px=result.width_px, height_px=result.height_px)
    ax.plot(*result.principal_point_px, marker="+", color="cyan", markersize=8)


def draw_histograms(flow_ax: Axes, tau_ax: Axes, result: FlowMapsResult) -> None:
    """Per region, the distribution of |v| (px/s) and of tau (s): step lines on log x axes."""
    for index, stats in enumerate(result.regions):
        colour = f"C{index % 10}"
        total = max(float(result.flow_hist[index].sum() + result.flow_outside[index].sum()), 1.0)
        flow_ax.stairs(result.flow_hist[index] / total, result.flow_edges_pxps, color=colour,
                       label=stats.name.replace("_", " "))  # fmt: skip
        total = max(float(result.tau_hist[index].sum() + result.tau_outside[index].sum()), 1.0)
        tau_ax.stairs(result.tau_hist[index] / total, result.tau_edges_s, color=colour,
                      label=stats.name.replace("_", " "))  # fmt: skip
    for ax, label in ((flow_ax, "flow magnitude |v| [px/s]"), (tau_ax, "feature tau [s]")):
        ax.set_xscale("log")
        ax.set_xlabel(label)
        ax.set_ylabel("fraction of the region's features per bin")
        ax.legend(fontsize=6)
    flow_ax.set_title("optical-flow histogram", fontsize=9)
    tau_ax.set_title("tau histogram", fontsize=9)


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
    fig = new_figure(7.0, 4.6, title=f"keypoint map, {caption}")
    ax: Any = fig.subplots(1, 1)
    draw_keypoints(ax, fig, result, layout)
    save_png(fig, paths[2])
    fig = new_figure(11.0, 4.0, title=f"histograms, {caption}")
    left, right = fig.subplots(1, 2)
    draw_histograms(left, right, result)
    save_png(fig, paths[3])
    return paths

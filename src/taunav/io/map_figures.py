"""Figures of the flow and tau maps (:mod:`taunav.perception.maps`), as figures or RGB arrays.

The drawing shared by ``taunav maps`` (PNG files, :mod:`taunav.experiments.maps_plots`), the
thesis figures of ``taunav reproduce`` and the ROS maps node (sensor_msgs/Image topics,
:mod:`taunav.ros.nodes.maps`): axis-level functions (the image plane with the regions and the
averaged flow field, per-region bars, the heat maps, the keypoint map, the histograms), the two
figures the ROS node publishes and ``taunav maps`` writes (:func:`keypoint_map_figure`,
:func:`histogram_figure`), and :func:`figure_rgb`, a figure rendered to a uint8 RGB array.
matplotlib's object API on the Agg canvas (no pyplot state, no files, no display): it lives
below :mod:`taunav.ros` so that a robot-side node can draw what ``taunav maps`` draws.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from taunav.errors import InputError

if TYPE_CHECKING:
    import numpy.typing as npt
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from taunav.perception.maps import FlowMapsResult
    from taunav.perception.roi import RoiLayout

__all__ = [
    "HISTOGRAM_SIZE_IN",
    "KEYPOINT_MAP_SIZE_IN",
    "draw_flow_field",
    "draw_heatmap",
    "draw_histograms",
    "draw_keypoints",
    "draw_region_bars",
    "draw_regions",
    "figure_rgb",
    "histogram_figure",
    "keypoint_map_figure",
    "new_figure",
]

#: (width, height) of the keypoint map figure, inches: keypoints and density side by side.
KEYPOINT_MAP_SIZE_IN = (12.0, 4.4)
#: (width, height) of the histogram figure, inches: |v| and tau side by side.
HISTOGRAM_SIZE_IN = (11.0, 4.0)


def new_figure(width_in: float, height_in: float, *, title: str) -> Figure:
    """A constrained-layout Agg figure with a suptitle."""
    from matplotlib.figure import Figure  # noqa: PLC0415  (heavy; only when drawing)

    fig = Figure(figsize=(width_in, height_in), layout="constrained")
    fig.suptitle(title, fontsize=11)
    return fig


def figure_rgb(fig: Figure, *, width_px: int) -> npt.NDArray[np.uint8]:
    """``fig`` rendered on the Agg canvas ``width_px`` pixels wide: shape (H, W, 3), uint8 RGB.

    The height follows the figure's aspect ratio; the same figure at the same width gives the
    same pixels.

    Raises:
        InputError: If ``width_px`` is not an integer in [64, 8192].
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: PLC0415

    given: object = width_px
    if isinstance(given, bool) or not isinstance(given, int) or not 64 <= width_px <= 8192:
        msg = f"figure_rgb: expected a width in [64, 8192] px, got {width_px!r}"
        raise InputError(msg)
    canvas: Any = FigureCanvasAgg(fig)  # matplotlib's canvas methods are untyped
    width_in = float(fig.get_size_inches()[0])
    # A hair over width_px / width_in: Agg truncates width_in * dpi, which must not fall short.
    fig.set_dpi(width_px / width_in * (1.0 + 1e-9))
    canvas.draw()
    rgba = np.asarray(canvas.buffer_rgba())
    return np.ascontiguousarray(rgba[..., :3], dtype=np.uint8)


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


def keypoint_map_figure(result: FlowMapsResult, layout: RoiLayout, *, caption: str) -> Figure:
    """The keypoint map (thesis 4.2's extra node, fig. 5.6): keypoints and feature density.

    Left, every kept feature at its position coloured by its tau (:func:`draw_keypoints`);
    right, the features per frame in each grid cell (:func:`draw_heatmap`); the regions on both.
    """
    fig = new_figure(*KEYPOINT_MAP_SIZE_IN, title=f"keypoint map, {caption}")
    left, right = fig.subplots(1, 2)
    draw_keypoints(left, fig, result, layout)
    left.set_title("features coloured by tau", fontsize=9)
    draw_heatmap(right, fig, result, layout, what="density")
    return fig


def histogram_figure(result: FlowMapsResult, *, caption: str) -> Figure:
    """The optical-flow histogram (thesis 4.2's extra node): |v| and tau per region."""
    fig = new_figure(*HISTOGRAM_SIZE_IN, title=f"histograms, {caption}")
    left, right = fig.subplots(1, 2)
    draw_histograms(left, right, result)
    return fig

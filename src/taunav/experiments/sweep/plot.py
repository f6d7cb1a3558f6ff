"""Figures of a sweep: metrics over one swept key (lines) or two (heatmaps), with 95 % intervals.

Rows are aggregated over seeds: rates (``success`` and other true/false metrics) with Wilson
score intervals, numbers (``centreline_rms_m``, ...) as mean and Student-t interval. Columns of
the figure are worlds (line plots: one line per combination of the other swept keys; heatmaps:
one panel per world and combination), rows are metrics.

On a ``laws.kf`` x ``laws.km`` heatmap the Tau Balancing no-oscillation boundary of eq. (6.4)
is drawn twice (:class:`GainBoundary`): as derived from the linearisation (ERRATA.md E3,
``TwoPairTauBalancing.no_oscillation``: real eigenvalues iff
``(1+R)^2 (k_f f_f^2 + k_m f_m^2)^2 > 2 v^2 (k_f f_f + k_m f_m)``) and as the thesis prints it
(``f_f^3 k_f + f_m^3 k_m = 2/(1+R)^2``, carried to speed v by reading k as k / v^2), so the
measured onset of oscillation (``centreline_crossings``) can be set against both.
"""

from __future__ import annotations

import io
import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Final

import numpy as np

from taunav.errors import InputError
from taunav.experiments.sweep.results import mean_interval, wilson_interval
from taunav.io.atomic import atomic_path

if TYPE_CHECKING:
    import os
    from collections.abc import Callable, Mapping, Sequence

    from taunav.experiments.episode import RunConfig
    from taunav.sim.world import World
    from taunav.types import FloatArray

__all__ = [
    "DEFAULT_METRICS",
    "GAIN_KEYS",
    "CellStat",
    "GainBoundary",
    "aggregate",
    "corridor_half_width_m",
    "gain_boundary_for_row",
    "plot_sweep",
    "swept_columns",
]

#: What ``taunav sweep plot`` draws unless told otherwise.
DEFAULT_METRICS: Final = ("success", "centreline_rms_m")
#: The (x, y) keys of a Tau Balancing gain heatmap that gets the theory's boundaries.
GAIN_KEYS: Final = ("laws.kf", "laws.km")
_NOT_SWEPT: Final = frozenset({"task_key", "world", "seed", "sample"})
_MAX_LINES: Final = 8
_MAX_PANELS: Final = 8
_LOG_SPAN: Final = 20.0  # positive values spanning this ratio or more get a log axis
_LABELS: Final = {
    "success": "success rate",
    "centreline_rms_m": "centreline RMS [m]",
    "centreline_crossings": "centreline crossings",
    "min_clearance_m": "min clearance [m]",
    "time_s": "time [s]",
}


@dataclass(frozen=True)
class CellStat:
    """A metric aggregated over the rows of one plot cell.

    Attributes:
        mean: Mean (a rate for true/false metrics).
        low: Lower end of the 95 % interval.
        high: Upper end of the 95 % interval.
        runs: Rows with a value.
    """

    mean: float
    low: float
    high: float
    runs: int


def aggregate(values: Sequence[Any]) -> CellStat | None:
    """Mean and 95 % interval of a metric's values (None and non-finite values ignored).

    True/false values give a rate with a Wilson interval; numbers a mean with a t interval
    (clipped at 0 when no value is negative).
    """
    present = [v for v in values if v is not None]
    if not present:
        return None
    if all(isinstance(v, bool) for v in present):
        successes = sum(present)
        low, high = wilson_interval(successes, len(present))
        return CellStat(successes / len(present), low, high, len(present))
    numbers = [float(v) for v in present if isinstance(v, int | float)]
    stat = mean_interval(numbers)
    if stat is None:
        return None
    finite = [v for v in numbers if math.isfinite(v)]
    # Counts and distances cannot be negative: a t interval reaching below 0 stops there.
    low = max(stat[1], 0.0) if min(finite) >= 0.0 else stat[1]
    return CellStat(stat[0], low, stat[2], len(finite))


def swept_columns(rows: Sequence[Mapping[str, Any]], columns: Sequence[str]) -> list[str]:
    """The columns among ``columns`` that take more than one value in ``rows``."""
    varying = []
    for column in columns:
        if column in _NOT_SWEPT:
            continue
        values = {_key(r.get(column)) for r in rows}
        if len(values) > 1:
            varying.append(column)
    return varying


def _key(value: Any) -> Any:
    return round(value, 12) if isinstance(value, float) else value


def corridor_half_width_m(world: World) -> float:
    """R of the theory: wall clearance at the middle of the first centreline segment, metres.

    Raises:
        InputError: If the world has no centreline.
    """
    from taunav.sim.world import world_clearance_m  # noqa: PLC0415

    if world.centreline is None:
        msg = f"world {world.name!r}: no centreline, so no corridor half-width for the theory"
        raise InputError(msg)
    (x0, y0), (x1, y1) = world.centreline[0], world.centreline[1]
    return float(world_clearance_m(world, ((x0 + x1) / 2.0, (y0 + y1) / 2.0)))


@dataclass(frozen=True)
class GainBoundary:
    """The no-oscillation boundary of two-pair Tau Balancing, eq. (6.4), in the kf x km plane.

    Units as the controller's gains (rad/s of yaw rate per second of tau difference, at the
    commanded speed). R is the corridor half-width in metres, standing for the thesis's
    unit-normalised R (ERRATA.md: the thesis eye's retina half-width is 1).

    Attributes:
        focal_far: f_f = tan(phi_1) of the far regions.
        focal_mid: f_m = tan(phi_2) of the inner regions.
        half_width_m: R.
        speed_mps: v, the commanded speed.
    """

    focal_far: float
    focal_mid: float
    half_width_m: float
    speed_mps: float

    @classmethod
    def from_config(cls, config: RunConfig, world: World) -> GainBoundary:
        """The boundary of a run configuration (camera hFOV, region layout, speed) in a world.

        f = 1 / (a tan(hfov / 2)) with a the normalised distance of the region's centre column
        from the principal point (``theory.focal_from_image_fraction``): far = ``far_left``,
        inner = ``left`` (0.75 and 1/3 in the default layout).
        """
        from taunav.perception.roi import RoiLayout  # noqa: PLC0415
        from taunav.theory import focal_from_image_fraction  # noqa: PLC0415

        layout = RoiLayout.preset(config.layout)
        regions = {r.name: r for r in layout.regions}
        fractions = []
        for name in ("far_left", "left"):
            if name not in regions:
                msg = f"layout {layout.name}: no {name!r} region, so no eq. (6.4) boundary"
                raise InputError(msg)
            region = regions[name]
            fractions.append(abs(0.5 - (region.x0 + region.x1) / 2.0) / 0.5)
        hfov = config.camera.hfov_deg
        return cls(
            focal_far=focal_from_image_fraction(hfov_deg=hfov, image_fraction=fractions[0]),
            focal_mid=focal_from_image_fraction(hfov_deg=hfov, image_fraction=fractions[1]),
            half_width_m=corridor_half_width_m(world),
            speed_mps=config.robot.speed_mps,
        )

    def derived_margin(self, kf: float, km: float) -> float:
        """T^2/4 - D of the linearisation (ERRATA.md E3): > 0 iff no oscillation. Gains > 0."""
        from taunav.theory import TwoPairTauBalancing  # noqa: PLC0415

        law = TwoPairTauBalancing(
            gain_far=kf, gain_mid=km, focal_far=self.focal_far, focal_mid=self.focal_mid,
            half_width_m=self.half_width_m, speed_mps=self.speed_mps,
        )  # fmt: skip
        return law.discriminant()

    def printed_margin(self, kf: float, km: float) -> float:
        """f_f^3 k_f + f_m^3 k_m - 2 v^2 / (1+R)^2: > 0 where the thesis promises no oscillation.

        The printed condition (v = 1) with k read as k / v^2, as LawsConfig documents.
        """
        weighted = self.focal_far**3 * kf + self.focal_mid**3 * km
        return weighted - 2.0 * self.speed_mps**2 / (1.0 + self.half_width_m) ** 2

    def margins(
        self, kf_values: FloatArray, km_values: FloatArray
    ) -> tuple[FloatArray, FloatArray]:
        """Both margins on the grid ``kf_values`` x ``km_values``, shape (len(km), len(kf))."""
        derived = np.array([[self.derived_margin(float(kf), float(km)) for kf in kf_values]
                            for km in km_values])  # fmt: skip
        printed = np.array([[self.printed_margin(float(kf), float(km)) for kf in kf_values]
                            for km in km_values])  # fmt: skip
        return derived, printed


def gain_boundary_for_row(meta: Mapping[str, Any], row: Mapping[str, Any]) -> GainBoundary:
    """The eq. (6.4) boundary for the world and configuration of one result row.

    Args:
        meta: The sweep's ``sweep.json`` (its ``spec.config``, ``world_refs``, ``columns``).
        row: A flat result row; its swept configuration keys other than the gains count.

    Raises:
        TaunavError: If the world cannot be rebuilt or has no centreline, or the layout has no
            far and inner regions.
    """
    from taunav.experiments.episode import run_config  # noqa: PLC0415
    from taunav.experiments.families import WorldFamily, family_parameters  # noqa: PLC0415
    from taunav.experiments.sweep.spec import SAMPLE_COLUMN, WorldEntry  # noqa: PLC0415

    spec = meta.get("spec", {})
    label = str(row.get("world"))
    entry_data = next((w for w in spec.get("worlds", []) if w.get("label") == label), None)
    if entry_data is None:
        msg = f"sweep.json: no world {label!r} in the spec"
        raise InputError(msg)
    family = None if entry_data.get("family") is None else WorldFamily(entry_data["family"])
    params: tuple[tuple[str, Any], ...] = ()
    if family is not None:
        params = tuple(
            (name, row[f"world.{name}"])
            for name in family_parameters(family)
            if name != "p" and row.get(f"world.{name}") is not None
        )
    ref = meta.get("world_refs", {}).get(label)
    world = WorldEntry(label=label, ref=ref, family=family, params=params).build()
    overrides = dict(spec.get("config", {}))
    for column in meta.get("columns", []):
        if column in _NOT_SWEPT or column == SAMPLE_COLUMN or column.startswith("world."):
            continue
        if column not in GAIN_KEYS and row.get(column) is not None:
            overrides[column] = row[column]
    return GainBoundary.from_config(run_config(overrides), world)


# -------------------------------------------------------------------------------------- axes


def _axis_values(rows: Sequence[Mapping[str, Any]], column: str) -> list[Any]:
    values: list[Any] = []
    for row in rows:
        value = row.get(column)
        if value is not None and _key(value) not in [_key(v) for v in values]:
            values.append(value)
    if all(isinstance(v, int | float) and not isinstance(v, bool) for v in values):
        return sorted(values)
    return values


def _numeric(values: Sequence[Any]) -> bool:
    return bool(values) and all(
        isinstance(v, int | float) and not isinstance(v, bool) for v in values
    )


def _log_axis(values: Sequence[Any]) -> bool:
    return (
        _numeric(values)
        and min(values) > 0
        and len(values) > 2
        and max(values) / min(values) >= _LOG_SPAN
    )


def _group(
    rows: Sequence[Mapping[str, Any]], columns: Sequence[str]
) -> dict[tuple[Any, ...], list[Mapping[str, Any]]]:
    groups: dict[tuple[Any, ...], list[Mapping[str, Any]]] = {}
    for row in rows:
        groups.setdefault(tuple(_key(row.get(c)) for c in columns), []).append(row)
    return groups


def _label(columns: Sequence[str], values: Sequence[Any]) -> str:
    return ", ".join(f"{c}={v:g}" if isinstance(v, float) else f"{c}={v}"
                     for c, v in zip(columns, values, strict=True))  # fmt: skip


# ------------------------------------------------------------------------------------- plots


def _line_panel(
    ax: Any,
    rows: Sequence[Mapping[str, Any]],
    *,
    x: str,
    metric: str,
    series: Sequence[str],
) -> None:
    xs = _axis_values(rows, x)
    numeric = _numeric(xs)
    positions = np.asarray(xs, dtype=np.float64) if numeric else np.arange(len(xs), dtype=float)
    for values, members in _group(rows, series).items():
        stats = [aggregate([r.get(metric) for r in members if _key(r.get(x)) == _key(v)])
                 for v in xs]  # fmt: skip
        keep = [i for i, s in enumerate(stats) if s is not None]
        present = [s for s in stats if s is not None]
        if not present:
            continue
        mean = np.array([s.mean for s in present])
        low = np.array([s.low for s in present])
        high = np.array([s.high for s in present])
        where = positions[keep]
        label = _label(series, values) if series else None
        (line,) = ax.plot(where, mean, marker="o", markersize=4, label=label)
        ax.fill_between(where, low, high, color=line.get_color(), alpha=0.2, linewidth=0)
    if not numeric:
        ax.set_xticks(positions, [str(v) for v in xs])
    elif _log_axis(xs):
        ax.set_xscale("log")
    if metric == "success":
        ax.set_ylim(-0.03, 1.03)
    ax.grid(visible=True, alpha=0.3)
    if series and len(_group(rows, series)) > 1:
        ax.legend(fontsize=6)


def _cell_text(stat: CellStat, *, rate: bool) -> str:
    if rate:
        return f"{100 * stat.mean:.0f}%\n[{100 * stat.low:.0f}, {100 * stat.high:.0f}]"
    return f"{stat.mean:.2g}\n[{stat.low:.2g}, {stat.high:.2g}]"


def _cells(
    rows: Sequence[Mapping[str, Any]],
    *,
    x: str,
    y: str,
    metric: str,
    xs: Sequence[Any],
    ys: Sequence[Any],
) -> tuple[FloatArray, list[list[str]]]:
    """Cell means, shape (len(ys), len(xs)) (NaN where empty), and their "mean [low, high]"."""
    grid = np.full((len(ys), len(xs)), np.nan)
    text = [["" for _ in xs] for _ in ys]
    for i, vy in enumerate(ys):
        for j, vx in enumerate(xs):
            cell = [r.get(metric) for r in rows
                    if _key(r.get(x)) == _key(vx) and _key(r.get(y)) == _key(vy)]  # fmt: skip
            stat = aggregate(cell)
            if stat is not None:
                grid[i, j] = stat.mean
                text[i][j] = _cell_text(stat, rate=metric == "success")
    return grid, text


def _heatmap_panel(
    ax: Any,
    rows: Sequence[Mapping[str, Any]],
    *,
    x: str,
    y: str,
    metric: str,
    boundary: GainBoundary | None,
) -> Any:
    xs, ys = _axis_values(rows, x), _axis_values(rows, y)
    grid, text = _cells(rows, x=x, y=y, metric=metric, xs=xs, ys=ys)
    # Cells are evenly spaced whatever the values (gain grids are rarely uniform); the theory's
    # curves are mapped into the same index coordinates (see _index_of).
    centres_x = np.arange(len(xs), dtype=np.float64)
    centres_y = np.arange(len(ys), dtype=np.float64)
    vmin, vmax = (0.0, 1.0) if metric == "success" else (None, None)
    cmap = "RdYlGn" if metric == "success" else "viridis"
    mesh = ax.pcolormesh(
        np.arange(len(xs) + 1) - 0.5, np.arange(len(ys) + 1) - 0.5, np.ma.masked_invalid(grid),
        cmap=cmap, vmin=vmin, vmax=vmax, shading="flat",
    )  # fmt: skip
    for i in range(len(ys)):
        for j in range(len(xs)):
            if text[i][j]:
                ax.text(centres_x[j], centres_y[i], text[i][j], ha="center", va="center",
                        fontsize=6, color="black")  # fmt: skip
    numeric = _numeric(xs) and _numeric(ys)
    ax.set_xticks(centres_x, [f"{v:g}" if numeric else str(v) for v in xs], fontsize=7)
    ax.set_yticks(centres_y, [f"{v:g}" if numeric else str(v) for v in ys], fontsize=7)
    handles = []
    if boundary is not None and numeric and len(xs) > 1 and len(ys) > 1:
        handles = _draw_boundary(ax, boundary, [float(v) for v in xs], [float(v) for v in ys],
                                 swap=(x, y) != GAIN_KEYS)  # fmt: skip
    ax.set_xlim(-0.5, len(xs) - 0.5)
    ax.set_ylim(-0.5, len(ys) - 0.5)
    return mesh, handles


def _extended(values: Sequence[float]) -> tuple[FloatArray, FloatArray]:
    """Values with a half step added at each end, and their index coordinates (-0.5 .. n-0.5)."""
    v = np.asarray(values, dtype=np.float64)
    ends = (v[0] - (v[1] - v[0]) / 2.0, v[-1] + (v[-1] - v[-2]) / 2.0)
    real = np.concatenate([[ends[0]], v, [ends[1]]])
    index = np.concatenate([[-0.5], np.arange(len(v), dtype=np.float64), [len(v) - 0.5]])
    return real, index


def _samples(values: Sequence[float], count: int = 200) -> tuple[FloatArray, FloatArray]:
    """Gains over a heatmap axis (> 0, as the theory needs) and their index coordinates.

    Samples are dense in index space, so the curve is as smooth in every cell; the real value of
    an index is piecewise linear between the cell centres.
    """
    real, index = _extended(values)
    where = np.linspace(index[0], index[-1], count)
    gains = np.maximum(np.interp(where, index, real), 1e-9)
    return gains, where


def _draw_boundary(
    ax: Any, boundary: GainBoundary, xs: Sequence[float], ys: Sequence[float], *, swap: bool
) -> list[Any]:
    """Draw both eq. (6.4) boundaries in index coordinates; return their legend handles."""
    from matplotlib.lines import Line2D  # noqa: PLC0415

    gains_x, where_x = _samples(xs)
    gains_y, where_y = _samples(ys)
    kf, km = (gains_y, gains_x) if swap else (gains_x, gains_y)
    derived, printed = boundary.margins(kf, km)
    if swap:
        derived, printed = derived.T, printed.T
    handles = []
    if np.nanmin(derived) < 0.0 < np.nanmax(derived):
        ax.contour(where_x, where_y, derived, levels=[0.0], colors="black", linewidths=1.6)
        handles.append(Line2D([], [], color="black", linewidth=1.6,
                              label="derived: (1+R)²S₂² = 2v²S₁"))  # fmt: skip
    if np.nanmin(printed) < 0.0 < np.nanmax(printed):
        ax.contour(where_x, where_y, printed, levels=[0.0], colors="magenta", linewidths=1.4,
                   linestyles="dashed")  # fmt: skip
        handles.append(Line2D([], [], color="magenta", linewidth=1.4, linestyle="dashed",
                              label="printed: f_f³k_f + f_m³k_m = 2v²/(1+R)²"))  # fmt: skip
    return handles


def _layout(
    rows: Sequence[Mapping[str, Any]], others: list[str], *, lines: bool
) -> tuple[list[str], list[str]]:
    """Panel columns and line-series columns.

    Lines split a world's panel by the other swept columns (pooled if that makes too many
    lines); heatmaps get a panel per combination (pooled beyond a few panels).
    """
    if lines:
        return ["world"], others if len(_group(rows, others)) <= _MAX_LINES else []
    panel_columns = ["world", *others]
    if len(_group(rows, panel_columns)) > _MAX_PANELS:
        panel_columns = ["world"]
    return panel_columns, []


def plot_sweep(
    rows: Sequence[Mapping[str, Any]],
    out_path: str | os.PathLike[str],
    *,
    x: str,
    y: str | None = None,
    metrics: Sequence[str] = DEFAULT_METRICS,
    columns: Sequence[str] = (),
    boundary: Callable[[Sequence[Mapping[str, Any]]], GainBoundary | None] | None = None,
    title: str | None = None,
) -> Path:
    """Draw metrics over ``x`` (lines) or ``x`` x ``y`` (heatmaps) and write a PNG atomically.

    Args:
        rows: Flat result rows (:func:`~taunav.experiments.sweep.results.read_results`).
        out_path: PNG to write.
        x: Swept column on the horizontal axis.
        y: Swept column on the vertical axis (heatmaps), or None (lines).
        metrics: Metric columns, one figure row each.
        columns: Swept columns of the sweep (the others become lines or panels); default: every
            column that varies in ``rows`` apart from the metrics.
        boundary: For a ``laws.kf`` x ``laws.km`` heatmap: gives the GainBoundary of a panel
            from its rows (None: draw none there); e.g. :func:`gain_boundary_for_row`.
        title: Figure title.

    Returns:
        The path written.

    Raises:
        InputError: If there are no rows, or ``x``, ``y`` or a metric is not a column.
    """
    from matplotlib.figure import Figure  # noqa: PLC0415  (heavy; only when drawing)

    if not rows:
        msg = "plot: the results hold no rows"
        raise InputError(msg)
    available = set().union(*(r.keys() for r in rows))
    for name, what in [(x, "--x"), *([(y, "--y")] if y else []), *((m, "metric") for m in metrics)]:
        if name not in available:
            options = ", ".join(sorted(c for c in available if c not in _NOT_SWEPT))
            msg = f"plot: {what} {name!r} is not a column of the results (columns: {options})"
            raise InputError(msg)
    others = [c for c in (columns or swept_columns(rows, sorted(available))) if c not in (x, y)]
    panel_columns, series = _layout(rows, [c for c in others if c not in metrics], lines=y is None)
    panels = _group(rows, panel_columns)
    legend: list[Any] = []
    note = ""
    ncols, nrows = len(panels), len(metrics)
    fig = Figure(figsize=(max(4.2, 4.4 * ncols), 3.4 * nrows + 0.6), layout="constrained")
    axes = fig.subplots(nrows, ncols, squeeze=False)
    for col, (panel_key, members) in enumerate(panels.items()):
        for row_index, metric in enumerate(metrics):
            ax = axes[row_index][col]
            if y is None:
                _line_panel(ax, members, x=x, metric=metric, series=series)
            else:
                gains = None
                if boundary is not None and (x, y) in (GAIN_KEYS, GAIN_KEYS[::-1]):
                    gains = boundary(members)
                mesh, handles = _heatmap_panel(ax, members, x=x, y=y, metric=metric, boundary=gains)
                if handles and not legend and gains is not None:
                    legend = handles
                    note = (
                        f"no oscillation above each line (R = {gains.half_width_m:.2f} m, "
                        f"v = {gains.speed_mps:g} m/s, f_f = {gains.focal_far:.3f}, "
                        f"f_m = {gains.focal_mid:.3f})"
                    )
                fig.colorbar(mesh, ax=ax, shrink=0.85, label=_LABELS.get(metric, metric))
                ax.set_ylabel(y)
            if row_index == 0:
                ax.set_title(_label(panel_columns, panel_key), fontsize=8)
            if y is None:
                ax.set_ylabel(_LABELS.get(metric, metric))
            ax.set_xlabel(x)
    if legend:
        fig.legend(handles=legend, loc="outside lower center", ncols=2, fontsize=7, title=note,
                   title_fontsize=7)  # fmt: skip
    seeds = {r.get("seed") for r in rows}
    fig.suptitle(
        title or f"{len(rows)} episodes, {len(seeds)} seeds per point; 95 % intervals",
        fontsize=10,
    )
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=120, metadata={"Software": None})
    path = Path(out_path)
    with atomic_path(path) as tmp:
        tmp.write_bytes(buffer.getvalue())
    return path

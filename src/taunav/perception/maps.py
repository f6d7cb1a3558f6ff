"""Where flow and taus lie in the image: region statistics, heat maps, keypoints, histograms.

The thesis chose its five regions after looking at the spatial distribution of the optical flow
field and of the taus (section 5.2, fig. 5.6; chapter 8, figs. 8.1, 8.4, 8.11, 8.15, averaged
over 8 and 5 regions), with extra ROS nodes for a keypoint map and an optical-flow histogram
(section 4.2). :class:`FlowMaps` accumulates those numbers over any sequence of flow fields
(the sense phases of a run, the frames of a bag or a video) and :meth:`FlowMaps.result` gives a
:class:`FlowMapsResult` with a JSON form (missing values are ``None``, never NaN).

Per region of a layout (membership as :meth:`RoiLayout.membership`): tracked features, the
mean flow magnitude |v| in px/s and the mean flow vector, and the pooled per-feature taus of
eq. 3.7 reduced as the thesis reduces them (section 5.2: the trimmed mean of Listing 5.1,
missing below ``tau.min_count``) with their spread (standard deviation of the trimmed samples)
and quartiles. Over a grid of image cells: features per frame and mean flow. Keypoints: the
positions and taus of the features, decimated deterministically to a bounded number. Histograms:
per region, of |v| and of tau on fixed logarithmic bins (so frames can stream through).

Pure: numpy only, no I/O, no plotting (that is :mod:`taunav.experiments.maps`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Final

import numpy as np
import numpy.typing as npt

from taunav.errors import ConfigError, InputError
from taunav.perception.roi import RoiLayout, TauFilterConfig, trim_sorted, trimmed_mean
from taunav.perception.tau import tau_from_flow
from taunav.types import FloatArray, FlowField

__all__ = ["FlowMaps", "FlowMapsResult", "MapConfig", "RegionStats", "json_number"]

#: Keys of one region in the JSON form, in order.
REGION_KEYS: Final = (
    "name", "rect", "features", "features_per_frame", "flow_mean_pxps", "flow_vector_pxps",
    "tau_mean_s", "tau_spread_s", "tau_median_s", "tau_quartiles_s", "tau_count", "tau_samples",
)  # fmt: skip


def json_number(value: float) -> float | None:
    """``value`` as a float for JSON, None where it is NaN or infinite."""
    number = float(value)
    return number if math.isfinite(number) else None


def _check_int(name: str, value: object, *, low: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < low:
        msg = f"MapConfig.{name}: expected an integer >= {low}, got {value!r}"
        raise ConfigError(msg)
    return value


def _check_positive(name: str, value: object) -> float:
    number = math.nan
    if not isinstance(value, bool) and isinstance(value, int | float):
        number = float(value)
    if not (math.isfinite(number) and number > 0.0):
        msg = f"MapConfig.{name}: expected a finite number > 0, got {value!r}"
        raise ConfigError(msg)
    return number


@dataclass(frozen=True)
class MapConfig:
    """How finely the maps resolve the image and the values.

    Attributes:
        grid_cols: Heat-map cells across the image width.
        grid_rows: Heat-map cells down the image height.
        max_keypoints: Most keypoints kept for the keypoint map (every 2^k-th feature is kept,
            k growing as needed, so the map covers the whole input evenly).
        flow_min_pxps: Lowest edge of the |v| histogram, px/s (below: the underflow count).
        flow_max_pxps: Highest edge of the |v| histogram, px/s (above: the overflow count).
        tau_min_s: Lowest edge of the tau histogram, seconds.
        tau_max_s: Highest edge of the tau histogram, seconds.
        bins: Logarithmic bins of each histogram.
    """

    grid_cols: int = 24
    grid_rows: int = 15
    max_keypoints: int = 20000
    flow_min_pxps: float = 0.1
    flow_max_pxps: float = 1.0e4
    tau_min_s: float = 0.01
    tau_max_s: float = 1.0e3
    bins: int = 50

    def __post_init__(self) -> None:
        for name, low in (("grid_cols", 1), ("grid_rows", 1), ("max_keypoints", 1), ("bins", 1)):
            _check_int(name, getattr(self, name), low=low)
        for lo, hi in (("flow_min_pxps", "flow_max_pxps"), ("tau_min_s", "tau_max_s")):
            bottom = _check_positive(lo, getattr(self, lo))
            top = _check_positive(hi, getattr(self, hi))
            if not bottom < top:
                msg = f"MapConfig: expected {lo} < {hi}, got {bottom:g} and {top:g}"
                raise ConfigError(msg)

    def flow_edges_pxps(self) -> FloatArray:
        """The |v| histogram's bin edges, px/s (``bins + 1``, logarithmic)."""
        return np.geomspace(self.flow_min_pxps, self.flow_max_pxps, self.bins + 1)

    def tau_edges_s(self) -> FloatArray:
        """The tau histogram's bin edges, seconds (``bins + 1``, logarithmic)."""
        return np.geomspace(self.tau_min_s, self.tau_max_s, self.bins + 1)


@dataclass(frozen=True)
class RegionStats:
    """One region's numbers over the whole input.

    Attributes:
        name: Region name.
        rect: (x0, y0, x1, y1), fractions of W and H.
        features: Tracked features that fell in the region, summed over the frames.
        features_per_frame: ``features`` over the number of flow fields.
        flow_mean_pxps: Mean |v| of those features, px/s; NaN without features.
        flow_vector_pxps: Mean (vx, vy), px/s (OpenCV axes: x right, y down); NaN without.
        tau_mean_s: Trimmed mean of the pooled taus (thesis 5.2); NaN below ``min_count``.
        tau_spread_s: Standard deviation of the trimmed taus; NaN below ``min_count``.
        tau_median_s: Median of the pooled taus; NaN without any.
        tau_quartiles_s: (25th, 75th) percentiles of the pooled taus; NaN without any.
        tau_count: Taus left after trimming.
        tau_samples: Taus pooled (features with a defined tau).
    """

    name: str
    rect: tuple[float, float, float, float]
    features: int
    features_per_frame: float
    flow_mean_pxps: float
    flow_vector_pxps: tuple[float, float]
    tau_mean_s: float
    tau_spread_s: float
    tau_median_s: float
    tau_quartiles_s: tuple[float, float]
    tau_count: int
    tau_samples: int

    def to_json(self) -> dict[str, Any]:
        """The region as JSON-ready values (None for a missing number)."""
        return {
            "name": self.name,
            "rect": list(self.rect),
            "features": self.features,
            "features_per_frame": json_number(self.features_per_frame),
            "flow_mean_pxps": json_number(self.flow_mean_pxps),
            "flow_vector_pxps": [json_number(v) for v in self.flow_vector_pxps],
            "tau_mean_s": json_number(self.tau_mean_s),
            "tau_spread_s": json_number(self.tau_spread_s),
            "tau_median_s": json_number(self.tau_median_s),
            "tau_quartiles_s": [json_number(v) for v in self.tau_quartiles_s],
            "tau_count": self.tau_count,
            "tau_samples": self.tau_samples,
        }


@dataclass(frozen=True)
class FlowMapsResult:
    """Everything :class:`FlowMaps` measured (arrays read-only).

    Attributes:
        layout: Layout name.
        width_px: Image width W.
        height_px: Image height H.
        frames: Flow fields accumulated.
        principal_point_px: (cx, cy) the taus were measured from.
        regions: Per region, layout order.
        density: Shape (grid_rows, grid_cols), features per frame in each cell.
        cell_flow_pxps: Same shape, mean |v| in each cell, px/s; NaN in empty cells.
        cell_vector_pxps: Shape (grid_rows, grid_cols, 2), mean (vx, vy), px/s; NaN if empty.
        cell_px: (width, height) of one cell, pixels.
        keypoints: Shape (K, 3): x_px, y_px, tau_s of the kept features (with a tau).
        keypoint_stride: Every how many-th feature with a tau was kept.
        flow_edges_pxps: |v| histogram edges, px/s.
        flow_hist: Shape (R, bins), |v| counts per region; ``flow_outside`` (R, 2) holds the
            counts below and above the edges.
        flow_outside: See ``flow_hist``.
        tau_edges_s: Tau histogram edges, seconds.
        tau_hist: Shape (R, bins), tau counts per region.
        tau_outside: Shape (R, 2), tau counts below and above the edges.
    """

    layout: str
    width_px: int
    height_px: int
    frames: int
    principal_point_px: tuple[float, float]
    regions: tuple[RegionStats, ...]
    density: FloatArray
    cell_flow_pxps: FloatArray
    cell_vector_pxps: FloatArray
    cell_px: tuple[float, float]
    keypoints: FloatArray
    keypoint_stride: int
    flow_edges_pxps: FloatArray
    flow_hist: FloatArray
    flow_outside: FloatArray
    tau_edges_s: FloatArray
    tau_hist: FloatArray
    tau_outside: FloatArray

    def region(self, name: str) -> RegionStats:
        """The region called ``name``.

        Raises:
            InputError: For a name the layout does not have.
        """
        for region in self.regions:
            if region.name == name:
                return region
        msg = f"FlowMapsResult: no region {name!r}; regions are {[r.name for r in self.regions]}"
        raise InputError(msg)

    def to_json(self) -> dict[str, Any]:
        """The numbers as JSON-ready values (None where missing; keypoints left out)."""

        def grid(values: FloatArray) -> list[Any]:
            return [[json_number(v) for v in row] for row in values.tolist()]

        names = [r.name for r in self.regions]

        def per_region(values: FloatArray) -> dict[str, list[int]]:
            return {n: [int(v) for v in row] for n, row in zip(names, values, strict=True)}

        return {
            "layout": self.layout,
            "width_px": self.width_px,
            "height_px": self.height_px,
            "frames": self.frames,
            "principal_point_px": list(self.principal_point_px),
            "regions": [r.to_json() for r in self.regions],
            "heatmap": {
                "cell_px": list(self.cell_px),
                "features_per_frame": grid(self.density),
                "flow_mean_pxps": grid(self.cell_flow_pxps),
            },
            "keypoints": {"kept": int(self.keypoints.shape[0]), "stride": self.keypoint_stride},
            "histograms": {
                "flow_edges_pxps": [float(v) for v in self.flow_edges_pxps],
                "tau_edges_s": [float(v) for v in self.tau_edges_s],
                "flow_counts": per_region(self.flow_hist),
                "flow_below_above": per_region(self.flow_outside),
                "tau_counts": per_region(self.tau_hist),
                "tau_below_above": per_region(self.tau_outside),
            },
        }


def _read_only(array: FloatArray) -> FloatArray:
    array.setflags(write=False)
    return array


def _histogram(values: FloatArray, edges: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Counts in ``edges`` and (below, above) counts; the top edge belongs to the last bin."""
    counts, _ = np.histogram(values, bins=edges)
    below = np.count_nonzero(values < edges[0])
    above = np.count_nonzero(values > edges[-1])
    return counts.astype(np.float64), np.array([below, above], dtype=np.float64)


class FlowMaps:
    """Accumulates region statistics, heat maps, keypoints and histograms over flow fields.

    Args:
        layout: Regions to report.
        tau: Trim fraction, minimum count and feature position of the taus (thesis 5.2).
        config: Grid, keypoint and histogram resolution.
        principal_point_px: (cx, cy) the taus are measured from; None = the image centre
            ``((W - 1) / 2, (H - 1) / 2)`` (the pipeline's default).
    """

    def __init__(
        self,
        layout: RoiLayout,
        *,
        tau: TauFilterConfig | None = None,
        config: MapConfig | None = None,
        principal_point_px: tuple[float, float] | None = None,
    ) -> None:
        self._layout = layout
        self._tau = TauFilterConfig() if tau is None else tau
        self._config = MapConfig() if config is None else config
        self._point = principal_point_px
        self._size: tuple[int, int] | None = None
        self._frames = 0
        regions = len(layout.regions)
        cells = (self._config.grid_rows, self._config.grid_cols)
        bins = self._config.bins
        self._features = np.zeros(regions, dtype=np.int64)
        self._speed_sum = np.zeros(regions)
        self._vector_sum = np.zeros((regions, 2))
        self._taus: list[list[FloatArray]] = [[] for _ in range(regions)]
        self._cell_count = np.zeros(cells)
        self._cell_speed = np.zeros(cells)
        self._cell_vector = np.zeros((*cells, 2))
        self._flow_edges = self._config.flow_edges_pxps()
        self._tau_edges = self._config.tau_edges_s()
        self._flow_hist = np.zeros((regions, bins))
        self._flow_outside = np.zeros((regions, 2))
        self._tau_hist = np.zeros((regions, bins))
        self._tau_outside = np.zeros((regions, 2))
        self._keypoints: list[FloatArray] = []
        self._keypoint_index: list[npt.NDArray[np.int64]] = []
        self._stride = 1
        self._seen = 0

    @property
    def frames(self) -> int:
        """Flow fields accumulated so far."""
        return self._frames

    def add(self, field: FlowField) -> None:
        """Accumulate one flow field.

        Raises:
            InputError: If ``field`` is not a FlowField or its image size differs from the
                first field's.
        """
        given: object = field
        if not isinstance(given, FlowField):
            msg = f"FlowMaps.add: expected a FlowField, got {type(given).__name__}"
            raise InputError(msg)
        size = (field.width_px, field.height_px)
        if self._size is None:
            self._size = size
        elif size != self._size:
            msg = (
                f"FlowMaps.add: a {size[0]}x{size[1]} flow field after "
                f"{self._size[0]}x{self._size[1]} ones; maps need one image size"
            )
            raise InputError(msg)
        self._frames += 1
        width, height = size
        with np.errstate(over="ignore", invalid="ignore"):
            speed = np.hypot(field.vx_pxps, field.vy_pxps)
        usable = np.isfinite(speed) & np.isfinite(field.x_px) & np.isfinite(field.y_px)
        x, y = field.x_px[usable], field.y_px[usable]
        vx, vy, speed = field.vx_pxps[usable], field.vy_pxps[usable], speed[usable]
        taus = tau_from_flow(
            field, principal_point_px=self._point, position=self._tau.feature_position
        )
        tau_all = np.full(field.x_px.shape, np.nan)
        tau_all[taus.valid] = taus.tau_s
        tau = tau_all[usable]
        has_tau = np.isfinite(tau)
        member = self._layout.membership(x, y, width_px=width, height_px=height)
        for r, inside in enumerate(member):
            self._features[r] += int(np.count_nonzero(inside))
            self._speed_sum[r] += float(speed[inside].sum())
            self._vector_sum[r] += (float(vx[inside].sum()), float(vy[inside].sum()))
            region_speed = speed[inside]
            counts, outside = _histogram(region_speed, self._flow_edges)
            self._flow_hist[r] += counts
            self._flow_outside[r] += outside
            region_taus = tau[inside & has_tau]
            self._taus[r].append(region_taus)
            counts, outside = _histogram(region_taus, self._tau_edges)
            self._tau_hist[r] += counts
            self._tau_outside[r] += outside
        self._add_cells(x, y, vx, vy, speed, width=width, height=height)
        self._add_keypoints(np.column_stack((x[has_tau], y[has_tau], tau[has_tau])))

    def _add_cells(
        self, x: FloatArray, y: FloatArray, vx: FloatArray, vy: FloatArray, speed: FloatArray,
        *, width: int, height: int,
    ) -> None:  # fmt: skip
        rows, cols = self._config.grid_rows, self._config.grid_cols
        # Pixel-centre cells, as the regions: column i covers [i / W, (i + 1) / W) of the width.
        u, v = x + 0.5, y + 0.5
        inside = (u >= 0.0) & (u <= width) & (v >= 0.0) & (v <= height)
        # A feature exactly on the right (bottom) edge belongs to the last cell, as in a region.
        col = np.minimum(np.floor(u[inside] / width * cols).astype(np.int64), cols - 1)
        row = np.minimum(np.floor(v[inside] / height * rows).astype(np.int64), rows - 1)
        flat = row * cols + col
        size = rows * cols
        self._cell_count += np.bincount(flat, minlength=size).reshape(rows, cols)
        self._cell_speed += np.bincount(flat, weights=speed[inside], minlength=size).reshape(
            rows, cols
        )
        for axis, values in enumerate((vx, vy)):
            self._cell_vector[..., axis] += np.bincount(
                flat, weights=values[inside], minlength=size
            ).reshape(rows, cols)

    def _add_keypoints(self, points: FloatArray) -> None:
        index = self._seen + np.arange(points.shape[0], dtype=np.int64)
        self._seen += points.shape[0]
        keep = index % self._stride == 0
        self._keypoints.append(points[keep])
        self._keypoint_index.append(index[keep])
        kept = sum(k.shape[0] for k in self._keypoints)
        if kept <= self._config.max_keypoints:
            return
        all_points = np.concatenate(self._keypoints)
        all_index = np.concatenate(self._keypoint_index)
        while all_points.shape[0] > self._config.max_keypoints:
            # Every 2^k-th feature of the whole input: the same choice however frames arrive.
            self._stride *= 2
            keep = all_index % self._stride == 0
            all_points, all_index = all_points[keep], all_index[keep]
        self._keypoints, self._keypoint_index = [all_points], [all_index]

    def _region_stats(self, r: int) -> RegionStats:
        region = self._layout.regions[r]
        features = int(self._features[r])
        frames = max(self._frames, 1)
        pooled = np.concatenate(self._taus[r]) if self._taus[r] else np.empty(0)
        nan2 = (math.nan, math.nan)
        mean_s, kept = trimmed_mean(
            pooled, fraction=self._tau.trim_fraction, min_count=self._tau.min_count
        )
        spread_s = math.nan
        if math.isfinite(mean_s):
            spread_s = float(np.std(trim_sorted(pooled, fraction=self._tau.trim_fraction)))
        median_s, quartiles = math.nan, nan2
        if pooled.size:
            q25, q50, q75 = np.percentile(pooled, [25.0, 50.0, 75.0])
            median_s, quartiles = float(q50), (float(q25), float(q75))
        flow_mean = self._speed_sum[r] / features if features else math.nan
        vector = (
            (float(self._vector_sum[r, 0] / features), float(self._vector_sum[r, 1] / features))
            if features
            else nan2
        )
        return RegionStats(
            name=region.name,
            rect=(region.x0, region.y0, region.x1, region.y1),
            features=features,
            features_per_frame=features / frames if self._frames else math.nan,
            flow_mean_pxps=float(flow_mean),
            flow_vector_pxps=vector,
            tau_mean_s=mean_s,
            tau_spread_s=spread_s,
            tau_median_s=median_s,
            tau_quartiles_s=quartiles,
            tau_count=kept,
            tau_samples=int(pooled.size),
        )

    def result(self) -> FlowMapsResult:
        """The maps so far (an input without flow gives zero counts and missing means).

        Image size and principal point are (0, 0) until the first field arrives.
        """
        width, height = self._size or (0, 0)
        if self._point is not None:
            point = (float(self._point[0]), float(self._point[1]))
        else:
            point = ((width - 1) / 2.0, (height - 1) / 2.0) if self._size else (0.0, 0.0)
        frames = max(self._frames, 1)
        with np.errstate(invalid="ignore", divide="ignore"):
            count = self._cell_count
            cell_flow = np.where(count > 0, self._cell_speed / np.maximum(count, 1), np.nan)
            vector = np.where(
                count[..., None] > 0, self._cell_vector / np.maximum(count, 1)[..., None], np.nan
            )
        keypoints = np.concatenate(self._keypoints) if self._keypoints else np.empty((0, 3))
        cols, rows = self._config.grid_cols, self._config.grid_rows
        return FlowMapsResult(
            layout=self._layout.name,
            width_px=width,
            height_px=height,
            frames=self._frames,
            principal_point_px=point,
            regions=tuple(self._region_stats(r) for r in range(len(self._layout.regions))),
            density=_read_only(count / frames),
            cell_flow_pxps=_read_only(cell_flow),
            cell_vector_pxps=_read_only(vector),
            cell_px=(width / cols, height / rows),
            keypoints=_read_only(keypoints.reshape(-1, 3).copy()),
            keypoint_stride=self._stride,
            flow_edges_pxps=_read_only(self._flow_edges.copy()),
            flow_hist=_read_only(self._flow_hist.copy()),
            flow_outside=_read_only(self._flow_outside.copy()),
            tau_edges_s=_read_only(self._tau_edges.copy()),
            tau_hist=_read_only(self._tau_hist.copy()),
            tau_outside=_read_only(self._tau_outside.copy()),
        )

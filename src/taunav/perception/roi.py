"""Regions of interest and the trimmed mean of tau in each (thesis 5.2, fig. 5.7, Listing 5.1).

A :class:`RoiLayout` is data: named rectangles in fractions of the image width W and height H.

Boundary semantics (pinned by tests): a region ``[x0, x1) x [y0, y1)`` holds the features whose
position, measured in the *continuous* image frame where the image spans exactly [0, 1] x [0, 1]
(pixel column ``i`` covers ``[i / W, (i + 1) / W)``), satisfies ``x0 <= (x_px + 0.5) / W < x1``
and ``y0 <= (y_px + 0.5) / H < y1``, i.e. pixel-centre membership. Intervals are half-open, except
that a region whose right (bottom) edge is 1 also holds features exactly on the image's right
(bottom) edge. A feature outside the image belongs to no region. This frame makes the layout
mirror-symmetric about the image centre ``((W - 1) / 2, (H - 1) / 2)``, the default principal
point of :func:`taunav.perception.tau_from_flow`. (The reference implementation uses closed
intervals on integer-truncated pixel bounds, so a feature on a shared edge counts twice there.)

Regions may overlap; a feature then counts in every region that holds it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Final

import numpy as np
import numpy.typing as npt

from taunav.config.perception import LayoutPreset, TauFilterConfig
from taunav.errors import ConfigError, InputError, did_you_mean
from taunav.types import REGION_NAMES, FloatArray, RoiTaus

__all__ = [
    "EIGHT_AS_FIVE",
    "LayoutPreset",
    "Region",
    "RegionTaus",
    "RoiLayout",
    "TauFilterConfig",
    "trim_sorted",
    "trimmed_mean",
]

BoolArray = npt.NDArray[np.bool_]

_EDGE_KEYS: Final = ("x0", "y0", "x1", "y1")


@dataclass(frozen=True)
class Region:
    """One rectangular region, in fractions of the image size (origin top-left, y down).

    Attributes:
        name: Identifier of the region (e.g. ``far_left``).
        x0: Left edge, fraction of W in [0, 1].
        y0: Top edge, fraction of H in [0, 1].
        x1: Right edge, fraction of W in [0, 1], > x0.
        y1: Bottom edge, fraction of H in [0, 1], > y0.
    """

    name: str
    x0: float
    y0: float
    x1: float
    y1: float

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.isidentifier():
            msg = f"region name: expected an identifier like 'far_left', got {self.name!r}"
            raise ConfigError(msg)
        for key in _EDGE_KEYS:
            raw = getattr(self, key)
            try:
                value = float(raw)
            except (TypeError, ValueError):
                value = math.nan
            if isinstance(raw, bool) or not (0.0 <= value <= 1.0):
                msg = f"region {self.name}.{key}: expected a fraction in [0, 1], got {raw!r}"
                raise ConfigError(msg)
            object.__setattr__(self, key, value)
        if not self.x0 < self.x1:
            msg = f"region {self.name}: expected x0 < x1, got x0={self.x0}, x1={self.x1}"
            raise ConfigError(msg)
        if not self.y0 < self.y1:
            msg = f"region {self.name}: expected y0 < y1, got y0={self.y0}, y1={self.y1}"
            raise ConfigError(msg)

    def contains(
        self, x_px: FloatArray, y_px: FloatArray, *, width_px: int, height_px: int
    ) -> BoolArray:
        """Which points lie in the region (module docstring: pixel-centre, half-open).

        Args:
            x_px: Shape (N,), OpenCV columns.
            y_px: Shape (N,), OpenCV rows.
            width_px: Image width W.
            height_px: Image height H.

        Returns:
            Shape (N,) booleans.
        """
        # Compare in pixel units (x_px + 0.5 against x0 * W) so that exact fractions such as
        # 0.25 of W = 752 stay exact in floating point.
        u = x_px + 0.5
        v = y_px + 0.5
        inside_x = (u >= self.x0 * width_px) & (
            (u <= width_px) if self.x1 == 1.0 else (u < self.x1 * width_px)
        )
        inside_y = (v >= self.y0 * height_px) & (
            (v <= height_px) if self.y1 == 1.0 else (v < self.y1 * height_px)
        )
        return np.asarray(inside_x & inside_y, dtype=np.bool_)

    def corners_px(self, *, width_px: int, height_px: int) -> tuple[int, int, int, int]:
        """Pixel rectangle for drawing: (left column, top row, right column, bottom row)."""
        left = round(self.x0 * width_px)
        top = round(self.y0 * height_px)
        right = max(left, round(self.x1 * width_px) - 1)
        bottom = max(top, round(self.y1 * height_px) - 1)
        return left, top, right, bottom


_REFERENCE: Final = (
    ("far_left", 0.0, 0.0, 3 / 12, 7.5 / 12),
    ("left", 3 / 12, 1 / 12, 5 / 12, 7 / 12),
    ("centre", 5.5 / 12, 3 / 12, 6.5 / 12, 6 / 12),
    ("right", 7 / 12, 1 / 12, 9 / 12, 7 / 12),
    ("far_right", 9 / 12, 0.0, 1.0, 7.5 / 12),
)
_EIGHT_NAMES: Final = (
    "far_left",
    "mid_left",
    "left",
    "centre_left",
    "centre_right",
    "right",
    "mid_right",
    "far_right",
)
#: Which columns of the eight-region layout play each of the five regions the controller acts
#: on (:meth:`RegionTaus.to_roi_taus`). The outer pair spans the reference's outer regions
#: exactly; left / right ([W/4, 3W/8) and [5W/8, 3W/4)) lie inside the reference's inner
#: regions; the centre pair ([3W/8, 5W/8)) is three times as wide as the reference centre and
#: straddles the focus of expansion, so a wall or an object ahead fills it as the centre does.
EIGHT_AS_FIVE: Final[Mapping[str, tuple[str, ...]]] = {
    "far_left": ("far_left", "mid_left"),
    "left": ("left",),
    "centre": ("centre_left", "centre_right"),
    "right": ("right",),
    "far_right": ("mid_right", "far_right"),
}


@dataclass(frozen=True)
class RoiLayout:
    """Named regions of interest as data.

    Attributes:
        regions: The regions, in the order results report them.
        name: Label of the layout (a preset's value, or ``custom``).
    """

    regions: tuple[Region, ...]
    name: str = "custom"

    def __post_init__(self) -> None:
        given: tuple[object, ...] = tuple(self.regions)  # object: checked at run time
        if not given:
            msg = f"layout {self.name}: expected at least one region"
            raise ConfigError(msg)
        regions = []
        for region in given:
            if not isinstance(region, Region):
                msg = f"layout {self.name}: expected Region values, got {type(region).__name__}"
                raise ConfigError(msg)
            regions.append(region)
        names = [r.name for r in regions]
        duplicates = sorted({n for n in names if names.count(n) > 1})
        if duplicates:
            msg = f"layout {self.name}: region names must be unique, repeated: {duplicates}"
            raise ConfigError(msg)
        object.__setattr__(self, "regions", tuple(regions))

    @property
    def names(self) -> tuple[str, ...]:
        """Region names in layout order."""
        return tuple(r.name for r in self.regions)

    @classmethod
    def reference(cls) -> RoiLayout:
        """The default: the reference implementation's five rectangles (DESIGN.md section 3)."""
        return cls(tuple(Region(*row) for row in _REFERENCE), name=LayoutPreset.REFERENCE.value)

    @classmethod
    def preset(cls, preset: LayoutPreset | str) -> RoiLayout:
        """A named layout (see :class:`LayoutPreset`).

        Raises:
            ConfigError: For an unknown preset name.
        """
        if not isinstance(preset, LayoutPreset):
            try:
                preset = LayoutPreset(str(preset).lower())
            except ValueError:
                options = [p.value for p in LayoutPreset]
                msg = f"layout preset: expected one of {options}, got {preset!r}"
                raise ConfigError(msg) from None
        if preset is LayoutPreset.REFERENCE:
            return cls.reference()
        if preset is LayoutPreset.EIGHT:
            top = 7.5 / 12
            regions = tuple(
                Region(n, i / 8, 0.0, (i + 1) / 8, top) for i, n in enumerate(_EIGHT_NAMES)
            )
            return cls(regions, name=preset.value)
        strips = tuple(Region(n, i / 5, 0.0, (i + 1) / 5, 1.0) for i, n in enumerate(REGION_NAMES))
        return cls(strips, name=preset.value)

    @classmethod
    def from_mapping(cls, mapping: Mapping[str, Any], *, source: str = "layout") -> RoiLayout:
        """A user layout from parsed configuration (e.g. a YAML section).

        Each key is a region name; each value is either ``[x0, y0, x1, y1]`` or a mapping with
        exactly the keys ``x0, y0, x1, y1`` (fractions of W and H). Region order follows the
        mapping's order.

        Args:
            mapping: Region name -> rectangle.
            source: Where the mapping came from (a file name or config key), for messages.

        Raises:
            ConfigError: Naming ``source``, the region and the key for any malformed entry.
        """
        if not isinstance(mapping, Mapping) or not mapping:
            msg = f"{source}: expected a non-empty mapping of region name -> [x0, y0, x1, y1]"
            raise ConfigError(msg)
        regions = []
        for name, spec in mapping.items():
            edges = _edges_from_spec(spec, where=f"{source}.{name}")
            try:
                regions.append(Region(str(name), *edges))
            except ConfigError as exc:
                msg = f"{source}: {exc}"
                raise ConfigError(msg) from exc
        return cls(tuple(regions))

    def membership(
        self, x_px: FloatArray, y_px: FloatArray, *, width_px: int, height_px: int
    ) -> BoolArray:
        """Which region holds which point.

        Args:
            x_px: Shape (N,), OpenCV columns.
            y_px: Shape (N,), OpenCV rows.
            width_px: Image width W.
            height_px: Image height H.

        Returns:
            Shape (R, N) booleans, R = number of regions, in layout order.
        """
        if not self.regions or x_px.size == 0:
            return np.zeros((len(self.regions), x_px.size), dtype=np.bool_)
        # All regions at once, with exactly the arithmetic of Region.contains (one row each).
        edges = np.array([(r.x0, r.y0, r.x1, r.y1) for r in self.regions], dtype=np.float64)
        u = (x_px + 0.5)[None, :]
        v = (y_px + 0.5)[None, :]
        x0, y0, x1, y1 = (edges[:, i : i + 1] for i in range(4))
        inside_x = (u >= x0 * width_px) & np.where(x1 == 1.0, u <= width_px, u < x1 * width_px)
        inside_y = (v >= y0 * height_px) & np.where(y1 == 1.0, v <= height_px, v < y1 * height_px)
        return np.asarray(inside_x & inside_y, dtype=np.bool_)


def _edges_from_spec(spec: object, *, where: str) -> tuple[float, float, float, float]:
    if isinstance(spec, Mapping):
        unknown = [k for k in spec if k not in _EDGE_KEYS]
        if unknown:
            hint = did_you_mean(unknown[0], _EDGE_KEYS)
            msg = f"{where}: unknown key '{unknown[0]}' (expected x0, y0, x1, y1){hint}"
            raise ConfigError(msg)
        missing = [k for k in _EDGE_KEYS if k not in spec]
        if missing:
            msg = f"{where}: missing key(s) {missing} (expected x0, y0, x1, y1)"
            raise ConfigError(msg)
        values = [spec[k] for k in _EDGE_KEYS]
    elif isinstance(spec, Sequence) and not isinstance(spec, str) and len(spec) == 4:
        values = list(spec)
    else:
        msg = f"{where}: expected [x0, y0, x1, y1] or a mapping with x0, y0, x1, y1, got {spec!r}"
        raise ConfigError(msg)
    edges = []
    for key, value in zip(_EDGE_KEYS, values, strict=True):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            msg = f"{where}.{key}: expected a fraction in [0, 1], got {value!r}"
            raise ConfigError(msg)
        edges.append(float(value))
    return edges[0], edges[1], edges[2], edges[3]


def trim_sorted(values_s: FloatArray, *, fraction: float) -> FloatArray:
    """Sort and drop ``int(fraction * n)`` values at each end (thesis Listing 5.1).

    Args:
        values_s: Shape (n,), finite taus.
        fraction: In [0, 0.5).

    Returns:
        Shape (n - 2 * int(fraction * n),), sorted ascending.
    """
    ordered = np.sort(np.asarray(values_s, dtype=np.float64))
    jump = int(fraction * ordered.size)
    return ordered[jump : ordered.size - jump]


def trimmed_mean(values_s: FloatArray, *, fraction: float, min_count: int) -> tuple[float, int]:
    """Mean of what remains after :func:`trim_sorted`, and how many remain.

    The mean divides the sum of the remaining values by the number of *remaining* values. (The
    reference implementation divides the trimmed sum by the untrimmed count, which for the
    default 15% trim makes every region tau about 0.7x too small; this does not.)

    Returns:
        (mean in seconds or NaN if fewer than ``min_count`` remain, number remaining).
    """
    kept = trim_sorted(values_s, fraction=fraction)
    if kept.size < min_count:
        return math.nan, int(kept.size)
    return float(np.mean(kept)), int(kept.size)


@dataclass(frozen=True)
class RegionTaus:
    """Tau per region of any layout (the general form of :class:`taunav.types.RoiTaus`).

    Attributes:
        names: Region names, layout order.
        tau_s: Shape (R,), trimmed mean tau per region in seconds, NaN where missing.
        counts: Per region, samples that remained after trimming (reported even when below
            ``min_count``, where the tau is NaN).
        n_samples: Per region, samples before trimming.
        n_dropped: Features whose tau was undefined (zero or non-finite flow), over the window.
        n_outside: Features with a tau that no region holds, over the window.
        stamp_s: Stamp of the newest frame that contributed.
        spread_s: Shape (R,), standard deviation of the samples each region's tau averages
            (after trimming), seconds, NaN where the tau is missing; None = all NaN.
    """

    names: tuple[str, ...]
    tau_s: FloatArray
    counts: tuple[int, ...]
    n_samples: tuple[int, ...]
    n_dropped: int = 0
    n_outside: int = 0
    stamp_s: float = 0.0
    spread_s: FloatArray | None = None
    _index: dict[str, int] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        taus = np.array(self.tau_s, dtype=np.float64).reshape(-1)
        if np.isinf(taus).any():
            msg = f"RegionTaus.tau_s: expected finite values or NaN, got {taus.tolist()}"
            raise InputError(msg)
        taus.setflags(write=False)
        object.__setattr__(self, "tau_s", taus)
        if not (len(self.names) == taus.size == len(self.counts) == len(self.n_samples)):
            msg = "RegionTaus: names, tau_s, counts and n_samples must have one length"
            raise InputError(msg)
        if self.spread_s is None:
            spreads = np.full(taus.size, math.nan)
        else:
            spreads = np.array(self.spread_s, dtype=np.float64).reshape(-1)
        if spreads.size != taus.size or np.isinf(spreads).any() or (spreads < 0.0).any():
            msg = (
                f"RegionTaus.spread_s: expected {taus.size} values >= 0 or NaN, "
                f"got {spreads.tolist()}"
            )
            raise InputError(msg)
        spreads.setflags(write=False)
        object.__setattr__(self, "spread_s", spreads)
        object.__setattr__(self, "_index", {n: i for i, n in enumerate(self.names)})

    def __getitem__(self, name: str) -> float:
        """Tau of region ``name`` in seconds (NaN where missing)."""
        try:
            return float(self.tau_s[self._index[name]])
        except KeyError:
            msg = f"RegionTaus: no region named {name!r}; regions are {list(self.names)}"
            raise InputError(msg) from None

    def count(self, name: str) -> int:
        """Samples of region ``name`` that remained after trimming (0 for an unknown name)."""
        index = self._index.get(name)
        return 0 if index is None else self.counts[index]

    def spread(self, name: str) -> float:
        """Spread (:attr:`spread_s`) of region ``name``, seconds (NaN for an unknown name)."""
        index = self._index.get(name)
        spreads = self.spread_s
        return math.nan if index is None or spreads is None else float(spreads[index])

    def to_roi_taus(self) -> RoiTaus:
        """The five canonical regions (REGION_NAMES) the controller acts on.

        A layout with exactly the eight columns of ``LayoutPreset.EIGHT`` (these names, this
        order) plays the five regions by :data:`EIGHT_AS_FIVE`: the outer pair is
        far_* + mid_* (the same columns, [0, W/4) and [3W/4, W), as the reference layout's
        outer regions), the inner pair left / right, the centre centre_left + centre_right.
        Each canonical tau is then the count-weighted mean of its parts' valid taus (their
        trimmed means weighted by the samples each kept, a missing part left out; missing if
        no part is valid), its count the sum of the valid parts' counts and its spread that
        of the union of their samples (within-part variances plus the parts' spread about the
        pooled mean). Any other layout: the regions of those names, a region the layout lacks
        missing.
        """
        if self.names == _EIGHT_NAMES:
            taus, counts, spreads = [], [], []
            for name in REGION_NAMES:
                tau_s, count, spread_s = self._pooled(EIGHT_AS_FIVE[name])
                taus.append(tau_s)
                counts.append(count)
                spreads.append(spread_s)
            fl, lt, ce, rt, fr = counts
            return RoiTaus.from_array(
                taus, counts=(fl, lt, ce, rt, fr), stamp_s=self.stamp_s, spreads_s=spreads
            )
        values = [self[n] if n in self._index else math.nan for n in REGION_NAMES]
        fl, lt, ce, rt, fr = (self.count(n) for n in REGION_NAMES)
        return RoiTaus.from_array(
            values,
            counts=(fl, lt, ce, rt, fr),
            stamp_s=self.stamp_s,
            spreads_s=[self.spread(n) for n in REGION_NAMES],
        )

    def _pooled(self, parts: tuple[str, ...]) -> tuple[float, int, float]:
        """Count-weighted mean of the valid taus of ``parts``, their count and joint spread."""
        valid = [(self[p], self.count(p), self.spread(p)) for p in parts if not math.isnan(self[p])]
        total = sum(count for _, count, _ in valid)
        if not valid or total <= 0:
            return math.nan, 0, math.nan
        mean_s = sum(tau_s * count for tau_s, count, _ in valid) / total
        # The variance of a union of samples: each part's own variance about its mean plus its
        # mean's offset from the pooled one, weighted by its count.
        variance = sum(
            count * (spread_s**2 + (tau_s - mean_s) ** 2) for tau_s, count, spread_s in valid
        )
        return mean_s, total, math.sqrt(variance / total)

"""Which tracks' flow stands out of Lucas-Kanade's noise (``perception.flow_significance``).

Under image noise a still feature still gets a small random flow, and with it a small tau. The
decision is made per cell of rings and sectors round the image centre (:func:`significance_cells`),
so that features at equal radius, which move alike at equal depth on a straight sense phase,
are judged together (:func:`significant_flow`).
"""

from __future__ import annotations

from typing import Final

import numpy as np
import numpy.typing as npt

__all__ = ["significance_cells", "significant_flow"]

Points = npt.NDArray[np.float32]

#: The cells ``flow_significance`` decides in are rings round the image centre (the focus of
#: expansion of a straight sense phase), cut into sectors: outer radii as fractions of half
#: the image width, then the sectors of every ring but the innermost, which is one cell.
#: Why rings, not a grid: a straight motion's flow at radius r is r / tau, so features at
#: equal radius move alike at equal depth, while a grid cell beside the centre mixes features
#: 15 px from it (still, at any depth, under the noise) with features 90 px out on a side
#: wall, and the moving ones carried the still ones past the median test (the phantom
#: centre taus of central-obstacle under ``sensor.profile=indoor``).
_CELL_RINGS: Final = (1.0 / 16.0, 1.0 / 8.0, 1.0 / 4.0, 1.0 / 2.0)
_CELL_SECTORS: Final = 8
#: The fewest features a cell needs to decide as a whole.
_MIN_CELL_FEATURES: Final = 5
#: A sparser cell decides per feature at this times ``flow_significance``: 4 sigma at the
#: default 3, which a still feature's Rayleigh-distributed ratio passes in 0.03 % of frames
#: (exp(-4^2 / 2)), not the 1.1 % of 3 sigma. The rings and sectors leave more cells sparse
#: than the grid did, and at 3 sigma a robot standing still at 188x120 saw a feature stand
#: out every few frames.
_SPARSE_CELL_FACTOR: Final = 4.0 / 3.0


def significant_flow(  # the track arrays of one frame
    p0: Points,
    moved_px: npt.NDArray[np.float64],
    spread_px: npt.NDArray[np.float64],
    significance: float,
    *,
    ok: npt.NDArray[np.bool_],
    shape: tuple[int, ...],
) -> npt.NDArray[np.bool_]:
    """Which features' flow stands out of LK's noise (``flow_significance``).

    LK's error per axis at a window of noise sigma_n is NOISE_FLOW_STD x sigma_n /
    sqrt(lambda), with lambda the window's minimum eigenvalue less what the noise itself
    adds to it (:mod:`taunav.perception.noise`); a still feature's displacement over that
    is Rayleigh-distributed (median 1.18). Over a span of k frames (``flow_span_s``) the
    error is taken as sqrt(k) times that (``spread_px``): a random walk, the most the
    frame-to-frame errors can add up to.

    The decision is made per cell, not per feature: keeping only the
    features whose own displacement passes would keep those the noise lengthened, and
    bias the taus of a slowly moving part of the view low, which is the very error to
    avoid. A cell keeps all its features when the median ratio displacement / sigma
    reaches ``significance`` x 2 / 3 (2 at the default 3: pure noise gets there in
    fewer than 1 % of cells of 10 features), and drops them all otherwise; a cell with
    fewer than ``_MIN_CELL_FEATURES`` features takes the median of its whole ring, and a
    ring that sparse decides per feature at ``significance`` x ``_SPARSE_CELL_FACTOR`` (a
    still feature passes 4 sigma in 0.03 % of frames). The cells are sectors of rings
    round the image centre (:func:`significance_cells`).

    Args:
        p0: (N, 2) positions of the tracks in the previous frame, pixels.
        moved_px: (N, 2) displacements over each track's span, pixels.
        spread_px: (N,) LK's error over each track's span, pixels.
        significance: ``flow_significance``, in sigma.
        ok: (N,) tracks LK kept; the others are never significant.
        shape: The frame's shape (height, width, ...).

    Returns:
        (N,) whether each track's flow is significant.
    """
    ratio = np.hypot(moved_px[:, 0], moved_px[:, 1]) / spread_px
    keep = np.zeros(ratio.shape, dtype=bool)
    height, width = shape[:2]
    index = np.flatnonzero(ok)
    cell = significance_cells(p0, width_px=width, height_px=height)[index]
    # A sparse sector is judged with the rest of its ring (same radius, so alike flow at
    # alike depth); a sparse ring's features one by one.
    ring = np.where(cell == 0, 0, (cell - 1) // _CELL_SECTORS + 1)
    cell_median, cell_count = _group_medians(cell, ratio[index])
    ring_median, ring_count = _group_medians(ring, ratio[index])
    median = np.where(cell_count >= _MIN_CELL_FEATURES, cell_median, ring_median)
    whole = (cell_count >= _MIN_CELL_FEATURES) | (ring_count >= _MIN_CELL_FEATURES)
    passes = median >= significance * 2.0 / 3.0
    alone = ratio[index] >= significance * _SPARSE_CELL_FACTOR
    keep[index] = np.where(whole, passes, alone)
    return np.asarray(keep)


def _group_medians(
    keys: npt.NDArray[np.intp], values: npt.NDArray[np.float64]
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.intp]]:
    """Per element, the median of ``values`` over the elements of its key, and their count."""
    if keys.size == 0:
        return np.zeros(0), np.zeros(0, dtype=np.intp)
    order = np.lexsort((values, keys))
    sorted_keys, sorted_values = keys[order], values[order]
    starts = np.flatnonzero(np.r_[True, sorted_keys[1:] != sorted_keys[:-1]])
    counts = np.diff(np.r_[starts, sorted_keys.size])
    medians = 0.5 * (
        sorted_values[starts + (counts - 1) // 2] + sorted_values[starts + counts // 2]
    )
    group = np.repeat(np.arange(starts.size), counts)
    median_out = np.empty(keys.size)
    count_out = np.empty(keys.size, dtype=np.intp)
    median_out[order] = medians[group]
    count_out[order] = counts[group]
    return median_out, count_out


def significance_cells(points_px: Points, *, width_px: int, height_px: int) -> npt.NDArray[np.intp]:
    """The cell of each point for ``flow_significance``: a ring round the centre and a sector.

    Args:
        points_px: (N, 2) positions, OpenCV pixels.
        width_px: Image width.
        height_px: Image height.

    Returns:
        (N,) cell index: 0 for the innermost ring (radius below ``_CELL_RINGS[0]`` x half the
        width from ``((W - 1) / 2, (H - 1) / 2)``), then ``1 + (ring - 1) x _CELL_SECTORS +
        sector``, sectors counted from the +x axis in steps of 360 / ``_CELL_SECTORS`` degrees.
    """
    dx = points_px[:, 0].astype(np.float64) - (width_px - 1) / 2.0
    dy = points_px[:, 1].astype(np.float64) - (height_px - 1) / 2.0
    edges = np.asarray(_CELL_RINGS) * (width_px / 2.0)
    ring = np.searchsorted(edges, np.hypot(dx, dy), side="right")
    turns = (np.arctan2(dy, dx) / (2.0 * np.pi)) % 1.0
    sector = np.minimum((turns * _CELL_SECTORS).astype(np.intp), _CELL_SECTORS - 1)
    return np.where(ring == 0, 0, 1 + (ring - 1) * _CELL_SECTORS + sector).astype(np.intp)

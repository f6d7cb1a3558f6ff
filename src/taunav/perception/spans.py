"""A track's velocity over a span of frames (``perception.flow_span_s``).

Under image noise one frame's displacement of a slow feature is mostly noise; its mean over a
span of frames is not. :class:`TrackHistory` keeps where the tracks were on the frames a span
can reach, and :func:`span_velocity` turns a span's displacement into the velocity whose tau
is that of a one-frame flow.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Final

import numpy as np
import numpy.typing as npt

__all__ = ["SPAN_FRAMES_MAX", "TrackHistory", "span_velocity"]

Points = npt.NDArray[np.float32]

#: Most frames a track's mean velocity spans (``flow_span_s``), whatever the rate.
SPAN_FRAMES_MAX: Final = 64


@dataclass(frozen=True)
class TrackHistory:
    """Where the tracks were on the last frames, for their spans (``flow_span_s``).

    Attributes:
        points_px: (N, K, 2) positions of the N tracks the next frame is tracked from, in
            their order, newest first: ``points_px[:, 0]`` is where they are now.
        depth: (N,) entries of ``points_px`` each track has (1 = found on the newest frame).
        stamps_s: (K,) stamps of the entries, newest first.
        segment: Entries since the view's motion last changed (1 = it changed on the newest).
    """

    points_px: npt.NDArray[np.float64]
    depth: npt.NDArray[np.intp]
    stamps_s: npt.NDArray[np.float64]
    segment: int

    @classmethod
    def empty(cls) -> TrackHistory:
        """No track, no entry."""
        return cls(np.zeros((0, 0, 2)), np.zeros(0, dtype=np.intp), np.zeros(0), 0)

    def advanced(
        self, kept: npt.NDArray[np.bool_], points_px: Points, stamp_s: float, *, span_s: float
    ) -> TrackHistory:
        """The history one frame on: the ``kept`` tracks, in order, lead ``points_px``.

        Only the entries a span of ``span_s`` from the next frame can reach are kept (7 at
        0.1 s and 60 Hz), so the copy made on every frame stays small.
        """
        reach = int(np.count_nonzero(self.stamps_s >= stamp_s - span_s - 1e-6))
        depth_max = min(reach + 1, self.stamps_s.size + 1, SPAN_FRAMES_MAX)
        n_kept = int(np.count_nonzero(kept))
        out = np.zeros((points_px.shape[0], depth_max, 2))
        out[:, 0] = points_px
        out[:n_kept, 1:] = self.points_px[kept, : depth_max - 1]
        depth = np.ones(points_px.shape[0], dtype=np.intp)
        depth[:n_kept] = np.minimum(self.depth[kept] + 1, depth_max)
        stamps = np.r_[stamp_s, self.stamps_s[: depth_max - 1]]
        return TrackHistory(out, depth, stamps, min(self.segment + 1, depth_max))

    def restarted(self) -> TrackHistory:
        """The same history with the view's motion changed on the newest entry."""
        return TrackHistory(self.points_px, self.depth, self.stamps_s, 1)

    def _anchor(self, since_s: float) -> npt.NDArray[np.intp]:
        """Per track, the oldest usable entry stamped at or after ``since_s``."""
        # 1 us of slack: stamps such as k / 60 s put the span's end a rounding error away.
        within = int(np.count_nonzero(self.stamps_s >= since_s - 1e-6))
        limit = max(0, min(within, self.segment) - 1)
        return np.minimum(self.depth - 1, limit)

    def back(self, since_s: float) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """Per track, the displacement from its anchor (see ``_anchor``) to now, and seconds."""
        anchor = self._anchor(since_s)
        rows = np.arange(anchor.size)
        moved = self.points_px[:, 0] - self.points_px[rows, anchor]
        return moved, self.stamps_s[0] - self.stamps_s[anchor] if anchor.size else np.zeros(0)

    def frames_back(self, since_s: float) -> npt.NDArray[np.float64]:
        """Per track, the frame intervals from its anchor (see ``_anchor``) to now."""
        return self._anchor(since_s).astype(np.float64)


def span_velocity(
    moved_px: npt.NDArray[np.float64],
    elapsed_s: npt.NDArray[np.float64],
    points_px: npt.NDArray[np.float64],
    *,
    dt_s: float,
    centre_px: tuple[float, float],
) -> npt.NDArray[np.float64]:
    """Each track's velocity over its span, scaled to read the tau a one-frame flow would.

    A span's mean velocity lags: for a feature whose time-to-transit is tau at this frame, an
    approach at constant speed moves it by ``c / tau - c / (tau + e)`` over a span of ``e``
    seconds (p = c / tau), so ``|p| / |mean velocity| = tau + e`` exactly, where one frame's
    displacement gives ``tau + dt`` (:class:`FeaturePosition` CURRENT). Scaling the velocity by
    ``r / (r - (e - dt))``, ``r = |p| / |mean velocity|``, removes the extra ``e - dt``
    (+0.083 s at 0.1 s and 60 Hz), so a span changes the noise, not the taus. Below
    ``r = e`` (a tau under one frame by that model: noise, or a change within the span) the
    factor stays at its value there, ``e / dt``, which keeps the map from r to the tau read
    continuous and increasing. p is taken from the image centre: the factor depends on r
    only through ``(e - dt) / r``, so the principal point's offset hardly matters. A track
    whose span is one frame (``e = dt``; every track on clean images) is left as it is.

    Args:
        moved_px: Shape (N, 2), displacement over each span, pixels.
        elapsed_s: Shape (N,), each span's seconds, >= dt_s.
        points_px: Shape (N, 2), positions in the current frame, pixels.
        dt_s: This frame's interval, seconds, > 0.
        centre_px: (cx, cy), the image centre, pixels.

    Returns:
        Shape (N, 2), velocities, px/s.
    """
    velocity = moved_px / elapsed_s[:, None]
    spanned = elapsed_s > dt_s
    if not spanned.any():
        return velocity
    speed = np.hypot(velocity[spanned, 0], velocity[spanned, 1])
    radius = np.hypot(points_px[spanned, 0] - centre_px[0], points_px[spanned, 1] - centre_px[1])
    elapsed = elapsed_s[spanned]
    with np.errstate(divide="ignore", invalid="ignore"):
        r_s = radius / speed
        factor = r_s / np.maximum(r_s - (elapsed - dt_s), r_s * dt_s / elapsed)
    # Still tracks (zero flow) and features at the centre (r = 0) keep their velocity.
    factor = np.where(np.isfinite(factor) & (factor > 0.0), factor, 1.0)
    velocity[spanned] *= factor[:, None]
    return velocity

"""Sparse optical flow: features in vertical strips + pyramidal Lucas-Kanade (thesis 5.1).

The image is split into vertical strips (default three equal strips with at most 250 / 150 /
250 features, thesis fig. 5.1) so that the centre, where flow is small, still gets features.
Features are tracked from the previous to the current frame with ``cv2.calcOpticalFlowPyrLK``
and the good ones (status 1, finite, inside the image) become a :class:`~taunav.types.FlowField`.

Two modes (:class:`TrackerMode`):

- ``THESIS``: as the thesis and its reference implementation, features are detected afresh on
  every frame and tracked into the next one; only the LK status filters them. Its default LK
  options are the reference's: 15x15 window, ``maxLevel`` 3, criteria (EPS|COUNT, 10, 0.03).
- ``TRACKED`` (default): tracks persist across frames; a strip is re-detected only when it runs
  low (below ``redetect_fraction`` of its budget) and has either lost that fraction of what its
  last detection gave it or gone ``redetect_interval_frames`` without one (a sparse texture
  cannot fill the budget, and a detector pass on every frame would find next to nothing new),
  with a mask that keeps new features away from existing tracks; a forward-backward check
  drops tracks whose backward track misses their start by more than ``fb_threshold_px``. Its
  default LK options (9x9 window, ``maxLevel`` 3, (EPS|COUNT, 10, 0.03)) are as accurate as
  larger windows on the Middlebury pairs (tests/perception) and several times faster.

OpenCV's Python binding cannot take pre-built pyramids (``buildOpticalFlowPyramid`` output is
rejected by ``calcOpticalFlowPyrLK``, opencv/opencv#4777), so every LK call builds its own.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, fields
from types import MappingProxyType
from typing import Final

import cv2
import numpy as np
import numpy.typing as npt

from taunav.config.perception import (
    Derotation,
    Detector,
    FbCheck,
    LkParams,
    TrackerConfig,
    TrackerMode,
)
from taunav.errors import ConfigError, InputError
from taunav.perception.noise import (
    NOISE_FLOW_STD,
    NOISE_MIN_EIG_PER_GRAY2,
    estimate_noise_std,
    frame_mean_gray,
)
from taunav.perception.significance import significant_flow
from taunav.perception.spans import TrackHistory, span_velocity
from taunav.types import FlowField

__all__ = [
    "Detector",
    "FbCheck",
    "FeatureTracker",
    "LkParams",
    "TrackerConfig",
    "TrackerMode",
    "TrackerStats",
    "check_frame",
]

GrayImage = npt.NDArray[np.uint8]
Points = npt.NDArray[np.float32]

# Pixels next to a sub-image edge where each detector finds nothing; strips are detected on a
# sub-image widened by this much so that strip boundaries get features too.
_DETECTOR_MARGIN_PX: Final = MappingProxyType({"orb": 32, "fast": 4, "shi-tomasi": 4})
#: Exposure compensation leaves gains closer to 1 than this alone: the mean gray level of a
#: static exposure still changes by up to 0.3-0.5 % from frame to frame as the view moves
#: (measured on the benchmark's corridor and L-turn renders at 60 Hz), and scaling by that
#: content change would itself bias LK. An auto-exposure flicker of 8 % (std of the log gain)
#: changes the gain by more than this between 96 % of frame pairs.
_GAIN_DEAD_BAND: Final = 5e-3
#: The tracks' flow has changed how the view moves (a turn starts or ends, the robot stops or
#: starts) when the median over tracks of |this frame's displacement - the span's mean
#: displacement per frame| / LK's error reaches this. Noise alone gives a median of about 1.2
#: to 1.7 (Rayleigh, the mean adding a little), and a turn starting at 0.05 rad/s moves the
#: default camera's whole view by 0.17 px per frame, 5 times the error at the indoor noise.
_MOTION_CHANGE_RATIO: Final = 3.0
#: TrackerStats fields that are not counts.
_FLOAT_STATS: Final = frozenset({"noise_std_gray", "exposure_gain"})


@dataclass(frozen=True)
class TrackerStats:
    """Counts since the tracker was made (``reset`` does not clear them).

    Attributes:
        frames: Calls of ``update``.
        flows: FlowFields returned.
        skipped_stamps: Frames skipped for a non-finite stamp or a non-positive dt.
        size_resets: Track resets because the frame size changed.
        detected: Features detected.
        dropped_status: Tracks LK lost (status 0 or a non-finite result).
        dropped_fb: Tracks dropped by the forward-backward check.
        dropped_outside: Tracks that left the image.
        still: Features whose displacement was within the noise of LK
            (``flow_significance``): reported with zero flow (no tau).
        span_restarts: Frames on which the tracks' flow changed by more than the noise and
            every track's span (``flow_span_s``) started again (without a noise model, on
            clean images, the span is one frame and this stays 0).
        last_features: Features in the last FlowField.
        noise_std_gray: The pixel noise sigma in use for the last frame (configured or
            measured), gray levels.
        exposure_gain: TRACKED with exposure compensation: the gain the last frame was scaled
            by before LK (previous mean / current mean); 1.0 otherwise.
    """

    frames: int = 0
    flows: int = 0
    skipped_stamps: int = 0
    size_resets: int = 0
    detected: int = 0
    dropped_status: int = 0
    dropped_fb: int = 0
    dropped_outside: int = 0
    still: int = 0
    span_restarts: int = 0
    last_features: int = 0
    noise_std_gray: float = 0.0
    exposure_gain: float = 1.0


def check_frame(frame: object) -> GrayImage:
    """A camera frame as a contiguous uint8 gray image.

    Accepts uint8 or uint16 arrays (uint16 is scaled by 255 / 65535, so full scale maps to full
    scale), shaped (H, W), (H, W, 1), (H, W, 3) BGR or (H, W, 4) BGRA.

    Returns:
        Shape (H, W), uint8.

    Raises:
        InputError: Naming the shape or dtype, for anything else (empty, float, 2 channels, ...).
    """
    if not isinstance(frame, np.ndarray):
        msg = f"frame: expected a numpy array, got {type(frame).__name__}"
        raise InputError(msg)
    if frame.dtype not in (np.uint8, np.uint16):
        msg = f"frame: dtype {frame.dtype} is not accepted; expected uint8 or uint16"
        raise InputError(msg)
    if frame.size == 0:
        msg = f"frame: empty array of shape {frame.shape}"
        raise InputError(msg)
    channels = 1 if frame.ndim == 2 else (frame.shape[2] if frame.ndim == 3 else 0)
    if channels not in (1, 3, 4):
        msg = (
            f"frame: shape {frame.shape} is not accepted; expected (H, W), (H, W, 1), "
            "(H, W, 3) BGR or (H, W, 4) BGRA"
        )
        raise InputError(msg)
    image = np.ascontiguousarray(frame)
    if image.dtype == np.uint16:
        image = cv2.convertScaleAbs(image, alpha=255.0 / 65535.0)
    if channels == 3:
        image = cv2.cvtColor(image, cv2.COLOR_BGR2GRAY)
    elif channels == 4:
        image = cv2.cvtColor(image, cv2.COLOR_BGRA2GRAY)
    return np.ascontiguousarray(image.reshape(image.shape[0], image.shape[1]), dtype=np.uint8)


class FeatureTracker:
    """Frames in, sparse optical flow out (thesis 5.1; DESIGN.md section 8).

    Args:
        config: Options; None = :class:`TrackerConfig` defaults (TRACKED mode, ORB).

    Example:
        >>> tracker = FeatureTracker()
        >>> field = tracker.update(frame, stamp_s)  # doctest: +SKIP
    """

    def __init__(self, *, config: TrackerConfig | None = None) -> None:
        given: object = TrackerConfig() if config is None else config
        if not isinstance(given, TrackerConfig):
            msg = f"FeatureTracker config: expected TrackerConfig, got {type(given).__name__}"
            raise ConfigError(msg)
        self._config = given
        lk = self._config.lk
        self._lk_window = (lk.window_px, lk.window_px)
        self._lk_criteria = (
            cv2.TERM_CRITERIA_EPS | cv2.TERM_CRITERIA_COUNT,
            lk.max_iterations,
            lk.epsilon_px,
        )
        self._lk_max_level = lk.max_level
        self._orb = cv2.ORB.create(
            nfeatures=max(self._config.max_features), nlevels=self._config.orb_levels
        )
        self._orb.setFastThreshold(self._config.fast_threshold)
        self._fast = cv2.FastFeatureDetector.create(
            threshold=self._config.fast_threshold, nonmaxSuppression=True
        )
        self._stats: dict[str, float] = {f.name: 0 for f in fields(TrackerStats)}
        self._stats["exposure_gain"] = 1.0
        self._warned_size = False
        self._prev_gray: GrayImage | None = None
        self._prev_pts: Points = np.empty((0, 2), dtype=np.float32)
        self._prev_stamp_s = 0.0
        self._prev_mean_gray = 0.0
        self._history = TrackHistory.empty()
        self._noise_std = 0.0
        n_strips = len(self._config.max_features)
        # Per strip: tracks left by its last top-up, and frames since (TRACKED re-detection);
        # a strip never detected counts as due.
        self._held = np.zeros(n_strips, dtype=np.int64)
        self._since = np.full(n_strips, self._config.redetect_interval_frames, dtype=np.int64)

    @property
    def config(self) -> TrackerConfig:
        """The options in use."""
        return self._config

    @property
    def stats(self) -> TrackerStats:
        """What was detected, tracked and dropped so far."""
        ints = {k: int(v) for k, v in self._stats.items() if k not in _FLOAT_STATS}
        return TrackerStats(
            **ints,
            noise_std_gray=float(self._stats["noise_std_gray"]),
            exposure_gain=float(self._stats["exposure_gain"]),
        )

    @property
    def points_px(self) -> Points:
        """Shape (K, 2), (x, y) of the features that the next frame will be tracked from."""
        return self._prev_pts.copy()

    def reset(self) -> None:
        """Forget the previous frame and every track; the next ``update`` returns None."""
        self._prev_gray = None
        self._prev_pts = np.empty((0, 2), dtype=np.float32)
        self._prev_stamp_s = 0.0
        self._history = TrackHistory.empty()
        self._held[:] = 0
        self._since[:] = self._config.redetect_interval_frames

    def update(self, frame: npt.NDArray[np.generic], stamp_s: float) -> FlowField | None:
        """Track features from the previous frame into ``frame``.

        Args:
            frame: Camera image, uint8 or uint16, gray or BGR(A) (see :func:`check_frame`).
            stamp_s: Capture time; must increase from frame to frame.

        Returns:
            The flow from the previous frame to this one (points in this frame, velocity in
            px/s over dt = the stamp difference), or None when no flow can be made: the first
            frame, the first frame after a reset or a size change, or a skipped frame (a
            non-finite stamp or a stamp not after the previous one; counted in ``stats``). A
            frame without trackable features gives a FlowField with no features.

        Raises:
            InputError: If the frame is not an image (see :func:`check_frame`) or the stamp is
                not a number.
        """
        gray = check_frame(frame)
        try:
            stamp = float(stamp_s)
        except (TypeError, ValueError):
            msg = f"stamp_s: expected a number of seconds, got {stamp_s!r}"
            raise InputError(msg) from None
        self._stats["frames"] += 1
        if not math.isfinite(stamp):
            self._stats["skipped_stamps"] += 1
            return None
        if self._prev_gray is not None and gray.shape != self._prev_gray.shape:
            if not self._warned_size:
                self._warned_size = True
                warnings.warn(
                    f"FeatureTracker: frame size changed from {self._prev_gray.shape[::-1]} to "
                    f"{gray.shape[::-1]} (W, H); tracks reset (warned once per tracker)",
                    UserWarning,
                    stacklevel=2,
                )
            self._stats["size_resets"] += 1
            self.reset()
        prev = self._prev_gray
        if prev is None:
            self._restart(gray, stamp)
            return None
        dt_s = stamp - self._prev_stamp_s
        if not (math.isfinite(dt_s) and dt_s > 0.0):
            self._stats["skipped_stamps"] += 1
            return None
        return self._advance(prev, gray, stamp, dt_s)

    def _restart(self, gray: GrayImage, stamp_s: float) -> None:
        self._measure(gray)
        self._prev_gray = gray
        self._prev_stamp_s = stamp_s
        self._prev_mean_gray = frame_mean_gray(gray)
        self._prev_pts = self._detect_strips(gray, np.zeros((0, 2), dtype=np.float32))
        self._history = TrackHistory.empty().advanced(
            np.zeros(0, dtype=bool), self._prev_pts, stamp_s, span_s=self._span_s
        )

    @property
    def _floors(self) -> bool:
        """Whether the noise floors and exposure compensation apply (TRACKED mode only)."""
        return self._config.mode is TrackerMode.TRACKED

    def _measure(self, gray: GrayImage) -> None:
        """The noise sigma of this frame: configured, else measured (TRACKED mode)."""
        if not self._floors:
            return
        known = self._config.noise_std_gray
        self._noise_std = estimate_noise_std(gray) if known is None else float(known)
        self._stats["noise_std_gray"] = self._noise_std

    def _compensated(self, gray: GrayImage) -> tuple[GrayImage, float]:
        """``gray`` scaled to the previous frame's mean gray level, and its mean (unscaled)."""
        mean = frame_mean_gray(gray)
        gain = 1.0
        if self._floors and self._config.exposure_compensation and mean > 0.0:
            gain = self._prev_mean_gray / mean
        if abs(gain - 1.0) < _GAIN_DEAD_BAND:
            gain = 1.0
        self._stats["exposure_gain"] = gain
        if gain == 1.0:
            return gray, mean
        return np.asarray(cv2.convertScaleAbs(gray, alpha=gain), dtype=np.uint8), mean

    def _advance(self, prev: GrayImage, gray: GrayImage, stamp_s: float, dt_s: float) -> FlowField:
        p0 = self._prev_pts
        tracked, mean = self._compensated(gray)
        p1, ok, eig = self._track(prev, tracked, p0)
        moved_px, elapsed_s, frames = self._span(p0, p1, ok, eig, stamp_s)
        still = np.zeros(ok.shape, dtype=bool)
        if eig is not None and self._noise_std > 0.0 and ok.any():
            significance = self._config.flow_significance
            spread_px = self._flow_sigma_px(eig) * np.sqrt(frames)
            still = ok & ~significant_flow(p0, moved_px, spread_px, significance, ok=ok,
                                            shape=gray.shape)  # fmt: skip
            self._stats["still"] += int(np.count_nonzero(still))
        self._measure(gray)
        self._prev_mean_gray = mean
        height, width = gray.shape
        p1_ok = p1[ok].astype(np.float64)
        velocity = span_velocity(
            moved_px[ok],
            elapsed_s[ok],
            p1_ok,
            dt_s=dt_s,
            centre_px=((width - 1) / 2, (height - 1) / 2),
        )
        # A still feature is reported with zero flow: it gives no tau (zero flow has none),
        # but it is seen, so a robot standing in front of texture is not blind. Its track
        # goes on from where LK found it: holding it at p0 would add up the true motion of
        # a slow feature over frames and report it as the motion of one.
        velocity[still[ok]] = 0.0
        field = FlowField(
            width_px=int(width),
            height_px=int(height),
            dt_s=dt_s,
            x_px=p1_ok[:, 0],
            y_px=p1_ok[:, 1],
            vx_pxps=velocity[:, 0],
            vy_pxps=velocity[:, 1],
            stamp_s=stamp_s,
        )
        if self._config.mode is TrackerMode.THESIS:
            self._prev_pts = self._detect_strips(gray, None)
            ok = np.zeros(ok.shape, dtype=bool)
        else:
            self._prev_pts = self._detect_strips(gray, np.ascontiguousarray(p1[ok]))
        self._history = self._history.advanced(ok, self._prev_pts, stamp_s, span_s=self._span_s)
        self._prev_gray = gray
        self._prev_stamp_s = stamp_s
        self._stats["flows"] += 1
        self._stats["last_features"] = field.size
        return field

    def _lk(
        self,
        src: GrayImage,
        dst: GrayImage,
        pts: Points,
        *,
        start: Points | None = None,
        min_eig: bool = False,
    ) -> tuple[Points, npt.NDArray[np.bool_], npt.NDArray[np.float32] | None]:
        """Track ``pts`` from ``src`` to ``dst``; from ``start`` at full resolution if given.

        Returns:
            The tracked points, which are good, and (``min_eig``) each window's minimum
            eigenvalue in ``src`` (OpenCV's, per pixel of the window).
        """
        flags = 0 if start is None else cv2.OPTFLOW_USE_INITIAL_FLOW
        if min_eig:
            flags |= cv2.OPTFLOW_LK_GET_MIN_EIGENVALS
        moved, status, err = cv2.calcOpticalFlowPyrLK(
            src,
            dst,
            pts.reshape(-1, 1, 2),
            None if start is None else start.reshape(-1, 1, 2).copy(),
            winSize=self._lk_window,
            maxLevel=self._lk_max_level if start is None else 0,
            criteria=self._lk_criteria,
            flags=flags,
            minEigThreshold=self._min_eig_threshold(),
        )
        moved = np.asarray(moved, dtype=np.float32).reshape(-1, 2)
        finite = np.isfinite(moved)
        good = np.asarray(status).reshape(-1).astype(bool) & finite[:, 0] & finite[:, 1]
        eig = np.asarray(err, dtype=np.float32).reshape(-1) if min_eig else None
        return moved, good, eig

    def _min_eig_threshold(self) -> float:
        """LK's ``minEigThreshold``: the configured one, raised to the noise floor."""
        floor = 0.0
        if self._floors:
            sigma = self._noise_std
            floor = self._config.noise_eig_factor * NOISE_MIN_EIG_PER_GRAY2 * sigma * sigma
        return max(self._config.lk_min_eig_threshold, floor)

    def _fast_threshold(self) -> int:
        """The FAST threshold: the configured one, raised to the noise floor."""
        floor = self._config.noise_fast_factor * self._noise_std if self._floors else 0.0
        return int(min(254, max(self._config.fast_threshold, math.ceil(floor))))

    def _track(
        self, prev: GrayImage, cur: GrayImage, p0: Points
    ) -> tuple[Points, npt.NDArray[np.bool_], npt.NDArray[np.float32] | None]:
        """Tracked points, which are good, and (``flow_significance``) LK's minimum eigenvalues."""
        if p0.shape[0] == 0 or min(cur.shape) < 2:
            return np.empty((0, 2), dtype=np.float32), np.zeros(0, dtype=bool), None
        significance = self._config.flow_significance if self._floors else 0.0
        p1, ok, eig = self._lk(prev, cur, p0, min_eig=significance > 0.0)
        self._stats["dropped_status"] += int(np.count_nonzero(~ok))
        check = self._config.fb_check
        if self._config.mode is TrackerMode.TRACKED and check is not FbCheck.OFF and ok.any():
            index = np.flatnonzero(ok)
            start = np.ascontiguousarray(p0[index]) if check is FbCheck.LOCAL else None
            back, back_ok, _ = self._lk(cur, prev, np.ascontiguousarray(p1[index]), start=start)
            error_px = np.hypot(*(back - p0[index]).T)
            bad = ~back_ok | ~(error_px <= self._config.fb_threshold_px)
            ok[index[bad]] = False
            self._stats["dropped_fb"] += int(np.count_nonzero(bad))
        height, width = cur.shape
        inside = (
            (p1[:, 0] >= 0.0)
            & (p1[:, 0] <= width - 1)
            & (p1[:, 1] >= 0.0)
            & (p1[:, 1] <= height - 1)
        )
        self._stats["dropped_outside"] += int(np.count_nonzero(ok & ~inside))
        ok &= inside
        return p1, ok, eig

    def _flow_sigma_px(self, eig: npt.NDArray[np.float32]) -> npt.NDArray[np.float64]:
        """LK's error per axis of each window over one frame, pixels (NOISE_FLOW_STD)."""
        sigma_n = self._noise_std
        signal = np.maximum(eig.astype(np.float64) - NOISE_MIN_EIG_PER_GRAY2 * sigma_n**2, 1e-12)
        return np.asarray(NOISE_FLOW_STD * sigma_n / np.sqrt(signal))

    @property
    def _span_s(self) -> float:
        """The span in use (``flow_span_s``): 0 in THESIS mode and with derotation."""
        # Derotation predicts the rotational flow at a feature's current position, and a
        # span's mean is the flow along the stretch behind it: at 0.6 rad/s that leaves 5 %
        # of the rotation in. So spans are for straight sensing (derotation off) only.
        if self._config.mode is not TrackerMode.TRACKED:
            return 0.0
        if self._config.derotation is not Derotation.NONE:
            return 0.0
        return self._config.flow_span_s

    def _span(
        self,
        p0: Points,
        p1: Points,
        ok: npt.NDArray[np.bool_],
        eig: npt.NDArray[np.float32] | None,
        stamp_s: float,
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """Each track's displacement over its span (``flow_span_s``), the span's seconds, frames.

        The span of a track reaches back ``flow_span_s`` (at most ``SPAN_FRAMES_MAX``
        frames), to where the track was found, or to the last change of the view's motion,
        whichever is latest. The change is tested here: the median over tracks of this
        frame's displacement less the mean displacement per frame of the span that ended at
        the previous frame, over LK's error (``_MOTION_CHANGE_RATIO``).
        """
        history = self._history
        moved = p1.astype(np.float64) - p0.astype(np.float64)
        dt_s = stamp_s - self._prev_stamp_s
        span_s = self._span_s
        one = (moved, np.full(p0.shape[0], dt_s), np.ones(p0.shape[0]))
        if span_s <= 0.0 or history.points_px.shape[0] != p0.shape[0] or p0.shape[0] == 0:
            return one
        # Without the noise model (clean images measure sigma 0; flow_significance 0 asks LK
        # for no eigenvalues) a change cannot be told from the noise: one frame, as before.
        forced = eig is None or not self._noise_std > 0.0
        changed = forced
        if not forced and eig is not None:
            back, back_s = history.back(history.stamps_s[0] - span_s)
            steady = ok & (back_s > 0.0)
            # Even one track decides: a still one passes 3 sigma in 1.1 % of frames, which
            # only shortens a span, while a turn missed would be averaged into the next
            # sense phase.
            if steady.any():
                rate = back[steady] / back_s[steady, None] * dt_s
                error = self._flow_sigma_px(eig[steady])
                with np.errstate(divide="ignore", invalid="ignore"):
                    change = np.hypot(*(moved[steady] - rate).T) / error
                changed = not np.median(change) < _MOTION_CHANGE_RATIO
        if changed:
            self._history = history = history.restarted()
            self._stats["span_restarts"] += int(not forced)
        back, back_s = history.back(stamp_s - span_s)
        frames = history.frames_back(stamp_s - span_s)
        return moved + back, dt_s + back_s, frames + 1.0

    def _detect_strips(self, gray: GrayImage, tracks: Points | None) -> Points:
        """Features for the next frame: all strips afresh (tracks None) or topped up."""
        budget = self._config.max_features
        n_strips = len(budget)
        width = gray.shape[1]
        if tracks is None:
            existing = np.zeros((0, 2), dtype=np.float32)
            counts = np.zeros(n_strips, dtype=np.int64)
            low = list(range(n_strips))
        else:
            existing = tracks
            strip = (
                np.floor((existing[:, 0] + 0.5) * n_strips / width)
                .astype(np.int64)
                .clip(0, n_strips - 1)
            )
            counts = np.bincount(strip, minlength=n_strips)
            fraction = self._config.redetect_fraction
            self._since += 1
            # Low against the budget, and either short of what the texture gave last time or
            # due again: a strip whose texture cannot fill its budget is not re-detected on
            # every frame for the few features a new pass would add.
            low = [
                i
                for i in range(n_strips)
                if counts[i] < fraction * budget[i]
                and (
                    counts[i] < fraction * self._held[i]
                    or self._since[i] >= self._config.redetect_interval_frames
                )
            ]
        if not low:
            return existing
        mask = None if tracks is None else self._exclusion_mask(gray.shape, existing)
        found = [existing]
        for i in low:
            wanted = int(budget[i] - counts[i])
            new = np.zeros((0, 2), dtype=np.float32)
            if wanted > 0:
                new = self._detect(gray, mask, strip=i, n_strips=n_strips, count=wanted)
                found.append(new)
            self._held[i] = counts[i] + new.shape[0]
            self._since[i] = 0
        points = np.ascontiguousarray(np.concatenate(found), dtype=np.float32)
        self._stats["detected"] += int(points.shape[0] - existing.shape[0])
        return points

    def _exclusion_mask(self, shape: tuple[int, ...], tracks: Points) -> GrayImage:
        mask = np.full(shape[:2], 255, dtype=np.uint8)
        if tracks.shape[0] == 0:
            return mask
        cols = np.clip(np.rint(tracks[:, 0]).astype(np.intp), 0, shape[1] - 1)
        rows = np.clip(np.rint(tracks[:, 1]).astype(np.intp), 0, shape[0] - 1)
        mask[rows, cols] = 0
        radius = self._config.min_distance_px
        if radius > 0:
            # A square kernel: erosion by a rectangle is separable and fast, and a square
            # exclusion zone serves as well as a disc to keep new features off old tracks.
            kernel = cv2.getStructuringElement(cv2.MORPH_RECT, (2 * radius + 1, 2 * radius + 1))
            return np.asarray(cv2.erode(mask, kernel), dtype=np.uint8)
        return mask

    def _detect(
        self, gray: GrayImage, mask: GrayImage | None, *, strip: int, n_strips: int, count: int
    ) -> Points:
        height, width = gray.shape
        # Strip edges in the continuous frame where pixel centres sit at x + 0.5, as the strip
        # counts of _detect_strips (and the regions of roi.py) measure them.
        c0 = strip * width / n_strips
        c1 = (strip + 1) * width / n_strips
        if c1 - c0 < 1.0:
            return np.zeros((0, 2), dtype=np.float32)
        margin = _DETECTOR_MARGIN_PX[self._config.detector.value]
        a = max(0, math.floor(c0) - margin)
        b = min(width, math.ceil(c1) + margin)
        sub = gray[:, a:b]
        sub_mask = None if mask is None else np.ascontiguousarray(mask[:, a:b])
        # Ask for more in proportion to the widened sub-image: features in the margins are
        # thrown away below.
        ask = max(1, math.ceil(count * (b - a) / (c1 - c0)))
        points, score = self._run_detector(sub, sub_mask, ask, height=height)
        if points.shape[0] == 0:
            return points
        points[:, 0] += a
        keep = (points[:, 0] + 0.5 >= c0) & (points[:, 0] + 0.5 < c1)
        points, score = points[keep], score[keep]
        # Strongest first; position breaks ties so the order never depends on OpenCV's.
        order = np.lexsort((points[:, 0], points[:, 1], -score))[:count]
        return np.ascontiguousarray(points[order], dtype=np.float32)

    def _run_detector(
        self, sub: GrayImage, mask: GrayImage | None, count: int, *, height: int
    ) -> tuple[Points, npt.NDArray[np.float64]]:
        empty = (np.zeros((0, 2), dtype=np.float32), np.zeros(0, dtype=np.float64))
        detector = self._config.detector
        if detector is Detector.SHI_TOMASI:
            if min(sub.shape) < 3:
                return empty
            corners = cv2.goodFeaturesToTrack(
                sub,
                maxCorners=count,
                qualityLevel=self._config.shi_tomasi_quality,
                minDistance=max(1, self._config.min_distance_px),
                mask=mask,
            )
            if corners is None or len(corners) == 0:
                return empty
            points = np.asarray(corners, dtype=np.float32).reshape(-1, 2)
            # goodFeaturesToTrack returns corners strongest first.
            return points, -np.arange(points.shape[0], dtype=np.float64)
        if detector is Detector.ORB:
            if height <= 2 * _DETECTOR_MARGIN_PX["orb"] or sub.shape[1] < 2:
                return empty
            self._orb.setMaxFeatures(count)
            self._orb.setFastThreshold(self._fast_threshold())
            keypoints = self._orb.detect(sub, mask)
        else:
            self._fast.setThreshold(self._fast_threshold())
            keypoints = self._fast.detect(sub, mask)
        if not keypoints:
            return empty
        points = np.asarray(cv2.KeyPoint.convert(keypoints), dtype=np.float32).reshape(-1, 2)
        score = np.fromiter((k.response for k in keypoints), dtype=np.float64, count=len(keypoints))
        return points, score

"""Pooling per-feature taus over a window of frames (the sense phase of Algorithm 1, thesis 3.2).

The reference controller collects every tau of the sense phase (``all_TTT``) and averages once
at its end; :class:`TauAccumulator` does that per region, with the thesis's trimmed mean (5.2,
Listing 5.1) and, optionally, a harsher trim for the first part of the window (5.2 suggests it).
:func:`roi_taus_from_flow` is the one-frame window and runs the very same code.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Final

import numpy as np
import numpy.typing as npt

from taunav.errors import InputError
from taunav.perception.roi import RegionTaus, RoiLayout, TauFilterConfig, trim_sorted
from taunav.perception.tau import FeaturePosition, check_principal_point, tau_from_flow
from taunav.types import FloatArray, FlowField

if TYPE_CHECKING:
    from taunav.types import RoiTaus

__all__ = [
    "DEFAULT_APPROACH_FRACTION",
    "DEFAULT_APPROACH_MIN_PXPS",
    "FrameSamples",
    "TauAccumulator",
    "approaching_features",
    "frame_samples",
    "region_taus_from_flow",
    "roi_taus_from_flow",
]

#: Defaults of ``tau.approach_min_pxps`` and ``tau.approach_fraction``.
DEFAULT_APPROACH_MIN_PXPS: Final = TauFilterConfig().approach_min_pxps
DEFAULT_APPROACH_FRACTION: Final = TauFilterConfig().approach_fraction


@dataclass(frozen=True)
class FrameSamples:
    """The per-feature taus of one frame pair, region by region: what a sense phase pools.

    The seam between tau computation and control: the Tau Computation node sends these on the
    wire (TauValues' ``counts`` and ``samples``), so a controller in another process pools
    exactly what an in-process one pools.

    Attributes:
        names: Region names, layout order.
        taus_s: One 1-D float array per region (layout order), the taus of the features in
            that region, seconds, finite and >= 0, in feature order.
        stamp_s: Stamp of the frame, seconds.
        dt_s: The interval the flow measured, ``(stamp_s - dt_s, stamp_s]``, seconds, > 0.
        n_dropped: Features whose tau was undefined (zero or non-finite flow).
        n_outside: Features with a tau that no region holds.
        approaching: Per region (layout order), features whose flow points towards the
            principal point (:func:`approaching_features`): something moving on its own, when
            the camera drives straight or stands still. Empty = not measured (e.g. a
            TauValues without the field); otherwise one count per region.
    """

    names: tuple[str, ...]
    taus_s: tuple[FloatArray, ...]
    stamp_s: float
    dt_s: float
    n_dropped: int = 0
    n_outside: int = 0
    approaching: tuple[int, ...] = ()

    def __post_init__(self) -> None:
        if len(self.names) != len(self.taus_s):
            msg = (
                f"FrameSamples: {len(self.names)} region names but {len(self.taus_s)} sample arrays"
            )
            raise InputError(msg)
        arrays = []
        for name, values in zip(self.names, self.taus_s, strict=True):
            array = np.asarray(values, dtype=np.float64).reshape(-1)
            if array.size and not (np.isfinite(array).all() and (array >= 0.0).all()):
                msg = f"FrameSamples.taus_s[{name!r}]: expected finite taus >= 0"
                raise InputError(msg)
            array.setflags(write=False)
            arrays.append(array)
        object.__setattr__(self, "taus_s", tuple(arrays))
        if not (math.isfinite(self.dt_s) and self.dt_s > 0.0):
            msg = f"FrameSamples.dt_s: expected a finite value > 0, got {self.dt_s!r}"
            raise InputError(msg)
        approaching = tuple(int(n) for n in self.approaching)
        if approaching and (len(approaching) != len(self.names) or min(approaching) < 0):
            msg = (
                f"FrameSamples.approaching: expected one count >= 0 per region "
                f"({len(self.names)}) or none, got {list(self.approaching)}"
            )
            raise InputError(msg)
        object.__setattr__(self, "approaching", approaching)

    @property
    def counts(self) -> tuple[int, ...]:
        """Samples per region, layout order."""
        return tuple(int(values.size) for values in self.taus_s)

    @property
    def n_seen(self) -> int:
        """Features of the frame, with a tau or not: 0 only for a camera that saw nothing."""
        return sum(self.counts) + self.n_dropped + self.n_outside

    def as_float32(self) -> FrameSamples:
        """The same samples rounded to float32, the precision of the wire (TauValues)."""
        rounded = tuple(values.astype(np.float32).astype(np.float64) for values in self.taus_s)
        return FrameSamples(
            self.names,
            rounded,
            self.stamp_s,
            self.dt_s,
            self.n_dropped,
            self.n_outside,
            self.approaching,
        )


def approaching_features(
    field: FlowField,
    *,
    principal_point_px: tuple[float, float],
    min_inward_pxps: float = DEFAULT_APPROACH_MIN_PXPS,
    min_fraction: float = DEFAULT_APPROACH_FRACTION,
) -> npt.NDArray[np.bool_]:
    """Which features flow towards the principal point: the cue of something moving on its own.

    A static surface seen by a camera that drives straight flows away from the focus of
    expansion (the principal point): p . v > 0, eq. 3.7's tau d/d' is positive. A feature
    whose flow points inwards, by ``-(p . v) / |p| >= min_inward_pxps`` and at least
    ``min_fraction`` of ``|v|``, cannot be static; nor can any flow of a camera at rest, but
    only inward flow is counted here (a mover moving outwards is leaving the path). Rotation
    also gives inward flow on one side: the cue means something only while the camera does
    not turn (the controller reads it in the sense phase and at rest).

    Args:
        field: Sparse flow; positions of the current frame.
        principal_point_px: (cx, cy), pixels.
        min_inward_pxps: Smallest inward component, px/s, > 0.
        min_fraction: Smallest ratio of the inward component to ``|v|``, in [0, 1].

    Returns:
        Shape (N,) booleans over the field's features (False for non-finite values).
    """
    cx, cy = principal_point_px
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        px = field.x_px - cx
        py = field.y_px - cy
        radius_px = np.hypot(px, py)
        speed_pxps = np.hypot(field.vx_pxps, field.vy_pxps)
        inward_pxps = -(px * field.vx_pxps + py * field.vy_pxps) / radius_px
        ok = np.isfinite(inward_pxps) & np.isfinite(speed_pxps) & (radius_px > 0.0)
        inward = np.where(ok, inward_pxps, 0.0)
        return ok & (inward >= min_inward_pxps) & (inward >= min_fraction * speed_pxps)


def frame_samples(
    field: FlowField,
    *,
    layout: RoiLayout,
    principal_point_px: tuple[float, float] | None = None,
    position: FeaturePosition = FeaturePosition.CURRENT,
    approach_min_pxps: float = DEFAULT_APPROACH_MIN_PXPS,
    approach_fraction: float = DEFAULT_APPROACH_FRACTION,
) -> FrameSamples:
    """Per-feature taus of one flow field (eq. 3.7 per feature, thesis 5.2), by region.

    Also counts, per region, the features flowing towards the principal point
    (:func:`approaching_features`; ``FrameSamples.approaching``).

    Args:
        field: Sparse flow of one frame pair.
        layout: Regions the features are assigned to.
        principal_point_px: (cx, cy) in pixels; None = ``((W - 1) / 2, (H - 1) / 2)``.
        position: Where each feature's p is measured (:class:`FeaturePosition`).
        approach_min_pxps: ``tau.approach_min_pxps``.
        approach_fraction: ``tau.approach_fraction``.

    Raises:
        InputError: If ``field`` is not a FlowField.
    """
    given: object = field
    if not isinstance(given, FlowField):
        msg = f"frame_samples: expected a FlowField, got {type(given).__name__}"
        raise InputError(msg)
    taus = tau_from_flow(field, principal_point_px=principal_point_px, position=position)
    member = layout.membership(
        field.x_px[taus.valid],
        field.y_px[taus.valid],
        width_px=field.width_px,
        height_px=field.height_px,
    )
    point = check_principal_point(
        principal_point_px, width_px=field.width_px, height_px=field.height_px
    )
    # An approaching feature has a flow of at least approach_min_pxps, so it has a tau.
    inward = approaching_features(
        field,
        principal_point_px=point,
        min_inward_pxps=approach_min_pxps,
        min_fraction=approach_fraction,
    )[taus.valid]
    return FrameSamples(
        names=layout.names,
        taus_s=tuple(taus.tau_s[row] for row in member),
        stamp_s=float(field.stamp_s),
        dt_s=float(field.dt_s),
        n_dropped=taus.n_dropped,
        n_outside=int(np.count_nonzero(~member.any(axis=0))),
        approaching=tuple(int(np.count_nonzero(row & inward)) for row in member),
    )


class TauAccumulator:
    """Pools per-feature taus per region over the frames added since the last reset.

    Args:
        layout: Regions; None = :meth:`RoiLayout.reference`.
        config: Trim, minimum count and early-window options; None = defaults.
        principal_point_px: (cx, cy) in pixels for every field; None = each field's image centre
            ``((W - 1) / 2, (H - 1) / 2)``.

    Raises:
        InputError: If ``principal_point_px`` is not two finite numbers.
    """

    def __init__(
        self,
        layout: RoiLayout | None = None,
        *,
        config: TauFilterConfig | None = None,
        principal_point_px: tuple[float, float] | None = None,
    ) -> None:
        # Typed object: callers may pass anything at run time.
        given_layout: object = RoiLayout.reference() if layout is None else layout
        if not isinstance(given_layout, RoiLayout):
            msg = f"TauAccumulator layout: expected a RoiLayout, got {type(layout).__name__}"
            raise InputError(msg)
        given_config: object = TauFilterConfig() if config is None else config
        if not isinstance(given_config, TauFilterConfig):
            msg = f"TauAccumulator config: expected TauFilterConfig, got {type(config).__name__}"
            raise InputError(msg)
        self._layout = given_layout
        self._config = given_config
        self._principal_point_px = (
            None
            if principal_point_px is None
            else check_principal_point(principal_point_px, width_px=1, height_px=1)
        )
        self._frames: list[FrameSamples] = []

    @property
    def layout(self) -> RoiLayout:
        """The regions results are reported for."""
        return self._layout

    @property
    def config(self) -> TauFilterConfig:
        """The filtering options."""
        return self._config

    @property
    def n_frames(self) -> int:
        """Fields added since construction or the last :meth:`reset`."""
        return len(self._frames)

    def reset(self) -> None:
        """Forget every sample (start a new sense window)."""
        self._frames.clear()

    def add(self, field: FlowField | FrameSamples) -> None:
        """Add one frame to the window: a flow field, or its :class:`FrameSamples`.

        Samples must be of this accumulator's layout (the same region names).

        Raises:
            InputError: If ``field`` is neither, or samples are of another layout.
        """
        given: object = field
        if isinstance(given, FlowField):
            samples = frame_samples(
                given,
                layout=self._layout,
                principal_point_px=self._principal_point_px,
                position=self._config.feature_position,
                approach_min_pxps=self._config.approach_min_pxps,
                approach_fraction=self._config.approach_fraction,
            )
        elif isinstance(given, FrameSamples):
            if given.names != self._layout.names:
                msg = (
                    f"TauAccumulator.add: samples of regions {list(given.names)}, "
                    f"the layout has {list(self._layout.names)}"
                )
                raise InputError(msg)
            samples = given
        else:
            msg = (
                "TauAccumulator.add: expected a FlowField or FrameSamples, "
                f"got {type(given).__name__}"
            )
            raise InputError(msg)
        self._frames.append(samples)

    def result_regions(self) -> RegionTaus:
        """Trimmed mean tau of every region of the layout over the window (thesis 5.2).

        Samples of frames stamped less than ``config.early_window_s`` after the first frame are
        trimmed with ``config.early_trim_fraction``, the others with ``config.trim_fraction``,
        each group on its own; what remains of both is pooled and averaged. A region with fewer
        than ``config.min_count`` remaining samples is missing (NaN).
        """
        names = self._layout.names
        if not self._frames:
            zeros = tuple(0 for _ in names)
            return RegionTaus(names, np.full(len(names), math.nan), zeros, zeros)
        cfg = self._config
        start_s = self._frames[0].stamp_s
        early = [f.stamp_s - start_s < cfg.early_window_s for f in self._frames]
        taus = []
        spreads = []
        counts = []
        n_samples = []
        groups = ((True, cfg.early_trim_fraction), (False, cfg.trim_fraction))
        for index in range(len(names)):
            kept = []
            total = 0
            for is_early, fraction in groups:
                chunks = [
                    f.taus_s[index]
                    for f, e in zip(self._frames, early, strict=True)
                    if e == is_early
                ]
                if not chunks:
                    continue
                values = np.concatenate(chunks)
                total += values.size
                kept.append(trim_sorted(values, fraction=fraction))
            remaining = np.concatenate(kept) if kept else np.empty(0)
            counts.append(int(remaining.size))
            n_samples.append(total)
            valid = remaining.size >= cfg.min_count
            taus.append(float(np.mean(remaining)) if valid else math.nan)
            spreads.append(float(np.std(remaining)) if valid else math.nan)
        return RegionTaus(
            names,
            np.asarray(taus, dtype=np.float64),
            tuple(counts),
            tuple(n_samples),
            n_dropped=sum(f.n_dropped for f in self._frames),
            n_outside=sum(f.n_outside for f in self._frames),
            stamp_s=self._frames[-1].stamp_s,
            spread_s=np.asarray(spreads, dtype=np.float64),
        )

    def result(self) -> RoiTaus:
        """Tau of the five canonical regions over the window; stamp = the newest field's."""
        return self.result_regions().to_roi_taus()


def region_taus_from_flow(
    field: FlowField,
    *,
    layout: RoiLayout | None = None,
    config: TauFilterConfig | None = None,
    principal_point_px: tuple[float, float] | None = None,
) -> RegionTaus:
    """Tau of every region of ``layout`` for one flow field (a one-frame window)."""
    accumulator = TauAccumulator(layout, config=config, principal_point_px=principal_point_px)
    accumulator.add(field)
    return accumulator.result_regions()


def roi_taus_from_flow(
    field: FlowField,
    *,
    layout: RoiLayout | None = None,
    config: TauFilterConfig | None = None,
    principal_point_px: tuple[float, float] | None = None,
) -> RoiTaus:
    """Tau of the five regions for one flow field (thesis 5.2; DESIGN.md section 8).

    Args:
        field: Sparse flow of one frame pair.
        layout: Regions; None = the reference rectangles.
        config: Trim fraction (default 0.15 each end) and minimum count (default 10).
        principal_point_px: (cx, cy) in pixels; None = image centre ``((W-1)/2, (H-1)/2)``.

    Returns:
        Seconds per region, NaN where fewer than ``min_count`` samples remain after trimming;
        ``counts`` = samples remaining per region; ``stamp_s`` = the field's stamp.
    """
    return region_taus_from_flow(
        field, layout=layout, config=config, principal_point_px=principal_point_px
    ).to_roi_taus()

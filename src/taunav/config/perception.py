"""Perception sections of the configuration: tracker, region filtering and region layout.

The keys ``perception.*`` (:class:`TrackerConfig`), ``tau.*`` (:class:`TauFilterConfig`) and
``layout`` (:class:`LayoutPreset`).
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum
from typing import Annotated, Final

from pydantic import BeforeValidator, Field

from taunav.config.section import config_section
from taunav.errors import ConfigError, did_you_mean

__all__ = [
    "Derotation",
    "Detector",
    "FbCheck",
    "FeaturePosition",
    "LayoutPreset",
    "LkParams",
    "TauFilterConfig",
    "TrackerConfig",
    "TrackerMode",
]


class TrackerMode(Enum):
    """How features are kept between frames (module docstring)."""

    THESIS = "thesis"
    TRACKED = "tracked"


class FbCheck(Enum):
    """Forward-backward consistency check of TRACKED mode.

    Each feature tracked forward p0 -> p1 is tracked back from p1 into the previous frame, and
    dropped when it lands more than ``fb_threshold_px`` from p0.

    LOCAL (default): the backward track is a full-resolution LK refinement started at p0
    (OpenCV ``OPTFLOW_USE_INITIAL_FLOW``, ``maxLevel`` 0): it asks whether p0 is a fixed point
    of the backward problem. About four times cheaper than FULL; on the Middlebury pairs it
    rejects as many wrong tracks (error > 1 px) and fewer good ones.
    FULL: the classic check (Kalal et al. 2010): an independent pyramidal backward track.
    OFF: no check.
    """

    LOCAL = "local"
    FULL = "full"
    OFF = "off"


class Detector(Enum):
    """Feature detector: ORB (thesis 2.3.3), FAST, or Shi-Tomasi (``goodFeaturesToTrack``)."""

    ORB = "orb"
    FAST = "fast"
    SHI_TOMASI = "shi-tomasi"


class Derotation(Enum):
    """Whether the camera's rotation is removed from the flow before tau (eq. 3.8).

    NONE (default): the flow is used as measured, as in the thesis, whose Sense-Perceive-Act
    cycle senses only while driving straight (3.2). IMU: the rotational flow predicted from the
    measured yaw rate (gyro or odometry) and the camera's focal length and principal point is
    removed from each feature's flow (:mod:`taunav.perception.derotation`), so taus measured
    while turning are those of the translation alone.
    """

    NONE = "none"
    IMU = "imu"


@dataclass(frozen=True)
class LkParams:
    """Resolved pyramidal Lucas-Kanade options."""

    window_px: int
    """Side of the square search window."""
    max_level: int
    """OpenCV ``maxLevel`` (0 = no pyramid; 3 = four images)."""
    max_iterations: int
    """Iteration cap of the termination criteria."""
    epsilon_px: float
    """Convergence threshold of the termination criteria."""


_THESIS_LK: Final = LkParams(window_px=15, max_level=3, max_iterations=10, epsilon_px=0.03)
# Chosen on the Middlebury pairs and a rendered 752x480 looming sequence: windows of 9-21 px and
# 10 or 30 iterations give the same accuracy there (median EPE 0.05 px), and 9 px with 10
# iterations is the fastest; a small window also suffers least from the scale change of looming.
_TRACKED_LK: Final = LkParams(window_px=9, max_level=3, max_iterations=10, epsilon_px=0.03)


def _check_derotation(derotation: object) -> object:
    """``perception.derotation`` is named by its key, with a "did you mean", in every message."""
    if not isinstance(derotation, Derotation):
        names = [d.value for d in Derotation]
        msg = (
            f"perception.derotation: expected one of {', '.join(names)}, got {derotation!r}"
            f"{did_you_mean(str(derotation), names)}"
        )
        raise ConfigError(msg)
    return derotation


#: A number > 0.
Positive = Annotated[float, Field(gt=0.0)]
#: A factor or noise level in [0, 1000].
Factor = Annotated[float, Field(ge=0.0, le=1000.0)]
#: A count >= 1 (a strip's feature budget).
Count = Annotated[int, Field(ge=1)]
#: A trim fraction in [0, 0.5).
Fraction = Annotated[float, Field(ge=0.0, lt=0.5)]


@config_section()
class TrackerConfig:
    """Options of :class:`FeatureTracker`."""

    mode: TrackerMode = TrackerMode.TRACKED
    """THESIS (re-detect every frame) or TRACKED (keep tracks; default)."""
    detector: Detector = Detector.ORB
    """ORB (default, thesis), FAST or SHI_TOMASI."""
    max_features: Annotated[tuple[Count, ...], Field(strict=False, min_length=1)] = (250, 150, 250)
    """Feature budget per vertical strip, left to right; its length is the number of equal-width
    strips. Default (250, 150, 250), thesis fig. 5.1."""
    lk_window_px: Annotated[int, Field(ge=3, le=255)] | None = None
    """LK window side; None = the mode's default (thesis 15, tracked 9)."""
    lk_max_level: Annotated[int, Field(ge=0, le=10)] | None = None
    """OpenCV ``maxLevel``; None = 3 in both modes (the reference's value)."""
    lk_max_iterations: Annotated[int, Field(ge=1, le=10_000)] | None = None
    """None = 10 in both modes (the reference's value)."""
    lk_epsilon_px: Positive | None = None
    """None = 0.03 in both modes (the reference's value)."""
    lk_min_eig_threshold: Positive = 1e-4
    """OpenCV ``minEigThreshold``: LK gives up on a feature whose window has too little texture
    (OpenCV's default 1e-4)."""
    fb_check: FbCheck = FbCheck.LOCAL
    """TRACKED: kind of forward-backward check (:class:`FbCheck`)."""
    fb_threshold_px: Positive = 0.5
    """TRACKED: largest forward-backward error kept."""
    redetect_fraction: Annotated[float, Field(gt=0.0, le=1.0)] = 0.5
    """TRACKED: re-detect a strip when it holds fewer tracks than this fraction of its budget; in
    (0, 1]."""
    redetect_interval_frames: Annotated[int, Field(ge=1, le=1_000_000)] = 10
    """TRACKED: a strip below ``redetect_fraction`` of its budget that still holds at least
    ``redetect_fraction`` of the tracks its last detection left it with (the texture there cannot
    fill the budget) is topped up only every this many frames; 1 = on every frame it is low. Sparse
    textures (the thesis's p = 0.05 walls) keep every strip below half its budget, and detecting
    there on every frame costs a full detector pass for a handful of new features."""
    orb_levels: Annotated[int, Field(ge=1, le=16)] = 8
    """ORB: pyramid levels of the detector (OpenCV ``nlevels``); default 8, OpenCV's and the
    reference's value. Fewer levels detect faster and find fewer coarse-scale features."""
    min_distance_px: Annotated[int, Field(ge=0, le=1000)] = 5
    """TRACKED: new features keep at least this Chebyshev distance from existing tracks; SHI_TOMASI
    also uses it as ``minDistance`` between corners."""
    fast_threshold: Annotated[int, Field(ge=1, le=254)] = 20
    """FAST (and ORB's internal FAST) intensity threshold."""
    shi_tomasi_quality: Annotated[float, Field(gt=0.0, lt=1.0)] = 0.01
    """SHI_TOMASI ``qualityLevel``."""
    noise_std_gray: Factor | None = None
    """The camera's pixel noise, standard deviation in gray levels; None (default) = measured
    on every frame (:func:`~taunav.perception.noise. estimate_noise_std`). It sets the two noise
    floors below."""
    noise_eig_factor: Factor = 3.0
    """TRACKED: LK drops a feature whose window's texture is not clearly above the noise's:
    ``minEigThreshold`` is raised to this factor times the smallest eigenvalue a window of pure
    noise gives (``NOISE_MIN_EIG_PER_GRAY2`` x sigma^2; its 99th percentile is 2x that). Such
    windows are corners the detector found in the noise of a uniform surface, and their random flow
    gives small, phantom taus. 0 = off. Default 3."""
    noise_fast_factor: Factor = 6.0
    """TRACKED, ORB and FAST: the detector's intensity threshold is raised to at least this factor
    times the noise sigma, so that it does not spend its budget on noise corners LK would drop. 0 =
    off. Default 6."""
    flow_significance: Factor = 3.0
    """TRACKED: drop a feature whose displacement from the previous frame is less than this many
    standard deviations of LK's error at its window (from the noise sigma and the window's texture:
    ``NOISE_FLOW_STD`` x sigma / sqrt(min eigenvalue)). Such a displacement cannot tell a far point
    from a still one, and the noise only adds to its length, so its tau would read too small: the
    phantom centre taus of a far view. 0 = off. Default 3 (a still feature passes in 1.1 % of
    frames)."""
    flow_span_s: Factor = 0.1
    """TRACKED: report each feature's mean velocity over up to this many seconds of its track
    (since the view last changed how it moves), not its displacement from the previous frame alone.
    Image noise moves the position LK finds for a feature by a fraction of a pixel on each frame;
    over a span of k frames the true displacement grows k-fold and that error hardly at all, so a
    slowly moving feature (the far centre, an object a few metres ahead) stands out of the noise
    and its tau is no longer shortened by it. The span restarts for every track when the flow of
    the tracks as a whole changes by more than the noise (a turn starts or ends, the robot stops):
    the mean is only of one steady motion, such as a Sense-Perceive-Act sense phase. The mean
    velocity belongs to the middle of the span, so a tau read from it is about the span late. Not
    with ``derotation=imu``: the rotational flow it removes is that at a feature's current
    position, not the mean along its span. 0 = one frame, as the thesis. Default 0.1 s (6 frames at
    60 Hz)."""
    exposure_compensation: bool = True
    """TRACKED: before LK, scale each frame to the previous frame's mean gray level, so that an
    auto-exposure change between the two (a global gain) is not read as motion. LK assumes constant
    brightness; an 8 % gain step biases the flow of every edge."""
    derotation: Annotated[Derotation, BeforeValidator(_check_derotation)] = Derotation.NONE
    """NONE (default) or IMU: remove the rotational flow predicted from the measured yaw rate and
    the camera intrinsics from each feature's flow before tau (:class:`Derotation`; the Tau stage
    applies it, the tracker ignores it)."""

    @classmethod
    def thesis(cls) -> TrackerConfig:
        """The thesis / reference behaviour: ORB re-detected every frame, reference LK options."""
        return cls(mode=TrackerMode.THESIS)

    @property
    def lk(self) -> LkParams:
        """LK options with the mode's defaults filled in."""
        base = _THESIS_LK if self.mode is TrackerMode.THESIS else _TRACKED_LK
        return LkParams(
            window_px=base.window_px if self.lk_window_px is None else self.lk_window_px,
            max_level=base.max_level if self.lk_max_level is None else self.lk_max_level,
            max_iterations=(
                base.max_iterations if self.lk_max_iterations is None else self.lk_max_iterations
            ),
            epsilon_px=base.epsilon_px if self.lk_epsilon_px is None else self.lk_epsilon_px,
        )


class FeaturePosition(Enum):
    """Which end of a flow vector p is measured at.

    CURRENT (default): the feature's position in the current frame, as the thesis's Tau
    Computation node does with the points of the OpticalFlow message (5.2). For an approach at
    constant speed this yields the tau of the *previous* frame: a wall at depth Z0 -> Z1 over
    dt gives |p1| / (|p1 - p0| / dt) = Z0 / v, one frame (dt) too large at the current stamp.

    PREVIOUS: the position in the previous frame, ``p - v * dt``. For the same approach this is
    Z1 / v, exactly the tau at the current frame's stamp (and for an image zoom by s per frame,
    dt / (s - 1)).
    """

    CURRENT = "current"
    PREVIOUS = "previous"


class LayoutPreset(Enum):
    """Named region layouts.

    REFERENCE: the five rectangles of the reference implementation (DESIGN.md section 3); the
    default. EIGHT: eight equal columns over the top 7.5/12 of the image (thesis fig. 8.1 shows
    eight regions without giving their geometry; columns over the same height as the
    reference's outer regions keep the floor out and refine the five-region split). Their names,
    left to right: far_left, mid_left, left, centre_left, centre_right, right, mid_right,
    far_right; :meth:`RegionTaus.to_roi_taus` maps them onto the controller's five regions
    (``EIGHT_AS_FIVE``: outer = far + mid columns, centre = the two centre columns).
    STRIPS: five full-height strips of W/5, named as the five regions.
    """

    REFERENCE = "reference"
    EIGHT = "eight"
    STRIPS = "strips"


@config_section()
class TauFilterConfig:
    """How features become one tau per region (thesis 5.2, Listing 5.1)."""

    trim_fraction: Fraction = 0.15
    """Fraction of the sorted samples dropped at each end: ``int(f * n)`` values at the low and at
    the high end (Listing 5.1)."""
    min_count: Annotated[int, Field(ge=1)] = 10
    """A region needs at least this many samples left after trimming, else its tau is missing
    (NaN)."""
    early_window_s: Annotated[float, Field(ge=0.0)] = 0.0
    """Samples whose frame stamp lies less than this after the first frame of the window are
    trimmed with ``early_trim_fraction`` instead (thesis 5.2: taus at the start of the sense phase
    still carry rotation). 0 disables it. >= 0."""
    early_trim_fraction: Fraction = 0.3
    """Trim fraction of the early samples."""
    feature_position: FeaturePosition = FeaturePosition.CURRENT
    """Where each feature's p is measured: CURRENT (thesis) or PREVIOUS frame (see
    :class:`~taunav.perception.tau.FeaturePosition`)."""
    approach_min_pxps: Annotated[float, Field(gt=0.0, le=1.0e6)] = 3.0
    """A feature counts as approaching the focus of expansion (something moving on its own:
    static surfaces seen while driving straight flow away from it, eq. 3.7's tau > 0) when the
    component of its flow towards the principal point is at least this, px/s, and at least
    ``approach_fraction`` of its flow. Per region, in ``FrameSamples.approaching`` and
    TauValues' ``approaching``; the controller's ``movers.*`` acts on them. The default is
    above the tracking noise of a 188-px-wide image at 30 Hz (docs/control.md, "Moving
    objects")."""
    approach_fraction: Annotated[float, Field(ge=0.0, le=1.0)] = 0.5
    """The inward component must also be at least this fraction of the flow's magnitude (0.5:
    within 60 degrees of pointing straight at the principal point), so that a sideways flow
    (rotation, noise along a wall) is not read as an approach."""

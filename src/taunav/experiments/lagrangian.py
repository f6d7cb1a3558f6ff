"""Lagrangian studies: the TTT study of thesis 3.2.1 (figs. 3.4-3.6) and a measured appendix A.

Both drive the built-in simulator (:mod:`taunav.sim`) and measure with the real perception
pipeline (:class:`~taunav.perception.FeatureTracker`: ORB + pyramidal Lucas-Kanade, then
:func:`~taunav.perception.tau_from_flow`), against the simulator's exact geometry.

**TTT study** (ch. 3.2.1). One feature - the top of the wall-side edge of the small dark box of
the bundled world ``ttt-single-feature`` - is passed on the left at v = 0.5 m/s on three paths:
straight, turning right (away from it) and turning left (towards it), at a constant yaw rate
u = -+0.1 rad/s (the thesis prints no rate). Each frame, the tracked feature nearest to the
feature's exact projection (within ``gate_px``) gives the perceived |tau| = |p| / |p_dot|
(eq. 3.7, thesis 5.2); the geometric tau is eq. 3.2 at the feature's world point. A track ends
when the feature comes within ``edge_margin_px`` of the image border or after ``duration_s``.

With the Sense-Perceive-Act cycle (Algorithm 1), the same paths are segmented: straight sense
phases of alpha, then turning act phases of beta at the rate u (alpha + beta) / beta, so the
heading changes as on the continuous path. As :mod:`taunav.control.spa` does, a flow field is
pooled only if its whole flow interval lies in a sense phase (the field arriving on a sense
phase's first frame measured the act's motion and is dropped), and the perceived taus of a
sense phase are pooled with the pipeline's trimmed mean (thesis 5.2). The error of a pooled
value is taken against the mean geometric tau over the same frames.

Errors are relative: |tau_perceived - tau_geometric| / tau_geometric; studies report medians.

**Measured appendix A.** A straight corridor with Bernoulli walls of density p (0.01-0.10) is
driven at a known lateral offset with the default tracker. Every wall feature's perceived tau is
compared with eq. 3.2 at its exact world point (:meth:`~taunav.sim.camera.Renderer.ray_hits`).
For each frame and wall region, random subsets of n of the region's features are reduced with
the pipeline's trimmed mean, so the region tau error is measured as a function of the number of
features N with the wall and the geometry held fixed; its spread is fitted with a power law over
the N the pipeline reports a region tau for (N >= 12 by default, :func:`pipeline_min_features`)
and compared with the printed 1/N and the corrected 1/sqrt(N) (ERRATA.md E9). The natural
feature count of each region and the rate of wrong matches (a track whose world point jumps
between frames, the xi(N) of fig. A.4) are measured too.

The alpha / beta sweep (``ttt-alpha-beta``) uses tracks of at most 3 s to stay within about a
minute; "best near alpha / beta = 1.5" is tested as "the sense-phase errors with alpha / beta in
[1, 2.25] are lower than the others" (one-sided Mann-Whitney U).

The studies plug into ``taunav reproduce`` through :func:`lagrangian_studies`; the simulations
they share run once per set of studies (one memo per call, no module state).
"""

from __future__ import annotations

import dataclasses
import io
import math
from dataclasses import dataclass, field
from enum import Enum
from typing import TYPE_CHECKING, Any, Final

import numpy as np
import numpy.typing as npt

from taunav.errors import ConfigError
from taunav.experiments.reproduce import Claim, Study, Verdict
from taunav.io.atomic import write_bytes_atomic
from taunav.perception import (
    FeatureTracker,
    RoiLayout,
    TauFilterConfig,
    TrackerConfig,
    tau_from_flow,
)
from taunav.sim import CameraConfig, RobotConfig, RobotModel, make
from taunav.sim.camera import Renderer, geometric_tau_s, project_points
from taunav.sim.world import Pose2D, Surface, Texture, TextureKind, Wall, World

if TYPE_CHECKING:
    from collections.abc import Callable, Sequence
    from pathlib import Path

    from taunav.types import FlowField

__all__ = [
    "DensityConfig",
    "DensitySamples",
    "PooledTaus",
    "PowerLawFit",
    "SizeSpread",
    "SpaTiming",
    "TttConfig",
    "TttPath",
    "TttRun",
    "bernoulli_corridor",
    "fit_power_law",
    "lagrangian_studies",
    "measure_density",
    "pipeline_min_features",
    "pool_sense_phases",
    "pool_windows",
    "relative_error",
    "simulate_ttt",
    "spread_by_size",
    "with_sense_phases",
]

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]
BoolArray = npt.NDArray[np.bool_]

#: Thesis 3.2.1: "alpha = 0.4 s and beta = 0.25 s"; "the ratio alpha / beta close to 1.5".
THESIS_ALPHA_S: Final = 0.4
THESIS_BETA_S: Final = 0.25
THESIS_RATIO: Final = 1.5
#: Below this many samples a sense phase (or window) gives no pooled value.
_MIN_POOLED: Final = 3
_FRAME_EPS: Final = 1e-9


def _number(owner: str, name: str, value: object, *, low: float, low_open: bool = True) -> float:
    number = math.nan
    if not isinstance(value, bool) and isinstance(value, int | float | np.integer | np.floating):
        number = float(value)
    ok = math.isfinite(number) and (number > low if low_open else number >= low)
    if not ok:
        bound = f"> {low:g}" if low_open else f">= {low:g}"
        msg = f"{owner}.{name}: expected a finite number {bound}, got {value!r}"
        raise ConfigError(msg)
    return number


def _count(owner: str, name: str, value: object, *, low: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < low:
        msg = f"{owner}.{name}: expected an integer >= {low}, got {value!r}"
        raise ConfigError(msg)
    return int(value)


def _check_components(owner: str, camera: object, tracker: object) -> None:
    # Typed object: configs are built from untyped data too.
    if not isinstance(camera, CameraConfig):
        msg = f"{owner}.camera: expected a CameraConfig, got {camera!r}"
        raise ConfigError(msg)
    if not isinstance(tracker, TrackerConfig):
        msg = f"{owner}.tracker: expected a TrackerConfig, got {tracker!r}"
        raise ConfigError(msg)


def _fraction(owner: str, name: str, value: object) -> float:
    number = _number(owner, name, value, low=0.0, low_open=False)
    if number >= 0.5:
        msg = f"{owner}.{name}: expected a fraction in [0, 0.5), got {value!r}"
        raise ConfigError(msg)
    return number


# --- TTT study: configuration -------------------------------------------------------------------


class TttPath(Enum):
    """The three trajectories of thesis 3.2.1 (the feature is on the left wall)."""

    STRAIGHT = "straight"
    RIGHT = "right"
    LEFT = "left"

    @property
    def turn_sign(self) -> int:
        """Sign of the yaw rate: 0, -1 (right, clockwise) or +1 (left, counter-clockwise)."""
        return {TttPath.STRAIGHT: 0, TttPath.RIGHT: -1, TttPath.LEFT: 1}[self]


@dataclass(frozen=True, kw_only=True)
class SpaTiming:
    """Durations of the Sense-Perceive-Act cycle (Algorithm 1).

    Attributes:
        alpha_s: Sense phase (straight), seconds, > 0.
        beta_s: Act phase (turning), seconds, > 0.
    """

    alpha_s: float = THESIS_ALPHA_S
    beta_s: float = THESIS_BETA_S

    def __post_init__(self) -> None:
        for name in ("alpha_s", "beta_s"):
            object.__setattr__(self, name, _number("SpaTiming", name, getattr(self, name), low=0))

    @property
    def ratio(self) -> float:
        """Alpha / beta, the ratio the thesis tunes (best ~1.5)."""
        return self.alpha_s / self.beta_s

    def frames(self, rate_hz: float) -> tuple[int, int]:
        """Frames per sense and per act phase at a camera rate.

        As :class:`taunav.control.spa.SpaController`, a phase lasts until the first frame at
        least its duration after its start: ceil(duration * rate) frames, at least one.
        """
        return (
            max(1, math.ceil(self.alpha_s * rate_hz - _FRAME_EPS)),
            max(1, math.ceil(self.beta_s * rate_hz - _FRAME_EPS)),
        )


def _default_tracker() -> TrackerConfig:
    # One strip topped up every frame: the scene holds one small box, so the default three
    # strips would re-detect two empty strips on every frame for nothing.
    return TrackerConfig(max_features=(60,), redetect_fraction=1.0)


@dataclass(frozen=True, kw_only=True)
class TttConfig:
    """Parameters of the TTT study (thesis 3.2.1).

    Attributes:
        world: World id or path; default the bundled ``ttt-single-feature``.
        feature_m: World point (x, y, z) of the studied feature, metres.
        speed_mps: Forward speed v (thesis: 0.5 m/s), > 0.
        turn_rate_radps: |u| of the turning paths, rad/s, > 0 (not printed in the thesis).
        duration_s: Longest track, seconds.
        camera: The camera (default MYNT EYE S1030: 752x480, 122 deg, 60 Hz).
        tracker: Feature tracker options.
        gate_px: A tracked feature farther than this from the feature's projection is not it.
        edge_margin_px: The track ends when the projection comes this close to the border.
        trim_fraction: Trim of the pooled mean at each end (thesis 5.2: 0.15).
        seed: Episode seed.
    """

    world: str = "ttt-single-feature"
    feature_m: tuple[float, float, float] = (-1.4995, 3.85, 0.8)
    speed_mps: float = 0.5
    turn_rate_radps: float = 0.1
    duration_s: float = 6.0
    camera: CameraConfig = field(default_factory=CameraConfig)
    tracker: TrackerConfig = field(default_factory=_default_tracker)
    gate_px: float = 4.0
    edge_margin_px: float = 8.0
    trim_fraction: float = 0.15
    seed: int = 0

    def __post_init__(self) -> None:
        point = tuple(self.feature_m)
        if len(point) != 3:
            msg = f"TttConfig.feature_m: expected (x, y, z) in metres, got {self.feature_m!r}"
            raise ConfigError(msg)
        coords = tuple(_number("TttConfig", "feature_m", v, low=-math.inf) for v in point)
        object.__setattr__(self, "feature_m", coords)
        for name in ("speed_mps", "turn_rate_radps", "duration_s", "gate_px"):
            value = _number("TttConfig", name, getattr(self, name), low=0.0)
            object.__setattr__(self, name, value)
        margin = _number("TttConfig", "edge_margin_px", self.edge_margin_px, low=0, low_open=False)
        object.__setattr__(self, "edge_margin_px", margin)
        fraction = _fraction("TttConfig", "trim_fraction", self.trim_fraction)
        object.__setattr__(self, "trim_fraction", fraction)
        object.__setattr__(self, "seed", _count("TttConfig", "seed", self.seed, low=0))
        _check_components("TttConfig", self.camera, self.tracker)

    @classmethod
    def fast(cls) -> TttConfig:
        """A cheaper study for CI: tracks of at most 3 s (the camera stays the default).

        Half resolution would be cheaper still, but there the feature is a few pixels wide and
        its per-frame tau is several times noisier, which changes what the study shows.
        """
        return cls(duration_s=3.0)


# --- TTT study: simulation ----------------------------------------------------------------------


@dataclass(frozen=True)
class TttRun:
    """One drive past the feature, one entry per flow field (frames 1..K of the episode).

    Attributes:
        path: Which trajectory.
        spa: The cycle's timing, or None for the continuous path.
        t_s: Shape (K,), stamp of the field's (current) frame, seconds.
        x_m: Shape (K,), robot x at that frame, world frame.
        y_m: Shape (K,), robot y.
        theta_rad: Shape (K,), heading, counter-clockwise from +x.
        yaw_rate_radps: Shape (K,), the yaw rate commanded over the field's flow interval.
        geometric_tau_s: Shape (K,), eq. 3.2 at the feature's world point, seconds, > 0.
        perceived_tau_s: Shape (K,), |tau| of the tracked feature (eq. 3.7), seconds; NaN
            where no tracked feature lies within the gate.
        sense_index: Shape (K,), index of the sense phase the field is pooled into; -1 where
            it is not pooled (act phases, a sense phase's first field, and every field of a
            continuous run).
        offset_px: Shape (K,), distance of the tracked feature from the exact projection,
            pixels; NaN where none.
    """

    path: TttPath
    spa: SpaTiming | None
    t_s: FloatArray
    x_m: FloatArray
    y_m: FloatArray
    theta_rad: FloatArray
    yaw_rate_radps: FloatArray
    geometric_tau_s: FloatArray
    perceived_tau_s: FloatArray
    sense_index: IntArray
    offset_px: FloatArray

    @property
    def size(self) -> int:
        """Number of flow fields K."""
        return int(self.t_s.size)


def _ideal_unicycle(speed_mps: float) -> RobotConfig:
    # Eq. 3.1 as the thesis's section 3.1 states it: the commanded (v, u) applies at once, so
    # a sense phase is straight from its first physics step.
    return RobotConfig(
        model=RobotModel.UNICYCLE,
        speed_mps=speed_mps,
        max_accel_mps2=math.inf,
        max_yaw_accel_radps2=math.inf,
    )


def _schedule(
    path: TttPath, spa: SpaTiming | None, *, turn_rate_radps: float, rate_hz: float
) -> Callable[[int], tuple[float, int]]:
    """Yaw rate of step k (frame k -> k + 1) and its sense phase index (-1 if not sensing)."""
    rate = path.turn_sign * turn_rate_radps
    if spa is None:
        return lambda _k: (rate, -1)
    n_sense, n_act = spa.frames(rate_hz)
    cycle = n_sense + n_act
    act_rate = rate * cycle / n_act  # same mean heading rate as the continuous path

    def step(k: int) -> tuple[float, int]:
        phase, position = divmod(k, cycle)
        return (0.0, phase) if position < n_sense else (act_rate, -1)

    return step


def _nearest(field: FlowField, x_px: float, y_px: float, gate_px: float) -> int:
    if field.size == 0:
        return -1
    distance = np.hypot(field.x_px - x_px, field.y_px - y_px)
    index = int(np.argmin(distance))
    return index if distance[index] <= gate_px else -1


def simulate_ttt(
    path: TttPath, *, spa: SpaTiming | None = None, config: TttConfig | None = None
) -> TttRun:
    """Drive one path past the feature and measure its geometric and perceived tau.

    The robot is an ideal unicycle (eq. 3.1) at ``config.speed_mps``, starting at the world's
    start. Without ``spa`` it holds the path's yaw rate; with it, it senses straight for alpha
    and turns for beta (module docstring). For the straight path the two coincide except for
    the pooling (``sense_index``).

    Args:
        path: Straight, turning right or turning left.
        spa: Sense-Perceive-Act timing, or None for the continuous path.
        config: Study parameters; None = :class:`TttConfig` defaults.

    Returns:
        The run, one entry per flow field until the feature nears the image border, the
        duration ends or the robot touches a wall.

    Raises:
        ConfigError: If ``config`` or ``spa`` is not of the expected type.
    """
    given: object = TttConfig() if config is None else config  # untyped callers exist
    if not isinstance(given, TttConfig):
        msg = f"simulate_ttt config: expected a TttConfig, got {type(given).__name__}"
        raise ConfigError(msg)
    timing: object = spa
    if timing is not None and not isinstance(timing, SpaTiming):
        msg = f"simulate_ttt spa: expected a SpaTiming or None, got {type(timing).__name__}"
        raise ConfigError(msg)
    cfg = given
    camera = cfg.camera
    env = make(cfg.world, camera=camera, robot=_ideal_unicycle(cfg.speed_mps))
    tracker = FeatureTracker(config=cfg.tracker)
    principal = (camera.cx_px, camera.cy_px)  # the renderer's principal point, OpenCV pixels
    feature = np.asarray([cfg.feature_m], dtype=np.float64)
    schedule = _schedule(path, spa, turn_rate_radps=cfg.turn_rate_radps, rate_hz=camera.rate_hz)
    frame, info = env.reset(seed=cfg.seed)
    tracker.update(frame, info["stamp_s"])
    rows: list[tuple[float, ...]] = []
    sense: list[int] = []
    low_x, low_y = cfg.edge_margin_px, cfg.edge_margin_px
    high_x = camera.width_px - 1 - cfg.edge_margin_px
    high_y = camera.height_px - 1 - cfg.edge_margin_px
    for k in range(math.floor(cfg.duration_s * camera.rate_hz + _FRAME_EPS)):
        yaw_rate, phase = schedule(k)
        frame, terminated, truncated, info = env.step((cfg.speed_mps, yaw_rate))
        flow = tracker.update(frame, info["stamp_s"])
        pose = info["pose"]
        x_px, y_px, _depth = project_points(camera, pose, feature)
        col, row = float(x_px[0]), float(y_px[0])
        visible = math.isfinite(col) and low_x <= col <= high_x and low_y <= row <= high_y
        if terminated or not visible:
            break
        perceived = offset = math.nan
        if flow is not None:
            index = _nearest(flow, col, row, cfg.gate_px)
            taus = tau_from_flow(flow, principal_point_px=principal)
            if index >= 0 and taus.valid[index]:
                # tau_s holds the valid features only, in order: find this one's place.
                perceived = float(taus.tau_s[int(np.count_nonzero(taus.valid[:index]))])
                offset = math.hypot(flow.x_px[index] - col, flow.y_px[index] - row)
        geometric = float(geometric_tau_s(pose, cfg.speed_mps, feature)[0])
        rows.append(
            (
                info["stamp_s"],
                pose.x_m,
                pose.y_m,
                pose.theta_rad,
                yaw_rate,
                geometric,
                perceived,
                offset,
            )
        )
        sense.append(phase)
        if truncated:
            break
    table = np.asarray(rows, dtype=np.float64).reshape(-1, 8)
    return TttRun(
        path=path,
        spa=spa,
        t_s=table[:, 0].copy(),
        x_m=table[:, 1].copy(),
        y_m=table[:, 2].copy(),
        theta_rad=table[:, 3].copy(),
        yaw_rate_radps=table[:, 4].copy(),
        geometric_tau_s=table[:, 5].copy(),
        perceived_tau_s=table[:, 6].copy(),
        sense_index=np.asarray(sense, dtype=np.int64),
        offset_px=table[:, 7].copy(),
    )


def with_sense_phases(run: TttRun, spa: SpaTiming, *, rate_hz: float) -> TttRun:
    """A straight run relabelled with the sense phases of ``spa`` (no new simulation).

    On the straight path the cycle commands straight in both phases, so the frames are the
    continuous run's; only which fields are pooled changes.

    Raises:
        ConfigError: If the run turns anywhere (its frames would differ under the cycle).
    """
    if run.path is not TttPath.STRAIGHT or bool(np.any(run.yaw_rate_radps != 0.0)):
        msg = f"with_sense_phases: expected a straight run, got the {run.path.value} path"
        raise ConfigError(msg)
    rate = _number("with_sense_phases", "rate_hz", rate_hz, low=0.0)
    schedule = _schedule(run.path, spa, turn_rate_radps=1.0, rate_hz=rate)
    labels = np.asarray([schedule(k)[1] for k in range(run.size)], dtype=np.int64)
    return dataclasses.replace(run, spa=spa, sense_index=labels)


# --- TTT study: pooling and errors --------------------------------------------------------------


@dataclass(frozen=True)
class PooledTaus:
    """One pooled perceived tau per sense phase (or window) of a run.

    Attributes:
        t_start_s: Shape (P,), stamp of the first pooled field.
        t_end_s: Shape (P,), stamp of the last pooled field (the perceive step).
        perceived_tau_s: Shape (P,), trimmed mean of the perceived taus, seconds.
        geometric_tau_s: Shape (P,), mean geometric tau over the same fields, seconds.
        geometric_end_tau_s: Shape (P,), geometric tau at the perceive step, seconds.
        samples: Shape (P,), perceived taus pooled.
    """

    t_start_s: FloatArray
    t_end_s: FloatArray
    perceived_tau_s: FloatArray
    geometric_tau_s: FloatArray
    geometric_end_tau_s: FloatArray
    samples: IntArray

    @property
    def size(self) -> int:
        """Number of pooled values P."""
        return int(self.t_end_s.size)


def _pool(run: TttRun, labels: IntArray, *, trim_fraction: float, min_samples: int) -> PooledTaus:
    columns: list[list[float]] = [[], [], [], [], [], []]
    finite = np.isfinite(run.perceived_tau_s)
    for label in np.unique(labels[labels >= 0]):
        members = np.flatnonzero(labels == label)
        good = members[finite[members]]
        if good.size < min_samples:
            continue
        order = good[np.argsort(run.perceived_tau_s[good], kind="stable")]
        jump = int(trim_fraction * order.size)  # thesis Listing 5.1: int(f n) at each end
        kept = order[jump : order.size - jump]
        values = (
            run.t_s[members[0]],
            run.t_s[members[-1]],
            float(np.mean(run.perceived_tau_s[kept])),
            float(np.mean(run.geometric_tau_s[kept])),
            run.geometric_tau_s[members[-1]],
            float(kept.size),
        )
        for column, value in zip(columns, values, strict=True):
            column.append(float(value))
    arrays = [np.asarray(c, dtype=np.float64) for c in columns]
    return PooledTaus(
        t_start_s=arrays[0],
        t_end_s=arrays[1],
        perceived_tau_s=arrays[2],
        geometric_tau_s=arrays[3],
        geometric_end_tau_s=arrays[4],
        samples=arrays[5].astype(np.int64),
    )


def pool_sense_phases(
    run: TttRun, *, trim_fraction: float = 0.15, min_samples: int = _MIN_POOLED
) -> PooledTaus:
    """Pool each sense phase's perceived taus as Algorithm 1 does (``all_TTT``, thesis 5.2).

    The trimmed mean drops ``int(trim_fraction * n)`` samples at each end of the sorted taus;
    the geometric reference is the mean of eq. 3.2 over the fields that were kept.

    Args:
        run: A run with SPA (a continuous run has no sense phases and gives none).
        trim_fraction: In [0, 0.5).
        min_samples: Phases with fewer tracked samples give no value.

    Returns:
        One value per sense phase with enough samples, in time order.
    """
    fraction = _fraction("pool_sense_phases", "trim_fraction", trim_fraction)
    count = _count("pool_sense_phases", "min_samples", min_samples, low=1)
    return _pool(run, run.sense_index, trim_fraction=fraction, min_samples=count)


def pool_windows(
    run: TttRun,
    *,
    window_fields: int,
    trim_fraction: float = 0.15,
    min_samples: int = _MIN_POOLED,
) -> PooledTaus:
    """Pool consecutive windows of ``window_fields`` fields regardless of the motion.

    The control for :func:`pool_sense_phases`: the same averaging without the cycle, which
    separates what pooling alone gains from what sensing only on straight segments gains.
    """
    window = _count("pool_windows", "window_fields", window_fields, low=1)
    fraction = _fraction("pool_windows", "trim_fraction", trim_fraction)
    count = _count("pool_windows", "min_samples", min_samples, low=1)
    labels = np.arange(run.size, dtype=np.int64) // window
    return _pool(run, labels, trim_fraction=fraction, min_samples=count)


def relative_error(perceived_s: npt.ArrayLike, geometric_s: npt.ArrayLike) -> FloatArray:
    """|tau_perceived - tau_geometric| / tau_geometric where both are finite and tau_g > 0.

    Returns:
        Shape (M,), the errors of the valid pairs only (never NaN or inf).
    """
    perceived = np.asarray(perceived_s, dtype=np.float64).reshape(-1)
    geometric = np.asarray(geometric_s, dtype=np.float64).reshape(-1)
    if perceived.shape != geometric.shape:
        msg = f"relative_error: shapes differ: {perceived.shape} and {geometric.shape}"
        raise ConfigError(msg)
    ok = np.isfinite(perceived) & np.isfinite(geometric) & (geometric > 0.0)
    with np.errstate(over="ignore"):  # a huge difference overflows; it is dropped below
        out = np.abs(perceived[ok] - geometric[ok]) / geometric[ok]
    return np.asarray(out[np.isfinite(out)], dtype=np.float64)


def _held_errors(run: TttRun, pooled: PooledTaus) -> FloatArray:
    """Error of the latest pooled value (what the controller acts on) at every later field."""
    if pooled.size == 0:
        return np.empty(0)
    latest = np.searchsorted(pooled.t_end_s, run.t_s, side="right") - 1
    ok = latest >= 0
    return relative_error(pooled.perceived_tau_s[latest[ok]], run.geometric_tau_s[ok])


def _median(values: FloatArray) -> float:
    return float(np.median(values)) if values.size else math.nan


# --- Measured appendix A ------------------------------------------------------------------------


@dataclass(frozen=True, kw_only=True)
class DensityConfig:
    """Parameters of the measured appendix A.

    Attributes:
        densities: Bernoulli densities p of both walls, in (0, 1].
        half_width_m: Corridor half-width (the bundled corridor: 1.85 m).
        length_m: Corridor length.
        lateral_offset_m: Robot's x, right of the centre line (known offset), |x| < half-width.
        speed_mps: Forward speed, > 0.
        frames: Flow fields measured per density.
        skip_frames: Fields ignored at the start (the tracker's first detections).
        camera: The camera.
        tracker: Tracker options (default: the pipeline's default tracker).
        subset_sizes: Features per region n at which the region tau is measured.
        regions: Regions of the reference layout used (those that see the walls).
        trim_fraction: The pipeline's trim (thesis 5.2: 0.15).
        wrong_match_m: A track whose world point moves more than this between two frames is a
            wrong match.
        seed: Seed of the episode, the textures and the subset draws.
    """

    densities: tuple[float, ...] = (0.01, 0.02, 0.03, 0.05, 0.07, 0.10)
    half_width_m: float = 1.85
    length_m: float = 17.25
    lateral_offset_m: float = 0.4
    speed_mps: float = 0.5
    frames: int = 150
    skip_frames: int = 3
    camera: CameraConfig = field(default_factory=CameraConfig)
    tracker: TrackerConfig = field(default_factory=TrackerConfig)
    subset_sizes: tuple[int, ...] = (1, 2, 4, 8, 12, 16, 24, 32, 48, 64, 96, 128)
    regions: tuple[str, ...] = ("far_left", "left", "right", "far_right")
    trim_fraction: float = 0.15
    wrong_match_m: float = 0.02
    seed: int = 0

    def __post_init__(self) -> None:
        owner = "DensityConfig"
        densities = tuple(self.densities)
        if not densities or not all(
            0.0 < _number(owner, "densities", p, low=0.0) <= 1.0 for p in densities
        ):
            msg = f"{owner}.densities: expected probabilities in (0, 1], got {self.densities!r}"
            raise ConfigError(msg)
        object.__setattr__(self, "densities", tuple(float(p) for p in densities))
        for name in ("half_width_m", "length_m", "speed_mps", "wrong_match_m"):
            object.__setattr__(self, name, _number(owner, name, getattr(self, name), low=0.0))
        offset = _number(owner, "lateral_offset_m", self.lateral_offset_m, low=-math.inf)
        if abs(offset) >= self.half_width_m - 0.5:
            msg = (
                f"{owner}.lateral_offset_m: expected |offset| < half_width_m - 0.5 = "
                f"{self.half_width_m - 0.5:g} (room for the robot), got {self.lateral_offset_m!r}"
            )
            raise ConfigError(msg)
        object.__setattr__(self, "lateral_offset_m", offset)
        object.__setattr__(self, "frames", _count(owner, "frames", self.frames, low=1))
        object.__setattr__(
            self, "skip_frames", _count(owner, "skip_frames", self.skip_frames, low=0)
        )
        sizes = tuple(self.subset_sizes)
        if not sizes or sorted(set(sizes)) != list(sizes):
            msg = f"{owner}.subset_sizes: expected increasing distinct counts, got {sizes!r}"
            raise ConfigError(msg)
        object.__setattr__(
            self, "subset_sizes", tuple(_count(owner, "subset_sizes", n, low=1) for n in sizes)
        )
        names = RoiLayout.reference().names
        unknown = [r for r in self.regions if r not in names]
        if not self.regions or unknown:
            msg = f"{owner}.regions: expected names from {list(names)}, got {list(self.regions)}"
            raise ConfigError(msg)
        object.__setattr__(self, "regions", tuple(self.regions))
        fraction = _fraction(owner, "trim_fraction", self.trim_fraction)
        object.__setattr__(self, "trim_fraction", fraction)
        object.__setattr__(self, "seed", _count(owner, "seed", self.seed, low=0))
        _check_components(owner, self.camera, self.tracker)

    @classmethod
    def fast(cls) -> DensityConfig:
        """A cheaper study for CI: three densities, 40 fields each (same camera)."""
        return cls(densities=(0.01, 0.03, 0.10), frames=40)


def bernoulli_corridor(
    p: float,
    *,
    half_width_m: float = 1.85,
    length_m: float = 17.25,
    lateral_offset_m: float = 0.0,
    seed: int = 0,
) -> World:
    """A straight corridor along +y with Bernoulli walls of density p (thesis 4.3.1, fig. 4.2).

    Walls at x = -+half_width_m from y = -length/2 to +length/2, 2.5 m high, 0.08 m cells (as
    the bundled ``corridor``); plain floor, open sky; the robot starts 1 m inside the lower end
    at x = lateral_offset_m heading +y; no goal.

    Raises:
        WorldError: If the numbers make no valid world.
    """
    half = float(half_width_m)
    end = float(length_m) / 2.0

    def wall(x_m: float, texture_seed: int) -> Wall:
        texture = Texture(TextureKind.BERNOULLI, p=p, cell_m=0.08, seed=texture_seed)
        return Wall(points=((x_m, -end), (x_m, end)), texture=texture)

    return World(
        name=f"bernoulli-corridor-p{p:g}",
        description=f"Straight corridor, Bernoulli walls p={p:g} (measured appendix A)",
        start=Pose2D(float(lateral_offset_m), -end + 1.0, math.pi / 2.0),
        walls=(wall(-half, 2 * seed + 1), wall(half, 2 * seed + 2)),
        floor=Surface(Texture(TextureKind.UNIFORM, gray=100)),
    )


@dataclass(frozen=True)
class DensitySamples:
    """Region tau errors of the measured appendix A, one row per (density, field, region, n).

    Attributes:
        density: Shape (M,), Bernoulli density p of the walls.
        region: Shape (M,), index into ``region_names``.
        field: Shape (M,), flow field index within its density's run.
        n_features: Shape (M,), features the region tau was computed from (n).
        n_region: Shape (M,), features the region held in that field (natural N).
        error: Shape (M,), (region tau - geometric region tau) / geometric region tau.
        full: Shape (M,), whether the row uses all of the region's features (n = N).
        region_names: Names of the regions.
        densities: Shape (D,), the densities, in order.
        wrong_match_fraction: Shape (D,), tracked features whose world point moved more than
            the threshold between frames.
        features_per_field: Shape (D,), mean wall features per flow field.
        feature_error_median: Shape (D,), median signed per-feature relative error (bias).
    """

    density: FloatArray
    region: IntArray
    field: IntArray
    n_features: IntArray
    n_region: IntArray
    error: FloatArray
    full: BoolArray
    region_names: tuple[str, ...]
    densities: FloatArray
    wrong_match_fraction: FloatArray
    features_per_field: FloatArray
    feature_error_median: FloatArray


def _trimmed_pair(
    perceived: FloatArray, geometric: FloatArray, fraction: float
) -> tuple[float, float]:
    """Trimmed mean of ``perceived`` and the mean of ``geometric`` over the same kept features."""
    order = np.argsort(perceived, kind="stable")
    jump = int(fraction * order.size)
    kept = order[jump : order.size - jump]
    return float(np.mean(perceived[kept])), float(np.mean(geometric[kept]))


_Row = tuple[float, int, int, int, int, float, bool]


def _region_rows(
    rng: np.random.Generator,
    *,
    member: BoolArray,
    perceived: FloatArray,
    geometric: FloatArray,
    density: float,
    field_index: int,
    region_rows: Sequence[int],
    cfg: DensityConfig,
) -> list[_Row]:
    """Region tau errors of one field: each subset size n < N, then the full set."""
    rows: list[_Row] = []
    for slot, row in enumerate(region_rows):
        inside = np.flatnonzero(member[row])
        total = int(inside.size)
        if total == 0:
            continue
        for n in [n for n in cfg.subset_sizes if n < total] + [total]:
            pick = inside if n == total else rng.choice(inside, size=n, replace=False)
            tau, geo = _trimmed_pair(perceived[pick], geometric[pick], cfg.trim_fraction)
            rows.append((density, slot, field_index, n, total, (tau - geo) / geo, n == total))
    return rows


@dataclass(frozen=True)
class _DensityRun:
    rows: list[_Row]
    wrong_match_fraction: float
    features_per_field: float
    feature_error_median: float


def _measure_one_density(
    cfg: DensityConfig, p: float, *, index: int, rng: np.random.Generator
) -> _DensityRun:
    camera = cfg.camera
    layout = RoiLayout.reference()
    region_rows = [layout.names.index(name) for name in cfg.regions]
    principal = (camera.cx_px, camera.cy_px)  # the renderer's principal point
    world = bernoulli_corridor(
        p,
        half_width_m=cfg.half_width_m,
        length_m=cfg.length_m,
        lateral_offset_m=cfg.lateral_offset_m,
        seed=cfg.seed * 100 + index,
    )
    renderer = Renderer(world, camera)
    env = make(world, camera=camera, robot=_ideal_unicycle(cfg.speed_mps), renderer=renderer)
    tracker = FeatureTracker(config=cfg.tracker)
    frame, info = env.reset(seed=cfg.seed)
    tracker.update(frame, info["stamp_s"])
    previous_pose = info["pose"]
    moved = tracked = 0
    rows: list[_Row] = []
    counts: list[int] = []
    feature_errors: list[FloatArray] = [np.empty(0)]
    for k in range(cfg.skip_frames + cfg.frames):
        frame, _terminated, _truncated, info = env.step((cfg.speed_mps, 0.0))
        flow = tracker.update(frame, info["stamp_s"])
        pose, before_pose = info["pose"], previous_pose
        previous_pose = pose
        if flow is None or k < cfg.skip_frames:
            continue
        taus = tau_from_flow(flow, principal_point_px=principal)
        x_px, y_px = flow.x_px[taus.valid], flow.y_px[taus.valid]
        hits = renderer.ray_hits(pose, x_px, y_px)
        # Where each feature was in the previous frame: a correct match sees one world point.
        before = renderer.ray_hits(
            before_pose,
            x_px - flow.vx_pxps[taus.valid] * flow.dt_s,
            y_px - flow.vy_pxps[taus.valid] * flow.dt_s,
        )
        on_wall = (hits.surface_id >= 0) & np.isfinite(hits.depth_m)
        both = on_wall & (before.surface_id >= 0) & np.isfinite(before.depth_m)
        jump = np.linalg.norm(hits.points_m[both] - before.points_m[both], axis=1)
        moved += int(np.count_nonzero(jump > cfg.wrong_match_m))
        tracked += int(np.count_nonzero(both))
        perceived = taus.tau_s[on_wall]
        geometric = geometric_tau_s(pose, cfg.speed_mps, hits.points_m[on_wall].reshape(-1, 3))
        counts.append(int(perceived.size))
        feature_errors.append((perceived - geometric) / geometric)
        member = layout.membership(
            x_px[on_wall], y_px[on_wall], width_px=camera.width_px, height_px=camera.height_px
        )
        rows += _region_rows(
            rng,
            member=member,
            perceived=perceived,
            geometric=geometric,
            density=p,
            field_index=k,
            region_rows=region_rows,
            cfg=cfg,
        )
    return _DensityRun(
        rows=rows,
        wrong_match_fraction=moved / tracked if tracked else math.nan,
        features_per_field=float(np.mean(counts)) if counts else 0.0,
        feature_error_median=_median(np.concatenate(feature_errors)),
    )


def measure_density(config: DensityConfig | None = None) -> DensitySamples:
    """Measure region tau errors against the number of features (module docstring).

    Per density: the corridor of :func:`bernoulli_corridor` at the configured offset, driven
    straight; every tracked feature on a wall gets its perceived |tau| (eq. 3.7, principal
    point = the camera's) and eq. 3.2 at its exact world point. For each field and region with
    N features, one random subset of each size n < N and the full set give a region tau (the
    pipeline's trimmed mean) and its geometric reference (the mean of eq. 3.2 over the
    features the trim kept). Subsets are drawn from ``numpy.random.default_rng(config.seed)``.

    Args:
        config: Parameters; None = :class:`DensityConfig` defaults.

    Returns:
        The samples.

    Raises:
        ConfigError: If ``config`` is not a DensityConfig.
    """
    given: object = DensityConfig() if config is None else config  # untyped callers exist
    if not isinstance(given, DensityConfig):
        msg = f"measure_density config: expected a DensityConfig, got {type(given).__name__}"
        raise ConfigError(msg)
    cfg = given
    rng = np.random.default_rng(cfg.seed)
    runs = [
        _measure_one_density(cfg, p, index=index, rng=rng) for index, p in enumerate(cfg.densities)
    ]
    rows = [row for run in runs for row in run.rows]
    table: list[tuple[Any, ...]] = list(zip(*rows, strict=True)) if rows else [()] * 7
    return DensitySamples(
        density=np.asarray(table[0], dtype=np.float64),
        region=np.asarray(table[1], dtype=np.int64),
        field=np.asarray(table[2], dtype=np.int64),
        n_features=np.asarray(table[3], dtype=np.int64),
        n_region=np.asarray(table[4], dtype=np.int64),
        error=np.asarray(table[5], dtype=np.float64),
        full=np.asarray(table[6], dtype=np.bool_),
        region_names=cfg.regions,
        densities=np.asarray(cfg.densities, dtype=np.float64),
        wrong_match_fraction=np.asarray([r.wrong_match_fraction for r in runs]),
        features_per_field=np.asarray([r.features_per_field for r in runs]),
        feature_error_median=np.asarray([r.feature_error_median for r in runs]),
    )


@dataclass(frozen=True)
class SizeSpread:
    """Spread of the region tau error per (density, n): the rows of :func:`spread_by_size`.

    Attributes:
        density: Shape (S,).
        n_features: Shape (S,).
        spread: Shape (S,), root mean square of the error about its mean per region (so the
            systematic part of each region is not counted), relative.
        rms: Shape (S,), root mean square of the error itself, relative.
        robust: Shape (S,), half the central 68.27 % range of the error about each region's
            median: the standard deviation for normal errors, blind to rare outliers.
        samples: Shape (S,), rows behind each value.
    """

    density: FloatArray
    n_features: IntArray
    spread: FloatArray
    rms: FloatArray
    robust: FloatArray
    samples: IntArray


def spread_by_size(samples: DensitySamples, *, min_samples: int = 20) -> SizeSpread:
    """Spread of the region tau error for each density and subset size n (subsets only).

    Rows that use a region's full feature set are left out unless n is one of the subset
    sizes, so every n is a fixed count, not a mixture.

    Args:
        samples: From :func:`measure_density`.
        min_samples: (density, n) groups with fewer rows are dropped.

    Returns:
        One row per kept group, ordered by density then n.
    """
    count = _count("spread_by_size", "min_samples", min_samples, low=2)
    out: list[tuple[float, int, float, float, float, int]] = []
    sizes = np.unique(samples.n_features[~samples.full])
    use = ~samples.full | np.isin(samples.n_features, sizes)
    for p in samples.densities:
        for n in sizes:
            group = use & (samples.density == p) & (samples.n_features == n)
            if np.count_nonzero(group) < count:
                continue
            errors = samples.error[group]
            regions = samples.region[group]
            centred = errors.copy()
            about_median = errors.copy()
            for region in np.unique(regions):
                mine = regions == region
                centred[mine] -= np.mean(errors[mine])
                about_median[mine] -= np.median(errors[mine])
            low, high = np.percentile(about_median, [15.865, 84.135])
            out.append(
                (
                    float(p),
                    int(n),
                    float(np.sqrt(np.mean(centred**2))),
                    float(np.sqrt(np.mean(errors**2))),
                    float(high - low) / 2.0,
                    int(errors.size),
                )
            )
    table: list[tuple[Any, ...]] = list(zip(*out, strict=True)) if out else [()] * 6
    return SizeSpread(
        density=np.asarray(table[0], dtype=np.float64),
        n_features=np.asarray(table[1], dtype=np.int64),
        spread=np.asarray(table[2], dtype=np.float64),
        rms=np.asarray(table[3], dtype=np.float64),
        robust=np.asarray(table[4], dtype=np.float64),
        samples=np.asarray(table[5], dtype=np.int64),
    )


@dataclass(frozen=True)
class PowerLawFit:
    """log y = a_g + m log n, least squares with one intercept per group.

    Attributes:
        slope: m.
        slope_stderr: Standard error of m (0 when the fit is exact or has no residual dof).
        intercepts: Shape (G,), a_g per group, in the order of ``groups``.
        groups: Shape (G,), the distinct group labels.
    """

    slope: float
    slope_stderr: float
    intercepts: FloatArray
    groups: FloatArray

    def predict(self, n: npt.ArrayLike, group: float) -> FloatArray:
        """exp(a_group) n^m."""
        where = np.flatnonzero(self.groups == group)
        if where.size == 0:
            msg = f"PowerLawFit.predict: unknown group {group!r}; fitted: {self.groups.tolist()}"
            raise ConfigError(msg)
        counts = np.asarray(n, dtype=np.float64)
        return np.asarray(np.exp(self.intercepts[where[0]]) * counts**self.slope)


def fit_power_law(
    n: npt.ArrayLike, y: npt.ArrayLike, *, groups: npt.ArrayLike | None = None
) -> PowerLawFit:
    """Fit y = c_g n^m on log-log axes, a common exponent m and one scale per group.

    Args:
        n: Shape (K,), positive.
        y: Shape (K,), positive.
        groups: Shape (K,) labels (e.g. the density); None = one group.

    Returns:
        The fit.

    Raises:
        ConfigError: If shapes differ, a value is not positive and finite, or there are fewer
            points than parameters.
    """
    x = np.asarray(n, dtype=np.float64).reshape(-1)
    values = np.asarray(y, dtype=np.float64).reshape(-1)
    labels = np.zeros_like(x) if groups is None else np.asarray(groups, dtype=np.float64)
    labels = labels.reshape(-1)
    if not x.shape == values.shape == labels.shape:
        msg = (
            f"fit_power_law: n, y, groups shapes differ: {x.shape}, {values.shape}, {labels.shape}"
        )
        raise ConfigError(msg)
    good = np.isfinite(x) & np.isfinite(values) & (x > 0.0) & (values > 0.0)
    if not bool(np.all(good)):
        msg = "fit_power_law: expected positive finite n and y"
        raise ConfigError(msg)
    distinct = np.unique(labels)
    if x.size < distinct.size + 1 or np.unique(x).size < 2:
        msg = (
            f"fit_power_law: {x.size} points and {np.unique(x).size} distinct n cannot fit a "
            f"slope and {distinct.size} intercepts"
        )
        raise ConfigError(msg)
    design = np.column_stack([np.log(x)] + [(labels == g).astype(np.float64) for g in distinct])
    target = np.log(values)
    coef, _res, _rank, _sv = np.linalg.lstsq(design, target, rcond=None)
    dof = x.size - design.shape[1]
    stderr = 0.0
    if dof > 0:
        residual = target - design @ coef
        sigma2 = float(residual @ residual) / dof
        covariance = sigma2 * np.linalg.pinv(design.T @ design)
        stderr = math.sqrt(max(float(covariance[0, 0]), 0.0))
    return PowerLawFit(
        slope=float(coef[0]),
        slope_stderr=stderr,
        intercepts=np.asarray(coef[1:], dtype=np.float64),
        groups=distinct,
    )


# --- Figures ------------------------------------------------------------------------------------

_COLOURS: Final = {
    TttPath.STRAIGHT: "tab:blue",
    TttPath.RIGHT: "tab:orange",
    TttPath.LEFT: "tab:green",
}


def _figure(ncols: int, *, title: str, caption: str, width_in: float = 5.0) -> Any:
    from matplotlib.figure import Figure  # noqa: PLC0415  (heavy; only when drawing)

    fig = Figure(figsize=(width_in * ncols, 4.4), layout="constrained")
    fig.suptitle(title, fontsize=12)
    fig.supxlabel(caption, fontsize=8, wrap=True)
    return fig


def _save(fig: Any, path: Path) -> None:
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=110, metadata={"Software": None})
    write_bytes_atomic(path, buffer.getvalue())


def _smooth(t_s: FloatArray, values: FloatArray, *, window: int) -> tuple[FloatArray, FloatArray]:
    """Moving median of the finite samples (the thesis's 'interpolation functions')."""
    ok = np.isfinite(values)
    t, v = t_s[ok], values[ok]
    if v.size < window:
        return t, v
    windows = np.lib.stride_tricks.sliding_window_view(v, window)
    half = window // 2
    return t[half : half + windows.shape[0]], np.median(windows, axis=1)


@dataclass(frozen=True)
class _LowerTest:
    p_value: float
    text: str


def _lower_test(inside: list[FloatArray], outside: list[FloatArray]) -> _LowerTest:
    """One-sided Mann-Whitney U: are the errors ``inside`` lower than ``outside``?"""
    from scipy import stats  # noqa: PLC0415  (only this study needs it)

    a = np.concatenate(inside) if inside else np.empty(0)
    b = np.concatenate(outside) if outside else np.empty(0)
    if a.size < 3 or b.size < 3:
        return _LowerTest(math.nan, f"too few sense phases to compare ({a.size} vs {b.size})")
    p_value = float(stats.mannwhitneyu(a, b, alternative="less").pvalue)
    return _LowerTest(
        p_value,
        f"median {_pct(_median(a))} ({a.size} phases) vs {_pct(_median(b))} ({b.size} phases), "
        f"one-sided p = {p_value:.3g}",
    )


def _argmin_cell(values: FloatArray) -> tuple[int, int]:
    """Row and column of the smallest finite value (NaN cells never win; (0, 0) if none)."""
    filled = np.where(np.isfinite(values), values, np.inf)
    row, column = np.unravel_index(int(np.argmin(filled)), values.shape)
    return int(row), int(column)


def _correlation(a: FloatArray, b: FloatArray) -> float:
    """Pearson correlation over the pairs where both are finite; NaN if undefined."""
    ok = np.isfinite(a) & np.isfinite(b)
    if np.count_nonzero(ok) < 3 or np.std(a[ok]) == 0.0 or np.std(b[ok]) == 0.0:
        return math.nan
    return float(np.asarray(np.corrcoef(a[ok], b[ok]))[0, 1])


def _pct(value: float) -> str:
    return "n/a" if not math.isfinite(value) else f"{100.0 * value:.1f}%"


def _verdict(ok: bool) -> Verdict:  # noqa: FBT001  (a predicate turned into a verdict)
    return Verdict.AGREE if ok else Verdict.DISAGREE


# --- The studies --------------------------------------------------------------------------------

_PATHS: Final = (TttPath.STRAIGHT, TttPath.RIGHT, TttPath.LEFT)
_TURNING: Final = (TttPath.RIGHT, TttPath.LEFT)
#: ttt-alpha-beta grid (thesis 3.2.1 ranges: alpha 0.1-0.8 s, beta 0.1-0.5 s).
_GRID_ALPHA_S: Final = (0.1, 0.2, 0.4, 0.6, 0.8)
_GRID_BETA_S: Final = (0.1, 0.25, 0.5)
_GRID_ALPHA_FAST_S: Final = (0.2, 0.4)
_GRID_BETA_FAST_S: Final = (0.25,)
_GRID_DURATION_S: Final = 3.0
#: "Best near 1.5" is read as: errors with alpha/beta in the band are lower than outside it.
_SIGNIFICANCE: Final = 0.05
#: Verdict thresholds, stated in the claims.
_SIMILAR_MAX: Final = 0.10  # "quite similar": median error below 10 %
_DIFFERS_MIN: Final = 0.25  # "differs a lot": median error of at least 25 %
_GREAT_MIN: Final = 0.5  # "a great improvement": at least halves the error
_RATIO_FACTOR: Final = 1.5  # "close to 1.5": within a factor 1.5 (1.0 - 2.25)
_SLOPE_TOLERANCE: Final = 0.15
#: A single-feature relative error above this is far outside any normal model's reach.
_HEAVY_TAIL: Final = 5.0


class _Session:
    """The Lagrangian studies with a memo of their simulations, shared by the studies."""

    def __init__(self) -> None:
        self._runs: dict[tuple[TttPath, SpaTiming | None, TttConfig], TttRun] = {}
        self._density: dict[bool, DensitySamples] = {}

    # -- shared simulations ----------------------------------------------------------------

    @staticmethod
    def ttt_config(*, fast: bool) -> TttConfig:
        return TttConfig.fast() if fast else TttConfig()

    def run(
        self, path: TttPath, spa: SpaTiming | None, *, fast: bool, config: TttConfig | None = None
    ) -> TttRun:
        config = self.ttt_config(fast=fast) if config is None else config
        key = (path, spa, config)
        if key not in self._runs:
            if path is TttPath.STRAIGHT and spa is not None:
                # The cycle never turns on the straight path: the frames are those of the
                # continuous run, only the pooling differs (tests pin the equality).
                base = self.run(path, None, fast=fast, config=config)
                self._runs[key] = with_sense_phases(base, spa, rate_hz=config.camera.rate_hz)
            else:
                self._runs[key] = simulate_ttt(path, spa=spa, config=config)
        return self._runs[key]

    def density(self, *, fast: bool) -> DensitySamples:
        if fast not in self._density:
            config = DensityConfig.fast() if fast else DensityConfig()
            self._density[fast] = measure_density(config)
        return self._density[fast]

    def _continuous(self, *, fast: bool) -> dict[TttPath, TttRun]:
        return {path: self.run(path, None, fast=fast) for path in _PATHS}

    def _caption(self, *, fast: bool) -> str:
        cfg = self.ttt_config(fast=fast)
        cam = cfg.camera
        return (
            f"World ttt-single-feature; feature = box corner {cfg.feature_m} m on the left "
            f"wall; ideal unicycle at v = {cfg.speed_mps:g} m/s, |u| = {cfg.turn_rate_radps:g} "
            f"rad/s on the turning paths (not printed in the thesis); camera {cam.width_px}x"
            f"{cam.height_px}, {cam.hfov_deg:g} deg, {cam.rate_hz:g} Hz; FeatureTracker (ORB + "
            "pyramidal LK), perceived |tau| = |p|/|p_dot| of the tracked feature nearest the "
            "corner's projection; geometric tau = eq. 3.2 at the corner."
        )

    # -- fig. 3.4 --------------------------------------------------------------------------

    def fig3_4(self, out_dir: Path, *, fast: bool) -> list[Claim]:
        runs = self._continuous(fast=fast)
        window = 15 if not fast else 9
        fig = _figure(
            2,
            title="Thesis fig. 3.4: geometric (left) and perceived (right) TTT, "
            "no Sense-Perceive-Act",
            caption=self._caption(fast=fast),
        )
        left, right = fig.subplots(1, 2, sharey=True)
        for path, run in runs.items():
            colour = _COLOURS[path]
            left.plot(run.t_s, run.geometric_tau_s, color=colour, label=path.value)
            right.plot(run.t_s, run.perceived_tau_s, ".", color=colour, markersize=2, alpha=0.35)
            t, smooth = _smooth(run.t_s, run.perceived_tau_s, window=window)
            right.plot(t, smooth, color=colour, label=f"{path.value} (moving median)")
        for ax, name in ((left, "geometric"), (right, "perceived")):
            ax.set_xlabel("t [s]")
            ax.set_ylabel(f"{name} tau [s]")
            ax.grid(visible=True, alpha=0.3)
            ax.legend(fontsize=7)
        _save(fig, out_dir / "fig3.4.png")

        errors = {p: relative_error(r.perceived_tau_s, r.geometric_tau_s) for p, r in runs.items()}
        med = {p: _median(e) for p, e in errors.items()}
        straight, turn_right = runs[TttPath.STRAIGHT], runs[TttPath.RIGHT]
        span = min(float(straight.t_s[-1]), float(turn_right.t_s[-1]))
        slopes = {}
        for path, run in ((TttPath.STRAIGHT, straight), (TttPath.RIGHT, turn_right)):
            inside = run.t_s <= span
            slopes[path] = float(np.polyfit(run.t_s[inside], run.geometric_tau_s[inside], 1)[0])
        corr = {
            path: _correlation(run.perceived_tau_s, run.geometric_tau_s)
            for path, run in runs.items()
        }
        tracked = {p: float(np.mean(np.isfinite(r.perceived_tau_s))) for p, r in runs.items()}
        per_path = "; ".join(
            f"{p.value}: {_pct(med[p])} over {r.size} frames ({r.t_s[-1]:.2f} s, feature tracked "
            f"in {100 * tracked[p]:.0f}%), correlation with geometric {corr[p]:.2f}"
            for p, r in runs.items()
        )
        return [
            Claim(
                "ttt-straight-similar",
                "ch. 3.2.1, fig. 3.4",
                "when moving forward, geometric and perceived TTT are quite similar",
                f"straight path: median relative error {_pct(med[TttPath.STRAIGHT])} per frame "
                f"(agree if below {_SIMILAR_MAX:.0%})",
                _verdict(med[TttPath.STRAIGHT] < _SIMILAR_MAX),
            ),
            Claim(
                "ttt-right-geometric-faster",
                "ch. 3.2.1, fig. 3.4",
                "when turning away from the feature (rightward), geometric TTT decreases faster "
                "than when moving forward",
                f"least-squares slope of geometric tau over the first {span:.2f} s: straight "
                f"{slopes[TttPath.STRAIGHT]:.3f} s/s, right {slopes[TttPath.RIGHT]:.3f} s/s",
                _verdict(slopes[TttPath.RIGHT] < slopes[TttPath.STRAIGHT]),
            ),
            Claim(
                "ttt-right-differs",
                "ch. 3.2.1, fig. 3.4",
                "when turning rightward, perceived TTT is very noisy and differs a lot from the "
                "geometric one",
                f"right path: median relative error {_pct(med[TttPath.RIGHT])} per frame (agree "
                f"if at least {_DIFFERS_MIN:.0%}); per path: {per_path}",
                _verdict(med[TttPath.RIGHT] >= _DIFFERS_MIN),
            ),
            Claim(
                "ttt-left-worse",
                "ch. 3.2.1, fig. 3.4",
                "turning towards the feature (leftward) is even worse than turning away: the two "
                "curves have nothing in common",
                f"median relative error left {_pct(med[TttPath.LEFT])} vs right "
                f"{_pct(med[TttPath.RIGHT])}; correlation of perceived with geometric tau: left "
                f"{corr[TttPath.LEFT]:.2f}, right {corr[TttPath.RIGHT]:.2f}, straight "
                f"{corr[TttPath.STRAIGHT]:.2f} (agree if the left error is the larger). The "
                "pipeline measures |tau| (thesis 5.2); turning left, the rotational flow opposes "
                "the expansion of a feature on the left, and the magnitude of the sum is what "
                "|tau| sees",
                _verdict(med[TttPath.LEFT] > med[TttPath.RIGHT]),
            ),
        ]

    # -- fig. 3.5 --------------------------------------------------------------------------

    def fig3_5(self, out_dir: Path, *, fast: bool) -> list[Claim]:
        runs = self._continuous(fast=fast)
        window = 15 if not fast else 9
        fig = _figure(
            3,
            title="Thesis fig. 3.5: geometric vs perceived TTT, no Sense-Perceive-Act",
            caption=self._caption(fast=fast),
            width_in=4.2,
        )
        axes = fig.subplots(1, 3, sharey=True)
        med = {}
        for ax, (path, run) in zip(axes, runs.items(), strict=True):
            med[path] = _median(relative_error(run.perceived_tau_s, run.geometric_tau_s))
            ax.plot(run.t_s, run.geometric_tau_s, color="black", label="geometric (eq. 3.2)")
            ax.plot(
                run.t_s,
                run.perceived_tau_s,
                ".",
                color=_COLOURS[path],
                markersize=2,
                alpha=0.4,
                label="perceived, per frame",
            )
            t, smooth = _smooth(run.t_s, run.perceived_tau_s, window=window)
            ax.plot(t, smooth, color=_COLOURS[path], label="perceived, moving median")
            ax.set_title(f"{path.value}: median error {_pct(med[path])}", fontsize=10)
            ax.set_xlabel("t [s]")
            ax.grid(visible=True, alpha=0.3)
            ax.legend(fontsize=7)
        axes[0].set_ylabel("tau [s]")
        _save(fig, out_dir / "fig3.5.png")
        straight = med[TttPath.STRAIGHT]
        worst = min(med[p] for p in _TURNING)
        return [
            Claim(
                "ttt-no-spa-turning",
                "ch. 3.2.1, fig. 3.5",
                "without Algorithm 1, perceived TTT is no proxy for the geometric one on the "
                "turning paths (a dictionary of motion primitives cannot be built on it)",
                f"median relative error per frame: straight {_pct(straight)}, right "
                f"{_pct(med[TttPath.RIGHT])}, left {_pct(med[TttPath.LEFT])} (agree if both "
                f"turning paths reach {_DIFFERS_MIN:.0%})",
                _verdict(worst >= _DIFFERS_MIN),
            )
        ]

    # -- fig. 3.6 --------------------------------------------------------------------------

    def fig3_6(self, out_dir: Path, *, fast: bool) -> list[Claim]:
        spa = SpaTiming()
        cfg = self.ttt_config(fast=fast)
        n_sense, n_act = spa.frames(cfg.camera.rate_hz)
        continuous = self._continuous(fast=fast)
        runs = {path: self.run(path, spa, fast=fast) for path in _PATHS}
        fig = _figure(
            3,
            title=f"Thesis fig. 3.6: geometric vs perceived TTT with "
            f"Sense-Perceive-Act (alpha = {spa.alpha_s:g} s, beta = {spa.beta_s:g} s)",
            caption=self._caption(fast=fast) + " Perceived: trimmed mean of each "
            "sense phase (Algorithm 1), drawn over the phase; grey: act phases.",
            width_in=4.2,
        )
        axes = fig.subplots(1, 3, sharey=True)
        before: list[FloatArray] = []
        after: list[FloatArray] = []
        pooled_only: list[FloatArray] = []
        lines = []
        for ax, path in zip(axes, _PATHS, strict=True):
            run, plain = runs[path], continuous[path]
            pooled = pool_sense_phases(run, trim_fraction=cfg.trim_fraction)
            err_spa = relative_error(pooled.perceived_tau_s, pooled.geometric_tau_s)
            err_plain = relative_error(plain.perceived_tau_s, plain.geometric_tau_s)
            windows = pool_windows(plain, window_fields=n_sense, trim_fraction=cfg.trim_fraction)
            err_windows = relative_error(windows.perceived_tau_s, windows.geometric_tau_s)
            before.append(err_plain)
            after.append(err_spa)
            pooled_only.append(err_windows)
            lines.append(
                f"{path.value}: {_pct(_median(err_plain))} -> {_pct(_median(err_spa))} "
                f"({pooled.size} sense phases; no-SPA pooled over {n_sense}-frame windows: "
                f"{_pct(_median(err_windows))})"
            )
            acting = run.sense_index < 0
            ax.fill_between(
                run.t_s,
                0,
                1,
                where=acting,
                color="0.85",
                step="pre",
                transform=ax.get_xaxis_transform(),
                linewidth=0,
            )
            ax.plot(run.t_s, run.geometric_tau_s, color="black", label="geometric (eq. 3.2)")
            sensed = ~acting
            ax.plot(
                run.t_s[sensed],
                run.perceived_tau_s[sensed],
                ".",
                color=_COLOURS[path],
                markersize=2,
                alpha=0.35,
                label="perceived, sense frames",
            )
            for i in range(pooled.size):
                ax.plot(
                    [pooled.t_start_s[i], pooled.t_end_s[i]],
                    [pooled.perceived_tau_s[i]] * 2,
                    color=_COLOURS[path],
                    linewidth=2.5,
                    label="perceived, pooled per sense phase" if i == 0 else None,
                )
            ax.set_title(
                f"{path.value}: median error {_pct(_median(err_plain))} -> "
                f"{_pct(_median(err_spa))}",
                fontsize=10,
            )
            ax.set_xlabel("t [s]")
            ax.grid(visible=True, alpha=0.3)
            ax.legend(fontsize=7)
        axes[0].set_ylabel("tau [s]")
        _save(fig, out_dir / "fig3.6.png")
        x = _median(np.concatenate(before))
        y = _median(np.concatenate(after))
        x_windows = _median(np.concatenate(pooled_only))
        x_turn = _median(np.concatenate(before[1:]))
        y_turn = _median(np.concatenate(after[1:]))
        change = (y - x) / x if x > 0 else math.nan
        change_turn = (y_turn - x_turn) / x_turn if x_turn > 0 else math.nan
        if y < x:
            sentence = (
                f"SPA reduces the median perceived-vs-geometric tau error from {_pct(x)} to "
                f"{_pct(y)} ({-100 * change:.0f}% lower)"
            )
        else:
            sentence = (
                f"SPA does not reduce the median perceived-vs-geometric tau error: {_pct(x)} "
                f"without, {_pct(y)} with ({100 * change:+.0f}%)"
            )
        measured = (
            f"{sentence}, over the three paths (no SPA: every frame; SPA: every sense phase's "
            f"pooled value vs the mean geometric tau of its frames; alpha = {spa.alpha_s:g} s "
            f"= {n_sense} frames, beta = {spa.beta_s:g} s = {n_act} frames). Turning paths "
            f"only: {_pct(x_turn)} -> {_pct(y_turn)} ({-100 * change_turn:.0f}% lower). Per "
            f"path: {'; '.join(lines)}. Pooling the continuous runs over the same windows "
            f"without the cycle gives {_pct(x_windows)}: the rest of the gain is from sensing "
            f"only on straight segments. Agree if the error at least halves on the turning "
            f"paths"
        )
        return [
            Claim(
                "ttt-spa",
                "ch. 3.2.1, fig. 3.6",
                "with Algorithm 1 (alpha = 0.4 s, beta = 0.25 s) a great improvement in the "
                "estimation of time-to-transit is made; perceived TTT becomes a justified proxy "
                "for the geometric one",
                measured,
                _verdict(y_turn <= (1.0 - _GREAT_MIN) * x_turn),
            )
        ]

    # -- alpha / beta sweep ----------------------------------------------------------------

    def ttt_alpha_beta(self, out_dir: Path, *, fast: bool) -> list[Claim]:
        base = self.ttt_config(fast=fast)
        # Tracks of at most 3 s keep the 15-cell sweep to about a minute; in fast mode this is
        # the base configuration, so the (0.4, 0.25) cell is fig. 3.6's run.
        cfg = dataclasses.replace(base, duration_s=min(base.duration_s, _GRID_DURATION_S))
        alphas = _GRID_ALPHA_FAST_S if fast else _GRID_ALPHA_S
        betas = _GRID_BETA_FAST_S if fast else _GRID_BETA_S
        window_err = np.full((len(alphas), len(betas)), math.nan)
        held_err = np.full_like(window_err, math.nan)
        cell_errors: dict[tuple[int, int], FloatArray] = {}
        for i, alpha in enumerate(alphas):
            for j, beta in enumerate(betas):
                spa = SpaTiming(alpha_s=alpha, beta_s=beta)
                errors, held = [], []
                for path in _TURNING:
                    run = self.run(path, spa, fast=fast, config=cfg)
                    pooled = pool_sense_phases(run, trim_fraction=cfg.trim_fraction)
                    errors.append(relative_error(pooled.perceived_tau_s, pooled.geometric_tau_s))
                    held.append(_held_errors(run, pooled))
                cell_errors[i, j] = np.concatenate(errors)
                window_err[i, j] = _median(cell_errors[i, j])
                held_err[i, j] = _median(np.concatenate(held))
        ratios = np.asarray([[a / b for b in betas] for a in alphas])
        best = _argmin_cell(window_err)
        best_held = _argmin_cell(held_err)
        best_ratio = float(ratios[best])
        best_held_ratio = float(ratios[best_held])
        thesis = (alphas.index(THESIS_ALPHA_S), betas.index(THESIS_BETA_S))
        rank = int(np.sum(window_err < window_err[thesis])) + 1
        per_ratio: dict[float, float] = {}
        for ratio, err in zip(ratios.ravel(), window_err.ravel(), strict=True):
            key = round(float(ratio), 3)
            per_ratio[key] = min(per_ratio.get(key, math.inf), float(err))
        continuous = [self.run(p, None, fast=fast, config=cfg) for p in _TURNING]
        no_spa = _median(
            np.concatenate(
                [relative_error(r.perceived_tau_s, r.geometric_tau_s) for r in continuous]
            )
        )

        _draw_grid(
            out_dir / "ttt-alpha-beta.png",
            alphas=alphas,
            betas=betas,
            window_err=window_err,
            held_err=held_err,
            ratios=ratios,
            no_spa=no_spa,
            caption=self._caption(fast=fast) + f" Tracks of at most {cfg.duration_s:g} s. "
            "Error: median over the right and left paths of |pooled perceived - mean "
            "geometric| / geometric per sense phase; 'held': the latest pooled value vs the "
            "geometric tau at every frame.",
        )

        low, high = THESIS_RATIO / _RATIO_FACTOR, THESIS_RATIO * _RATIO_FACTOR
        band = [low <= ratios[cell] <= high for cell in cell_errors]
        inside = [e for e, b in zip(cell_errors.values(), band, strict=True) if b]
        outside = [e for e, b in zip(cell_errors.values(), band, strict=True) if not b]
        test = _lower_test(inside, outside)
        listing = ", ".join(f"{r:g}: {_pct(e)}" for r, e in sorted(per_ratio.items()))
        return [
            Claim(
                "ttt-alpha-beta-best",
                "ch. 3.2.1",
                "the best results are obtained when alpha/beta is close to 1.5 (alpha = 0.4 s, "
                "beta = 0.25 s, v = 0.5 m/s)",
                f"grid alpha {list(alphas)} s x beta {list(betas)} s on the turning paths: "
                f"lowest median error {_pct(float(window_err[best]))} at alpha = "
                f"{alphas[best[0]]:g} s, beta = {betas[best[1]]:g} s (ratio {best_ratio:.3g}); "
                f"thesis's (0.4, 0.25) gives {_pct(float(window_err[thesis]))} (rank {rank} of "
                f"{window_err.size}); best error per ratio: {listing}; no SPA "
                f"{_pct(no_spa)}. Held-value error is lowest at ratio {best_held_ratio:.3g} "
                f"(alpha = {alphas[best_held[0]]:g} s, beta = {betas[best_held[1]]:g} s, "
                f"{_pct(float(held_err[best_held]))}). Sense phases with ratio in [{low:g}, "
                f"{high:g}] vs outside: {test.text}. Agree if the errors in that band are lower "
                f"than outside it (one-sided Mann-Whitney U, p < {_SIGNIFICANCE:g}); tracks of at "
                f"most {cfg.duration_s:g} s",
                _verdict(test.p_value < _SIGNIFICANCE),
            )
        ]

    # -- measured appendix A ---------------------------------------------------------------

    def fig_a_measured(self, out_dir: Path, *, fast: bool) -> list[Claim]:
        samples = self.density(fast=fast)
        config = DensityConfig.fast() if fast else DensityConfig()
        n_min = pipeline_min_features(TauFilterConfig())
        spread = spread_by_size(samples)
        inside = spread.n_features >= n_min
        fit = fit_power_law(
            spread.n_features[inside], spread.spread[inside], groups=spread.density[inside]
        )
        fit_robust = fit_power_law(
            spread.n_features[inside], spread.robust[inside], groups=spread.density[inside]
        )
        fit_all = fit_power_law(spread.n_features, spread.spread, groups=spread.density)
        cells, natural = _natural_cells(samples, min_features=n_min)
        _draw_density_figure(
            out_dir / "figA.meas.png",
            samples=samples,
            spread=spread,
            fit=fit,
            n_min=n_min,
            cells=cells,
            natural=natural,
            config=config,
        )
        return _density_claims(
            samples,
            spread=spread,
            fits=(fit, fit_robust, fit_all),
            n_min=n_min,
            natural=natural,
            config=config,
        )


def _draw_grid(
    path: Path,
    *,
    alphas: tuple[float, ...],
    betas: tuple[float, ...],
    window_err: FloatArray,
    held_err: FloatArray,
    ratios: FloatArray,
    no_spa: float,
    caption: str,
) -> None:
    fig = _figure(
        2,
        title="Sense-Perceive-Act timing: error per alpha and beta (turning paths)",
        caption=caption,
    )
    heat, scatter = fig.subplots(1, 2)
    image = heat.imshow(100 * window_err, origin="lower", cmap="viridis", aspect="auto")
    heat.set_xticks(range(len(betas)), [f"{b:g}" for b in betas])
    heat.set_yticks(range(len(alphas)), [f"{a:g}" for a in alphas])
    heat.set_xlabel("beta (act) [s]")
    heat.set_ylabel("alpha (sense) [s]")
    for i in range(len(alphas)):
        for j in range(len(betas)):
            heat.text(
                j,
                i,
                f"{100 * window_err[i, j]:.1f}",
                ha="center",
                va="center",
                fontsize=8,
                color="white",
            )
    fig.colorbar(image, ax=heat, label="median relative error [%]")
    order = np.argsort(ratios.ravel())
    scatter.plot(
        ratios.ravel()[order],
        100 * window_err.ravel()[order],
        "o",
        label="pooled vs geometric (sense phase)",
    )
    scatter.plot(
        ratios.ravel()[order],
        100 * held_err.ravel()[order],
        "s",
        alpha=0.7,
        label="held value vs geometric (every frame)",
    )
    scatter.axhline(100 * no_spa, color="grey", linestyle=":", label="no SPA, per frame")
    scatter.axvline(THESIS_RATIO, color="red", linestyle="--", label="thesis: alpha/beta ~ 1.5")
    scatter.set_xscale("log")
    ticks = sorted({round(float(r), 3) for r in ratios.ravel()} | {THESIS_RATIO})
    scatter.set_xticks(ticks, [f"{t:g}" for t in ticks], fontsize=7)
    scatter.minorticks_off()
    scatter.set_xlabel("alpha / beta")
    scatter.set_ylabel("median relative error [%]")
    scatter.grid(visible=True, alpha=0.3)
    scatter.legend(fontsize=7)
    _save(fig, path)


def pipeline_min_features(config: TauFilterConfig) -> int:
    """Smallest n from which on every region of n features gets a tau (thesis 5.2).

    A region needs ``min_count`` samples left after trimming ``int(f n)`` at each end; the
    count n - 2 int(f n) is not monotonic in n, so this is the n from which it never drops
    below ``min_count`` again (12 for the defaults f = 0.15, min_count = 10).
    """

    def kept(n: int) -> int:
        return n - 2 * int(config.trim_fraction * n)

    # From n >= min_count / (1 - 2 f) on, n - 2 int(f n) >= n (1 - 2 f) >= min_count.
    n = math.ceil(config.min_count / (1.0 - 2.0 * config.trim_fraction))
    while n > 1 and kept(n - 1) >= config.min_count:
        n -= 1
    return n


def _density_claims(
    samples: DensitySamples,
    *,
    spread: SizeSpread,
    fits: tuple[PowerLawFit, PowerLawFit, PowerLawFit],
    n_min: int,
    natural: PowerLawFit | None,
    config: DensityConfig,
) -> list[Claim]:
    fit, fit_robust, fit_all = fits
    sigma0 = spread.spread[spread.n_features == 1]
    sigma0_robust = spread.robust[spread.n_features == 1]
    singles = np.abs(samples.error[samples.n_features == 1])
    worst = float(np.max(singles)) if singles.size else math.nan
    natural_text = (
        f"; over each region's natural feature count (which the density varies, confounded "
        f"with where the features are) the RMS error has slope {natural.slope:.2f} +- "
        f"{natural.slope_stderr:.2f}"
        if natural is not None
        else ""
    )
    used = spread.n_features >= n_min
    measured = (
        f"spread (RMS about each region's mean) of the relative region tau error vs the number "
        f"of features n, fitted over n >= {n_min} (the fewest the pipeline reports a region tau "
        f"from: min_count 10 after the 15% trim) on {int(spread.samples[used].sum())} region "
        f"taus, {samples.densities.size} densities p = {samples.densities.tolist()}: slope "
        f"{fit.slope:.3f} +- {fit.slope_stderr:.3f}. Robust spread (central 68% half-range): "
        f"slope {fit_robust.slope:.3f} +- {fit_robust.slope_stderr:.3f}, shallower because "
        f"errors within one frame and region are partly shared and do not average out. Over "
        f"all n from 1 the RMS slope is {fit_all.slope:.3f}; single features: RMS "
        f"{_pct(_median(sigma0))}, robust {_pct(_median(sigma0_robust))} (median over p), "
        f"largest relative error {worst:.3g}"
        + (
            " - features with almost no flow, a heavy tail the normal model of fig. A.2 does "
            "not have, which the trim removes only from n = 7 on"
            if worst > _HEAVY_TAIL
            else ""
        )
        + natural_text
    )
    xi = samples.wrong_match_fraction
    counts = samples.features_per_field
    ok = np.isfinite(xi)
    grows = bool(ok.sum() >= 3 and _spearman(counts[ok], xi[ok]) > 0.5)
    bias = samples.feature_error_median
    return [
        Claim(
            "figA.meas-slope",
            "app. A, eps(N) (lines 1399-1428)",
            "the control error falls as 1/N: eps_Tb = 6 k sigma0^2 / N, eps_Sw = 3 k sigma0^2 / N "
            "(worst case +-3 sigma^2(N), sigma^2(N) = sigma0^2 / N)",
            f"{measured}; agree if the slope is within {_SLOPE_TOLERANCE} of -1",
            _verdict(abs(fit.slope + 1.0) <= _SLOPE_TOLERANCE),
            corrected=(
                f"+-3 sigma(N) = 3 sigma0 / sqrt(N): slope -1/2; measured {fit.slope:.3f} (agree "
                f"if within {_SLOPE_TOLERANCE} of -0.5)"
            ),
            corrected_verdict=_verdict(abs(fit.slope + 0.5) <= _SLOPE_TOLERANCE),
            erratum="E9",
        ),
        Claim(
            "figA.meas-unbiased",
            "app. A, fig. A.2",
            "a feature's perceived tau is a random variable with mean tau0, its geometric "
            "time-to-transit",
            "median signed per-feature relative error (perceived - geometric) / geometric: "
            + ", ".join(
                f"p = {p:g}: {100 * b:+.2f}%" for p, b in zip(samples.densities, bias, strict=True)
            )
            + " (agree if every |median| is below 2%)",
            _verdict(bool(np.all(np.abs(bias[np.isfinite(bias)]) < 0.02))),
        ),
        Claim(
            "figA.meas-wrong-matches",
            "app. A, fig. A.4",
            "the more features in a wall strip, the more likely a wrong match (xi(N) grows with N)",
            f"tracked features whose world point jumps by more than {config.wrong_match_m:g} m "
            "between frames: "
            + ", ".join(
                f"p = {p:g}: {100 * x:.3f}% of {n:.0f} features/frame"
                for p, x, n in zip(samples.densities, xi, counts, strict=True)
            )
            + " (agree if the rate rises with the feature count: Spearman rho > 0.5); this is "
            "the default tracker with its forward-backward check, on noise-free rendered frames",
            _verdict(grows),
        ),
    ]


def _natural_cells(
    samples: DensitySamples, *, min_features: int
) -> tuple[list[tuple[float, int, float, float]], PowerLawFit | None]:
    """RMS error of each region's full feature set per (density, region), and its power law.

    Only fields where the region holds at least ``min_features`` (those the pipeline reports)
    count; a (density, region) cell needs 5 of them.
    """
    cells: list[tuple[float, int, float, float]] = []
    for p in samples.densities:
        for region in range(len(samples.region_names)):
            group = (
                samples.full
                & (samples.density == p)
                & (samples.region == region)
                & (samples.n_region >= min_features)
            )
            if np.count_nonzero(group) >= 5:
                errors = samples.error[group]
                n_median = float(np.median(samples.n_region[group]))
                cells.append((float(p), region, n_median, float(np.sqrt(np.mean(errors**2)))))
    natural = None
    table = np.asarray(cells).reshape(-1, 4)
    # A slope needs more cells than intercepts and more than one feature count.
    if len(cells) > len(samples.region_names) + 1 and np.unique(table[:, 2]).size > 1:
        natural = fit_power_law(table[:, 2], table[:, 3], groups=table[:, 1])
    return cells, natural


def _draw_density_figure(
    path: Path,
    *,
    samples: DensitySamples,
    spread: SizeSpread,
    fit: PowerLawFit,
    n_min: int,
    cells: list[tuple[float, int, float, float]],
    natural: PowerLawFit | None,
    config: DensityConfig,
) -> None:
    fig = _figure(
        3,
        title="Measured appendix A: region tau error vs features per region",
        caption=f"Straight corridor, Bernoulli walls (0.08 m cells) at x = "
        f"+-{config.half_width_m:g} m, robot at x = {config.lateral_offset_m:g} m driving +y at "
        f"{config.speed_mps:g} m/s; camera {config.camera.width_px}x{config.camera.height_px}; "
        f"default FeatureTracker; regions {', '.join(config.regions)}; region tau = trimmed mean "
        "(15%) of n random features of the region, reference = mean of eq. 3.2 at their exact "
        f"world points. Spread = RMS about each region's mean; the fit uses n >= {n_min} (the "
        "pipeline reports no region tau from fewer; shaded).",
        width_in=4.4,
    )
    ax_n, ax_nat, ax_xi = fig.subplots(1, 3)
    colours = _density_colours(samples.densities)
    for p, colour in zip(samples.densities, colours, strict=True):
        mine = spread.density == p
        ax_n.loglog(
            spread.n_features[mine],
            spread.spread[mine],
            "o-",
            color=colour,
            markersize=3,
            linewidth=0.8,
            label=f"p = {p:g}",
        )
    ax_n.axvspan(0.8, n_min, color="0.9", zorder=0)
    n_axis = np.unique(spread.n_features[spread.n_features >= n_min]).astype(np.float64)
    if n_axis.size:
        anchor = float(np.exp(np.mean(fit.intercepts)))
        at_min = anchor * n_axis[0] ** fit.slope
        ax_n.loglog(
            n_axis,
            anchor * n_axis**fit.slope,
            "k-",
            linewidth=2,
            label=f"fit: slope {fit.slope:.2f}",
        )
        ax_n.loglog(n_axis, at_min * (n_axis / n_axis[0]) ** -0.5, "b--", label="1/sqrt(N) (E9)")
        ax_n.loglog(n_axis, at_min * (n_axis / n_axis[0]) ** -1.0, "r:", label="1/N (as printed)")
    ax_n.set_xlabel("features per region N")
    ax_n.set_ylabel("spread of relative region tau error")
    ax_n.grid(visible=True, which="both", alpha=0.3)
    ax_n.legend(fontsize=7)
    if cells:
        table = np.asarray(cells)
        for p, colour in zip(samples.densities, colours, strict=True):
            mine = table[:, 0] == p
            ax_nat.loglog(table[mine, 2], table[mine, 3], "o", color=colour, label=f"p = {p:g}")
    _plain_log_labels(ax_nat)
    ax_nat.set_xlabel("natural features per region (median)")
    ax_nat.set_ylabel("RMS relative region tau error")
    title = "each region's full feature set"
    if natural is not None:
        title += f": slope {natural.slope:.2f} (per-region intercepts)"
    ax_nat.set_title(title, fontsize=9)
    ax_nat.grid(visible=True, which="both", alpha=0.3)
    ax_nat.legend(fontsize=7)
    ax_xi.plot(samples.densities, 100 * samples.wrong_match_fraction, "o-")
    ax_xi.set_xlabel("Bernoulli density p")
    ax_xi.set_ylabel(f"wrong matches (world point jumps > {config.wrong_match_m:g} m) [%]")
    twin = ax_xi.twinx()
    twin.plot(samples.densities, samples.features_per_field, "s--", color="tab:orange")
    twin.set_ylabel("wall features per frame", color="tab:orange")
    ax_xi.grid(visible=True, alpha=0.3)
    _save(fig, path)


def _plain_log_labels(ax: Any) -> None:
    """Label log axes with plain numbers and no minor labels (they overlap on short ranges)."""
    from matplotlib.ticker import NullFormatter, ScalarFormatter  # noqa: PLC0415

    for axis in (ax.xaxis, ax.yaxis):
        axis.set_major_formatter(ScalarFormatter())
        axis.set_minor_formatter(NullFormatter())


def _density_colours(densities: FloatArray) -> list[Any]:
    from matplotlib import colormaps  # noqa: PLC0415  (heavy; only when drawing)

    cmap = colormaps["viridis"]
    positions = np.linspace(0.1, 0.9, densities.size)
    return [cmap(float(x)) for x in positions]


def _spearman(a: FloatArray, b: FloatArray) -> float:
    """Spearman's rank correlation (no ties expected; ties get arbitrary order)."""
    ra = np.argsort(np.argsort(a)).astype(np.float64)
    rb = np.argsort(np.argsort(b)).astype(np.float64)
    if np.std(ra) == 0.0 or np.std(rb) == 0.0:
        return 0.0
    return float(np.corrcoef(ra, rb)[0, 1])


def lagrangian_studies() -> tuple[Study, ...]:
    """The Lagrangian studies for ``taunav reproduce``, in thesis order.

    Ids: ``fig3.4``, ``fig3.5``, ``fig3.6`` (TTT study, ch. 3.2.1), ``ttt-alpha-beta`` (the
    alpha / beta sweep) and ``figA.meas`` (measured appendix A). They share one memo of
    simulations, so running several costs each simulation once; every call returns a fresh
    memo.
    """
    session = _Session()
    return (
        Study(
            "fig3.4",
            "Thesis fig. 3.4: geometric and perceived TTT of one feature, three paths, no SPA",
            session.fig3_4,
            ("fig3.4.png",),
        ),
        Study(
            "fig3.5",
            "Thesis fig. 3.5: geometric vs perceived TTT, no SPA",
            session.fig3_5,
            ("fig3.5.png",),
        ),
        Study(
            "fig3.6",
            "Thesis fig. 3.6: geometric vs perceived TTT with the Sense-Perceive-Act cycle",
            session.fig3_6,
            ("fig3.6.png",),
        ),
        Study(
            "ttt-alpha-beta",
            "Thesis 3.2.1: error per alpha/beta ratio of the SPA cycle",
            session.ttt_alpha_beta,
            ("ttt-alpha-beta.png",),
        ),
        Study(
            "figA.meas",
            "Appendix A measured: region tau error vs features per region",
            session.fig_a_measured,
            ("figA.meas.png",),
        ),
    )

"""The TTT study of thesis 3.2.1: one feature passed on three paths, with and without SPA.

One feature - the top of the wall-side edge of the small dark box of the bundled world
``ttt-single-feature`` - is passed on the left at v = 0.5 m/s on three paths: straight, turning
right (away from it) and turning left (towards it), at a constant yaw rate u = -+0.1 rad/s (the
thesis prints no rate). The simulator (:mod:`taunav.sim`) renders the frames and the real
perception pipeline measures them (:class:`~taunav.perception.FeatureTracker`: ORB + pyramidal
Lucas-Kanade, then :func:`~taunav.perception.tau_from_flow`). Each frame, the tracked feature
nearest to the feature's exact projection (within ``gate_px``) gives the perceived
|tau| = |p| / |p_dot| (eq. 3.7, thesis 5.2); the geometric tau is eq. 3.2 at the feature's world
point. A track ends when the feature comes within ``edge_margin_px`` of the image border or
after ``duration_s``.

With the Sense-Perceive-Act cycle (Algorithm 1), the same paths are segmented: straight sense
phases of alpha, then turning act phases of beta at the rate u (alpha + beta) / beta, so the
heading changes as on the continuous path. Which fields a sense phase pools is recorded per
field (:attr:`TttRun.sense_index`); :mod:`~taunav.experiments.reproduce.lagrangian.pooling`
pools them.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from enum import Enum
from typing import TYPE_CHECKING, Final

import numpy as np

from taunav.errors import ConfigError
from taunav.experiments.reproduce.lagrangian.common import (
    FloatArray,
    IntArray,
    check_components,
    check_count,
    check_fraction,
    check_number,
    ideal_unicycle,
)
from taunav.perception import FeatureTracker, TrackerConfig, tau_from_flow
from taunav.sim import CameraConfig, make
from taunav.sim.camera import project_points
from taunav.sim.ground_truth import geometric_tau_s

if TYPE_CHECKING:
    from collections.abc import Callable

    from taunav.types import FlowField

__all__ = [
    "PATHS",
    "THESIS_ALPHA_S",
    "THESIS_BETA_S",
    "THESIS_RATIO",
    "TURNING",
    "SpaTiming",
    "TttConfig",
    "TttPath",
    "TttRun",
    "simulate_ttt",
    "with_sense_phases",
]

#: Thesis 3.2.1: "alpha = 0.4 s and beta = 0.25 s"; "the ratio alpha / beta close to 1.5".
THESIS_ALPHA_S: Final = 0.4
THESIS_BETA_S: Final = 0.25
THESIS_RATIO: Final = 1.5
_FRAME_EPS: Final = 1e-9


class TttPath(Enum):
    """The three trajectories of thesis 3.2.1 (the feature is on the left wall)."""

    STRAIGHT = "straight"
    RIGHT = "right"
    LEFT = "left"

    @property
    def turn_sign(self) -> int:
        """Sign of the yaw rate: 0, -1 (right, clockwise) or +1 (left, counter-clockwise)."""
        return {TttPath.STRAIGHT: 0, TttPath.RIGHT: -1, TttPath.LEFT: 1}[self]


#: The three paths, in the order of the figures.
PATHS: Final = (TttPath.STRAIGHT, TttPath.RIGHT, TttPath.LEFT)
#: The paths that turn.
TURNING: Final = (TttPath.RIGHT, TttPath.LEFT)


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
            object.__setattr__(
                self, name, check_number("SpaTiming", name, getattr(self, name), low=0)
            )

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
        coords = tuple(check_number("TttConfig", "feature_m", v, low=-math.inf) for v in point)
        object.__setattr__(self, "feature_m", coords)
        for name in ("speed_mps", "turn_rate_radps", "duration_s", "gate_px"):
            value = check_number("TttConfig", name, getattr(self, name), low=0.0)
            object.__setattr__(self, name, value)
        margin = check_number(
            "TttConfig", "edge_margin_px", self.edge_margin_px, low=0, low_open=False
        )
        object.__setattr__(self, "edge_margin_px", margin)
        fraction = check_fraction("TttConfig", "trim_fraction", self.trim_fraction)
        object.__setattr__(self, "trim_fraction", fraction)
        object.__setattr__(self, "seed", check_count("TttConfig", "seed", self.seed, low=0))
        check_components("TttConfig", self.camera, self.tracker)

    @classmethod
    def fast(cls) -> TttConfig:
        """A cheaper study for CI: tracks of at most 3 s (the camera stays the default).

        Half resolution would be cheaper still, but there the feature is a few pixels wide and
        its per-frame tau is several times noisier, which changes what the study shows.
        """
        return cls(duration_s=3.0)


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
    env = make(cfg.world, camera=camera, robot=ideal_unicycle(cfg.speed_mps))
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
    rate = check_number("with_sense_phases", "rate_hz", rate_hz, low=0.0)
    schedule = _schedule(run.path, spa, turn_rate_radps=1.0, rate_hz=rate)
    labels = np.asarray([schedule(k)[1] for k in range(run.size)], dtype=np.int64)
    return dataclasses.replace(run, spa=spa, sense_index=labels)

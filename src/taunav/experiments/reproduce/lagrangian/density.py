"""The measured appendix A: region tau errors against the number of features N.

A straight corridor with Bernoulli walls of density p (0.01-0.10) is driven at a known lateral
offset with the default tracker. Every wall feature's perceived tau is compared with eq. 3.2 at
its exact world point (:meth:`~taunav.sim.camera.Renderer.ray_hits`). For each frame and wall
region, random subsets of n of the region's features are reduced with the pipeline's trimmed
mean, so the region tau error is measured as a function of the number of features N with the
wall and the geometry held fixed. The natural feature count of each region and the rate of
wrong matches (a track whose world point jumps between frames, the xi(N) of fig. A.4) are
measured too; :mod:`~taunav.experiments.reproduce.lagrangian.spread` fits the spread.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from taunav.errors import ConfigError
from taunav.experiments.reproduce.lagrangian.common import (
    BoolArray,
    FloatArray,
    IntArray,
    check_components,
    check_count,
    check_fraction,
    check_number,
    ideal_unicycle,
    median,
)
from taunav.perception import FeatureTracker, RoiLayout, TrackerConfig, tau_from_flow
from taunav.sim import CameraConfig, make
from taunav.sim.ground_truth import geometric_tau_s
from taunav.sim.renderer import Renderer
from taunav.sim.world import Pose2D, Surface, Texture, TextureKind, Wall, World

if TYPE_CHECKING:
    from collections.abc import Sequence

__all__ = ["DensityConfig", "DensitySamples", "bernoulli_corridor", "measure_density"]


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
            0.0 < check_number(owner, "densities", p, low=0.0) <= 1.0 for p in densities
        ):
            msg = f"{owner}.densities: expected probabilities in (0, 1], got {self.densities!r}"
            raise ConfigError(msg)
        object.__setattr__(self, "densities", tuple(float(p) for p in densities))
        for name in ("half_width_m", "length_m", "speed_mps", "wrong_match_m"):
            object.__setattr__(self, name, check_number(owner, name, getattr(self, name), low=0.0))
        offset = check_number(owner, "lateral_offset_m", self.lateral_offset_m, low=-math.inf)
        if abs(offset) >= self.half_width_m - 0.5:
            msg = (
                f"{owner}.lateral_offset_m: expected |offset| < half_width_m - 0.5 = "
                f"{self.half_width_m - 0.5:g} (room for the robot), got {self.lateral_offset_m!r}"
            )
            raise ConfigError(msg)
        object.__setattr__(self, "lateral_offset_m", offset)
        object.__setattr__(self, "frames", check_count(owner, "frames", self.frames, low=1))
        object.__setattr__(
            self, "skip_frames", check_count(owner, "skip_frames", self.skip_frames, low=0)
        )
        sizes = tuple(self.subset_sizes)
        if not sizes or sorted(set(sizes)) != list(sizes):
            msg = f"{owner}.subset_sizes: expected increasing distinct counts, got {sizes!r}"
            raise ConfigError(msg)
        object.__setattr__(
            self, "subset_sizes", tuple(check_count(owner, "subset_sizes", n, low=1) for n in sizes)
        )
        names = RoiLayout.reference().names
        unknown = [r for r in self.regions if r not in names]
        if not self.regions or unknown:
            msg = f"{owner}.regions: expected names from {list(names)}, got {list(self.regions)}"
            raise ConfigError(msg)
        object.__setattr__(self, "regions", tuple(self.regions))
        fraction = check_fraction(owner, "trim_fraction", self.trim_fraction)
        object.__setattr__(self, "trim_fraction", fraction)
        object.__setattr__(self, "seed", check_count(owner, "seed", self.seed, low=0))
        check_components(owner, self.camera, self.tracker)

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
    env = make(world, camera=camera, robot=ideal_unicycle(cfg.speed_mps), renderer=renderer)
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
        feature_error_median=median(np.concatenate(feature_errors)),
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

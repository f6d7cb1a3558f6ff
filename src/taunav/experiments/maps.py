"""Flow and tau maps of a source: a closed-loop run, a scripted drive, a bag, a video or images.

The shell around :class:`taunav.perception.maps.FlowMaps` for ``taunav maps`` and the thesis
figures of ``taunav reproduce`` (figs. 5.6, 8.1, 8.4, 8.11, 8.15):

- :func:`maps_of_world`: the closed loop of ``taunav run`` (default controller, the run's
  configuration) and the flow fields of its **sense phases** (the frames whose taus the
  controller pools; act-phase frames carry the rotation of a turn, thesis 3.2).
- :func:`drive_straight`: a scripted straight drive from a chosen pose at constant speed, every
  frame pair (no rotation, so no sense and act phases): the thesis figures' "typical
  distribution" of a place.
- :func:`maps_of_frames`: every frame pair of recorded frames (a bag, a video, an image folder:
  the robot was driven by whoever recorded them, so every frame counts).

Flows go through the pipeline's :class:`~taunav.pipeline.FlowStage` (float32, as on the wire)
and taus are measured from the pipeline's principal point (:class:`~taunav.pipeline.TauStage`),
so the maps see what the Tau Computation node sees. :func:`write_maps` writes ``maps.json``
(atomically; no NaN, missing values are null) and the PNGs of
:func:`taunav.experiments.maps_plots.write_map_figures`.
"""

from __future__ import annotations

import dataclasses
import json
from typing import TYPE_CHECKING, Any

from taunav.control.spa import Phase
from taunav.io.atomic import write_text_atomic
from taunav.perception.intrinsics import undistort_flow
from taunav.perception.maps import FlowMaps, FlowMapsResult, MapConfig
from taunav.perception.roi import RoiLayout
from taunav.pipeline import FlowStage, TauStage
from taunav.sim.camera import camera_intrinsics
from taunav.sim.env import make_from_config
from taunav.sim.world import Pose2D, StartNoise, World, load_world

if TYPE_CHECKING:
    import os
    from collections.abc import Iterable, Iterator, Sequence
    from pathlib import Path

    import numpy as np
    import numpy.typing as npt

    from taunav.config.run import RunConfig
    from taunav.perception.intrinsics import CameraIntrinsics
    from taunav.types import FlowField
    from taunav.viewer.observer import ObservedFrame

__all__ = [
    "MapSet",
    "drive_straight",
    "maps_of_drive",
    "maps_of_frames",
    "maps_of_world",
    "write_maps",
]


@dataclasses.dataclass(frozen=True)
class MapSet:
    """The maps of one source over one or more layouts.

    Attributes:
        source: What was measured (world id, file name).
        layouts: The layouts, in the order of ``results``.
        results: One result per layout.
        notes: What else the source reported (e.g. the run's outcome), JSON-ready.
    """

    source: str
    layouts: tuple[RoiLayout, ...]
    results: tuple[FlowMapsResult, ...]
    notes: dict[str, Any] = dataclasses.field(default_factory=dict)


class _Collector:
    """FlowMaps over several layouts, measured from one principal point."""

    def __init__(
        self,
        layouts: Sequence[RoiLayout],
        config: RunConfig,
        *,
        map_config: MapConfig | None,
        intrinsics: CameraIntrinsics | None,
        undistort: bool,
        principal_point_px: tuple[float | None, float | None] | None = None,
    ) -> None:
        self._layouts = tuple(layouts)
        self._config = config
        self._map_config = map_config
        self._stage = TauStage(
            layout=self._layouts[0],
            config=config.tau,
            principal_point_px=principal_point_px or config.pipeline().principal_point_px,
            undistort=undistort,
        )
        self._stage.set_intrinsics(intrinsics)
        self._maps: list[FlowMaps] | None = None

    def add(self, field: FlowField) -> None:
        intrinsics = self._stage.intrinsics
        if self._stage.undistort and intrinsics is not None:
            field = undistort_flow(field, intrinsics)
        if self._maps is None:
            point = self._stage.principal_point_px(width=field.width_px, height=field.height_px)
            self._maps = [
                FlowMaps(layout, tau=self._config.tau, config=self._map_config,
                         principal_point_px=point)
                for layout in self._layouts
            ]  # fmt: skip
        for maps in self._maps:
            maps.add(field)

    def results(self) -> tuple[FlowMapsResult, ...]:
        if self._maps is None:
            return tuple(
                FlowMaps(layout, tau=self._config.tau, config=self._map_config).result()
                for layout in self._layouts
            )
        return tuple(maps.result() for maps in self._maps)


class _SenseObserver:
    """Watches a run and hands the flow of every sense-phase frame to a collector."""

    def __init__(self, collector: _Collector) -> None:
        self._collector = collector
        self.frames = 0

    def start(self, *, layout: RoiLayout, world: World | None) -> None:
        del layout, world

    def frame(self, frame: ObservedFrame) -> None:
        if frame.flow is not None and frame.step.phase in (Phase.SENSE, Phase.CONTINUOUS):
            self._collector.add(frame.flow)
            self.frames += 1


def maps_of_world(
    world: str | os.PathLike[str] | World,
    *,
    config: RunConfig,
    layouts: Sequence[RoiLayout],
    seed: int = 0,
    map_config: MapConfig | None = None,
) -> MapSet:
    """The maps of the sense phases of one closed-loop episode (the default controller).

    The run is :func:`taunav.experiments.episode.run_episode` with ``config`` (its ``layout``
    drives the controller; ``layouts`` are only what the maps report). In continuous mode
    (``spa.enabled = false``) every frame counts.
    """
    from taunav.experiments.episode import run_episode  # noqa: PLC0415  (episode imports plots)

    distorted = config.camera.has_distortion
    intrinsics = camera_intrinsics(config.camera) if distorted else None
    collector = _Collector(
        layouts, config, map_config=map_config, intrinsics=intrinsics, undistort=distorted
    )
    observer = _SenseObserver(collector)
    metrics = run_episode(world, seed=seed, config=config, observer=observer, plots=False)
    notes = {
        "seed": seed,
        "outcome": metrics.outcome,
        "time_s": metrics.time_s,
        "frames": metrics.frames,
        "sense_frames_with_flow": observer.frames,
    }
    name = world.name if isinstance(world, World) else str(world)
    return MapSet(name, tuple(layouts), collector.results(), notes)


def drive_straight(
    world: str | os.PathLike[str] | World,
    *,
    start: Pose2D,
    duration_s: float,
    config: RunConfig,
) -> Iterator[tuple[FlowField, dict[str, Any]]]:
    """Drive straight from ``start`` at ``robot.speed_mps`` and yield each flow with its info.

    The world's start is replaced by ``start`` without noise; the robot holds
    (``robot.speed_mps``, 0) for ``duration_s`` (or until it collides or the episode ends). The
    sensor section applies (seed 0). Each item is the flow into a frame (FlowStage, float32) and
    that frame's ``info`` (``pose``, ``ground_truth``, ...).
    """
    base = world if isinstance(world, World) else load_world(world)
    placed = dataclasses.replace(base, start=start, start_noise=StartNoise())
    env = make_from_config(placed, config)
    stage = FlowStage(config.perception)
    frame, info = env.reset(seed=0)
    stage.update(frame, float(info["stamp_s"]))
    frames = round(duration_s * config.camera.rate_hz)
    for _ in range(frames):
        frame, terminated, truncated, info = env.step((config.robot.speed_mps, 0.0))
        flow = stage.update(frame, float(info["stamp_s"]))
        if flow is not None and not info.get("frame_dropped", False):
            yield flow, info
        if terminated or truncated:
            return


def maps_of_drive(
    drive: Iterable[tuple[FlowField, dict[str, Any]]],
    *,
    config: RunConfig,
    layouts: Sequence[RoiLayout],
    source: str,
    map_config: MapConfig | None = None,
) -> MapSet:
    """The maps of the flows of a :func:`drive_straight` (a pinhole camera: no undistortion)."""
    collector = _Collector(layouts, config, map_config=map_config, intrinsics=None,
                           undistort=False)  # fmt: skip
    for flow, _info in drive:
        collector.add(flow)
    return MapSet(source, tuple(layouts), collector.results())


def maps_of_frames(
    frames: Iterable[tuple[npt.NDArray[np.generic], float]],
    *,
    config: RunConfig,
    layouts: Sequence[RoiLayout],
    source: str,
    intrinsics: CameraIntrinsics | None = None,
    undistort: bool = False,
    principal_point_px: tuple[float, float] | None = None,
    map_config: MapConfig | None = None,
) -> MapSet:
    """The maps of every frame pair of recorded ``(frame, stamp_s)`` (bag, video, images)."""
    stage = FlowStage(config.perception)
    collector = _Collector(
        layouts, config, map_config=map_config, intrinsics=intrinsics, undistort=undistort,
        principal_point_px=principal_point_px,
    )  # fmt: skip
    count = 0
    for frame, stamp_s in frames:
        count += 1
        flow = stage.update(frame, stamp_s)
        if flow is not None:
            collector.add(flow)
    stats = stage.tracker.stats
    notes = {"frames_read": count, "skipped_stamps": stats.skipped_stamps}
    return MapSet(source, tuple(layouts), collector.results(), notes)


def write_maps(out_dir: Path, maps: MapSet, *, plots: bool = True) -> list[Path]:
    """Write ``maps.json`` and, per layout, the PNGs (``<layout>/`` when several layouts).

    Returns:
        The files written.
    """
    from taunav.experiments.maps_plots import write_map_figures  # noqa: PLC0415  (matplotlib)

    out_dir.mkdir(parents=True, exist_ok=True)
    document = {
        "source": maps.source,
        "notes": maps.notes,
        "maps": [result.to_json() for result in maps.results],
    }
    json_path = out_dir / "maps.json"
    # allow_nan=False: a NaN that slipped through is a bug, not a file to write.
    write_text_atomic(json_path, json.dumps(document, indent=1, allow_nan=False) + "\n")
    written = [json_path]
    if plots:
        several = len(maps.results) > 1
        for layout, result in zip(maps.layouts, maps.results, strict=True):
            folder = out_dir / layout.name if several else out_dir
            title = f"{maps.source}, {layout.name} layout"
            written += write_map_figures(folder, result, layout, title=title)
    return written

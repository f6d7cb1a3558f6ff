"""One closed-loop episode: simulator -> perception -> Sense-Perceive-Act controller -> robot.

This is the shell around the pure core that ``taunav run``, ``taunav suite`` and the sweeps
use. It owns the whole configuration of a run (:class:`RunConfig`, the keys of ``--set``) and
writes the artefacts of DESIGN.md section 7.
"""

from __future__ import annotations

import contextlib
import csv
import io
import json
import math
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from taunav.config import config_to_dict
from taunav.config.perception import Derotation
from taunav.config.run import RunConfig, SimConfig, run_config
from taunav.experiments.metrics import EpisodeMetrics
from taunav.io.atomic import write_text_atomic
from taunav.io.video import VideoWriter
from taunav.perception.draw import annotate_frame
from taunav.pipeline import Pipeline
from taunav.sim.camera import camera_intrinsics
from taunav.sim.env import make_from_config, render_options
from taunav.sim.renderer import Renderer
from taunav.sim.world import World, load_world
from taunav.types import REGION_NAMES, RoiTaus
from taunav.viewer.observer import ObservedFrame

if TYPE_CHECKING:
    import os
    from collections.abc import Mapping

    from taunav.control.spa import ControlOutput
    from taunav.viewer.observer import FrameObserver


__all__ = ["EpisodeRecord", "RunConfig", "SimConfig", "run_config", "run_episode"]

#: Columns of trajectory.csv; the first eight are the contract of DESIGN.md section 7.
TRAJECTORY_COLUMNS = (
    "t_s", "x_m", "y_m", "theta_rad", "speed_mps", "yaw_rate_radps", "mode", "phase",
    "clearance_m", *(f"tau_{name}_s" for name in REGION_NAMES),
)  # fmt: skip


_NO_TAUS = np.full(len(REGION_NAMES), np.nan)


@dataclass
class EpisodeRecord:
    """Per-frame samples of an episode (built while it runs)."""

    t_s: list[float] = field(default_factory=list)
    xy_m: list[tuple[float, float]] = field(default_factory=list)
    theta_rad: list[float] = field(default_factory=list)
    speed_mps: list[float] = field(default_factory=list)
    yaw_rate_radps: list[float] = field(default_factory=list)
    modes: list[str] = field(default_factory=list)
    phases: list[str] = field(default_factory=list)
    clearance_m: list[float] = field(default_factory=list)
    taus_s: list[tuple[float, ...]] = field(default_factory=list)

    def add(self, stamp_s: float, info: Mapping[str, Any], step: ControlOutput) -> None:
        """Append the sample of one frame: the pose it was taken at and the answer to it."""
        pose = info["pose"]
        taus = step.roi_taus.as_array() if step.roi_taus is not None else _NO_TAUS
        self.t_s.append(stamp_s)
        self.xy_m.append((pose.x_m, pose.y_m))
        self.theta_rad.append(pose.theta_rad)
        self.speed_mps.append(step.command.speed_mps)
        self.yaw_rate_radps.append(step.command.yaw_rate_radps)
        self.modes.append(step.mode.value)
        self.phases.append(step.phase.value)
        self.clearance_m.append(float(info["min_clearance_m"]))
        self.taus_s.append(tuple(float(v) for v in taus))

    def trajectory_csv(self) -> str:
        """trajectory.csv text (empty cell = missing value)."""
        buffer = io.StringIO()
        writer = csv.writer(buffer, lineterminator="\n")
        writer.writerow(TRAJECTORY_COLUMNS)

        def fmt(value: float) -> str:
            return "" if not math.isfinite(value) else f"{value:.6g}"

        for i, t in enumerate(self.t_s):
            writer.writerow([
                f"{t:.4f}", f"{self.xy_m[i][0]:.5f}", f"{self.xy_m[i][1]:.5f}",
                f"{self.theta_rad[i]:.5f}", f"{self.speed_mps[i]:.4f}",
                f"{self.yaw_rate_radps[i]:.4f}", self.modes[i], self.phases[i],
                fmt(self.clearance_m[i]), *(fmt(v) for v in self.taus_s[i]),
            ])  # fmt: skip
        return buffer.getvalue()


def run_episode(
    world: str | os.PathLike[str] | World,
    *,
    seed: int = 0,
    config: RunConfig | None = None,
    out_dir: str | os.PathLike[str] | None = None,
    video: bool = False,
    plots: bool = True,
    observer: FrameObserver | None = None,
) -> EpisodeMetrics:
    """Run one closed-loop episode and return its metrics; optionally write its artefacts.

    Each camera frame goes through the navigation pipeline (:class:`taunav.pipeline.Pipeline`:
    flow, taus, the SPA controller's pooling, perceive and act) and back to the robot as the
    next command; the robot's first command is the pipeline's answer to the reset frame. With
    ``sim.skip_unused_frames`` (default) the frames the controller cannot use are neither
    rendered nor tracked (see :class:`SimConfig`).

    Args:
        world: Bundled id, world file, or World.
        seed: Episode seed (start noise, sensor effects); same seed, same run.
        config: Run configuration; default :class:`RunConfig()`.
        out_dir: Where to write metrics.json, trajectory.csv, plots and video; None = nothing.
        video: Also write camera.mp4 (annotated camera view) into ``out_dir``.
        plots: Write trajectory.png and timeline.png (when ``out_dir`` is given).
        observer: Told of the world and the regions before the first frame, then of every
            frame (its image when rendered, flow, stamp, pose, the controller's answer):
            e.g. the Rerun viewer (:mod:`taunav.viewer`). It only looks: the run is the same
            with or without it.
    """
    cfg = RunConfig() if config is None else config
    world_obj = world if isinstance(world, World) else load_world(world)
    options = render_options(cfg.sensor, mip_filter=cfg.sim.mip_filter)
    renderer = Renderer(world_obj, cfg.camera, options=options)
    env = make_from_config(world_obj, cfg, renderer=renderer)
    # A distorted camera's pipeline knows its calibration and undistorts, like a real robot's;
    # derotation needs the focal length, so a derotating pipeline knows it too (its principal
    # point is the one the pipeline uses without, so the taus are the same).
    distorted = cfg.camera.has_distortion
    intrinsics = (
        camera_intrinsics(cfg.camera)
        if distorted or cfg.perception.derotation is Derotation.IMU
        else None
    )
    pipeline = Pipeline(cfg.pipeline(undistort=distorted), intrinsics=intrinsics)
    layout = pipeline.layout
    out = None if out_dir is None else Path(out_dir)
    record = EpisodeRecord()
    wall_start = time.perf_counter()
    obs, info = env.reset(seed=seed)
    truncated = False
    last_taus: RoiTaus | None = None
    with contextlib.ExitStack() as stack:
        writer = None
        if out is not None and video:
            writer = stack.enter_context(
                VideoWriter(out / "camera.mp4", fps=cfg.camera.rate_hz,
                            size_px=(cfg.camera.width_px, cfg.camera.height_px))
            )  # fmt: skip
        # Frames the controller cannot use are not tracked; without a video they are not
        # rendered either. The tracker sees the same frames with or without a video, so
        # writing camera.mp4 never changes the run.
        skip = cfg.sim.skip_unused_frames and cfg.spa.enabled
        track = True
        after_gap = False
        if observer is not None:
            observer.start(layout=layout, world=env.world)
        while True:
            stamp_s = float(info["stamp_s"])
            frame = None
            if not (track and info["frame_rendered"]):
                after_gap = True
            elif not info["frame_dropped"]:
                if after_gap:
                    # Tracks cannot be followed across skipped frames: start afresh.
                    pipeline.reset_tracks()
                    after_gap = False
                frame = obs
            # The gyro's reading over the frame period (the pipeline integrates it over gaps).
            result = pipeline.step(frame, stamp_s, yaw_rate_radps=info["gyro_yaw_rate_radps"])
            flow, step = result.flow, result.output
            record.add(stamp_s, info, step)
            last_taus = step.roi_taus if step.roi_taus is not None else last_taus
            if writer is not None:
                writer.write(annotate_frame(obs, flow, last_taus, layout=layout))
            if observer is not None:
                observer.frame(ObservedFrame(
                    index=len(record.t_s) - 1, stamp_s=stamp_s,
                    image=obs if info["frame_rendered"] else None, flow=flow, step=step,
                    command=step.command, pose=info["pose"],
                    yaw_rate_radps=info["gyro_yaw_rate_radps"],
                ))  # fmt: skip
            if env.done or step.blocked:  # the controller declared the way blocked: end here
                break
            track = not skip or pipeline.needs_frame(env.next_stamp_s)
            obs, _, truncated, info = env.step(step.command, render=track or writer is not None)
    metrics = EpisodeMetrics.from_trajectory(
        world=env.world.name, seed=seed, xy_m=np.asarray(record.xy_m),
        t_s=np.asarray(record.t_s), clearance_m=np.asarray(record.clearance_m),
        modes=record.modes,
        centreline_m=None if env.world.centreline is None else np.asarray(env.world.centreline),
        collided=bool(info["collided"]), goal_reached=bool(info["goal_reached"]),
        truncated=bool(truncated), frames=len(record.t_s), blocked=step.blocked,
        wall_time_s=time.perf_counter() - wall_start,
        goal_xy_m=None if env.world.goal is None else (env.world.goal.x_m, env.world.goal.y_m),
        goal_radius_m=0.0 if env.world.goal is None else env.world.goal.radius_m,
    )  # fmt: skip
    if out is not None:
        write_run_artefacts(out, world=env.world, record=record, metrics=metrics, config=cfg,
                            plots=plots)  # fmt: skip
    return metrics


def write_run_artefacts(
    out: Path,
    *,
    world: World,
    record: EpisodeRecord,
    metrics: EpisodeMetrics,
    config: RunConfig,
    plots: bool,
) -> None:
    """Write metrics.json, trajectory.csv, config.json and (optionally) the two plots."""
    from taunav.experiments.plots import plot_timeline, plot_trajectory  # noqa: PLC0415

    out.mkdir(parents=True, exist_ok=True)
    write_text_atomic(out / "metrics.json", json.dumps(metrics.to_json(), indent=2) + "\n")
    write_text_atomic(out / "trajectory.csv", record.trajectory_csv())
    write_text_atomic(out / "config.json", json.dumps(config_to_dict(config), indent=2) + "\n")
    if not plots:
        return
    verdict = "success" if metrics.success else ("collision" if metrics.collided else "failure")
    title = f"{world.name}, seed {metrics.seed}: {verdict}, {metrics.time_s:.1f} s"
    plot_trajectory(
        out / "trajectory.png",
        world=world,
        xy_m=np.asarray(record.xy_m),
        phases=record.phases,
        title=title,
    )
    plot_timeline(
        out / "timeline.png",
        t_s=np.asarray(record.t_s),
        taus_s=np.asarray(record.taus_s),
        modes=record.modes,
        speed_mps=np.asarray(record.speed_mps),
        yaw_rate_radps=np.asarray(record.yaw_rate_radps),
        title=title,
    )

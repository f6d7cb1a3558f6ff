"""Closed-loop speed: simulated seconds per wall-clock second of a whole episode, and memory.

``taunav.experiments.run_episode`` (render + perception + SPA control + physics, the default
``RunConfig``, no artefacts) drives the bundled corridor, seed 0, at 752x480 and 376x240.
Each resolution runs in a fresh child process, so its peak resident memory is its own:

- ``speed``: ``--repeats`` episodes; real-time factor = simulated time / wall time (median),
  and / CPU time of the process (what an idle core would give);
- ``all_frames``: one episode with ``sim.skip_unused_frames = false`` (every act-phase frame
  rendered and tracked too, as before that option): what the skipping buys;
- ``mip_filter_nearest``: one episode with ``sim.mip_filter = nearest`` (one texture fetch per
  pixel instead of the default's two): the renderer's speed option;
- ``breakdown``: one episode with the renderer, tracker, controller and environment step
  wrapped in timers (CPU ms per frame, averaged over every frame of the episode);
- ``physics_us_per_step``: one exact-arc robot step plus the footprint clearance against every
  surface of complex-realistic (the bundled world with the most), in microseconds.

Prints one JSON object.
"""

# ruff: noqa: E402 (the thread pools are pinned before numpy is imported)
from __future__ import annotations

from lib.machine import pin_threads_env

pin_threads_env()

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import time
from typing import Any

import taunav.sim
from lib import machine
from taunav.experiments import episode

RESOLUTIONS = ((752, 480), (376, 240))
WORLD, SEED = "corridor", 0
TARGETS = {"752x480": 5.0, "376x240": 15.0}
PEAK_MEMORY_TARGET_MB = 400.0


def config(
    width: int, height: int, *, skip: bool = True, mip_filter: str = "linear-u"
) -> episode.RunConfig:
    return episode.run_config(
        {
            "camera.width_px": width,
            "camera.height_px": height,
            "sim.skip_unused_frames": skip,
            "sim.mip_filter": mip_filter,
        }
    )


def timed_episode(cfg: episode.RunConfig) -> dict[str, Any]:
    wall, cpu = time.perf_counter(), time.process_time()
    metrics = episode.run_episode(WORLD, seed=SEED, config=cfg)
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    return {"sim_s": metrics.time_s, "wall_s": wall, "cpu_s": cpu, "frames": metrics.frames,
            "success": metrics.success}  # fmt: skip


class _Timer:
    def __init__(self) -> None:
        self.spent: dict[str, float] = {}

    def wrap(self, name: str, function: Any) -> Any:
        self.spent.setdefault(name, 0.0)

        def call(*args: Any, **kwargs: Any) -> Any:
            start = time.thread_time()
            try:
                return function(*args, **kwargs)
            finally:
                self.spent[name] += time.thread_time() - start

        return call


def breakdown(cfg: episode.RunConfig) -> dict[str, float]:
    """CPU ms per frame of each part of run_episode, through its real code path."""
    timer = _Timer()
    real_make = episode.make_from_config
    real_pipeline = episode.Pipeline

    def make(world: Any, cfg: Any, **options: Any) -> Any:
        renderer = options["renderer"]  # run_episode builds it (RenderOptions from the config)
        renderer.render = timer.wrap("render", renderer.render)
        env = real_make(world, cfg, **options)
        env.step = timer.wrap("env_step", env.step)  # type: ignore[method-assign]
        return env

    class Pipeline(real_pipeline):  # type: ignore[misc,valid-type]
        # The stages as run_episode drives them: flow (tracking) and taus, then control.
        def sense(self, frame: Any, stamp_s: float, **options: Any) -> Any:
            return timer.wrap("track", super().sense)(frame, stamp_s, **options)

        def act(self, taus: Any, stamp_s: float) -> Any:
            return timer.wrap("control", super().act)(taus, stamp_s)

    episode.make_from_config, episode.Pipeline = make, Pipeline
    try:
        start = time.process_time()
        metrics = episode.run_episode(WORLD, seed=SEED, config=cfg)
        total = time.process_time() - start
    finally:
        episode.make_from_config, episode.Pipeline = real_make, real_pipeline
    frames = metrics.frames
    spent = timer.spent
    parts = {
        "render_ms": spent["render"],
        "track_ms": spent["track"],
        "control_ms": spent["control"],
        # env.step includes the render of the frames it makes: the rest is physics, collision
        # checks and bookkeeping.
        "physics_and_env_ms": spent["env_step"] - spent["render"],
    }
    parts["rest_ms"] = total - sum(parts.values())  # the episode loop, records, metrics
    out = {k: 1e3 * v / frames for k, v in parts.items()}
    out["frames"] = frames
    return out


def physics_us_per_step(steps: int = 20_000) -> float:
    from taunav.sim.geometry import footprint_clearance_m, obstacles_from_world  # noqa: PLC0415
    from taunav.sim.robot import RobotConfig, RobotState, step_robot  # noqa: PLC0415

    world = taunav.sim.load_world("complex-realistic")
    obstacles = obstacles_from_world(world)
    robot = RobotConfig()
    state = RobotState(world.start)
    start = time.thread_time()
    for k in range(steps):
        state = step_robot(state, (0.05, math.sin(0.01 * k)), 0.01, config=robot)
        footprint_clearance_m(obstacles, state.pose, length_m=robot.length_m,
                              width_m=robot.width_m)  # fmt: skip
    return 1e6 * (time.thread_time() - start) / steps


def child(width: int, height: int, repeats: int) -> dict[str, Any]:
    machine.one_core()
    runs = [timed_episode(config(width, height)) for _ in range(repeats)]
    sim_s = runs[0]["sim_s"]
    all_frames = timed_episode(config(width, height, skip=False))
    nearest = timed_episode(config(width, height, mip_filter="nearest"))
    out = {
        "world": WORLD,
        "seed": SEED,
        "sim_s": sim_s,
        "frames": runs[0]["frames"],
        "success": all(r["success"] for r in runs),
        "realtime_factor": sim_s / statistics.median(r["wall_s"] for r in runs),
        "realtime_factor_cpu": sim_s / statistics.median(r["cpu_s"] for r in runs),
        "wall_s": [r["wall_s"] for r in runs],
        "all_frames": {
            "realtime_factor": all_frames["sim_s"] / all_frames["wall_s"],
            "realtime_factor_cpu": all_frames["sim_s"] / all_frames["cpu_s"],
            "success": all_frames["success"],
        },
        "mip_filter_nearest": {
            "realtime_factor": nearest["sim_s"] / nearest["wall_s"],
            "realtime_factor_cpu": nearest["sim_s"] / nearest["cpu_s"],
            "success": nearest["success"],
        },
        "breakdown_cpu_ms_per_frame": breakdown(config(width, height)),
        "peak_rss_mb": machine.peak_rss_mb(),
    }
    if width == RESOLUTIONS[0][0]:
        out["physics_us_per_step_complex_realistic"] = physics_us_per_step()
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3, help="timed episodes per resolution")
    parser.add_argument("--child", nargs=2, type=int, metavar=("W", "H"), help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        print(json.dumps(child(*args.child, args.repeats)))
        return
    machine.one_core()
    started = time.perf_counter()
    info = machine.machine()
    results = {}
    for width, height in RESOLUTIONS:
        done = subprocess.run(
            [sys.executable, __file__, "--child", str(width), str(height),
             "--repeats", str(args.repeats)],
            check=True, capture_output=True, text=True,
        )  # fmt: skip
        results[f"{width}x{height}"] = json.loads(done.stdout)
    peak = max(r["peak_rss_mb"] for r in results.values())
    report = {
        "benchmark": "closed_loop",
        "repeats": args.repeats,
        "resolutions": results,
        "targets": {
            **{f"realtime_factor_{name}": {"target": f">= {target:g}",
                                           "wall": results[name]["realtime_factor"],
                                           "cpu": results[name]["realtime_factor_cpu"]}
               for name, target in TARGETS.items()},
            "peak_rss_mb": {"target": f"<= {PEAK_MEMORY_TARGET_MB:g}", "value": peak},
        },
        "machine": info,
        "load_average_after": [round(v, 2) for v in os.getloadavg()],
        "runtime_s": time.perf_counter() - started,
    }  # fmt: skip
    print(json.dumps(machine.rounded(report, 3)))


if __name__ == "__main__":
    main()

"""Renderer throughput on one core: frames/s over a fixed trajectory in the corridor world.

Prints one JSON object: frames/s per resolution and texture filter (``RenderOptions.mip_filter``;
the default ``linear-u`` blends two mip levels along the surface, ``nearest`` fetches one and
is what ``sim.mip_filter = nearest`` selects in a run), median of a few passes (wall clock and
CPU time), ground-truth cost, peak memory, CPU model and library versions. Target: >= 150
frames/s at 752x480 with the default filter.
"""

# ruff: noqa: E402 (the thread pools are pinned before numpy is imported)
from __future__ import annotations

from lib.machine import pin_threads_env

pin_threads_env()

import json
import math
import time

from lib import machine
from taunav.sim.camera import CameraConfig
from taunav.sim.renderer import MipFilter, Renderer, RenderOptions
from taunav.sim.world import Pose2D, load_world

FRAMES = 240
REPEATS = 5


def trajectory(frames: int) -> list[Pose2D]:
    """Up the corridor at 0.5 m/s and 60 Hz, weaving 0.3 m and 0.15 rad: a fixed path."""
    poses = []
    for k in range(frames):
        t = k / 60.0
        x = 0.3 * math.sin(0.8 * t)
        y = -7.6 + 0.5 * t
        theta = math.pi / 2 + 0.15 * math.sin(0.8 * t + 0.5)
        poses.append(Pose2D(x, y, theta))
    return poses


def frames_per_s(renderer: Renderer, poses: list[Pose2D]) -> dict[str, float]:
    renderer.render(poses[0])

    def run() -> None:
        for pose in poses:
            renderer.render(pose)

    timing = machine.repeat(run, repeats=REPEATS)
    return {"wall": len(poses) / timing["wall_s"], "cpu": len(poses) / timing["cpu_s"]}


def main() -> None:
    machine.one_core()
    info = machine.machine()
    world = load_world("corridor")
    poses = trajectory(FRAMES)
    results: dict[str, object] = {}
    for width, height in ((752, 480), (376, 240)):
        camera = CameraConfig(width_px=width, height_px=height)
        start = time.perf_counter()
        renderer = Renderer(world, camera)
        build_s = time.perf_counter() - start
        filters = {}
        for mip_filter in MipFilter:
            options = RenderOptions(mip_filter=mip_filter)
            filters[mip_filter.value] = frames_per_s(
                Renderer(world, camera, options=options), poses
            )
        start = time.thread_time()
        for pose in poses[:60]:
            _ = renderer.ground_truth(pose).depth_m
        truth_ms = (time.thread_time() - start) / 60 * 1e3
        results[f"{width}x{height}"] = {
            "frames_per_s": filters[RenderOptions().mip_filter.value],
            "frames_per_s_by_filter": filters,
            "build_s": build_s,
            "ground_truth_depth_ms": truth_ms,
        }
    report = {
        "benchmark": "render",
        "world": "corridor",
        "frames": FRAMES,
        "repeats": REPEATS,
        "default_filter": RenderOptions().mip_filter.value,
        "resolutions": results,
        "target_frames_per_s_752x480": 150,
        "peak_memory_mb": machine.peak_rss_mb(),
        "machine": info,
    }
    print(json.dumps(machine.rounded(report, 2)))


if __name__ == "__main__":
    main()

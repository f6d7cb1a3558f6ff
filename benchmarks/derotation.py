"""Sensing while turning (issue 15 item 1): SPA vs continuous-raw vs continuous-derotated.

Prints one JSON object. Every bundled navigation world (13) at one seed (default 0) and 376x240
runs three ways: ``spa`` (the default Sense-Perceive-Act cycle), ``continuous-raw``
(``spa.enabled=false``: perceive every frame while moving and turning, the flow as measured) and
``continuous-derotated`` (``spa.enabled=false perception.derotation=imu``: the same with the
rotational flow of the simulator's gyro, bias and noise included, removed before tau). Per run:
success, outcome, time to goal, path length, SPL, min clearance; and the tau error against the
geometric tau (eq. 3.2: depth along the heading over the speed, from ``Renderer.ray_hits``
behind each tracked feature) on the frames the controller tracked, split into turning frames
(true mean yaw rate >= 0.2 rad/s over the frame) and straight ones (< 0.05 rad/s), both at a
speed >= 0.1 m/s. Errors are relative, |tau - tau_g| / tau_g: per feature (median) and per
region (each frame's trimmed region means of the perceived and the geometric taus of the same
features, as the Tau stage computes them; median over the (frame, region) pairs valid in both).
``used`` is the error of the taus the run's controller was given (raw in spa and
continuous-raw, derotated in continuous-derotated); ``raw`` and ``derotated`` are both, on the
same frames, whichever the run used.

    .venv/bin/python benchmarks/derotation.py [--seed 0] [--width 376 --height 240] [--jobs 2]
        [--worlds corridor,l-turn] [--spec examples/sweeps/robustness.yaml ...]

``--spec`` (repeatable) adds the worlds of a sweep spec: its bundled ids and every point of its
generated families (e.g. the robustness and hard-geometry families), each at the study's own
camera and the variants' keys (the spec's ``config`` and ``grid`` are not used). ``--worlds ''``
leaves the bundled worlds out. Per-variant summaries are given over all worlds and, with
``--spec``, over the bundled worlds and each spec's worlds on their own (``groups``).
"""

# ruff: noqa: E402 (the thread pools are pinned before numpy is imported)
from __future__ import annotations

from lib.machine import pin_threads_env

pin_threads_env()

import argparse
import json
import math
import statistics
from concurrent.futures import ProcessPoolExecutor
from typing import Any

import numpy as np

from lib import machine
from taunav.config import run_config
from taunav.config.perception import Derotation
from taunav.experiments.episode import run_episode
from taunav.experiments.suite import navigation_world_ids
from taunav.experiments.sweep.parse import load_sweep_spec
from taunav.perception.accumulate import TauAccumulator
from taunav.perception.derotation import derotate_flow
from taunav.perception.tau import tau_from_flow
from taunav.sim.renderer import Renderer
from taunav.sim.robot import wrap_angle_rad
from taunav.sim.world import World, load_world
from taunav.types import FlowField

VARIANTS: dict[str, dict[str, Any]] = {
    "spa": {},
    "continuous-raw": {"spa.enabled": False},
    "continuous-derotated": {"spa.enabled": False, "perception.derotation": "imu"},
}
TURNING_RADPS = 0.2
STRAIGHT_RADPS = 0.05
MIN_SPEED_MPS = 0.1


class Errors:
    """Relative tau errors of one kind of frame, per feature and per region."""

    def __init__(self) -> None:
        self.frames = 0
        self.feature: list[float] = []
        self.region: list[float] = []

    def add(
        self, perceived: FlowField, geometric_s: np.ndarray, point: tuple[float, float]
    ) -> None:
        taus = tau_from_flow(perceived, principal_point_px=point)
        tau_p = np.full(perceived.size, np.nan)
        tau_p[taus.valid] = taus.tau_s
        keep = np.isfinite(tau_p) & np.isfinite(geometric_s) & (geometric_s > 0.0)
        if not keep.any():
            return
        self.frames += 1
        self.feature.extend((np.abs(tau_p[keep] - geometric_s[keep]) / geometric_s[keep]).tolist())
        x, y = perceived.x_px[keep], perceived.y_px[keep]
        cx, cy = point
        size = (perceived.width_px, perceived.height_px, perceived.dt_s)
        # Fields whose |p| / |p_dot| is the perceived and the geometric tau of the same features.
        own = FlowField(*size, x, y, (x - cx) / tau_p[keep], (y - cy) / tau_p[keep])
        truth = FlowField(*size, x, y, (x - cx) / geometric_s[keep], (y - cy) / geometric_s[keep])
        one, ref = (
            TauAccumulator(principal_point_px=point),
            TauAccumulator(principal_point_px=point),
        )
        one.add(own)
        ref.add(truth)
        for p, g in zip(one.result().as_array(), ref.result().as_array(), strict=True):
            if math.isfinite(p) and math.isfinite(g) and g > 0.0:
                self.region.append(abs(p - g) / g)

    def summary(self) -> dict[str, Any]:
        def med(values: list[float]) -> float | None:
            return round(statistics.median(values), 4) if values else None

        return {"frames": self.frames, "feature_median": med(self.feature),
                "region_median": med(self.region)}  # fmt: skip


class Recorder:
    """Tau errors of every tracked frame of a run (an observer of run_episode)."""

    def __init__(self, world: World, config: Any) -> None:
        self._renderer = Renderer(world, config.camera)
        camera = config.camera
        self._focal, self._point = camera.fx_px, (camera.cx_px, camera.cy_px)
        self._period_s = 1.0 / camera.rate_hz
        self._derotated = config.perception.derotation is Derotation.IMU
        self._previous: Any = None
        self.errors = {f"{kind}_{which}": Errors() for kind in ("turning", "straight")
                       for which in ("raw", "derotated", "used")}  # fmt: skip

    def start(self, **_: Any) -> None:
        """Nothing to set up."""

    def frame(self, frame: Any) -> None:
        """Compare the frame's raw and derotated taus with the geometric ones."""
        previous, self._previous = self._previous, frame.pose
        flow, rate = frame.flow, frame.yaw_rate_radps
        if flow is None or previous is None or flow.size == 0 or rate is None:
            return
        if abs(flow.dt_s - self._period_s) > 1e-6:  # one frame period only (the gyro's)
            return
        pose = frame.pose
        true_rate = wrap_angle_rad(pose.theta_rad - previous.theta_rad) / self._period_s
        step = np.array([pose.x_m - previous.x_m, pose.y_m - previous.y_m])
        speed = float(step @ [math.cos(pose.theta_rad), math.sin(pose.theta_rad)]) / self._period_s
        if speed < MIN_SPEED_MPS:
            return
        if abs(true_rate) >= TURNING_RADPS:
            kind = "turning"
        elif abs(true_rate) < STRAIGHT_RADPS:
            kind = "straight"
        else:
            return
        geometric = self._renderer.ray_hits(pose, flow.x_px, flow.y_px).depth_m / speed
        derotated = derotate_flow(flow, yaw_rate_radps=rate, focal_px=self._focal,
                                  principal_point_px=self._point)  # fmt: skip
        self.errors[f"{kind}_raw"].add(flow, geometric, self._point)
        self.errors[f"{kind}_derotated"].add(derotated, geometric, self._point)
        self.errors[f"{kind}_used"].add(derotated if self._derotated else flow, geometric,
                                        self._point)  # fmt: skip


def resolve(key: str) -> tuple[str, World]:
    """A bundled id, or ``<spec path>#<index>`` for the spec's index-th world: (label, world)."""
    if "#" not in key:
        return key, load_world(key)
    path, index = key.rsplit("#", 1)
    entry = load_sweep_spec(path).worlds[int(index)]
    params = ",".join(f"{name}={value:g}" for name, value in entry.params)
    return f"{entry.label}({params})" if params else entry.label, entry.build()


def one_run(job: tuple[str, str, int, int, int]) -> dict[str, Any]:
    key, variant, seed, width, height = job
    config = run_config({"camera.width_px": width, "camera.height_px": height,
                         **VARIANTS[variant]})  # fmt: skip
    label, world = resolve(key)
    recorder = Recorder(world, config)
    metrics = run_episode(world, seed=seed, config=config, observer=recorder, plots=False)
    return {
        "world": label, "group": key.rsplit("#", 1)[0] if "#" in key else "bundled",
        "variant": variant, "seed": seed, "success": metrics.success,
        "outcome": metrics.outcome, "collided": metrics.collided,
        "time_s": round(metrics.time_s, 3), "path_length_m": round(metrics.path_length_m, 3),
        "spl": None if metrics.spl is None else round(metrics.spl, 4),
        "min_clearance_m": round(metrics.min_clearance_m, 4),
        "tau_error": {name: e.summary() for name, e in recorder.errors.items()},
        "_pooled": {name: (e.feature, e.region) for name, e in recorder.errors.items()},
    }  # fmt: skip


def mean(values: list[float]) -> float | None:
    """Mean to 0.01, None for no value."""
    return round(statistics.mean(values), 2) if values else None


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--width", type=int, default=376)
    parser.add_argument("--height", type=int, default=240)
    parser.add_argument("--jobs", type=int, default=1)
    parser.add_argument("--worlds", default=",".join(navigation_world_ids()))
    parser.add_argument("--spec", action="append", default=[], metavar="PATH")
    args = parser.parse_args()
    worlds = [w for w in args.worlds.split(",") if w]
    for path in args.spec:  # validated here, before any episode runs
        worlds += [f"{path}#{index}" for index in range(len(load_sweep_spec(path).worlds))]
    jobs = [(w, v, args.seed, args.width, args.height) for w in worlds for v in VARIANTS]
    with ProcessPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        runs = list(pool.map(one_run, jobs))
    summary = summarise(runs)
    groups = sorted({r["group"] for r in runs})
    by_group = (
        {g: summarise([r for r in runs if r["group"] == g]) for g in groups}
        if len(groups) > 1
        else None
    )
    for r in runs:
        del r["_pooled"]
    print(json.dumps({
        "benchmark": "derotation", "machine": machine.machine(), "seed": args.seed,
        "camera_px": [args.width, args.height], "turning_radps": TURNING_RADPS,
        "straight_radps": STRAIGHT_RADPS, "summary": summary, "groups": by_group, "runs": runs,
    }, indent=1))  # fmt: skip


def summarise(runs: list[dict[str, Any]]) -> dict[str, Any]:
    """Per variant: success, collisions, means over the successes, SPL and pooled tau errors."""
    summary = {}
    for variant in VARIANTS:
        rows = [r for r in runs if r["variant"] == variant]
        wins = [r for r in rows if r["success"]]
        errors: dict[str, Any] = {}
        for name in rows[0]["_pooled"]:
            feature = [v for r in rows for v in r["_pooled"][name][0]]
            region = [v for r in rows for v in r["_pooled"][name][1]]
            errors[name] = {
                "frames": sum(r["tau_error"][name]["frames"] for r in rows),
                "feature_median": round(statistics.median(feature), 4) if feature else None,
                "region_median": round(statistics.median(region), 4) if region else None,
            }
        summary[variant] = {
            "runs": len(rows), "success": len(wins),
            "collisions": sum(r["collided"] for r in rows),
            "time_s_mean_success": mean([r["time_s"] for r in wins]),
            "path_length_m_mean_success": mean([r["path_length_m"] for r in wins]),
            "spl_mean": round(statistics.mean(r["spl"] or 0.0 for r in rows), 4),
            "tau_error": errors,
        }  # fmt: skip
    return summary


if __name__ == "__main__":
    main()

"""Perception under the simulator's sensor profiles: phantom features and region tau error.

The benchmark's two sequences (``lib.sequences``: the straight corridor and the L turn on an
SPA-like path) are rendered with each ``--profile`` (``sensor.profile``: ideal, indoor, dim)
and go through the tracker of each ``--variant NAME:KEY=VALUE,...`` (``taunav run --set``
keys; ``default`` always included). The sensor stage is the simulator's own
(:class:`taunav.sim.sensor.Sensor`, seeded): shading, vignetting, gain jitter, noise and gamma.
Motion blur and dropped frames are left out here, so that each sense phase has the same frames
in every profile and the numbers isolate what the image noise does to the features.

Per sequence, profile and variant, over the sense phases (straight motion):

- ``phantom_fraction``: the share of features whose perceived tau is below half the geometric
  tau (eq. 3.2) of the world point behind them, per region: features that make the scene look
  nearer than it is (noise corners in a uniform far view give the phantom obstacles of issue
  #12); ``phantom_centre_phases``: sense phases whose pooled centre tau is below half the
  geometric one.
- The region tau error against the geometric tau pooled the same way (``lib.accuracy``).
- ``features_per_frame`` (median) and ``fps_cpu`` of the tracker.

Prints one JSON object.
"""

# ruff: noqa: E402 (the thread pools are pinned before numpy is imported)
from __future__ import annotations

from lib.machine import pin_threads_env

pin_threads_env()

import argparse
import json
import math
import time
from typing import Any

import numpy as np

from lib import accuracy, machine, sequences
from taunav.config import SensorConfig, run_config
from taunav.config.overrides import parse_set_options
from taunav.config.sensor import SensorProfile
from taunav.perception import FeatureTracker
from taunav.perception.roi import RoiLayout
from taunav.perception.tau import tau_from_flow
from taunav.sim.env import render_options
from taunav.sim.renderer import Renderer
from taunav.sim.sensor import Sensor
from taunav.sim.world import load_world
from taunav.types import REGION_NAMES


def render(sequence: sequences.Sequence, width: int, height: int, profile: SensorProfile,
           seed: int, overrides: dict[str, Any]) -> tuple[Renderer, list[np.ndarray]]:  # fmt: skip
    """The frames of the sequence through the profile's renderer shading and sensor stage."""
    cam = sequences.camera(width, height)
    keys = {"exposure_s": 0.0, "drop_probability": 0.0} | overrides
    config = SensorConfig(profile=profile, **keys)
    renderer = Renderer(load_world(sequence.world), cam, options=render_options(config))
    sensor = Sensor(config, cam)
    rng = np.random.default_rng(seed)
    frames = []
    for pose in sequence.poses:
        image = renderer.render(pose)
        if sensor.effects.enabled:
            image = sensor.expose(image, sensor.draw(rng, can_drop=False))
        frames.append(image)
    return renderer, frames


def phantoms(fields: list[Any], renderer: Renderer, sequence: sequences.Sequence,
             point: tuple[float, float]) -> dict[str, Any]:  # fmt: skip
    """Per region, the share of sense-phase features whose tau is below half the geometric."""
    layout = RoiLayout.reference()
    near = dict.fromkeys(REGION_NAMES, 0)
    total = dict.fromkeys(REGION_NAMES, 0)
    for window in sequence.windows:
        for k in window:
            field = fields[k]
            if field is None or field.size == 0:
                continue
            perceived = tau_from_flow(field, principal_point_px=point)
            hits = renderer.ray_hits(sequence.poses[k], field.x_px, field.y_px)
            tau_g = np.full(field.size, np.nan)
            tau_g[:] = hits.depth_m / sequences.SPEED_MPS
            tau_p = np.full(field.size, np.nan)
            tau_p[perceived.valid] = perceived.tau_s
            known = np.isfinite(tau_g) & (tau_g > 0) & np.isfinite(tau_p)
            member = layout.membership(field.x_px, field.y_px, width_px=field.width_px,
                                       height_px=field.height_px)  # fmt: skip
            for i, name in enumerate(layout.names):
                inside = member[i] & known
                total[name] += int(np.count_nonzero(inside))
                near[name] += int(np.count_nonzero(inside & (tau_p < 0.5 * tau_g)))
    return {name: near[name] / total[name] if total[name] else None for name in REGION_NAMES}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--profile", action="append", default=[], choices=["ideal", "indoor", "dim"]
    )
    parser.add_argument("--variant", action="append", default=[], metavar="NAME:KEY=VALUE,...")
    parser.add_argument("--width", type=int, default=752)
    parser.add_argument("--height", type=int, default=480)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument(
        "--sensor",
        action="append",
        default=[],
        metavar="FIELD=VALUE",
        help="a sensor field overriding the profiles' (e.g. gain_jitter=0)",
    )
    args = parser.parse_args()
    machine.one_core()
    profiles = [SensorProfile(p) for p in (args.profile or ["ideal", "indoor"])]
    variants: list[tuple[str, dict[str, Any]]] = [("default", {})]
    for text in args.variant:
        name, _, keys = text.partition(":")
        variants.append((name, parse_set_options([k for k in keys.split(",") if k])))
    started = time.perf_counter()
    out: dict[str, Any] = {"machine": machine.machine(), "resolution": [args.width, args.height]}
    results: dict[str, Any] = {}
    point = ((args.width - 1) / 2.0, (args.height - 1) / 2.0)
    for sequence in sequences.sequences():
        for profile in profiles:
            renderer, frames = render(sequence, args.width, args.height, profile, args.seed,
                                      parse_set_options(args.sensor))  # fmt: skip
            for name, keys in variants:
                config = run_config(keys)
                tracker = FeatureTracker(config=config.perception)
                cpu = time.thread_time()
                fields = [tracker.update(f, k / sequences.RATE_HZ) for k, f in enumerate(frames)]
                cpu_s = time.thread_time() - cpu
                phases = accuracy.phase_taus(fields, renderer, sequence, point)
                summary = accuracy.summarise(phases)
                centre = REGION_NAMES.index("centre")
                phantom_centre = sum(
                    1
                    for phase in phases
                    if not math.isnan(phase.perceived_s[centre])
                    and not math.isnan(phase.geometric_s[centre])
                    and phase.perceived_s[centre] < 0.5 * phase.geometric_s[centre]
                )
                sizes = [f.size for f in fields if f is not None]
                results[f"{sequence.name}/{profile.value}/{name}"] = {
                    "phantom_fraction": phantoms(fields, renderer, sequence, point),
                    "phantom_centre_phases": phantom_centre,
                    "sense_phases": len(phases),
                    "rel_error_median": summary["rel_error_median"],
                    "lateral_rel_error_median": summary["lateral_rel_error_median"],
                    "lateral_rel_error_p90": summary["lateral_rel_error_p90"],
                    "lateral_all_valid_fraction": summary["lateral_all_valid_fraction"],
                    "centre_rel_error_median": summary["rel_error_median_by_region"]["centre"],
                    "features_per_frame": float(np.median(sizes)) if sizes else 0.0,
                    "fps_cpu": len(frames) / cpu_s if cpu_s > 0 else None,
                }
    out["results"] = results
    out["runtime_s"] = time.perf_counter() - started
    print(json.dumps(machine.rounded(out), indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

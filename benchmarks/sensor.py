"""Cost of the sensor profiles on one core: a camera frame of the environment per profile.

Prints one JSON object. For each ``sensor.profile`` (``ideal``, ``indoor``, ``dim``) and for
``indoor`` with a barrel lens (``camera.focal_x_px`` = 360, ``camera.k1`` = -0.24,
``camera.k2`` = 0.05), at 752x480 in the corridor: ms per frame of ``NavEnv.step`` straight up
the corridor at 0.5 m/s with the frame made, minus the same steps without it (physics only), so
the figure is the capture: render(s) with shading and lens, motion blur, vignetting, gain,
noise, gamma. Median of a few passes, wall clock and CPU time; docs/sensor.md quotes it.
"""

# ruff: noqa: E402 (the thread pools are pinned before numpy is imported)
from __future__ import annotations

from lib.machine import pin_threads_env

pin_threads_env()

import json
from typing import Any

from lib import machine
from taunav.config import run_config
from taunav.sim.env import make_from_config

FRAMES = 120
REPEATS = 5
LENS = {"camera.focal_x_px": 360.0, "camera.k1": -0.24, "camera.k2": 0.05}
CASES: dict[str, dict[str, Any]] = {
    "ideal": {"sensor.profile": "ideal"},
    "indoor": {"sensor.profile": "indoor"},
    "dim": {"sensor.profile": "dim"},
    "indoor+lens": {"sensor.profile": "indoor", **LENS},
    "ideal+lens": {"sensor.profile": "ideal", **LENS},
}


def step_s(overrides: dict[str, Any], *, render: bool) -> dict[str, float]:
    """Median time of FRAMES steps of the corridor's environment."""
    env = make_from_config("corridor", run_config(overrides))

    def run() -> None:
        env.reset(seed=0)
        for _ in range(FRAMES):
            env.step((0.5, 0.0), render=render)

    run()
    return machine.repeat(run, repeats=REPEATS)


def main() -> None:
    machine.one_core()
    info = machine.machine()
    results: dict[str, object] = {}
    physics = step_s(CASES["ideal"], render=False)
    for name, overrides in CASES.items():
        timing = step_s(overrides, render=True)
        results[name] = {
            clock: 1e3 * (timing[f"{clock}_s"] - physics[f"{clock}_s"]) / FRAMES
            for clock in ("wall", "cpu")
        }
    ideal = results["ideal"]
    assert isinstance(ideal, dict)
    report = {
        "benchmark": "sensor",
        "world": "corridor",
        "size_px": [752, 480],
        "frames": FRAMES,
        "repeats": REPEATS,
        "capture_ms_per_frame": results,
        "relative_to_ideal_cpu": {
            name: value["cpu"] / ideal["cpu"]
            for name, value in results.items()
            if isinstance(value, dict)
        },
        "physics_ms_per_frame": {
            clock: 1e3 * physics[f"{clock}_s"] / FRAMES for clock in ("wall", "cpu")
        },
        "peak_memory_mb": machine.peak_rss_mb(),
        "machine": info,
    }
    print(json.dumps(machine.rounded(report, 3)))


if __name__ == "__main__":
    main()

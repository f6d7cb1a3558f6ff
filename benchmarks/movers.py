"""The "movers" family in closed loop: what the controller does with objects that move.

Runs every world of ``taunav.experiments.movers.mover_worlds()`` (a pillar crossing the
corridor 3, 5 or 7 m ahead at 0.3, 0.6 or 1.0 m/s; a box coming down it) with seeds 0-2 at
188x120 (``--width``/``--height``) and prints one JSON object: per world and seed the outcome
(goal, collision, timeout, blocked), the time, the smallest clearance (movers included), how
long the robot stood still (commanded speed < 0.05 m/s after the first second) and its largest
lateral offset from the centreline (|x|: a dodge shows as a large one), and a per-world summary.
The controller waits for a mover coming into its path (``movers.enabled=true``; ``--no-yield``
measures the controller without it); this measures what happens, it asserts nothing.

    .venv/bin/python benchmarks/movers.py [--seeds 3] [--width 188 --height 120] [--no-yield]
"""

# ruff: noqa: E402 (the thread pools are pinned before numpy is imported)
from __future__ import annotations

from lib.machine import pin_threads_env

pin_threads_env()

import argparse
import json
from typing import Any

from lib import machine
from taunav.config import RunConfig, apply_overrides
from taunav.experiments.episode import run_episode
from taunav.experiments.movers import mover_worlds

STILL_MPS = 0.05


class Track:
    """Records (stamp, commanded speed, x) of every frame of a run."""

    def __init__(self) -> None:
        self.rows: list[tuple[float, float, float]] = []

    def start(self, **_: Any) -> None:
        """Nothing to set up."""

    def frame(self, frame: Any) -> None:
        """Keep the frame's command and lateral position."""
        x_m = frame.pose.x_m if frame.pose is not None else 0.0
        self.rows.append((frame.stamp_s, frame.command.speed_mps, x_m))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--width", type=int, default=188)
    parser.add_argument("--height", type=int, default=120)
    parser.add_argument("--no-yield", action="store_true", help="movers.enabled=false")
    args = parser.parse_args()
    config = apply_overrides(
        RunConfig(),
        {
            "camera.width_px": args.width,
            "camera.height_px": args.height,
            "movers.enabled": not args.no_yield,
        },
    )
    period_s = 1.0 / config.camera.rate_hz
    runs: dict[str, list[dict[str, Any]]] = {}
    for name, world in mover_worlds().items():
        runs[name] = []
        for seed in range(args.seeds):
            track = Track()
            metrics = run_episode(world, seed=seed, config=config, observer=track, plots=False)
            still = sum(1 for t, v, _ in track.rows if t >= 1.0 and abs(v) < STILL_MPS)
            runs[name].append(
                {
                    "seed": seed,
                    "outcome": metrics.outcome,
                    "time_s": round(metrics.time_s, 2),
                    "min_clearance_m": round(metrics.min_clearance_m, 3),
                    "still_s": round(still * period_s, 2),
                    "max_lateral_m": round(max(abs(x) for _, _, x in track.rows), 3),
                }
            )
    summary = {
        name: {
            "success": sum(r["outcome"] == "goal" for r in rows),
            "collision": sum(r["outcome"] == "collision" for r in rows),
            "runs": len(rows),
        }
        for name, rows in runs.items()
    }
    print(
        json.dumps(
            {
                "benchmark": "movers",
                "resolution": f"{args.width}x{args.height}",
                "yield": not args.no_yield,
                "summary": summary,
                "runs": runs,
                "machine": machine.machine(),
            }
        )
    )


if __name__ == "__main__":
    main()

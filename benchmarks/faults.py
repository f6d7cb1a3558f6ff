"""Camera faults in closed loop (issue 14): each fault x 3 worlds x 5 seeds, one process.

Prints one JSON object. For every world (corridor, l-turn, central-obstacle) and seed (0-4) the
fault-free episode runs first at 376x240; each fault of ``sensor.faults`` then starts half-way
through that episode (its time rounded to 0.01 s) and lasts 3 s, longer than
``safety.lost_timeout_s`` (1.5 s), so a blind camera must stop the robot (exposure_step with
gain 2.5). Per run: success, collision, time lost against the fault-free run of the same seed
(both successful; else null), min clearance, ``stop_s`` (fault start to the first zero speed
command at or after it; null if none), ``resume_s`` (fault end to the first forward command at
or after it) and ``moved_blind_m`` (distance commanded forward between the first stop and the
end of a blind fault: 0 = it held still). The summary has one row per fault over the 15 runs.

    .venv/bin/python benchmarks/faults.py [--seeds 5] [--width 376 --height 240]
"""

# ruff: noqa: E402 (the thread pools are pinned before numpy is imported)
from __future__ import annotations

from lib.machine import pin_threads_env

pin_threads_env()

import argparse
import dataclasses
import json
import statistics
from typing import Any

from lib import machine
from taunav.config import RunConfig, apply_overrides
from taunav.config.sensor import FaultKind, SensorConfig, SensorFault
from taunav.experiments.episode import run_episode

WORLDS = ("corridor", "l-turn", "central-obstacle")
DURATION_S = 3.0
GAIN = 2.5
BLIND = (FaultKind.BLACKOUT, FaultKind.FREEZE, FaultKind.DROP_BURST)


class Commands:
    """Records (stamp, speed) of every command of a run."""

    def __init__(self) -> None:
        self.rows: list[tuple[float, float]] = []

    def start(self, **_: Any) -> None:
        """Nothing to set up."""

    def frame(self, frame: Any) -> None:
        """Keep the command."""
        self.rows.append((frame.stamp_s, frame.command.speed_mps))


def episode(world: str, seed: int, config: RunConfig) -> tuple[Any, Commands]:
    commands = Commands()
    return run_episode(world, seed=seed, config=config, observer=commands, plots=False), commands


def first(rows: list[tuple[float, float]], after_s: float, *, moving: bool) -> float | None:
    for t, speed in rows:
        if t >= after_s - 1e-9 and (speed > 0.0 if moving else speed == 0.0):
            return round(t - after_s, 4)
    return None


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--width", type=int, default=376)
    parser.add_argument("--height", type=int, default=240)
    args = parser.parse_args()
    base = apply_overrides(
        RunConfig(), {"camera.width_px": args.width, "camera.height_px": args.height}
    )
    period_s = 1.0 / base.camera.rate_hz
    runs: list[dict[str, Any]] = []
    for world in WORLDS:
        for seed in range(args.seeds):
            clean, _ = episode(world, seed, base)
            at_s = round(clean.time_s / 2.0, 2)
            runs.append({
                "world": world, "seed": seed, "fault": "none", "success": clean.success,
                "collided": clean.collided, "time_s": clean.time_s,
                "min_clearance_m": round(clean.min_clearance_m, 4),
            })  # fmt: skip
            for kind in FaultKind:
                fault = SensorFault(
                    kind=kind, at_s=at_s, duration_s=DURATION_S,
                    gain=GAIN if kind is FaultKind.EXPOSURE_STEP else None,
                )  # fmt: skip
                config = dataclasses.replace(base, sensor=SensorConfig(faults=(fault,)))
                metrics, commands = episode(world, seed, config)
                end_s = fault.end_s
                stop_s = first(commands.rows, at_s, moving=False)
                moved = None
                if kind in BLIND and stop_s is not None:
                    moved = round(sum(
                        s * period_s for t, s in commands.rows
                        if at_s + stop_s <= t < end_s and s > 0.0
                    ), 4)  # fmt: skip
                both = clean.success and metrics.success
                runs.append({
                    "world": world, "seed": seed, "fault": kind.value, "at_s": at_s,
                    "success": metrics.success, "outcome": metrics.outcome,
                    "collided": metrics.collided, "time_s": metrics.time_s,
                    "time_lost_s": round(metrics.time_s - clean.time_s, 4) if both else None,
                    "min_clearance_m": round(metrics.min_clearance_m, 4),
                    "stop_s": stop_s, "resume_s": first(commands.rows, end_s, moving=True),
                    "moved_blind_m": moved,
                })  # fmt: skip
    summary = {}
    for name in ["none", *(k.value for k in FaultKind)]:
        rows = [r for r in runs if r["fault"] == name]
        lost = [r["time_lost_s"] for r in rows if r.get("time_lost_s") is not None]
        stops = [r["stop_s"] for r in rows if r.get("stop_s") is not None]
        resumes = [r["resume_s"] for r in rows if r.get("resume_s") is not None]
        summary[name] = {
            "runs": len(rows),
            "success": sum(r["success"] for r in rows),
            "collisions": sum(r["collided"] for r in rows),
            "time_lost_s_median": statistics.median(lost) if lost else None,
            "time_lost_s_max": max(lost) if lost else None,
            "min_clearance_m": round(min(r["min_clearance_m"] for r in rows), 4),
            "stop_s_max": max(stops) if stops else None,
            "stopped_runs": len(stops),
            "resume_s_max": max(resumes) if resumes else None,
            "moved_blind_m_max": max(
                (r["moved_blind_m"] for r in rows if r.get("moved_blind_m") is not None),
                default=None,
            ),
        }
    print(json.dumps({
        "benchmark": "faults", "machine": machine.machine(),
        "camera_px": [args.width, args.height], "duration_s": DURATION_S,
        "lost_timeout_s": base.safety.lost_timeout_s,
        "summary": summary, "runs": runs,
    }, indent=1))  # fmt: skip


if __name__ == "__main__":
    main()

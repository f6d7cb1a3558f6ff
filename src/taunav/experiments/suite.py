"""A suite of closed-loop episodes over worlds and seeds, in parallel processes."""

from __future__ import annotations

import json
import math
import multiprocessing
import os
import sys
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from tqdm import tqdm

from taunav.io.atomic import write_text_atomic

if TYPE_CHECKING:
    from collections.abc import Iterable, Mapping, Sequence
    from pathlib import Path

__all__ = [
    "NON_NAVIGATION_WORLDS",
    "SuiteTask",
    "WorldSummary",
    "format_table",
    "navigation_world_ids",
    "run_suite",
    "summarise",
    "write_suite_json",
]

#: Bundled worlds that serve a study, not navigation: the TTT study's single-feature corridor
#: and the soak runs' ring (``loop``: no goal, an hour's time limit; benchmarks/soak.py).
NON_NAVIGATION_WORLDS = frozenset({"ttt-single-feature", "loop"})


def navigation_world_ids() -> tuple[str, ...]:
    """Bundled world ids a suite runs by default: all but NON_NAVIGATION_WORLDS."""
    from taunav.sim.world import bundled_world_ids  # noqa: PLC0415

    return tuple(w for w in bundled_world_ids() if w not in NON_NAVIGATION_WORLDS)


@dataclass(frozen=True)
class SuiteTask:
    """One episode of a suite: a world (id or path), a seed and configuration overrides."""

    world: str
    seed: int
    overrides: tuple[tuple[str, Any], ...] = ()


def _single_thread() -> None:
    # One episode per core: OpenCV's own thread pool would only fight the other workers.
    import cv2  # noqa: PLC0415

    cv2.setNumThreads(1)


def run_task(task: SuiteTask) -> dict[str, Any]:
    """Run one suite task in this process; returns the episode's metrics as JSON data."""
    from taunav.experiments.episode import run_config, run_episode  # noqa: PLC0415

    _single_thread()
    config = run_config(dict(task.overrides))
    metrics = run_episode(task.world, seed=task.seed, config=config)
    data = metrics.to_json()
    data["world_arg"] = task.world
    return data


def run_suite(
    tasks: Sequence[SuiteTask], *, jobs: int = 1, progress: bool = True
) -> list[dict[str, Any]]:
    """Run every task, ``jobs`` at a time in worker processes; results in task order.

    Args:
        tasks: Episodes to run.
        jobs: Worker processes; 1 runs in this process.
        progress: Show a progress bar on stderr.
    """
    results: list[dict[str, Any] | None] = [None] * len(tasks)
    bar = tqdm(total=len(tasks), desc="episodes", unit="ep", disable=not progress, file=sys.stderr)
    try:
        if jobs <= 1:
            for index, task in enumerate(tasks):
                results[index] = run_task(task)
                bar.update()
        else:
            # spawn, not fork: a forked child inherits OpenCV's and BLAS's thread pools in
            # whatever state their locks were, and can hang forever.
            context = multiprocessing.get_context("spawn")
            with ProcessPoolExecutor(max_workers=jobs, mp_context=context) as pool:
                futures = {pool.submit(run_task, task): i for i, task in enumerate(tasks)}
                for future in as_completed(futures):
                    results[futures[future]] = future.result()
                    bar.update()
    finally:
        bar.close()
    return [r for r in results if r is not None]


@dataclass(frozen=True)
class WorldSummary:
    """Aggregates of one world's episodes.

    Attributes:
        world: World name.
        runs: Episodes.
        success_rate: Fraction of successful episodes.
        collisions: Episodes that ended in a collision.
        timeouts: Episodes the time limit ended while the robot was still moving.
        blocked: Episodes in which the robot stopped for good (``outcome`` ``blocked``).
        mean_spl: Mean success weighted by path length (None without a centreline).
        mean_min_clearance_m: Mean over episodes of the minimum clearance.
        mean_centreline_rms_m: Mean centreline RMS (None without a centreline).
        mean_time_s: Mean simulated duration.
    """

    world: str
    runs: int
    success_rate: float
    collisions: int
    timeouts: int
    blocked: int
    mean_spl: float | None
    mean_min_clearance_m: float | None
    mean_centreline_rms_m: float | None
    mean_time_s: float


def _mean(values: Iterable[Any]) -> float | None:
    finite = [float(v) for v in values if v is not None and math.isfinite(float(v))]
    return float(np.mean(finite)) if finite else None


def summarise(results: Sequence[Mapping[str, Any]]) -> list[WorldSummary]:
    """Per-world aggregates, in the order worlds first appear."""
    order: list[str] = []
    for result in results:
        if result["world"] not in order:
            order.append(result["world"])
    summaries = []
    for world in order:
        runs = [r for r in results if r["world"] == world]
        summaries.append(
            WorldSummary(
                world=world,
                runs=len(runs),
                success_rate=sum(bool(r["success"]) for r in runs) / len(runs),
                collisions=sum(bool(r["collided"]) for r in runs),
                timeouts=sum(r.get("outcome") == "timeout" for r in runs),
                blocked=sum(r.get("outcome") == "blocked" for r in runs),
                mean_spl=_mean(r.get("spl") for r in runs),
                mean_min_clearance_m=_mean(r["min_clearance_m"] for r in runs),
                mean_centreline_rms_m=_mean(r["centreline_rms_m"] for r in runs),
                mean_time_s=_mean(r["time_s"] for r in runs) or 0.0,
            )
        )
    return summaries


def format_table(summaries: Sequence[WorldSummary]) -> str:
    """A plain-text table: world, runs, success, SPL, outcomes, clearance, RMS, time."""

    def num(value: float | None, spec: str) -> str:
        return "-" if value is None else format(value, spec)

    header = (
        "world",
        "runs",
        "success",
        "SPL",
        "collisions",
        "timeouts",
        "blocked",
        "min clear [m]",
        "centre RMS [m]",
        "time [s]",
    )
    rows = [
        (s.world, str(s.runs), f"{100 * s.success_rate:.0f}%", num(s.mean_spl, ".2f"),
         str(s.collisions), str(s.timeouts), str(s.blocked),
         num(s.mean_min_clearance_m, ".2f"), num(s.mean_centreline_rms_m, ".3f"),
         num(s.mean_time_s, ".1f"))
        for s in summaries
    ]  # fmt: skip
    widths = [max(len(r[i]) for r in (header, *rows)) for i in range(len(header))]
    lines = ["  ".join(c.ljust(w) for c, w in zip(row, widths, strict=True)).rstrip()
             for row in (header, *rows)]  # fmt: skip
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines)


def write_suite_json(path: Path, results: Sequence[Mapping[str, Any]]) -> None:
    """Write suite.json: every run's metrics plus per-world aggregates."""
    data = {
        "runs": list(results),
        "worlds": {s.world: s.__dict__ for s in summarise(results)},
        "cpu_count": os.cpu_count(),
    }
    write_text_atomic(path, json.dumps(data, indent=2) + "\n")

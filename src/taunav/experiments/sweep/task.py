"""One task of a sweep run in this process: the episode, its result row, its crossing count.

:func:`run_sweep_task` is what every backend runs (:mod:`taunav.experiments.sweep` says why the
same task gives the same row everywhere); the row adds ``centreline_crossings``
(:func:`centreline_crossings`) and ``task_wall_s`` to the episode's metrics.
"""

from __future__ import annotations

import csv
import math
import tempfile
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any, Final

import numpy as np

from taunav.errors import InputError

if TYPE_CHECKING:
    from taunav.experiments.sweep.spec import SweepTask
    from taunav.sim.world import World
    from taunav.types import FloatArray

__all__ = [
    "CROSSING_DEADBAND_M",
    "centreline_crossings",
    "run_sweep_task",
    "signed_centreline_offset_m",
]


#: Half-width of the band round the centreline inside which a side change is not a crossing:
#: perception noise makes a converged robot wander a few centimetres either side.
CROSSING_DEADBAND_M: Final = 0.05


def signed_centreline_offset_m(xy_m: FloatArray, centreline_m: FloatArray) -> FloatArray:
    """Signed distance of each point to a polyline: positive to its left (counter-clockwise).

    Args:
        xy_m: Shape (T, 2), points in the world frame, metres.
        centreline_m: Shape (K >= 2, 2), the polyline's vertices, metres.

    Returns:
        Shape (T,), metres; the side is that of the nearest segment's direction.
    """
    points = np.asarray(xy_m, dtype=np.float64).reshape(-1, 2)
    line = np.asarray(centreline_m, dtype=np.float64)
    if line.ndim != 2 or line.shape[1] != 2 or len(line) < 2:
        msg = f"centreline_m: expected shape (K >= 2, 2), got {line.shape}"
        raise InputError(msg)
    a = line[:-1][None, :, :]
    ab = (line[1:] - line[:-1])[None, :, :]
    ap = points[:, None, :] - a
    t = np.clip(np.sum(ap * ab, axis=2) / np.maximum(np.sum(ab * ab, axis=2), 1e-18), 0.0, 1.0)
    rel = ap - t[:, :, None] * ab
    distance = np.hypot(rel[..., 0], rel[..., 1])
    nearest = np.argmin(distance, axis=1)
    rows = np.arange(points.shape[0])
    cross = ab[0, nearest, 0] * rel[rows, nearest, 1] - ab[0, nearest, 1] * rel[rows, nearest, 0]
    return np.asarray(np.where(cross >= 0.0, 1.0, -1.0) * distance[rows, nearest])


def centreline_crossings(
    xy_m: FloatArray, centreline_m: FloatArray, *, deadband_m: float = CROSSING_DEADBAND_M
) -> int:
    """How many times a trajectory crosses the centreline, with a dead band.

    A crossing is counted when the signed offset (:func:`signed_centreline_offset_m`) leaves the
    band ``|offset| <= deadband_m`` on the other side from where it last left it. A robot that
    converges to the centreline from one side without overshoot scores 0; an oscillating one
    scores one per half period (thesis ch. 6: "oscillations reaching the centre line").
    """
    if not (math.isfinite(deadband_m) and deadband_m >= 0.0):
        msg = f"deadband_m: expected a number >= 0, got {deadband_m}"
        raise InputError(msg)
    offsets = signed_centreline_offset_m(xy_m, centreline_m)
    sides = np.sign(offsets) * (np.abs(offsets) > deadband_m)
    outside = sides[sides != 0]
    return int(np.count_nonzero(np.diff(outside)))


def _trajectory_xy(path: Path) -> FloatArray:
    with path.open(encoding="utf-8", newline="") as file:
        reader = csv.DictReader(file)
        xy = [(float(row["x_m"]), float(row["y_m"])) for row in reader]
    return np.asarray(xy, dtype=np.float64).reshape(-1, 2)


def run_sweep_task(task: SweepTask, world: World) -> dict[str, Any]:
    """Run one task in this process and return its result row (JSON-ready).

    The same function runs in-process, in pool workers and as a Ray task.

    Args:
        task: The task (seed, configuration overrides, row columns).
        world: Its world, already built (with ``world.p`` applied).
    """
    import cv2  # noqa: PLC0415  (heavy; workers only)

    from taunav.experiments.episode import run_config, run_episode  # noqa: PLC0415

    # One episode per core: OpenCV's own thread pool would only fight the other workers.
    cv2.setNumThreads(1)
    start = time.perf_counter()
    config = run_config(dict(task.overrides))
    with tempfile.TemporaryDirectory(prefix="taunav-sweep-") as tmp:
        metrics = run_episode(world, seed=task.seed, config=config, out_dir=tmp, plots=False)
        xy_m = _trajectory_xy(Path(tmp) / "trajectory.csv")
    data = metrics.to_json()
    world_name = data.pop("world")
    data.pop("seed")
    row: dict[str, Any] = {"task_key": task.key, **dict(task.columns), **data}
    row["world_name"] = world_name
    row["centreline_crossings"] = (
        None
        if world.centreline is None or len(xy_m) == 0
        else centreline_crossings(xy_m, np.asarray(world.centreline))
    )
    row["task_wall_s"] = time.perf_counter() - start
    return row

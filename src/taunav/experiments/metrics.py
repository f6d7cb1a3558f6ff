"""Episode metrics (DESIGN.md section 7, ``metrics.json``), computed from a trajectory.

Pure functions of arrays: no simulator, no I/O.
"""

from __future__ import annotations

import enum
import math
from collections import Counter
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from taunav.errors import InputError

if TYPE_CHECKING:
    from collections.abc import Sequence

    from taunav.types import FloatArray

__all__ = [
    "BLOCKED_STILL_M",
    "BLOCKED_WINDOW_S",
    "CENTRELINE_SKIP_M",
    "EpisodeMetrics",
    "Outcome",
    "arc_position_m",
    "distance_to_polyline_m",
    "episode_outcome",
    "mode_fractions",
    "path_length_m",
    "spl",
]

#: Travel at the start of an episode left out of the centring metric: the robot starts off the
#: centreline on purpose (start noise), and the acceptance criterion measures centring after
#: the first 3 m of travel.
CENTRELINE_SKIP_M = 3.0


def path_length_m(xy_m: FloatArray) -> FloatArray:
    """Cumulative path length along a trajectory.

    Args:
        xy_m: Shape (T, 2), positions in the world frame.

    Returns:
        Shape (T,), travelled distance at each sample, starting at 0.
    """
    points = np.asarray(xy_m, dtype=np.float64)
    if points.ndim != 2 or points.shape[1] != 2:
        msg = f"xy_m: expected shape (T, 2), got {points.shape}"
        raise InputError(msg)
    if len(points) == 0:
        return np.zeros(0)
    steps = np.hypot(*np.diff(points, axis=0).T)
    return np.concatenate([[0.0], np.cumsum(steps)])


def distance_to_polyline_m(xy_m: FloatArray, polyline_m: FloatArray) -> FloatArray:
    """Distance of each point to a polyline.

    Args:
        xy_m: Shape (T, 2), points.
        polyline_m: Shape (K, 2), K >= 2, vertices of the polyline.

    Returns:
        Shape (T,), the Euclidean distance of each point to the nearest segment.
    """
    points = np.asarray(xy_m, dtype=np.float64).reshape(-1, 2)
    line = np.asarray(polyline_m, dtype=np.float64)
    if line.ndim != 2 or line.shape[1] != 2 or len(line) < 2:
        msg = f"polyline_m: expected shape (K >= 2, 2), got {line.shape}"
        raise InputError(msg)
    a = line[:-1][None, :, :]
    ab = (line[1:] - line[:-1])[None, :, :]
    ap = points[:, None, :] - a
    length2 = np.maximum(np.sum(ab * ab, axis=2), 1e-18)
    t = np.clip(np.sum(ap * ab, axis=2) / length2, 0.0, 1.0)
    nearest = a + t[:, :, None] * ab
    distance = np.hypot(*(points[:, None, :] - nearest).transpose(2, 0, 1))
    return np.asarray(distance.min(axis=1), dtype=np.float64)


def arc_position_m(xy_m: FloatArray, polyline_m: FloatArray) -> FloatArray:
    """Arc length along a polyline of each point's nearest point on it.

    The position of a point "along the centreline": 0 at the polyline's first vertex, its
    total length at the last. A point nearest to a vertex shared by two segments gets that
    vertex's arc length (both segments agree there).

    Args:
        xy_m: Shape (T, 2), points in the world frame.
        polyline_m: Shape (K, 2), K >= 2, vertices of the polyline.

    Returns:
        Shape (T,), metres along the polyline, in [0, total length].
    """
    points = np.asarray(xy_m, dtype=np.float64).reshape(-1, 2)
    line = np.asarray(polyline_m, dtype=np.float64)
    if line.ndim != 2 or line.shape[1] != 2 or len(line) < 2:
        msg = f"polyline_m: expected shape (K >= 2, 2), got {line.shape}"
        raise InputError(msg)
    a = line[:-1][None, :, :]
    ab = (line[1:] - line[:-1])[None, :, :]
    length2 = np.sum(ab * ab, axis=2)
    t = np.clip(np.sum((points[:, None, :] - a) * ab, axis=2) / np.maximum(length2, 1e-18), 0, 1)
    nearest = a + t[:, :, None] * ab
    distance = np.hypot(*(points[:, None, :] - nearest).transpose(2, 0, 1))
    segment = np.argmin(distance, axis=1)
    start_m = np.concatenate([[0.0], np.cumsum(np.sqrt(length2[0]))])
    rows = np.arange(len(points))
    along = start_m[segment] + t[rows, segment] * np.sqrt(length2[0, segment])
    return np.asarray(along, dtype=np.float64)


def spl(*, success: bool, shortest_m: float, travelled_m: float) -> float:
    """Success weighted by path length, ``S * L / max(L, P)``.

    As defined by Anderson et al. 2018, "On Evaluation of Embodied Navigation Agents".

    Args:
        success: S, the episode succeeded.
        shortest_m: L, the shortest path's length (here: along the world's centreline).
        travelled_m: P, the path the robot travelled.

    Returns:
        A number in [0, 1]; 0 for a failed episode.
    """
    if not success:
        return 0.0
    longest = max(shortest_m, travelled_m)
    return 1.0 if longest <= 0.0 else float(shortest_m / longest)


class Outcome(enum.StrEnum):
    """How an episode ended (``metrics.json`` ``outcome``; DESIGN.md section 9)."""

    GOAL = "goal"
    COLLISION = "collision"
    TIMEOUT = "timeout"
    BLOCKED = "blocked"


#: An episode the time limit ended is ``blocked`` when the robot moved less than
#: BLOCKED_STILL_M over its last BLOCKED_WINDOW_S: it stopped for good in front of something
#: it could not pass, rather than wandering until time ran out.
BLOCKED_WINDOW_S = 10.0
BLOCKED_STILL_M = 0.05


def episode_outcome(
    *,
    xy_m: FloatArray,
    t_s: FloatArray,
    collided: bool,
    goal_reached: bool,
    blocked: bool = False,
) -> Outcome:
    """Classify how an episode ended.

    Args:
        xy_m: Shape (T, 2), robot position per sample.
        t_s: Shape (T,), sim time per sample.
        collided: The footprint touched a surface.
        goal_reached: The robot entered the goal disc (without a collision).
        blocked: The controller itself declared the way blocked and ended the episode.

    Returns:
        COLLISION before GOAL (a collision is never a success); BLOCKED when the controller
        said so, or when the robot stood still (under BLOCKED_STILL_M of travel) for the last
        BLOCKED_WINDOW_S of an episode that did not reach the goal; TIMEOUT otherwise.
    """
    if collided:
        return Outcome.COLLISION
    if goal_reached:
        return Outcome.GOAL
    if blocked:
        return Outcome.BLOCKED
    times = np.asarray(t_s, dtype=np.float64)
    if len(times) and times[-1] - times[0] >= BLOCKED_WINDOW_S:
        last = np.asarray(xy_m, dtype=np.float64)[times >= times[-1] - BLOCKED_WINDOW_S]
        if float(path_length_m(last)[-1]) < BLOCKED_STILL_M:
            return Outcome.BLOCKED
    return Outcome.TIMEOUT


def mode_fractions(modes: Sequence[str]) -> dict[str, float]:
    """Fraction of samples spent in each mode, keys sorted, values summing to 1."""
    if not modes:
        return {}
    counts = Counter(modes)
    total = float(len(modes))
    return {mode: counts[mode] / total for mode in sorted(counts)}


@dataclass(frozen=True)
class EpisodeMetrics:
    """What ``metrics.json`` holds (DESIGN.md section 7; keys are a contract).

    Attributes:
        world: World name.
        seed: Episode seed.
        success: Goal reached, no collision, within the time limit.
        collided: The footprint touched a surface.
        goal_reached: The robot entered the goal disc.
        truncated: The time limit ended the episode.
        outcome: How it ended: ``goal``, ``collision``, ``timeout`` or ``blocked``
            (:func:`episode_outcome`).
        blocked: ``outcome == "blocked"``: the robot stopped for good.
        spl: Success weighted by path length (:func:`spl`): the centreline's length from the
            start's nearest point on it to the goal disc's edge, over the larger of that and
            the path travelled; None without a centreline or a goal.
        time_s: Simulated duration.
        path_length_m: Distance travelled.
        min_clearance_m: Smallest distance of the footprint to any surface.
        centreline_rms_m: RMS distance to the centreline after the first
            CENTRELINE_SKIP_M metres of travel (NaN-free: None without a centreline).
        centreline_rms_all_m: The same over the whole episode.
        mode_fractions: Fraction of time in each controller mode.
        frames: Camera frames processed.
        wall_time_s: Wall-clock duration of the episode.
    """

    world: str
    seed: int
    success: bool
    collided: bool
    goal_reached: bool
    truncated: bool
    outcome: str
    blocked: bool
    spl: float | None
    time_s: float
    path_length_m: float
    min_clearance_m: float
    centreline_rms_m: float | None
    centreline_rms_all_m: float | None
    mode_fractions: dict[str, float]
    frames: int
    wall_time_s: float

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready dict with only finite numbers (None where undefined)."""

        def clean(value: Any) -> Any:
            if isinstance(value, float) and not math.isfinite(value):
                return None
            if isinstance(value, dict):
                return {k: clean(v) for k, v in value.items()}
            return value

        return {name: clean(getattr(self, name)) for name in self.__dataclass_fields__}

    @classmethod
    def from_trajectory(
        cls,
        *,
        world: str,
        seed: int,
        xy_m: FloatArray,
        t_s: FloatArray,
        clearance_m: FloatArray,
        modes: Sequence[str],
        centreline_m: FloatArray | None,
        collided: bool,
        goal_reached: bool,
        truncated: bool,
        frames: int,
        wall_time_s: float,
        goal_xy_m: tuple[float, float] | None = None,
        goal_radius_m: float = 0.0,
        blocked: bool = False,
    ) -> EpisodeMetrics:
        """Compute the metrics of one episode from its per-frame samples.

        Args:
            world: World name.
            seed: Episode seed.
            xy_m: Shape (T, 2), robot position per sample.
            t_s: Shape (T,), sim time per sample.
            clearance_m: Shape (T,), footprint clearance per sample.
            modes: Controller mode per sample (length T).
            centreline_m: Shape (K, 2) centreline, or None.
            collided: Whether the episode ended in a collision.
            goal_reached: Whether the goal was reached.
            truncated: Whether the time limit ended it.
            frames: Camera frames processed.
            wall_time_s: Wall-clock duration.
            goal_xy_m: The goal's centre, for ``spl``; None = no goal.
            goal_radius_m: The goal disc's radius: the shortest successful path ends on its
                edge, this much short of the centre along the centreline.
            blocked: The controller declared the way blocked (see :func:`episode_outcome`).
        """
        travelled = path_length_m(xy_m)
        rms: float | None = None
        rms_all: float | None = None
        if centreline_m is not None and len(xy_m) > 0:
            distance = distance_to_polyline_m(xy_m, centreline_m)
            rms_all = float(np.sqrt(np.mean(distance**2)))
            later = distance[travelled >= CENTRELINE_SKIP_M]
            rms = float(np.sqrt(np.mean(later**2))) if later.size else None
        clearance = np.asarray(clearance_m, dtype=np.float64)
        finite = clearance[np.isfinite(clearance)]
        success = bool(goal_reached and not collided and not truncated)
        outcome = episode_outcome(
            xy_m=xy_m, t_s=t_s, collided=collided, goal_reached=success, blocked=blocked
        )
        travelled_m = float(travelled[-1]) if travelled.size else 0.0
        spl_value: float | None = None
        if centreline_m is not None and goal_xy_m is not None and len(xy_m) > 0:
            ends = arc_position_m(np.array([xy_m[0], goal_xy_m]), centreline_m)
            # The episode succeeds on entering the goal disc: the shortest successful path is
            # the centreline up to the disc's edge (else every wobbly path would score 1).
            shortest = max(abs(float(ends[1] - ends[0])) - max(goal_radius_m, 0.0), 0.0)
            spl_value = spl(success=success, shortest_m=shortest, travelled_m=travelled_m)
        return cls(
            world=world,
            seed=int(seed),
            success=success,
            collided=bool(collided),
            goal_reached=bool(goal_reached),
            truncated=bool(truncated),
            outcome=outcome.value,
            blocked=outcome is Outcome.BLOCKED,
            spl=spl_value,
            time_s=float(t_s[-1] - t_s[0]) if len(t_s) else 0.0,
            path_length_m=travelled_m,
            min_clearance_m=float(max(finite.min(), 0.0)) if finite.size else math.inf,
            centreline_rms_m=rms,
            centreline_rms_all_m=rms_all,
            mode_fractions=mode_fractions(modes),
            frames=int(frames),
            wall_time_s=float(wall_time_s),
        )

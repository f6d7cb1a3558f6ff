"""Objects that move on their own (a world file's ``movers``, DESIGN.md section 4b).

A :class:`Mover` is a pillar or a box that travels a floor-plan polyline at a constant speed
after a start delay, once, round a closed loop or back and forth. :func:`mover_pose` is its
pose at a time: a pure function of the mover and the time, so rendering, ground truth and
collisions all see the same object at the same time, bit for bit.

Motion: the distance travelled at time t is ``s = speed_mps * max(0, t - start_delay_s)``.
ONCE stops at the path's end; LOOP runs round the path closed back to ``path[0]`` (a path
whose last point is its first is closed already); PINGPONG runs to the end and back, period
twice the path's length. A box's yaw is the direction of the path segment it is on (it backs
along the path on a pingpong's return, so it never turns round); it turns at a vertex at once.
A pillar only translates (its texture turns with nothing).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from taunav.sim.world_model import LoopMode, Mover, MoverKind
from taunav.types import Pose2D

if TYPE_CHECKING:
    import numpy.typing as npt

__all__ = ["LoopMode", "Mover", "MoverKind", "mover_max_shift_m", "mover_pose"]


def _route_table(
    mover: Mover,
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], float]:
    route = np.asarray(mover.route)
    lengths = np.hypot(*np.diff(route, axis=0).T)
    cumulative = np.concatenate([[0.0], np.cumsum(lengths)])
    return route, cumulative, float(cumulative[-1])


def _distance_along(mover: Mover, t_s: float, total_m: float) -> float:
    """Where on the route (metres from its start) the mover is at `t_s`."""
    travelled = mover.speed_mps * max(0.0, float(t_s) - mover.start_delay_s)
    if mover.loop is LoopMode.ONCE:
        return min(travelled, total_m)
    if mover.loop is LoopMode.LOOP:
        return math.fmod(travelled, total_m)
    phase = math.fmod(travelled, 2.0 * total_m)
    return phase if phase <= total_m else 2.0 * total_m - phase


def mover_pose(mover: Mover, t_s: float) -> Pose2D:
    """The mover's centre and yaw at time `t_s` (seconds since the episode's start).

    Yaw is the direction of the route segment the mover is on (at a vertex, the next one's;
    at a ONCE path's end, the last one's); a pillar's is the same, and nothing shows it.
    """
    route, cumulative, total_m = _route_table(mover)
    along = _distance_along(mover, t_s, total_m)
    last = len(route) - 2
    index = min(int(np.searchsorted(cumulative, along, side="right")) - 1, last)
    start, end = route[index], route[index + 1]
    length = cumulative[index + 1] - cumulative[index]
    fraction = (along - cumulative[index]) / length
    x_m = float(start[0] + fraction * (end[0] - start[0]))
    y_m = float(start[1] + fraction * (end[1] - start[1]))
    yaw = math.atan2(float(end[1] - start[1]), float(end[0] - start[0]))
    return Pose2D(x_m, y_m, yaw)


def mover_max_shift_m(mover: Mover, dt_s: float) -> float:
    """Upper bound of how far any point of the object moves in `dt_s` seconds.

    The centre moves at most speed * dt along the route; a box that turns at a vertex swings
    its corners by up to twice its half-diagonal at once, so one that can turn gets that too.
    """
    shift = mover.speed_mps * abs(dt_s)
    if mover.turns:
        shift += 2.0 * mover.reach_m
    return shift

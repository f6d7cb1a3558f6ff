"""Progress coordinate of the Gymnasium reward: how far along the world a position is, metres.

With a centreline the coordinate is the arc length, from the centreline's first vertex, of the
point of the polyline nearest to the position (the projection onto the polyline,
`taunav.experiments.metrics.arc_position_m`, the position the suite's SPL uses); without one
it is minus the straight-line distance to the goal, so that its change between two positions is
the decrease of that distance. A world with neither has coordinate 0 everywhere.
"""

from __future__ import annotations

import math
from enum import Enum
from typing import TYPE_CHECKING

import numpy as np

from taunav.experiments.metrics import arc_position_m

if TYPE_CHECKING:
    from taunav.sim.world import World
    from taunav.types import FloatArray

__all__ = ["ProgressCoordinate", "ProgressReference"]


class ProgressReference(Enum):
    """What the progress coordinate measures against."""

    CENTRELINE = "centreline"
    """Arc length of the projection onto the world's centreline polyline."""

    GOAL = "goal"
    """Minus the straight-line distance to the goal's centre (worlds without a centreline)."""

    NONE = "none"
    """Neither a centreline nor a goal: the coordinate is always 0."""


class ProgressCoordinate:
    """Maps floor-plan positions to the progress coordinate of a world (metres).

    Projection ties (a position equally near two segments) go to the earlier segment, so the
    coordinate is a function of the position. It is continuous wherever the nearest part of the
    centreline is unique (it can jump where two distant parts are equally near); summed over an
    episode the per-step differences telescope to coordinate(end) - coordinate(start).

    Args:
        world: The world whose centreline (or goal) is the reference.
    """

    def __init__(self, world: World) -> None:
        self._centreline_m: FloatArray | None = None
        self._goal_xy_m: tuple[float, float] | None = None
        if world.centreline is not None:
            self._centreline_m = np.asarray(world.centreline, dtype=np.float64)
            self._reference = ProgressReference.CENTRELINE
        elif world.goal is not None:
            self._goal_xy_m = (world.goal.x_m, world.goal.y_m)
            self._reference = ProgressReference.GOAL
        else:
            self._reference = ProgressReference.NONE

    @property
    def reference(self) -> ProgressReference:
        """What the coordinate measures against."""
        return self._reference

    def coordinate_m(self, x_m: float, y_m: float) -> float:
        """Progress coordinate of one position, metres (see the module docstring)."""
        if self._centreline_m is not None:
            return float(arc_position_m(np.array([[x_m, y_m]]), self._centreline_m)[0])
        if self._goal_xy_m is not None:
            return -math.hypot(x_m - self._goal_xy_m[0], y_m - self._goal_xy_m[1])
        return 0.0

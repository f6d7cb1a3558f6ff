"""The scene a pose is in, from the world's geometry: the truth the scene classifier is scored on.

The controller's classifier (:func:`taunav.control.scene.classify_scene`) sees region taus; this
module sees the floor plan. :func:`label_scene` casts plan-view rays from the robot's pose into
the world (walls, box sides, pillars; the same geometry as the simulator's renderer and
collision checks, :mod:`taunav.sim.world_geometry`) and applies one documented rule, in order:

1. **obstacle** -- a box or pillar lies in the robot's path within ``object_horizon_s`` of
   travel at the cruising speed: one of ``path_rays`` rays parallel to the heading, spread over
   the footprint's width plus ``path_margin_m`` each side, meets a box side or a pillar at a
   forward distance ``<= speed * object_horizon_s``, nearer than any wall on that ray.
2. **turn_left / turn_right** -- a wall lies straight ahead (the heading ray meets a wall) at
   ``d_front <= speed * turn_horizon_s``, and at that wall the way goes on to one side: a ray
   perpendicular to the heading from the point ``wall_standoff_m`` before the wall meets
   nothing within ``side_range_m`` on that side. If both sides are open the turn goes to the
   side whose probe reaches farther (the ray's length, ``inf`` for nothing).
3. **dead_end** -- a wall ahead within that distance with both sides closed.
4. **single_wall_left / single_wall_right** -- exactly one side has a surface beside the path:
   rays perpendicular to the heading from the robot and from points ``side_step_m`` apart up
   to ``side_ahead_m`` ahead (not beyond a wall ahead) meet a surface within ``side_range_m``
   on that side only. The name is the side of the wall, as in the classifier.
5. **corridor** -- both sides have such a surface.
6. **open** -- neither side has one.

Distances are horizons in *time* at the cruising speed, like the classifier's thresholds:
``object_horizon_s`` = 3 s (issue 16: an object within 3 s of travel), ``turn_horizon_s`` = 6 s
(the reference implementation's turn threshold of 3 s was set at 1 m/s, i.e. 3 m of corridor
left; at taunav's 0.5 m/s the same 3 m take 6 s). Everything is pure geometry: no image, no
noise, no I/O.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from taunav.errors import ConfigError
from taunav.sim.raycast import intersect_circles, intersect_segments
from taunav.sim.world_geometry import world_circles, world_segments

if TYPE_CHECKING:
    from taunav.sim.world import Pose2D, World

__all__ = ["SceneLabel", "SceneProbe", "TruthConfig", "TruthScene", "label_scene"]

FloatArray = npt.NDArray[np.float64]


class TruthScene(Enum):
    """Geometric scene labels; ``.value`` is the classifier's scene name where it has one."""

    CORRIDOR = "corridor"
    TURN_LEFT = "turn_left"
    TURN_RIGHT = "turn_right"
    SINGLE_WALL_LEFT = "single_wall_left"
    SINGLE_WALL_RIGHT = "single_wall_right"
    OBSTACLE = "obstacle"
    DEAD_END = "dead_end"
    OPEN = "open"


@dataclass(frozen=True)
class TruthConfig:
    """Horizons and probe sizes of the labelling rule (module docstring).

    Attributes:
        object_horizon_s: A box or pillar in the path within this much travel is an obstacle,
            seconds at the cruising speed, > 0.
        turn_horizon_s: A wall straight ahead within this much travel makes a turn (or a dead
            end), seconds at the cruising speed, > 0.
        side_range_m: A side with no surface within this distance of the path is open, m, > 0.
        side_ahead_m: How far ahead the side probes reach (capped at the wall ahead), m, >= 0.
        side_step_m: Spacing of the side probes along the heading, m, > 0.
        wall_standoff_m: The turn's side probes start this far before the wall ahead, m, >= 0.
        path_margin_m: The path is the footprint's width plus this on each side, m, >= 0.
        path_rays: Rays across the path for the obstacle test, integer >= 2.
    """

    object_horizon_s: float = 3.0
    turn_horizon_s: float = 6.0
    side_range_m: float = 4.0
    side_ahead_m: float = 3.0
    side_step_m: float = 0.5
    wall_standoff_m: float = 0.5
    path_margin_m: float = 0.1
    path_rays: int = 9

    def __post_init__(self) -> None:
        positive = ("object_horizon_s", "turn_horizon_s", "side_range_m", "side_step_m")
        for name in (*positive, "side_ahead_m", "wall_standoff_m", "path_margin_m"):
            value = getattr(self, name)
            ok = isinstance(value, (int, float)) and not isinstance(value, bool)
            ok = ok and math.isfinite(value) and (value > 0.0 if name in positive else value >= 0.0)
            if not ok:
                bound = "> 0" if name in positive else ">= 0"
                msg = f"scene truth {name}: expected a finite number {bound}, got {value!r}"
                raise ConfigError(msg)
        rays = self.path_rays
        if isinstance(rays, bool) or not isinstance(rays, int) or rays < 2:
            msg = f"scene truth path_rays: expected an integer >= 2, got {rays!r}"
            raise ConfigError(msg)


@dataclass(frozen=True)
class SceneLabel:
    """The label of one pose and the distances it was decided on (inf = nothing).

    Attributes:
        scene: The label.
        front_wall_m: Distance to the wall straight ahead along the heading.
        object_m: Forward distance to the nearest box or pillar in the path.
        left_m: Nearest surface beside the path on the left (side probes).
        right_m: The same on the right.
    """

    scene: TruthScene
    front_wall_m: float
    object_m: float
    left_m: float
    right_m: float


class SceneProbe:
    """The labelling rule bound to one world (its segments and circles compiled once).

    Args:
        world: The world.
        robot_width_m: Footprint width (the path's width before the margins), m.
        config: Horizons and probe sizes; default :class:`TruthConfig`.
    """

    def __init__(
        self, world: World, *, robot_width_m: float, config: TruthConfig | None = None
    ) -> None:
        self._config = TruthConfig() if config is None else config
        self._half_width_m = robot_width_m / 2.0 + self._config.path_margin_m
        segments = world_segments(world)
        n_box = 4 * len(world.boxes)  # world_segments lists the walls first, then box sides
        n_wall = segments.shape[0] - n_box
        self._walls = (segments[:n_wall, :2], segments[:n_wall, 2:] - segments[:n_wall, :2])
        self._boxes = (segments[n_wall:, :2], segments[n_wall:, 2:] - segments[n_wall:, :2])
        self._everything = (segments[:, :2], segments[:, 2:] - segments[:, :2])
        circles = world_circles(world)
        self._circles = (circles[:, :2], circles[:, 2])

    @property
    def config(self) -> TruthConfig:
        """The rule's horizons and probe sizes."""
        return self._config

    def _cast(
        self,
        origins: FloatArray,
        direction: FloatArray,
        segments: tuple[FloatArray, FloatArray],
        *,
        circles: bool,
    ) -> FloatArray:
        """Distance along the unit ``direction`` from each origin to the first surface hit."""
        dirs = direction[None, :]
        out = np.full(origins.shape[0], np.inf)
        for i, origin in enumerate(origins):
            best = math.inf
            if segments[0].shape[0]:
                best = float(np.min(intersect_segments(origin, dirs, *segments)))
            if circles and self._circles[0].shape[0]:
                best = min(best, float(np.min(intersect_circles(origin, dirs, *self._circles))))
            out[i] = best
        return out

    def label(self, pose: Pose2D, *, speed_mps: float) -> SceneLabel:  # noqa: PLR0911  (one per case)
        """The scene at ``pose`` for a robot cruising at ``speed_mps`` (module docstring).

        Raises:
            ConfigError: For a speed that is not finite and > 0.
        """
        if not (math.isfinite(speed_mps) and speed_mps > 0.0):
            msg = f"scene truth speed_mps: expected a finite speed > 0, got {speed_mps!r}"
            raise ConfigError(msg)
        cfg = self._config
        here = np.array([pose.x_m, pose.y_m], dtype=np.float64)
        ahead = np.array([math.cos(pose.theta_rad), math.sin(pose.theta_rad)])
        left = np.array([-ahead[1], ahead[0]])
        front_wall = float(self._cast(here[None, :], ahead, self._walls, circles=False)[0])
        # Obstacle: parallel rays across the path, box sides and pillars nearer than the walls.
        offsets = np.linspace(-self._half_width_m, self._half_width_m, cfg.path_rays)
        origins = here[None, :] + offsets[:, None] * left[None, :]
        objects = self._cast(origins, ahead, self._boxes, circles=True)
        walls = self._cast(origins, ahead, self._walls, circles=False)
        visible = objects < walls
        object_m = float(np.min(objects[visible])) if visible.any() else math.inf
        # Sides: perpendicular probes from the robot up to side_ahead_m (never past the wall).
        reach = min(cfg.side_ahead_m, max(front_wall - cfg.wall_standoff_m, 0.0))
        steps = np.arange(0.0, reach + 1e-9, cfg.side_step_m)
        points = here[None, :] + steps[:, None] * ahead[None, :]
        left_m = float(np.min(self._cast(points, left, self._everything, circles=True)))
        right_m = float(np.min(self._cast(points, -left, self._everything, circles=True)))
        label = SceneLabel(TruthScene.OPEN, front_wall, object_m, left_m, right_m)
        if object_m <= speed_mps * cfg.object_horizon_s:
            return _with(label, TruthScene.OBSTACLE)
        if front_wall <= speed_mps * cfg.turn_horizon_s:
            corner = here + max(front_wall - cfg.wall_standoff_m, 0.0) * ahead
            at_wall_left = float(
                self._cast(corner[None, :], left, self._everything, circles=True)[0]
            )
            at_wall_right = float(
                self._cast(corner[None, :], -left, self._everything, circles=True)[0]
            )
            open_left = at_wall_left > cfg.side_range_m
            open_right = at_wall_right > cfg.side_range_m
            if not (open_left or open_right):
                return _with(label, TruthScene.DEAD_END)
            turn_left = open_left and (not open_right or at_wall_left >= at_wall_right)
            return _with(label, TruthScene.TURN_LEFT if turn_left else TruthScene.TURN_RIGHT)
        walled_left = left_m <= cfg.side_range_m
        walled_right = right_m <= cfg.side_range_m
        if walled_left and walled_right:
            return _with(label, TruthScene.CORRIDOR)
        if walled_left:
            return _with(label, TruthScene.SINGLE_WALL_LEFT)
        if walled_right:
            return _with(label, TruthScene.SINGLE_WALL_RIGHT)
        return label


def _with(label: SceneLabel, scene: TruthScene) -> SceneLabel:
    return SceneLabel(scene, label.front_wall_m, label.object_m, label.left_m, label.right_m)


def label_scene(
    world: World,
    pose: Pose2D,
    *,
    speed_mps: float,
    robot_width_m: float,
    config: TruthConfig | None = None,
) -> SceneLabel:
    """The scene at one pose (a one-off :class:`SceneProbe`; build one for many poses)."""
    probe = SceneProbe(world, robot_width_m=robot_width_m, config=config)
    return probe.label(pose, speed_mps=speed_mps)

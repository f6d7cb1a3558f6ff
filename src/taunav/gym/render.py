"""The `rgb_array` frame of the Gymnasium environment: camera view plus a top-down inset.

The inset is a square map of the world in the top-right corner of the camera view, side
`inset_side_px(width_px, height_px)`: walls and box sides light gray, pillars as circles, the
centreline dark blue, the goal disc green, moving objects orange where they are at the frame's
time, and the robot a red dot with a heading tick. North (+y) is up, the scale fits the world's
surfaces, movers' paths, centreline, start and goal with a margin.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Final

import numpy as np

from taunav.sim.geometry import mover_obstacles
from taunav.sim.world import world_circles, world_segments

if TYPE_CHECKING:
    import numpy.typing as npt

    from taunav.sim.world import Pose2D, World

__all__ = ["TopDownInset", "camera_rgb", "inset_side_px"]

_BACKGROUND_RGB: Final = (30, 30, 30)
_WALL_RGB: Final = (220, 220, 220)
_CENTRELINE_RGB: Final = (70, 90, 200)
_GOAL_RGB: Final = (40, 200, 70)
_ROBOT_RGB: Final = (230, 40, 40)
_MOVER_RGB: Final = (245, 150, 30)
_BORDER_RGB: Final = (255, 255, 255)
_MARGIN_FRACTION: Final = 0.06
_MIN_INSET_PX: Final = 24


def inset_side_px(width_px: int, height_px: int) -> int:
    """Side of the square inset: a third of the image's shorter side, at least 24 px.

    Never more than the image's shorter side (the inset always fits).
    """
    shorter = min(width_px, height_px)
    return min(shorter, max(_MIN_INSET_PX, shorter // 3))


def camera_rgb(frame: npt.NDArray[np.uint8]) -> npt.NDArray[np.uint8]:
    """A gray (H, W) camera frame as an (H, W, 3) RGB image (a new array)."""
    return np.repeat(frame[:, :, np.newaxis], 3, axis=2)


class TopDownInset:
    """A precomputed top-down map of a world onto which the robot is drawn per frame.

    Args:
        world: The world to draw.
        side_px: Side of the square map, pixels, >= 1.
    """

    def __init__(self, world: World, *, side_px: int) -> None:
        import cv2  # noqa: PLC0415 (heavy import kept out of module import)

        self._cv2 = cv2
        self._side_px = int(side_px)
        segments = world_segments(world)
        circles = world_circles(world)
        points = [
            segments[:, 0:2],
            segments[:, 2:4],
            np.array([[world.start.x_m, world.start.y_m]]),
        ]
        if len(circles):
            radius = circles[:, 2:3]
            points += [circles[:, 0:2] - radius, circles[:, 0:2] + radius]
        for mover in world.movers:
            reach_m = float(mover.radius_m or 0.0) if mover.size_m is None else max(mover.size_m)
            path = np.asarray(mover.path, dtype=np.float64)
            points += [path - reach_m, path + reach_m]
        if world.centreline is not None:
            points.append(np.asarray(world.centreline, dtype=np.float64))
        if world.goal is not None:
            goal = world.goal
            points.append(
                np.array(
                    [
                        [goal.x_m - goal.radius_m, goal.y_m - goal.radius_m],
                        [goal.x_m + goal.radius_m, goal.y_m + goal.radius_m],
                    ]
                )
            )
        cloud = np.concatenate(points, axis=0)
        low, high = cloud.min(axis=0), cloud.max(axis=0)
        extent_m = max(float(np.max(high - low)), 1e-6)
        usable_px = self._side_px * (1.0 - 2.0 * _MARGIN_FRACTION)
        self._px_per_m = usable_px / extent_m
        self._centre_m = (low + high) / 2.0

        base = np.empty((self._side_px, self._side_px, 3), dtype=np.uint8)
        base[:] = _BACKGROUND_RGB
        if world.centreline is not None:
            line = self._to_px(np.asarray(world.centreline, dtype=np.float64))
            cv2.polylines(base, [line], isClosed=False, color=_CENTRELINE_RGB, thickness=1)
        if world.goal is not None:
            centre = self._to_px(np.array([[world.goal.x_m, world.goal.y_m]]))[0]
            radius_px = max(1, round(world.goal.radius_m * self._px_per_m))
            cv2.circle(base, tuple(int(v) for v in centre), radius_px, _GOAL_RGB, thickness=1)
        self._draw_surfaces(base, segments, circles, _WALL_RGB, fill=False)
        self._base = base
        self._movers = world.movers

    @property
    def side_px(self) -> int:
        """Side of the square map, pixels."""
        return self._side_px

    def _to_px(self, xy_m: npt.NDArray[np.float64]) -> npt.NDArray[np.int32]:
        """Floor-plan points (N, 2) to integer pixel (column, row), +y up."""
        half = self._side_px / 2.0
        col = half + (xy_m[:, 0] - self._centre_m[0]) * self._px_per_m
        row = half - (xy_m[:, 1] - self._centre_m[1]) * self._px_per_m
        return np.stack([np.round(col), np.round(row)], axis=1).astype(np.int32)

    def _draw_surfaces(
        self,
        image: npt.NDArray[np.uint8],
        segments: npt.NDArray[np.float64],
        circles: npt.NDArray[np.float64],
        colour: tuple[int, int, int],
        *,
        fill: bool,
    ) -> None:
        """Segments (S, 4) as lines and circles (P, 3) as rings (or discs), in place."""
        cv2 = self._cv2
        for x0, y0, x1, y1 in segments:
            ends = self._to_px(np.array([[x0, y0], [x1, y1]]))
            cv2.line(
                image,
                (int(ends[0][0]), int(ends[0][1])),
                (int(ends[1][0]), int(ends[1][1])),
                colour,
            )
        for cx, cy, r in circles:
            centre = self._to_px(np.array([[cx, cy]]))[0]
            radius_px = max(1, round(r * self._px_per_m))
            cv2.circle(
                image, (int(centre[0]), int(centre[1])), radius_px, colour, -1 if fill else 1
            )

    def draw(self, pose: Pose2D, *, t_s: float = 0.0) -> npt.NDArray[np.uint8]:
        """The map with the robot at ``pose`` and the movers at time ``t_s``, seconds.

        Returns:
            A new (side, side, 3) uint8 RGB array.
        """
        cv2 = self._cv2
        image = self._base.copy()
        if self._movers:
            moved = mover_obstacles(self._movers, t_s)
            self._draw_surfaces(image, moved.segments_m, moved.circles_m, _MOVER_RGB, fill=True)
        tick_m = max(3.0 / self._px_per_m, 0.4)
        ends = self._to_px(
            np.array(
                [
                    [pose.x_m, pose.y_m],
                    [
                        pose.x_m + tick_m * math.cos(pose.theta_rad),
                        pose.y_m + tick_m * math.sin(pose.theta_rad),
                    ],
                ]
            )
        )
        centre = (int(ends[0][0]), int(ends[0][1]))
        cv2.line(image, centre, (int(ends[1][0]), int(ends[1][1])), _ROBOT_RGB)
        cv2.circle(image, centre, max(1, self._side_px // 40), _ROBOT_RGB, thickness=-1)
        return image

    def overlay(
        self, rgb: npt.NDArray[np.uint8], pose: Pose2D, *, t_s: float = 0.0
    ) -> npt.NDArray[np.uint8]:
        """Paste the map (robot at ``pose``, movers at ``t_s``) into ``rgb``'s top-right corner.

        In place.
        """
        side = self._side_px
        width = rgb.shape[1]
        rgb[:side, width - side :] = self.draw(pose, t_s=t_s)
        rgb[:side, width - side] = _BORDER_RGB
        rgb[side - 1, width - side :] = _BORDER_RGB
        return rgb

"""Floor-plan geometry of a world: its segments and circles, clearance queries, start poses.

Coordinates and units as in :mod:`taunav.sim.world_model`: metres in the floor plan, radians.
This module reads the model's dataclasses but does not import them at run time (the model's
:class:`~taunav.sim.world_model.World` uses :func:`clearance_and_owner` to check its start pose).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from taunav.errors import WorldError
from taunav.types import Pose2D

if TYPE_CHECKING:
    from taunav.sim.world_model import Box, World

__all__ = [
    "box_corners",
    "clearance_and_owner",
    "random_start",
    "world_circles",
    "world_clearance_m",
    "world_segments",
]


def box_corners(box: Box) -> npt.NDArray[np.float64]:
    """Corners of a box in plan, shape (4, 2), metres, counter-clockwise from its (-x, -y) one."""
    half_x, half_y = box.size_m[0] / 2.0, box.size_m[1] / 2.0
    local = np.array([[-half_x, -half_y], [half_x, -half_y], [half_x, half_y], [-half_x, half_y]])
    c, s = math.cos(box.yaw_rad), math.sin(box.yaw_rad)
    rotation = np.array([[c, -s], [s, c]])
    return np.asarray(local @ rotation.T + np.asarray(box.center), dtype=np.float64)


def _segments_with_owner(world: World) -> tuple[npt.NDArray[np.float64], list[str]]:
    rows: list[npt.NDArray[np.float64]] = []
    owners: list[str] = []
    for index, wall in enumerate(world.walls):
        points = np.asarray(wall.points, dtype=np.float64)
        rows.append(np.hstack([points[:-1], points[1:]]))
        owners += [f"walls[{index}]"] * (len(points) - 1)
    for index, box in enumerate(world.boxes):
        corners = box_corners(box)
        rows.append(np.hstack([corners, np.roll(corners, -1, axis=0)]))
        owners += [f"boxes[{index}]"] * 4
    if not rows:
        return np.zeros((0, 4), dtype=np.float64), owners
    return np.vstack(rows), owners


def world_segments(world: World) -> npt.NDArray[np.float64]:
    """All vertical planar segments of a world, for collision and clearance.

    Returns:
        Shape (S, 4), metres, rows x0, y0, x1, y1 in the floor plan: first every wall's polyline
        segments in order, then each box's four sides (counter-clockwise, see :func:`box_corners`).
        Pillars are not included; see :func:`world_circles`.
    """
    return _segments_with_owner(world)[0]


def world_circles(world: World) -> npt.NDArray[np.float64]:
    """Pillars as circles, shape (P, 3), metres: centre x, centre y, radius."""
    if not world.pillars:
        return np.zeros((0, 3), dtype=np.float64)
    return np.array(
        [[p.center[0], p.center[1], p.radius_m] for p in world.pillars], dtype=np.float64
    )


def clearance_and_owner(
    world: World, points_xy: npt.NDArray[np.float64]
) -> tuple[npt.NDArray[np.float64], list[str]]:
    """Clearance of each point and the name of the nearest surface (``"walls[1]"``, ...).

    Args:
        world: The world.
        points_xy: Shape (N, 2), finite, metres.

    Returns:
        Clearance, shape (N,), metres, negative inside a box or pillar; and for each point the
        field path of the surface it is nearest to (inside one: that one).
    """
    segments, owners = _segments_with_owner(world)
    circles = world_circles(world)
    count = points_xy.shape[0]
    distances = np.full((count, 0), np.inf)
    if segments.shape[0]:
        p0, p1 = segments[None, :, :2], segments[None, :, 2:]
        edge = p1 - p0
        rel = points_xy[:, None, :] - p0
        s = np.clip(np.sum(rel * edge, axis=2) / np.sum(edge * edge, axis=2), 0.0, 1.0)
        distances = np.hypot(*np.moveaxis(rel - s[..., None] * edge, 2, 0))
    for index, box in enumerate(world.boxes):
        # A point inside a box is in collision: report a negative clearance for its sides.
        c, s_ = math.cos(box.yaw_rad), math.sin(box.yaw_rad)
        rel = points_xy - np.asarray(box.center)
        local_x, local_y = rel[:, 0] * c + rel[:, 1] * s_, -rel[:, 0] * s_ + rel[:, 1] * c
        inside = (np.abs(local_x) < box.size_m[0] / 2) & (np.abs(local_y) < box.size_m[1] / 2)
        first = len(owners) - 4 * (len(world.boxes) - index)
        distances[inside, first : first + 4] *= -1.0
    if circles.shape[0]:
        centre_distance = np.hypot(
            points_xy[:, None, 0] - circles[None, :, 0], points_xy[:, None, 1] - circles[None, :, 1]
        )
        distances = np.hstack([distances, centre_distance - circles[None, :, 2]])
        owners = owners + [f"pillars[{index}]" for index in range(circles.shape[0])]
    # Inside anything wins over every positive distance; inside, the nearest side counts.
    key = np.where(distances < 0.0, -1e9 - distances, distances)
    nearest = np.argmin(key, axis=1)
    clearance = distances[np.arange(count), nearest]
    return clearance, [owners[int(k)] for k in nearest]


def world_clearance_m(world: World, points_xy: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """Distance from floor-plan points to the nearest wall, box side or pillar surface.

    Args:
        world: The world.
        points_xy: Shape (N, 2) or (2,), metres.

    Returns:
        Shape (N,) (or a 0-d array for one point), metres; negative inside a box or a pillar.

    Raises:
        WorldError: If the points are not finite pairs.
    """
    array = np.asarray(points_xy, dtype=np.float64)
    single = array.shape == (2,)
    array = array.reshape(1, 2) if single else array
    if array.ndim != 2 or array.shape[1] != 2 or not np.all(np.isfinite(array)):
        msg = f"points_xy: expected finite points of shape (N, 2), got shape {array.shape}"
        raise WorldError(msg)
    clearance = clearance_and_owner(world, array)[0]
    return clearance.reshape(()) if single else clearance


def random_start(world: World, rng: np.random.Generator) -> Pose2D:
    """The start pose perturbed uniformly within ``world.start_noise`` (half-widths).

    Args:
        world: The world.
        rng: Source of the perturbation (same generator state, same pose).

    Returns:
        x, y each shifted by U(-xy_m, xy_m) and theta by U(-theta_rad, theta_rad).
    """
    noise = world.start_noise
    dx, dy, dtheta = rng.uniform(-1.0, 1.0, size=3)
    return Pose2D(
        world.start.x_m + float(dx) * noise.xy_m,
        world.start.y_m + float(dy) * noise.xy_m,
        world.start.theta_rad + float(dtheta) * noise.theta_rad,
    )

"""Collision and clearance of the robot footprint against the surfaces of a world.

The footprint is the robot's rectangle (length along body x, width along body y) centred on the
pose. Surfaces are wall segments and box sides (the (S, 4) array of `world_segments`), pillar
circles and, for containment, the box rectangles. All tests are exact (no sampling): the distance
from the rectangle to a segment is 0 when they intersect (Liang-Barsky clipping), else the
smallest of the endpoint-to-rectangle and corner-to-segment distances, which is where the
distance between a segment and a convex polygon that it misses is attained.

Everything is computed in the body frame of the pose, where the footprint is the axis-aligned box
[-length/2, length/2] x [-width/2, width/2].
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Final

import numpy as np

from taunav.errors import WorldError
from taunav.sim.movers import Mover, MoverKind, mover_pose
from taunav.sim.world import Pose2D, World, world_circles, world_segments
from taunav.types import FloatArray

__all__ = [
    "CONTACT_TOLERANCE_M",
    "Obstacles",
    "footprint_clearance_m",
    "footprint_collides",
    "footprint_corners",
    "min_clearance_m",
    "mover_obstacles",
    "obstacles_from_world",
]

#: Clearance at or below which the footprint counts as touching: absorbs the rounding of the
#: rotation into the body frame (~1e-16 m per metre of distance) so that exact contact is
#: contact, while 1 mm is far outside it.
CONTACT_TOLERANCE_M: Final = 1e-9

_PARALLEL_M: Final = 1e-12


def _as_rows(name: str, value: FloatArray, columns: int) -> FloatArray:
    array = np.asarray(value, dtype=np.float64)
    if array.size == 0:
        array = array.reshape(0, columns)
    if array.ndim != 2 or array.shape[1] != columns:
        msg = f"Obstacles.{name}: expected shape (N, {columns}), got {array.shape}"
        raise WorldError(msg)
    if not np.all(np.isfinite(array)):
        msg = f"Obstacles.{name}: expected finite numbers, found NaN or inf"
        raise WorldError(msg)
    array = np.array(array, dtype=np.float64)  # own copy, so freezing it is safe
    array.setflags(write=False)
    return array


@dataclass(frozen=True)
class Obstacles:
    """The surfaces the footprint can hit, as arrays (world frame, metres).

    Attributes:
        segments_m: Shape (S, 4), rows (x0, y0, x1, y1): wall segments and box sides.
        circles_m: Shape (C, 3), rows (cx, cy, radius): pillars.
        boxes_m: Shape (B, 5), rows (cx, cy, half_length, half_width, yaw_rad): box rectangles,
            used only to detect a footprint wholly inside a box (its sides are in segments_m).
    """

    segments_m: FloatArray
    circles_m: FloatArray
    boxes_m: FloatArray

    def __post_init__(self) -> None:
        object.__setattr__(self, "segments_m", _as_rows("segments_m", self.segments_m, 4))
        object.__setattr__(self, "circles_m", _as_rows("circles_m", self.circles_m, 3))
        object.__setattr__(self, "boxes_m", _as_rows("boxes_m", self.boxes_m, 5))
        if np.any(self.circles_m[:, 2] < 0.0):
            msg = "Obstacles.circles_m: expected radii >= 0"
            raise WorldError(msg)

    @property
    def empty(self) -> bool:
        """Whether there is nothing to hit."""
        return bool(self.segments_m.shape[0] == 0 and self.circles_m.shape[0] == 0)

    @cached_property
    def _segment_points(self) -> FloatArray:
        """Shape (2, 2, S): [x or y][start or end][segment], for one transform of all ends."""
        points = np.ascontiguousarray(self.segments_m.reshape(-1, 2, 2).transpose(2, 1, 0))
        points.setflags(write=False)
        return points


def obstacles_from_world(world: World) -> Obstacles:
    """Collect the surfaces of a world: wall and box-side segments, pillars, box rectangles."""
    segments = np.asarray(world_segments(world), dtype=np.float64).reshape(-1, 4)
    circles = np.asarray(world_circles(world), dtype=np.float64).reshape(-1, 3)
    boxes = np.array(
        [
            (b.center[0], b.center[1], b.size_m[0] / 2.0, b.size_m[1] / 2.0, b.yaw_rad)
            for b in world.boxes
        ],
        dtype=np.float64,
    ).reshape(-1, 5)
    return Obstacles(segments_m=segments, circles_m=circles, boxes_m=boxes)


def mover_obstacles(movers: tuple[Mover, ...], t_s: float) -> Obstacles:
    """The surfaces of moving objects at time `t_s`: box sides and rectangles, pillar circles."""
    segments, circles, boxes = [], [], []
    for mover in movers:
        pose = mover_pose(mover, t_s)
        if mover.kind is MoverKind.PILLAR:
            circles.append((pose.x_m, pose.y_m, float(mover.radius_m or 0.0)))
            continue
        size = mover.size_m or (0.0, 0.0)
        half_l, half_w = size[0] / 2.0, size[1] / 2.0
        boxes.append((pose.x_m, pose.y_m, half_l, half_w, pose.theta_rad))
        corners = footprint_corners(pose, length_m=size[0], width_m=size[1])
        segments += [(*corners[i], *corners[(i + 1) % 4]) for i in range(4)]
    return Obstacles(
        segments_m=np.array(segments, dtype=np.float64).reshape(-1, 4),
        circles_m=np.array(circles, dtype=np.float64).reshape(-1, 3),
        boxes_m=np.array(boxes, dtype=np.float64).reshape(-1, 5),
    )


def footprint_corners(pose: Pose2D, *, length_m: float, width_m: float) -> FloatArray:
    """Corners of the footprint rectangle in the world frame.

    Returns:
        Shape (4, 2), counter-clockwise from the front-left corner.
    """
    half_l, half_w = length_m / 2.0, width_m / 2.0
    body = np.array(
        [[half_l, half_w], [-half_l, half_w], [-half_l, -half_w], [half_l, -half_w]],
        dtype=np.float64,
    )
    cos_t, sin_t = math.cos(pose.theta_rad), math.sin(pose.theta_rad)
    rotation = np.array([[cos_t, -sin_t], [sin_t, cos_t]], dtype=np.float64)
    corners: FloatArray = body @ rotation.T + np.array([pose.x_m, pose.y_m])
    return corners


def _to_body(pose: Pose2D, x_m: FloatArray, y_m: FloatArray) -> tuple[FloatArray, FloatArray]:
    cos_t, sin_t = math.cos(pose.theta_rad), math.sin(pose.theta_rad)
    dx, dy = x_m - pose.x_m, y_m - pose.y_m
    return cos_t * dx + sin_t * dy, -sin_t * dx + cos_t * dy


def _point_box_distance(x: FloatArray, y: FloatArray, half_l: float, half_w: float) -> FloatArray:
    outside_x = np.maximum(np.abs(x) - half_l, 0.0)
    outside_y = np.maximum(np.abs(y) - half_w, 0.0)
    distance: FloatArray = np.hypot(outside_x, outside_y)
    return distance


def _segments_box_distance(body: FloatArray, half_l: float, half_w: float) -> FloatArray:
    """Distance from the footprint box [-half_l, half_l] x [-half_w, half_w] to each segment.

    ``body`` is (2, 2, S): [x or y][start or end][segment] in the body frame. Both axes (and
    both ends) are handled in one array each, the same arithmetic as one axis at a time: the
    slab test clips the segment to the box (Liang-Barsky), else the distance is the smallest
    of the ends' distances to the box and the corners' distances to the segment.
    """
    half = np.array([[half_l], [half_w]])
    start = body[:, 0]  # (2, S): x0, y0
    delta = body[:, 1] - start  # dx, dy
    # Parameter interval of start + t * delta inside [-half, half] per axis; empty (lo > hi) or
    # all of R when the segment is parallel to the slab. A sub-picometre extent counts as
    # parallel, which keeps the division finite and is far below CONTACT_TOLERANCE_M.
    moving = np.abs(delta) > _PARALLEL_M
    safe = np.where(moving, delta, 1.0)
    t_a, t_b = (-half - start) / safe, (half - start) / safe
    inside = np.abs(start) <= half
    lo = np.where(moving, np.minimum(t_a, t_b), np.where(inside, -np.inf, np.inf))
    hi = np.where(moving, np.maximum(t_a, t_b), np.where(inside, np.inf, -np.inf))
    t_enter = np.maximum(np.maximum(lo[0], lo[1]), 0.0)
    t_exit = np.minimum(np.minimum(hi[0], hi[1]), 1.0)
    intersects = t_enter <= t_exit

    outside = np.maximum(np.abs(body) - half[:, :, None], 0.0)  # (2, 2, S)
    ends = np.hypot(outside[0], outside[1])  # (2, S): start, end
    endpoint = np.minimum(ends[0], ends[1])
    dx, dy = delta
    length2 = dx * dx + dy * dy
    has_length = length2 > 0.0
    safe_length2 = np.where(has_length, length2, 1.0)
    # (4, S): closest point of each segment to each corner.
    rel_x = np.array([[half_l], [-half_l], [-half_l], [half_l]]) - start[0]
    rel_y = np.array([[half_w], [half_w], [-half_w], [-half_w]]) - start[1]
    t = ((rel_x * dx + rel_y * dy) / safe_length2).clip(0.0, 1.0)
    t = np.where(has_length, t, 0.0)
    corner = np.hypot(rel_x - t * dx, rel_y - t * dy).min(axis=0)
    distance: FloatArray = np.where(intersects, 0.0, np.minimum(endpoint, corner))
    return distance


def footprint_clearance_m(
    obstacles: Obstacles, pose: Pose2D, *, length_m: float, width_m: float
) -> float:
    """Distance from the footprint rectangle at `pose` to the nearest surface.

    Args:
        obstacles: Surfaces of the world.
        pose: Robot pose (footprint centre and heading).
        length_m: Footprint length along body x.
        width_m: Footprint width along body y.

    Returns:
        Metres, >= 0; 0 when the footprint touches or overlaps a surface (or lies inside a box);
        math.inf when the world has no surfaces at all.
    """
    half_l, half_w = length_m / 2.0, width_m / 2.0
    best = math.inf
    if obstacles.segments_m.shape[0]:
        # Every segment end into the body frame at once (the arithmetic of _to_body).
        cos_t, sin_t = math.cos(pose.theta_rad), math.sin(pose.theta_rad)
        rel = obstacles._segment_points - np.array([pose.x_m, pose.y_m])[:, None, None]
        body = np.empty_like(rel)
        np.add(cos_t * rel[0], sin_t * rel[1], out=body[0])
        np.add(-sin_t * rel[0], cos_t * rel[1], out=body[1])
        best = min(best, float(_segments_box_distance(body, half_l, half_w).min()))
    circles = obstacles.circles_m
    if circles.shape[0]:
        cx, cy = _to_body(pose, circles[:, 0], circles[:, 1])
        gaps = _point_box_distance(cx, cy, half_l, half_w) - circles[:, 2]
        best = min(best, max(float(gaps.min()), 0.0))
    boxes = obstacles.boxes_m
    if boxes.shape[0] and best > 0.0:
        # The sides of a box are segments already; only a footprint wholly inside one is left.
        cos_b, sin_b = np.cos(boxes[:, 4]), np.sin(boxes[:, 4])
        dx, dy = pose.x_m - boxes[:, 0], pose.y_m - boxes[:, 1]
        local_x, local_y = cos_b * dx + sin_b * dy, -sin_b * dx + cos_b * dy
        if np.any((np.abs(local_x) <= boxes[:, 2]) & (np.abs(local_y) <= boxes[:, 3])):
            best = 0.0
    return best


def footprint_collides(
    obstacles: Obstacles, pose: Pose2D, *, length_m: float, width_m: float
) -> bool:
    """Whether the footprint at `pose` touches or overlaps any surface (CONTACT_TOLERANCE_M)."""
    clearance = footprint_clearance_m(obstacles, pose, length_m=length_m, width_m=width_m)
    return clearance <= CONTACT_TOLERANCE_M


def min_clearance_m(
    world: World, pose: Pose2D, *, length_m: float = 0.51, width_m: float = 0.43
) -> float:
    """Distance from the robot footprint at `pose` to the nearest surface of `world`.

    Convenience for metrics; a loop should build `obstacles_from_world` once and call
    `footprint_clearance_m`. The default footprint is the Jackal-class 0.51 m x 0.43 m.

    Returns:
        Metres, >= 0 (0 on contact); math.inf for a world without surfaces.
    """
    return footprint_clearance_m(
        obstacles_from_world(world), pose, length_m=length_m, width_m=width_m
    )

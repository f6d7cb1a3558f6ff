"""Ground truth of the simulated camera: depth, surface ids, world points and geometric tau.

Everything here is exact geometry, not read off a rendered image: per-pixel maps of the frame a
:class:`~taunav.sim.renderer.Renderer` draws (:class:`GroundTruth`, made lazily from the same
column ray cast), rays through arbitrary sub-pixel positions (:func:`cast_rays`) and the
geometric time-to-transit of eq. 3.2 (:func:`geometric_tau_s`). Depth is along the optical axis,
so a pixel's tau_g is ``depth_m / speed_mps``. Surface ids: walls, boxes, then pillars from 0 in
file order; :data:`SKY_ID`, :data:`FLOOR_ID` and :data:`CEILING_ID` are negative.

Pixel coordinates are always those of the frame the camera delivers. With lens distortion
(``camera.k1``, ``camera.k2``) a pixel's ray is that of its undistorted position
(:func:`~taunav.sim.camera.undistort_pixels`): the per-pixel maps hold what each pixel of the
distorted frame sees (cast exactly, pixel by pixel), and :func:`cast_rays` takes positions in
the distorted frame, e.g. the raw tracked features. Depth and geometric tau belong to the world
point, not to its image position, so they need no undistortion.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import Enum
from functools import cached_property
from typing import TYPE_CHECKING, Final, Protocol

import numpy as np
import numpy.typing as npt

from taunav.errors import InputError
from taunav.sim.camera import CameraConfig, points_array, pose_frame, undistort_pixels
from taunav.sim.raycast import Layer, ray_directions
from taunav.sim.world import Pose2D

if TYPE_CHECKING:
    from taunav.sim.raycast import Scene

__all__ = [
    "CEILING_ID",
    "FLOOR_ID",
    "SKY_ID",
    "FrameRays",
    "GroundTruth",
    "RayHits",
    "SurfaceKind",
    "background_truth",
    "cast_rays",
    "geometric_tau_s",
]

FloatArray = npt.NDArray[np.float64]
IndexArray = npt.NDArray[np.intp]

#: Surface id of pixels that see the sky (no surface).
SKY_ID: Final = -1
#: Surface id of the floor.
FLOOR_ID: Final = -2
#: Surface id of the ceiling.
CEILING_ID: Final = -3

#: Rays cast at once when a distorted camera's per-pixel maps are made.
_CAST_CHUNK_RAYS: Final = 32768


class SurfaceKind(Enum):
    """What a surface id refers to."""

    WALL = "wall"
    BOX = "box"
    PILLAR = "pillar"
    MOVER = "mover"
    FLOOR = "floor"
    CEILING = "ceiling"
    SKY = "sky"


@dataclass(frozen=True)
class RayHits:
    """What rays through given image points hit (:func:`cast_rays`, ``Renderer.ray_hits``).

    Attributes:
        depth_m: Shape (N,), depth along the optical axis; inf for the sky.
        surface_id: Shape (N,), surface id, or SKY_ID / FLOOR_ID / CEILING_ID.
        points_m: Shape (N, 3), world point (x, y, z); NaN for the sky.
    """

    depth_m: FloatArray
    surface_id: IndexArray
    points_m: FloatArray


class FrameRays(Protocol):
    """What a :class:`GroundTruth` reads from the renderer that made it (a Renderer is one)."""

    @property
    def slopes(self) -> FloatArray:
        """Shape (W,), lateral slope (cx - col) / fx of each column's ray."""
        ...

    @property
    def slopes_up(self) -> FloatArray:
        """Shape (H,), vertical slope (cy - row) / fy of each row's ray."""
        ...

    @property
    def row_index(self) -> FloatArray:
        """Shape (H, 1), row index as float64."""
        ...

    @property
    def background_depth_m(self) -> FloatArray:
        """Shape (H,), depth of floor, ceiling or sky in each row (:func:`background_truth`)."""
        ...

    @property
    def background_id(self) -> IndexArray:
        """Shape (H,), their surface ids."""
        ...

    def ray_hits(self, pose: Pose2D, x_px: npt.ArrayLike, y_px: npt.ArrayLike) -> RayHits:
        """The nearest surface each ray through (x_px, y_px) meets (:func:`cast_rays`)."""
        ...


@dataclass(frozen=True)
class GroundTruth:
    """Exact geometry behind one rendered frame; per-pixel arrays are made on first use.

    Per-pixel values refer to pixel centres, as the renderer's coverage rule does.

    Attributes:
        pose: Robot pose of the frame.
        camera: The camera.
    """

    pose: Pose2D
    camera: CameraConfig
    _renderer: FrameRays = field(repr=False, compare=False)
    _layers: tuple[Layer, ...] = field(repr=False, compare=False)

    @cached_property
    def _cast(self) -> RayHits:
        """Every pixel's ray cast on its own (a distorted camera's maps), in read-only arrays."""
        height, width = self.camera.height_px, self.camera.width_px
        cols = np.broadcast_to(np.arange(width, dtype=np.float64)[None, :], (height, width))
        rows = np.broadcast_to(np.arange(height, dtype=np.float64)[:, None], (height, width))
        depth = np.empty((height, width))
        ids = np.empty((height, width), dtype=np.intp)
        points = np.empty((height, width, 3))
        step = max(1, _CAST_CHUNK_RAYS // width)
        for first in range(0, height, step):
            end = min(height, first + step)
            hits = self._renderer.ray_hits(self.pose, cols[first:end], rows[first:end])
            depth[first:end] = hits.depth_m.reshape(end - first, width)
            ids[first:end] = hits.surface_id.reshape(end - first, width)
            points[first:end] = hits.points_m.reshape(end - first, width, 3)
        for array in (depth, ids, points):
            array.setflags(write=False)
        return RayHits(depth_m=depth, surface_id=ids, points_m=points)

    @cached_property
    def _maps(self) -> tuple[FloatArray, IndexArray]:
        if self.camera.has_distortion:
            return self._cast.depth_m, self._cast.surface_id
        renderer = self._renderer
        rows = renderer.row_index
        shape = (self.camera.height_px, self.camera.width_px)
        depth = np.broadcast_to(renderer.background_depth_m[:, None], shape).copy()
        ids = np.broadcast_to(renderer.background_id[:, None], shape).copy()
        for layer in reversed(self._layers):
            mask = (rows >= layer.top_row[None, :]) & (rows <= layer.bottom_row[None, :])
            np.copyto(depth, np.broadcast_to(layer.depth_m[None, :], shape), where=mask)
            np.copyto(ids, np.broadcast_to(layer.surface_id[None, :], shape), where=mask)
        depth.setflags(write=False)
        ids.setflags(write=False)
        return depth, ids

    @property
    def depth_m(self) -> FloatArray:
        """Shape (H, W), depth along the optical axis, metres; inf where the pixel sees sky."""
        return self._maps[0]

    @property
    def surface_id(self) -> IndexArray:
        """Shape (H, W), id of the surface behind each pixel (see ``Renderer.surface_kind``)."""
        return self._maps[1]

    @cached_property
    def points_m(self) -> FloatArray:
        """Shape (H, W, 3), world point (x, y, z) behind each pixel centre, metres; NaN for sky."""
        if self.camera.has_distortion:
            return self._cast.points_m
        renderer = self._renderer
        origin, forward, left = pose_frame(self.pose)
        depth = np.where(np.isfinite(self.depth_m), self.depth_m, np.nan)
        slope_left = renderer.slopes[None, :]
        points = np.empty((*depth.shape, 3))
        points[..., 0] = origin[0] + depth * (forward[0] + slope_left * left[0])
        points[..., 1] = origin[1] + depth * (forward[1] + slope_left * left[1])
        points[..., 2] = self.camera.mount_height_m + depth * renderer.slopes_up[:, None]
        points.setflags(write=False)
        return points

    def geometric_tau_s(self, speed_mps: float) -> FloatArray:
        """Per-pixel geometric time-to-transit (eq. 3.2) at forward speed ``speed_mps``.

        The camera sits at the robot's (x, y) looking along its heading, so
        cos(theta) (x_f - x) + sin(theta) (y_f - y) is the forward offset of the pixel's point,
        its depth: tau_g = depth_m / v.

        Returns:
            Shape (H, W), seconds; +-inf where the pixel sees sky.

        Raises:
            InputError: If the speed is zero or not finite.
        """
        return self.depth_m / _check_speed(speed_mps)

    def world_point(self, col_px: npt.ArrayLike, row_px: npt.ArrayLike) -> FloatArray:
        """World point seen through (sub)pixel positions, cast exactly (not read off the grid).

        Args:
            col_px: Shape (N,) or scalar, image columns.
            row_px: Same shape, image rows.

        Returns:
            Shape (N, 3) (or (3,) for scalars), metres; NaN where the ray sees sky.
        """
        points = self._renderer.ray_hits(self.pose, col_px, row_px).points_m
        return points[0] if np.ndim(col_px) == 0 and np.ndim(row_px) == 0 else points


def _check_speed(speed_mps: float) -> float:
    if isinstance(speed_mps, bool) or not isinstance(speed_mps, int | float | np.floating):
        msg = f"speed_mps: expected a finite non-zero number, got {speed_mps!r}"
        raise InputError(msg)
    if not (math.isfinite(speed_mps) and speed_mps != 0.0):
        msg = f"speed_mps: expected a finite non-zero speed, got {speed_mps!r}"
        raise InputError(msg)
    return float(speed_mps)


def geometric_tau_s(pose: Pose2D, speed_mps: float, points_xy: npt.ArrayLike) -> FloatArray:
    """Geometric time-to-transit of world points (thesis eq. 3.2).

    tau_g = (cos(theta) (x_f - x) + sin(theta) (y_f - y)) / v: the time the robot, holding its
    speed and heading, needs to cross the line through the point perpendicular to its heading.
    The lateral offset of the point does not enter.

    Args:
        pose: Robot pose (x, y, theta).
        speed_mps: Forward speed v, non-zero.
        points_xy: Shape (N, 2) or (N, 3) (z ignored), or one point, metres, world frame.

    Returns:
        Shape (N,), seconds; positive ahead of the robot when v > 0.

    Raises:
        InputError: If the speed is zero or not finite, or the points are malformed.
    """
    speed = _check_speed(speed_mps)
    array = points_array("points_xy", points_xy, min_columns=2)
    c, s = math.cos(pose.theta_rad), math.sin(pose.theta_rad)
    return (c * (array[:, 0] - pose.x_m) + s * (array[:, 1] - pose.y_m)) / speed


def cast_rays(
    scene: Scene, camera: CameraConfig, pose: Pose2D, x_px: npt.ArrayLike, y_px: npt.ArrayLike
) -> RayHits:
    """Cast rays through arbitrary (sub)pixel positions against a scene, floor and ceiling.

    Args:
        scene: The world's vertical surfaces (:func:`taunav.sim.raycast.compile_scene`).
        camera: The camera.
        pose: Robot pose.
        x_px: Shape (N,) or scalar, image columns (of the distorted frame if the camera has
            distortion).
        y_px: Same shape, image rows.

    Returns:
        The nearest surface each ray meets.

    Raises:
        InputError: If the coordinates are not finite or their shapes differ, or a position
            lies beyond what a distorted camera's lens images.
    """
    cols = np.asarray(x_px, dtype=np.float64).reshape(-1)
    rows = np.asarray(y_px, dtype=np.float64).reshape(-1)
    finite = bool(np.all(np.isfinite(cols)) and np.all(np.isfinite(rows)))
    if cols.shape != rows.shape or not finite:
        got = f"{np.shape(x_px)} and {np.shape(y_px)}"
        msg = f"ray_hits: expected finite x_px, y_px of one shape, got {got}"
        raise InputError(msg)
    if camera.has_distortion:
        cols, rows = undistort_pixels(camera, cols, rows)
        if not (np.all(np.isfinite(cols)) and np.all(np.isfinite(rows))):
            msg = "ray_hits: a position lies beyond the field the camera's lens images"
            raise InputError(msg)
    mount = camera.mount_height_m
    slope_up = (camera.cy_px - rows) / camera.fy_px
    origin, _, _ = pose_frame(pose)
    dirs = ray_directions((camera.cx_px - cols) / camera.fx_px, pose.theta_rad)
    depth = scene.depths(origin, dirs)
    met = np.isfinite(depth)
    z = mount + np.where(met, depth, 0.0) * slope_up[:, None]
    # A ray meets a vertical surface where the point it reaches is between floor and top.
    hit = met & (z >= 0.0) & (z <= scene.visible_height_m[None, :])
    depth = np.where(hit, depth, np.inf)
    count = len(cols)
    best = np.full(count, np.inf)
    ids = np.full(count, SKY_ID, dtype=np.intp)
    if depth.shape[1]:
        nearest = np.argmin(depth, axis=1)
        best = depth[np.arange(count), nearest]
        ids = np.where(np.isfinite(best), scene.surface_id[nearest], SKY_ID)
    down, up = slope_up < 0.0, slope_up > 0.0
    floor_depth = np.full(count, np.inf)
    floor_depth[down] = mount / -slope_up[down]
    ceiling_depth = np.full(count, np.inf)
    ceiling_depth[up] = (scene.ceiling_m - mount) / slope_up[up]
    for plane_depth, plane_id in ((floor_depth, FLOOR_ID), (ceiling_depth, CEILING_ID)):
        nearer = plane_depth < best
        best = np.where(nearer, plane_depth, best)
        ids = np.where(nearer, plane_id, ids)
    depth_or_nan = np.where(np.isfinite(best), best, np.nan)
    points = np.empty((count, 3))
    points[:, :2] = origin[None, :] + depth_or_nan[:, None] * dirs
    points[:, 2] = mount + depth_or_nan * slope_up
    return RayHits(depth_m=best, surface_id=ids.astype(np.intp), points_m=points)


def background_truth(
    camera: CameraConfig, ceiling_m: float | None
) -> tuple[FloatArray, IndexArray]:
    """Per-row depth and id of floor, ceiling or sky: what a pixel sees behind every surface.

    Args:
        camera: The camera.
        ceiling_m: Height of the ceiling, or None under open sky.

    Returns:
        Depth (H,), metres along the optical axis (exact, in float64; inf for the sky), and the
        surface id (H,) of each row; both read-only.
    """
    rows = np.arange(camera.height_px, dtype=np.float64)
    depth = np.full(camera.height_px, np.inf)
    ids = np.full(camera.height_px, SKY_ID, dtype=np.intp)
    below = rows > camera.cy_px
    depth[below] = camera.mount_height_m * camera.fy_px / (rows[below] - camera.cy_px)
    ids[below] = FLOOR_ID
    if ceiling_m is not None:
        above = rows < camera.cy_px
        rise = ceiling_m - camera.mount_height_m
        depth[above] = rise * camera.fy_px / (camera.cy_px - rows[above])
        ids[above] = CEILING_ID
    depth.setflags(write=False)
    ids.setflags(write=False)
    return depth, ids

"""The 2.5D ray caster: a world's vertical surfaces as flat arrays and the kernels that cast them.

Plan-view geometry only, vectorised over many rays at once. A ray leaves the camera at
``origin`` along ``d = f + a l`` where f is the unit heading, l the unit left vector and
``a = (cx - col) / fx`` the column's lateral slope. Because d's forward component is 1, the ray
parameter t of a hit *is* its depth along the optical axis (the quantity a pinhole camera's
depth map holds), so no cosine correction is ever needed.

The kernels take plain arrays (metres, radians) and return plain arrays; they hold no state.
:func:`compile_scene` flattens a world's walls, boxes and pillars into a :class:`Scene` of
segments and circles that casts every ray against every candidate (or ray i against candidate
i, :meth:`Scene.pairing`); a :class:`Layer` is one surface seen per image column, the unit the
renderer draws and its ground truth reads.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Final

import numpy as np
import numpy.typing as npt

from taunav.sim.movers import Mover, MoverKind, mover_pose
from taunav.sim.world import Texture, World, box_corners

if TYPE_CHECKING:
    from taunav.types import Pose2D

__all__ = [
    "MIN_DEPTH_M",
    "Layer",
    "Pairing",
    "Scene",
    "SceneMover",
    "SurfaceLayout",
    "circle_hits",
    "compile_scene",
    "dot_rows",
    "intersect_circles",
    "intersect_circles_paired",
    "intersect_segments",
    "intersect_segments_paired",
    "ray_directions",
    "segment_hits",
    "u_footprint_m",
    "visible_layers",
]

FloatArray = npt.NDArray[np.float64]
IndexArray = npt.NDArray[np.intp]

#: Hits nearer than this are ignored: a surface through the camera's centre is not in view.
MIN_DEPTH_M: Final = 1e-6


def dot_rows(a: FloatArray, b: FloatArray) -> FloatArray:
    """Row-wise dot products of two (N, 2) arrays: ``np.sum(a * b, axis=1)``, value for value."""
    return np.asarray(a[:, 0] * b[:, 0] + a[:, 1] * b[:, 1], dtype=np.float64)


def ray_directions(slopes: FloatArray, theta_rad: float) -> FloatArray:
    """Plan-view ray directions ``f + a l`` for lateral slopes a (left positive).

    Args:
        slopes: Shape (N,), a = (cx - col) / fx for each ray.
        theta_rad: Heading of the camera, counter-clockwise from +x.

    Returns:
        Shape (N, 2), world frame; not unit length (forward component 1).
    """
    c, s = np.cos(theta_rad), np.sin(theta_rad)
    dirs = np.empty((slopes.shape[0], 2))
    np.subtract(c, s * slopes, out=dirs[:, 0])
    np.add(s, c * slopes, out=dirs[:, 1])
    return dirs


def intersect_segments(
    origin: FloatArray, dirs: FloatArray, p0: FloatArray, edge: FloatArray
) -> FloatArray:
    """Depth at which each ray meets each segment p0 + s edge, s in [0, 1].

    Solves origin + t d = p0 + s e with 2-D cross products (Cramer's rule).

    Args:
        origin: Shape (2,), ray origin.
        dirs: Shape (N, 2), ray directions (:func:`ray_directions`).
        p0: Shape (S, 2), segment starts.
        edge: Shape (S, 2), segment vectors p1 - p0.

    Returns:
        Shape (N, S), depth t (metres along the optical axis); inf where a ray misses.
    """
    dx, dy = dirs[:, :1], dirs[:, 1:]
    ex, ey = edge[None, :, 0], edge[None, :, 1]
    qx, qy = p0[None, :, 0] - origin[0], p0[None, :, 1] - origin[1]
    denom = dx * ey - dy * ex
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (qx * ey - qy * ex) / denom
        s = (qx * dy - qy * dx) / denom
    hit = (t > MIN_DEPTH_M) & (s >= 0.0) & (s <= 1.0)
    return np.where(hit, t, np.inf)


def intersect_circles(
    origin: FloatArray, dirs: FloatArray, centres: FloatArray, radii: FloatArray
) -> FloatArray:
    """Depth at which each ray first meets each circle (its outside, or inside if within).

    Solves |origin + t d - c|^2 = r^2: A t^2 - 2 b t + C = 0 with A = d.d, b = d.(c - o),
    C = |c - o|^2 - r^2; the nearer root when it lies ahead, else the farther one.

    Args:
        origin: Shape (2,).
        dirs: Shape (N, 2).
        centres: Shape (P, 2).
        radii: Shape (P,).

    Returns:
        Shape (N, P), depth t; inf where a ray misses.
    """
    qx, qy = centres[None, :, 0] - origin[0], centres[None, :, 1] - origin[1]
    a = np.sum(dirs * dirs, axis=1)[:, None]
    b = dirs[:, :1] * qx + dirs[:, 1:] * qy
    c = qx * qx + qy * qy - radii[None, :] ** 2
    disc = b * b - a * c
    root = np.sqrt(np.maximum(disc, 0.0))
    near, far = (b - root) / a, (b + root) / a
    t = np.where(near > MIN_DEPTH_M, near, np.where(far > MIN_DEPTH_M, far, np.inf))
    return np.where(disc >= 0.0, t, np.inf)


def intersect_segments_paired(
    origin: FloatArray, dirs: FloatArray, p0: FloatArray, edge: FloatArray
) -> FloatArray:
    """Depth at which ray i meets segment i: the diagonal of :func:`intersect_segments`.

    Args:
        origin: Shape (2,).
        dirs: Shape (N, 2).
        p0: Shape (N, 2), start of each ray's segment.
        edge: Shape (N, 2), its vector p1 - p0.

    Returns:
        Shape (N,), depth t; inf where the ray misses its segment.
    """
    dx, dy = dirs[:, 0], dirs[:, 1]
    ex, ey = edge[:, 0], edge[:, 1]
    qx, qy = p0[:, 0] - origin[0], p0[:, 1] - origin[1]
    denom = dx * ey - dy * ex
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (qx * ey - qy * ex) / denom
        s = (qx * dy - qy * dx) / denom
    hit = (t > MIN_DEPTH_M) & (s >= 0.0) & (s <= 1.0)
    return np.where(hit, t, np.inf)


def intersect_circles_paired(
    origin: FloatArray, dirs: FloatArray, centres: FloatArray, radii: FloatArray
) -> FloatArray:
    """Depth at which ray i first meets circle i: the diagonal of :func:`intersect_circles`.

    Args:
        origin: Shape (2,).
        dirs: Shape (N, 2).
        centres: Shape (N, 2), centre of each ray's circle.
        radii: Shape (N,).

    Returns:
        Shape (N,), depth t; inf where the ray misses its circle.
    """
    qx, qy = centres[:, 0] - origin[0], centres[:, 1] - origin[1]
    a = np.sum(dirs * dirs, axis=1)
    b = dirs[:, 0] * qx + dirs[:, 1] * qy
    c = qx * qx + qy * qy - radii**2
    disc = b * b - a * c
    root = np.sqrt(np.maximum(disc, 0.0))
    near, far = (b - root) / a, (b + root) / a
    t = np.where(near > MIN_DEPTH_M, near, np.where(far > MIN_DEPTH_M, far, np.inf))
    return np.where(disc >= 0.0, t, np.inf)


def visible_layers(
    depth: FloatArray, rise_m: FloatArray, *, max_layers: int
) -> list[tuple[IndexArray, FloatArray]]:
    """Peel the surfaces a column sees, nearest first.

    Every surface stands on the floor and rises ``rise_m`` above (or, if negative, stays below)
    the camera, so its top edge is at image height ``rise_m / t`` (in units of fy, up from the
    horizon) and its bottom edge is always hidden behind nearer surfaces. A farther surface is
    visible only above the top edge of all nearer ones: layer k+1 is the nearest candidate
    farther than layer k whose top is strictly higher.

    Args:
        depth: Shape (N, K), depth of each candidate along each ray (inf = miss).
        rise_m: Shape (K,), top of each candidate minus the camera height.
        max_layers: Most layers to return.

    Returns:
        Up to max_layers (candidate index (N,), depth (N,)) pairs, nearest first; depth is inf in
        columns where the layer does not exist.
    """
    count, candidates = depth.shape
    if candidates == 0:
        return []
    rows = np.arange(count)
    with np.errstate(divide="ignore", invalid="ignore"):
        top = np.where(np.isfinite(depth), rise_m[None, :] / depth, -np.inf)
    layers: list[tuple[IndexArray, FloatArray]] = []
    current = depth
    skyline = np.full(count, -np.inf)
    near = np.zeros(count)
    for _ in range(max_layers):
        index = np.argmin(current, axis=1)
        best = current[rows, index]
        if not np.any(np.isfinite(best)):
            break
        layers.append((index, best))
        found = np.isfinite(best)
        skyline = np.where(found, top[rows, index], skyline)
        near = np.where(found, best, np.inf)
        current = np.where((depth > near[:, None]) & (top > skyline[:, None]), depth, np.inf)
        if not np.any(np.isfinite(current)):
            break
    return layers


def segment_hits(
    points_xy: FloatArray, p0: FloatArray, unit_edge: FloatArray, u0: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Surface coordinate and frame at hit points on segments.

    Args:
        points_xy: Shape (N, 2), hit points.
        p0: Shape (N, 2), start of each point's segment.
        unit_edge: Shape (N, 2), unit direction of each segment.
        u0: Shape (N,), u at each segment's start (length of the polyline before it).

    Returns:
        u (N,) metres along the surface, normal (N, 2) unit (left of the edge), tangent (N, 2).
    """
    rel = points_xy - p0
    u = u0 + dot_rows(rel, unit_edge)
    normal = np.empty_like(unit_edge)
    np.negative(unit_edge[:, 1], out=normal[:, 0])
    normal[:, 1] = unit_edge[:, 0]
    return u, normal, unit_edge


def circle_hits(
    points_xy: FloatArray, centres: FloatArray, radii: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Surface coordinate and frame at hit points on circles.

    Returns:
        u (N,) = r * angle from +x counter-clockwise in [0, 2 pi r), normal (N, 2) outward unit,
        tangent (N, 2) counter-clockwise unit.
    """
    rel = points_xy - centres
    angle = np.mod(np.arctan2(rel[:, 1], rel[:, 0]), 2.0 * np.pi)
    normal = rel / radii[:, None]
    tangent = np.stack([-normal[:, 1], normal[:, 0]], axis=1)
    return angle * radii, normal, tangent


def u_footprint_m(
    depth: FloatArray,
    dirs: FloatArray,
    *,
    normal: FloatArray,
    tangent: FloatArray,
    left: FloatArray,
    fx_px: float,
) -> FloatArray:
    """Metres of surface (along u) that one pixel column spans at each hit.

    The hit P(a) = o + t(a) (f + a l) on the plane n.P = const moves with the slope a as
    dP/da = t' d + t l with t' = -t (n.l) / (n.d); a column is da = 1 / fx wide, so
    |du / dcol| = |tangent . dP/da| / fx. Grows without bound at grazing incidence.

    Args:
        depth: Shape (N,), t.
        dirs: Shape (N, 2), d.
        normal: Shape (N, 2), surface normal at the hit.
        tangent: Shape (N, 2), direction of increasing u.
        left: Shape (2,), unit left vector l of the camera.
        fx_px: Focal length in pixels.

    Returns:
        Shape (N,), metres per pixel column, finite (huge at grazing incidence).
    """
    # Two-component dot products written out: the same sums as np.sum(..., axis=1), with a
    # fraction of its overhead (the matrix product stays: its rounding is BLAS's).
    d_x, d_y = dirs[:, 0], dirs[:, 1]
    n_dot_d = dot_rows(normal, dirs)
    n_dot_l = normal @ left
    safe = np.where(np.abs(n_dot_d) < 1e-12, 1e-12, n_dot_d)
    dt_da = -depth * n_dot_l / safe
    dp_x = dt_da * d_x + depth * left[0]
    dp_y = dt_da * d_y + depth * left[1]
    along = tangent[:, 0] * dp_x + tangent[:, 1] * dp_y
    return np.asarray(np.abs(along) / fx_px, dtype=np.float64)


@dataclass(frozen=True)
class SceneMover:
    """Where a mover's candidates are in a :class:`Scene` and its shape in its own frame."""

    mover: Mover
    outline: FloatArray | None  # box: closed outline (5, 2) in its frame; pillar: None
    first: int  # box: its first segment; pillar: its circle's index


@dataclass(frozen=True)
class Scene:
    """Vertical surfaces of a world as flat arrays: K candidates = S segments, then P circles."""

    seg_p0: FloatArray  # (S, 2)
    seg_edge: FloatArray  # (S, 2)
    seg_unit: FloatArray  # (S, 2)
    seg_normal: FloatArray  # (S, 2) unit normal, left of the edge
    seg_u0: FloatArray  # (S,) u at the segment's start along its surface
    circ_centre: FloatArray  # (P, 2)
    circ_radius: FloatArray  # (P,)
    surface_id: IndexArray  # (K,) id of the surface each candidate belongs to
    height_m: FloatArray  # (K,) top of the surface
    visible_height_m: FloatArray  # (K,) top, cut at the ceiling
    ceiling_m: float  # inf without a ceiling
    movers: tuple[SceneMover, ...] = ()  # candidates that move (placed at t = 0)

    def at(self, t_s: float) -> Scene:
        """The scene with every mover at its pose at `t_s` (this scene without movers).

        Only the moving candidates' geometry changes: a box's sides keep their u (the texture
        is attached to the object) and its outline turns with its yaw; a pillar translates.
        """
        if not self.movers:
            return self
        p0, edge = self.seg_p0.copy(), self.seg_edge.copy()
        unit, normal = self.seg_unit.copy(), self.seg_normal.copy()
        centre = self.circ_centre.copy()
        for part in self.movers:
            pose = mover_pose(part.mover, t_s)
            if part.outline is None:
                centre[part.first] = (pose.x_m, pose.y_m)
                continue
            points = _placed(part.outline, pose)
            rows = slice(part.first, part.first + len(points) - 1)
            p0[rows] = points[:-1]
            edge[rows] = np.diff(points, axis=0)
            length = np.hypot(edge[rows, 0], edge[rows, 1])
            unit[rows] = edge[rows] / length[:, None]
            normal[rows] = np.stack([-unit[rows, 1], unit[rows, 0]], axis=1)
        return dataclasses.replace(
            self, seg_p0=p0, seg_edge=edge, seg_unit=unit, seg_normal=normal, circ_centre=centre
        )

    @property
    def n_segments(self) -> int:
        """S, the number of segment candidates (circles follow them)."""
        return int(self.seg_p0.shape[0])

    def depths(self, origin: FloatArray, dirs: FloatArray) -> FloatArray:
        """(N, K) depth of every candidate along every ray (inf = miss)."""
        parts = []
        if self.n_segments:
            parts.append(intersect_segments(origin, dirs, self.seg_p0, self.seg_edge))
        if self.circ_radius.size:
            parts.append(intersect_circles(origin, dirs, self.circ_centre, self.circ_radius))
        if not parts:
            return np.full((dirs.shape[0], 0), np.inf)
        return parts[0] if len(parts) == 1 else np.hstack(parts)

    def paired_depths(
        self, origin: FloatArray, dirs: FloatArray, candidate: IndexArray
    ) -> FloatArray:
        """(N,) depth of ray i along candidate i only (inf = miss or candidate < 0)."""
        return self.pairing(candidate).depths(origin, dirs)

    def pairing(self, candidate: IndexArray, rays: int | None = None) -> Pairing:
        """Casts of ray ``i % rays`` against candidate i (< 0 = none), gathered once.

        ``rays`` None = one ray per candidate; fewer rays than candidates cast each ray
        against several candidates (e.g. the two sides of a silhouette edge).
        """
        count = candidate.shape[0]
        n_rays = count if rays is None else rays
        seg_at = np.flatnonzero((candidate >= 0) & (candidate < self.n_segments))
        circ_at = np.flatnonzero(candidate >= self.n_segments)
        k_seg = candidate[seg_at]
        k_circ = candidate[circ_at] - self.n_segments
        return Pairing(
            count=count,
            seg_at=seg_at,
            seg_ray=seg_at % n_rays if n_rays != count else seg_at,
            seg_p0=self.seg_p0[k_seg],
            seg_edge=self.seg_edge[k_seg],
            circ_at=circ_at,
            circ_ray=circ_at % n_rays if n_rays != count else circ_at,
            circ_centre=self.circ_centre[k_circ],
            circ_radius=self.circ_radius[k_circ],
        )

    def hit_frames(
        self, origin: FloatArray, dirs: FloatArray, candidate: IndexArray, depth: FloatArray
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """u, normal and tangent where each ray meets its ``candidate`` at ``depth`` (finite)."""
        points = origin[None, :] + depth[:, None] * dirs
        on_segment = candidate < self.n_segments
        if on_segment.all():  # no masks needed: the same values as below
            k = candidate
            u = self.seg_u0[k] + dot_rows(points - self.seg_p0[k], self.seg_unit[k])
            return u, self.seg_normal[k], self.seg_unit[k]
        u = np.zeros(len(candidate))
        normal = np.zeros((len(candidate), 2))
        tangent = np.zeros((len(candidate), 2))
        if np.any(on_segment):
            k = candidate[on_segment]
            u[on_segment], normal[on_segment], tangent[on_segment] = segment_hits(
                points[on_segment], self.seg_p0[k], self.seg_unit[k], self.seg_u0[k]
            )
        on_circle = ~on_segment
        if np.any(on_circle):
            k = candidate[on_circle] - self.n_segments
            u[on_circle], normal[on_circle], tangent[on_circle] = circle_hits(
                points[on_circle], self.circ_centre[k], self.circ_radius[k]
            )
        return u, normal, tangent


@dataclass(frozen=True)
class Pairing:
    """Index work of paired casts (:meth:`Scene.pairing`), done once for many ray sets."""

    count: int
    seg_at: IndexArray  # candidates on segments
    seg_ray: IndexArray  # the ray each of them is cast along
    seg_p0: FloatArray
    seg_edge: FloatArray
    circ_at: IndexArray
    circ_ray: IndexArray
    circ_centre: FloatArray
    circ_radius: FloatArray

    def depths(self, origin: FloatArray, dirs: FloatArray) -> FloatArray:
        """(count,) depth of each paired cast (inf = miss or no candidate)."""
        depth = np.full(self.count, np.inf)
        if self.seg_at.size:
            depth[self.seg_at] = intersect_segments_paired(
                origin, dirs[self.seg_ray], self.seg_p0, self.seg_edge
            )
        if self.circ_at.size:
            depth[self.circ_at] = intersect_circles_paired(
                origin, dirs[self.circ_ray], self.circ_centre, self.circ_radius
            )
        return depth


@dataclass(frozen=True)
class SurfaceLayout:
    """How one vertical surface's texture is laid out: u extent, height, closed or open."""

    texture: Texture
    extent_u_m: float
    height_m: float
    closed: bool


def _mover_outline(mover: Mover) -> FloatArray:
    """A box mover's outline in its own frame (x along its path), closed: shape (5, 2)."""
    size = mover.size_m or (0.0, 0.0)
    half_x, half_y = size[0] / 2.0, size[1] / 2.0
    local = [[-half_x, -half_y], [half_x, -half_y], [half_x, half_y], [-half_x, half_y]]
    return np.array([*local, local[0]], dtype=np.float64)


def _placed(outline: FloatArray, pose: Pose2D) -> FloatArray:
    """An outline in its object's frame put at `pose` (rotated by its yaw, then moved)."""
    c, s = math.cos(pose.theta_rad), math.sin(pose.theta_rad)
    rotation = np.array([[c, -s], [s, c]])
    return np.asarray(outline @ rotation.T + np.array([pose.x_m, pose.y_m]), dtype=np.float64)


def compile_scene(world: World) -> tuple[Scene, list[SurfaceLayout], tuple[str, ...]]:
    """Flatten a world's vertical surfaces (ids: walls, then boxes, then pillars, then movers).

    Candidates are the segments (walls, boxes, box movers) then the circles (pillars, pillar
    movers); movers are placed at their pose at t = 0 (:meth:`Scene.at` moves them).
    """
    p0: list[FloatArray] = []
    p1: list[FloatArray] = []
    u0: list[FloatArray] = []
    seg_owner: list[int] = []
    n_static = len(world.walls) + len(world.boxes) + len(world.pillars)
    layouts: list[SurfaceLayout | None] = [None] * (n_static + len(world.movers))
    names: list[str] = [""] * len(layouts)
    # Each wall is its polyline; each box its rectangle, closed back to its first corner.
    outlines = [
        (i, f"walls[{i}]", np.asarray(wall.points), wall.texture, wall.height_m, wall.closed)
        for i, wall in enumerate(world.walls)
    ] + [
        (len(world.walls) + i, f"boxes[{i}]", np.vstack([corners, corners[:1]]), box.texture,
         box.height_m, True)
        for i, box in enumerate(world.boxes)
        for corners in (box_corners(box),)
    ]  # fmt: skip
    box_movers = [(i, m) for i, m in enumerate(world.movers) if m.kind is MoverKind.BOX]
    pillar_movers = [(i, m) for i, m in enumerate(world.movers) if m.kind is MoverKind.PILLAR]
    moving: list[SceneMover] = []
    for index, mover in box_movers:
        outline = _mover_outline(mover)
        moving.append(
            SceneMover(mover, outline=outline, first=sum(len(o[2]) - 1 for o in outlines))
        )
        height = float(mover.height_m or 0.0)
        points = _placed(outline, mover_pose(mover, 0.0))
        outlines.append((n_static + index, f"movers[{index}]", points, mover.texture, height, True))
    for owner, name, points, texture, height_m, closed in outlines:
        lengths = np.hypot(*np.diff(points, axis=0).T)
        p0.append(points[:-1])
        p1.append(points[1:])
        u0.append(np.concatenate([[0.0], np.cumsum(lengths)[:-1]]))
        seg_owner += [owner] * len(lengths)
        layouts[owner] = SurfaceLayout(texture, float(lengths.sum()), height_m, closed)
        names[owner] = name
    pillars = [
        (len(world.walls) + len(world.boxes) + i, f"pillars[{i}]", p.center, p.radius_m,
         p.texture, p.height_m)
        for i, p in enumerate(world.pillars)
    ]  # fmt: skip
    for index, mover in pillar_movers:
        moving.append(SceneMover(mover, outline=None, first=len(pillars)))
        pose = mover_pose(mover, 0.0)
        radius, height = float(mover.radius_m or 0.0), float(mover.height_m or 0.0)
        pillars.append((n_static + index, f"movers[{index}]", (pose.x_m, pose.y_m), radius,
                        mover.texture, height))  # fmt: skip
    circ_owner: list[int] = []
    for owner, name, _, radius_m, texture, height_m in pillars:
        circ_owner.append(owner)
        circumference = 2.0 * math.pi * radius_m
        layouts[owner] = SurfaceLayout(texture, circumference, height_m, closed=True)
        names[owner] = name
    laid = [layout for layout in layouts if layout is not None]
    heights = np.array([layout.height_m for layout in laid], dtype=np.float64)
    seg_p0 = np.vstack(p0) if p0 else np.zeros((0, 2))
    seg_edge = (np.vstack(p1) if p1 else np.zeros((0, 2))) - seg_p0
    seg_len = np.hypot(seg_edge[:, 0], seg_edge[:, 1])
    seg_unit = seg_edge / np.where(seg_len > 0, seg_len, 1.0)[:, None]
    owners = np.array(seg_owner + circ_owner, dtype=np.intp)
    ceiling_m = world.ceiling.height_m if world.ceiling is not None else math.inf
    scene = Scene(
        seg_p0=seg_p0,
        seg_edge=seg_edge,
        seg_unit=seg_unit,
        seg_normal=np.stack([-seg_unit[:, 1], seg_unit[:, 0]], axis=1),
        seg_u0=np.concatenate(u0) if u0 else np.zeros(0),
        circ_centre=np.array([p[2] for p in pillars], dtype=np.float64).reshape(-1, 2),
        circ_radius=np.array([p[3] for p in pillars], dtype=np.float64),
        surface_id=owners,
        height_m=heights[owners],
        visible_height_m=np.minimum(heights[owners], ceiling_m),
        ceiling_m=ceiling_m,
        movers=tuple(moving),
    )
    return scene, laid, tuple(names)


@dataclass(frozen=True)
class Layer:
    """One visible surface per image column (N columns); a frame's layers go nearest first."""

    valid: npt.NDArray[np.bool_]  # (N,) whether the layer exists in the column
    depth_m: FloatArray  # (N,) inf where invalid
    safe_depth_m: FloatArray  # (N,) 1 where invalid
    candidate: IndexArray  # (N,) index into the scene's candidates
    surface_id: IndexArray  # (N,)
    top_row: FloatArray  # (N,) image row of the surface's top edge, +inf where invalid
    bottom_row: FloatArray  # (N,) row of its foot on the floor, -inf where invalid
